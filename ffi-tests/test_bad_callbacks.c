/* Callbacks that misbehave (issue 7): quality, contact and log-density callbacks that fail with
 * a nonzero code, return NaN, negative or infinite values, claim more contacts than the buffer
 * holds, ask for absurd room, write NaN or unnormalised contacts; progress callbacks that
 * cancel. Each gives GMC_STATUS_CALLBACK_FAILED (or CANCELLED) with a message saying what the
 * callback did, and the evaluator, learner or sampler then works again once the callback does. */
#include <stdint.h>

#include "gmc_bad_input.h"

/* What a callback does on its next calls: behave, or one kind of misbehaviour. */
typedef enum behaviour {
  BEHAVE,
  FAIL,
  VALUE_NAN,
  VALUE_NEGATIVE,
  VALUE_INFINITE,
  VALUE_MINUS_INFINITE,
  OVERCLAIM,
  ABSURD_ROOM,
  ALWAYS_TOO_SMALL,
  POINT_NAN,
  NORMAL_NAN,
  POINT_INFINITE,
  NORMAL_ZERO,
  NORMAL_LONG,
  LONE_NAN_CONTACT,
} behaviour;

/* The callbacks' state: misbehave once `calls` reaches `misbehave_from`. */
typedef struct script {
  behaviour mode;
  long calls, misbehave_from;
} script;

static behaviour current(script *state) {
  return state->calls++ >= state->misbehave_from ? state->mode : BEHAVE;
}

static void misbehave(script *state, behaviour mode, long from_call) {
  state->mode = mode;
  state->calls = 0;
  state->misbehave_from = from_call;
}

/* The value a value-returning callback returns in `mode`, or the callback's code when it fails. */
static int32_t scripted_value(behaviour mode, double good, double *out) {
  switch (mode) {
    case FAIL: return 7;
    case VALUE_NAN: *out = NAN; break;
    case VALUE_NEGATIVE: *out = -1.0; break;
    case VALUE_INFINITE: *out = INFINITY; break;
    case VALUE_MINUS_INFINITE: *out = -INFINITY; break;
    default: *out = good; break;
  }
  return 0;
}

/* ---- Quality callbacks, and the learner over them ---- */

static int32_t scripted_quality(void *user_data, const gmc_pose *grasp, double *quality) {
  (void)grasp;
  return scripted_value(current((script *)user_data), 1.0, quality);
}

/* `evaluate` fails naming `needle` while `state` misbehaves as `mode`; then works. */
static void check_bad_evaluation(const gmc_evaluator *evaluator, script *state, behaviour mode, const char *needle) {
  gmc_grasp_result result;
  misbehave(state, mode, 0);
  CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &BAD_INPUT_IDENTITY, &result, NULL, 0, NULL, 0),
               GMC_STATUS_CALLBACK_FAILED, needle);
  misbehave(state, BEHAVE, 0);
  evaluator_works(evaluator);
}

static const gmc_pose DEMONSTRATIONS[2] = {
    {{0.0, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}},
    {{0.01, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}},
};

static gmc_learner_options small_options(void) {
  gmc_learner_options options;
  CHECK_OK(gmc_learner_options_default(&options));
  options.sketch_size = 20;
  options.subsample = 10;
  options.burn_in = 5;
  return options;
}

static int32_t cancel_after_three(void *user_data, const gmc_learner_progress *progress) {
  long *calls = (long *)user_data;
  CHECK(progress->struct_size == sizeof *progress);
  return ++*calls >= 3 ? -1 : 0;
}

static void bad_quality_callbacks(void) {
  script state = {BEHAVE, 0, 0};
  const gmc_evaluator *evaluator = gmc_fixture_quality_evaluator(scripted_quality, &state, NULL);
  gmc_learner_options options = small_options();
  gmc_learner *learner = NULL;
  gmc_learner_statistics stats;
  long progress_calls = 0;

  check_bad_evaluation(evaluator, &state, FAIL, "returned 7");
  check_bad_evaluation(evaluator, &state, VALUE_NAN, "quality NaN");
  check_bad_evaluation(evaluator, &state, VALUE_NEGATIVE, "quality -1");
  check_bad_evaluation(evaluator, &state, VALUE_INFINITE, "quality inf");
  check_bad_evaluation(evaluator, &state, VALUE_MINUS_INFINITE, "quality -inf");

  /* The demonstrations are evaluated first: a failure there makes no learner. */
  misbehave(&state, VALUE_NAN, 0);
  CHECK_STATUS(gmc_learner_new(evaluator, DEMONSTRATIONS, 2, &options, &learner), GMC_STATUS_CALLBACK_FAILED,
               "quality NaN");
  CHECK(learner == NULL);
  /* A failure while drawing the sketch. */
  misbehave(&state, FAIL, 5);
  CHECK_STATUS(gmc_learner_new(evaluator, DEMONSTRATIONS, 2, &options, &learner), GMC_STATUS_CALLBACK_FAILED,
               "returned 7");
  CHECK(learner == NULL);
  misbehave(&state, BEHAVE, 0);
  CHECK_OK(gmc_learner_new(evaluator, DEMONSTRATIONS, 2, &options, &learner));
  /* Failures during burn-in and after it; the learner runs on once the callback behaves. */
  misbehave(&state, FAIL, 2);
  CHECK_REFUSED(gmc_learner_run(learner, 10, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "returned 7",
                (misbehave(&state, BEHAVE, 0), learner_works(learner)));
  misbehave(&state, VALUE_NEGATIVE, 3);
  CHECK_REFUSED(gmc_learner_run(learner, 10, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "quality -1",
                (misbehave(&state, BEHAVE, 0), learner_works(learner)));
  CHECK_REFUSED(gmc_learner_run(learner, 10, cancel_after_three, &progress_calls), GMC_STATUS_CANCELLED,
                "returned -1", learner_works(learner));
  CHECK(progress_calls == 3);
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_learner_stats(learner, &stats));
  CHECK(stats.evaluations_failed >= 2);
  gmc_learner_free(learner);
  gmc_evaluator_free(evaluator);
}

/* ---- Contact callbacks ---- */

static const gmc_contact SQUEEZE[4] = {
    {{0.5, 0.0, 0.0}, {-1.0, 0.0, 0.0}},
    {{-0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}},
    {{0.0, 0.5, 0.0}, {0.0, -1.0, 0.0}},
    {{0.0, -0.5, 0.0}, {0.0, 1.0, 0.0}},
};

static int32_t scripted_contacts(void *user_data, const gmc_contact_query *query, gmc_contact_result *out) {
  behaviour mode = current((script *)user_data);
  size_t i;
  CHECK(query->struct_size == sizeof *query);
  switch (mode) {
    case FAIL: return -3;
    case OVERCLAIM: out->count = out->capacity + 1; return 0;
    case ABSURD_ROOM: out->count = SIZE_MAX; return GMC_CALLBACK_BUFFER_TOO_SMALL;
    case ALWAYS_TOO_SMALL: out->count = out->capacity + 1; return GMC_CALLBACK_BUFFER_TOO_SMALL;
    default: break;
  }
  for (i = 0; i < 4; i++) out->contacts[i] = SQUEEZE[i];
  out->count = 4;
  switch (mode) {
    case POINT_NAN: out->contacts[2].point[1] = NAN; break;
    case NORMAL_NAN: out->contacts[1].normal[0] = NAN; break;
    case POINT_INFINITE: out->contacts[3].point[2] = -INFINITY; break;
    case NORMAL_ZERO: memset(out->contacts[0].normal, 0, sizeof out->contacts[0].normal); break;
    case NORMAL_LONG: out->contacts[0].normal[0] = -2.0; break;
    case LONE_NAN_CONTACT:
      out->contacts[0].point[0] = NAN;
      out->count = 1;
      break;
    default: break;
  }
  return 0;
}

static void bad_contact_callbacks(void) {
  script state = {BEHAVE, 0, 0};
  gmc_contact_callback callback;
  const gmc_evaluator *evaluator = NULL;
  callback.struct_size = sizeof callback;
  callback.user_data = &state;
  callback.evaluate = scripted_contacts;
  callback.destroy = NULL;
  CHECK_OK(gmc_evaluator_new_contact_callback(&callback, NULL, &evaluator));
  check_bad_evaluation(evaluator, &state, FAIL, "returned -3");
  check_bad_evaluation(evaluator, &state, OVERCLAIM, "reported 65 contacts in a buffer of 64");
  check_bad_evaluation(evaluator, &state, ABSURD_ROOM, "asked for room for 18446744073709551615 contacts");
  check_bad_evaluation(evaluator, &state, ALWAYS_TOO_SMALL, "asked for room");
  check_bad_evaluation(evaluator, &state, POINT_NAN, "contact 2");
  check_bad_evaluation(evaluator, &state, NORMAL_NAN, "contact 1 has a NaN");
  check_bad_evaluation(evaluator, &state, POINT_INFINITE, "contact 3");
  check_bad_evaluation(evaluator, &state, NORMAL_ZERO, "contact 0: normal has length 0");
  check_bad_evaluation(evaluator, &state, NORMAL_LONG, "contact 0: normal has length 2");
  check_bad_evaluation(evaluator, &state, LONE_NAN_CONTACT, "contact 0");
  gmc_evaluator_free(evaluator);
}

/* ---- Log densities ---- */

static int32_t scripted_log_density(void *user_data, const double *x, size_t dim, double *log_density) {
  (void)dim;
  return scripted_value(current((script *)user_data), -0.5 * x[0] * x[0], log_density);
}

static void bad_log_densities(void) {
  script state = {BEHAVE, 0, 0};
  gmc_log_density target;
  gmc_sampler_options options;
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  const double start[1] = {0.5};
  target.struct_size = sizeof target;
  target.user_data = &state;
  target.evaluate = scripted_log_density;
  target.destroy = NULL;
  CHECK_OK(gmc_sampler_options_default(&options));
  options.algorithm = GMC_ALGORITHM_RANDOM_WALK;
  options.burn_in = 3;

  misbehave(&state, FAIL, 0);
  CHECK_STATUS(gmc_sampler_new_euclidean(1, start, &target, &options, &sampler), GMC_STATUS_CALLBACK_FAILED,
               "returned 7");
  misbehave(&state, VALUE_NAN, 0);
  CHECK_STATUS(gmc_sampler_new_euclidean(1, start, &target, &options, &sampler), GMC_STATUS_CALLBACK_FAILED, "NaN");
  CHECK(sampler == NULL);
  misbehave(&state, BEHAVE, 0);
  CHECK_OK(gmc_sampler_new_euclidean(1, start, &target, &options, &sampler));
  misbehave(&state, FAIL, 1);
  CHECK_REFUSED(gmc_sampler_run(sampler, 10, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "returned 7",
                (misbehave(&state, BEHAVE, 0), sampler_works(sampler)));
  misbehave(&state, VALUE_NAN, 2);
  CHECK_REFUSED(gmc_sampler_run(sampler, 10, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "NaN",
                (misbehave(&state, BEHAVE, 0), sampler_works(sampler)));
  misbehave(&state, VALUE_INFINITE, 2);
  CHECK_REFUSED(gmc_sampler_run(sampler, 10, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "inf",
                (misbehave(&state, BEHAVE, 0), sampler_works(sampler)));
  /* -inf is outside the support, not an error; an absurd run ends at the callback's failure. */
  misbehave(&state, VALUE_MINUS_INFINITE, 0);
  CHECK_OK(gmc_sampler_run(sampler, 5, NULL, NULL));
  misbehave(&state, FAIL, 20);
  stats.struct_size = sizeof stats;
  CHECK_REFUSED(gmc_sampler_run(sampler, SIZE_MAX, NULL, &stats), GMC_STATUS_CALLBACK_FAILED, "returned 7",
                (misbehave(&state, BEHAVE, 0), sampler_works(sampler)));
  CHECK(stats.run_iterations == 20);
  gmc_sampler_free(sampler);
}

int main(void) {
  bad_quality_callbacks();
  bad_contact_callbacks();
  bad_log_densities();
  return gmc_check_finish("test_bad_callbacks");
}

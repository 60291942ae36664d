/* The grasp learner through the C API, over a quality callback with two grasp regions (fast
 * enough for valgrind): runs, continuation equal to one run, cancellation from the progress
 * callback, a failing callback (CALLBACK_FAILED, chain kept, run continued), copying grasps
 * and the chain (BUFFER_TOO_SMALL), the statistics, bad options and NULL arguments; graspmc's
 * default learner (chains at every demonstration, the exploration); and the bundled gripper
 * and objects. */
#include <stddef.h>
#include <stdint.h>

#include "gmc_check.h"
#include "gmc_fixtures.h"

/* Two regions of valid grasps: within 2 cm and 0.3 rad of two poses. */
static const gmc_pose HANDLES[2] = {
    {{0.05, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}},
    {{-0.05, 0.02, 0.08}, {0.8775825618903728, 0.0, 0.479425538604203, 0.0}},
};

typedef struct quality_state {
  long calls;
  long fail_at; /* the call that fails with code 42; -1 = never */
  int destroyed;
} quality_state;

static double region_quality(const gmc_pose *grasp, const gmc_pose *handle) {
  double offset = 0.0, dot = 0.0, turn;
  int k;
  for (k = 0; k < 3; k++) offset += pow((grasp->position[k] - handle->position[k]) / 0.02, 2.0);
  for (k = 0; k < 4; k++) dot += grasp->orientation[k] * handle->orientation[k];
  turn = 2.0 * acos(fmin(1.0, fabs(dot))) / 0.3;
  return fmax(0.0, 1.0 - offset - turn * turn);
}

/* The quality of both regions: the better of the two. */
static double two_region_quality(const gmc_pose *grasp) {
  return fmax(region_quality(grasp, &HANDLES[0]), region_quality(grasp, &HANDLES[1]));
}

static int32_t two_regions(void *user_data, const gmc_pose *grasp, double *quality) {
  quality_state *state = (quality_state *)user_data;
  if (state->calls++ == state->fail_at) return 42;
  *quality = two_region_quality(grasp);
  return 0;
}

static void count_destroy(void *user_data) { ((quality_state *)user_data)->destroyed++; }

static const gmc_evaluator *make_evaluator(quality_state *state) {
  return gmc_fixture_quality_evaluator(two_regions, state, count_destroy);
}

/* Demonstrations a few millimetres from the region centres. */
static void demonstrations(gmc_pose out[4]) {
  int i;
  for (i = 0; i < 4; i++) {
    out[i] = HANDLES[i % 2];
    out[i].position[0] += 0.001 * (i + 2) * (i % 2 ? -1.0 : 1.0);
  }
}

static gmc_learner_options small_options(uint64_t seed) {
  gmc_learner_options options;
  CHECK_OK(gmc_learner_options_default(&options));
  options.seed = seed;
  options.sketch_seed = seed;
  options.sketch_size = 200;
  options.dart_radius = 2.5;
  return options;
}

static gmc_learner *make_learner(const gmc_evaluator *evaluator, const gmc_learner_options *options) {
  gmc_pose demos[4];
  gmc_learner *learner = NULL;
  demonstrations(demos);
  CHECK_OK(gmc_learner_new(evaluator, demos, 4, options, &learner));
  return learner;
}

#define ITERATIONS 400

static gmc_chain_sample whole[ITERATIONS], parts[ITERATIONS];
static gmc_learned_grasp grasps[ITERATIONS];

typedef struct progress_log {
  int calls;
  uint64_t stop_at; /* samples_done that cancels; 0 = never */
  gmc_learner_progress last;
} progress_log;

static int32_t record_progress(void *user_data, const gmc_learner_progress *progress) {
  progress_log *log = (progress_log *)user_data;
  log->calls++;
  log->last = *progress;
  return log->stop_at != 0 && progress->samples_done == log->stop_at ? 9 : 0;
}

static void runs_continue_and_cancel(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options = small_options(3);
  gmc_learner *one = make_learner(evaluator, &options), *two = make_learner(evaluator, &options);
  progress_log log = {0, 150, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  size_t count = 0, i;
  gmc_learner_statistics stats;

  CHECK_OK(gmc_learner_run(one, ITERATIONS, NULL, NULL));
  CHECK_OK(gmc_learner_chain(one, whole, ITERATIONS, &count));
  CHECK(count == ITERATIONS);

  /* Cancelled after 150 samples, then continued: the chain of one run. */
  CHECK_STATUS(gmc_learner_run(two, ITERATIONS, record_progress, &log), GMC_STATUS_CANCELLED, "returned 9");
  CHECK(log.calls == 100 + 150);
  CHECK(log.last.struct_size == sizeof(gmc_learner_progress));
  CHECK(log.last.burn_in_done == 100 && log.last.burn_in == 100);
  CHECK(log.last.samples_done == 150 && log.last.samples_planned == ITERATIONS);
  log.stop_at = 0;
  CHECK_OK(gmc_learner_run(two, ITERATIONS - 150, record_progress, &log));
  CHECK_OK(gmc_learner_chain(two, parts, ITERATIONS, &count));
  CHECK(count == ITERATIONS);
  CHECK(memcmp(whole, parts, sizeof whole) == 0);

  /* Every state of the chain is a valid grasp with the callback's quality. */
  for (i = 0; i < ITERATIONS; i++) {
    double quality = two_region_quality(&whole[i].pose);
    CHECK(whole[i].quality > 0.0 && whole[i].quality == quality);
  }

  /* Grasps: asking for the count, too small a buffer, then all of them. */
  CHECK_STATUS(gmc_learner_grasps(one, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "needed");
  CHECK(count > 30 && count <= ITERATIONS);
  CHECK_STATUS(gmc_learner_grasps(one, grasps, count - 1, &count), GMC_STATUS_BUFFER_TOO_SMALL, "needed");
  CHECK_OK(gmc_learner_grasps(one, grasps, ITERATIONS, &count));
  {
    uint64_t visits = 0;
    for (i = 0; i < count; i++) visits += grasps[i].visits;
    CHECK(visits == ITERATIONS);
    CHECK(grasps[0].first_iteration == 0);
  }

  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  {
    /* The read-only calls take the learner const. */
    const gmc_learner *reader = one;
    CHECK_OK(gmc_learner_stats(reader, &stats));
    CHECK_STATUS(gmc_learner_chain(reader, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "holds 0 samples");
    CHECK(count == ITERATIONS);
    CHECK_STATUS(gmc_learner_grasps(reader, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "holds 0 grasps");
    CHECK(count == stats.distinct_grasps);
  }
  CHECK(stats.iterations == ITERATIONS && stats.burn_in_iterations == 100);
  CHECK(stats.distinct_grasps == count);
  CHECK(stats.local_proposals + stats.darts_attempted == ITERATIONS);
  CHECK(stats.darts_accepted > 0);
  CHECK(stats.sketch_points == 200 && stats.sketch_valid == 0 && stats.sketch_evaluations >= 200);
  CHECK(stats.valid_demonstrations == 4 && stats.evaluations_failed == 0);
  CHECK(stats.evaluations_collision == 0 && stats.evaluations_no_contact == 0);
  CHECK(stats.grasp_spread > 0.0 && stats.kernel_width > 0.0 && stats.proposal_scale > 0.0);
  CHECK(stats.evaluating_seconds <= stats.elapsed_seconds);

  gmc_learner_free(one);
  gmc_learner_free(two);
  /* The learners held the evaluator: it goes, and the callback's destroy runs, only now. */
  CHECK(state.destroyed == 0);
  gmc_evaluator_free(evaluator);
  CHECK(state.destroyed == 1);
}

static void a_failing_callback_keeps_the_chain(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options = small_options(5);
  gmc_learner *learner = make_learner(evaluator, &options);
  size_t kept = 0, count = 0;
  gmc_evaluator_free(evaluator); /* the learner keeps it alive */
  CHECK(state.destroyed == 0);
  CHECK_OK(gmc_learner_run(learner, 50, NULL, NULL));
  state.fail_at = state.calls + 3;
  CHECK_STATUS(gmc_learner_run(learner, 500, NULL, NULL), GMC_STATUS_CALLBACK_FAILED, "42");
  CHECK_STATUS(gmc_learner_chain(learner, NULL, 0, &kept), GMC_STATUS_BUFFER_TOO_SMALL, "needed");
  CHECK(kept >= 50 && kept < 550);
  CHECK_OK(gmc_learner_run(learner, 100, NULL, NULL));
  CHECK_STATUS(gmc_learner_chain(learner, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "needed");
  CHECK(count == kept + 100);
  gmc_learner_free(learner);
  CHECK(state.destroyed == 1);
}

static void bad_arguments(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_pose demos[4];
  gmc_learner_options options = small_options(1);
  gmc_learner *learner = NULL;
  gmc_learner_statistics stats;
  size_t count = 0;
  demonstrations(demos);

  CHECK_STATUS(gmc_learner_options_default(NULL), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_learner_new(NULL, demos, 4, &options, &learner), GMC_STATUS_NULL_POINTER, "evaluator");
  CHECK_STATUS(gmc_learner_new(evaluator, NULL, 4, &options, &learner), GMC_STATUS_NULL_POINTER, "demonstrations");
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, NULL), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 0, &options, &learner), GMC_STATUS_INVALID_ARGUMENT, "count");
  demos[2].position[1] = NAN;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "demonstrations[2]");
  demonstrations(demos);
  options.bias = 7;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT, "options.bias");
  options = small_options(1);
  options.algorithm = 9;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "options.algorithm");
  options = small_options(1);
  options.translation_weight = -1.0;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "options.translation_weight");
  options = small_options(1);
  options.dart_probability = NAN;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "options.dart_probability");
  options = small_options(1);
  options.struct_size = 8;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT, "options");
  CHECK(learner == NULL);
  CHECK(state.calls == 0); /* every refusal came before any evaluation */

  CHECK_STATUS(gmc_learner_run(NULL, 10, NULL, NULL), GMC_STATUS_NULL_POINTER, "`learner`");
  CHECK_STATUS(gmc_learner_grasps(NULL, NULL, 0, &count), GMC_STATUS_NULL_POINTER, "`learner`");
  CHECK_STATUS(gmc_learner_chain(NULL, NULL, 0, &count), GMC_STATUS_NULL_POINTER, "`learner`");
  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK_STATUS(gmc_learner_stats(NULL, &stats), GMC_STATUS_NULL_POINTER, "`learner`");
  options = small_options(1);
  learner = make_learner(evaluator, &options);
  CHECK_STATUS(gmc_learner_stats(learner, NULL), GMC_STATUS_NULL_POINTER, "out");
  stats.struct_size = 4;
  CHECK_STATUS(gmc_learner_stats(learner, &stats), GMC_STATUS_INVALID_ARGUMENT, "out");
  CHECK_STATUS(gmc_learner_grasps(learner, NULL, 3, &count), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_learner_grasps(learner, grasps, 3, NULL), GMC_STATUS_NULL_POINTER, "out_count");
  gmc_learner_free(learner);
  gmc_learner_free(NULL);
  gmc_evaluator_free(evaluator);
}

static void bundled_assets(void) {
  const gmc_gripper *gripper = NULL;
  const gmc_object *object = NULL;
  gmc_object_info info;
  CHECK_OK(gmc_gripper_new_bundled(&gripper));
  CHECK_OK(gmc_object_new_bundled("plate", NULL, &object));
  memset(&info, 0, sizeof info);
  CHECK_OK(gmc_object_properties(object, &info));
  CHECK(info.triangle_count > 1000 && info.bounds_max[2] > 0.015 && info.bounds_max[2] < 0.025);
  CHECK_STATUS(gmc_object_new_bundled("teapot", NULL, &object), GMC_STATUS_INVALID_ARGUMENT, "pitcher, pan, plate");
  CHECK_STATUS(gmc_object_new_bundled(NULL, NULL, &object), GMC_STATUS_NULL_POINTER, "name");
  CHECK_STATUS(gmc_gripper_new_bundled(NULL), GMC_STATUS_NULL_POINTER, "out");
  gmc_object_free(object);
  gmc_gripper_free(gripper);
}

/* Each evaluation counted once: the callback's calls are the learner's evaluations and the
 * sketch's; the counts by verdict sum to the total; the times nest. */
static void statistics_add_up(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options = small_options(5);
  gmc_learner *learner = make_learner(evaluator, &options);
  gmc_learner_statistics stats;
  CHECK_OK(gmc_learner_run(learner, 100, NULL, NULL));
  CHECK_OK(gmc_learner_run(learner, 50, NULL, NULL));
  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_learner_stats(learner, &stats));
  CHECK(stats.evaluations_valid + stats.evaluations_collision + stats.evaluations_no_contact +
            stats.evaluations_no_force_closure + stats.evaluations_unscored + stats.evaluations_failed ==
        stats.evaluations);
  CHECK((uint64_t)state.calls == stats.evaluations + stats.sketch_evaluations);
  CHECK(stats.evaluations > 150 && stats.sketch_evaluations >= 200);
  CHECK(stats.evaluating_seconds <= stats.elapsed_seconds);
  CHECK(stats.sketch_evaluating_seconds <= stats.sketch_seconds);
  gmc_learner_free(learner);
  gmc_evaluator_free(evaluator);
}

/* Everything counted: every call of the callback is a demonstration's evaluation or a spent
 * one; the found grasps are the distinct valid poses evaluated, numbered by the evaluations
 * spent, sketch first; the progress reports both counts. */
static gmc_found_grasp found[8192];

static void found_grasps_and_spent_evaluations(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options = small_options(8);
  gmc_learner *learner = make_learner(evaluator, &options);
  progress_log log = {0, 0, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}};
  gmc_learner_statistics stats;
  size_t count = 0, i;
  CHECK_OK(gmc_learner_run(learner, 300, record_progress, &log));
  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_learner_stats(learner, &stats));
  /* The demonstrations: once by the learner, once by the sketch's walk. */
  CHECK(stats.demonstration_evaluations == 8);
  CHECK((uint64_t)state.calls == stats.evaluations_spent + stats.demonstration_evaluations);
  CHECK(stats.evaluations_spent == stats.sketch_evaluations - 4 + stats.evaluations - 4);
  CHECK(log.last.evaluations_spent == stats.evaluations_spent && log.last.found_grasps == stats.found_grasps);

  CHECK_STATUS(gmc_learner_found_grasps(learner, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "found grasps");
  CHECK(count == stats.found_grasps && count > stats.distinct_grasps && count <= 8192);
  CHECK_STATUS(gmc_learner_found_grasps(learner, found, count - 1, &count), GMC_STATUS_BUFFER_TOO_SMALL, "needed");
  CHECK(found[0].evaluation == 0); /* nothing copied */
  CHECK_OK(gmc_learner_found_grasps(learner, found, 8192, &count));
  CHECK(found[0].phase == GMC_LEARNER_PHASE_SKETCH);
  CHECK(found[count - 1].phase == GMC_LEARNER_PHASE_SAMPLING);
  for (i = 0; i < count; i++) {
    double quality = two_region_quality(&found[i].pose);
    CHECK(found[i].quality > 0.0 && found[i].quality == quality);
    CHECK(found[i].evaluation >= 1 && found[i].evaluation <= stats.evaluations_spent);
    if (i > 0) CHECK(found[i].evaluation > found[i - 1].evaluation && found[i].phase >= found[i - 1].phase);
  }
  CHECK_STATUS(gmc_learner_found_grasps(NULL, NULL, 0, &count), GMC_STATUS_NULL_POINTER, "`learner`");
  CHECK_STATUS(gmc_learner_found_grasps(learner, NULL, 3, &count), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_learner_found_grasps(learner, found, 3, NULL), GMC_STATUS_NULL_POINTER, "out_count");
  gmc_learner_free(learner);
  gmc_evaluator_free(evaluator);
}

typedef struct sketch_log {
  int calls;
  uint64_t stop_at; /* sketch_points that cancels; 0 = never */
  int phases_ok;
  gmc_learner_progress last;
} sketch_log;

static int32_t record_sketch(void *user_data, const gmc_learner_progress *progress) {
  sketch_log *log = (sketch_log *)user_data;
  log->calls++;
  if (progress->phase != GMC_LEARNER_PHASE_SKETCH || progress->sketch_size != 200) log->phases_ok = 0;
  log->last = *progress;
  return log->stop_at != 0 && progress->sketch_points == log->stop_at ? 5 : 0;
}

/* gmc_learner_new_with_progress reports the sketch's drawing and can be cancelled; a learner
 * from demonstrations that are all invalid is refused with their verdicts. */
static void sketch_progress_and_invalid_demonstrations(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options = small_options(6);
  gmc_learner *learner = NULL;
  gmc_pose demos[4];
  sketch_log log;
  int i;
  demonstrations(demos);
  memset(&log, 0, sizeof log);
  log.phases_ok = 1;
  CHECK_OK(gmc_learner_new_with_progress(evaluator, demos, 4, &options, record_sketch, &log, &learner));
  CHECK(log.phases_ok && log.calls > 0 && log.last.sketch_points == 200);
  CHECK(log.last.sketch_max_evaluations == options.sketch_max_evaluations);
  CHECK(log.last.struct_size == sizeof(gmc_learner_progress));
  gmc_learner_free(learner);

  memset(&log, 0, sizeof log);
  log.phases_ok = 1;
  log.stop_at = 50;
  learner = NULL;
  CHECK_STATUS(gmc_learner_new_with_progress(evaluator, demos, 4, &options, record_sketch, &log, &learner),
               GMC_STATUS_CANCELLED, "returned 5");
  CHECK(learner == NULL && log.last.sketch_points == 50);

  for (i = 0; i < 4; i++) demos[i].position[0] += 1.0;
  state.calls = 0;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &options, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "none of the 4 is a valid grasp");
  CHECK(strstr(gmc_check_last_error(), "4 no force closure") != NULL);
  CHECK(learner == NULL && state.calls == 4);
  gmc_evaluator_free(evaluator);
}

static gmc_chain_sample explored_chain[ITERATIONS], plain_chain[ITERATIONS];
static gmc_found_grasp explored[16384];

/* graspmc's default learner from C: a chain at each valid demonstration and the exploration
 * beside them, whose finds are valid found grasps of their own phase and change no chain; a
 * struct of the first layout gets the paper's values for the fields it lacks; bad values are
 * refused by field. */
static void graspmc_default_learner(void) {
  quality_state state = {0, -1, 0};
  const gmc_evaluator *evaluator = make_evaluator(&state);
  gmc_learner_options options, plain;
  gmc_learner *learner, *without;
  gmc_learner_statistics stats;
  size_t count = 0, plain_count = 0, found_count = 0, i, exploring = 0;
  gmc_pose demos[4];
  gmc_learner *refused = NULL;

  CHECK_OK(gmc_learner_options_graspmc(&options));
  CHECK(options.struct_size == sizeof(gmc_learner_options));
  CHECK(options.chains == GMC_CHAINS_EACH_VALID_DEMONSTRATION && options.exploration_proposals > 0);
  CHECK(options.algorithm == GMC_ALGORITHM_RANDOM_WALK && options.dart_probability == 0.0);
  CHECK_OK(gmc_learner_options_default(&plain));
  CHECK(plain.chains == GMC_CHAINS_BEST_DEMONSTRATION && plain.exploration_proposals == 0);
  CHECK_STATUS(gmc_learner_options_graspmc(NULL), GMC_STATUS_NULL_POINTER, "out");

  options.seed = 11;
  learner = make_learner(evaluator, &options);
  CHECK_OK(gmc_learner_run(learner, 100, NULL, NULL));
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_learner_stats(learner, &stats));
  CHECK_OK(gmc_learner_found_grasps(learner, explored, 16384, &found_count));
  CHECK(found_count == stats.found_grasps && found_count > stats.distinct_grasps);
  for (i = 0; i < found_count; i++) {
    double quality = two_region_quality(&explored[i].pose);
    CHECK(explored[i].quality > 0.0 && explored[i].quality == quality);
    CHECK(explored[i].evaluation >= 1 && explored[i].evaluation <= stats.evaluations_spent);
    if (explored[i].phase == GMC_LEARNER_PHASE_EXPLORATION) exploring++;
  }
  CHECK(exploring > 0 && exploring < found_count);
  CHECK(stats.sketch_evaluations == 0);

  /* The same chains without the exploration. */
  plain = options;
  plain.exploration_proposals = 0;
  without = make_learner(evaluator, &plain);
  CHECK_OK(gmc_learner_run(without, 100, NULL, NULL));
  CHECK_OK(gmc_learner_chain(learner, explored_chain, ITERATIONS, &count));
  CHECK_OK(gmc_learner_chain(without, plain_chain, ITERATIONS, &plain_count));
  CHECK(count == plain_count && count >= 100);
  CHECK(memcmp(explored_chain, plain_chain, count * sizeof explored_chain[0]) == 0);
  gmc_learner_free(without);
  gmc_learner_free(learner);

  /* A caller of the first layout: chains and exploration as the paper's (one chain, none). */
  plain = options;
  plain.struct_size = (uint32_t)(offsetof(gmc_learner_options, sketch_seed) + sizeof(uint64_t));
  learner = make_learner(evaluator, &plain);
  plain = options;
  plain.chains = GMC_CHAINS_BEST_DEMONSTRATION;
  plain.exploration_proposals = 0;
  without = make_learner(evaluator, &plain);
  CHECK_OK(gmc_learner_run(learner, 50, NULL, NULL));
  CHECK_OK(gmc_learner_run(without, 50, NULL, NULL));
  CHECK_OK(gmc_learner_chain(learner, explored_chain, ITERATIONS, &count));
  CHECK_OK(gmc_learner_chain(without, plain_chain, ITERATIONS, &plain_count));
  CHECK(count == 50 && plain_count == 50);
  CHECK(memcmp(explored_chain, plain_chain, count * sizeof explored_chain[0]) == 0);
  gmc_learner_free(without);
  gmc_learner_free(learner);

  demonstrations(demos);
  plain = options;
  plain.chains = 7;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &plain, &refused), GMC_STATUS_INVALID_ARGUMENT, "options.chains");
  plain = options;
  plain.exploration_tournament = 0;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &plain, &refused), GMC_STATUS_INVALID_ARGUMENT,
               "options.exploration_tournament");
  plain = options;
  plain.exploration_position_step = -1.0;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &plain, &refused), GMC_STATUS_INVALID_ARGUMENT,
               "options.exploration_position_step");
  plain = options;
  plain.exploration_candidates = 0;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &plain, &refused), GMC_STATUS_INVALID_ARGUMENT,
               "options.exploration_candidates");
  plain = options;
  plain.exploration_relative_probability = 1.5;
  CHECK_STATUS(gmc_learner_new(evaluator, demos, 4, &plain, &refused), GMC_STATUS_INVALID_ARGUMENT,
               "options.exploration_relative_probability");
  CHECK(refused == NULL);
  gmc_evaluator_free(evaluator);
}

int main(void) {
  runs_continue_and_cancel();
  statistics_add_up();
  found_grasps_and_spent_evaluations();
  sketch_progress_and_invalid_demonstrations();
  graspmc_default_learner();
  a_failing_callback_keeps_the_chain();
  bad_arguments();
  bundled_assets();
  return gmc_check_finish("test_learner");
}

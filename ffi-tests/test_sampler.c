/* The sampler through the C API: a Gaussian target's moments, darting between two modes,
 * reproducibility, failing and NaN callbacks (samples kept, the chain continued), `destroy`
 * called exactly once, NULL arguments and bad options. */
#include <stdint.h>

#include "gmc_check.h"

/* The target's state: how often it was called and destroyed, and when it should fail. */
typedef struct target_state {
  int evaluations;
  int destroyed;
  int fail_at;        /* evaluation number that fails, 0 = never */
  int fail_with_nan;  /* fail by returning NaN instead of a code */
} target_state;

/* A correlated 2D Gaussian: mean (1, -2), covariance [[1, 0.5], [0.5, 2]]. */
static int32_t gaussian(void *user_data, const double *x, size_t dim, double *log_density) {
  target_state *state = (target_state *)user_data;
  /* The inverse covariance: [[2, -0.5], [-0.5, 1]] / 1.75. */
  const double a = x[0] - 1.0, b = x[1] + 2.0;
  state->evaluations++;
  if (dim != 2) return 99;
  if (state->fail_at != 0 && state->evaluations == state->fail_at) {
    if (!state->fail_with_nan) return 7;
    *log_density = NAN;
    return 0;
  }
  *log_density = -0.5 * (2.0 * a * a - 1.0 * a * b + b * b) / 1.75;
  return 0;
}

/* A 1D mixture 0.3 N(-5, 1) + 0.7 N(5, 1). */
static int32_t two_modes(void *user_data, const double *x, size_t dim, double *log_density) {
  (void)user_data;
  (void)dim;
  *log_density = log(0.3 * exp(-0.5 * (x[0] + 5.0) * (x[0] + 5.0)) + 0.7 * exp(-0.5 * (x[0] - 5.0) * (x[0] - 5.0)));
  return 0;
}

static void count_destroy(void *user_data) { ((target_state *)user_data)->destroyed++; }

static gmc_log_density make_target(target_state *state, int32_t (*evaluate)(void *, const double *, size_t, double *)) {
  gmc_log_density target;
  target.struct_size = sizeof target;
  target.user_data = state;
  target.evaluate = evaluate;
  target.destroy = count_destroy;
  return target;
}

static gmc_sampler_options options_with(uint32_t algorithm, uint64_t seed, size_t burn_in) {
  gmc_sampler_options options;
  CHECK_OK(gmc_sampler_options_default(&options));
  options.algorithm = algorithm;
  options.seed = seed;
  options.burn_in = burn_in;
  return options;
}

#define ITERATIONS 20000

static double samples[ITERATIONS * 2];

static void gaussian_moments(uint32_t algorithm) {
  target_state state = {0, 0, 0, 0};
  gmc_log_density target = make_target(&state, gaussian);
  gmc_sampler_options options = options_with(algorithm, 11, 1000);
  const double start[2] = {0.0, 0.0};
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  double mean[2] = {0.0, 0.0}, covariance[3] = {0.0, 0.0, 0.0};
  int i;
  options.learn_scale = true;
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler));
  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_sampler_run(sampler, ITERATIONS, samples, &stats));
  for (i = 0; i < ITERATIONS; i++) {
    mean[0] += samples[2 * i] / ITERATIONS;
    mean[1] += samples[2 * i + 1] / ITERATIONS;
  }
  for (i = 0; i < ITERATIONS; i++) {
    const double a = samples[2 * i] - mean[0], b = samples[2 * i + 1] - mean[1];
    covariance[0] += a * a / ITERATIONS;
    covariance[1] += a * b / ITERATIONS;
    covariance[2] += b * b / ITERATIONS;
  }
  /* About four standard errors at an effective sample size of 1000. */
  CHECK_NEAR(mean[0], 1.0, 0.15);
  CHECK_NEAR(mean[1], -2.0, 0.2);
  CHECK_NEAR(covariance[0], 1.0, 0.25);
  CHECK_NEAR(covariance[1], 0.5, 0.25);
  CHECK_NEAR(covariance[2], 2.0, 0.45);
  CHECK(stats.struct_size == sizeof stats);
  CHECK(stats.burn_in_iterations == 1000);
  CHECK(stats.iterations == ITERATIONS && stats.run_iterations == ITERATIONS);
  CHECK(stats.local_proposals == ITERATIONS && stats.darts_attempted == 0);
  CHECK(stats.local_accepted > ITERATIONS / 10 && stats.local_accepted < ITERATIONS);
  CHECK(stats.target_evaluations == 1 + 1000 + ITERATIONS);
  CHECK(stats.target_evaluations == (uint64_t)state.evaluations);
  CHECK(stats.proposal_scale > 0.0 && stats.elapsed_seconds > 0.0);
  CHECK(algorithm == GMC_ALGORITHM_KAMELEON ? stats.kernel_width > 0.0 : stats.kernel_width == 0.0);
  CHECK(state.destroyed == 0);
  gmc_sampler_free(sampler);
  CHECK(state.destroyed == 1);
}

static void darting_between_two_modes(const double *covariances) {
  const double modes[2] = {-5.0, 5.0};
  const double start[1] = {-5.0};
  gmc_log_density target = make_target(NULL, two_modes);
  gmc_sampler_options options = options_with(GMC_ALGORITHM_RANDOM_WALK, 12, 2000);
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  double upper = 0.0;
  int i;
  target.destroy = NULL;
  options.dart_probability = 0.3;
  options.dart_radius = 2.0;
  options.dart_modes = modes;
  options.dart_mode_count = 2;
  options.dart_covariances = covariances;
  CHECK_OK(gmc_sampler_new_euclidean(1, start, &target, &options, &sampler));
  stats.struct_size = sizeof stats;
  CHECK_OK(gmc_sampler_run(sampler, ITERATIONS, samples, &stats));
  for (i = 0; i < ITERATIONS; i++) upper += samples[i] > 0.0 ? 1.0 / ITERATIONS : 0.0;
  CHECK_NEAR(upper, 0.7, 0.05);
  CHECK(stats.darts_attempted > ITERATIONS / 5 && stats.darts_accepted > 1000);
  CHECK(stats.darts_outside_regions > 0 && stats.darts_outside_regions < stats.darts_attempted);
  gmc_sampler_free(sampler);
}

static void same_seed_same_chain(void) {
  target_state state = {0, 0, 0, 0};
  gmc_log_density target = make_target(&state, gaussian);
  gmc_sampler_options options = options_with(GMC_ALGORITHM_KAMELEON, 13, 100);
  const double start[2] = {0.5, 0.5};
  double first[200], second[200];
  gmc_sampler *a = NULL, *b = NULL;
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, &options, &a));
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, &options, &b));
  CHECK_OK(gmc_sampler_run(a, 100, first, NULL));
  /* In two runs; the stats may be left out. */
  CHECK_OK(gmc_sampler_run(b, 40, second, NULL));
  CHECK_OK(gmc_sampler_run(b, 60, second + 80, NULL));
  CHECK(memcmp(first, second, sizeof first) == 0);
  gmc_sampler_free(a);
  gmc_sampler_free(b);
  CHECK(state.destroyed == 2);
}

static void failing_callback(int with_nan) {
  target_state state = {0, 0, 300, with_nan};
  gmc_log_density target = make_target(&state, gaussian);
  gmc_sampler_options options = options_with(GMC_ALGORITHM_KAMELEON, 14, 100);
  const double start[2] = {0.0, 0.0};
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  size_t i;
  for (i = 0; i < 2 * 1000; i++) samples[i] = 12345.0;
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler));
  stats.struct_size = sizeof stats;
  /* Evaluation 300: the start, 100 burn-in iterations, then sampling iteration 199. */
  CHECK_STATUS(gmc_sampler_run(sampler, 1000, samples, &stats), GMC_STATUS_CALLBACK_FAILED,
               with_nan ? "the log density is NaN" : "the log-density callback returned 7");
  CHECK(strstr(gmc_check_last_error(), "in iteration 199 after burn-in") != NULL);
  CHECK(stats.run_iterations == 198 && stats.iterations == 198 && stats.burn_in_iterations == 100);
  CHECK(samples[2 * 197] != 12345.0 && samples[2 * 198] == 12345.0);
  /* The chain goes on from its last state. */
  CHECK_OK(gmc_sampler_run(sampler, 2, samples, &stats));
  CHECK(stats.run_iterations == 2 && stats.iterations == 200);
  CHECK(state.destroyed == 0);
  gmc_sampler_free(sampler);
  CHECK(state.destroyed == 1);
}

static void callback_failing_at_the_start(void) {
  target_state state = {0, 0, 1, 0};
  gmc_log_density target = make_target(&state, gaussian);
  const double start[2] = {0.0, 0.0};
  gmc_sampler *sampler = (gmc_sampler *)&state; /* must stay as it is */
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, NULL, &sampler), GMC_STATUS_CALLBACK_FAILED,
               "at the start point");
  CHECK(sampler == (gmc_sampler *)&state);
  CHECK(state.destroyed == 0);
}

static void null_arguments(void) {
  target_state state = {0, 0, 0, 0};
  gmc_log_density target = make_target(&state, gaussian);
  gmc_log_density no_function = target;
  const double start[2] = {0.0, 0.0};
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  no_function.evaluate = NULL;
  CHECK_STATUS(gmc_sampler_options_default(NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_sampler_new_euclidean(2, NULL, &target, NULL, &sampler), GMC_STATUS_NULL_POINTER,
               "`start` is NULL");
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, NULL, NULL, &sampler), GMC_STATUS_NULL_POINTER,
               "`target` is NULL");
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &no_function, NULL, &sampler), GMC_STATUS_NULL_POINTER,
               "`target.evaluate` is NULL");
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, NULL, NULL), GMC_STATUS_NULL_POINTER,
               "`out` is NULL");
  CHECK(sampler == NULL);
  stats.struct_size = sizeof stats;
  CHECK_STATUS(gmc_sampler_run(NULL, 10, NULL, &stats), GMC_STATUS_NULL_POINTER, "`sampler` is NULL");
  gmc_sampler_free(NULL);
  CHECK(state.evaluations == 0 && state.destroyed == 0);
}

static void bad_options(void) {
  target_state state = {0, 0, 0, 0};
  gmc_log_density target = make_target(&state, gaussian);
  const double start[2] = {0.0, 0.0};
  const double nan_start[2] = {0.0, NAN};
  const double mode[2] = {0.0, 0.0};
  gmc_sampler_options options;
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;

  options = options_with(7, 0, 10);
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `options.algorithm`: unknown value 7");
  options = options_with(GMC_ALGORITHM_KAMELEON, 0, 10);
  options.struct_size = 8;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `options`: struct_size 8 is smaller");
  options = options_with(GMC_ALGORITHM_KAMELEON, 0, 10);
  CHECK_STATUS(gmc_sampler_new_euclidean(2, nan_start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `start`: element 1 is NaN");
  CHECK_STATUS(gmc_sampler_new_euclidean(0, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `dim`");
  options.noise = 0.0;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `options.noise`");
  options = options_with(GMC_ALGORITHM_KAMELEON, 0, 10);
  options.dart_probability = 0.5;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `options.dart_modes`: darting needs at least one mode");
  options.dart_mode_count = 1;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_NULL_POINTER,
               "`options.dart_modes` is NULL");
  options.dart_modes = mode;
  options.dart_radius = -1.0;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, &options, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `options.dart_radius`");
  target.struct_size = 4;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, start, &target, NULL, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "argument `target`: struct_size 4 is smaller");
  /* No failed creation evaluated or destroyed anything, nor wrote *out. */
  CHECK(sampler == NULL && state.destroyed == 0);
  target.struct_size = sizeof target;
  CHECK_OK(gmc_sampler_new_euclidean(2, start, &target, NULL, &sampler));
  stats.struct_size = 4;
  CHECK_STATUS(gmc_sampler_run(sampler, 10, NULL, &stats), GMC_STATUS_INVALID_ARGUMENT,
               "argument `stats`: struct_size 4 is smaller");
  CHECK(state.evaluations == 1); /* the start only: nothing ran */
  gmc_sampler_free(sampler);
  CHECK(state.destroyed == 1);
}

int main(void) {
  gaussian_moments(GMC_ALGORITHM_KAMELEON);
  gaussian_moments(GMC_ALGORITHM_RANDOM_WALK);
  darting_between_two_modes(NULL);
  {
    const double covariances[2] = {1.0, 1.0};
    darting_between_two_modes(covariances);
  }
  same_seed_same_chain();
  failing_callback(0);
  failing_callback(1);
  callback_failing_at_the_start();
  null_arguments();
  bad_options();
  return gmc_check_finish("test_sampler");
}

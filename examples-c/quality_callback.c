/* A quality function of the caller's own, plugged into graspmc: a simple analytic model of a
 * cylindrical can (radius 3.3 cm, height 12 cm, z up from its base) gripped by a parallel jaw
 * whose fingers close along its y axis and approach along its z axis. A grasp is good when the
 * jaw's closing line passes through the can's axis, horizontal, at a height the fingers can
 * hold; its quality falls off with the distance of the closing line from the axis and with its
 * tilt. graspmc learns grasps from two demonstrations with this function as the target.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "graspmc.h"

/* The can and the model's tolerances. */
typedef struct can_model {
  double radius, height;
  double max_offset; /* m: the closing line may miss the axis by this much */
  double max_tilt;   /* the closing line's largest tilt from horizontal (sine) */
  long calls;
} can_model;

/* Rotates the unit vector `v` by the quaternion (w, x, y, z). */
static void rotate(const double q[4], const double v[3], double out[3]) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double t[3] = {2.0 * (y * v[2] - z * v[1]), 2.0 * (z * v[0] - x * v[2]), 2.0 * (x * v[1] - y * v[0])};
  out[0] = v[0] + w * t[0] + (y * t[2] - z * t[1]);
  out[1] = v[1] + w * t[1] + (z * t[0] - x * t[2]);
  out[2] = v[2] + w * t[2] + (x * t[1] - y * t[0]);
}

/* gmc_quality_callback.evaluate: 0 on success, the quality in `*quality` (0 = no grasp). */
static int32_t can_quality(void *user_data, const gmc_pose *grasp, double *quality) {
  can_model *can = (can_model *)user_data;
  const double y_axis[3] = {0.0, 1.0, 0.0};
  double closing[3], offset, tilt;
  const double *p = grasp->position;
  can->calls++;
  rotate(grasp->orientation, y_axis, closing);
  tilt = fabs(closing[2]);
  /* Distance of the closing line (through p along `closing`) from the can's axis (x = y = 0),
   * measured in the horizontal plane. */
  offset = fabs(p[0] * closing[1] - p[1] * closing[0]) / fmax(1e-12, hypot(closing[0], closing[1]));
  if (p[2] < 0.02 || p[2] > can->height - 0.01 || offset > can->max_offset || tilt > can->max_tilt) {
    *quality = 0.0;
    return 0;
  }
  *quality = (1.0 - offset / can->max_offset) * (1.0 - tilt / can->max_tilt);
  return 0;
}

static void check(gmc_status status, const char *call) {
  char message[512];
  size_t length = 0;
  if (status == GMC_STATUS_OK) return;
  if (gmc_last_error_message(message, sizeof message, &length) != GMC_STATUS_OK) message[0] = '\0';
  fprintf(stderr, "%s failed: %s: %s\n", call, gmc_status_str(status), message);
  exit(EXIT_FAILURE);
}

int main(void) {
  can_model can = {0.033, 0.12, 0.01, 0.3, 0};
  gmc_quality_callback callback;
  const gmc_evaluator *evaluator = NULL;
  gmc_learner_options options;
  gmc_learner *learner = NULL;
  gmc_learner_statistics stats;
  gmc_learned_grasp grasps[2000];
  size_t count = 0, i, valid = 0;
  /* Two side grasps at mid-height: from +x (jaw closing along y) and from +y, turned 90°
   * about z so the jaw closes along x. */
  const gmc_pose demonstrations[2] = {
      {{0.0, 0.0, 0.06}, {1.0, 0.0, 0.0, 0.0}},
      {{0.0, 0.0, 0.07}, {0.7071067811865476, 0.0, 0.0, 0.7071067811865476}},
  };

  callback.struct_size = sizeof callback;
  callback.user_data = &can;
  callback.evaluate = can_quality;
  callback.destroy = NULL; /* `can` lives on this stack frame */
  check(gmc_evaluator_new_quality_callback(&callback, &evaluator), "gmc_evaluator_new_quality_callback");

  check(gmc_learner_options_default(&options), "gmc_learner_options_default");
  options.bias = GMC_BIAS_WEAK;
  options.seed = 7;
  check(gmc_learner_new(evaluator, demonstrations, 2, &options, &learner), "gmc_learner_new");
  check(gmc_learner_run(learner, 1000, NULL, NULL), "gmc_learner_run");
  stats.struct_size = sizeof stats;
  check(gmc_learner_stats(learner, &stats), "gmc_learner_stats");
  check(gmc_learner_grasps(learner, grasps, sizeof grasps / sizeof grasps[0], &count), "gmc_learner_grasps");

  /* Every learned grasp is one the model calls good. */
  for (i = 0; i < count; i++) {
    double quality = 0.0;
    check(can_quality(&can, &grasps[i].pose, &quality) == 0 ? GMC_STATUS_OK : GMC_STATUS_CALLBACK_FAILED,
          "can_quality");
    valid += quality > 0.0 && quality == grasps[i].quality;
  }
  printf("learned %zu grasps of the can, %zu of them confirmed by the model\n", count, valid);
  printf("quality function called %ld times; %llu darts accepted\n", can.calls,
         (unsigned long long)stats.darts_accepted);
  gmc_learner_free(learner);
  gmc_evaluator_free(evaluator);
  return count > 0 && valid == count ? EXIT_SUCCESS : EXIT_FAILURE;
}

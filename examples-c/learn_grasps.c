/* Learns grasps of a bundled object with the bundled gripper through the C API: builds the
 * built-in evaluator, makes five demonstrations, runs the learner (Kameleon + darting, weak
 * bias, the paper's parameters) with a progress callback, prints its statistics and its best
 * grasps, and maps the best one into the world for an object standing at (0.6, 0, 0.8).
 *
 *   learn_grasps [pitcher|pan|plate] [iterations]
 */
#include <stdio.h>
#include <stdlib.h>

#include "graspmc.h"

/* Prints the failed call, its status and graspmc's message, and exits. */
static void check(gmc_status status, const char *call) {
  char message[512];
  size_t length = 0;
  if (status == GMC_STATUS_OK) return;
  if (gmc_last_error_message(message, sizeof message, &length) != GMC_STATUS_OK) message[0] = '\0';
  fprintf(stderr, "%s failed: %s: %s\n", call, gmc_status_str(status), message);
  exit(EXIT_FAILURE);
}

/* Draws a line of progress to stderr every 250 iterations; never cancels. */
static int32_t show_progress(void *user_data, const gmc_learner_progress *progress) {
  (void)user_data;
  if (progress->samples_done > 0 && progress->samples_done % 250 == 0) {
    fprintf(stderr, "  %llu/%llu iterations, %llu grasps\n", (unsigned long long)progress->samples_done,
            (unsigned long long)progress->samples_planned, (unsigned long long)progress->distinct_grasps);
  }
  return 0;
}

/* qsort order: higher quality first. */
static int by_quality(const void *a, const void *b) {
  const double qa = ((const gmc_learned_grasp *)a)->quality, qb = ((const gmc_learned_grasp *)b)->quality;
  return (qa < qb) - (qa > qb);
}

int main(int argc, char **argv) {
  const char *name = argc > 1 ? argv[1] : "pitcher";
  const size_t iterations = argc > 2 ? (size_t)strtoul(argv[2], NULL, 10) : 1000;
  const gmc_pose object_in_world = {{0.6, 0.0, 0.8}, {1.0, 0.0, 0.0, 0.0}};
  const gmc_gripper *gripper = NULL;
  const gmc_object *object = NULL;
  const gmc_evaluator *evaluator = NULL;
  gmc_demonstration demonstrations[5];
  gmc_pose poses[5];
  gmc_demonstration_options demo_options;
  gmc_learner_options options;
  gmc_learner *learner = NULL;
  gmc_learner_statistics stats;
  gmc_learned_grasp *grasps = NULL;
  gmc_pose best_in_world;
  size_t count = 0, i;

  check(gmc_gripper_new_bundled(&gripper), "gmc_gripper_new_bundled");
  check(gmc_object_new_bundled(name, NULL, &object), "gmc_object_new_bundled");
  check(gmc_evaluator_new_builtin(gripper, object, NULL, &evaluator), "gmc_evaluator_new_builtin");

  check(gmc_demonstration_options_default(&demo_options), "gmc_demonstration_options_default");
  demo_options.seed = 1;
  check(gmc_demonstrate(evaluator, object, &demo_options, demonstrations, 5, &count), "gmc_demonstrate");
  printf("%s: %zu demonstrations\n", name, count);
  for (i = 0; i < count; i++) poses[i] = demonstrations[i].pose;

  check(gmc_learner_options_default(&options), "gmc_learner_options_default");
  options.bias = GMC_BIAS_WEAK;
  check(gmc_learner_new(evaluator, poses, count, &options, &learner), "gmc_learner_new");
  /* The learner, like the evaluator, keeps what it uses: the handles can go now. */
  gmc_evaluator_free(evaluator);
  gmc_object_free(object);
  gmc_gripper_free(gripper);

  check(gmc_learner_run(learner, iterations, show_progress, NULL), "gmc_learner_run");
  stats.struct_size = sizeof stats;
  check(gmc_learner_stats(learner, &stats), "gmc_learner_stats");
  printf("%llu distinct grasps in %llu iterations; local moves %llu/%llu accepted, darts %llu/%llu\n",
         (unsigned long long)stats.distinct_grasps, (unsigned long long)stats.iterations,
         (unsigned long long)stats.local_accepted, (unsigned long long)stats.local_proposals,
         (unsigned long long)stats.darts_accepted, (unsigned long long)stats.darts_attempted);
  printf("%.2f s, of which %.2f s in the evaluator; sketch %llu points in %.2f s\n", stats.elapsed_seconds,
         stats.evaluating_seconds, (unsigned long long)stats.sketch_points, stats.sketch_seconds);

  /* Ask for the count, then copy them all. */
  if (gmc_learner_grasps(learner, NULL, 0, &count) != GMC_STATUS_BUFFER_TOO_SMALL || count == 0) {
    printf("no grasps learned\n");
    gmc_learner_free(learner);
    return EXIT_SUCCESS;
  }
  grasps = malloc(count * sizeof *grasps);
  if (grasps == NULL) return EXIT_FAILURE;
  check(gmc_learner_grasps(learner, grasps, count, &count), "gmc_learner_grasps");
  qsort(grasps, count, sizeof *grasps, by_quality);
  printf("best grasps (object frame: position m, orientation w x y z):\n");
  for (i = 0; i < count && i < 5; i++) {
    const gmc_pose *p = &grasps[i].pose;
    printf("  epsilon %.4f at %+.4f %+.4f %+.4f  %+.4f %+.4f %+.4f %+.4f (%llu visits)\n", grasps[i].quality,
           p->position[0], p->position[1], p->position[2], p->orientation[0], p->orientation[1], p->orientation[2],
           p->orientation[3], (unsigned long long)grasps[i].visits);
  }
  check(gmc_pose_compose(&object_in_world, &grasps[0].pose, &best_in_world), "gmc_pose_compose");
  printf("best grasp in the world: %+.4f %+.4f %+.4f\n", best_in_world.position[0], best_in_world.position[1],
         best_in_world.position[2]);
  free(grasps);
  gmc_learner_free(learner);
  return EXIT_SUCCESS;
}

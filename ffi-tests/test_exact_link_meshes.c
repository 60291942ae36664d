/* gmc_evaluator_options.exact_link_meshes on a gripper whose links are meshes (the Robotiq
 * 2F-85 of ../shared/data, spec inferred): values other than 0 and 1 refused by name; with 1,
 * the link meshes themselves are queried: the verdicts mostly those of the convex stand-ins
 * (0), the results not all alike, each the same when evaluated again. */
#include <stdint.h>

#include "gmc_fixtures.h"

#define ROBOTIQ GMC_SHARED_DATA "/grippers/robotiq_2f_85/robotiq_2f_85.urdf"

/* Poses around each demonstration: moved by up to 5 mm along each axis in turn. */
#define OFFSETS 7
#define DEMONSTRATIONS 2

static gmc_status builtin(const gmc_gripper *gripper, const gmc_object *object, uint32_t exact,
                          const gmc_evaluator **out) {
  gmc_evaluator_options options;
  CHECK_OK(gmc_evaluator_options_default(&options));
  CHECK(options.exact_link_meshes == 0);
  options.exact_link_meshes = exact;
  return gmc_evaluator_new_builtin(gripper, object, &options, out);
}

static int same_result(const gmc_grasp_result *a, const gmc_grasp_result *b) {
  return a->status == b->status && a->quality == b->quality && a->contact_count == b->contact_count;
}

int main(void) {
  const gmc_gripper *gripper = NULL;
  const gmc_object *object = NULL;
  const gmc_evaluator *fast = NULL, *exact = NULL, *refused = NULL;
  gmc_demonstration_options search;
  gmc_demonstration demos[DEMONSTRATIONS];
  size_t found = 0, d;
  int axis, step, poses = 0, same_verdict = 0, different = 0;

  CHECK_OK(gmc_gripper_load_urdf(ROBOTIQ, NULL, &gripper));
  CHECK_OK(gmc_object_new_bundled("pan", NULL, &object));
  if (gripper == NULL || object == NULL) return gmc_check_finish("test_exact_link_meshes");

  CHECK_STATUS(builtin(gripper, object, 2, &refused), GMC_STATUS_INVALID_ARGUMENT, "exact_link_meshes is 2");
  CHECK_STATUS(builtin(gripper, object, UINT32_MAX, &refused), GMC_STATUS_INVALID_ARGUMENT,
               "exact_link_meshes");
  CHECK(refused == NULL);
  CHECK_OK(builtin(gripper, object, 0, &fast));
  CHECK_OK(builtin(gripper, object, 1, &exact));

  CHECK_OK(gmc_demonstration_options_default(&search));
  search.count = DEMONSTRATIONS;
  CHECK_OK(gmc_demonstrate(fast, object, &search, demos, DEMONSTRATIONS, &found));
  CHECK(found == DEMONSTRATIONS);
  for (d = 0; d < found; d++) {
    for (axis = 0; axis < 3; axis++) {
      for (step = 0; step < OFFSETS; step++) {
        gmc_pose pose = demos[d].pose;
        gmc_grasp_result quick, slow, again;
        pose.position[axis] += 0.005 * (step - OFFSETS / 2) / (OFFSETS / 2);
        CHECK_OK(gmc_evaluator_evaluate(fast, &pose, &quick, NULL, 0, NULL, 0));
        CHECK_OK(gmc_evaluator_evaluate(exact, &pose, &slow, NULL, 0, NULL, 0));
        CHECK_OK(gmc_evaluator_evaluate(exact, &pose, &again, NULL, 0, NULL, 0));
        CHECK(same_result(&slow, &again));
        poses++;
        same_verdict += quick.status == slow.status;
        different += !same_result(&quick, &slow);
      }
    }
  }
  /* The stand-ins lie within 1 mm of the meshes: most verdicts agree, but not every result. */
  CHECK(poses == DEMONSTRATIONS * 3 * OFFSETS);
  CHECK(same_verdict * 10 >= poses * 8);
  CHECK(different > 0);
  fprintf(stderr, "%d poses: %d with the same verdict, %d with another result\n", poses, same_verdict, different);

  gmc_evaluator_free(exact);
  gmc_evaluator_free(fast);
  gmc_object_free(object);
  gmc_gripper_free(gripper);
  return gmc_check_finish("test_exact_link_meshes");
}

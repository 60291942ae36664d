/* Fixtures shared by the graspmc C tests: the box gripper of data/, a cube built from
 * triangles, and quality-callback evaluators. Valid C11 and C++17; failures are counted by
 * gmc_check.h. */
#ifndef GMC_FIXTURES_H
#define GMC_FIXTURES_H

#include <stdint.h>

#include "gmc_check.h"

/* The parallel-jaw gripper of boxes (data/box_gripper.urdf). */
static inline const gmc_gripper *gmc_fixture_box_gripper(void) {
  const gmc_gripper *gripper = NULL;
  CHECK_OK(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", NULL, &gripper));
  return gripper;
}

/* A cube of side 0.04 m centred at the origin, from its 8 corners and 12 triangles. */
static inline const gmc_object *gmc_fixture_cube(void) {
  static const double h = 0.02;
  static const uint32_t faces[36] = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                     2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  double vertices[24];
  const gmc_object *object = NULL;
  int i;
  for (i = 0; i < 8; i++) {
    vertices[3 * i + 0] = (i & 1) ? h : -h;
    vertices[3 * i + 1] = (i & 2) ? h : -h;
    vertices[3 * i + 2] = (i & 4) ? h : -h;
  }
  CHECK_OK(gmc_object_from_triangles(vertices, 8, faces, 12, NULL, &object));
  return object;
}

/* An evaluator over the caller's quality function `evaluate` (`destroy` may be NULL). */
static inline const gmc_evaluator *gmc_fixture_quality_evaluator(
    int32_t (*evaluate)(void *, const gmc_pose *, double *), void *user_data, void (*destroy)(void *)) {
  gmc_quality_callback callback;
  const gmc_evaluator *evaluator = NULL;
  callback.struct_size = sizeof callback;
  callback.user_data = user_data;
  callback.evaluate = evaluate;
  callback.destroy = destroy;
  CHECK_OK(gmc_evaluator_new_quality_callback(&callback, &evaluator));
  return evaluator;
}

#endif

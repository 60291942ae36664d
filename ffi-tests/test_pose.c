/* Pose maths through the C API, against values computed by hand in the comments.
 * Also compiled as C++17 (test_pose_cxx.cpp). */
#include "gmc_check.h"

#define K 0.70710678118654752440 /* cos 45° = sin 45° */
#define TOL 1e-12

static void check_pose(const gmc_pose *actual, const gmc_pose *expected) {
  int i;
  for (i = 0; i < 3; i++) CHECK_NEAR(actual->position[i], expected->position[i], TOL);
  for (i = 0; i < 4; i++) CHECK_NEAR(actual->orientation[i], expected->orientation[i], TOL);
}

int main(void) {
  /* A: a quarter turn about z, then a shift by (1, 2, 3). */
  const gmc_pose a = {{1.0, 2.0, 3.0}, {K, 0.0, 0.0, K}};
  /* B: a quarter turn about x, then a shift by (0, 0, 1). */
  const gmc_pose b = {{0.0, 0.0, 1.0}, {K, K, 0.0, 0.0}};
  gmc_pose out;
  int i;

  /* R_z(90°) maps (1, 0, 0) to (0, 1, 0); plus (1, 2, 3) gives (1, 3, 3). */
  {
    const double point[3] = {1.0, 0.0, 0.0};
    double mapped[3];
    CHECK_OK(gmc_pose_transform_point(&a, point, mapped));
    CHECK_NEAR(mapped[0], 1.0, TOL);
    CHECK_NEAR(mapped[1], 3.0, TOL);
    CHECK_NEAR(mapped[2], 3.0, TOL);
  }

  /* A⁻¹: R_z(−90°) maps (x, y, z) to (y, −x, z); position −R⁻¹(1, 2, 3) = (−2, 1, −3). */
  {
    const gmc_pose expected = {{-2.0, 1.0, -3.0}, {K, 0.0, 0.0, -K}};
    CHECK_OK(gmc_pose_inverse(&a, &out));
    check_pose(&out, &expected);
  }

  /* A ∘ B: position (1, 2, 3) + R_z(0, 0, 1) = (1, 2, 4);
   * rotation (K,0,0,K) ⊗ (K,K,0,0) = (½, ½, ½, ½). */
  {
    const gmc_pose expected = {{1.0, 2.0, 4.0}, {0.5, 0.5, 0.5, 0.5}};
    CHECK_OK(gmc_pose_compose(&a, &b, &out));
    check_pose(&out, &expected);
  }

  /* The output may alias an input. */
  {
    gmc_pose alias = a;
    const gmc_pose expected = {{1.0, 2.0, 4.0}, {0.5, 0.5, 0.5, 0.5}};
    CHECK_OK(gmc_pose_compose(&alias, &b, &alias));
    check_pose(&alias, &expected);
  }

  /* The matrix of A, row-major, and back. */
  {
    const double expected[16] = {0, -1, 0, 1, 1, 0, 0, 2, 0, 0, 1, 3, 0, 0, 0, 1};
    double matrix[16];
    CHECK_OK(gmc_pose_to_matrix(&a, matrix));
    for (i = 0; i < 16; i++) CHECK_NEAR(matrix[i], expected[i], TOL);
    CHECK_OK(gmc_pose_from_matrix(expected, &out));
    check_pose(&out, &a);
  }

  /* Dual quaternion of A: real (K, 0, 0, K); dual ½ t ⊗ q with t = (0, 1, 2, 3):
   * t ⊗ q = (−3K, 3K, K, 3K), so the dual part is (−1.5K, 1.5K, 0.5K, 1.5K). */
  {
    const double expected[8] = {K, 0, 0, K, -1.5 * K, 1.5 * K, 0.5 * K, 1.5 * K};
    double negated[8];
    double dual_quaternion[8];
    CHECK_OK(gmc_pose_to_dual_quaternion(&a, dual_quaternion));
    for (i = 0; i < 8; i++) CHECK_NEAR(dual_quaternion[i], expected[i], TOL);
    CHECK_OK(gmc_pose_from_dual_quaternion(expected, &out));
    check_pose(&out, &a);
    /* −q̂ is the same pose. */
    for (i = 0; i < 8; i++) negated[i] = -expected[i];
    CHECK_OK(gmc_pose_from_dual_quaternion(negated, &out));
    check_pose(&out, &a);
  }

  /* q and −q are the same rotation; outputs come in canonical sign (w >= 0). */
  {
    const gmc_pose flipped = {{1.0, 2.0, 3.0}, {-K, 0.0, 0.0, -K}};
    const gmc_pose identity = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};
    CHECK_OK(gmc_pose_compose(&flipped, &identity, &out));
    check_pose(&out, &a);
  }

  /* A grasp 10 cm above the object origin, gripper pointing down (half turn about x), on an
   * object at (0.5, 0, 0.8) turned a quarter about z: the grasp lands at (0.5, 0, 0.9). */
  {
    const gmc_pose object_in_world = {{0.5, 0.0, 0.8}, {K, 0.0, 0.0, K}};
    const gmc_pose grasp_in_object = {{0.0, 0.0, 0.1}, {0.0, 1.0, 0.0, 0.0}};
    /* (K,0,0,K) ⊗ (0,1,0,0) = (0, K, K, 0). */
    const gmc_pose expected = {{0.5, 0.0, 0.9}, {0.0, K, K, 0.0}};
    CHECK_OK(gmc_pose_compose(&object_in_world, &grasp_in_object, &out));
    check_pose(&out, &expected);
  }

  return gmc_check_finish("test_pose");
}

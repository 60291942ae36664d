/* Every error path of the pose and last-error functions: the status, a message that names the
 * argument, and outputs left exactly as they were. */
#include "gmc_check.h"

static const gmc_pose valid = {{0.1, 0.2, 0.3}, {1.0, 0.0, 0.0, 0.0}};

/* Fills an output with a recognisable pattern. */
static void poison(void *memory, size_t size) { memset(memory, 0xA5, size); }

static int untouched(const void *memory, size_t size) {
  const unsigned char *bytes = (const unsigned char *)memory;
  size_t i;
  for (i = 0; i < size; i++) {
    if (bytes[i] != 0xA5) return 0;
  }
  return 1;
}

/* Every pose-reading function refuses `bad`, naming `argument`, and leaves its outputs alone. */
static void check_bad_pose(gmc_pose bad, const char *reason) {
  gmc_pose out;
  double buffer[16];
  const double point[3] = {1.0, 2.0, 3.0};
  poison(&out, sizeof out);
  poison(buffer, sizeof buffer);
  CHECK_STATUS(gmc_pose_compose(&bad, &valid, &out), GMC_STATUS_INVALID_ARGUMENT, "`outer`");
  CHECK_STATUS(gmc_pose_compose(&valid, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, "`inner`");
  CHECK_STATUS(gmc_pose_compose(&valid, &bad, &out), GMC_STATUS_INVALID_ARGUMENT, reason);
  CHECK_STATUS(gmc_pose_inverse(&bad, &out), GMC_STATUS_INVALID_ARGUMENT, "`pose`");
  CHECK_STATUS(gmc_pose_transform_point(&bad, point, buffer), GMC_STATUS_INVALID_ARGUMENT, "`pose`");
  CHECK_STATUS(gmc_pose_to_matrix(&bad, buffer), GMC_STATUS_INVALID_ARGUMENT, "`pose`");
  CHECK_STATUS(gmc_pose_to_dual_quaternion(&bad, buffer), GMC_STATUS_INVALID_ARGUMENT, "`pose`");
  CHECK(untouched(&out, sizeof out));
  CHECK(untouched(buffer, sizeof buffer));
}

static void check_bad_matrix(const double matrix[16], const char *reason) {
  gmc_pose out;
  poison(&out, sizeof out);
  CHECK_STATUS(gmc_pose_from_matrix(matrix, &out), GMC_STATUS_INVALID_ARGUMENT, reason);
  CHECK(untouched(&out, sizeof out));
}

static void check_bad_dual_quaternion(const double dual_quaternion[8], const char *reason) {
  gmc_pose out;
  poison(&out, sizeof out);
  CHECK_STATUS(gmc_pose_from_dual_quaternion(dual_quaternion, &out), GMC_STATUS_INVALID_ARGUMENT, reason);
  CHECK(untouched(&out, sizeof out));
}

static void null_pointers(void) {
  gmc_pose out;
  double buffer[16];
  const double point[3] = {0.0, 0.0, 0.0};
  const double identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const double unit_dq[8] = {1, 0, 0, 0, 0, 0, 0, 0};
  poison(&out, sizeof out);
  poison(buffer, sizeof buffer);
  CHECK_STATUS(gmc_pose_compose(NULL, &valid, &out), GMC_STATUS_NULL_POINTER, "`outer` is NULL");
  CHECK_STATUS(gmc_pose_compose(&valid, NULL, &out), GMC_STATUS_NULL_POINTER, "`inner` is NULL");
  CHECK_STATUS(gmc_pose_compose(&valid, &valid, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_inverse(NULL, &out), GMC_STATUS_NULL_POINTER, "`pose` is NULL");
  CHECK_STATUS(gmc_pose_inverse(&valid, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_transform_point(NULL, point, buffer), GMC_STATUS_NULL_POINTER, "`pose` is NULL");
  CHECK_STATUS(gmc_pose_transform_point(&valid, NULL, buffer), GMC_STATUS_NULL_POINTER, "`point` is NULL");
  CHECK_STATUS(gmc_pose_transform_point(&valid, point, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_from_matrix(NULL, &out), GMC_STATUS_NULL_POINTER, "`matrix` is NULL");
  CHECK_STATUS(gmc_pose_from_matrix(identity, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_to_matrix(NULL, buffer), GMC_STATUS_NULL_POINTER, "`pose` is NULL");
  CHECK_STATUS(gmc_pose_to_matrix(&valid, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_from_dual_quaternion(NULL, &out), GMC_STATUS_NULL_POINTER,
               "`dual_quaternion` is NULL");
  CHECK_STATUS(gmc_pose_from_dual_quaternion(unit_dq, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK_STATUS(gmc_pose_to_dual_quaternion(NULL, buffer), GMC_STATUS_NULL_POINTER, "`pose` is NULL");
  CHECK_STATUS(gmc_pose_to_dual_quaternion(&valid, NULL), GMC_STATUS_NULL_POINTER, "`out` is NULL");
  CHECK(untouched(&out, sizeof out));
  CHECK(untouched(buffer, sizeof buffer));
}

static void bad_poses(void) {
  gmc_pose bad = valid;
  bad.position[1] = NAN;
  check_bad_pose(bad, "position has a NaN or infinite component");
  bad = valid;
  bad.position[2] = -INFINITY;
  check_bad_pose(bad, "position has a NaN or infinite component");
  bad = valid;
  bad.orientation[3] = NAN;
  check_bad_pose(bad, "orientation has a NaN or infinite component");
  bad = valid;
  bad.orientation[0] = INFINITY;
  check_bad_pose(bad, "orientation has a NaN or infinite component");
  bad = valid;
  bad.orientation[0] = 1.1;
  check_bad_pose(bad, "not a unit quaternion");
  bad = valid;
  bad.orientation[0] = 0.0;
  check_bad_pose(bad, "not a unit quaternion");
  bad = valid;
  bad.orientation[0] = 1.0 + 2e-6;
  check_bad_pose(bad, "not a unit quaternion");
  {
    /* Within the 1e-6 tolerance the quaternion is accepted and renormalised. */
    gmc_pose nearly = valid;
    gmc_pose out;
    nearly.orientation[0] = 1.0 + 5e-7;
    CHECK_OK(gmc_pose_inverse(&nearly, &out));
    CHECK_NEAR(out.orientation[0], 1.0, 1e-15);
  }
  {
    const double point[3] = {0.0, NAN, 0.0};
    double mapped[3];
    poison(mapped, sizeof mapped);
    CHECK_STATUS(gmc_pose_transform_point(&valid, point, mapped), GMC_STATUS_INVALID_ARGUMENT,
                 "argument `point`: has a NaN");
    CHECK(untouched(mapped, sizeof mapped));
  }
}

static void bad_matrices(void) {
  const double scaled[16] = {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const double reflection[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, -1, 0, 0, 0, 0, 1};
  const double shear[16] = {1, 0.1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  const double projective[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0.5, 0, 1};
  const double homogeneous_scale[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2};
  double with_nan[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  double with_inf[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  with_nan[7] = NAN;
  with_inf[0] = INFINITY;
  check_bad_matrix(scaled, "argument `matrix`: not a rigid transform: the 3x3 block is not orthonormal");
  check_bad_matrix(shear, "not orthonormal");
  check_bad_matrix(reflection, "reflection");
  check_bad_matrix(projective, "the last row");
  check_bad_matrix(homogeneous_scale, "the last row");
  check_bad_matrix(with_nan, "argument `matrix`: matrix has a NaN or infinite component");
  check_bad_matrix(with_inf, "NaN or infinite");
}

static void bad_dual_quaternions(void) {
  const double not_unit[8] = {1.2, 0, 0, 0, 0, 0, 0, 0};
  const double zero[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  /* A real part (1,0,0,0) needs a dual part with w = 0: here w = 0.3. */
  const double coupled[8] = {1, 0, 0, 0, 0.3, 0.1, 0, 0};
  const double with_nan[8] = {1, 0, 0, 0, 0, NAN, 0, 0};
  check_bad_dual_quaternion(not_unit, "argument `dual_quaternion`: dual quaternion real part is not a unit");
  check_bad_dual_quaternion(zero, "not a unit quaternion");
  check_bad_dual_quaternion(coupled, "not orthogonal");
  check_bad_dual_quaternion(with_nan, "NaN or infinite");
}

static void last_error_contract(void) {
  gmc_pose out;
  char small[8];
  size_t length = 0;
  size_t needed;
  /* A failure sets the message ... */
  CHECK(gmc_pose_inverse(NULL, &out) == GMC_STATUS_NULL_POINTER);
  needed = gmc_last_error_length();
  CHECK(needed == strlen("argument `pose` is NULL"));
  /* ... a too-small buffer gets nothing but the length, and the message stays ... */
  poison(small, sizeof small);
  CHECK(gmc_last_error_message(small, sizeof small, &length) == GMC_STATUS_BUFFER_TOO_SMALL);
  CHECK(length == needed);
  CHECK(untouched(small, sizeof small));
  CHECK(gmc_last_error_message(NULL, 0, &length) == GMC_STATUS_BUFFER_TOO_SMALL);
  CHECK(gmc_last_error_message(small, sizeof small, NULL) == GMC_STATUS_NULL_POINTER);
  CHECK(gmc_last_error_message(NULL, 4, &length) == GMC_STATUS_NULL_POINTER);
  CHECK(strcmp(gmc_check_last_error(), "argument `pose` is NULL") == 0);
  /* ... and a success empties it. */
  CHECK_OK(gmc_pose_inverse(&valid, &out));
  CHECK(gmc_last_error_length() == 0);
  CHECK(strcmp(gmc_check_last_error(), "") == 0);
}

int main(void) {
  null_pointers();
  bad_poses();
  bad_matrices();
  bad_dual_quaternions();
  last_error_contract();
  return gmc_check_finish("test_errors");
}

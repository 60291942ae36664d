/* The grasp spec of a gripper through the C API: inferred from the URDF of a real revolute,
 * mimic-coupled gripper (the Robotiq 2F-85 of ../shared/data) and of the box gripper, read back
 * field by field and as TOML, loaded again from that TOML, and the joint values and link poses
 * of finger closures; bad arguments refused by name. */
#include <stdint.h>

#include "gmc_fixtures.h"

#define ROBOTIQ GMC_SHARED_DATA "/grippers/robotiq_2f_85/robotiq_2f_85.urdf"

static size_t link_index(const gmc_gripper *gripper, const char *name) {
  size_t links = 0, index;
  CHECK_OK(gmc_gripper_counts(gripper, &links, NULL, NULL));
  for (index = 0; index < links; index++) {
    char buffer[128];
    size_t length = 0;
    CHECK_OK(gmc_gripper_link_name(gripper, index, buffer, sizeof buffer, &length));
    if (strcmp(buffer, name) == 0) return index;
  }
  fprintf(stderr, "no link %s\n", name);
  gmc_check_failures++;
  return 0;
}

static double distance(const double a[3], const double b[3]) {
  return sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

/* The distance between the two pads of the Robotiq with the left finger closed by `left` and
 * the right one by `right`. */
static double pad_gap(const gmc_gripper *gripper, double left, double right) {
  double closure[2];
  double values[16];
  gmc_pose poses[16];
  size_t joints = 0, links = 0;
  closure[0] = left;
  closure[1] = right;
  CHECK_OK(gmc_gripper_joint_values(gripper, closure, 2, values, 16, &joints));
  CHECK_OK(gmc_gripper_link_poses(gripper, values, joints, poses, 16, &links));
  return distance(poses[link_index(gripper, "left_inner_finger_pad")].position,
                  poses[link_index(gripper, "right_inner_finger_pad")].position);
}

static void robotiq_spec_is_inferred(void) {
  const gmc_gripper *gripper = NULL;
  const gmc_gripper *again = NULL;
  gmc_grasp_spec_info info, info_again;
  gmc_finger_joint joints[4];
  size_t count = 0, length = 0, fingers = 0;
  char name[64], toml[4096];
  char frame[128];
  const char *path = GMC_TEST_SCRATCH "/robotiq_inferred.toml";
  FILE *file;
  gmc_gripper_options options;

  CHECK_OK(gmc_gripper_load_urdf(ROBOTIQ, NULL, &gripper));
  if (gripper == NULL) return;
  CHECK_OK(gmc_gripper_spec(gripper, &info));
  CHECK(info.finger_count == 2);
  CHECK_OK(gmc_gripper_link_name(gripper, info.frame_link, frame, sizeof frame, &length));
  CHECK(strcmp(frame, "robotiq_arg2f_base_link") == 0);
  /* No TCP link: the frame sits between the fingertips, 13 cm out along the approach, +z. */
  CHECK_NEAR(info.approach_axis[2], 1.0, 1e-12);
  CHECK_NEAR(info.frame_origin.position[2], 0.130324, 1e-6);
  CHECK_OK(gmc_gripper_finger_name(gripper, 0, name, sizeof name, &length));
  CHECK(strcmp(name, "left_outer_knuckle") == 0);
  /* The left finger drives finger_joint from 0 open to 0.8 closed; its mimic joints follow. */
  CHECK_OK(gmc_gripper_finger_joints(gripper, 0, joints, 4, &count));
  CHECK(count == 1);
  CHECK_NEAR(joints[0].open, 0.0, 0.0);
  CHECK_NEAR(joints[0].closed, 0.8, 1e-12);
  /* The right finger lists the three mimic joints of finger_joint on its side. */
  CHECK_STATUS(gmc_gripper_finger_joints(gripper, 1, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL, "joints");
  CHECK(count == 3);
  CHECK_STATUS(gmc_gripper_finger_joints(gripper, 2, joints, 4, &count), GMC_STATUS_INVALID_ARGUMENT, "finger");

  /* Closing either finger brings the pads together; closing both, more. */
  {
    const double open = pad_gap(gripper, 0.0, 0.0);
    const double left = pad_gap(gripper, 1.0, 0.0);
    const double right = pad_gap(gripper, 0.0, 1.0);
    const double both = pad_gap(gripper, 1.0, 1.0);
    /* The pads' centres: 85 mm of stroke plus a pad's thickness apart when open, a pad's
     * thickness and a little when both fingers are closed. */
    CHECK(open > 0.090 && open < 0.095);
    CHECK(left < open - 0.03 && right < open - 0.03);
    CHECK_NEAR(left, right, 1e-9);
    CHECK(both > 0.00635 && both < 0.01);
  }

  /* The spec as TOML loads again to the same spec. */
  CHECK_OK(gmc_gripper_spec_toml(gripper, toml, sizeof toml, &length));
  CHECK(strstr(toml, "finger_joint") != NULL && strstr(toml, "right_inner_finger_joint") != NULL);
  CHECK_STATUS(gmc_gripper_spec_toml(gripper, toml, 8, &length), GMC_STATUS_BUFFER_TOO_SMALL, "buffer");
  file = fopen(path, "w");
  CHECK(file != NULL);
  if (file != NULL) {
    CHECK_OK(gmc_gripper_spec_toml(gripper, toml, sizeof toml, &length));
    CHECK(fwrite(toml, 1, length, file) == length);
    CHECK(fclose(file) == 0);
    CHECK_OK(gmc_gripper_options_default(&options));
    options.spec_path = path;
    CHECK_OK(gmc_gripper_load_urdf(ROBOTIQ, &options, &again));
    CHECK_OK(gmc_gripper_spec(again, &info_again));
    CHECK(info_again.finger_count == info.finger_count && info_again.frame_link == info.frame_link);
    CHECK_NEAR(info_again.frame_origin.position[2], info.frame_origin.position[2], 1e-12);
    CHECK_OK(gmc_gripper_counts(again, NULL, NULL, &fingers));
    CHECK(fingers == 2);
    gmc_gripper_free(again);
  }
  gmc_gripper_free(gripper);
}

static void bad_arguments_are_refused_by_name(void) {
  const gmc_gripper *gripper = gmc_fixture_box_gripper();
  double closure[2] = {0.5, 0.5};
  double values[8];
  gmc_pose poses[8];
  size_t count = 0, joints = 0;
  gmc_grasp_spec_info info;
  if (gripper == NULL) return;
  CHECK_OK(gmc_gripper_counts(gripper, NULL, &joints, NULL));
  CHECK_STATUS(gmc_gripper_spec(gripper, NULL), GMC_STATUS_NULL_POINTER, "out");
  CHECK_STATUS(gmc_gripper_spec(NULL, &info), GMC_STATUS_NULL_POINTER, "gripper");
  CHECK_STATUS(gmc_gripper_joint_values(gripper, closure, 1, values, 8, &count), GMC_STATUS_INVALID_ARGUMENT,
               "finger_count");
  closure[1] = 1.5;
  CHECK_STATUS(gmc_gripper_joint_values(gripper, closure, 2, values, 8, &count), GMC_STATUS_INVALID_ARGUMENT,
               "closure[1]");
  closure[1] = NAN;
  CHECK_STATUS(gmc_gripper_joint_values(gripper, closure, 2, values, 8, &count), GMC_STATUS_INVALID_ARGUMENT,
               "closure[1]");
  CHECK_STATUS(gmc_gripper_joint_values(gripper, NULL, 2, values, 8, &count), GMC_STATUS_NULL_POINTER, "closure");
  closure[1] = 0.0;
  CHECK_OK(gmc_gripper_joint_values(gripper, closure, 2, values, 8, &count));
  CHECK(count == joints);
  /* The box gripper: each finger's joint halfway from 0.05 open to 0 closed. */
  CHECK_NEAR(values[1], 0.025, 1e-12);
  values[0] = INFINITY;
  CHECK_STATUS(gmc_gripper_link_poses(gripper, values, joints, poses, 8, &count), GMC_STATUS_INVALID_ARGUMENT,
               "joint_values[0]");
  values[0] = 0.0;
  CHECK_STATUS(gmc_gripper_link_poses(gripper, values, joints + 1, poses, 8, &count), GMC_STATUS_INVALID_ARGUMENT,
               "joint_count");
  CHECK_STATUS(gmc_gripper_link_poses(gripper, values, joints, NULL, 0, &count), GMC_STATUS_BUFFER_TOO_SMALL,
               "poses");
  CHECK(count == 4);
  CHECK_OK(gmc_gripper_link_poses(gripper, values, joints, poses, 8, &count));
  /* The palm sits 4.5 cm below the TCP, the gripper frame. */
  CHECK_NEAR(poses[0].position[2], -0.045, 1e-12);
  gmc_gripper_free(gripper);
}

int main(void) {
  robotiq_spec_is_inferred();
  bad_arguments_are_refused_by_name();
  if (gmc_check_failures) {
    fprintf(stderr, "%d check(s) failed\n", gmc_check_failures);
    return 1;
  }
  puts("test_gripper_spec: ok");
  return 0;
}

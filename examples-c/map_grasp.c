/* Maps a grasp learned in the object frame into the world, for an object at a given pose.
 *
 *   map_grasp                      (a built-in example)
 *   map_grasp OX OY OZ OW OI OJ OK  GX GY GZ GW GI GJ GK
 *
 * O.. is the object's pose in the world and G.. the grasp (the gripper's pose in the object
 * frame), each a position in metres and a unit quaternion w, x, y, z. Prints the grasp in the
 * world, as a pose and as a 4x4 matrix. */
#include <stdio.h>
#include <stdlib.h>

#include "graspmc.h"

/* Prints the status and the library's message for a failed call; returns 1. */
static int report(const char *what, gmc_status status) {
  char message[512];
  size_t length = 0;
  if (gmc_last_error_message(message, sizeof message, &length) != GMC_STATUS_OK) {
    snprintf(message, sizeof message, "(message of %zu bytes not shown)", length);
  }
  fprintf(stderr, "map_grasp: %s failed: %s: %s\n", what, gmc_status_str(status), message);
  return 1;
}

/* Reads 7 numbers (x y z w i j k) from argv into a pose; returns 0 on success. */
static int parse_pose(char **argv, gmc_pose *pose) {
  double values[7];
  int i;
  for (i = 0; i < 7; i++) {
    char *end = NULL;
    values[i] = strtod(argv[i], &end);
    if (end == argv[i] || *end != '\0') {
      fprintf(stderr, "map_grasp: \"%s\" is not a number\n", argv[i]);
      return 1;
    }
  }
  for (i = 0; i < 3; i++) pose->position[i] = values[i];
  for (i = 0; i < 4; i++) pose->orientation[i] = values[3 + i];
  return 0;
}

int main(int argc, char **argv) {
  /* Default: the object stands at (0.5, 0, 0.8) turned a quarter about z; the grasp holds it
   * 10 cm above its origin with the gripper pointing down (a half turn about x). */
  gmc_pose object_in_world = {{0.5, 0.0, 0.8}, {0.70710678118654752, 0.0, 0.0, 0.70710678118654752}};
  gmc_pose grasp_in_object = {{0.0, 0.0, 0.1}, {0.0, 1.0, 0.0, 0.0}};
  gmc_pose grasp_in_world;
  double matrix[16];
  gmc_status status;
  int row;

  if (argc == 15) {
    if (parse_pose(argv + 1, &object_in_world) || parse_pose(argv + 8, &grasp_in_object)) return 2;
  } else if (argc != 1) {
    fprintf(stderr, "usage: map_grasp [OX OY OZ OW OI OJ OK GX GY GZ GW GI GJ GK]\n");
    return 2;
  }
  if (gmc_abi_version() != GMC_ABI_VERSION) {
    fprintf(stderr, "map_grasp: built for ABI %d, loaded library %s has ABI %u\n", GMC_ABI_VERSION,
            gmc_version(), gmc_abi_version());
    return 1;
  }

  /* T_world_gripper = T_world_object ∘ T_object_gripper */
  status = gmc_pose_compose(&object_in_world, &grasp_in_object, &grasp_in_world);
  if (status != GMC_STATUS_OK) return report("gmc_pose_compose", status);
  status = gmc_pose_to_matrix(&grasp_in_world, matrix);
  if (status != GMC_STATUS_OK) return report("gmc_pose_to_matrix", status);

  printf("graspmc %s\n", gmc_version());
  printf("grasp in world: position %.6f %.6f %.6f orientation (w x y z) %.6f %.6f %.6f %.6f\n",
         grasp_in_world.position[0], grasp_in_world.position[1], grasp_in_world.position[2],
         grasp_in_world.orientation[0], grasp_in_world.orientation[1], grasp_in_world.orientation[2],
         grasp_in_world.orientation[3]);
  for (row = 0; row < 4; row++) {
    printf("  [% .6f % .6f % .6f % .6f]\n", matrix[4 * row], matrix[4 * row + 1], matrix[4 * row + 2],
           matrix[4 * row + 3]);
  }
  return 0;
}

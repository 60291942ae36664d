/* The header's version macros are the loaded library's values. Linked against the static
 * library, so it also proves the archive links with its documented native dependencies. */
#include <stdio.h>

#include "gmc_check.h"

int main(void) {
  char expected[64];
  snprintf(expected, sizeof expected, "%d.%d.%d", GMC_VERSION_MAJOR, GMC_VERSION_MINOR, GMC_VERSION_PATCH);
  CHECK(strcmp(gmc_version(), expected) == 0);
  CHECK(gmc_abi_version() == GMC_ABI_VERSION);
  {
    /* The static library works, not only links: one real call. */
    const gmc_pose pose = {{1.0, 2.0, 3.0}, {1.0, 0.0, 0.0, 0.0}};
    gmc_pose inverse;
    CHECK_OK(gmc_pose_inverse(&pose, &inverse));
    CHECK_NEAR(inverse.position[2], -3.0, 0.0);
  }
  return gmc_check_finish("test_version");
}

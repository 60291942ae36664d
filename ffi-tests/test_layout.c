/* The C layout of the ABI types is the one the Rust side asserts. */
#include <stddef.h>

#include "gmc_check.h"

_Static_assert(sizeof(gmc_pose) == 56, "gmc_pose is 7 doubles");
_Static_assert(offsetof(gmc_pose, position) == 0, "position comes first");
_Static_assert(offsetof(gmc_pose, orientation) == 24, "orientation follows position");
_Static_assert(sizeof(gmc_status) == 4, "gmc_status is an int32_t");
_Static_assert(GMC_STATUS_OK == 0, "OK is 0");
_Static_assert(GMC_STATUS_INVALID_ARGUMENT == 1 && GMC_STATUS_NULL_POINTER == 2 &&
                   GMC_STATUS_BUFFER_TOO_SMALL == 3 && GMC_STATUS_PANIC == 4 &&
                   GMC_STATUS_IO_ERROR == 5 && GMC_STATUS_PARSE_ERROR == 6 &&
                   GMC_STATUS_NUMERICAL_ERROR == 7 && GMC_STATUS_CALLBACK_FAILED == 8 &&
                   GMC_STATUS_CANCELLED == 9 && GMC_STATUS_INCOMPLETE == 10,
               "status values are never renumbered");

int main(void) {
  /* The statuses have distinct descriptions, and unknown codes a fallback. */
  CHECK(strcmp(gmc_status_str(GMC_STATUS_OK), "ok") == 0);
  CHECK(strcmp(gmc_status_str(GMC_STATUS_NULL_POINTER), gmc_status_str(GMC_STATUS_INVALID_ARGUMENT)) != 0);
  CHECK(strcmp(gmc_status_str(12345), "unknown status") == 0);
  CHECK(strcmp(gmc_status_str(-1), "unknown status") == 0);
  return gmc_check_finish("test_layout");
}

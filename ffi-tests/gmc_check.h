/* Tiny assertion helpers for the graspmc C tests: each failure prints where and why, and the
 * test exits non-zero. Valid C11 and C++17. */
#ifndef GMC_CHECK_H
#define GMC_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "graspmc.h"

static int gmc_check_failures = 0;

/* The last-error message of this thread, in a static buffer. */
static inline const char *gmc_check_last_error(void) {
  static char buffer[1024];
  size_t length = 0;
  if (gmc_last_error_message(buffer, sizeof buffer, &length) != GMC_STATUS_OK) {
    return "<last error message longer than 1023 bytes>";
  }
  return buffer;
}

#define CHECK(condition)                                                              \
  do {                                                                                \
    if (!(condition)) {                                                               \
      fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #condition);   \
      gmc_check_failures++;                                                           \
    }                                                                                 \
  } while (0)

/* Checks a status and, when it is not OK, that the message names `needle`. */
#define CHECK_STATUS(call, expected, needle)                                                  \
  do {                                                                                        \
    int gmc_check_status_ = (int)(call);                                                      \
    if (gmc_check_status_ != (int)(expected)) {                                               \
      fprintf(stderr, "%s:%d: %s returned %d (%s), expected %d; last error: %s\n", __FILE__, \
              __LINE__, #call, gmc_check_status_, gmc_status_str(gmc_check_status_),          \
              (int)(expected), gmc_check_last_error());                                       \
      gmc_check_failures++;                                                                   \
    } else if ((int)(expected) != GMC_STATUS_OK &&                                            \
               strstr(gmc_check_last_error(), (needle)) == NULL) {                            \
      fprintf(stderr, "%s:%d: %s: message \"%s\" does not mention \"%s\"\n", __FILE__,       \
              __LINE__, #call, gmc_check_last_error(), (needle));                             \
      gmc_check_failures++;                                                                   \
    }                                                                                         \
  } while (0)

#define CHECK_OK(call) CHECK_STATUS(call, GMC_STATUS_OK, "")

#define CHECK_NEAR(actual, expected, tolerance)                                               \
  do {                                                                                        \
    double gmc_check_a_ = (actual), gmc_check_e_ = (expected);                                \
    if (!(fabs(gmc_check_a_ - gmc_check_e_) <= (tolerance))) {                                \
      fprintf(stderr, "%s:%d: %s = %.17g, expected %.17g (tolerance %g)\n", __FILE__,        \
              __LINE__, #actual, gmc_check_a_, gmc_check_e_, (double)(tolerance));            \
      gmc_check_failures++;                                                                   \
    }                                                                                         \
  } while (0)

/* Ends a test's main(): prints a summary and returns the exit code. */
static inline int gmc_check_finish(const char *name) {
  if (gmc_check_failures != 0) {
    fprintf(stderr, "%s: %d check(s) failed\n", name, gmc_check_failures);
    return EXIT_FAILURE;
  }
  printf("%s: all checks passed\n", name);
  return EXIT_SUCCESS;
}

#endif /* GMC_CHECK_H */

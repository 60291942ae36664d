/* Helpers of the bad-input tests (test_bad_input.c, test_bad_callbacks.c, test_hostile_files.c):
 * checks that a refused call names what was wrong and leaves its handles usable, and the small
 * object and evaluators those tests call with bad arguments (the gripper comes from
 * gmc_fixtures.h). Valid C11. */
#ifndef GMC_BAD_INPUT_H
#define GMC_BAD_INPUT_H

#include <stdint.h>

#include "gmc_check.h"
#include "gmc_fixtures.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

/* `call` fails with GMC_STATUS_NULL_POINTER and a message naming `argument`. */
#define CHECK_NULL(call, argument) CHECK_STATUS(call, GMC_STATUS_NULL_POINTER, "`" argument "`")

/* `call` fails with `expected` and a message naming `needle`; then the statement `usable` (a
 * good call on the handle the failing call was given) still succeeds. */
#define CHECK_REFUSED(call, expected, needle, usable) \
  do {                                                \
    CHECK_STATUS(call, expected, needle);             \
    usable;                                           \
  } while (0)

/* Defines `static gmc_status name(const void *input, void *context)` (the call of a sized-input
 * check): the status of `make`, a call that may read `input` and `context` and writes a new
 * handle of type `handle_type` to `&made`, which is freed with `free_handle` whatever the call
 * did. */
#define MADE_AND_FREED(name, handle_type, free_handle, make) \
  static gmc_status name(const void *input, void *context) { \
    handle_type made = NULL;                                  \
    gmc_status status;                                        \
    (void)input;                                              \
    (void)context;                                            \
    status = make;                                            \
    free_handle(made);                                        \
    return status;                                            \
  }

static const gmc_pose BAD_INPUT_IDENTITY = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};

/* The tetrahedron of ffi-tests/data. */
static inline const gmc_object *bad_input_object(void) {
  const gmc_object *object = NULL;
  CHECK_OK(gmc_object_load_mesh(GMC_TEST_DATA "/tetrahedron.obj", NULL, &object));
  return object;
}

static inline int32_t bad_input_unit_quality(void *user_data, const gmc_pose *grasp, double *quality) {
  (void)user_data;
  (void)grasp;
  *quality = 1.0;
  return 0;
}

/* An evaluator that finds every grasp valid with quality 1 (fast, and no state). */
static inline const gmc_evaluator *bad_input_quality_evaluator(void) {
  return gmc_fixture_quality_evaluator(bad_input_unit_quality, NULL, NULL);
}

/* Good calls on each kind of handle, to check that a refused call left it usable. */
static inline void gripper_works(const gmc_gripper *gripper) {
  size_t links = 0;
  CHECK_OK(gmc_gripper_counts(gripper, &links, NULL, NULL));
  CHECK(links > 0);
}

static inline void object_works(const gmc_object *object) {
  gmc_object_info info;
  CHECK_OK(gmc_object_properties(object, &info));
  CHECK(info.triangle_count > 0);
}

static inline void evaluator_works(const gmc_evaluator *evaluator) {
  gmc_grasp_result result;
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &BAD_INPUT_IDENTITY, &result, NULL, 0, NULL, 0));
}

static inline void learner_works(gmc_learner *learner) {
  CHECK_OK(gmc_learner_run(learner, 1, NULL, NULL));
}

static inline void sampler_works(gmc_sampler *sampler) {
  CHECK_OK(gmc_sampler_run(sampler, 1, NULL, NULL));
}

#endif /* GMC_BAD_INPUT_H */

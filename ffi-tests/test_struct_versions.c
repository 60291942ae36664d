/* The _default functions of the versioned structs write no byte past the size the caller's
 * header declares: a program built against an older header (a smaller struct) keeps its stack,
 * and one built against a newer header (a larger struct) gets the library's fields only. */
#include <stdalign.h>
#include <stddef.h>

#include "gmc_check.h"

/* The size of a struct's first published layout: up to the end of `last`, its last field. */
#define FIRST_LAYOUT(type, last) (offsetof(type, last) + sizeof(((type *)0)->last))

/* A caller's struct of any size, with room behind it for the guard bytes. */
static alignas(max_align_t) unsigned char caller_struct[2048];

enum { GUARD = 0xA5 };

/* Whether every byte of caller_struct from `start` on is still the guard byte. */
static int guard_intact(size_t start) {
  for (size_t i = start; i < sizeof caller_struct; i++) {
    if (caller_struct[i] != GUARD) {
      fprintf(stderr, "byte %zu of the caller's struct was written (first layout ends earlier)\n", i);
      return 0;
    }
  }
  return 1;
}

/* For the struct `type` filled by `fill_sized` (its `_sized` function) and by `fill` (the
 * header's inline `_default`), with `last` the end of its first layout and `field` one of the
 * first layout's fields:
 * - an older header's struct (the first layout) gets that many bytes and that struct_size;
 * - a newer header's struct (64 bytes larger) gets the library's sizeof and struct_size;
 * - the prefix agrees with the header's _default on `field`;
 * - a size below the first layout and a NULL pointer are refused, and nothing is written. */
#define CHECK_STRUCT_VERSIONS(type, fill_sized, fill, last, field)                               \
  do {                                                                                            \
    const size_t first = FIRST_LAYOUT(type, last);                                                \
    type *caller = (type *)(void *)caller_struct;                                                 \
    type whole;                                                                                   \
    CHECK_OK(fill(&whole));                                                                       \
    CHECK(whole.struct_size == sizeof(type));                                                     \
    CHECK(first <= sizeof(type));                                                                 \
                                                                                                  \
    memset(caller_struct, GUARD, sizeof caller_struct);                                           \
    CHECK_OK(fill_sized(caller, first));                                                          \
    CHECK(caller->struct_size == first);                                                          \
    CHECK(memcmp(&caller->field, &whole.field, sizeof whole.field) == 0);                         \
    CHECK(guard_intact(first));                                                                   \
                                                                                                  \
    memset(caller_struct, GUARD, sizeof caller_struct);                                           \
    CHECK_OK(fill_sized(caller, sizeof(type) + 64));                                              \
    CHECK(caller->struct_size == sizeof(type));                                                   \
    CHECK(memcmp(&caller->field, &whole.field, sizeof whole.field) == 0);                         \
    CHECK(guard_intact(sizeof(type)));                                                            \
                                                                                                  \
    memset(caller_struct, GUARD, sizeof caller_struct);                                           \
    CHECK_STATUS(fill_sized(caller, first - 1), GMC_STATUS_INVALID_ARGUMENT, "smallest known layout"); \
    CHECK(guard_intact(0));                                                                       \
    CHECK_STATUS(fill_sized(NULL, sizeof(type)), GMC_STATUS_NULL_POINTER, "NULL");                \
  } while (0)

int main(void) {
  CHECK(sizeof caller_struct >= sizeof(gmc_learner_options) + 64);
  CHECK_STRUCT_VERSIONS(gmc_object_options, gmc_object_options_default_sized, gmc_object_options_default,
                        unit_scale, unit_scale);
  CHECK_STRUCT_VERSIONS(gmc_gripper_options, gmc_gripper_options_default_sized, gmc_gripper_options_default,
                        closing_joint_count, search_path_count);
  CHECK_STRUCT_VERSIONS(gmc_evaluator_options, gmc_evaluator_options_default_sized,
                        gmc_evaluator_options_default, closing_tolerance, contact_prediction);
  CHECK_STRUCT_VERSIONS(gmc_demonstration_options, gmc_demonstration_options_default_sized,
                        gmc_demonstration_options_default, max_surface_points, count);
  CHECK_STRUCT_VERSIONS(gmc_gws_params, gmc_gws_params_default_sized, gmc_gws_params_default,
                        torsional_friction, friction);
  CHECK_STRUCT_VERSIONS(gmc_sampler_options, gmc_sampler_options_default_sized, gmc_sampler_options_default,
                        dart_covariances, burn_in);
  CHECK_STRUCT_VERSIONS(gmc_learner_options, gmc_learner_options_default_sized, gmc_learner_options_default,
                        sketch_seed, algorithm);
  CHECK_STRUCT_VERSIONS(gmc_learner_options, gmc_learner_options_graspmc_sized, gmc_learner_options_graspmc,
                        sketch_seed, algorithm);

  /* A first-layout struct from the library is one the library reads back: the GWS of a
   * force-closure grasp (four contacts at the corners of a tetrahedron, normals inwards)
   * computed with an older header's parameters equals the one computed with this header's. */
  memset(caller_struct, GUARD, sizeof caller_struct);
  gmc_gws_params *old_params = (gmc_gws_params *)(void *)caller_struct;
  CHECK_OK(gmc_gws_params_default_sized(old_params, FIRST_LAYOUT(gmc_gws_params, torsional_friction)));
  const double n = 0.57735026918962573; /* 1/sqrt(3) */
  const gmc_contact tetrahedron[4] = {{{0.01, 0.01, 0.01}, {-n, -n, -n}},
                                      {{0.01, -0.01, -0.01}, {-n, n, n}},
                                      {{-0.01, 0.01, -0.01}, {n, -n, n}},
                                      {{-0.01, -0.01, 0.01}, {n, n, -n}}};
  gmc_gws_params params;
  CHECK_OK(gmc_gws_params_default(&params));
  gmc_gws_result with_old, with_new;
  CHECK_OK(gmc_gws_evaluate(tetrahedron, 4, old_params, &with_old));
  CHECK_OK(gmc_gws_evaluate(tetrahedron, 4, &params, &with_new));
  CHECK(with_old.force_closure && with_old.epsilon > 0.0);
  CHECK(memcmp(&with_old.epsilon, &with_new.epsilon, sizeof with_old.epsilon) == 0);
  return gmc_check_finish("test_struct_versions");
}

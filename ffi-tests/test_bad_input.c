/* Bad input over the whole C API (issue 7): every pointer argument NULL, NaN and infinities in
 * every floating-point input, struct_size below and above the library's, unknown enum values,
 * zero and absurd counts and indices. Each must fail with a clear status and a message naming
 * the argument or field, and leave the handles it was given usable. Hostile files are in
 * test_hostile_files.c, failing callbacks in test_bad_callbacks.c. */
#include <stddef.h>
#include <stdint.h>

#include "gmc_bad_input.h"

/* ---- Sweeping one input of a call through bad values ---- */

/* A call with one caller-filled input (a struct or an array): `attempt(input, context)` makes
 * the call and frees what it creates; `usable(context)` checks the handles it used still work. */
typedef struct input_call {
  const char *what;
  const void *defaults; /* a good input */
  size_t size;          /* its size in bytes */
  gmc_status (*attempt)(const void *input, void *context);
  void (*usable)(void *context);
  void *context;
} input_call;

/* Room for the largest input, plus the bytes a newer header could add after it. */
#define NEWER_BYTES 64
static union {
  max_align_t align;
  unsigned char bytes[1024];
} scratch;

/* Calls `call` on its defaults with `value` (`value_size` bytes) at byte `offset`, and checks the
 * result is `expected`, naming `needle` unless it is OK; then that its handles are usable. */
static void check_value(const input_call *call, size_t offset, const void *value, size_t value_size,
                        const char *label, gmc_status expected, const char *needle) {
  gmc_status status;
  const char *message;
  CHECK(call->size + NEWER_BYTES <= sizeof scratch.bytes && offset + value_size <= call->size + NEWER_BYTES);
  memcpy(scratch.bytes, call->defaults, call->size);
  memset(scratch.bytes + call->size, 0xAB, NEWER_BYTES);
  memcpy(scratch.bytes + offset, value, value_size);
  status = call->attempt(scratch.bytes, call->context);
  message = gmc_check_last_error();
  if (status != expected || (expected != GMC_STATUS_OK && strstr(message, needle) == NULL)) {
    fprintf(stderr, "%s with %s: status %d (%s), expected %d naming \"%s\"; message: %s\n", call->what, label,
            (int)status, gmc_status_str(status), (int)expected, needle, message);
    gmc_check_failures++;
  }
  if (call->usable != NULL) call->usable(call->context);
}

/* Each of `count` doubles from byte `offset` on set in turn to NaN, +inf and -inf is refused,
 * naming `needle`. */
static void check_non_finite(const input_call *call, size_t offset, size_t count, const char *needle) {
  static const double values[3] = {NAN, INFINITY, -INFINITY};
  char label[96];
  size_t i;
  int v;
  for (i = 0; i < count; i++) {
    for (v = 0; v < 3; v++) {
      snprintf(label, sizeof label, "%s (double %zu) = %g", needle, i, values[v]);
      check_value(call, offset + i * sizeof(double), &values[v], sizeof(double), label,
                  GMC_STATUS_INVALID_ARGUMENT, needle);
    }
  }
}

#define CHECK_NON_FINITE_FIELD(call, type, member, needle) \
  check_non_finite(call, offsetof(type, member), sizeof(((type *)0)->member) / sizeof(double), needle)

/* Values past the last known one of a `uint32_t` enum field are refused, naming `needle`. */
static void check_unknown_enum(const input_call *call, size_t offset, uint32_t first_unknown, const char *needle) {
  const uint32_t values[4] = {first_unknown, first_unknown + 1, 0x80000000u, UINT32_MAX};
  char label[96];
  int v;
  for (v = 0; v < 4; v++) {
    snprintf(label, sizeof label, "%s = %lu", needle, (unsigned long)values[v]);
    check_value(call, offset, &values[v], sizeof values[v], label, GMC_STATUS_INVALID_ARGUMENT, needle);
  }
}

/* A `size_t` or `uint32_t` field set to `value` gives `expected`, naming `needle`. */
static void check_size(const input_call *call, size_t offset, size_t value, gmc_status expected, const char *needle) {
  char label[96];
  snprintf(label, sizeof label, "%s = %zu", needle, value);
  check_value(call, offset, &value, sizeof value, label, expected, needle);
}

static void check_u32(const input_call *call, size_t offset, uint32_t value, gmc_status expected, const char *needle) {
  char label[96];
  snprintf(label, sizeof label, "%s = %lu", needle, (unsigned long)value);
  check_value(call, offset, &value, sizeof value, label, expected, needle);
}

/* The end of a struct's first published layout, whose last field was `member`. */
#define FIRST_LAYOUT(type, member) (offsetof(type, member) + sizeof(((type *)0)->member))

/* The documented struct_size rule: below the first published layout (`first_layout` bytes) is
 * refused; that layout, and a larger size (a newer header), are accepted, the library reading
 * only the fields it knows. The struct starts at offset 0 of the input. */
static void check_struct_size(const input_call *call, size_t first_layout) {
  check_u32(call, 0, 0, GMC_STATUS_INVALID_ARGUMENT, "struct_size");
  check_u32(call, 0, 4, GMC_STATUS_INVALID_ARGUMENT, "struct_size");
  check_u32(call, 0, (uint32_t)(call->size / 2), GMC_STATUS_INVALID_ARGUMENT, "struct_size");
  check_u32(call, 0, (uint32_t)(first_layout - 1), GMC_STATUS_INVALID_ARGUMENT, "struct_size");
  check_u32(call, 0, (uint32_t)first_layout, GMC_STATUS_OK, "");
  check_u32(call, 0, (uint32_t)(call->size + NEWER_BYTES), GMC_STATUS_OK, "");
  check_u32(call, 0, UINT32_MAX, GMC_STATUS_OK, "");
}

/* ---- Handles shared by the calls ---- */

static const gmc_gripper *gripper;
static const gmc_object *object;
static const gmc_evaluator *quality_evaluator, *builtin_evaluator;

static void no_handle(void *context) { (void)context; }
static void quality_evaluator_works(void *context) { evaluator_works((const gmc_evaluator *)context); }
static void gripper_and_object_work(void *context) {
  (void)context;
  gripper_works(gripper);
  object_works(object);
}
static void builtin_and_object_work(void *context) {
  (void)context;
  evaluator_works(builtin_evaluator);
  object_works(object);
}

/* ---- Poses, matrices, dual quaternions ---- */

static const double IDENTITY_MATRIX[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
static const double IDENTITY_DUAL_QUATERNION[8] = {1, 0, 0, 0, 0, 0, 0, 0};
static const double POINT[3] = {0.1, 0.2, 0.3};

static gmc_status compose_outer(const void *input, void *context) {
  gmc_pose out;
  (void)context;
  return gmc_pose_compose((const gmc_pose *)input, &BAD_INPUT_IDENTITY, &out);
}
static gmc_status compose_inner(const void *input, void *context) {
  gmc_pose out;
  (void)context;
  return gmc_pose_compose(&BAD_INPUT_IDENTITY, (const gmc_pose *)input, &out);
}
static gmc_status inverse(const void *input, void *context) {
  gmc_pose out;
  (void)context;
  return gmc_pose_inverse((const gmc_pose *)input, &out);
}
static gmc_status transform_pose(const void *input, void *context) {
  double out[3];
  (void)context;
  return gmc_pose_transform_point((const gmc_pose *)input, POINT, out);
}
static gmc_status transform_point(const void *input, void *context) {
  double out[3];
  (void)context;
  return gmc_pose_transform_point(&BAD_INPUT_IDENTITY, (const double *)input, out);
}
static gmc_status to_matrix(const void *input, void *context) {
  double out[16];
  (void)context;
  return gmc_pose_to_matrix((const gmc_pose *)input, out);
}
static gmc_status to_dual_quaternion(const void *input, void *context) {
  double out[8];
  (void)context;
  return gmc_pose_to_dual_quaternion((const gmc_pose *)input, out);
}
static gmc_status from_matrix(const void *input, void *context) {
  gmc_pose out;
  (void)context;
  return gmc_pose_from_matrix((const double *)input, &out);
}
static gmc_status from_dual_quaternion(const void *input, void *context) {
  gmc_pose out;
  (void)context;
  return gmc_pose_from_dual_quaternion((const double *)input, &out);
}
static gmc_status evaluate_grasp(const void *input, void *context) {
  gmc_grasp_result result;
  return gmc_evaluator_evaluate((const gmc_evaluator *)context, (const gmc_pose *)input, &result, NULL, 0, NULL, 0);
}
static gmc_status learn_from_demonstration(const void *input, void *context) {
  gmc_learner *learner = NULL;
  gmc_status status = gmc_learner_new((const gmc_evaluator *)context, (const gmc_pose *)input, 1, NULL, &learner);
  gmc_learner_free(learner);
  return status;
}

static void non_finite_poses(void) {
  const input_call pose_calls[] = {
      {"gmc_pose_compose", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), compose_outer, no_handle, NULL},
      {"gmc_pose_compose", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), compose_inner, no_handle, NULL},
      {"gmc_pose_inverse", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), inverse, no_handle, NULL},
      {"gmc_pose_transform_point", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), transform_pose, no_handle, NULL},
      {"gmc_pose_to_matrix", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), to_matrix, no_handle, NULL},
      {"gmc_pose_to_dual_quaternion", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), to_dual_quaternion, no_handle, NULL},
      {"gmc_evaluator_evaluate", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), evaluate_grasp, quality_evaluator_works,
       (void *)quality_evaluator},
      {"gmc_learner_new", &BAD_INPUT_IDENTITY, sizeof(gmc_pose), learn_from_demonstration, quality_evaluator_works,
       (void *)quality_evaluator},
  };
  const char *needles[] = {"outer", "inner", "pose", "pose", "pose", "pose", "grasp", "demonstrations[0]"};
  const input_call point = {"gmc_pose_transform_point", POINT, sizeof POINT, transform_point, no_handle, NULL};
  const input_call matrix = {"gmc_pose_from_matrix", IDENTITY_MATRIX, sizeof IDENTITY_MATRIX, from_matrix,
                             no_handle, NULL};
  const input_call dual = {"gmc_pose_from_dual_quaternion", IDENTITY_DUAL_QUATERNION,
                           sizeof IDENTITY_DUAL_QUATERNION, from_dual_quaternion, no_handle, NULL};
  size_t i;
  for (i = 0; i < sizeof pose_calls / sizeof pose_calls[0]; i++) {
    check_non_finite(&pose_calls[i], 0, 7, needles[i]);
  }
  check_non_finite(&point, 0, 3, "point");
  check_non_finite(&matrix, 0, 16, "matrix");
  check_non_finite(&dual, 0, 8, "dual_quaternion");
}

static void null_pose_arguments(void) {
  gmc_pose out;
  double values[16];
  CHECK_NULL(gmc_pose_compose(NULL, &BAD_INPUT_IDENTITY, &out), "outer");
  CHECK_NULL(gmc_pose_compose(&BAD_INPUT_IDENTITY, NULL, &out), "inner");
  CHECK_NULL(gmc_pose_compose(&BAD_INPUT_IDENTITY, &BAD_INPUT_IDENTITY, NULL), "out");
  CHECK_NULL(gmc_pose_inverse(NULL, &out), "pose");
  CHECK_NULL(gmc_pose_inverse(&BAD_INPUT_IDENTITY, NULL), "out");
  CHECK_NULL(gmc_pose_transform_point(NULL, POINT, values), "pose");
  CHECK_NULL(gmc_pose_transform_point(&BAD_INPUT_IDENTITY, NULL, values), "point");
  CHECK_NULL(gmc_pose_transform_point(&BAD_INPUT_IDENTITY, POINT, NULL), "out");
  CHECK_NULL(gmc_pose_from_matrix(NULL, &out), "matrix");
  CHECK_NULL(gmc_pose_from_matrix(IDENTITY_MATRIX, NULL), "out");
  CHECK_NULL(gmc_pose_to_matrix(NULL, values), "pose");
  CHECK_NULL(gmc_pose_to_matrix(&BAD_INPUT_IDENTITY, NULL), "out");
  CHECK_NULL(gmc_pose_from_dual_quaternion(NULL, &out), "dual_quaternion");
  CHECK_NULL(gmc_pose_from_dual_quaternion(IDENTITY_DUAL_QUATERNION, NULL), "out");
  CHECK_NULL(gmc_pose_to_dual_quaternion(NULL, values), "pose");
  CHECK_NULL(gmc_pose_to_dual_quaternion(&BAD_INPUT_IDENTITY, NULL), "out");
}

/* ---- Errors and versions ---- */

static void error_and_version_functions(void) {
  gmc_pose inverted;
  size_t length = 0;
  char small[2];
  CHECK(strcmp(gmc_status_str(INT32_MIN), "unknown status") == 0);
  CHECK(strcmp(gmc_status_str(INT32_MAX), "unknown status") == 0);
  CHECK(strcmp(gmc_status_str(-1), "unknown status") == 0);
  CHECK(gmc_version() != NULL && gmc_abi_version() == GMC_ABI_VERSION);
  /* A failure leaves a message; these calls report on it without changing it. */
  CHECK_NULL(gmc_pose_inverse(NULL, &inverted), "pose");
  CHECK(gmc_last_error_message(NULL, 0, NULL) == GMC_STATUS_NULL_POINTER);
  CHECK(gmc_last_error_message(NULL, 8, &length) == GMC_STATUS_NULL_POINTER);
  CHECK(gmc_last_error_message(small, sizeof small, &length) == GMC_STATUS_BUFFER_TOO_SMALL);
  CHECK(length == gmc_last_error_length() && length > 0);
  CHECK(strstr(gmc_check_last_error(), "`pose`") != NULL);
}

/* ---- Grasp Wrench Space ---- */

/* Four contacts squeezing a unit cube from ±x and ±y. */
static const gmc_contact SQUEEZE[4] = {
    {{0.5, 0.0, 0.0}, {-1.0, 0.0, 0.0}},
    {{-0.5, 0.0, 0.0}, {1.0, 0.0, 0.0}},
    {{0.0, 0.5, 0.0}, {0.0, -1.0, 0.0}},
    {{0.0, -0.5, 0.0}, {0.0, 1.0, 0.0}},
};

static gmc_status gws_with_params(const void *input, void *context) {
  gmc_gws_result result;
  (void)context;
  return gmc_gws_evaluate(SQUEEZE, 4, (const gmc_gws_params *)input, &result);
}
static gmc_status gws_with_contacts(const void *input, void *context) {
  gmc_gws_result result;
  return gmc_gws_evaluate((const gmc_contact *)input, 4, (const gmc_gws_params *)context, &result);
}

static void bad_gws_input(void) {
  gmc_gws_params params;
  gmc_gws_result result;
  input_call call = {"gmc_gws_evaluate", NULL, sizeof params, gws_with_params, no_handle, NULL};
  const input_call contacts = {"gmc_gws_evaluate", SQUEEZE, sizeof SQUEEZE, gws_with_contacts, no_handle, &params};
  CHECK_OK(gmc_gws_params_default(&params));
  call.defaults = &params;
  CHECK_NON_FINITE_FIELD(&call, gmc_gws_params, friction, "friction");
  CHECK_NON_FINITE_FIELD(&call, gmc_gws_params, torque_reference, "torque_reference");
  CHECK_NON_FINITE_FIELD(&call, gmc_gws_params, torque_scale, "torque_scale");
  CHECK_NON_FINITE_FIELD(&call, gmc_gws_params, torsional_friction, "torsional_friction");
  check_unknown_enum(&call, offsetof(gmc_gws_params, method), 2, "method");
  check_u32(&call, offsetof(gmc_gws_params, cone_edges), 0, GMC_STATUS_INVALID_ARGUMENT, "cone_edges");
  check_u32(&call, offsetof(gmc_gws_params, cone_edges), UINT32_MAX, GMC_STATUS_INVALID_ARGUMENT, "wrenches");
  check_struct_size(&call, FIRST_LAYOUT(gmc_gws_params, torsional_friction));
  check_non_finite(&contacts, 0, 4 * 6, "contact");
  CHECK_NULL(gmc_gws_params_default(NULL), "params");
  CHECK_NULL(gmc_gws_evaluate(NULL, 4, &params, &result), "contacts");
  CHECK_NULL(gmc_gws_evaluate(SQUEEZE, 4, NULL, &result), "params");
  CHECK_NULL(gmc_gws_evaluate(SQUEEZE, 4, &params, NULL), "out");
  CHECK_OK(gmc_gws_evaluate(NULL, 0, &params, &result));
  CHECK_STATUS(gmc_gws_evaluate(SQUEEZE, SIZE_MAX, &params, &result), GMC_STATUS_INVALID_ARGUMENT, "wrenches");
  CHECK_STATUS(gmc_gws_evaluate(SQUEEZE, SIZE_MAX / sizeof(gmc_contact) + 1, &params, &result),
               GMC_STATUS_INVALID_ARGUMENT, "wrenches");
}

/* ---- Objects ---- */

static const double TETRAHEDRON[12] = {0, 0, 0, 0.01, 0, 0, 0, 0.01, 0, 0, 0, 0.01};
static const uint32_t TETRAHEDRON_FACES[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};

MADE_AND_FREED(load_with_object_options, const gmc_object *, gmc_object_free,
               gmc_object_load_mesh(GMC_TEST_DATA "/tetrahedron.obj", (const gmc_object_options *)input, &made))
MADE_AND_FREED(object_from_vertices, const gmc_object *, gmc_object_free,
               gmc_object_from_triangles((const double *)input, 4, TETRAHEDRON_FACES, 4, NULL, &made))
MADE_AND_FREED(object_from_faces, const gmc_object *, gmc_object_free,
               gmc_object_from_triangles(TETRAHEDRON, 4, (const uint32_t *)input, 4, NULL, &made))

static void bad_object_input(void) {
  gmc_object_options options;
  gmc_object_info info;
  const gmc_object *out = NULL;
  double vertices[12];
  uint32_t indices[12];
  size_t vertex_count = 0, triangle_count = 0, length = 0;
  char text[64];
  input_call call = {"gmc_object_load_mesh", NULL, sizeof options, load_with_object_options, no_handle, NULL};
  const input_call coordinates = {"gmc_object_from_triangles", TETRAHEDRON, sizeof TETRAHEDRON,
                                  object_from_vertices, no_handle, NULL};
  const input_call faces = {"gmc_object_from_triangles", TETRAHEDRON_FACES, sizeof TETRAHEDRON_FACES,
                            object_from_faces, no_handle, NULL};
  CHECK_OK(gmc_object_options_default(&options));
  call.defaults = &options;
  CHECK_NON_FINITE_FIELD(&call, gmc_object_options, unit_scale, "unit scale");
  check_struct_size(&call, FIRST_LAYOUT(gmc_object_options, unit_scale));
  check_non_finite(&coordinates, 0, 12, "vertex");
  check_u32(&faces, 4 * sizeof(uint32_t), 4, GMC_STATUS_INVALID_ARGUMENT, "triangle 1");
  check_u32(&faces, 4 * sizeof(uint32_t), UINT32_MAX, GMC_STATUS_INVALID_ARGUMENT, "triangle 1");

  CHECK_NULL(gmc_object_options_default(NULL), "options");
  CHECK_NULL(gmc_object_load_mesh(NULL, NULL, &out), "path");
  CHECK_NULL(gmc_object_load_mesh(GMC_TEST_DATA "/tetrahedron.obj", NULL, NULL), "out");
  CHECK_STATUS(gmc_object_load_mesh("", NULL, &out), GMC_STATUS_INVALID_ARGUMENT, "path");
  CHECK_NULL(gmc_object_new_bundled(NULL, NULL, &out), "name");
  CHECK_NULL(gmc_object_new_bundled("plate", NULL, NULL), "out");
  CHECK_STATUS(gmc_object_new_bundled("", NULL, &out), GMC_STATUS_INVALID_ARGUMENT, "name");
  CHECK_STATUS(gmc_object_new_bundled("no such object", NULL, &out), GMC_STATUS_INVALID_ARGUMENT,
               "no such object");
  CHECK_NULL(gmc_object_from_triangles(NULL, 4, TETRAHEDRON_FACES, 4, NULL, &out), "vertices");
  CHECK_NULL(gmc_object_from_triangles(TETRAHEDRON, 4, NULL, 4, NULL, &out), "indices");
  CHECK_NULL(gmc_object_from_triangles(TETRAHEDRON, 4, TETRAHEDRON_FACES, 4, NULL, NULL), "out");
  CHECK_STATUS(gmc_object_from_triangles(TETRAHEDRON, 4, TETRAHEDRON_FACES, 0, NULL, &out),
               GMC_STATUS_INVALID_ARGUMENT, "triangles");
  CHECK_STATUS(gmc_object_from_triangles(TETRAHEDRON, 0, TETRAHEDRON_FACES, 4, NULL, &out),
               GMC_STATUS_INVALID_ARGUMENT, "vertex");
  CHECK_STATUS(gmc_object_from_triangles(TETRAHEDRON, SIZE_MAX, TETRAHEDRON_FACES, 4, NULL, &out),
               GMC_STATUS_INVALID_ARGUMENT, "vertex_count");
  CHECK_STATUS(gmc_object_from_triangles(TETRAHEDRON, SIZE_MAX / 24 + 1, TETRAHEDRON_FACES, 4, NULL, &out),
               GMC_STATUS_INVALID_ARGUMENT, "`vertices`");
  CHECK_STATUS(gmc_object_from_triangles(TETRAHEDRON, 4, TETRAHEDRON_FACES, SIZE_MAX, NULL, &out),
               GMC_STATUS_INVALID_ARGUMENT, "triangle_count");
  CHECK(out == NULL);

  CHECK_NULL(gmc_object_properties(NULL, &info), "object");
  CHECK_REFUSED(gmc_object_properties(object, NULL), GMC_STATUS_NULL_POINTER, "`out`", object_works(object));
  CHECK_NULL(gmc_object_warning(NULL, 0, text, sizeof text, &length), "object");
  CHECK_REFUSED(gmc_object_warning(object, SIZE_MAX, text, sizeof text, &length), GMC_STATUS_INVALID_ARGUMENT,
                "index", object_works(object));
  CHECK_NULL(gmc_object_mesh(NULL, vertices, 4, indices, 4, &vertex_count, &triangle_count), "object");
  CHECK_REFUSED(gmc_object_mesh(object, NULL, 4, indices, 4, &vertex_count, &triangle_count),
                GMC_STATUS_NULL_POINTER, "`vertices`", object_works(object));
  CHECK_REFUSED(gmc_object_mesh(object, vertices, 4, NULL, 4, &vertex_count, &triangle_count),
                GMC_STATUS_NULL_POINTER, "`indices`", object_works(object));
  CHECK_REFUSED(gmc_object_mesh(object, vertices, 4, indices, 4, NULL, &triangle_count), GMC_STATUS_NULL_POINTER,
                "`out_vertex_count`", object_works(object));
  CHECK_REFUSED(gmc_object_mesh(object, vertices, 4, indices, 4, &vertex_count, NULL), GMC_STATUS_NULL_POINTER,
                "`out_triangle_count`", object_works(object));
  /* Absurd capacities are harmless: only the items there are get written. */
  CHECK_OK(gmc_object_mesh(object, vertices, SIZE_MAX, indices, SIZE_MAX, &vertex_count, &triangle_count));
  CHECK(vertex_count == 4 && triangle_count == 4);
}

/* ---- Grippers ---- */

MADE_AND_FREED(load_with_gripper_options, const gmc_gripper *, gmc_gripper_free,
               gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", (const gmc_gripper_options *)input, &made))

/* The box gripper's inline spec: one finger closing `left_joint` from 0.05 to 0. */
static gmc_closing_joint closing_joint;
static gmc_status load_with_closing_joint(const void *input, void *context) {
  gmc_gripper_options options;
  (void)context;
  CHECK_OK(gmc_gripper_options_default(&options));
  options.frame_link = "tcp";
  options.closing_joints = (const gmc_closing_joint *)input;
  options.closing_joint_count = 1;
  return load_with_gripper_options(&options, NULL);
}

static void bad_gripper_input(void) {
  gmc_gripper_options options;
  const gmc_gripper *out = NULL;
  const char *search_paths[1] = {NULL};
  gmc_joint_info joint;
  gmc_joint_frame frame;
  gmc_collision_shape shapes[4];
  double vertices[12];
  uint32_t indices[12];
  size_t count = 0, triangle_count = 0, length = 0;
  char text[64];
  input_call call = {"gmc_gripper_load_urdf", NULL, sizeof options, load_with_gripper_options, no_handle, NULL};
  const input_call joint_call = {"gmc_gripper_load_urdf", &closing_joint, sizeof closing_joint,
                                 load_with_closing_joint, no_handle, NULL};
  closing_joint.joint = "left_joint";
  closing_joint.finger = 0;
  closing_joint.open = 0.05;
  closing_joint.closed = 0.0;
  CHECK_OK(gmc_gripper_options_default(&options));
  options.frame_link = "tcp";
  options.closing_joints = &closing_joint;
  options.closing_joint_count = 1;
  call.defaults = &options;
  CHECK_NON_FINITE_FIELD(&call, gmc_gripper_options, approach_axis, "approach");
  check_struct_size(&call, FIRST_LAYOUT(gmc_gripper_options, closing_joint_count));
  check_size(&call, offsetof(gmc_gripper_options, closing_joint_count), SIZE_MAX, GMC_STATUS_INVALID_ARGUMENT,
             "options.closing_joints");
  check_size(&call, offsetof(gmc_gripper_options, search_path_count), SIZE_MAX, GMC_STATUS_NULL_POINTER,
             "options.search_paths");
  CHECK_NON_FINITE_FIELD(&joint_call, gmc_closing_joint, open, "left_joint");
  CHECK_NON_FINITE_FIELD(&joint_call, gmc_closing_joint, closed, "left_joint");
  check_u32(&joint_call, offsetof(gmc_closing_joint, finger), UINT32_MAX, GMC_STATUS_INVALID_ARGUMENT, "finger");

  CHECK_NULL(gmc_gripper_options_default(NULL), "options");
  CHECK_NULL(gmc_gripper_load_urdf(NULL, NULL, &out), "path");
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", NULL, NULL), "out");
  CHECK_STATUS(gmc_gripper_load_urdf("", NULL, &out), GMC_STATUS_INVALID_ARGUMENT, "path");
  CHECK_NULL(gmc_gripper_new_bundled(NULL), "out");
  options.closing_joint_count = 0;
  options.search_paths = search_paths;
  options.search_path_count = 1;
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out), "options.search_paths[0]");
  options.search_paths = NULL;
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out), "options.search_paths");
  options.search_path_count = 0;
  options.closing_joint_count = 1;
  options.closing_joints = NULL;
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out), "options.closing_joints");
  options.closing_joints = &closing_joint;
  options.frame_link = NULL;
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out), "options.frame_link");
  options.frame_link = "tcp";
  closing_joint.joint = NULL;
  CHECK_NULL(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out), "options.closing_joints[0].joint");
  closing_joint.joint = "no_such_joint";
  CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &out),
               GMC_STATUS_INVALID_ARGUMENT, "no_such_joint");
  CHECK(out == NULL);

  CHECK_NULL(gmc_gripper_counts(NULL, &count, NULL, NULL), "gripper");
  CHECK_OK(gmc_gripper_counts(gripper, NULL, NULL, NULL));
  CHECK_NULL(gmc_gripper_link_name(NULL, 0, text, sizeof text, &length), "gripper");
  CHECK_REFUSED(gmc_gripper_link_name(gripper, 0, NULL, sizeof text, &length), GMC_STATUS_NULL_POINTER,
                "`buffer`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_link_name(gripper, 0, text, sizeof text, NULL), GMC_STATUS_NULL_POINTER,
                "`out_length`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_link_name(gripper, SIZE_MAX, text, sizeof text, &length), GMC_STATUS_INVALID_ARGUMENT,
                "index", gripper_works(gripper));
  CHECK_NULL(gmc_gripper_joint_name(NULL, 0, text, sizeof text, &length), "gripper");
  CHECK_REFUSED(gmc_gripper_joint_name(gripper, 0, NULL, sizeof text, &length), GMC_STATUS_NULL_POINTER,
                "`buffer`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_joint_name(gripper, 0, text, sizeof text, NULL), GMC_STATUS_NULL_POINTER,
                "`out_length`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_joint_name(gripper, SIZE_MAX, text, sizeof text, &length),
                GMC_STATUS_INVALID_ARGUMENT, "index", gripper_works(gripper));
  CHECK_NULL(gmc_gripper_joint(NULL, 0, &joint), "gripper");
  CHECK_REFUSED(gmc_gripper_joint(gripper, 0, NULL), GMC_STATUS_NULL_POINTER, "`out`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_joint(gripper, SIZE_MAX, &joint), GMC_STATUS_INVALID_ARGUMENT, "index",
                gripper_works(gripper));
  CHECK_NULL(gmc_gripper_joint_frame(NULL, 0, &frame), "gripper");
  CHECK_REFUSED(gmc_gripper_joint_frame(gripper, 0, NULL), GMC_STATUS_NULL_POINTER, "`out`",
                gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_joint_frame(gripper, SIZE_MAX, &frame), GMC_STATUS_INVALID_ARGUMENT, "index",
                gripper_works(gripper));
  CHECK_NULL(gmc_gripper_link_collisions(NULL, 0, shapes, 4, &count), "gripper");
  CHECK_REFUSED(gmc_gripper_link_collisions(gripper, 0, NULL, 4, &count), GMC_STATUS_NULL_POINTER, "`shapes`",
                gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_link_collisions(gripper, 0, shapes, 4, NULL), GMC_STATUS_NULL_POINTER,
                "`out_count`", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_link_collisions(gripper, SIZE_MAX, shapes, 4, &count), GMC_STATUS_INVALID_ARGUMENT,
                "link", gripper_works(gripper));
  CHECK_NULL(gmc_gripper_collision_mesh(NULL, 0, 0, vertices, 4, indices, 4, &count, &triangle_count), "gripper");
  CHECK_REFUSED(gmc_gripper_collision_mesh(gripper, SIZE_MAX, 0, vertices, 4, indices, 4, &count, &triangle_count),
                GMC_STATUS_INVALID_ARGUMENT, "link", gripper_works(gripper));
  CHECK_REFUSED(gmc_gripper_collision_mesh(gripper, 0, SIZE_MAX, vertices, 4, indices, 4, &count, &triangle_count),
                GMC_STATUS_INVALID_ARGUMENT, "shape", gripper_works(gripper));
  /* The palm's shape is a box, not a mesh. */
  CHECK_REFUSED(gmc_gripper_collision_mesh(gripper, 0, 0, vertices, 4, indices, 4, &count, &triangle_count),
                GMC_STATUS_INVALID_ARGUMENT, "mesh", gripper_works(gripper));
}

/* ---- Evaluators and demonstrations ---- */

MADE_AND_FREED(builtin_with_options, const gmc_evaluator *, gmc_evaluator_free,
               gmc_evaluator_new_builtin(gripper, object, (const gmc_evaluator_options *)input, &made))
MADE_AND_FREED(contact_callback_with_params, const gmc_evaluator *, gmc_evaluator_free,
               gmc_evaluator_new_contact_callback((const gmc_contact_callback *)context, (const gmc_gws_params *)input, &made))
/* The options were accepted when the search ran: INCOMPLETE (its one surface point gave no
 * demonstration) counts as accepted. */
static gmc_status demonstrate_with_options(const void *input, void *context) {
  gmc_demonstration demonstrations[2];
  size_t count = 0;
  gmc_status status;
  (void)context;
  status = gmc_demonstrate(builtin_evaluator, object, (const gmc_demonstration_options *)input, demonstrations, 2,
                           &count);
  return status == GMC_STATUS_INCOMPLETE ? GMC_STATUS_OK : status;
}

static int32_t no_contacts(void *user_data, const gmc_contact_query *query, gmc_contact_result *out) {
  (void)user_data;
  (void)query;
  out->count = 0;
  return 0;
}

static void bad_evaluator_input(void) {
  gmc_evaluator_options options;
  gmc_gws_params params;
  gmc_demonstration_options demonstration;
  gmc_contact_callback contact_callback;
  gmc_quality_callback quality_callback;
  gmc_grasp_result result;
  gmc_demonstration demonstrations[2];
  gmc_contact contacts[4];
  size_t count = 0;
  const gmc_evaluator *out = NULL;
  input_call call = {"gmc_evaluator_new_builtin", NULL, sizeof options, builtin_with_options,
                     gripper_and_object_work, NULL};
  input_call gws = {"gmc_evaluator_new_contact_callback", NULL, sizeof params, contact_callback_with_params,
                    no_handle, &contact_callback};
  input_call demonstrate = {"gmc_demonstrate", NULL, sizeof demonstration, demonstrate_with_options,
                            builtin_and_object_work, NULL};

  CHECK_OK(gmc_evaluator_options_default(&options));
  call.defaults = &options;
  CHECK_NON_FINITE_FIELD(&call, gmc_evaluator_options, gws.friction, "friction");
  CHECK_NON_FINITE_FIELD(&call, gmc_evaluator_options, gws.torsional_friction, "torsional_friction");
  CHECK_NON_FINITE_FIELD(&call, gmc_evaluator_options, contact_prediction, "contact_prediction");
  CHECK_NON_FINITE_FIELD(&call, gmc_evaluator_options, closing_step, "closing_step");
  CHECK_NON_FINITE_FIELD(&call, gmc_evaluator_options, closing_tolerance, "closing_tolerance");
  check_unknown_enum(&call, offsetof(gmc_evaluator_options, gws.method), 2, "method");
  check_u32(&call, offsetof(gmc_evaluator_options, contacts_per_finger), 0, GMC_STATUS_INVALID_ARGUMENT,
            "contacts_per_finger");
  check_u32(&call, offsetof(gmc_evaluator_options, contacts_per_finger), UINT32_MAX, GMC_STATUS_OK, "");
  check_u32(&call, offsetof(gmc_evaluator_options, gws.cone_edges), UINT32_MAX, GMC_STATUS_INVALID_ARGUMENT,
            "wrenches");
  check_u32(&call, offsetof(gmc_evaluator_options, gws.struct_size), 0, GMC_STATUS_INVALID_ARGUMENT, "gws");
  check_struct_size(&call, FIRST_LAYOUT(gmc_evaluator_options, closing_tolerance));

  contact_callback.struct_size = sizeof contact_callback;
  contact_callback.user_data = NULL;
  contact_callback.evaluate = no_contacts;
  contact_callback.destroy = NULL;
  CHECK_OK(gmc_gws_params_default(&params));
  gws.defaults = &params;
  CHECK_NON_FINITE_FIELD(&gws, gmc_gws_params, torque_reference, "torque_reference");
  check_unknown_enum(&gws, offsetof(gmc_gws_params, method), 2, "method");
  check_struct_size(&gws, FIRST_LAYOUT(gmc_gws_params, torsional_friction));

  CHECK_OK(gmc_demonstration_options_default(&demonstration));
  demonstration.count = 1;
  demonstration.max_surface_points = 1;
  demonstration.tilt_rings = 0;
  demonstration.rolls = 1;
  demonstration.depth_steps = 1;
  /* An explicit depth range: NaN in one end only is refused; NaN in both is the gripper's. */
  demonstration.min_depth = -0.01;
  demonstration.max_depth = 0.01;
  demonstrate.defaults = &demonstration;
  {
    const double gripper_depths[2] = {NAN, NAN};
    CHECK(offsetof(gmc_demonstration_options, max_depth) == offsetof(gmc_demonstration_options, min_depth) + 8);
    check_value(&demonstrate, offsetof(gmc_demonstration_options, min_depth), gripper_depths, sizeof gripper_depths,
                "min_depth = max_depth = NaN", GMC_STATUS_OK, "");
  }
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, approach_axis, "approach_axis");
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, max_tilt, "max_tilt");
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, min_depth, "min_depth");
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, max_depth, "max_depth");
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, min_separation, "min_separation");
  CHECK_NON_FINITE_FIELD(&demonstrate, gmc_demonstration_options, surface_spacing, "surface_spacing");
  /* More demonstrations asked for than `out` holds (2) is refused before any evaluation. */
  check_size(&demonstrate, offsetof(gmc_demonstration_options, count), SIZE_MAX, GMC_STATUS_BUFFER_TOO_SMALL, "out");
  check_size(&demonstrate, offsetof(gmc_demonstration_options, count), (size_t)1 << 40, GMC_STATUS_BUFFER_TOO_SMALL,
             "out");
  check_size(&demonstrate, offsetof(gmc_demonstration_options, count), 0, GMC_STATUS_INVALID_ARGUMENT, "count");
  check_u32(&demonstrate, offsetof(gmc_demonstration_options, rolls), 0, GMC_STATUS_INVALID_ARGUMENT, "rolls");
  check_u32(&demonstrate, offsetof(gmc_demonstration_options, rolls), UINT32_MAX, GMC_STATUS_INVALID_ARGUMENT,
            "rolls");
  check_u32(&demonstrate, offsetof(gmc_demonstration_options, depth_steps), UINT32_MAX,
            GMC_STATUS_INVALID_ARGUMENT, "depth_steps");
  check_u32(&demonstrate, offsetof(gmc_demonstration_options, tilt_rings), UINT32_MAX,
            GMC_STATUS_INVALID_ARGUMENT, "tilt_rings");
  /* Without tilt rings, ring directions are not used. */
  check_u32(&demonstrate, offsetof(gmc_demonstration_options, ring_directions), UINT32_MAX, GMC_STATUS_OK, "");
  check_struct_size(&demonstrate, FIRST_LAYOUT(gmc_demonstration_options, max_surface_points));

  CHECK_NULL(gmc_evaluator_options_default(NULL), "options");
  CHECK_NULL(gmc_evaluator_new_builtin(NULL, object, NULL, &out), "gripper");
  CHECK_NULL(gmc_evaluator_new_builtin(gripper, NULL, NULL, &out), "object");
  CHECK_NULL(gmc_evaluator_new_builtin(gripper, object, NULL, NULL), "out");
  CHECK_NULL(gmc_evaluator_new_contact_callback(NULL, NULL, &out), "callback");
  CHECK_NULL(gmc_evaluator_new_contact_callback(&contact_callback, NULL, NULL), "out");
  contact_callback.evaluate = NULL;
  CHECK_NULL(gmc_evaluator_new_contact_callback(&contact_callback, NULL, &out), "callback->evaluate");
  contact_callback.evaluate = no_contacts;
  contact_callback.struct_size = 4;
  CHECK_STATUS(gmc_evaluator_new_contact_callback(&contact_callback, NULL, &out), GMC_STATUS_INVALID_ARGUMENT,
               "struct_size");
  quality_callback.struct_size = sizeof quality_callback;
  quality_callback.user_data = NULL;
  quality_callback.evaluate = NULL;
  quality_callback.destroy = NULL;
  CHECK_NULL(gmc_evaluator_new_quality_callback(NULL, &out), "callback");
  CHECK_NULL(gmc_evaluator_new_quality_callback(&quality_callback, &out), "callback->evaluate");
  quality_callback.evaluate = bad_input_unit_quality;
  CHECK_NULL(gmc_evaluator_new_quality_callback(&quality_callback, NULL), "out");
  quality_callback.struct_size = 0;
  CHECK_STATUS(gmc_evaluator_new_quality_callback(&quality_callback, &out), GMC_STATUS_INVALID_ARGUMENT,
               "struct_size");
  CHECK(out == NULL);

  CHECK_NULL(gmc_evaluator_evaluate(NULL, &BAD_INPUT_IDENTITY, &result, NULL, 0, NULL, 0), "evaluator");
  CHECK_REFUSED(gmc_evaluator_evaluate(builtin_evaluator, NULL, &result, NULL, 0, NULL, 0), GMC_STATUS_NULL_POINTER,
                "`grasp`", evaluator_works(builtin_evaluator));
  CHECK_REFUSED(gmc_evaluator_evaluate(builtin_evaluator, &BAD_INPUT_IDENTITY, NULL, NULL, 0, NULL, 0),
                GMC_STATUS_NULL_POINTER, "`out`", evaluator_works(builtin_evaluator));
  CHECK_REFUSED(gmc_evaluator_evaluate(builtin_evaluator, &BAD_INPUT_IDENTITY, &result, NULL, 4, NULL, 0),
                GMC_STATUS_NULL_POINTER, "`contacts`", evaluator_works(builtin_evaluator));
  CHECK_REFUSED(gmc_evaluator_evaluate(builtin_evaluator, &BAD_INPUT_IDENTITY, &result, contacts, 4, NULL, 4),
                GMC_STATUS_NULL_POINTER, "`joint_values`", evaluator_works(builtin_evaluator));

  CHECK_NULL(gmc_demonstration_options_default(NULL), "options");
  CHECK_NULL(gmc_demonstrate(NULL, object, &demonstration, demonstrations, 2, &count), "evaluator");
  CHECK_REFUSED(gmc_demonstrate(builtin_evaluator, NULL, &demonstration, demonstrations, 2, &count),
                GMC_STATUS_NULL_POINTER, "`object`", evaluator_works(builtin_evaluator));
  CHECK_REFUSED(gmc_demonstrate(builtin_evaluator, object, &demonstration, NULL, 2, &count),
                GMC_STATUS_NULL_POINTER, "`out`", evaluator_works(builtin_evaluator));
  CHECK_REFUSED(gmc_demonstrate(builtin_evaluator, object, &demonstration, demonstrations, 2, NULL),
                GMC_STATUS_NULL_POINTER, "`out_count`", evaluator_works(builtin_evaluator));
}

/* ---- Learners ---- */

static const gmc_pose DEMONSTRATIONS[2] = {
    {{0.0, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}},
    {{0.01, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}},
};
static double learner_covariances[72];
static gmc_learner_options small_learner_options;

MADE_AND_FREED(learner_with_options, gmc_learner *, gmc_learner_free,
               gmc_learner_new((const gmc_evaluator *)context, DEMONSTRATIONS, 2, (const gmc_learner_options *)input, &made))
static gmc_status learner_with_covariances(const void *input, void *context) {
  gmc_learner_options options = small_learner_options;
  options.dart_covariances = (const double *)input;
  return learner_with_options(&options, context);
}

static int32_t stop_at_once(void *user_data, const gmc_learner_progress *progress) {
  (void)user_data;
  (void)progress;
  return 1;
}

static void bad_learner_input(void) {
  gmc_learner *learner = NULL;
  gmc_learner_statistics stats;
  gmc_learned_grasp grasps[2];
  gmc_chain_sample chain[2];
  gmc_found_grasp found[2];
  size_t count = 0, i;
  struct {
    gmc_learner_statistics stats;
    unsigned char newer[NEWER_BYTES];
  } newer;
  input_call call = {"gmc_learner_new", &small_learner_options, sizeof small_learner_options, learner_with_options,
                     quality_evaluator_works, NULL};
  input_call covariances = {"gmc_learner_new", learner_covariances, sizeof learner_covariances,
                            learner_with_covariances, quality_evaluator_works, NULL};
  call.context = covariances.context = (void *)quality_evaluator;
  CHECK_OK(gmc_learner_options_default(&small_learner_options));
  small_learner_options.sketch_size = 20;
  small_learner_options.subsample = 10;
  small_learner_options.burn_in = 2;
  small_learner_options.sketch_max_evaluations = 100;
  for (i = 0; i < 72; i++) learner_covariances[i] = (i % 36) % 7 == 0 ? 1e-4 : 0.0;

  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, translation_weight, "translation_weight");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, kernel_length_unit, "kernel_length_unit");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, kernel_width, "kernel_width");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, proposal_scale, "proposal_scale");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, position_noise, "position_noise");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, rotation_noise, "rotation_noise");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, walk_position_step, "walk_position_step");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, walk_rotation_step, "walk_rotation_step");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, dart_probability, "dart_probability");
  CHECK_NON_FINITE_FIELD(&call, gmc_learner_options, dart_radius, "dart_radius");
  check_non_finite(&covariances, 0, 72, "dart_covariances");
  check_unknown_enum(&call, offsetof(gmc_learner_options, algorithm), 2, "algorithm");
  check_unknown_enum(&call, offsetof(gmc_learner_options, bias), 3, "bias");
  check_size(&call, offsetof(gmc_learner_options, sketch_size), 0, GMC_STATUS_INVALID_ARGUMENT, "sketch_size");
  /* Drawing stops at sketch_max_evaluations, whatever the size asked for. */
  check_size(&call, offsetof(gmc_learner_options, sketch_size), SIZE_MAX, GMC_STATUS_OK, "");
  check_size(&call, offsetof(gmc_learner_options, subsample), 0, GMC_STATUS_INVALID_ARGUMENT, "subsample");
  check_size(&call, offsetof(gmc_learner_options, subsample), SIZE_MAX, GMC_STATUS_OK, "");
  check_size(&call, offsetof(gmc_learner_options, burn_in), SIZE_MAX, GMC_STATUS_OK, "");
  check_struct_size(&call, FIRST_LAYOUT(gmc_learner_options, sketch_seed));

  CHECK_NULL(gmc_learner_options_default(NULL), "out");
  CHECK_NULL(gmc_learner_new(NULL, DEMONSTRATIONS, 2, NULL, &learner), "evaluator");
  CHECK_NULL(gmc_learner_new(quality_evaluator, NULL, 2, NULL, &learner), "demonstrations");
  CHECK_NULL(gmc_learner_new(quality_evaluator, DEMONSTRATIONS, 2, NULL, NULL), "out");
  CHECK_STATUS(gmc_learner_new(quality_evaluator, DEMONSTRATIONS, 0, NULL, &learner), GMC_STATUS_INVALID_ARGUMENT,
               "count");
  CHECK_STATUS(gmc_learner_new(quality_evaluator, DEMONSTRATIONS, SIZE_MAX, NULL, &learner),
               GMC_STATUS_INVALID_ARGUMENT, "count");
  CHECK_STATUS(gmc_learner_new(quality_evaluator, DEMONSTRATIONS, SIZE_MAX / sizeof(gmc_pose) + 1, NULL, &learner),
               GMC_STATUS_INVALID_ARGUMENT, "count");
  CHECK(learner == NULL);

  CHECK_OK(gmc_learner_new(quality_evaluator, DEMONSTRATIONS, 2, &small_learner_options, &learner));
  CHECK_NULL(gmc_learner_run(NULL, 1, NULL, NULL), "learner");
  /* An absurd run cancelled at once, then continued. */
  CHECK_REFUSED(gmc_learner_run(learner, SIZE_MAX, stop_at_once, NULL), GMC_STATUS_CANCELLED, "progress",
                learner_works(learner));
  CHECK_NULL(gmc_learner_grasps(NULL, grasps, 2, &count), "learner");
  CHECK_REFUSED(gmc_learner_grasps(learner, NULL, 2, &count), GMC_STATUS_NULL_POINTER, "`out`",
                learner_works(learner));
  CHECK_REFUSED(gmc_learner_grasps(learner, grasps, 2, NULL), GMC_STATUS_NULL_POINTER, "`out_count`",
                learner_works(learner));
  CHECK_NULL(gmc_learner_chain(NULL, chain, 2, &count), "learner");
  CHECK_REFUSED(gmc_learner_chain(learner, NULL, 2, &count), GMC_STATUS_NULL_POINTER, "`out`",
                learner_works(learner));
  CHECK_REFUSED(gmc_learner_chain(learner, chain, 2, NULL), GMC_STATUS_NULL_POINTER, "`out_count`",
                learner_works(learner));
  CHECK_NULL(gmc_learner_found_grasps(NULL, found, 2, &count), "learner");
  CHECK_REFUSED(gmc_learner_found_grasps(learner, NULL, 2, &count), GMC_STATUS_NULL_POINTER, "`out`",
                learner_works(learner));
  CHECK_REFUSED(gmc_learner_found_grasps(learner, found, 2, NULL), GMC_STATUS_NULL_POINTER, "`out_count`",
                learner_works(learner));
  CHECK_NULL(gmc_learner_stats(NULL, &stats), "learner");
  CHECK_REFUSED(gmc_learner_stats(learner, NULL), GMC_STATUS_NULL_POINTER, "`out`", learner_works(learner));
  stats.struct_size = 0;
  CHECK_REFUSED(gmc_learner_stats(learner, &stats), GMC_STATUS_INVALID_ARGUMENT, "struct_size",
                learner_works(learner));
  /* A newer header's larger struct: the library's fields are written, nothing after them. */
  memset(&newer, 0xAB, sizeof newer);
  newer.stats.struct_size = sizeof newer;
  CHECK_OK(gmc_learner_stats(learner, &newer.stats));
  CHECK(newer.stats.struct_size == sizeof newer && newer.stats.iterations > 0);
  for (i = 0; i < NEWER_BYTES; i++) CHECK(newer.newer[i] == 0xAB);
  gmc_learner_free(learner);
  gmc_learner_free(NULL);
}

/* ---- Samplers ---- */

static int32_t gaussian(void *user_data, const double *x, size_t dim, double *log_density) {
  size_t i;
  (void)user_data;
  *log_density = 0.0;
  for (i = 0; i < dim; i++) *log_density -= 0.5 * x[i] * x[i];
  return 0;
}

static const double START[2] = {0.1, -0.2};
static const double MODES[4] = {-1.0, 0.0, 1.0, 0.0};
static const double SAMPLER_COVARIANCES[8] = {0.1, 0.0, 0.0, 0.1, 0.1, 0.0, 0.0, 0.1};
static gmc_sampler_options small_sampler_options;

static gmc_log_density gaussian_target(void) {
  gmc_log_density target;
  target.struct_size = sizeof target;
  target.user_data = NULL;
  target.evaluate = gaussian;
  target.destroy = NULL;
  return target;
}

static gmc_status sampler_with(const double *start, const gmc_sampler_options *options) {
  gmc_log_density target = gaussian_target();
  gmc_sampler *sampler = NULL;
  gmc_status status = gmc_sampler_new_euclidean(2, start, &target, options, &sampler);
  gmc_sampler_free(sampler);
  return status;
}
static gmc_status sampler_with_options(const void *input, void *context) {
  (void)context;
  return sampler_with(START, (const gmc_sampler_options *)input);
}
static gmc_status sampler_from(const void *input, void *context) {
  (void)context;
  return sampler_with((const double *)input, NULL);
}
static gmc_status sampler_with_modes(const void *input, void *context) {
  gmc_sampler_options options = *(const gmc_sampler_options *)context;
  options.dart_modes = (const double *)input;
  return sampler_with(START, &options);
}
static gmc_status sampler_with_covariances(const void *input, void *context) {
  gmc_sampler_options options = *(const gmc_sampler_options *)context;
  options.dart_covariances = (const double *)input;
  return sampler_with(START, &options);
}

static void bad_sampler_input(void) {
  gmc_sampler_options darting;
  gmc_log_density target = gaussian_target();
  gmc_sampler *sampler = NULL;
  gmc_sampler_stats stats;
  double samples[4];
  input_call call = {"gmc_sampler_new_euclidean", &small_sampler_options, sizeof small_sampler_options,
                     sampler_with_options, no_handle, NULL};
  const input_call start = {"gmc_sampler_new_euclidean", START, sizeof START, sampler_from, no_handle, NULL};
  input_call darting_call = {"gmc_sampler_new_euclidean", NULL, sizeof darting, sampler_with_options, no_handle, NULL};
  const input_call modes = {"gmc_sampler_new_euclidean", MODES, sizeof MODES, sampler_with_modes, no_handle,
                            &darting};
  const input_call covariances = {"gmc_sampler_new_euclidean", SAMPLER_COVARIANCES, sizeof SAMPLER_COVARIANCES,
                                  sampler_with_covariances, no_handle, &darting};
  CHECK_OK(gmc_sampler_options_default(&small_sampler_options));
  small_sampler_options.burn_in = 2;
  small_sampler_options.subsample = 2;
  darting = small_sampler_options;
  darting.dart_probability = 0.5;
  darting.dart_modes = MODES;
  darting.dart_mode_count = 2;
  darting.dart_covariances = SAMPLER_COVARIANCES;
  darting_call.defaults = &darting;

  CHECK_NON_FINITE_FIELD(&call, gmc_sampler_options, proposal_scale, "proposal_scale");
  CHECK_NON_FINITE_FIELD(&call, gmc_sampler_options, noise, "noise");
  CHECK_NON_FINITE_FIELD(&call, gmc_sampler_options, kernel_width, "kernel_width");
  CHECK_NON_FINITE_FIELD(&call, gmc_sampler_options, dart_probability, "dart_probability");
  CHECK_NON_FINITE_FIELD(&darting_call, gmc_sampler_options, dart_radius, "dart_radius");
  check_non_finite(&start, 0, 2, "start");
  check_non_finite(&modes, 0, 4, "dart_modes");
  check_non_finite(&covariances, 0, 8, "dart_covariances");
  check_unknown_enum(&call, offsetof(gmc_sampler_options, algorithm), 2, "algorithm");
  check_size(&call, offsetof(gmc_sampler_options, subsample), 0, GMC_STATUS_INVALID_ARGUMENT, "subsample");
  check_size(&call, offsetof(gmc_sampler_options, subsample), SIZE_MAX, GMC_STATUS_OK, "");
  check_size(&darting_call, offsetof(gmc_sampler_options, dart_mode_count), 0, GMC_STATUS_INVALID_ARGUMENT,
             "dart_mode");
  check_size(&darting_call, offsetof(gmc_sampler_options, dart_mode_count), SIZE_MAX, GMC_STATUS_INVALID_ARGUMENT,
             "dart_mode_count");
  check_size(&darting_call, offsetof(gmc_sampler_options, dart_mode_count), SIZE_MAX / 16 + 1,
             GMC_STATUS_INVALID_ARGUMENT, "dart_modes");
  check_struct_size(&call, FIRST_LAYOUT(gmc_sampler_options, dart_covariances));

  CHECK_NULL(gmc_sampler_options_default(NULL), "out");
  CHECK_NULL(gmc_sampler_new_euclidean(2, NULL, &target, NULL, &sampler), "start");
  CHECK_NULL(gmc_sampler_new_euclidean(2, START, NULL, NULL, &sampler), "target");
  CHECK_NULL(gmc_sampler_new_euclidean(2, START, &target, NULL, NULL), "out");
  darting.dart_modes = NULL;
  CHECK_NULL(gmc_sampler_new_euclidean(2, START, &target, &darting, &sampler), "options.dart_modes");
  target.evaluate = NULL;
  CHECK_NULL(gmc_sampler_new_euclidean(2, START, &target, NULL, &sampler), "target.evaluate");
  target = gaussian_target();
  target.struct_size = 0;
  CHECK_STATUS(gmc_sampler_new_euclidean(2, START, &target, NULL, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "struct_size");
  target = gaussian_target();
  CHECK_STATUS(gmc_sampler_new_euclidean(0, START, &target, NULL, &sampler), GMC_STATUS_INVALID_ARGUMENT, "dim");
  CHECK_STATUS(gmc_sampler_new_euclidean(SIZE_MAX, START, &target, NULL, &sampler), GMC_STATUS_INVALID_ARGUMENT,
               "`start`");
  CHECK(sampler == NULL);

  CHECK_OK(gmc_sampler_new_euclidean(2, START, &target, &small_sampler_options, &sampler));
  CHECK_NULL(gmc_sampler_run(NULL, 1, samples, NULL), "sampler");
  CHECK_REFUSED(gmc_sampler_run(sampler, SIZE_MAX, samples, NULL), GMC_STATUS_INVALID_ARGUMENT, "iterations",
                sampler_works(sampler));
  stats.struct_size = 0;
  CHECK_REFUSED(gmc_sampler_run(sampler, 1, samples, &stats), GMC_STATUS_INVALID_ARGUMENT, "struct_size",
                sampler_works(sampler));
  CHECK_OK(gmc_sampler_run(sampler, 0, NULL, NULL));
  gmc_sampler_free(sampler);
  gmc_sampler_free(NULL);
}

int main(void) {
  gripper = gmc_fixture_box_gripper();
  object = bad_input_object();
  quality_evaluator = bad_input_quality_evaluator();
  CHECK_OK(gmc_evaluator_new_builtin(gripper, object, NULL, &builtin_evaluator));

  null_pose_arguments();
  non_finite_poses();
  error_and_version_functions();
  bad_gws_input();
  bad_object_input();
  bad_gripper_input();
  bad_evaluator_input();
  bad_learner_input();
  bad_sampler_input();

  gmc_evaluator_free(builtin_evaluator);
  gmc_evaluator_free(quality_evaluator);
  gmc_object_free(object);
  gmc_gripper_free(gripper);
  gmc_evaluator_free(NULL);
  gmc_object_free(NULL);
  gmc_gripper_free(NULL);
  return gmc_check_finish("test_bad_input");
}

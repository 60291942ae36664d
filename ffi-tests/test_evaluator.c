/* Grippers, objects and evaluators through the C API: the built-in evaluator of a box gripper
 * on a cube (answers known by hand), the callback evaluators (including failing ones and the
 * exactly-once destroy), demonstrations, and the load errors. GMC_TEST_DATA is the folder of
 * ffi-tests/data, set by CMake. */
#include <stdint.h>
#include <string.h>

#include "gmc_check.h"
#include "gmc_fixtures.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

static const gmc_pose identity = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};

static void builtin_evaluator(void) {
  const gmc_gripper *gripper = gmc_fixture_box_gripper();
  const gmc_object *object = gmc_fixture_cube();
  const gmc_evaluator *evaluator = NULL;
  gmc_object_info info;
  gmc_grasp_result result;
  gmc_contact contacts[16];
  double joints[8];
  size_t links = 0, joint_count = 0, fingers = 0, length = 0, i;
  char name[32];
  gmc_joint_info joint;

  CHECK_OK(gmc_gripper_counts(gripper, &links, &joint_count, &fingers));
  CHECK(links == 4 && joint_count == 3 && fingers == 2);
  CHECK_OK(gmc_gripper_link_name(gripper, 0, name, sizeof name, &length));
  CHECK(strcmp(name, "palm") == 0 && length == 4);
  CHECK_STATUS(gmc_gripper_link_name(gripper, 0, name, 3, &length), GMC_STATUS_BUFFER_TOO_SMALL, "");
  CHECK(length == 4);
  CHECK_STATUS(gmc_gripper_link_name(gripper, 9, name, sizeof name, &length), GMC_STATUS_INVALID_ARGUMENT, "index");
  for (i = 0; i < joint_count; i++) {
    CHECK_OK(gmc_gripper_joint_name(gripper, i, name, sizeof name, &length));
    CHECK_OK(gmc_gripper_joint(gripper, i, &joint));
    if (strcmp(name, "right_joint") == 0) {
      CHECK(joint.kind == GMC_JOINT_PRISMATIC && joint.mimic_leader >= 0 && joint.mimic_multiplier == 1.0);
      CHECK(joint.lower == 0.0 && joint.upper == 0.05);
    }
  }

  CHECK_OK(gmc_object_properties(object, &info));
  CHECK(info.vertex_count == 8 && info.triangle_count == 12 && info.watertight && info.warning_count == 0);
  CHECK_NEAR(info.volume, 6.4e-5, 1e-15);
  CHECK_NEAR(info.center_of_mass[0], 0.0, 1e-15);
  CHECK_NEAR(info.torque_scale, 0.02 * sqrt(3.0), 1e-12);

  CHECK_OK(gmc_evaluator_new_builtin(gripper, object, NULL, &evaluator));
  /* The evaluator keeps its own references. */
  gmc_gripper_free(gripper);
  gmc_object_free(object);

  /* Fingers close onto the faces y = ±0.02: joints at 0.02, four contacts per finger. */
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &identity, &result, contacts, 16, joints, 8));
  CHECK(result.status == GMC_GRASP_VALID && result.quality > 0.0);
  CHECK(result.contact_count == 8 && result.joint_count == 3);
  for (i = 0; i < result.contact_count; i++) {
    CHECK_NEAR(fabs(contacts[i].point[1]), 0.02, 1e-9);
    CHECK_NEAR(contacts[i].normal[1], contacts[i].point[1] > 0 ? -1.0 : 1.0, 1e-9);
  }
  for (i = 0; i < 3; i++) CHECK(joints[i] == 0.0 || fabs(joints[i] - 0.02) < 1e-9);
  /* A buffer too small for all contacts gets none of them, with the verdict and full count. */
  {
    gmc_contact untouched[2];
    memset(contacts, 0xA5, sizeof contacts);
    memcpy(untouched, contacts, sizeof untouched);
    memset(&result, 0, sizeof result);
    CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &identity, &result, contacts, 2, NULL, 0),
                 GMC_STATUS_BUFFER_TOO_SMALL, "argument `contacts` holds 2 contacts; 8 are needed");
    CHECK(result.status == GMC_GRASP_VALID && result.contact_count == 8 && result.joint_count == 3);
    CHECK(memcmp(untouched, contacts, sizeof untouched) == 0);
    /* Likewise for the joint values, and then the contacts are not copied either. */
    CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &identity, &result, contacts, 16, joints, 2),
                 GMC_STATUS_BUFFER_TOO_SMALL, "argument `joint_values` holds 2 joint values; 3 are needed");
    CHECK(memcmp(untouched, contacts, sizeof untouched) == 0);
    /* NULL with capacity 0: not wanted, the verdict alone. */
    CHECK_OK(gmc_evaluator_evaluate(evaluator, &identity, &result, NULL, 0, NULL, 0));
    CHECK(result.status == GMC_GRASP_VALID && result.contact_count == 8);
  }
  {
    gmc_pose lowered = identity;
    gmc_pose away = identity;
    lowered.position[2] = 0.03;
    away.position[0] = 0.5;
    CHECK_OK(gmc_evaluator_evaluate(evaluator, &lowered, &result, NULL, 0, NULL, 0));
    CHECK(result.status == GMC_GRASP_COLLISION && result.quality == 0.0);
    CHECK_OK(gmc_evaluator_evaluate(evaluator, &away, &result, NULL, 0, NULL, 0));
    CHECK(result.status == GMC_GRASP_NO_CONTACT);
  }
  {
    gmc_pose bad = identity;
    bad.position[0] = NAN;
    CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &bad, &result, NULL, 0, NULL, 0), GMC_STATUS_INVALID_ARGUMENT,
                 "`grasp`");
    CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &identity, &result, NULL, 4, NULL, 0), GMC_STATUS_NULL_POINTER,
                 "`contacts`");
    CHECK_STATUS(gmc_evaluator_evaluate(NULL, &identity, &result, NULL, 0, NULL, 0), GMC_STATUS_NULL_POINTER,
                 "`evaluator`");
  }
  gmc_evaluator_free(evaluator);
}

static void demonstrations(void) {
  const gmc_gripper *gripper = gmc_fixture_box_gripper();
  const gmc_object *object = gmc_fixture_cube();
  const gmc_evaluator *evaluator = NULL;
  gmc_demonstration_options options;
  gmc_demonstration demos[3], again[3];
  gmc_grasp_result result;
  size_t count = 0, count_again = 0, i;
  CHECK_OK(gmc_evaluator_new_builtin(gripper, object, NULL, &evaluator));
  CHECK_OK(gmc_demonstration_options_default(&options));
  options.count = 3;
  options.seed = 11;
  options.min_separation = 0.005;
  CHECK_OK(gmc_demonstrate(evaluator, object, &options, demos, 3, &count));
  CHECK(count == 3);
  for (i = 0; i < count; i++) {
    CHECK_OK(gmc_evaluator_evaluate(evaluator, &demos[i].pose, &result, NULL, 0, NULL, 0));
    CHECK(result.status == GMC_GRASP_VALID && result.quality == demos[i].quality);
  }
  /* The same seed gives the same demonstrations. */
  CHECK_OK(gmc_demonstrate(evaluator, object, &options, again, 3, &count_again));
  CHECK(count_again == count && memcmp(demos, again, sizeof demos) == 0);
  options.rolls = 0;
  CHECK_STATUS(gmc_demonstrate(evaluator, object, &options, demos, 3, &count), GMC_STATUS_INVALID_ARGUMENT, "options");
  gmc_evaluator_free(evaluator);
  gmc_gripper_free(gripper);
  gmc_object_free(object);
}

/* A caller's quality: 1 + x of the grasp position, or a failure chosen by the test. */
typedef struct quality_state {
  int destroyed;
  int calls;
  int mode; /* 0 ok, 1 fail with 7, 2 NaN, 3 negative */
} quality_state;

static int32_t quality_of(void *user_data, const gmc_pose *grasp, double *quality) {
  quality_state *state = (quality_state *)user_data;
  state->calls++;
  switch (state->mode) {
    case 1: return 7;
    case 2: *quality = NAN; return 0;
    case 3: *quality = -1.0; return 0;
    default: *quality = 1.0 + grasp->position[0]; return 0;
  }
}

static void count_destroy(void *user_data) { ((quality_state *)user_data)->destroyed++; }

static void quality_callback(void) {
  quality_state state = {0, 0, 0};
  gmc_quality_callback callback = {sizeof(gmc_quality_callback), &state, quality_of, count_destroy};
  const gmc_evaluator *evaluator = NULL;
  gmc_grasp_result result;
  gmc_pose grasp = identity;
  grasp.position[0] = 0.25;

  CHECK_OK(gmc_evaluator_new_quality_callback(&callback, &evaluator));
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &grasp, &result, NULL, 0, NULL, 0));
  CHECK(result.status == GMC_GRASP_VALID && result.quality == 1.25 && result.contact_count == 0);
  state.mode = 1;
  CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &grasp, &result, NULL, 0, NULL, 0), GMC_STATUS_CALLBACK_FAILED,
               "returned 7");
  state.mode = 2;
  CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &grasp, &result, NULL, 0, NULL, 0), GMC_STATUS_CALLBACK_FAILED,
               "NaN");
  state.mode = 3;
  CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &grasp, &result, NULL, 0, NULL, 0), GMC_STATUS_CALLBACK_FAILED,
               "-1");
  /* The evaluator is still usable after failures. */
  state.mode = 0;
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &grasp, &result, NULL, 0, NULL, 0));
  CHECK(state.destroyed == 0);
  gmc_evaluator_free(evaluator);
  CHECK(state.destroyed == 1 && state.calls == 5);

  /* A refused registration does not call destroy. */
  callback.struct_size = 4;
  CHECK_STATUS(gmc_evaluator_new_quality_callback(&callback, &evaluator), GMC_STATUS_INVALID_ARGUMENT, "struct_size");
  callback.struct_size = sizeof callback;
  callback.evaluate = NULL;
  CHECK_STATUS(gmc_evaluator_new_quality_callback(&callback, &evaluator), GMC_STATUS_NULL_POINTER, "evaluate");
  CHECK(state.destroyed == 1);
}

/* A caller's contacts: six on the unit sphere, or more than the first buffer holds. */
typedef struct contact_state {
  int destroyed;
  size_t wanted; /* how many contacts to report */
  int lie;       /* report more than the capacity without asking */
} contact_state;

static int32_t contacts_of(void *user_data, const gmc_contact_query *query, gmc_contact_result *out) {
  contact_state *state = (contact_state *)user_data;
  size_t i;
  if (query->struct_size < sizeof(gmc_contact_query)) return -3;
  if (state->lie) {
    out->count = out->capacity + 1;
    return 0;
  }
  if (state->wanted > out->capacity) {
    out->count = state->wanted;
    return GMC_CALLBACK_BUFFER_TOO_SMALL;
  }
  for (i = 0; i < state->wanted; i++) {
    int axis = (int)(i / 2) % 3;
    memset(&out->contacts[i], 0, sizeof out->contacts[i]);
    out->contacts[i].point[axis] = (i % 2 == 0) ? 1.0 : -1.0;
    out->contacts[i].normal[axis] = -out->contacts[i].point[axis];
  }
  out->count = state->wanted;
  return 0;
}

static void contact_destroy(void *user_data) { ((contact_state *)user_data)->destroyed++; }

static void contact_callback(void) {
  contact_state state = {0, 6, 0};
  gmc_contact_callback callback = {sizeof(gmc_contact_callback), &state, contacts_of, contact_destroy};
  const gmc_evaluator *evaluator = NULL;
  gmc_gws_params params;
  gmc_gws_result direct;
  gmc_grasp_result result;
  gmc_contact contacts[6];

  CHECK_OK(gmc_gws_params_default(&params));
  CHECK_OK(gmc_evaluator_new_contact_callback(&callback, &params, &evaluator));
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &identity, &result, contacts, 6, NULL, 0));
  CHECK(result.status == GMC_GRASP_VALID && result.contact_count == 6);
  /* ε is that of the contacts themselves. */
  CHECK_OK(gmc_gws_evaluate(contacts, 6, &params, &direct));
  CHECK(result.quality == direct.epsilon);
  /* More room than offered: the callback asks, and is called again with enough. */
  state.wanted = 100;
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &identity, &result, NULL, 0, NULL, 0));
  CHECK(result.status == GMC_GRASP_VALID && result.contact_count == 100);
  /* Claiming more contacts than the buffer holds is a failure, not a read past its end. */
  state.lie = 1;
  CHECK_STATUS(gmc_evaluator_evaluate(evaluator, &identity, &result, NULL, 0, NULL, 0), GMC_STATUS_CALLBACK_FAILED,
               "contacts in a buffer of");
  state.lie = 0;
  /* One contact is no grasp. */
  state.wanted = 1;
  CHECK_OK(gmc_evaluator_evaluate(evaluator, &identity, &result, NULL, 0, NULL, 0));
  CHECK(result.status == GMC_GRASP_NO_CONTACT);
  gmc_evaluator_free(evaluator);
  CHECK(state.destroyed == 1);

  params.friction = -1.0;
  CHECK_STATUS(gmc_evaluator_new_contact_callback(&callback, &params, &evaluator), GMC_STATUS_INVALID_ARGUMENT,
               "friction");
  CHECK(state.destroyed == 1);
}

static void load_errors(void) {
  const gmc_gripper *gripper = (const gmc_gripper *)&identity; /* must stay untouched */
  const gmc_object *object = (const gmc_object *)&identity;
  gmc_gripper_options options;
  gmc_object_options object_options;
  CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/absent.urdf", NULL, &gripper), GMC_STATUS_IO_ERROR,
               "absent.urdf");
  CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/broken.urdf", NULL, &gripper), GMC_STATUS_PARSE_ERROR,
               "broken.urdf");
  CHECK_STATUS(gmc_gripper_load_urdf(NULL, NULL, &gripper), GMC_STATUS_NULL_POINTER, "`path`");
  CHECK_OK(gmc_gripper_options_default(&options));
  options.spec_path = GMC_TEST_DATA "/absent.toml";
  CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &gripper), GMC_STATUS_IO_ERROR,
               "absent.toml");
  {
    /* An inline spec naming a joint the gripper does not have. */
    gmc_closing_joint joints[1] = {{"no_such_joint", 0, 0.05, 0.0}};
    CHECK_OK(gmc_gripper_options_default(&options));
    options.frame_link = "tcp";
    options.closing_joints = joints;
    options.closing_joint_count = 1;
    CHECK_STATUS(gmc_gripper_load_urdf(GMC_TEST_DATA "/box_gripper.urdf", &options, &gripper),
                 GMC_STATUS_INVALID_ARGUMENT, "unknown joint `no_such_joint`");
  }
  CHECK(gripper == (const gmc_gripper *)&identity);
  CHECK_STATUS(gmc_object_load_mesh(GMC_TEST_DATA "/absent.obj", NULL, &object), GMC_STATUS_IO_ERROR, "absent.obj");
  CHECK_STATUS(gmc_object_load_mesh(GMC_TEST_DATA "/box_gripper.urdf", NULL, &object), GMC_STATUS_PARSE_ERROR,
               "urdf");
  CHECK_OK(gmc_object_options_default(&object_options));
  object_options.unit_scale = -1.0;
  CHECK_STATUS(gmc_object_from_triangles(NULL, 0, NULL, 0, &object_options, &object), GMC_STATUS_INVALID_ARGUMENT,
               "");
  {
    const double vertices[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const uint32_t bad_index[3] = {0, 1, 5};
    CHECK_STATUS(gmc_object_from_triangles(vertices, 3, bad_index, 1, NULL, &object), GMC_STATUS_INVALID_ARGUMENT,
                 "triangle 0");
    CHECK_STATUS(gmc_object_from_triangles(NULL, 3, bad_index, 1, NULL, &object), GMC_STATUS_NULL_POINTER,
                 "`vertices`");
  }
  CHECK(object == (const gmc_object *)&identity);
  /* Freeing NULL is fine. */
  gmc_gripper_free(NULL);
  gmc_object_free(NULL);
  gmc_evaluator_free(NULL);
}

/* A caller's quality for demonstrations on the cube: valid on its top face only; counts calls
 * and stops the search (through the progress callback) after `stop_after` evaluations. */
typedef struct top_face_state {
  uint64_t calls;
  uint64_t stop_after; /* 0: never */
  uint64_t reports;
  uint64_t last_evaluations;
  int monotone;
} top_face_state;

static int32_t top_face_quality(void *user_data, const gmc_pose *grasp, double *quality) {
  ((top_face_state *)user_data)->calls++;
  *quality = grasp->position[2] > 0.019 ? 1.0 : 0.0;
  return 0;
}

static int32_t stop_at(void *user_data, const gmc_demonstration_progress *progress) {
  top_face_state *state = (top_face_state *)user_data;
  state->reports++;
  if (progress->evaluations < state->last_evaluations || progress->surface_points_done > progress->surface_points) {
    state->monotone = 0;
  }
  state->last_evaluations = progress->evaluations;
  return state->stop_after != 0 && progress->evaluations == state->stop_after;
}

static void check_statistics_add_up(const gmc_demonstration_statistics *stats, uint64_t calls) {
  CHECK(stats->evaluations_valid + stats->evaluations_collision + stats->evaluations_no_contact +
            stats->evaluations_no_force_closure + stats->evaluations_unscored ==
        stats->evaluations);
  CHECK(stats->evaluations == calls);
  CHECK(stats->evaluating_seconds <= stats->elapsed_seconds);
}

/* Fewer demonstrations than asked: GMC_STATUS_INCOMPLETE with those found written and the
 * verdicts counted; progress and cancellation; a buffer smaller than the count. */
static void demonstration_outcomes(void) {
  const gmc_object *object = gmc_fixture_cube();
  top_face_state state = {0, 0, 0, 0, 1};
  gmc_quality_callback callback = {sizeof(gmc_quality_callback), &state, top_face_quality, NULL};
  const gmc_evaluator *evaluator = NULL;
  gmc_demonstration_options options;
  gmc_demonstration_statistics stats;
  gmc_demonstration demos[50];
  size_t count = 99, i;

  CHECK_OK(gmc_evaluator_new_quality_callback(&callback, &evaluator));
  CHECK_OK(gmc_demonstration_options_default(&options));
  /* One grasp per surface point: on it, along the normal. */
  options.tilt_rings = 0;
  options.rolls = 1;
  options.depth_steps = 1;
  options.min_depth = 0.0;
  options.max_depth = 0.0;
  options.count = 50;
  /* The 4 cm top face holds a few demonstrations 2 cm apart, not 50. */
  CHECK_STATUS(gmc_demonstrate(evaluator, object, &options, demos, 50, &count), GMC_STATUS_INCOMPLETE,
               "the surface is exhausted");
  CHECK(strstr(gmc_check_last_error(), "no force closure") != NULL);
  CHECK(count >= 1 && count < 50);
  for (i = 0; i < count; i++) CHECK(demos[i].pose.position[2] > 0.019 && demos[i].quality == 1.0);

  memset(&stats, 0, sizeof stats);
  stats.struct_size = sizeof stats;
  state.calls = 0;
  CHECK_STATUS(gmc_demonstrate_with_progress(evaluator, object, &options, demos, 50, &count, &stats, stop_at, &state),
               GMC_STATUS_INCOMPLETE, "exhausted");
  CHECK(stats.exhausted && stats.searched + stats.skipped == stats.surface_points);
  CHECK(stats.without_valid_grasp + stats.too_close + count == stats.searched);
  CHECK(stats.evaluations_valid >= count && stats.spacing == options.surface_spacing);
  check_statistics_add_up(&stats, state.calls);
  CHECK(state.reports >= stats.evaluations && state.monotone);

  /* A progress callback that returns nonzero cancels; what was done is reported. */
  state.calls = 0;
  state.stop_after = 10;
  CHECK_STATUS(gmc_demonstrate_with_progress(evaluator, object, &options, demos, 50, &count, &stats, stop_at, &state),
               GMC_STATUS_CANCELLED, "returned 1");
  CHECK(stats.evaluations == 10 && !stats.exhausted);
  check_statistics_add_up(&stats, state.calls);

  /* As many as asked: OK. */
  options.count = 1;
  CHECK_OK(gmc_demonstrate_with_progress(evaluator, object, &options, demos, 1, &count, &stats, NULL, NULL));
  CHECK(count == 1 && stats.evaluations_valid >= 1 && !stats.exhausted);
  /* A buffer smaller than the count is refused before any evaluation. */
  options.count = 3;
  state.calls = 0;
  CHECK_STATUS(gmc_demonstrate(evaluator, object, &options, demos, 2, &count), GMC_STATUS_BUFFER_TOO_SMALL, "out");
  CHECK(state.calls == 0);
  stats.struct_size = 8;
  CHECK_STATUS(gmc_demonstrate_with_progress(evaluator, object, &options, demos, 3, &count, &stats, NULL, NULL),
               GMC_STATUS_INVALID_ARGUMENT, "statistics");
  gmc_evaluator_free(evaluator);
  gmc_object_free(object);
}

int main(void) {
  builtin_evaluator();
  demonstrations();
  demonstration_outcomes();
  quality_callback();
  contact_callback();
  load_errors();
  return gmc_check_finish("test_evaluator");
}

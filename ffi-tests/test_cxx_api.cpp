// The C++17 API of graspmc.hpp: every class and function on real assets (the box gripper of
// ffi-tests/data, a cube built from triangles and one loaded from an OBJ file), graspmc::Error
// with its status and message, callback exceptions rethrown to the caller (quality, contact
// and log-density callbacks, on several threads), callback ownership (the std::function is
// destroyed exactly once, also when registration fails) and move semantics.
#include "graspmc.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "gmc_check.h"

#ifndef GMC_TEST_DATA
#error "GMC_TEST_DATA must name the ffi-tests/data folder"
#endif

namespace {

const std::string data = GMC_TEST_DATA;

// The exception the tests' callbacks throw: not a graspmc::Error, with a payload to recognise.
struct Boom {
  int id;
};

// Counts its own destruction: the end of a callback's std::function, whose captures hold it
// through a SharedTracker (a std::function may copy its target; the copies share one Tracker).
struct Tracker {
  int *destroyed;
  explicit Tracker(int *counter) : destroyed(counter) {}
  Tracker(const Tracker &) = delete;
  Tracker &operator=(const Tracker &) = delete;
  ~Tracker() { ++*destroyed; }
};

struct SharedTracker {
  std::shared_ptr<Tracker> tracker;
  explicit SharedTracker(int *counter) : tracker(std::make_shared<Tracker>(counter)) {}
};

// Runs `body`, which must throw graspmc::Error with `status` and a message containing
// `needle`.
template <typename Body>
void check_error(const char *file, int line, Body &&body, gmc_status status, const std::string &needle) {
  try {
    body();
    std::fprintf(stderr, "%s:%d: no graspmc::Error thrown (expected %s)\n", file, line, gmc_status_str(status));
    gmc_check_failures++;
  } catch (const graspmc::Error &error) {
    if (error.status() != status) {
      std::fprintf(stderr, "%s:%d: status %s, expected %s (%s)\n", file, line, gmc_status_str(error.status()),
                   gmc_status_str(status), error.what());
      gmc_check_failures++;
    } else if (std::string(error.what()).find(needle) == std::string::npos) {
      std::fprintf(stderr, "%s:%d: message \"%s\" does not mention \"%s\"\n", file, line, error.what(),
                   needle.c_str());
      gmc_check_failures++;
    }
  }
}
#define CHECK_ERROR(statement, status, needle) \
  check_error(__FILE__, __LINE__, [&] { (void)(statement); }, status, needle)

// Runs `body`, which must let the callback's Boom with `id` through (not as a graspmc::Error).
template <typename Body>
void check_boom(const char *file, int line, Body &&body, int id) {
  try {
    body();
    std::fprintf(stderr, "%s:%d: the callback's exception did not come through\n", file, line);
    gmc_check_failures++;
  } catch (const Boom &boom) {
    if (boom.id != id) {
      std::fprintf(stderr, "%s:%d: Boom %d came through, expected Boom %d\n", file, line, boom.id, id);
      gmc_check_failures++;
    }
  } catch (const std::exception &other) {
    std::fprintf(stderr, "%s:%d: %s thrown instead of the callback's exception\n", file, line, other.what());
    gmc_check_failures++;
  }
}
#define CHECK_BOOM(statement, id) check_boom(__FILE__, __LINE__, [&] { (void)(statement); }, id)

bool near_pose(const graspmc::Pose &a, const graspmc::Pose &b, double tolerance) {
  double sign = 0.0;
  for (int i = 0; i < 4; i++) sign += a.orientation[i] * b.orientation[i];
  sign = sign < 0.0 ? -1.0 : 1.0;
  for (int i = 0; i < 3; i++) {
    if (std::fabs(a.position[i] - b.position[i]) > tolerance) return false;
  }
  for (int i = 0; i < 4; i++) {
    if (std::fabs(a.orientation[i] - sign * b.orientation[i]) > tolerance) return false;
  }
  return true;
}

// A cube of side 0.04 m centred at the origin, as vertex and index arrays.
std::vector<double> cube_vertices() {
  std::vector<double> vertices;
  for (int i = 0; i < 8; i++) {
    vertices.push_back((i & 1) ? 0.02 : -0.02);
    vertices.push_back((i & 2) ? 0.02 : -0.02);
    vertices.push_back((i & 4) ? 0.02 : -0.02);
  }
  return vertices;
}
const std::vector<uint32_t> cube_indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                            2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};

graspmc::Object cube() { return graspmc::Object::from_triangles(cube_vertices(), cube_indices); }

graspmc::Gripper box_gripper() { return graspmc::Gripper::load_urdf(data + "/box_gripper.urdf"); }

// `count` contacts on the unit sphere, pairs on the three axes, normals inward.
std::vector<graspmc::Contact> sphere_contacts(std::size_t count) {
  std::vector<graspmc::Contact> contacts(count);
  for (std::size_t i = 0; i < count; i++) {
    const std::size_t axis = (i / 2) % 3;
    contacts[i] = graspmc::Contact{{0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}};
    contacts[i].point[axis] = (i % 2 == 0) ? 1.0 : -1.0;
    contacts[i].normal[axis] = -contacts[i].point[axis];
  }
  return contacts;
}

static_assert(!std::is_copy_constructible_v<graspmc::Gripper> && !std::is_copy_assignable_v<graspmc::Object>,
              "handles are move-only");
static_assert(std::is_nothrow_move_constructible_v<graspmc::Evaluator> &&
                  std::is_nothrow_move_assignable_v<graspmc::Sampler>,
              "handles move without throwing");
static_assert(std::is_same_v<graspmc::Pose, gmc_pose> && std::is_base_of_v<std::runtime_error, graspmc::Error>,
              "value types are the C structs");

void versions() {
  const std::string expected = std::to_string(GMC_VERSION_MAJOR) + "." + std::to_string(GMC_VERSION_MINOR) + "." +
                               std::to_string(GMC_VERSION_PATCH);
  CHECK(graspmc::version() == expected);
  CHECK(graspmc::abi_version() == GMC_ABI_VERSION);
  CHECK(std::string(graspmc::status_str(GMC_STATUS_IO_ERROR)) == gmc_status_str(GMC_STATUS_IO_ERROR));
}

void poses() {
  const double h = std::sqrt(0.5);
  const graspmc::Pose object_in_world{{0.5, 0.0, 0.8}, {h, 0.0, 0.0, h}};
  const graspmc::Pose grasp_in_object{{0.0, 0.0, 0.1}, {0.0, 1.0, 0.0, 0.0}};
  const graspmc::Pose grasp_in_world = graspmc::compose(object_in_world, grasp_in_object);
  CHECK(near_pose(grasp_in_world, graspmc::Pose{{0.5, 0.0, 0.9}, {0.0, h, h, 0.0}}, 1e-12));
  CHECK(near_pose(graspmc::compose(object_in_world, graspmc::inverse(object_in_world)), graspmc::identity_pose(),
                  1e-12));

  const std::array<double, 3> moved = graspmc::transform_point(object_in_world, {1.0, 0.0, 0.0});
  CHECK_NEAR(moved[0], 0.5, 1e-12);
  CHECK_NEAR(moved[1], 1.0, 1e-12);
  CHECK_NEAR(moved[2], 0.8, 1e-12);

  const std::array<double, 16> matrix = graspmc::to_matrix(object_in_world);
  CHECK_NEAR(matrix[1], -1.0, 1e-12);  // R = rotation by 90° about z: row 0 is (0, -1, 0)
  CHECK_NEAR(matrix[3], 0.5, 1e-12);
  CHECK(matrix[15] == 1.0);
  CHECK(near_pose(graspmc::pose_from_matrix(matrix), object_in_world, 1e-12));

  const std::array<double, 8> dual = graspmc::to_dual_quaternion(grasp_in_world);
  CHECK(dual[0] >= 0.0);
  CHECK(near_pose(graspmc::pose_from_dual_quaternion(dual), grasp_in_world, 1e-12));

  graspmc::Pose bad = object_in_world;
  bad.orientation[0] = 2.0;
  CHECK_ERROR(graspmc::compose(bad, grasp_in_object), GMC_STATUS_INVALID_ARGUMENT, "quaternion");
  CHECK_ERROR(graspmc::inverse(bad), GMC_STATUS_INVALID_ARGUMENT, "`pose`");
  CHECK_ERROR(graspmc::transform_point(object_in_world, {NAN, 0.0, 0.0}), GMC_STATUS_INVALID_ARGUMENT, "");
  std::array<double, 16> sheared = matrix;
  sheared[0] = 3.0;
  CHECK_ERROR(graspmc::pose_from_matrix(sheared), GMC_STATUS_INVALID_ARGUMENT, "");
  CHECK_ERROR(graspmc::pose_from_dual_quaternion({}), GMC_STATUS_INVALID_ARGUMENT, "");
  CHECK_ERROR(graspmc::to_matrix(bad), GMC_STATUS_INVALID_ARGUMENT, "");
  CHECK_ERROR(graspmc::to_dual_quaternion(bad), GMC_STATUS_INVALID_ARGUMENT, "");
  // The message of the Error is the thread's last-error message.
  try {
    (void)graspmc::inverse(bad);
  } catch (const graspmc::Error &error) {
    CHECK(graspmc::last_error_message() == error.what());
  }
  (void)graspmc::inverse(object_in_world);
  CHECK(graspmc::last_error_message().empty());
}

void wrench_space() {
  const graspmc::GwsParams params = graspmc::gws_params_default();
  CHECK(params.struct_size == sizeof(gmc_gws_params) && params.friction == 0.5 && params.cone_edges == 8);
  const graspmc::GwsResult six = graspmc::gws_evaluate(sphere_contacts(6));
  CHECK(six.force_closure && six.epsilon > 0.0 && six.rank == 6);
  graspmc::GwsParams hull = params;
  hull.method = GMC_GWS_METHOD_HULL;
  const graspmc::GwsResult with_hull = graspmc::gws_evaluate(sphere_contacts(6), hull);
  CHECK_NEAR(with_hull.epsilon, six.epsilon, 1e-9);
  CHECK(with_hull.volume > 0.0 && with_hull.facet_count > 0);
  const graspmc::GwsResult none = graspmc::gws_evaluate({});
  CHECK(none.epsilon == 0.0 && !none.force_closure);

  std::vector<graspmc::Contact> bad = sphere_contacts(6);
  bad[3].normal[0] = 0.0;
  bad[3].normal[1] = 0.0;
  bad[3].normal[2] = 0.0;
  CHECK_ERROR(graspmc::gws_evaluate(bad), GMC_STATUS_INVALID_ARGUMENT, "contact 3");
  graspmc::GwsParams negative = params;
  negative.friction = -1.0;
  CHECK_ERROR(graspmc::gws_evaluate(sphere_contacts(6), negative), GMC_STATUS_INVALID_ARGUMENT, "friction");
}

void grippers() {
  const graspmc::Gripper gripper = box_gripper();
  CHECK(gripper && gripper.get() != nullptr);
  CHECK(gripper.link_count() == 4 && gripper.joint_count() == 3 && gripper.finger_count() == 2);
  CHECK(gripper.link_name(0) == "palm");
  bool found = false;
  for (std::size_t i = 0; i < gripper.joint_count(); i++) {
    if (gripper.joint_name(i) != "right_joint") continue;
    found = true;
    const graspmc::JointInfo joint = gripper.joint(i);
    CHECK(joint.kind == GMC_JOINT_PRISMATIC && joint.mimic_leader >= 0 && joint.lower == 0.0 && joint.upper == 0.05);
    CHECK(gripper.joint_name(static_cast<std::size_t>(joint.mimic_leader)) == "left_joint");
  }
  CHECK(found);
  CHECK_ERROR(gripper.link_name(9), GMC_STATUS_INVALID_ARGUMENT, "index");
  CHECK_ERROR(gripper.joint_name(9), GMC_STATUS_INVALID_ARGUMENT, "index");
  CHECK_ERROR(gripper.joint(9), GMC_STATUS_INVALID_ARGUMENT, "index");

  // An inline spec: the same two fingers, given by hand, and a search path.
  graspmc::GripperOptions options;
  options.search_paths = {data};
  options.frame_link = "tcp";
  options.closing_joints = {{"left_joint", 0, 0.05, 0.0}, {"right_joint", 1, 0.05, 0.0}};
  const graspmc::Gripper inline_spec = graspmc::Gripper::load_urdf(data + "/box_gripper.urdf", options);
  CHECK(inline_spec.finger_count() == 2);
  options.closing_joints = {{"no_such_joint", 0, 0.05, 0.0}};
  CHECK_ERROR(graspmc::Gripper::load_urdf(data + "/box_gripper.urdf", options), GMC_STATUS_INVALID_ARGUMENT,
              "unknown joint `no_such_joint`");
  graspmc::GripperOptions sidecar;
  sidecar.spec_path = data + "/absent.toml";
  CHECK_ERROR(graspmc::Gripper::load_urdf(data + "/box_gripper.urdf", sidecar), GMC_STATUS_IO_ERROR, "absent.toml");

  // Bad files: the status, and a message naming the file.
  CHECK_ERROR(graspmc::Gripper::load_urdf(data + "/absent.urdf"), GMC_STATUS_IO_ERROR, "absent.urdf");
  CHECK_ERROR(graspmc::Gripper::load_urdf(data + "/broken.urdf"), GMC_STATUS_PARSE_ERROR, "broken.urdf");
}

void objects() {
  const graspmc::Object object = cube();
  const graspmc::ObjectInfo info = object.properties();
  CHECK(info.vertex_count == 8 && info.triangle_count == 12 && info.watertight && info.warning_count == 0);
  CHECK_NEAR(info.volume, 6.4e-5, 1e-15);
  CHECK_NEAR(info.torque_scale, 0.02 * std::sqrt(3.0), 1e-12);
  CHECK(object.warnings().empty());

  // The cube minus its top face is open: a warning.
  std::vector<uint32_t> open(cube_indices.begin(), cube_indices.end());
  open.erase(open.begin() + 6, open.begin() + 12);
  const graspmc::Object open_box = graspmc::Object::from_triangles(cube_vertices(), open);
  const std::vector<std::string> warnings = open_box.warnings();
  CHECK(!open_box.properties().watertight && warnings.size() == open_box.properties().warning_count);
  CHECK(!warnings.empty() && warnings[0].rfind("mesh is not watertight", 0) == 0);
  // Longer than the first buffer of the string copy: read again with room, whole.
  CHECK(!warnings.empty() && warnings[0].size() > 64 && warnings[0].find('\0') == std::string::npos);

  // The same cube from an OBJ file in millimetres.
  const std::string path = "test_cxx_api_cube.obj";
  {
    std::ofstream file(path);
    const std::vector<double> vertices = cube_vertices();
    for (std::size_t i = 0; i < vertices.size(); i += 3) {
      file << "v " << 1000.0 * vertices[i] << ' ' << 1000.0 * vertices[i + 1] << ' ' << 1000.0 * vertices[i + 2]
           << '\n';
    }
    for (std::size_t i = 0; i < cube_indices.size(); i += 3) {
      file << "f " << cube_indices[i] + 1 << ' ' << cube_indices[i + 1] + 1 << ' ' << cube_indices[i + 2] + 1 << '\n';
    }
  }
  graspmc::ObjectOptions millimetres = graspmc::object_options_default();
  CHECK(millimetres.unit_scale == 1.0);
  millimetres.unit_scale = 0.001;
  const graspmc::ObjectInfo loaded = graspmc::Object::load_mesh(path, millimetres).properties();
  CHECK(loaded.watertight && loaded.triangle_count == 12);
  CHECK_NEAR(loaded.bounds_max[2], 0.02, 1e-12);
  CHECK_NEAR(loaded.volume, 6.4e-5, 1e-12);
  std::remove(path.c_str());

  CHECK_ERROR(graspmc::Object::load_mesh(data + "/absent.obj"), GMC_STATUS_IO_ERROR, "absent.obj");
  CHECK_ERROR(graspmc::Object::load_mesh(data + "/box_gripper.urdf"), GMC_STATUS_PARSE_ERROR, "box_gripper.urdf");
  CHECK_ERROR(graspmc::Object::from_triangles({0.0, 0.0}, {}), GMC_STATUS_INVALID_ARGUMENT, "three values");
  CHECK_ERROR(graspmc::Object::from_triangles({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 5}), GMC_STATUS_INVALID_ARGUMENT,
              "triangle 0");
  graspmc::ObjectOptions negative = graspmc::object_options_default();
  negative.unit_scale = -1.0;
  CHECK_ERROR(graspmc::Object::from_triangles(cube_vertices(), cube_indices, negative), GMC_STATUS_INVALID_ARGUMENT,
              "");
}

void builtin_evaluator() {
  graspmc::Evaluator evaluator = [] {
    // The evaluator keeps its own references: gripper and object go first.
    const graspmc::Gripper gripper = box_gripper();
    const graspmc::Object object = cube();
    graspmc::EvaluatorOptions options = graspmc::evaluator_options_default();
    CHECK(options.contacts_per_finger == 4 && options.gws.friction == 0.5);
    return graspmc::Evaluator::builtin(gripper, object, options);
  }();
  // Fingers close onto the faces y = ±0.02: joints at 0.02, four contacts per finger.
  const graspmc::Evaluation evaluation = evaluator.evaluate(graspmc::identity_pose());
  CHECK(evaluation.result.status == GMC_GRASP_VALID && evaluation.result.quality > 0.0);
  CHECK(evaluation.contacts.size() == 8 && evaluation.joint_values.size() == 3);
  for (const graspmc::Contact &contact : evaluation.contacts) {
    CHECK_NEAR(std::fabs(contact.point[1]), 0.02, 1e-9);
    CHECK_NEAR(contact.normal[1], contact.point[1] > 0 ? -1.0 : 1.0, 1e-9);
  }
  for (double joint : evaluation.joint_values) CHECK(joint == 0.0 || std::fabs(joint - 0.02) < 1e-9);
  const graspmc::GraspResult verdict = evaluator.evaluate_result(graspmc::identity_pose());
  CHECK(verdict.status == GMC_GRASP_VALID && verdict.quality == evaluation.result.quality &&
        verdict.contact_count == 8);

  graspmc::Pose lowered = graspmc::identity_pose();
  lowered.position[2] = 0.03;
  CHECK(evaluator.evaluate(lowered).result.status == GMC_GRASP_COLLISION);
  graspmc::Pose away = graspmc::identity_pose();
  away.position[0] = 0.5;
  const graspmc::Evaluation missed = evaluator.evaluate(away);
  CHECK(missed.result.status == GMC_GRASP_NO_CONTACT && missed.contacts.empty());
  graspmc::Pose bad = graspmc::identity_pose();
  bad.position[0] = NAN;
  CHECK_ERROR(evaluator.evaluate(bad), GMC_STATUS_INVALID_ARGUMENT, "`grasp`");

  // A handle adopted from the C API: evaluate() learns the sizes from the first answer.
  const gmc_evaluator *raw = nullptr;
  {
    const graspmc::Gripper gripper = box_gripper();
    const graspmc::Object object = cube();
    CHECK(gmc_evaluator_new_builtin(gripper.get(), object.get(), nullptr, &raw) == GMC_STATUS_OK);
  }
  const graspmc::Evaluator adopted(raw);
  const graspmc::Evaluation again = adopted.evaluate(graspmc::identity_pose());
  CHECK(again.contacts.size() == 8 && again.joint_values.size() == 3 &&
        again.result.quality == evaluation.result.quality);
}

void demonstrations() {
  const graspmc::Gripper gripper = box_gripper();
  const graspmc::Object object = cube();
  const graspmc::Evaluator evaluator = graspmc::Evaluator::builtin(gripper, object);
  graspmc::DemonstrationOptions options = graspmc::demonstration_options_default();
  CHECK(options.count == 5);
  options.count = 3;
  options.seed = 11;
  options.min_separation = 0.005;
  const std::vector<graspmc::Demonstration> demos = graspmc::demonstrate(evaluator, object, options);
  CHECK(demos.size() == 3);
  for (const graspmc::Demonstration &demo : demos) {
    const graspmc::GraspResult result = evaluator.evaluate_result(demo.pose);
    CHECK(result.status == GMC_GRASP_VALID && result.quality == demo.quality);
  }
  const std::vector<graspmc::Demonstration> again = graspmc::demonstrate(evaluator, object, options);
  CHECK(again.size() == demos.size() && std::memcmp(again.data(), demos.data(), sizeof(demos[0]) * demos.size()) == 0);

  // With progress: the same demonstrations, every evaluation reported, statistics that add up.
  std::vector<graspmc::DemonstrationProgress> reports;
  const graspmc::DemonstrationOutcome outcome = graspmc::demonstrate_with_progress(
      evaluator, object, options, [&](const graspmc::DemonstrationProgress &progress) {
        reports.push_back(progress);
        return true;
      });
  CHECK(outcome.status == GMC_STATUS_OK && outcome.demonstrations.size() == demos.size());
  CHECK(std::memcmp(outcome.demonstrations.data(), demos.data(), sizeof(demos[0]) * demos.size()) == 0);
  const graspmc::DemonstrationStatistics &stats = outcome.statistics;
  CHECK(stats.evaluations > 0 && reports.size() >= stats.evaluations);
  CHECK(stats.evaluations == stats.evaluations_valid + stats.evaluations_collision + stats.evaluations_no_contact +
                                 stats.evaluations_no_force_closure + stats.evaluations_unscored);
  CHECK(reports.back().evaluations == stats.evaluations && reports.back().count == 3 && !stats.exhausted);
  for (std::size_t k = 1; k < reports.size(); k++) CHECK(reports[k].evaluations >= reports[k - 1].evaluations);

  // Stopped by the progress function: what was found until then, no error.
  const graspmc::DemonstrationOutcome stopped = graspmc::demonstrate_with_progress(
      evaluator, object, options,
      [](const graspmc::DemonstrationProgress &progress) { return progress.evaluations < 10; });
  CHECK(stopped.status == GMC_STATUS_CANCELLED && stopped.statistics.evaluations == 10);
  CHECK(stopped.demonstrations.size() <= 3);
  // A throw in it comes through.
  CHECK_BOOM(graspmc::demonstrate_with_progress(evaluator, object, options,
                                                [](const graspmc::DemonstrationProgress &) -> bool { throw Boom{41}; }),
             41);
  // Too few surface points searched: incomplete, with those found and the statistics.
  graspmc::DemonstrationOptions short_search = options;
  short_search.count = 50;
  short_search.max_surface_points = 2;
  const graspmc::DemonstrationOutcome incomplete = graspmc::demonstrate_with_progress(evaluator, object, short_search);
  CHECK(incomplete.status == GMC_STATUS_INCOMPLETE && incomplete.demonstrations.size() <= 2);
  CHECK(incomplete.statistics.searched == 2 && !incomplete.statistics.exhausted);

  options.rolls = 0;
  CHECK_ERROR(graspmc::demonstrate(evaluator, object, options), GMC_STATUS_INVALID_ARGUMENT, "options");
  CHECK_ERROR(graspmc::demonstrate_with_progress(evaluator, object, options), GMC_STATUS_INVALID_ARGUMENT, "options");
}

void quality_callback() {
  int destroyed = 0;
  int calls = 0;
  int mode = 0;  // 0 ok, 1 throw, 2 NaN, 3 throw a std::runtime_error
  {
    graspmc::Evaluator evaluator =
        graspmc::Evaluator::from_quality([&calls, &mode, tracker = SharedTracker(&destroyed)](const graspmc::Pose &g) {
          calls++;
          if (mode == 1) throw Boom{calls};
          if (mode == 2) return std::nan("");
          if (mode == 3) throw std::runtime_error("simulator lost");
          return 1.0 + g.position[0];
        });
    graspmc::Pose grasp = graspmc::identity_pose();
    grasp.position[0] = 0.25;
    const graspmc::Evaluation evaluation = evaluator.evaluate(grasp);
    CHECK(evaluation.result.status == GMC_GRASP_VALID && evaluation.result.quality == 1.25);
    CHECK(evaluation.contacts.empty() && evaluation.joint_values.empty());
    mode = 1;
    CHECK_BOOM(evaluator.evaluate(grasp), 2);
    CHECK_BOOM(evaluator.evaluate_result(grasp), 3);
    mode = 3;
    try {
      (void)evaluator.evaluate(grasp);
      CHECK(false);
    } catch (const graspmc::Error &) {
      CHECK(false);  // the caller's own exception, not an Error
    } catch (const std::runtime_error &error) {
      CHECK(std::string(error.what()) == "simulator lost");
    }
    // A failure without an exception is an Error; the exception of the call before is gone.
    mode = 2;
    CHECK_ERROR(evaluator.evaluate(grasp), GMC_STATUS_CALLBACK_FAILED, "NaN");
    mode = 0;
    CHECK(evaluator.evaluate(grasp).result.quality == 1.25);

    // The exception also comes out of a demonstration search.
    const graspmc::Object object = cube();
    mode = 1;
    graspmc::DemonstrationOptions options = graspmc::demonstration_options_default();
    options.count = 1;
    const int before = calls;
    CHECK_BOOM(graspmc::demonstrate(evaluator, object, options), before + 1);
    mode = 0;
    CHECK(destroyed == 0);
  }
  CHECK(destroyed == 1 && calls == 7);

  CHECK_ERROR(graspmc::Evaluator::from_quality(nullptr), GMC_STATUS_NULL_POINTER, "empty std::function");
}

void contact_callback() {
  int destroyed = 0;
  int calls = 0;
  std::size_t wanted = 6;
  bool fail = false;
  {
    const graspmc::Evaluator evaluator = graspmc::Evaluator::from_contacts(
        [&, tracker = SharedTracker(&destroyed)](const graspmc::Pose &) {
          calls++;
          if (fail) throw Boom{static_cast<int>(wanted)};
          return sphere_contacts(wanted);
        },
        graspmc::gws_params_default());
    graspmc::Evaluation evaluation = evaluator.evaluate(graspmc::identity_pose());
    CHECK(evaluation.result.status == GMC_GRASP_VALID && evaluation.contacts.size() == 6 && calls == 1);
    CHECK(evaluation.result.quality == graspmc::gws_evaluate(evaluation.contacts).epsilon);

    // More contacts than the library's first buffer: one call of the function, every contact back.
    wanted = 100;
    evaluation = evaluator.evaluate(graspmc::identity_pose());
    CHECK(evaluation.result.status == GMC_GRASP_VALID && evaluation.result.contact_count == 100);
    CHECK(evaluation.contacts.size() == 100 && calls == 2);
    CHECK(std::memcmp(evaluation.contacts.data(), sphere_contacts(100).data(), 100 * sizeof(graspmc::Contact)) == 0);
    wanted = 6;
    CHECK(evaluator.evaluate(graspmc::identity_pose()).contacts.size() == 6 && calls == 3);

    // More than the library takes at all: an Error, and the set is not kept for the next call.
    wanted = 5000;
    CHECK_ERROR(evaluator.evaluate(graspmc::identity_pose()), GMC_STATUS_CALLBACK_FAILED, "5000");
    CHECK(calls == 4);
    CHECK_ERROR(evaluator.evaluate(graspmc::identity_pose()), GMC_STATUS_CALLBACK_FAILED, "5000");
    CHECK(calls == 5);

    wanted = 7;
    fail = true;
    CHECK_BOOM(evaluator.evaluate(graspmc::identity_pose()), 7);
    fail = false;
    wanted = 1;
    CHECK(evaluator.evaluate(graspmc::identity_pose()).result.status == GMC_GRASP_NO_CONTACT);
    CHECK(destroyed == 0);
  }
  CHECK(destroyed == 1 && calls == 7);

  // A refused registration frees the function here, once; the library's destroy never runs.
  graspmc::GwsParams params = graspmc::gws_params_default();
  params.friction = -1.0;
  CHECK_ERROR(graspmc::Evaluator::from_contacts(
                  [tracker = SharedTracker(&destroyed)](const graspmc::Pose &) { return sphere_contacts(6); }, params),
              GMC_STATUS_INVALID_ARGUMENT, "friction");
  CHECK(destroyed == 2);
  CHECK_ERROR(graspmc::Evaluator::from_contacts(nullptr), GMC_STATUS_NULL_POINTER, "contacts_of");
}

// Several threads share one callback evaluator; each gets its own callback's exception back.
void exceptions_per_thread() {
  const graspmc::Evaluator evaluator = graspmc::Evaluator::from_quality([](const graspmc::Pose &grasp) -> double {
    if (grasp.position[1] > 0.0) throw Boom{static_cast<int>(grasp.position[1])};
    return 1.0;
  });
  std::vector<std::thread> threads;
  std::vector<int> caught(4, 0);
  for (int t = 0; t < 4; t++) {
    threads.emplace_back([&, t] {
      graspmc::Pose grasp = graspmc::identity_pose();
      grasp.position[1] = t + 1;
      for (int i = 0; i < 50; i++) {
        try {
          (void)evaluator.evaluate_result(grasp);
        } catch (const Boom &boom) {
          if (boom.id == t + 1) caught[static_cast<std::size_t>(t)]++;
        } catch (...) {
        }
        if (evaluator.evaluate_result(graspmc::identity_pose()).quality == 1.0) caught[static_cast<std::size_t>(t)]++;
      }
    });
  }
  for (std::thread &thread : threads) thread.join();
  for (int count : caught) CHECK(count == 100);
}

void sampler() {
  int destroyed = 0;
  int evaluations = 0;
  int fail_at = 0;
  graspmc::SamplerOptions options = graspmc::sampler_options_default();
  CHECK(options.algorithm == GMC_ALGORITHM_KAMELEON && options.burn_in == 100);
  options.algorithm = GMC_ALGORITHM_RANDOM_WALK;
  options.seed = 21;
  options.burn_in = 500;
  options.proposal_scale = 2.0;
  // N(3, 0.5²) in the first coordinate, N(-1, 1) in the second.
  auto gaussian = [&evaluations, &fail_at](const double *x, std::size_t dim) {
    evaluations++;
    if (evaluations == fail_at) throw Boom{evaluations};
    if (dim != 2) throw Boom{-1};
    return -0.5 * ((x[0] - 3.0) * (x[0] - 3.0) / 0.25 + (x[1] + 1.0) * (x[1] + 1.0));
  };
  // The target with a fresh tracker, so that each std::function's end is counted.
  auto tracked = [&] {
    return graspmc::LogDensityFunction([&gaussian, tracker = SharedTracker(&destroyed)](
                                           const double *x, std::size_t dim) { return gaussian(x, dim); });
  };
  {
    graspmc::Sampler chain = graspmc::Sampler::euclidean({0.0, 0.0}, tracked(), options);
    CHECK(chain.dim() == 2 && chain.stats().iterations == 0);
    const std::vector<double> samples = chain.run(8000);
    CHECK(samples.size() == 16000);
    double mean[2] = {0.0, 0.0};
    for (std::size_t i = 0; i < 8000; i++) {
      mean[0] += samples[2 * i] / 8000.0;
      mean[1] += samples[2 * i + 1] / 8000.0;
    }
    CHECK_NEAR(mean[0], 3.0, 0.15);
    CHECK_NEAR(mean[1], -1.0, 0.3);
    CHECK(chain.stats().burn_in_iterations == 500 && chain.stats().iterations == 8000);
    CHECK(chain.stats().target_evaluations == static_cast<uint64_t>(evaluations));

    // A throw in the middle of a run: the exception, the completed samples, and the chain
    // continues afterwards.
    fail_at = evaluations + 11;
    std::vector<double> partial;
    CHECK_BOOM(chain.run(100, partial), fail_at);
    CHECK(chain.stats().run_iterations == 10 && partial.size() == 20);
    CHECK(chain.stats().iterations == 8010);
    CHECK(chain.run(5).size() == 10 && chain.stats().iterations == 8015);

    // Moving the chain moves its callback: still one destroy, by the new owner.
    graspmc::Sampler moved = std::move(chain);
    CHECK(!chain && chain.get() == nullptr && moved && moved.dim() == 2);
    CHECK_ERROR(chain.run(1), GMC_STATUS_NULL_POINTER, "");
    CHECK(moved.run(1).size() == 2);
    CHECK(destroyed == 0);
  }
  CHECK(destroyed == 1);

  // A throw at the start point: the exception from euclidean(), the function freed once.
  fail_at = evaluations + 1;
  CHECK_BOOM(graspmc::Sampler::euclidean({0.0, 0.0}, tracked(), options), fail_at);
  CHECK(destroyed == 2);
  // Refused options: an Error, the function freed once, nothing evaluated.
  const int before = evaluations;
  graspmc::SamplerOptions bad = options;
  bad.algorithm = 7;
  CHECK_ERROR(graspmc::Sampler::euclidean({0.0, 0.0}, tracked(), bad), GMC_STATUS_INVALID_ARGUMENT, "algorithm");
  CHECK_ERROR(graspmc::Sampler::euclidean({}, tracked(), options), GMC_STATUS_INVALID_ARGUMENT, "`dim`");
  CHECK(destroyed == 4 && evaluations == before);
  CHECK_ERROR(graspmc::Sampler::euclidean({0.0}, nullptr), GMC_STATUS_NULL_POINTER, "log_density");
}

// The learner over a quality with one region of valid grasps: within 2 cm and 0.3 rad of a
// pose.
void learner() {
  const graspmc::Pose centre{{0.02, 0.0, 0.1}, {1.0, 0.0, 0.0, 0.0}};
  int calls = 0;
  int fail_at = 0;
  const graspmc::Evaluator evaluator = graspmc::Evaluator::from_quality([&](const graspmc::Pose &grasp) {
    calls++;
    if (calls == fail_at) throw Boom{calls};
    double offset = 0.0, dot = 0.0;
    for (int k = 0; k < 3; k++) offset += std::pow((grasp.position[k] - centre.position[k]) / 0.02, 2.0);
    for (int k = 0; k < 4; k++) dot += grasp.orientation[k] * centre.orientation[k];
    const double turn = 2.0 * std::acos(std::fmin(1.0, std::fabs(dot))) / 0.3;
    return std::fmax(0.0, 1.0 - offset - turn * turn);
  });
  std::vector<graspmc::Pose> demonstrations(2, centre);
  demonstrations[1].position[1] += 0.004;
  graspmc::LearnerOptions options = graspmc::learner_options_default();
  CHECK(options.burn_in == 100 && options.bias == GMC_BIAS_IMPARTIAL && options.dart_radius == 0.7);
  options.sketch_size = 100;
  options.seed = 4;

  // Created with progress: the sketch's proposals reported, the same learner as create()'s.
  std::vector<graspmc::LearnerProgress> sketch_reports;
  std::optional<graspmc::Learner> watched = graspmc::Learner::create_with_progress(
      evaluator, demonstrations, options, [&](const graspmc::LearnerProgress &progress) {
        sketch_reports.push_back(progress);
        return true;
      });
  CHECK(watched.has_value() && !sketch_reports.empty());
  for (const graspmc::LearnerProgress &progress : sketch_reports) {
    CHECK(progress.phase == GMC_LEARNER_PHASE_SKETCH && progress.sketch_size == 100 && progress.sketch_points <= 100);
  }
  CHECK(sketch_reports.back().sketch_points == 100);
  CHECK(watched->run(20));
  // Stopped: no learner; a throw comes through.
  std::size_t sketch_calls = 0;
  CHECK(!graspmc::Learner::create_with_progress(evaluator, demonstrations, options,
                                                [&](const graspmc::LearnerProgress &) { return ++sketch_calls < 5; }));
  CHECK(sketch_calls == 5);
  CHECK_BOOM(graspmc::Learner::create_with_progress(evaluator, demonstrations, options,
                                                    [](const graspmc::LearnerProgress &) -> bool { throw Boom{42}; }),
             42);

  graspmc::Learner learner = graspmc::Learner::create(evaluator, demonstrations, options);
  std::vector<graspmc::LearnerProgress> reports;
  CHECK(!learner.run(300, [&](const graspmc::LearnerProgress &progress) {
    reports.push_back(progress);
    return progress.samples_done < 40;
  }));
  CHECK(reports.size() == 140 && reports.back().samples_done == 40);
  CHECK(learner.chain().size() == 40);
  CHECK(learner.run(60));
  const std::vector<graspmc::ChainSample> chain = learner.chain();
  CHECK(chain.size() == 100);
  const std::vector<graspmc::ChainSample> watched_chain = watched->chain();
  CHECK(watched_chain.size() == 20 &&
        std::memcmp(watched_chain.data(), chain.data(), sizeof(chain[0]) * watched_chain.size()) == 0);
  for (const graspmc::ChainSample &sample : chain) CHECK(sample.quality > 0.0);
  const std::vector<graspmc::LearnedGrasp> grasps = learner.grasps();
  const graspmc::LearnerStatistics stats = learner.stats();
  CHECK(!grasps.empty() && stats.distinct_grasps == grasps.size() && stats.iterations == 100);
  uint64_t visits = 0;
  for (const graspmc::LearnedGrasp &grasp : grasps) visits += grasp.visits;
  CHECK(visits == 100);
  // Every valid grasp evaluated, numbered by the evaluations spent (the sketch's first).
  const std::vector<graspmc::FoundGrasp> found = learner.found_grasps();
  CHECK(found.size() == stats.found_grasps && found.size() > grasps.size());
  CHECK(found.front().phase == GMC_LEARNER_PHASE_SKETCH && found.back().evaluation <= stats.evaluations_spent);

  // graspmc's default learner: no sketch, chains at both demonstrations, the exploration's
  // finds among the found grasps.
  graspmc::LearnerOptions recommended = graspmc::learner_options_graspmc();
  CHECK(recommended.chains == GMC_CHAINS_EACH_VALID_DEMONSTRATION && recommended.exploration_proposals > 0);
  graspmc::Learner explorer = graspmc::Learner::create(evaluator, demonstrations, recommended);
  CHECK(explorer.run(30));
  const std::vector<graspmc::FoundGrasp> explored = explorer.found_grasps();
  CHECK(explorer.stats().sketch_evaluations == 0 && explored.size() == explorer.stats().found_grasps);
  CHECK(std::any_of(explored.begin(), explored.end(), [](const graspmc::FoundGrasp &grasp) {
    return grasp.phase == GMC_LEARNER_PHASE_EXPLORATION && grasp.quality > 0.0;
  }));

  // A throw in the progress function and one in the evaluator come through; the chain stands
  // and goes on.
  CHECK_BOOM(learner.run(10, [](const graspmc::LearnerProgress &) -> bool { throw Boom{77}; }), 77);
  CHECK(learner.chain().size() == 101);
  fail_at = calls + 2;
  CHECK_BOOM(learner.run(50), fail_at);
  const std::size_t kept = learner.chain().size();
  CHECK(kept >= 101 && kept < 151);
  CHECK(learner.run(5) && learner.chain().size() == kept + 5);

  graspmc::LearnerOptions bad = options;
  bad.bias = 9;
  CHECK_ERROR(graspmc::Learner::create(evaluator, demonstrations, bad), GMC_STATUS_INVALID_ARGUMENT, "options.bias");
  CHECK_ERROR(graspmc::Learner::create(evaluator, {}, options), GMC_STATUS_INVALID_ARGUMENT, "count");
  graspmc::Learner moved = std::move(learner);
  CHECK(!learner && moved);
  CHECK_ERROR(learner.run(1), GMC_STATUS_NULL_POINTER, "");

  const graspmc::Object plate = graspmc::Object::bundled("plate");
  CHECK(plate.properties().triangle_count > 1000);
  CHECK(graspmc::Gripper::bundled().finger_count() == 2);
  CHECK_ERROR(graspmc::Object::bundled("teapot"), GMC_STATUS_INVALID_ARGUMENT, "pitcher, pan, plate");
}

void move_semantics() {
  graspmc::Gripper a = box_gripper();
  const gmc_gripper *raw = a.get();
  graspmc::Gripper b = std::move(a);
  CHECK(!a && a.get() == nullptr && b.get() == raw);
  CHECK_ERROR(a.link_count(), GMC_STATUS_NULL_POINTER, "");
  // Move-assigning onto a live handle frees the old one (ASan and valgrind see a leak or a
  // double free otherwise); the moved-from one is empty.
  graspmc::Gripper c = box_gripper();
  c = std::move(b);
  CHECK(c.get() == raw && !b && c.link_count() == 4);
  a = std::move(c);
  CHECK(a.get() == raw && !c);

  graspmc::Object object = cube();
  graspmc::Object other(nullptr);
  CHECK(!other);
  other = std::move(object);
  CHECK(other && !object && other.properties().triangle_count == 12);
  CHECK_ERROR(object.properties(), GMC_STATUS_NULL_POINTER, "");

  // Callback evaluators in a growing vector: moved on reallocation, destroyed once each.
  int destroyed = 0;
  {
    std::vector<graspmc::Evaluator> evaluators;
    for (int i = 0; i < 9; i++) {
      evaluators.push_back(graspmc::Evaluator::from_quality(
          [i, tracker = SharedTracker(&destroyed)](const graspmc::Pose &) { return static_cast<double>(i); }));
    }
    for (int i = 0; i < 9; i++) {
      CHECK(evaluators[static_cast<std::size_t>(i)].evaluate_result(graspmc::identity_pose()).quality == i);
    }
    graspmc::Evaluator taken = std::move(evaluators[4]);
    CHECK(!evaluators[4]);
    CHECK_ERROR(evaluators[4].evaluate(graspmc::identity_pose()), GMC_STATUS_NULL_POINTER, "");
    evaluators[4] = std::move(evaluators[5]);
    CHECK(destroyed == 0 && evaluators[4].evaluate_result(graspmc::identity_pose()).quality == 5.0);
  }
  CHECK(destroyed == 9);
}

}  // namespace

int main() {
  versions();
  poses();
  wrench_space();
  grippers();
  objects();
  builtin_evaluator();
  demonstrations();
  quality_callback();
  contact_callback();
  exceptions_per_thread();
  sampler();
  learner();
  move_semantics();
  return gmc_check_finish("test_cxx_api");
}

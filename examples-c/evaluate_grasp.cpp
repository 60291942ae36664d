// Evaluates parallel-jaw grasps of a cube with the C++ API (graspmc.hpp): the object is built
// from triangles, and the contacts come from the caller's own code, here a small stand-in for a
// physics simulator, through a contact-callback evaluator; graspmc computes the grasp quality ε.
//
//   evaluate_grasp
//
// Prints the cube's properties and, for three grasps, the verdict, the number of contacts and ε.
#include <graspmc.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <exception>
#include <vector>

namespace {

constexpr double half_side = 0.02;  // the cube is 4 cm wide, centred on its origin
constexpr double pad_half = 0.005;  // the jaws' pads are 1 cm squares

// The cube: 8 corners, 12 triangles counter-clockwise seen from outside.
graspmc::Object make_cube() {
  std::vector<double> vertices;
  for (int i = 0; i < 8; i++) {
    vertices.push_back((i & 1) ? half_side : -half_side);
    vertices.push_back((i & 2) ? half_side : -half_side);
    vertices.push_back((i & 4) ? half_side : -half_side);
  }
  const std::vector<uint32_t> triangles = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                                           2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  return graspmc::Object::from_triangles(vertices, triangles);
}

// A direction of the gripper frame, in the object frame.
std::array<double, 3> direction(const graspmc::Pose &grasp, const std::array<double, 3> &v) {
  const std::array<double, 3> origin = graspmc::transform_point(grasp, {0.0, 0.0, 0.0});
  const std::array<double, 3> tip = graspmc::transform_point(grasp, v);
  return {tip[0] - origin[0], tip[1] - origin[1], tip[2] - origin[2]};
}

// The simulator stand-in: the jaws close along the gripper's y axis. When that axis is square
// to a pair of faces, each pad touches its face with those of its four corners that lie on it;
// otherwise the pads slide off an edge and nothing holds. Contacts: object frame, normals into
// the object.
std::vector<graspmc::Contact> close_jaws(const graspmc::Pose &grasp) {
  const std::array<double, 3> closing = direction(grasp, {0.0, 1.0, 0.0});
  const std::array<double, 3> across = direction(grasp, {1.0, 0.0, 0.0});
  const std::array<double, 3> along = direction(grasp, {0.0, 0.0, 1.0});
  int axis = 0;
  for (int i = 1; i < 3; i++) {
    if (std::fabs(closing[i]) > std::fabs(closing[axis])) axis = i;
  }
  if (std::fabs(closing[axis]) < 1.0 - 1e-9) return {};
  std::vector<graspmc::Contact> contacts;
  for (double side : {1.0, -1.0}) {
    for (double a : {-pad_half, pad_half}) {
      for (double b : {-pad_half, pad_half}) {
        graspmc::Contact contact{};
        bool on_face = true;
        for (int i = 0; i < 3; i++) {
          contact.point[i] = grasp.position[i] + a * across[i] + b * along[i];
          if (i != axis && std::fabs(contact.point[i]) > half_side) on_face = false;
        }
        contact.point[axis] = side * half_side;
        contact.normal[axis] = -side;
        if (on_face) contacts.push_back(contact);
      }
    }
  }
  return contacts;
}

const char *verdict(uint32_t status) {
  switch (status) {
    case GMC_GRASP_VALID: return "valid";
    case GMC_GRASP_COLLISION: return "collision";
    case GMC_GRASP_NO_CONTACT: return "no contact";
    default: return "no force closure";
  }
}

}  // namespace

int main() {
  if (graspmc::abi_version() != GMC_ABI_VERSION) {
    std::fprintf(stderr, "evaluate_grasp: built for ABI %d, loaded library %s has ABI %u\n", GMC_ABI_VERSION,
                 graspmc::version().c_str(), graspmc::abi_version());
    return 1;
  }
  try {
    const graspmc::Object cube = make_cube();
    const graspmc::ObjectInfo info = cube.properties();
    std::printf("graspmc %s\n", graspmc::version().c_str());
    std::printf("cube: %zu vertices, %zu triangles, volume %.3g m^3, torque scale %.6f m\n", info.vertex_count,
                info.triangle_count, info.volume, info.torque_scale);

    // Torques about the centre of mass, divided by ρ, as the built-in evaluator does.
    graspmc::GwsParams params = graspmc::gws_params_default();
    for (int i = 0; i < 3; i++) params.torque_reference[i] = info.center_of_mass[i];
    params.torque_scale = info.torque_scale;
    const graspmc::Evaluator evaluator = graspmc::Evaluator::from_contacts(close_jaws, params);

    const double half_turn = 3.14159265358979323846 / 12.0;  // a 30° turn about z: sin and cos of 15°
    const double s = std::sin(half_turn), c = std::cos(half_turn);
    const struct {
      const char *name;
      graspmc::Pose grasp;
    } grasps[] = {
        {"centred", graspmc::identity_pose()},
        {"off-centre", graspmc::Pose{{0.018, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}}},
        {"turned", graspmc::Pose{{0.0, 0.0, 0.0}, {c, 0.0, 0.0, s}}},
    };
    for (const auto &g : grasps) {
      const graspmc::Evaluation evaluation = evaluator.evaluate(g.grasp);
      std::printf("%s grasp: %s, %zu contacts, epsilon %.6f\n", g.name, verdict(evaluation.result.status),
                  evaluation.contacts.size(), evaluation.result.quality);
    }
  } catch (const graspmc::Error &error) {
    std::fprintf(stderr, "evaluate_grasp: %s: %s\n", graspmc::status_str(error.status()), error.what());
    return 1;
  } catch (const std::exception &error) {
    // An exception of close_jaws() would arrive here, rethrown by evaluate().
    std::fprintf(stderr, "evaluate_grasp: %s\n", error.what());
    return 1;
  }
  return 0;
}

// Grasps evaluated two ways: by graspmc's built-in evaluator (parry) and by a Bullet contact
// evaluator plugged in through gmc_evaluator_new_contact_callback (bullet_contacts.hpp).
//
//   bullet_evaluator [--iterations N] [--sketch M] GRIPPER.urdf OBJECT.obj|stl FRAME_LINK JOINT:OPEN:CLOSED...
//   bullet_evaluator [--iterations N] [--sketch M]     (the box gripper and bottle of the examples)
//
// Each JOINT:OPEN:CLOSED is a finger: a prismatic joint and its values open and closed. The
// same spec goes to both evaluators. Prints, for a few grasps of the box gripper on the bottle
// (or, for another gripper and object, grasps from the object's top and sides), the status and
// quality ε each evaluator gives, then runs the learner on the Bullet evaluator: N iterations
// (300 unless given) after a rough sketch of M random-walk proposals (the learner's default,
// 1000, unless given).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "bullet_contacts.hpp"

namespace {

struct Example {
  const char *what;
  gmc_pose grasp;
};

int run(int argc, char **argv) {
  size_t iterations = 300;
  std::optional<size_t> sketch_size;  // the learner's default unless given
  while (argc >= 3 && (std::string(argv[1]) == "--iterations" || std::string(argv[1]) == "--sketch")) {
    (std::string(argv[1]) == "--iterations" ? iterations : sketch_size.emplace()) = std::stoul(argv[2]);
    argc -= 2;
    argv += 2;
  }
  std::string urdf = GMC_EXAMPLE_GRIPPER, mesh_path = GMC_EXAMPLE_DATA "/bottle.obj";
  gmc_bullet::GripperSpec spec;
  spec.frame_link = "tcp";
  spec.fingers = {{"left_joint", 0.05, 0.0}, {"right_joint", 0.05, 0.0}};
  if (argc >= 5) {
    urdf = argv[1];
    mesh_path = argv[2];
    spec.frame_link = argv[3];
    spec.fingers.clear();
    for (int i = 4; i < argc; ++i) {
      const std::string finger = argv[i];
      const size_t first = finger.find(':'), second = finger.rfind(':');
      if (first == std::string::npos || first == second) throw std::runtime_error("expected JOINT:OPEN:CLOSED, got " + finger);
      spec.fingers.push_back({finger.substr(0, first), std::stod(finger.substr(first + 1, second - first - 1)),
                              std::stod(finger.substr(second + 1))});
    }
  } else if (argc != 1) {
    std::fprintf(stderr, "usage: bullet_evaluator [--iterations N] [--sketch M] [GRIPPER.urdf OBJECT.obj FRAME_LINK JOINT:OPEN:CLOSED...]\n");
    return 2;
  }

  // The gripper and object as graspmc loads them, for both evaluators.
  const gmc_bullet::Scene scene = gmc_bullet::load_scene(urdf, spec, mesh_path);
  const auto &gripper = scene.gripper;
  const auto &object = scene.object;
  const gmc_object_info &info = scene.info;

  const gmc_evaluator *builtin = nullptr;
  gmc_bullet::check("gmc_evaluator_new_builtin", gmc_evaluator_new_builtin(gripper.get(), object.get(), nullptr, &builtin));
  std::unique_ptr<const gmc_evaluator, void (*)(const gmc_evaluator *)> builtin_owner(builtin, gmc_evaluator_free);

  // The Bullet evaluator on the object's triangles and the gripper's boxes, as graspmc loaded
  // them. graspmc owns it once the callback evaluator exists (destroy deletes it).
  auto bullet = std::make_unique<gmc_bullet::ContactEvaluator>(gmc_bullet::object_mesh(object.get()),
                                                               gmc_bullet::BoxGripper(gripper.get(), spec));
  gmc_gws_params params;
  gmc_bullet::check("gmc_gws_params_default", gmc_gws_params_default(&params));
  std::copy(info.center_of_mass, info.center_of_mass + 3, params.torque_reference);
  params.torque_scale = info.torque_scale;
  const gmc_contact_callback callback = gmc_bullet::ContactEvaluator::owning_callback(std::move(bullet));
  const gmc_evaluator *bullet_evaluator = nullptr;
  const gmc_status created = gmc_evaluator_new_contact_callback(&callback, &params, &bullet_evaluator);
  if (created != GMC_STATUS_OK) {
    callback.destroy(callback.user_data);  // not called by graspmc when creation fails
    gmc_bullet::check("gmc_evaluator_new_contact_callback", created);
  }
  std::unique_ptr<const gmc_evaluator, void (*)(const gmc_evaluator *)> bullet_owner(bullet_evaluator, gmc_evaluator_free);

  // Grasps around the object's bounding box: from the side at mid height, closing
  // horizontally; from the top; one too deep (the palm in the object); one beside it.
  const btVector3 low(info.bounds_min[0], info.bounds_min[1], info.bounds_min[2]);
  const btVector3 high(info.bounds_max[0], info.bounds_max[1], info.bounds_max[2]);
  const btVector3 centre = 0.5 * (low + high);
  const double half_x = 0.5 * (high.x() - low.x());
  const std::vector<Example> examples = {
      {"side, body centre", gmc_bullet::grasp_at(btVector3(centre.x() + half_x - 0.02, centre.y(), low.z() + 0.4 * (high.z() - low.z())),
                                     btVector3(-1, 0, 0), btVector3(0, 1, 0))},
      {"side, closing vertically",
       gmc_bullet::grasp_at(btVector3(centre.x() + half_x - 0.01, centre.y(), low.z() + 0.4 * (high.z() - low.z())),
                btVector3(-1, 0, 0), btVector3(0, 0, 1))},
      {"top, around the neck", gmc_bullet::grasp_at(btVector3(centre.x(), centre.y(), high.z() - 0.015), btVector3(0, 0, -1),
                                        btVector3(1, 0, 0))},
      {"side, palm inside", gmc_bullet::grasp_at(btVector3(centre.x() - 0.02, centre.y(), centre.z()), btVector3(-1, 0, 0),
                                     btVector3(0, 1, 0))},
      {"beside the object", gmc_bullet::grasp_at(btVector3(centre.x() + half_x + 0.2, centre.y(), centre.z()), btVector3(-1, 0, 0),
                                     btVector3(0, 1, 0))},
  };

  std::printf("graspmc %s, Bullet %d (%s precision); object %s: %zu triangles, centre of mass %.4f %.4f %.4f\n",
              gmc_version(), btGetVersion(), sizeof(btScalar) == 8 ? "double" : "single", mesh_path.c_str(),
              info.triangle_count, info.center_of_mass[0], info.center_of_mass[1], info.center_of_mass[2]);
  for (const Example &example : examples) {
    std::printf("%s: position %.4f %.4f %.4f\n", example.what, example.grasp.position[0], example.grasp.position[1],
                example.grasp.position[2]);
    for (const auto &[name, evaluator] : {std::make_pair("  built-in", builtin), std::make_pair("  Bullet  ", bullet_evaluator)}) {
      gmc_grasp_result result;
      gmc_contact contacts[64];
      gmc_bullet::check("gmc_evaluator_evaluate",
                        gmc_evaluator_evaluate(evaluator, &example.grasp, &result, contacts, 64, nullptr, 0));
      std::printf("%s %-16s epsilon %.6f, %zu contacts\n", name, gmc_bullet::status_name(result.status), result.quality,
                  result.contact_count);
    }
  }

  // The learner on the Bullet evaluator: five demonstrations found with the built-in evaluator
  // (and kept only where Bullet agrees they are valid), the weak bias, `iterations`. Every
  // grasp it learns is checked with the built-in evaluator too.
  gmc_demonstration_options demo_options;
  gmc_bullet::check("gmc_demonstration_options_default", gmc_demonstration_options_default(&demo_options));
  demo_options.seed = 1;
  gmc_demonstration demonstrations[5];
  size_t found = 0;
  gmc_bullet::check("gmc_demonstrate", gmc_demonstrate(builtin, object.get(), &demo_options, demonstrations, 5, &found));
  std::vector<gmc_pose> demos;
  for (size_t i = 0; i < found; ++i) {
    gmc_grasp_result result;
    gmc_bullet::check("gmc_evaluator_evaluate", gmc_evaluator_evaluate(bullet_evaluator, &demonstrations[i].pose,
                                                                      &result, nullptr, 0, nullptr, 0));
    if (result.status == GMC_GRASP_VALID) demos.push_back(demonstrations[i].pose);
  }
  if (demos.empty()) throw std::runtime_error("no demonstration is valid for the Bullet evaluator");
  gmc_learner_options options;
  gmc_bullet::check("gmc_learner_options_default", gmc_learner_options_default(&options));
  options.bias = GMC_BIAS_WEAK;
  if (sketch_size) options.sketch_size = *sketch_size;
  gmc_learner *learner_handle = nullptr;
  gmc_bullet::check("gmc_learner_new",
                    gmc_learner_new(bullet_evaluator, demos.data(), demos.size(), &options, &learner_handle));
  std::unique_ptr<gmc_learner, void (*)(gmc_learner *)> learner(learner_handle, gmc_learner_free);
  gmc_bullet::check("gmc_learner_run", gmc_learner_run(learner.get(), iterations, nullptr, nullptr));
  size_t count = 0;
  const gmc_status asked = gmc_learner_grasps(learner.get(), nullptr, 0, &count);
  if (asked != GMC_STATUS_BUFFER_TOO_SMALL) throw std::runtime_error("the learner on Bullet learned no grasp");
  std::vector<gmc_learned_grasp> grasps(count);
  gmc_bullet::check("gmc_learner_grasps", gmc_learner_grasps(learner.get(), grasps.data(), count, &count));
  size_t confirmed = 0;
  for (const gmc_learned_grasp &grasp : grasps) {
    gmc_grasp_result result;
    gmc_bullet::check("gmc_evaluator_evaluate",
                      gmc_evaluator_evaluate(builtin, &grasp.pose, &result, nullptr, 0, nullptr, 0));
    confirmed += result.status == GMC_GRASP_VALID;
  }
  std::printf("learner on the Bullet evaluator: %zu demonstrations, %zu grasps in %zu iterations, "
              "%zu of them valid for the built-in evaluator too\n",
              demos.size(), count, iterations, confirmed);
  return 0;
}

}  // namespace

int main(int argc, char **argv) {
  if (gmc_abi_version() != GMC_ABI_VERSION) {
    std::fprintf(stderr, "bullet_evaluator: built for ABI %d, the loaded graspmc %s has ABI %u\n", GMC_ABI_VERSION,
                 gmc_version(), gmc_abi_version());
    return 1;
  }
  try {
    return run(argc, argv);
  } catch (const std::exception &error) {
    std::fprintf(stderr, "bullet_evaluator: %s\n", error.what());
    return 1;
  }
}

// Agreement of the Bullet contact evaluator (bullet_contacts.hpp) with graspmc's built-in
// evaluator (parry), on the same gripper and object mesh over seeded random grasps.
//
//   bullet_agreement [--poses N] [--seed S] [--show K] [GRIPPER.urdf OBJECT.obj]
//
// Default: the box gripper of ffi-tests/data on examples-c/data/bottle.obj, 1000 poses, seed 1.
// (Another gripper needs the same spec as the default: fingers `left_joint`, `right_joint`
// open at 0.05 and closed at 0, frame link `tcp`.)
//
// The poses: a surface point drawn uniformly by area; the approach direction (gripper +z)
// drawn uniformly in the cone of half-angle 30° around the inward normal there; a roll about
// it uniform in [0, 2π); the gripper frame (between the fingers, at their mid length) placed
// at a depth uniform in [-1, 3] cm along the approach from the surface point (positive =
// towards the inside).
//
// What is measured and required (exit status 1 below a threshold):
//   - valid/invalid agreement: the share of poses that both evaluators call valid (force
//     closure) or both invalid, >= 96 %.
//   - contacts, where both are valid: each evaluator reports at most 4 representative
//     contacts per finger, extreme points of each finger's contact patch: the object's surface
//     within the 0.5 mm contact prediction of the closed finger. The distance of a contact of
//     one evaluator to the other's patch is 0 where it lies within the prediction of the other's
//     closed fingers (it is then a point of that patch), else its distance to the nearest of the
//     patch points the other found (clipped triangle corners: a sample of the patch, so this
//     bounds the distance from above). The distance of the two evaluations is the largest over
//     the contacts of both, so it catches a missing, extra or displaced contact and needs no
//     pairing of the fingers. Required: <= 1 mm for >= 97 % of the both-valid poses. (Each
//     engine samples a patch at different corners, so the distance to the other's sampled
//     points alone, printed too, exceeds 1 mm where a patch is a long strip along a facet
//     nearly parallel to the finger.)
// The disagreements (first --show of each kind) are printed with both evaluators' details.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "bullet_contacts.hpp"

namespace {

// SplitMix64: a small seeded generator whose stream is the same on every platform (the
// standard library's distributions are not).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

 private:
  uint64_t state_;
};

// Draws grasp poses around the surface of `mesh` (see the file comment).
class PoseSampler {
 public:
  explicit PoseSampler(const gmc_bullet::Mesh &mesh) : mesh_(mesh) {
    double total = 0.0;
    for (size_t t = 0; t < mesh.triangle_count(); ++t) {
      total += 0.5 * edge(t, 1).cross(edge(t, 2)).length();
      cumulative_.push_back(total);
    }
  }

  gmc_pose draw(Random &random) const {
    const double pick = random.uniform() * cumulative_.back();
    const size_t t = static_cast<size_t>(std::upper_bound(cumulative_.begin(), cumulative_.end(), pick) - cumulative_.begin());
    const size_t triangle = std::min(t, cumulative_.size() - 1);
    // Uniform in the triangle.
    double u = random.uniform(), v = random.uniform();
    if (u + v > 1.0) {
      u = 1.0 - u;
      v = 1.0 - v;
    }
    const btVector3 point = vertex(triangle, 0) + u * edge(triangle, 1) + v * edge(triangle, 2);
    const btVector3 inward = -edge(triangle, 1).cross(edge(triangle, 2)).normalized();
    // Uniform in the cone of half-angle 30° around the inward normal.
    const double cos_tilt = random.uniform(std::cos(30.0 * M_PI / 180.0), 1.0);
    const double sin_tilt = std::sqrt(1.0 - cos_tilt * cos_tilt);
    const double azimuth = random.uniform(0.0, 2.0 * M_PI);
    btVector3 p, q;
    btPlaneSpace1(inward, p, q);
    const btVector3 approach =
        (cos_tilt * inward + sin_tilt * (std::cos(azimuth) * p + std::sin(azimuth) * q)).normalized();
    const double roll = random.uniform(0.0, 2.0 * M_PI);
    btPlaneSpace1(approach, p, q);
    const btVector3 closing = std::cos(roll) * p + std::sin(roll) * q;
    const btVector3 position = point + random.uniform(-0.01, 0.03) * approach;
    return gmc_bullet::grasp_at(position, approach, closing);
  }

 private:
  btVector3 vertex(size_t triangle, int corner) const {
    const uint32_t i = mesh_.indices[3 * triangle + corner];
    return btVector3(mesh_.vertices[3 * i], mesh_.vertices[3 * i + 1], mesh_.vertices[3 * i + 2]);
  }
  btVector3 edge(size_t triangle, int corner) const { return vertex(triangle, corner) - vertex(triangle, 0); }

  const gmc_bullet::Mesh &mesh_;
  std::vector<double> cumulative_;
};

// The largest distance from a point of `from` to the nearest point of `to`.
double directed_distance(const std::vector<gmc_contact> &from, const std::vector<gmc_contact> &to) {
  double largest = 0.0;
  for (const gmc_contact &a : from) {
    double nearest = INFINITY;
    for (const gmc_contact &b : to) nearest = std::min(nearest, gmc_bullet::point_of(a).distance(gmc_bullet::point_of(b)));
    largest = std::max(largest, nearest);
  }
  return largest;
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const size_t index = static_cast<size_t>(std::ceil(fraction * static_cast<double>(values.size()))) - 1;
  return values[std::min(index, values.size() - 1)];
}

struct Verdict {
  bool failed = false;  // graspmc's quality failed (GMC_STATUS_NUMERICAL_ERROR: a Qhull error)
  std::string error;
  gmc_grasp_result result;
  std::vector<gmc_contact> contacts;
  std::vector<double> joints;
};

Verdict evaluate(const gmc_evaluator *evaluator, const gmc_pose &grasp) {
  Verdict verdict;
  verdict.contacts.resize(256);
  verdict.joints.resize(64);
  const gmc_status status = gmc_evaluator_evaluate(evaluator, &grasp, &verdict.result, verdict.contacts.data(),
                                                   verdict.contacts.size(), verdict.joints.data(), verdict.joints.size());
  if (status == GMC_STATUS_NUMERICAL_ERROR) {
    // Counted and shown, not fatal: the pose is then not valid for this evaluator.
    verdict.failed = true;
    verdict.error = gmc_bullet::graspmc_error("gmc_evaluator_evaluate", status).substr(0, 200);
    verdict.result = gmc_grasp_result{GMC_GRASP_NO_FORCE_CLOSURE, 0.0, 0, 0};
    verdict.contacts.clear();
    verdict.joints.assign(64, NAN);
    return verdict;
  }
  gmc_bullet::check("gmc_evaluator_evaluate", status);
  verdict.contacts.resize(verdict.result.contact_count);
  verdict.joints.resize(verdict.result.joint_count);
  return verdict;
}

void print_contacts(const char *who, const std::vector<gmc_contact> &contacts) {
  for (const gmc_contact &c : contacts) {
    std::printf("      %s point %9.5f %9.5f %9.5f  normal %7.4f %7.4f %7.4f\n", who, c.point[0], c.point[1], c.point[2],
                c.normal[0], c.normal[1], c.normal[2]);
  }
}

int run(int argc, char **argv) {
  size_t pose_count = 1000, show = 3;
  uint64_t seed = 1;
  std::string urdf = GMC_EXAMPLE_GRIPPER, mesh_path = GMC_EXAMPLE_DATA "/bottle.obj";
  std::vector<std::string> files;
  bool clip_faces = false, show_patches = false;
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument == "--clip-faces") {
      clip_faces = true;
    } else if (argument == "--patches") {
      show_patches = true;
    } else if ((argument == "--poses" || argument == "--seed" || argument == "--show") && i + 1 < argc) {
      const unsigned long long value = std::stoull(argv[++i]);
      (argument == "--poses" ? pose_count : argument == "--show" ? show : seed) = value;
    } else {
      files.push_back(argument);
    }
  }
  if (files.size() == 2) {
    urdf = files[0];
    mesh_path = files[1];
  } else if (!files.empty()) {
    std::fprintf(stderr, "usage: bullet_agreement [--poses N] [--seed S] [--show K] [GRIPPER.urdf OBJECT.obj]\n");
    return 2;
  }
  gmc_bullet::GripperSpec spec;
  spec.frame_link = "tcp";
  spec.fingers = {{"left_joint", 0.05, 0.0}, {"right_joint", 0.05, 0.0}};

  const gmc_bullet::Scene scene = gmc_bullet::load_scene(urdf, spec, mesh_path);
  const auto &gripper = scene.gripper;
  const auto &object = scene.object;
  const gmc_object_info &info = scene.info;

  // The surface graspmc has, for Bullet and for drawing poses.
  const gmc_bullet::Mesh mesh = gmc_bullet::object_mesh(object.get());

  const gmc_evaluator *builtin_handle = nullptr;
  gmc_bullet::check("gmc_evaluator_new_builtin",
                    gmc_evaluator_new_builtin(gripper.get(), object.get(), nullptr, &builtin_handle));
  std::unique_ptr<const gmc_evaluator, void (*)(const gmc_evaluator *)> builtin(builtin_handle, gmc_evaluator_free);
  // The same built-in evaluator keeping every distinct contact point of each finger's patch.
  gmc_evaluator_options patch_options;
  gmc_bullet::check("gmc_evaluator_options_default", gmc_evaluator_options_default(&patch_options));
  patch_options.contacts_per_finger = 100000;
  const gmc_evaluator *patch_handle = nullptr;
  gmc_bullet::check("gmc_evaluator_new_builtin",
                    gmc_evaluator_new_builtin(gripper.get(), object.get(), &patch_options, &patch_handle));
  std::unique_ptr<const gmc_evaluator, void (*)(const gmc_evaluator *)> builtin_patch(patch_handle, gmc_evaluator_free);
  gmc_bullet::Options bullet_options;
  bullet_options.clip_faces = clip_faces;
  gmc_bullet::ContactEvaluator bullet(mesh, gmc_bullet::BoxGripper(gripper.get(), spec), bullet_options);
  gmc_gws_params params;
  gmc_bullet::check("gmc_gws_params_default", gmc_gws_params_default(&params));
  std::copy(info.center_of_mass, info.center_of_mass + 3, params.torque_reference);
  params.torque_scale = info.torque_scale;
  const gmc_contact_callback callback = gmc_bullet::ContactEvaluator::callback(bullet);
  const gmc_evaluator *bullet_handle = nullptr;
  gmc_bullet::check("gmc_evaluator_new_contact_callback",
                    gmc_evaluator_new_contact_callback(&callback, &params, &bullet_handle));
  std::unique_ptr<const gmc_evaluator, void (*)(const gmc_evaluator *)> bullet_evaluator(bullet_handle, gmc_evaluator_free);

  // graspmc's joint index of each finger joint, to turn its final joint values into closures.
  std::vector<size_t> finger_joint_index(spec.fingers.size(), 0);
  size_t joint_count = 0;
  gmc_bullet::check("gmc_gripper_counts", gmc_gripper_counts(gripper.get(), nullptr, &joint_count, nullptr));
  for (size_t j = 0; j < joint_count; ++j) {
    char name[256];
    size_t length = 0;
    gmc_bullet::check("gmc_gripper_joint_name", gmc_gripper_joint_name(gripper.get(), j, name, sizeof name, &length));
    for (size_t f = 0; f < spec.fingers.size(); ++f) {
      if (spec.fingers[f].joint == name) finger_joint_index[f] = j;
    }
  }

  const PoseSampler sampler(mesh);
  Random random(seed);
  size_t builtin_failures = 0, bullet_failures = 0;
  size_t agree = 0, both_valid = 0, contacts_close = 0, shown_status = 0, shown_contacts = 0;
  size_t table[4][5] = {};  // built-in status x Bullet outcome (collision, no contact, NFC, valid, ...)
  std::vector<double> hausdorff, match, sampled, nearest, nearest_reverse, quality_error;
  const auto started = std::chrono::steady_clock::now();
  double builtin_seconds = 0.0, bullet_seconds = 0.0;
  for (size_t k = 0; k < pose_count; ++k) {
    const gmc_pose grasp = sampler.draw(random);
    const auto t0 = std::chrono::steady_clock::now();
    const Verdict parry = evaluate(builtin.get(), grasp);
    const auto t1 = std::chrono::steady_clock::now();
    const Verdict bt = evaluate(bullet_evaluator.get(), grasp);
    const auto t2 = std::chrono::steady_clock::now();
    builtin_seconds += std::chrono::duration<double>(t1 - t0).count();
    bullet_seconds += std::chrono::duration<double>(t2 - t1).count();
    const gmc_bullet::Evaluation &detail = bullet.last_evaluation();
    for (const auto &[who, verdict] : {std::make_pair("built-in", &parry), std::make_pair("Bullet", &bt)}) {
      if (!verdict->failed) continue;
      ++(verdict == &parry ? builtin_failures : bullet_failures);
      std::printf("  pose %zu: the %s evaluation failed: %s\n", k, who, verdict->error.c_str());
      if (verdict == &bt) print_contacts("Bullet  ", detail.contacts);
    }
    // Bullet's outcome in graspmc's terms: the callback reports a collision as no contacts.
    const uint32_t bullet_status = detail.outcome == gmc_bullet::Outcome::Collision ? GMC_GRASP_COLLISION : bt.result.status;
    table[parry.result.status][bullet_status]++;
    const bool parry_valid = parry.result.status == GMC_GRASP_VALID, bullet_valid = bt.result.status == GMC_GRASP_VALID;
    auto describe = [&](const char *why) {
      std::printf("  pose %zu (%s): position %.5f %.5f %.5f orientation %.5f %.5f %.5f %.5f\n", k, why, grasp.position[0],
                  grasp.position[1], grasp.position[2], grasp.orientation[0], grasp.orientation[1], grasp.orientation[2],
                  grasp.orientation[3]);
      std::printf("    built-in: %s, epsilon %.6g, closures", gmc_bullet::status_name(parry.result.status), parry.result.quality);
      for (size_t f = 0; f < spec.fingers.size(); ++f) {
        const double value = parry.joints.at(finger_joint_index[f]);
        std::printf(" %.6f", (value - spec.fingers[f].open) / (spec.fingers[f].closed - spec.fingers[f].open));
      }
      std::printf("\n    Bullet:   %s, epsilon %.6g, closures", gmc_bullet::status_name(bullet_status), bt.result.quality);
      for (double closure : detail.closure) std::printf(" %.6f", closure);
      std::printf("\n");
      print_contacts("built-in", parry.contacts);
      print_contacts("Bullet  ", bt.contacts);
      if (show_patches) {
        // With the distance of each point to the gripper (at Bullet's closures).
        for (const auto &[who, points] : {std::make_pair("built-in patch", evaluate(builtin_patch.get(), grasp).contacts),
                                          std::make_pair("Bullet patch  ", detail.patch)}) {
          for (const gmc_contact &c : points) {
            std::printf("      %s point %9.5f %9.5f %9.5f  normal %7.4f %7.4f %7.4f  gap %.3g\n", who, c.point[0], c.point[1],
                        c.point[2], c.normal[0], c.normal[1], c.normal[2],
                        bullet.distance_to_gripper(grasp, detail.closure, gmc_bullet::point_of(c)));
          }
        }
      }
    };
    if (parry_valid == bullet_valid) {
      ++agree;
    } else if (shown_status < show) {
      ++shown_status;
      describe("valid/invalid disagreement");
    }
    if (parry_valid && bullet_valid) {
      ++both_valid;
      const Verdict parry_patch = evaluate(builtin_patch.get(), grasp);
      std::vector<double> parry_closure;
      for (size_t f = 0; f < spec.fingers.size(); ++f) {
        parry_closure.push_back((parry.joints.at(finger_joint_index[f]) - spec.fingers[f].open) /
                                (spec.fingers[f].closed - spec.fingers[f].open));
      }
      // The largest distance from a contact of `from` to the patch of the fingers at `closure`,
      // sampled by `patch` (see the file comment).
      auto patch_distance = [&](const std::vector<gmc_contact> &from, const std::vector<double> &closure,
                                const std::vector<gmc_contact> &patch) {
        double largest = 0.0;
        for (const gmc_contact &c : from) {
          if (bullet.distance_to_gripper(grasp, closure, gmc_bullet::point_of(c)) > bullet_options.contact_prediction) {
            largest = std::max(largest, directed_distance({c}, patch));
          }
        }
        return largest;
      };
      const double distance = std::max(patch_distance(parry.contacts, detail.closure, detail.patch),
                                       patch_distance(bt.contacts, parry_closure, parry_patch.contacts));
      sampled.push_back(std::max(directed_distance(parry.contacts, detail.patch), directed_distance(bt.contacts, parry_patch.contacts)));
      hausdorff.push_back(std::max(directed_distance(parry.contacts, bt.contacts), directed_distance(bt.contacts, parry.contacts)));
      match.push_back(distance);
      for (const gmc_contact &c : bt.contacts) nearest.push_back(directed_distance({c}, parry_patch.contacts));
      for (const gmc_contact &c : parry.contacts) nearest_reverse.push_back(directed_distance({c}, detail.patch));
      quality_error.push_back(std::abs(bt.result.quality - parry.result.quality) / parry.result.quality);
      if (distance <= 1e-3) {
        ++contacts_close;
      } else if (shown_contacts < show) {
        ++shown_contacts;
        describe("contacts more than 1 mm apart");
      }
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();

  const double agreement = 100.0 * static_cast<double>(agree) / static_cast<double>(pose_count);
  const double close = both_valid ? 100.0 * static_cast<double>(contacts_close) / static_cast<double>(both_valid) : 0.0;
  std::printf("\n%zu poses (seed %llu) of %s on %s, Bullet %d in %s precision\n", pose_count,
              static_cast<unsigned long long>(seed), urdf.c_str(), mesh_path.c_str(), btGetVersion(),
              sizeof(btScalar) == 8 ? "double" : "single");
  std::printf("statuses (rows built-in, columns Bullet: collision, no contact, no force closure, valid):\n");
  for (uint32_t s : {GMC_GRASP_COLLISION, GMC_GRASP_NO_CONTACT, GMC_GRASP_NO_FORCE_CLOSURE, GMC_GRASP_VALID}) {
    std::printf("  %-17s %5zu %5zu %5zu %5zu\n", gmc_bullet::status_name(s), table[s][GMC_GRASP_COLLISION], table[s][GMC_GRASP_NO_CONTACT],
                table[s][GMC_GRASP_NO_FORCE_CLOSURE], table[s][GMC_GRASP_VALID]);
  }
  std::printf("quality failures (GMC_STATUS_NUMERICAL_ERROR, counted as not valid): built-in %zu, Bullet %zu\n",
              builtin_failures, bullet_failures);
  std::printf("valid/invalid agreement: %zu of %zu = %.1f %% (required >= 96 %%)\n", agree, pose_count, agreement);
  std::printf("both valid: %zu poses; contacts within 1 mm of the other's patch: %zu = %.1f %% (required >= 97 %%)\n",
              both_valid, contacts_close, close);
  std::printf("  distance to the other's patch: median %.3g m, 95th percentile %.3g m, max %.3g m\n", percentile(match, 0.5),
              percentile(match, 0.95), percentile(match, 1.0));
  const size_t sampled_close = static_cast<size_t>(std::count_if(sampled.begin(), sampled.end(), [](double d) { return d <= 1e-3; }));
  std::printf("  to the other's sampled patch points only: within 1 mm %zu = %.1f %%; median %.3g m, 95th percentile %.3g m, max %.3g m\n",
              sampled_close, both_valid ? 100.0 * static_cast<double>(sampled_close) / static_cast<double>(both_valid) : 0.0,
              percentile(sampled, 0.5), percentile(sampled, 0.95), percentile(sampled, 1.0));
  std::printf("  each built-in contact to the nearest Bullet patch point: median %.3g m, 95th percentile %.3g m, max %.3g m\n",
              percentile(nearest_reverse, 0.5), percentile(nearest_reverse, 0.95), percentile(nearest_reverse, 1.0));
  std::printf("  Hausdorff distance of the reported sets: median %.3g m, 95th percentile %.3g m, max %.3g m\n", percentile(hausdorff, 0.5),
              percentile(hausdorff, 0.95), percentile(hausdorff, 1.0));
  std::printf("  each Bullet contact to the nearest built-in patch point: median %.3g m, 95th percentile %.3g m, max %.3g m\n",
              percentile(nearest, 0.5), percentile(nearest, 0.95), percentile(nearest, 1.0));
  std::printf("  relative difference of epsilon: median %.3g, 95th percentile %.3g\n", percentile(quality_error, 0.5),
              percentile(quality_error, 0.95));
  std::printf("time: %.2f s (built-in %.2f s, Bullet with graspmc's quality %.2f s)\n", seconds, builtin_seconds,
              bullet_seconds);
  const bool pass = agreement >= 96.0 && both_valid > 0 && close >= 97.0;
  std::printf("%s\n", pass ? "agreement: PASS" : "agreement: FAIL");
  return pass ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception &error) {
    std::fprintf(stderr, "bullet_agreement: %s\n", error.what());
    return 1;
  }
}

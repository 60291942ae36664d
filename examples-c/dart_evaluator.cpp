// A contact-callback evaluator on DART (C++17, graspmc.hpp): DART's URDF loader reads the
// gripper, DART's collision detection (FCL) places it at the grasp, checks the open gripper for
// collision and closes each finger onto the object mesh; the contacts go back to graspmc, which
// computes the grasp quality ε. The program then
//   1. evaluates poses with this DART evaluator and with graspmc's built-in evaluator, side by
//      side, and counts how often the two agree on valid / invalid (300 seeded poses);
//   2. runs graspmc's learner on the DART evaluator, from demonstrations made with the built-in
//      evaluator, and reports how many of the learned grasps the built-in evaluator calls valid.
//
//   dart_evaluator [gripper.urdf mesh.obj] [iterations]
//
// Defaults: the box gripper and the bottle in examples-c/data, 300 learner iterations. Exits
// nonzero when a call fails or a check at the end of main() does not hold, so CI can run it.
//
// Both evaluators see the same gripper (one URDF, one grasp spec: `grasp_spec()`) and the same
// object (one mesh file, read by graspmc and by DART's Assimp loader). The C API has no way to
// read an object's triangles back, so a mesh that both sides need is a file both can read.
//
// Geometry choices, all DART's own facilities (DART 6.12 as packaged by Debian, whose libdart-dev
// brings FCL; DART's Bullet and ODE detectors are separate packages and are not used):
// - Collision detector: FCL, with the finger boxes as FCL boxes tested against the mesh's BVH
//   (`FCLCollisionDetector::PRIMITIVE`). DART's default turns boxes into meshes instead; its
//   mesh-vs-mesh contacts were measured on this gripper and bottle: about one point in a
//   thousand lies millimetres off both surfaces, and a tenth of the normals are more than 30°
//   off the surface normal (normals of the boxes' side faces). The box-vs-mesh contacts lie on
//   the surface. FCL reports one contact per triangle, so the object's triangles should be
//   smaller than the finger faces for the contacts to spread over a pad (bottle.obj's are).
// - FCL tests surfaces only: a box wholly inside the object (or the object wholly inside a box)
//   is no collision for it. The open-gripper check adds the two containment tests graspmc's
//   built-in evaluator makes: each shape's origin inside the object (ray parity against the
//   mesh), and the object's centre inside a box or sphere shape.
// - Closing: each finger's joints move from their open to their closed values (t from 0 to 1,
//   the other fingers open), scanned in steps of `Settings::closing_step` of joint travel and
//   refined by bisection to `Settings::closing_tolerance` (1 µm); the scan step must stay below
//   the thinnest part of finger or object, or a finger could step over it.
// - Contacts: DART reports contacts only between penetrating shapes, so they are taken with the
//   finger pressed `Settings::contact_depth` past its first touch (0.5 mm, the built-in
//   evaluator's contact prediction), then reduced to a few per finger as graspmc does.
// - Normals: DART's `Contact::normal` points from the second collision object to the first (into
//   the object when the object is first), but FCL's box-vs-triangle normals stray from the
//   surface and about one in twenty points the wrong way. Each contact names the object's
//   triangle it lies on (`Contact::triID`), so the normal given to graspmc is that triangle's
//   inward normal: graspmc's convention, the direction the finger pushes. At an edge of the
//   object that is the normal of one of the facets meeting there.
#include <graspmc.hpp>

#include <dart/collision/CollisionGroup.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionOption.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/config.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/FreeJoint.hpp>
#include <dart/dynamics/MeshShape.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <memory>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#ifndef GRASPMC_EXAMPLE_DATA
#define GRASPMC_EXAMPLE_DATA "data"
#endif

namespace {

constexpr double pi = 3.14159265358979323846;

// The grasp spec of the box gripper (examples-c/data/box_gripper.urdf), given to graspmc and to
// the DART evaluator alike: the TCP link is the gripper frame, approach +z, and each prismatic
// jaw is a finger of its own, 5 cm (open) to 0 (closed). The URDF's `mimic` of the right jaw is
// ignored by both, as graspmc does for a joint a spec lists: each finger closes on its own.
graspmc::GripperOptions grasp_spec() {
  graspmc::GripperOptions spec;
  spec.frame_link = "tcp";
  spec.approach_axis = {0.0, 0.0, 1.0};
  spec.closing_joints = {{"left_joint", 0, 0.05, 0.0}, {"right_joint", 1, 0.05, 0.0}};
  return spec;
}

Eigen::Isometry3d to_isometry(const graspmc::Pose &pose) {
  const Eigen::Quaterniond q(pose.orientation[0], pose.orientation[1], pose.orientation[2], pose.orientation[3]);
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  transform.linear() = q.normalized().toRotationMatrix();
  transform.translation() = Eigen::Vector3d(pose.position[0], pose.position[1], pose.position[2]);
  return transform;
}

// What the DART evaluator saw at the last grasp, before graspmc's verdict (which only knows
// the contacts: a collision and a finger that closed on nothing both reach it as no contacts).
enum class DartVerdict { collision, finger_missed, contacts };

const char *dart_verdict_name(DartVerdict verdict) {
  switch (verdict) {
    case DartVerdict::collision: return "collision";
    case DartVerdict::finger_missed: return "finger missed";
    default: return "contacts";
  }
}

// The contact evaluation on DART: a gripper skeleton from URDF and a fixed object skeleton with
// the mesh, one FCL detector, one collision group for the object, the gripper and each finger.
// Not thread-safe (one DART world); graspmc calls a contact callback one call at a time.
class DartContactEvaluator {
 public:
  struct Settings {
    double closing_step = 1e-3;       // scan step, in joint units (metres for prismatic jaws)
    double closing_tolerance = 1e-6;  // bisection stops when the bracket is this small
    double contact_depth = 5e-4;      // how far past first touch the contacts are taken
    std::size_t contacts_per_finger = 4;
  };

  DartContactEvaluator(const std::string &urdf_path, const std::string &mesh_path,
                       const graspmc::GripperOptions &spec, const Settings &settings)
      : settings_(settings) {
    // The gripper: DART's URDF loader; its root gets a free joint, which places it.
    dart::utils::DartLoader loader;
    gripper_ = loader.parseSkeleton(dart::common::Uri::createFromPath(urdf_path));
    if (!gripper_) throw std::runtime_error("DART could not load the URDF " + urdf_path);
    if (gripper_->getRootJoint()->getType() != dart::dynamics::FreeJoint::getStaticType()) {
      throw std::runtime_error("the URDF's root joint is not a DART FreeJoint");
    }
    frame_ = gripper_->getBodyNode(spec.frame_link);
    if (frame_ == nullptr) throw std::runtime_error("the URDF has no link " + spec.frame_link);

    // The object: the same mesh file, read by Assimp, welded at the world origin, so that the
    // DART world frame is the object frame in which graspmc poses grasps.
    const aiScene *scene = dart::dynamics::MeshShape::loadMesh(mesh_path);
    if (scene == nullptr) throw std::runtime_error("DART could not load the mesh " + mesh_path);
    auto mesh = std::make_shared<dart::dynamics::MeshShape>(Eigen::Vector3d::Ones(), scene);
    read_triangles(*scene);
    object_ = dart::dynamics::Skeleton::create("object");
    auto *body = object_->createJointAndBodyNodePair<dart::dynamics::WeldJoint>().second;
    body->setName("object");
    object_shape_ = body->createShapeNodeWith<dart::dynamics::CollisionAspect>(mesh);

    // FCL's own box-vs-mesh test (see the top of the file for why not DART's box-as-mesh
    // default); DART warns once on stderr that primitive support is incomplete in FCL.
    auto fcl = dart::collision::FCLCollisionDetector::create();
    fcl->setPrimitiveShapeType(dart::collision::FCLCollisionDetector::PRIMITIVE);
    detector_ = fcl;
    object_group_ = detector_->createCollisionGroup(object_.get());
    gripper_group_ = detector_->createCollisionGroup(gripper_.get());

    // The fingers: the spec's joints, grouped; each finger moves the bodies below its joints.
    for (const graspmc::ClosingJoint &closing : spec.closing_joints) {
      dart::dynamics::Joint *joint = gripper_->getJoint(closing.joint);
      if (joint == nullptr || joint->getNumDofs() != 1) {
        throw std::runtime_error("the URDF has no one-degree-of-freedom joint " + closing.joint);
      }
      if (closing.finger >= fingers_.size()) fingers_.resize(closing.finger + 1);
      fingers_[closing.finger].joints.push_back({joint->getDof(0), closing.open, closing.closed});
    }
    for (Finger &finger : fingers_) {
      if (finger.joints.empty()) throw std::runtime_error("the grasp spec skips a finger index");
      if (!(finger.travel() > 0.0)) throw std::runtime_error("a finger of the grasp spec does not move");
      finger.group = detector_->createCollisionGroup();
      std::set<dart::dynamics::BodyNode *> bodies;
      for (const FingerJoint &joint : finger.joints) {
        add_subtree(joint.dof->getJoint()->getChildBodyNode(), bodies);
      }
      for (dart::dynamics::BodyNode *finger_body : bodies) finger.group->addShapeFramesOf(finger_body);
    }

    // The gripper frame in the root link's frame, with the gripper open (a fixed offset: the
    // frame link sits on the palm, not on a finger).
    set_closure(std::vector<double>(fingers_.size(), 0.0));
    dart::dynamics::FreeJoint::setTransformOf(gripper_->getRootJoint(), Eigen::Isometry3d::Identity());
    root_in_frame_ = frame_->getTransform(gripper_->getRootBodyNode()).inverse();
  }

  // The contacts of the fingers closed at `grasp` (gripper frame in the object frame): object
  // frame, unit normals into the object; none when the open gripper collides or a finger closes
  // on nothing. This is the function graspmc calls back.
  std::vector<graspmc::Contact> contacts(const graspmc::Pose &grasp) {
    std::vector<double> closure(fingers_.size(), 0.0);
    set_closure(closure);
    dart::dynamics::FreeJoint::setTransformOf(gripper_->getRootJoint(), to_isometry(grasp) * root_in_frame_);
    if (open_gripper_collides()) {
      last_verdict_ = DartVerdict::collision;
      return {};
    }
    for (std::size_t f = 0; f < fingers_.size(); f++) {
      const double touch = first_touch(f);
      if (!(touch <= 1.0)) {
        last_verdict_ = DartVerdict::finger_missed;
        return {};
      }
      // Pressed `contact_depth` further: the largest joint travel sets the rate in t.
      closure[f] = std::min(1.0, touch + settings_.contact_depth / fingers_[f].travel());
    }
    set_closure(closure);
    std::vector<graspmc::Contact> all;
    for (const Finger &finger : fingers_) {
      const std::vector<graspmc::Contact> patch = representative(finger_contacts(finger));
      if (patch.empty()) {  // cannot happen after a touch, unless the press pushed it through
        last_verdict_ = DartVerdict::finger_missed;
        return {};
      }
      all.insert(all.end(), patch.begin(), patch.end());
    }
    last_verdict_ = DartVerdict::contacts;
    return all;
  }

  DartVerdict last_verdict() const noexcept { return last_verdict_; }

 private:
  struct FingerJoint {
    dart::dynamics::DegreeOfFreedom *dof;
    double open, closed;
  };
  struct Finger {
    std::vector<FingerJoint> joints;
    std::shared_ptr<dart::collision::CollisionGroup> group;
    double travel() const {
      double largest = 0.0;
      for (const FingerJoint &joint : joints) largest = std::max(largest, std::fabs(joint.closed - joint.open));
      return largest;
    }
  };

  static void add_subtree(dart::dynamics::BodyNode *body, std::set<dart::dynamics::BodyNode *> &bodies) {
    bodies.insert(body);
    for (std::size_t i = 0; i < body->getNumChildBodyNodes(); i++) add_subtree(body->getChildBodyNode(i), bodies);
  }

  // Finger f's joints at closure t (0 open, 1 closed).
  void set_finger(std::size_t f, double t) {
    for (const FingerJoint &joint : fingers_[f].joints) joint.dof->setPosition(joint.open + t * (joint.closed - joint.open));
  }
  void set_closure(const std::vector<double> &closure) {
    for (std::size_t f = 0; f < fingers_.size(); f++) set_finger(f, closure[f]);
  }

  bool touches(dart::collision::CollisionGroup &group) {
    const dart::collision::CollisionOption quick(false, 1);  // yes or no: no contact points
    return object_group_->collide(&group, quick);
  }

  // The open gripper against the object: surface intersection (FCL), then containment.
  bool open_gripper_collides() {
    if (touches(*gripper_group_)) return true;
    for (std::size_t b = 0; b < gripper_->getNumBodyNodes(); b++) {
      const dart::dynamics::BodyNode *body = gripper_->getBodyNode(b);
      for (const dart::dynamics::ShapeNode *node : body->getShapeNodesWith<dart::dynamics::CollisionAspect>()) {
        const Eigen::Isometry3d pose = node->getWorldTransform();
        if (inside_object(pose.translation())) return true;
        if (shape_contains(*node->getShape(), pose.inverse() * centre_)) return true;
      }
    }
    return false;
  }

  // The closure t in (0, 1] at which finger f (the others open) first touches the object, within
  // the tolerance (the touching side of the bracket); infinity when it closes on nothing.
  double first_touch(std::size_t f) {
    const double travel = fingers_[f].travel();
    const int steps = std::max(1, static_cast<int>(std::ceil(travel / settings_.closing_step)));
    double free = 0.0;
    double result = std::numeric_limits<double>::infinity();
    for (int k = 1; k <= steps; k++) {
      const double t = static_cast<double>(k) / steps;
      set_finger(f, t);
      if (touches(*fingers_[f].group)) {
        double hit = t;
        while ((hit - free) * travel > settings_.closing_tolerance) {
          const double middle = 0.5 * (free + hit);
          set_finger(f, middle);
          (touches(*fingers_[f].group) ? hit : free) = middle;
        }
        result = hit;
        break;
      }
      free = t;
    }
    set_finger(f, 0.0);
    return result;
  }

  // Every contact point DART reports between the finger and the object, normals into the object.
  std::vector<graspmc::Contact> finger_contacts(const Finger &finger) {
    dart::collision::CollisionOption option(true, 1000);
    dart::collision::CollisionResult result;
    object_group_->collide(finger.group.get(), option, &result);
    std::vector<graspmc::Contact> contacts;
    for (const dart::collision::Contact &contact : result.getContacts()) {
      // The object's triangle DART names for the contact gives the normal: the facet's inward
      // normal. (DART's own `normal`, from object 2 to object 1, is into the object when the
      // object is object 1, but FCL's box-vs-triangle normals stray from the surface and some
      // have the wrong sign.)
      const bool object_first = contact.collisionObject1->getShapeFrame() == object_shape_;
      const int triangle = object_first ? contact.triID1 : contact.triID2;
      if (triangle < 0 || static_cast<std::size_t>(triangle) >= facet_normals_.size()) {
        throw std::runtime_error("DART reported a contact on triangle " + std::to_string(triangle) +
                                 ", which the object does not have");
      }
      const Eigen::Vector3d &normal = facet_normals_[static_cast<std::size_t>(triangle)];
      if (normal.isZero()) continue;  // a degenerate triangle has no normal
      graspmc::Contact out{};
      for (int i = 0; i < 3; i++) {
        out.point[i] = contact.point[i];
        out.normal[i] = normal[i];
      }
      contacts.push_back(out);
    }
    return contacts;
  }

  // At most `contacts_per_finger` contacts that span a finger's patch: its distinct points
  // farthest along directions spread evenly in the patch's tangent plane, half a step off its
  // principal axis (the built-in evaluator reduces its patches the same way).
  std::vector<graspmc::Contact> representative(const std::vector<graspmc::Contact> &patch) const {
    std::vector<graspmc::Contact> distinct;
    std::set<std::tuple<long long, long long, long long>> seen;
    for (const graspmc::Contact &c : patch) {
      const auto key = std::make_tuple(std::llround(c.point[0] / 1e-7), std::llround(c.point[1] / 1e-7),
                                       std::llround(c.point[2] / 1e-7));
      if (seen.insert(key).second) distinct.push_back(c);
    }
    const std::size_t count = settings_.contacts_per_finger;
    if (distinct.size() <= count) return distinct;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    for (const graspmc::Contact &c : distinct) normal += Eigen::Vector3d(c.normal[0], c.normal[1], c.normal[2]);
    normal.normalize();
    const Eigen::Vector3d helper = std::fabs(normal.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d t1 = normal.cross(helper).normalized(), t2 = normal.cross(t1);
    std::vector<Eigen::Vector2d> planar;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (const graspmc::Contact &c : distinct) {
      const Eigen::Vector3d p(c.point[0], c.point[1], c.point[2]);
      planar.emplace_back(p.dot(t1), p.dot(t2));
      centre += planar.back();
    }
    centre /= static_cast<double>(planar.size());
    Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
    for (const Eigen::Vector2d &q : planar) covariance += (q - centre) * (q - centre).transpose();
    const Eigen::Vector2d principal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(covariance).eigenvectors().col(1);
    std::vector<std::size_t> chosen;
    for (std::size_t k = 0; k < count; k++) {
      const double angle = 2.0 * pi * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
      const Eigen::Vector2d direction = Eigen::Rotation2Dd(angle) * principal;
      std::size_t farthest = 0;
      for (std::size_t i = 1; i < planar.size(); i++) {
        if (planar[i].dot(direction) > planar[farthest].dot(direction)) farthest = i;
      }
      if (std::find(chosen.begin(), chosen.end(), farthest) == chosen.end()) chosen.push_back(farthest);
    }
    std::vector<graspmc::Contact> out;
    for (std::size_t index : chosen) out.push_back(distinct[index]);
    return out;
  }

  // The object's triangles (object frame) and their inward unit normals (zero for a degenerate
  // one), in the order DART hands them to FCL, which is the order of `Contact::triID`: the
  // faces of each Assimp mesh in turn (DART's loader has Assimp triangulate every face).
  void read_triangles(const aiScene &scene) {
    for (unsigned m = 0; m < scene.mNumMeshes; m++) {
      const aiMesh &mesh = *scene.mMeshes[m];
      for (unsigned f = 0; f < mesh.mNumFaces; f++) {
        const aiFace &face = mesh.mFaces[f];
        if (face.mNumIndices != 3) throw std::runtime_error("the mesh has a face that is not a triangle");
        std::array<Eigen::Vector3d, 3> triangle;
        for (int i = 0; i < 3; i++) {
          const aiVector3D &v = mesh.mVertices[face.mIndices[i]];
          triangle[i] = Eigen::Vector3d(v.x, v.y, v.z);
        }
        const Eigen::Vector3d outward = (triangle[1] - triangle[0]).cross(triangle[2] - triangle[0]);
        const double area = outward.norm();
        triangles_.push_back(triangle);
        facet_normals_.push_back(area > 1e-14 ? Eigen::Vector3d(-outward / area) : Eigen::Vector3d::Zero());
      }
    }
    if (triangles_.empty()) throw std::runtime_error("the mesh has no triangles");
    // The centroid of the triangles' corners: the point whose enclosure by a gripper shape the
    // open check tests (inside the object for the bottle; graspmc uses the centre of mass).
    centre_.setZero();
    for (const auto &triangle : triangles_) centre_ += triangle[0] + triangle[1] + triangle[2];
    centre_ /= 3.0 * static_cast<double>(triangles_.size());
  }

  // Whether `point` is inside the closed object mesh: the parity of a ray's crossings
  // (Möller–Trumbore), along a direction no mesh of axis-aligned or revolved faces lines up with.
  bool inside_object(const Eigen::Vector3d &point) const {
    const Eigen::Vector3d direction = Eigen::Vector3d(0.5377, 0.6123, 0.5794).normalized();
    int crossings = 0;
    for (const auto &triangle : triangles_) {
      const Eigen::Vector3d e1 = triangle[1] - triangle[0], e2 = triangle[2] - triangle[0];
      const Eigen::Vector3d h = direction.cross(e2);
      const double a = e1.dot(h);
      if (std::fabs(a) < 1e-15) continue;
      const Eigen::Vector3d s = point - triangle[0];
      const double u = s.dot(h) / a;
      if (u < 0.0 || u > 1.0) continue;
      const Eigen::Vector3d q = s.cross(e1);
      const double v = direction.dot(q) / a;
      if (v < 0.0 || u + v > 1.0) continue;
      if (e2.dot(q) / a > 0.0) crossings++;
    }
    return crossings % 2 == 1;
  }


  // Whether a box or sphere shape contains `local` (a point in the shape's frame); false for
  // other shapes, which FCL's surface test alone then covers.
  static bool shape_contains(const dart::dynamics::Shape &shape, const Eigen::Vector3d &local) {
    if (const auto *box = dynamic_cast<const dart::dynamics::BoxShape *>(&shape)) {
      return (local.cwiseAbs().array() <= 0.5 * box->getSize().array()).all();
    }
    if (const auto *sphere = dynamic_cast<const dart::dynamics::SphereShape *>(&shape)) {
      return local.norm() <= sphere->getRadius();
    }
    return false;
  }

  Settings settings_;
  dart::dynamics::SkeletonPtr gripper_, object_;
  dart::dynamics::BodyNode *frame_ = nullptr;
  dart::dynamics::ShapeNode *object_shape_ = nullptr;
  Eigen::Isometry3d root_in_frame_ = Eigen::Isometry3d::Identity();
  std::shared_ptr<dart::collision::CollisionDetector> detector_;
  std::shared_ptr<dart::collision::CollisionGroup> object_group_, gripper_group_;
  std::vector<Finger> fingers_;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles_;
  std::vector<Eigen::Vector3d> facet_normals_;  // inward, one per triangle
  Eigen::Vector3d centre_ = Eigen::Vector3d::Zero();
  DartVerdict last_verdict_ = DartVerdict::contacts;
};

const char *verdict(uint32_t status) {
  switch (status) {
    case GMC_GRASP_VALID: return "valid";
    case GMC_GRASP_COLLISION: return "collision";
    case GMC_GRASP_NO_CONTACT: return "no contact";
    default: return "no force closure";
  }
}

// A pose near `centre`: the position moved by N(0, σ_p²) per axis, the orientation turned by a
// rotation vector N(0, σ_r²) per axis (body frame).
graspmc::Pose perturbed(const graspmc::Pose &centre, std::mt19937_64 &rng, double sigma_p, double sigma_r) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const Eigen::Vector3d w(sigma_r * normal(rng), sigma_r * normal(rng), sigma_r * normal(rng));
  const Eigen::Quaterniond q0(centre.orientation[0], centre.orientation[1], centre.orientation[2],
                              centre.orientation[3]);
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(w.norm(), w.norm() > 0 ? w.normalized() : Eigen::Vector3d::UnitX()));
  const Eigen::Quaterniond q = (q0 * turn).normalized();
  graspmc::Pose pose{};
  for (int i = 0; i < 3; i++) pose.position[i] = centre.position[i] + sigma_p * normal(rng);
  pose.orientation[0] = q.w();
  pose.orientation[1] = q.x();
  pose.orientation[2] = q.y();
  pose.orientation[3] = q.z();
  return pose;
}

}  // namespace

int main(int argc, char **argv) {
  if (graspmc::abi_version() != GMC_ABI_VERSION) {
    std::fprintf(stderr, "dart_evaluator: built for ABI %d, loaded library %s has ABI %u\n", GMC_ABI_VERSION,
                 graspmc::version().c_str(), graspmc::abi_version());
    return 1;
  }
  const std::string data = GRASPMC_EXAMPLE_DATA;
  const std::string urdf = argc > 2 ? argv[1] : data + "/box_gripper.urdf";
  const std::string mesh = argc > 2 ? argv[2] : data + "/bottle.obj";
  const char *iterations_arg = argc > 3 ? argv[3] : (argc == 2 ? argv[1] : nullptr);
  const std::size_t iterations = iterations_arg ? std::strtoul(iterations_arg, nullptr, 10) : 300;
  const auto started = std::chrono::steady_clock::now();
  try {
    // graspmc's side: the gripper with the spec, the object, the built-in evaluator.
    const graspmc::GripperOptions spec = grasp_spec();
    const graspmc::Gripper gripper = graspmc::Gripper::load_urdf(urdf, spec);
    const graspmc::Object object = graspmc::Object::load_mesh(mesh);
    const graspmc::ObjectInfo info = object.properties();
    const graspmc::EvaluatorOptions builtin_options = graspmc::evaluator_options_default();
    const graspmc::Evaluator builtin = graspmc::Evaluator::builtin(gripper, object, builtin_options);

    // DART's side, and the contact-callback evaluator over it. The quality is computed with the
    // built-in evaluator's friction model and, as it does, torques about the object's centre of
    // mass scaled by ρ. Evaluator::from_contacts wraps `contacts` in the C callback: its
    // trampoline catches every exception (rethrown here, in the C++ call that made the C call)
    // and answers graspmc's buffer-too-small protocol, so any number of contacts may be returned.
    DartContactEvaluator::Settings settings;
    settings.contacts_per_finger = builtin_options.contacts_per_finger;
    settings.contact_depth = builtin_options.contact_prediction;
    auto dart = std::make_shared<DartContactEvaluator>(urdf, mesh, spec, settings);
    graspmc::GwsParams params = builtin_options.gws;
    for (int i = 0; i < 3; i++) params.torque_reference[i] = info.center_of_mass[i];
    params.torque_scale = info.torque_scale;
    const graspmc::Evaluator on_dart = graspmc::Evaluator::from_contacts(
        [dart](const graspmc::Pose &grasp) { return dart->contacts(grasp); }, params);

    std::printf("graspmc %s, DART %s\n", graspmc::version().c_str(), DART_VERSION);
    std::printf("object: %zu triangles, watertight %s, centre of mass z %.4f m, torque scale %.4f m\n",
                info.triangle_count, info.watertight ? "yes" : "no", info.center_of_mass[2], info.torque_scale);

    // Demonstrations, made with the built-in evaluator (as the paper's simulated demonstrator).
    graspmc::DemonstrationOptions demo_options = graspmc::demonstration_options_default();
    demo_options.seed = 1;
    const std::vector<graspmc::Demonstration> demonstrations = graspmc::demonstrate(builtin, object, demo_options);
    std::printf("%zu demonstrations (built-in evaluator)\n", demonstrations.size());
    if (demonstrations.empty()) throw std::runtime_error("no demonstration found");

    // Side by side: the demonstrations, then seeded poses around them.
    std::printf("%-8s %-18s %9s   %-18s %-13s %9s %s\n", "pose", "built-in", "epsilon", "DART", "(DART saw)",
                "epsilon", "contacts");
    std::mt19937_64 rng(20261213);
    const std::size_t pose_count = 300, shown = 12;
    std::size_t both_valid = 0, both_invalid = 0, only_builtin = 0, only_dart = 0;
    std::size_t builtin_collisions = 0, dart_collisions = 0, both_collisions = 0;
    std::vector<double> relative_gaps;
    for (std::size_t k = 0; k < demonstrations.size() + pose_count; k++) {
      const bool is_demo = k < demonstrations.size();
      const graspmc::Pose &centre = demonstrations[k % demonstrations.size()].pose;
      const graspmc::Pose pose = is_demo ? centre : perturbed(centre, rng, 0.01, 0.25);
      const graspmc::GraspResult a = builtin.evaluate_result(pose);
      const graspmc::Evaluation b = on_dart.evaluate(pose);
      const bool valid_a = a.status == GMC_GRASP_VALID, valid_b = b.result.status == GMC_GRASP_VALID;
      if (k < demonstrations.size() + shown) {
        char name[16];
        std::snprintf(name, sizeof name, is_demo ? "demo %zu" : "pose %zu", is_demo ? k : k - demonstrations.size());
        std::printf("%-8s %-18s %9.5f   %-18s %-13s %9.5f %zu\n", name, verdict(a.status), a.quality,
                    verdict(b.result.status), dart_verdict_name(dart->last_verdict()), b.result.quality,
                    b.contacts.size());
      }
      if (is_demo) continue;
      const bool collision_a = a.status == GMC_GRASP_COLLISION;
      const bool collision_b = dart->last_verdict() == DartVerdict::collision;
      builtin_collisions += collision_a;
      dart_collisions += collision_b;
      both_collisions += collision_a && collision_b;
      if (valid_a && valid_b) {
        both_valid++;
        relative_gaps.push_back(std::fabs(a.quality - b.result.quality) / a.quality);
      } else if (!valid_a && !valid_b) {
        both_invalid++;
      } else if (valid_a) {
        only_builtin++;
      } else {
        only_dart++;
      }
    }
    const std::size_t agree = both_valid + both_invalid;
    std::sort(relative_gaps.begin(), relative_gaps.end());
    const double median_gap = relative_gaps.empty() ? NAN : relative_gaps[relative_gaps.size() / 2];
    std::printf("agreement over %zu seeded poses: %zu (%.1f%%): both valid %zu, both invalid %zu, "
                "only built-in valid %zu, only DART valid %zu\n",
                pose_count, agree, 100.0 * agree / pose_count, both_valid, both_invalid, only_builtin, only_dart);
    std::printf("open gripper in collision: built-in %zu, DART %zu, both %zu\n", builtin_collisions, dart_collisions,
                both_collisions);
    std::printf("where both are valid, median |epsilon gap| / built-in epsilon: %.3f\n", median_gap);

    // The learner on the DART evaluator, from the built-in evaluator's demonstrations.
    std::vector<graspmc::Pose> demo_poses;
    for (const graspmc::Demonstration &d : demonstrations) demo_poses.push_back(d.pose);
    graspmc::LearnerOptions options = graspmc::learner_options_default();
    options.bias = GMC_BIAS_WEAK;
    graspmc::Learner learner = graspmc::Learner::create(on_dart, demo_poses, options);
    learner.run(iterations);
    const graspmc::LearnerStatistics stats = learner.stats();
    const std::vector<graspmc::LearnedGrasp> grasps = learner.grasps();
    std::size_t builtin_valid = 0;
    for (const graspmc::LearnedGrasp &g : grasps) {
      if (builtin.evaluate_result(g.pose).status == GMC_GRASP_VALID) builtin_valid++;
    }
    std::printf("learner on DART: %llu of %zu demonstrations valid for DART; %zu distinct grasps in %zu iterations;"
                " local moves %llu/%llu accepted, darts %llu/%llu\n",
                static_cast<unsigned long long>(stats.valid_demonstrations), demonstrations.size(), grasps.size(),
                iterations, static_cast<unsigned long long>(stats.local_accepted),
                static_cast<unsigned long long>(stats.local_proposals),
                static_cast<unsigned long long>(stats.darts_accepted),
                static_cast<unsigned long long>(stats.darts_attempted));
    std::printf("learned grasps the built-in evaluator also calls valid: %zu of %zu (%.1f%%)\n", builtin_valid,
                grasps.size(), grasps.empty() ? 0.0 : 100.0 * builtin_valid / grasps.size());
    std::printf("learner %.2f s (%.2f s in the DART evaluator), sketch %llu points in %.2f s; total %.1f s\n",
                stats.elapsed_seconds, stats.evaluating_seconds, static_cast<unsigned long long>(stats.sketch_points),
                stats.sketch_seconds,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());

    // The checks CI relies on (the run is deterministic: seeded poses, seeded learner).
    bool ok = true;
    auto check = [&ok](bool condition, const char *what) {
      if (!condition) {
        std::fprintf(stderr, "dart_evaluator: check failed: %s\n", what);
        ok = false;
      }
    };
    check(both_valid > 0 && both_invalid > 0, "the seeded poses include grasps both evaluators call valid and invalid");
    check(agree * 10 >= pose_count * 9, "the evaluators agree on at least 90% of the seeded poses");
    check(!grasps.empty(), "the learner on DART learned grasps");
    check(builtin_valid * 10 >= grasps.size() * 8, "the built-in evaluator calls at least 80% of them valid");
    return ok ? 0 : 1;
  } catch (const graspmc::Error &error) {
    std::fprintf(stderr, "dart_evaluator: %s: %s\n", graspmc::status_str(error.status()), error.what());
  } catch (const std::exception &error) {
    // An exception of DartContactEvaluator::contacts() arrives here too, rethrown by graspmc.hpp.
    std::fprintf(stderr, "dart_evaluator: %s\n", error.what());
  }
  return 1;
}

// A graspmc contact evaluator on Bullet: a box-finger parallel gripper closed onto a triangle
// mesh, its contacts handed to graspmc, which computes the Grasp Wrench Space quality.
//
// Header-only, C++17. Needs graspmc (graspmc.h) and Bullet's collision library (pkg-config
// `bullet-float64`, or `bullet` for single precision). The object's triangles and the gripper's
// boxes and joint frames come from graspmc's handles (gmc_object_mesh,
// gmc_gripper_link_collisions, gmc_gripper_joint_frame): no file is read twice.
//
// Conventions are graspmc's (docs/design.md in the graspmc sources): metres; a grasp is the pose of
// the gripper frame in the object frame; the object sits at the identity of the Bullet world; a
// contact is a point on the object and the unit normal there pointing INTO the object (the
// direction the finger pushes), both in the object frame.
//
// What one evaluation does, as graspmc's built-in evaluator does with parry:
//   1. The open gripper (every finger at its open value) at the grasp: any box that intersects
//      the object, lies inside it (ray parity from its centre) or encloses it → Collision.
//   2. Each finger on its own closes along its joint axis, from its open to its closed value:
//      `btCollisionWorld::convexSweepTest` of each of its boxes gives the time of impact.
//      Bullet's sweep (conservative advancement) stops up to 1 mm short of the surface, so the
//      impact is refined by conservative advancement on Bullet's closest-point queries to
//      `impact_tolerance`. A finger that closes fully without touching → NoContact.
//   3. At its impact, the contact points of each finger: for each triangle Bullet finds within
//      `contact_prediction` (contactTest; GJK closest point and normal), that point; for each
//      triangle near the box (the mesh's bounding volume hierarchy: contactTest misses some
//      within the prediction), the corners of the triangle clipped to the finger face pushing
//      along Bullet's normal (or the triangle's own, where Bullet reported none), when within
//      the prediction; reduced to at most `contacts_per_finger` extreme points of the patch, by
//      the rule graspmc's built-in evaluator uses. A finger without contact points → NoContact.
//      (Bullet's own clipping, Options::clip_faces, is 40 times slower and in 3.24 drops
//      corners that are within the prediction.)
//
// The gripper: every link's collision geometry must be boxes (GMC_SHAPE_BOX); each finger is one
// prismatic joint (the links it moves translate; mimic joints that follow it move along), with
// its open and closed values given in a GripperSpec, the same spec handed to graspmc. Joints
// in no finger follow their mimic leader or stay at 0 clamped into their limits, as in graspmc.
#pragma once

#include <btBulletCollisionCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "graspmc.h"

namespace gmc_bullet {

// ---------------------------------------------------------------------------------------------
// Meshes

// A triangle mesh: `vertices` holds x y z per vertex, `indices` three vertex indices per
// triangle (counter-clockwise seen from outside).
struct Mesh {
  std::vector<double> vertices;
  std::vector<uint32_t> indices;
  size_t vertex_count() const { return vertices.size() / 3; }
  size_t triangle_count() const { return indices.size() / 3; }
};

// ---------------------------------------------------------------------------------------------
// Poses and small helpers

/// The name of a GMC_GRASP_* verdict, for printing.
inline const char *status_name(uint32_t status) {
  switch (status) {
    case GMC_GRASP_VALID: return "valid";
    case GMC_GRASP_COLLISION: return "collision";
    case GMC_GRASP_NO_CONTACT: return "no contact";
    case GMC_GRASP_NO_FORCE_CLOSURE: return "no force closure";
    default: return "unknown";
  }
}

inline btTransform to_bullet(const gmc_pose &pose) {
  const double *q = pose.orientation;  // w x y z
  return btTransform(btQuaternion(q[1], q[2], q[3], q[0]),
                     btVector3(pose.position[0], pose.position[1], pose.position[2]));
}

inline gmc_contact make_contact(const btVector3 &point, const btVector3 &normal) {
  return gmc_contact{{point.x(), point.y(), point.z()}, {normal.x(), normal.y(), normal.z()}};
}

inline btVector3 point_of(const gmc_contact &c) { return btVector3(c.point[0], c.point[1], c.point[2]); }
inline btVector3 normal_of(const gmc_contact &c) { return btVector3(c.normal[0], c.normal[1], c.normal[2]); }

// The last-error message of graspmc's C API, for exceptions.
inline std::string graspmc_error(const char *what, gmc_status status) {
  std::string message(gmc_last_error_length() + 1, '\0');
  size_t length = 0;
  if (gmc_last_error_message(&message[0], message.size(), &length) != GMC_STATUS_OK) length = 0;
  message.resize(length);
  return std::string(what) + ": " + gmc_status_str(status) + ": " + message;
}

inline void check(const char *what, gmc_status status) {
  if (status != GMC_STATUS_OK) throw std::runtime_error(graspmc_error(what, status));
}

/// The grasp whose gripper frame sits at `position` with its approach axis (+z) along
/// `approach` and its closing axis (+y) along `closing` (both unit, orthogonal; object frame).
inline gmc_pose grasp_at(const btVector3 &position, const btVector3 &approach, const btVector3 &closing) {
  const btVector3 x = closing.cross(approach);
  const double matrix[16] = {x.x(), closing.x(), approach.x(), position.x(),  //
                             x.y(), closing.y(), approach.y(), position.y(),  //
                             x.z(), closing.z(), approach.z(), position.z(),  //
                             0,     0,           0,            1};
  gmc_pose pose;
  check("gmc_pose_from_matrix", gmc_pose_from_matrix(matrix, &pose));
  return pose;
}

// The surface graspmc has for `object` (welded vertices, object frame, metres).
inline Mesh object_mesh(const gmc_object *object) {
  size_t vertex_count = 0, triangle_count = 0;
  const gmc_status sized = gmc_object_mesh(object, nullptr, 0, nullptr, 0, &vertex_count, &triangle_count);
  if (sized != GMC_STATUS_BUFFER_TOO_SMALL) check("gmc_object_mesh", sized);
  Mesh mesh;
  mesh.vertices.resize(3 * vertex_count);
  mesh.indices.resize(3 * triangle_count);
  check("gmc_object_mesh", gmc_object_mesh(object, mesh.vertices.data(), vertex_count, mesh.indices.data(),
                                           triangle_count, &vertex_count, &triangle_count));
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Grippers

// One finger: a prismatic joint and its values with the gripper open and fully closed.
struct FingerSpec {
  std::string joint;
  double open;
  double closed;
};

// The grasp spec, the same one graspmc is given (see `load_graspmc_gripper`).
struct GripperSpec {
  std::string frame_link;               // the link whose frame a grasp pose places
  std::array<double, 3> approach{{0, 0, 1}};  // approach axis in that frame
  std::vector<FingerSpec> fingers;
};

// Loads the gripper into graspmc with `spec` as its inline grasp spec (each finger one joint).
inline const gmc_gripper *load_graspmc_gripper(const std::string &urdf_path, const GripperSpec &spec) {
  gmc_gripper_options options;
  check("gmc_gripper_options_default", gmc_gripper_options_default(&options));
  std::vector<gmc_closing_joint> joints;
  for (size_t f = 0; f < spec.fingers.size(); ++f) {
    joints.push_back({spec.fingers[f].joint.c_str(), static_cast<uint32_t>(f), spec.fingers[f].open,
                      spec.fingers[f].closed});
  }
  options.frame_link = spec.frame_link.c_str();
  std::copy(spec.approach.begin(), spec.approach.end(), options.approach_axis);
  options.closing_joints = joints.data();
  options.closing_joint_count = joints.size();
  const gmc_gripper *gripper = nullptr;
  check("gmc_gripper_load_urdf", gmc_gripper_load_urdf(urdf_path.c_str(), &options, &gripper));
  return gripper;
}

// The gripper and object as graspmc loads them, owned, with the object's properties (its centre
// of mass and ρ are the torque reference and scale of the quality).
struct Scene {
  std::unique_ptr<const gmc_gripper, void (*)(const gmc_gripper *)> gripper;
  std::unique_ptr<const gmc_object, void (*)(const gmc_object *)> object;
  gmc_object_info info;
};

// Loads the gripper `urdf_path` with `spec` and the object mesh `mesh_path`.
inline Scene load_scene(const std::string &urdf_path, const GripperSpec &spec, const std::string &mesh_path) {
  Scene scene{{load_graspmc_gripper(urdf_path, spec), gmc_gripper_free}, {nullptr, gmc_object_free}, {}};
  const gmc_object *object = nullptr;
  check("gmc_object_load_mesh", gmc_object_load_mesh(mesh_path.c_str(), nullptr, &object));
  scene.object.reset(object);
  check("gmc_object_properties", gmc_object_properties(object, &scene.info));
  return scene;
}

// A collision box of a link: its pose in the link frame and its half extents.
struct LinkBox {
  size_t link;
  btTransform link_from_box;
  btVector3 half_extents;
};

// The kinematics and box geometry of a gripper as graspmc loaded it (its links, joints with
// their frames and axes, and each link's collision boxes), with the grasp spec it was given.
class BoxGripper {
 public:
  BoxGripper(const gmc_gripper *gripper, const GripperSpec &spec) : spec_(spec) {
    size_t link_count = 0, joint_count = 0, finger_count = 0;
    check("gmc_gripper_counts", gmc_gripper_counts(gripper, &link_count, &joint_count, &finger_count));
    if (finger_count != spec.fingers.size()) throw std::runtime_error("the gripper was loaded with another spec");
    for (size_t link = 0; link < link_count; ++link) {
      links_.push_back(name_of(gripper, link, gmc_gripper_link_name, "gmc_gripper_link_name"));
      size_t count = 0;
      const gmc_status sized = gmc_gripper_link_collisions(gripper, link, nullptr, 0, &count);
      if (sized != GMC_STATUS_BUFFER_TOO_SMALL) check("gmc_gripper_link_collisions", sized);
      std::vector<gmc_collision_shape> shapes(count);
      check("gmc_gripper_link_collisions", gmc_gripper_link_collisions(gripper, link, shapes.data(), count, &count));
      for (const gmc_collision_shape &shape : shapes) {
        if (shape.kind != GMC_SHAPE_BOX) {
          throw std::runtime_error("link `" + links_.back() +
                                   "` has a collision that is not a box; this example handles box grippers");
        }
        boxes_.push_back({link, to_bullet(shape.origin),
                          btVector3(shape.dimensions[0], shape.dimensions[1], shape.dimensions[2]) * 0.5});
      }
    }
    // graspmc numbers joints parents first, so forward kinematics is one pass over them.
    for (size_t j = 0; j < joint_count; ++j) {
      Joint joint;
      joint.name = name_of(gripper, j, gmc_gripper_joint_name, "gmc_gripper_joint_name");
      check("gmc_gripper_joint", gmc_gripper_joint(gripper, j, &joint.info));
      gmc_joint_frame frame;
      check("gmc_gripper_joint_frame", gmc_gripper_joint_frame(gripper, j, &frame));
      joint.origin = to_bullet(frame.origin);
      joint.axis = btVector3(frame.axis[0], frame.axis[1], frame.axis[2]);
      joints_.push_back(joint);
    }
    frame_link_ = link_index(spec.frame_link);
    for (const FingerSpec &finger : spec.fingers) {
      const size_t j = joint_index(finger.joint);
      if (joints_[j].info.kind != GMC_JOINT_PRISMATIC) {
        throw std::runtime_error("finger joint `" + finger.joint + "` is not prismatic");
      }
      finger_joints_.push_back(j);
    }
  }

  size_t finger_count() const { return spec_.fingers.size(); }
  const std::vector<LinkBox> &boxes() const { return boxes_; }
  const std::string &link_name(size_t link) const { return links_[link]; }

  // The pose of every link in the gripper frame, each finger f at `closure[f]` (0 = open,
  // 1 = closed, linear in its joint value).
  std::vector<btTransform> link_poses(const std::vector<double> &closure) const {
    const std::vector<double> values = joint_values(closure);
    std::vector<btTransform> in_root(links_.size(), btTransform::getIdentity());
    for (size_t j = 0; j < joints_.size(); ++j) {
      const Joint &joint = joints_[j];
      btTransform motion = btTransform::getIdentity();
      if (joint.info.kind == GMC_JOINT_PRISMATIC) {
        motion.setOrigin(joint.axis * values[j]);
      } else if (joint.info.kind == GMC_JOINT_REVOLUTE || joint.info.kind == GMC_JOINT_CONTINUOUS) {
        motion.setRotation(btQuaternion(joint.axis, values[j]));
      }
      in_root[joint.info.child_link] = in_root[joint.info.parent_link] * joint.origin * motion;
    }
    const btTransform root_to_frame = in_root[frame_link_].inverse();
    for (btTransform &pose : in_root) pose = root_to_frame * pose;
    return in_root;
  }

 private:
  struct Joint {
    std::string name;
    gmc_joint_info info;
    btTransform origin;  // the joint frame in its parent link's frame
    btVector3 axis;      // unit, in the joint frame
  };

  template <class Getter>
  static std::string name_of(const gmc_gripper *gripper, size_t index, Getter getter, const char *what) {
    char name[256];
    size_t length = 0;
    check(what, getter(gripper, index, name, sizeof name, &length));
    return name;
  }

  size_t link_index(const std::string &name) const {
    const auto found = std::find(links_.begin(), links_.end(), name);
    if (found == links_.end()) throw std::runtime_error("the gripper has no link `" + name + "`");
    return static_cast<size_t>(found - links_.begin());
  }

  size_t joint_index(const std::string &name) const {
    for (size_t j = 0; j < joints_.size(); ++j) {
      if (joints_[j].name == name) return j;
    }
    throw std::runtime_error("the gripper has no joint `" + name + "`");
  }

  // Finger joints interpolated; mimic joints in no finger follow their leader; any other joint
  // at 0 clamped into its limits (graspmc's rule; continuous and fixed joints have infinite
  // limits).
  std::vector<double> joint_values(const std::vector<double> &closure) const {
    std::vector<double> values(joints_.size(), 0.0);
    std::vector<bool> driven(joints_.size(), false);
    for (size_t f = 0; f < finger_joints_.size(); ++f) {
      const FingerSpec &finger = spec_.fingers[f];
      values[finger_joints_[f]] = finger.open + closure.at(f) * (finger.closed - finger.open);
      driven[finger_joints_[f]] = true;
    }
    for (size_t j = 0; j < joints_.size(); ++j) {
      if (!driven[j]) values[j] = std::min(std::max(0.0, joints_[j].info.lower), joints_[j].info.upper);
    }
    // Mimic chains resolve in at most one pass per joint.
    for (size_t pass = 0; pass < joints_.size(); ++pass) {
      for (size_t j = 0; j < joints_.size(); ++j) {
        const gmc_joint_info &info = joints_[j].info;
        if (driven[j] || info.mimic_leader < 0) continue;
        values[j] = info.mimic_multiplier * values[static_cast<size_t>(info.mimic_leader)] + info.mimic_offset;
      }
    }
    return values;
  }

  GripperSpec spec_;
  std::vector<std::string> links_;
  std::vector<Joint> joints_;
  std::vector<LinkBox> boxes_;
  std::vector<size_t> finger_joints_;
  size_t frame_link_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Contact reduction (graspmc's rule, src/evaluate/contacts.rs)

// At most `count` contacts at distinct points that span the patch: the points farthest along
// `count` directions spread evenly in the patch's tangent plane, half a step off its principal
// axis (so a rectangular patch gives its corners).
inline std::vector<gmc_contact> representative_contacts(const std::vector<gmc_contact> &patch, size_t count) {
  std::vector<gmc_contact> distinct;
  std::set<std::array<long long, 3>> seen;
  for (const gmc_contact &c : patch) {
    const std::array<long long, 3> cell{std::llround(c.point[0] / 1e-7), std::llround(c.point[1] / 1e-7),
                                        std::llround(c.point[2] / 1e-7)};
    if (seen.insert(cell).second) distinct.push_back(c);
  }
  if (distinct.size() <= count) return distinct;
  btVector3 normal(0, 0, 0);
  for (const gmc_contact &c : distinct) normal += normal_of(c);
  normal = normal.length() > 1e-12 ? normal.normalized() : normal_of(distinct[0]);
  const btVector3 helper = std::abs(normal.x()) < 0.9 ? btVector3(1, 0, 0) : btVector3(0, 1, 0);
  const btVector3 t1 = normal.cross(helper).normalized();
  const btVector3 t2 = normal.cross(t1);
  std::vector<std::array<double, 2>> planar;
  double cu = 0, cv = 0;
  for (const gmc_contact &c : distinct) {
    planar.push_back({point_of(c).dot(t1), point_of(c).dot(t2)});
    cu += planar.back()[0];
    cv += planar.back()[1];
  }
  cu /= static_cast<double>(planar.size());
  cv /= static_cast<double>(planar.size());
  double a = 0, b = 0, d = 0;  // covariance [a b; b d]
  for (const auto &q : planar) {
    a += (q[0] - cu) * (q[0] - cu);
    b += (q[0] - cu) * (q[1] - cv);
    d += (q[1] - cv) * (q[1] - cv);
  }
  // The eigenvector of the largest eigenvalue of a symmetric 2x2 matrix.
  const double largest = 0.5 * (a + d) + std::sqrt(0.25 * (a - d) * (a - d) + b * b);
  double pu = b, pv = largest - a;
  if (std::abs(pu) + std::abs(pv) < 1e-300 || std::hypot(pu, pv) < 1e-12 * (std::abs(a) + std::abs(d) + 1e-300)) {
    pu = largest - d;
    pv = b;
  }
  if (std::hypot(pu, pv) == 0.0) {
    pu = 1;
    pv = 0;
  }
  const double norm = std::hypot(pu, pv);
  pu /= norm;
  pv /= norm;
  std::vector<size_t> chosen;
  for (size_t k = 0; k < count; ++k) {
    const double angle = 2.0 * M_PI * (static_cast<double>(k) + 0.5) / static_cast<double>(count);
    const double du = std::cos(angle) * pu - std::sin(angle) * pv;
    const double dv = std::sin(angle) * pu + std::cos(angle) * pv;
    size_t farthest = 0;
    for (size_t i = 1; i < planar.size(); ++i) {
      if (planar[i][0] * du + planar[i][1] * dv >= planar[farthest][0] * du + planar[farthest][1] * dv) farthest = i;
    }
    if (std::find(chosen.begin(), chosen.end(), farthest) == chosen.end()) chosen.push_back(farthest);
  }
  std::vector<gmc_contact> out;
  for (size_t index : chosen) out.push_back(distinct[index]);
  return out;
}

// ---------------------------------------------------------------------------------------------
// The evaluator

struct Options {
  double contact_prediction = 5e-4;  // points within this distance count (graspmc's default)
  size_t contacts_per_finger = 4;    // graspmc's default
  double impact_tolerance = 1e-7;    // refined time of impact: finger this close to the object
  double box_margin = 1e-5;          // Bullet collision margin of the boxes (rounds their edges)
  // Contact manifolds by separating axes and face clipping (several points per triangle, as
  // parry's) instead of GJK's closest point per triangle; about 40 times slower.
  bool clip_faces = false;
};

enum class Outcome {
  Contacts,   // every finger touches: `contacts` go to graspmc
  Collision,  // the open gripper intersects, encloses or is inside the object
  NoContact,  // some finger closed fully without touching
};

struct Evaluation {
  Outcome outcome = Outcome::NoContact;
  std::vector<gmc_contact> contacts;          // all fingers, finger by finger
  std::vector<size_t> finger_contact_counts;  // how many of `contacts` each finger has
  std::vector<gmc_contact> patch;             // every contact point found, before the reduction
  std::vector<double> closure;                // per finger: 0 open ... 1 closed
};

class ContactEvaluator {
 public:
  ContactEvaluator(const Mesh &object, BoxGripper gripper, Options options = Options())
      : gripper_(std::move(gripper)), options_(options), vertices_(object.vertices) {
    if (object.triangle_count() == 0) throw std::runtime_error("the object mesh has no triangles");
    indices_.assign(object.indices.begin(), object.indices.end());
    btIndexedMesh part;
    part.m_numTriangles = static_cast<int>(object.triangle_count());
    part.m_triangleIndexBase = reinterpret_cast<const unsigned char *>(indices_.data());
    part.m_triangleIndexStride = 3 * sizeof(int);
    part.m_numVertices = static_cast<int>(object.vertex_count());
    part.m_vertexBase = reinterpret_cast<const unsigned char *>(vertices_.data());
    part.m_vertexStride = 3 * sizeof(double);
    part.m_indexType = PHY_INTEGER;
    part.m_vertexType = PHY_DOUBLE;
    triangles_.addIndexedMesh(part, PHY_INTEGER);
    object_shape_ = std::make_unique<btBvhTriangleMeshShape>(&triangles_, true);
    object_.setCollisionShape(object_shape_.get());
    object_.setWorldTransform(btTransform::getIdentity());
    world_.addCollisionObject(&object_);
    // Box-triangle pairs by separating axes and face clipping: a contact manifold of several
    // points per triangle (the patch), not GJK's single closest point.
    world_.getDispatchInfo().m_enableSatConvex = options_.clip_faces;
    world_.updateAabbs();
    btVector3 low, high;
    object_shape_->getAabb(btTransform::getIdentity(), low, high);
    object_diameter_ = (high - low).length();
    for (const LinkBox &box : gripper_.boxes()) {
      auto shape = std::make_unique<btBoxShape>(box.half_extents);
      shape->setMargin(options_.box_margin);
      shape->initializePolyhedralFeatures();  // contact manifolds by face clipping
      box_shapes_.push_back(std::move(shape));
      box_objects_.emplace_back(std::make_unique<btCollisionObject>());
      box_objects_.back()->setCollisionShape(box_shapes_.back().get());
    }
  }

  ContactEvaluator(const ContactEvaluator &) = delete;
  ContactEvaluator &operator=(const ContactEvaluator &) = delete;

  const BoxGripper &gripper() const { return gripper_; }

  // The result of the latest `evaluate` (also through the callback): the outcome graspmc
  // cannot see (a collision and a missing contact both reach it as "no contacts") and the
  // closures.
  const Evaluation &last_evaluation() const { return last_; }

  // The distance from `point` (object frame) to the nearest box of the gripper at `grasp` with
  // its fingers at `closure` (0 inside a box).
  double distance_to_gripper(const gmc_pose &grasp, const std::vector<double> &closure, const btVector3 &point) const {
    const std::vector<btTransform> links = gripper_.link_poses(closure);
    double nearest = INFINITY;
    for (const LinkBox &box : gripper_.boxes()) {
      const btVector3 local = (to_bullet(grasp) * links[box.link] * box.link_from_box).invXform(point);
      btVector3 outside(0, 0, 0);
      for (int axis = 0; axis < 3; ++axis) outside[axis] = std::max(std::abs(local[axis]) - box.half_extents[axis], 0.0);
      nearest = std::min(nearest, static_cast<double>(outside.length()));
    }
    return nearest;
  }

  // Closes the gripper at `grasp` (gripper frame in the object frame); see the file comment.
  Evaluation evaluate(const gmc_pose &grasp) {
    last_ = evaluate_pose(grasp);
    return last_;
  }

 private:
  Evaluation evaluate_pose(const gmc_pose &grasp) {
    const btTransform grasp_pose = to_bullet(grasp);
    const size_t fingers = gripper_.finger_count();
    Evaluation result;
    result.closure.assign(fingers, 0.0);
    const std::vector<btTransform> open = gripper_.link_poses(result.closure);
    for (size_t b = 0; b < box_shapes_.size(); ++b) {
      if (collides(b, grasp_pose * open[gripper_.boxes()[b].link] * gripper_.boxes()[b].link_from_box)) {
        result.outcome = Outcome::Collision;
        return result;
      }
    }
    for (size_t f = 0; f < fingers; ++f) {
      std::vector<double> closed(fingers, 0.0);
      closed[f] = 1.0;
      const std::vector<Motion> motions = finger_motions(grasp_pose, open, gripper_.link_poses(closed));
      const double impact = time_of_impact(motions);
      if (impact > 1.0) {
        result.closure[f] = 1.0;
        result.outcome = Outcome::NoContact;
        return result;
      }
      result.closure[f] = impact;
      std::vector<gmc_contact> patch;
      for (const Motion &motion : motions) {
        place(motion, impact);
        // Bullet's closest point and normal for each triangle it reports within the prediction.
        std::map<int, btVector3> reported;
        gather(motion.box, options_.contact_prediction,
               [&](double distance, const btVector3 &point, const btVector3 &inward, int triangle) {
                 if (distance > options_.contact_prediction) return;
                 patch.push_back(make_contact(point, inward));
                 reported.emplace(triangle, inward);
               });
        // contactTest leaves out some triangles within the prediction (in Bullet 3.24, faces
        // beside a convex edge the box rests on), so every triangle near the box is clipped;
        // one Bullet did not report pushes along its own inward face normal.
        for (const int triangle : triangles_near(motion.box, options_.contact_prediction)) {
          const auto found = reported.find(triangle);
          clipped_patch(motion.box, triangle, found != reported.end() ? found->second : inward_normal(triangle), patch);
        }
      }
      if (patch.empty()) {
        result.outcome = Outcome::NoContact;
        return result;
      }
      result.patch.insert(result.patch.end(), patch.begin(), patch.end());
      const std::vector<gmc_contact> reduced = representative_contacts(patch, options_.contacts_per_finger);
      result.contacts.insert(result.contacts.end(), reduced.begin(), reduced.end());
      result.finger_contact_counts.push_back(reduced.size());
    }
    result.outcome = result.contacts.size() >= 2 ? Outcome::Contacts : Outcome::NoContact;
    return result;
  }


 public:
  // A gmc_contact_callback over `evaluator`, which must outlive the gmc_evaluator made from it
  // (destroy is NULL: the caller keeps ownership).
  static gmc_contact_callback callback(ContactEvaluator &evaluator) {
    gmc_contact_callback callback;
    callback.struct_size = sizeof callback;
    callback.user_data = &evaluator;
    callback.evaluate = &ContactEvaluator::evaluate_callback;
    callback.destroy = nullptr;
    return callback;
  }

  // As `callback`, but graspmc owns the evaluator and deletes it when the gmc_evaluator goes.
  static gmc_contact_callback owning_callback(std::unique_ptr<ContactEvaluator> evaluator) {
    gmc_contact_callback callback = ContactEvaluator::callback(*evaluator.release());
    callback.destroy = [](void *user_data) { delete static_cast<ContactEvaluator *>(user_data); };
    return callback;
  }

  // The C callback: no exception may cross into graspmc, so every failure becomes a code
  // (2 = a C++ exception, message on stderr; 3 = out of memory).
  static int32_t evaluate_callback(void *user_data, const gmc_contact_query *query, gmc_contact_result *out) {
    try {
      Evaluation evaluation = static_cast<ContactEvaluator *>(user_data)->evaluate(query->grasp);
      if (evaluation.outcome != Outcome::Contacts) evaluation.contacts.clear();  // graspmc: no grasp
      out->count = evaluation.contacts.size();
      if (evaluation.contacts.size() > out->capacity) return GMC_CALLBACK_BUFFER_TOO_SMALL;
      std::copy(evaluation.contacts.begin(), evaluation.contacts.end(), out->contacts);
      return 0;
    } catch (const std::bad_alloc &) {
      return 3;
    } catch (const std::exception &error) {
      std::fprintf(stderr, "bullet contact evaluator: %s\n", error.what());
      return 2;
    } catch (...) {
      return 2;
    }
  }

 private:
  // A box of a closing finger: where it is with the finger open, and its translation to the
  // finger closed (object frame).
  struct Motion {
    size_t box;
    btTransform open;
    btVector3 travel;
  };

  std::vector<Motion> finger_motions(const btTransform &grasp, const std::vector<btTransform> &open,
                                     const std::vector<btTransform> &closed) const {
    std::vector<Motion> motions;
    for (size_t b = 0; b < box_shapes_.size(); ++b) {
      const LinkBox &box = gripper_.boxes()[b];
      const btTransform from = grasp * open[box.link] * box.link_from_box;
      const btTransform to = grasp * closed[box.link] * box.link_from_box;
      const btVector3 travel = to.getOrigin() - from.getOrigin();
      if (travel.length() < 1e-12) continue;  // this box does not move with the finger
      if (from.getRotation().angleShortestPath(to.getRotation()) > 1e-9) {
        throw std::runtime_error("link `" + gripper_.link_name(box.link) +
                                 "` turns when its finger closes: only prismatic fingers are supported");
      }
      motions.push_back({b, from, travel});
    }
    if (motions.empty()) throw std::runtime_error("a finger moves no collision box");
    return motions;
  }

  void place(const Motion &motion, double t) {
    btTransform pose = motion.open;
    pose.setOrigin(motion.open.getOrigin() + motion.travel * t);
    box_objects_[motion.box]->setWorldTransform(pose);
  }

  // Calls `visit(distance, point on the object, inward normal, triangle)` for each contact point
  // Bullet finds between box `b` (at its current pose) and the object, down to `threshold` apart.
  template <class Visit>
  void gather(size_t b, double threshold, Visit visit) {
    struct Collector : btCollisionWorld::ContactResultCallback {
      const btCollisionObject *object;
      Visit *visit;
      btScalar addSingleResult(btManifoldPoint &point, const btCollisionObjectWrapper *first, int, int index0,
                               const btCollisionObjectWrapper *, int, int index1) override {
        // normalWorldOnB points from B to A; the inward normal points from the box into the object.
        if (first->getCollisionObject() == object) {
          (*visit)(point.getDistance(), point.getPositionWorldOnA(), point.m_normalWorldOnB, index0);
        } else {
          (*visit)(point.getDistance(), point.getPositionWorldOnB(), -point.m_normalWorldOnB, index1);
        }
        return 0;
      }
    } collector;
    collector.object = &object_;
    collector.visit = &visit;
    collector.m_closestDistanceThreshold = threshold;
    world_.contactTest(box_objects_[b].get(), collector);
  }

  // The object's triangles whose bounding boxes meet that of box `b` (at its current pose)
  // grown by `margin`, from the mesh's bounding volume hierarchy.
  std::vector<int> triangles_near(size_t b, double margin) const {
    struct Collector : btTriangleCallback {
      std::vector<int> found;
      void processTriangle(btVector3 *, int, int triangle) override { found.push_back(triangle); }
    } collector;
    btVector3 low, high;
    box_shapes_[b]->getAabb(box_objects_[b]->getWorldTransform(), low, high);
    const btVector3 grow(margin, margin, margin);
    object_shape_->processAllTriangles(&collector, low - grow, high + grow);
    return collector.found;
  }

  // Corner `corner` of triangle `triangle` of the object.
  btVector3 corner_of(int triangle, int corner) const {
    const size_t i = static_cast<size_t>(indices_[3 * static_cast<size_t>(triangle) + corner]);
    return btVector3(vertices_[3 * i], vertices_[3 * i + 1], vertices_[3 * i + 2]);
  }

  // The unit normal of triangle `triangle` pointing into the object (its corners run
  // counter-clockwise seen from outside).
  btVector3 inward_normal(int triangle) const {
    const btVector3 a = corner_of(triangle, 0);
    return -(corner_of(triangle, 1) - a).cross(corner_of(triangle, 2) - a).normalized();
  }

  // The distance from `point` (object frame) to box `b` at its current pose.
  double box_distance(size_t b, const btVector3 &point) const {
    const btVector3 local = box_objects_[b]->getWorldTransform().invXform(point);
    const btVector3 &half = gripper_.boxes()[b].half_extents;
    btVector3 outside(0, 0, 0);
    for (int axis = 0; axis < 3; ++axis) outside[axis] = std::max(std::abs(local[axis]) - half[axis], btScalar(0));
    return outside.length();
  }

  // The contact patch of box `b` with triangle `triangle`, which Bullet found within the contact
  // prediction with `inward` as its normal: the triangle clipped to the box face that pushes
  // along `inward` (the face's rectangle swept along its normal), each corner of the clipped
  // polygon within the prediction a contact point. This is what a contact manifold of a box
  // face on a triangle holds (parry's, and Bullet's own with m_enableSatConvex, which in Bullet
  // 3.24 drops corners that are within the prediction).
  void clipped_patch(size_t b, int triangle, const btVector3 &inward, std::vector<gmc_contact> &patch) const {
    const btTransform &pose = box_objects_[b]->getWorldTransform();
    const btVector3 &half = gripper_.boxes()[b].half_extents;
    const btVector3 local_inward = pose.getBasis().transpose() * inward;
    const int normal_axis = local_inward.closestAxis();
    const int u = (normal_axis + 1) % 3, v = (normal_axis + 2) % 3;
    std::vector<btVector3> polygon;
    for (int corner = 0; corner < 3; ++corner) polygon.push_back(pose.invXform(corner_of(triangle, corner)));
    // Sutherland–Hodgman against |x_u| <= half_u and |x_v| <= half_v.
    for (const auto &[axis, sign] : {std::make_pair(u, 1.0), std::make_pair(u, -1.0), std::make_pair(v, 1.0),
                                     std::make_pair(v, -1.0)}) {
      std::vector<btVector3> clipped;
      for (size_t k = 0; k < polygon.size(); ++k) {
        const btVector3 &a = polygon[k], &c = polygon[(k + 1) % polygon.size()];
        const double da = half[axis] - sign * a[axis], dc = half[axis] - sign * c[axis];  // >= 0 inside
        if (da >= 0) clipped.push_back(a);
        if ((da >= 0) != (dc >= 0)) clipped.push_back(a + (c - a) * (da / (da - dc)));
      }
      polygon.swap(clipped);
      if (polygon.empty()) return;
    }
    for (const btVector3 &local : polygon) {
      const btVector3 point = pose(local);
      if (box_distance(b, point) <= options_.contact_prediction) patch.push_back(make_contact(point, inward));
    }
  }

  // Whether box `b` at `pose` intersects the object, lies inside it or encloses it.
  bool collides(size_t b, const btTransform &pose) {
    box_objects_[b]->setWorldTransform(pose);
    bool hit = false;
    gather(b, 0.0, [&](double distance, const btVector3 &, const btVector3 &, int) { hit = hit || distance <= 0.0; });
    if (hit) return true;
    const btVector3 first_vertex(vertices_[0], vertices_[1], vertices_[2]);
    const btVector3 local = pose.inverse()(first_vertex);
    const btVector3 &half = gripper_.boxes()[b].half_extents;
    if (std::abs(local.x()) <= half.x() && std::abs(local.y()) <= half.y() && std::abs(local.z()) <= half.z()) {
      return true;  // no surface crossing, and a vertex inside: the whole object is inside
    }
    return inside_object(pose.getOrigin());
  }

  // Ray parity: an odd number of surface crossings along a ray from `point` (a closed mesh).
  bool inside_object(const btVector3 &point) {
    const btVector3 direction = btVector3(0.5773, 0.6203, 0.5311).normalized();
    btVector3 low, high;
    object_shape_->getAabb(btTransform::getIdentity(), low, high);
    for (int axis = 0; axis < 3; ++axis) {
      if (point[axis] < low[axis] || point[axis] > high[axis]) return false;
    }
    const btVector3 end = point + direction * (2.0 * object_diameter_);
    btCollisionWorld::AllHitsRayResultCallback hits(point, end);
    world_.rayTest(point, end, hits);
    return hits.m_hitFractions.size() % 2 == 1;
  }

  // The fraction of its travel at which a finger (its boxes `motions`) first touches the object,
  // within `impact_tolerance`; > 1 when it closes fully without touching.
  double time_of_impact(const std::vector<Motion> &motions) {
    // Bullet's sweep: conservative advancement that stops within 1 mm of the surface.
    double t = 2.0;
    for (const Motion &motion : motions) {
      btTransform to = motion.open;
      to.setOrigin(motion.open.getOrigin() + motion.travel);
      btCollisionWorld::ClosestConvexResultCallback sweep(motion.open.getOrigin(), to.getOrigin());
      world_.convexSweepTest(static_cast<const btConvexShape *>(box_shapes_[motion.box].get()), motion.open, to,
                             sweep, 0.0);
      if (sweep.hasHit()) t = std::min(t, static_cast<double>(sweep.m_closestHitFraction));
    }
    if (t > 1.0) return t;
    // Refinement: conservative advancement on closest-point queries. From each contact point
    // within `horizon`, the finger may advance by distance / (approach speed along its normal)
    // without crossing that triangle's separating plane; farther triangles allow horizon / speed.
    const double horizon = 2e-3;
    double free_t = 0.0;  // known free of the object
    for (int iteration = 0; iteration < 200; ++iteration) {
      double step = 1e300, closest = 1e300;
      for (const Motion &motion : motions) {
        place(motion, t);
        const double speed = motion.travel.length();
        step = std::min(step, horizon / speed);
        gather(motion.box, horizon, [&](double distance, const btVector3 &, const btVector3 &inward, int) {
          closest = std::min(closest, distance);
          const double approach = motion.travel.dot(inward);
          if (approach > 1e-12 * speed) step = std::min(step, std::max(distance, 0.0) / approach);
        });
      }
      if (closest < -options_.impact_tolerance) {
        t = 0.5 * (free_t + t);  // penetrating: back off towards the last free closure
        continue;
      }
      if (closest <= options_.impact_tolerance) return t;
      free_t = t;
      t += step;
      if (t > 1.0) {
        // Check the fully closed pose too: the finger may end exactly on the surface.
        t = 1.0;
        for (const Motion &motion : motions) {
          place(motion, t);
          gather(motion.box, options_.impact_tolerance,
                 [&](double distance, const btVector3 &, const btVector3 &, int) { closest = std::min(closest, distance); });
        }
        return closest <= options_.impact_tolerance ? 1.0 : 2.0;
      }
    }
    return t;
  }

  BoxGripper gripper_;
  Options options_;
  std::vector<double> vertices_;
  std::vector<int> indices_;
  btTriangleIndexVertexArray triangles_;
  std::unique_ptr<btBvhTriangleMeshShape> object_shape_;
  btCollisionObject object_;
  double object_diameter_ = 0.0;
  btDefaultCollisionConfiguration configuration_;
  btCollisionDispatcher dispatcher_{&configuration_};
  btDbvtBroadphase broadphase_;
  btCollisionWorld world_{&dispatcher_, &broadphase_, &configuration_};
  std::vector<std::unique_ptr<btBoxShape>> box_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> box_objects_;
  Evaluation last_;
};

}  // namespace gmc_bullet

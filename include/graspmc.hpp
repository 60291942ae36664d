/*
 * graspmc: learning robot grasps from demonstrations by MCMC sampling. C++17 API.
 *
 * A header-only layer over the C API of graspmc.h; link the same library
 * (GraspMC::graspmc or GraspMC::graspmc_static, or `pkg-config --libs graspmc`).
 *
 * Conventions
 * - A C function that fails throws graspmc::Error, which carries the gmc_status (status())
 *   and the library's message for this thread (what()). Nothing else is thrown by this layer
 *   except std::bad_alloc and exceptions of the caller's own callbacks (below).
 * - Every opaque C handle has a move-only RAII class (Gripper, Object, Evaluator, Sampler,
 *   Learner) that frees it in its destructor; get() gives the raw handle for the C API. A moved-from
 *   object holds no handle (get() == nullptr, operator bool false); using it throws Error
 *   with GMC_STATUS_NULL_POINTER.
 * - Plain data are the C structs themselves (graspmc::Pose is gmc_pose, ...); *_default()
 *   functions return the C defaults of the caller-filled structs, struct_size included.
 * - Callbacks are std::function. An exception thrown by one never enters the C library: it
 *   is caught in the callback's trampoline, the C call fails with GMC_STATUS_CALLBACK_FAILED,
 *   and the C++ call that ran the C call rethrows the caller's original exception (not an
 *   Error). The std::function is owned by the C object (freed by its `destroy`, exactly
 *   once); if the registration fails it is freed by this layer.
 * - Threads, re-entrancy and lifetimes are those of graspmc.h.
 */
#ifndef GRASPMC_HPP
#define GRASPMC_HPP

#if !defined(__cplusplus) || (defined(_MSVC_LANG) ? _MSVC_LANG : __cplusplus) < 201703L
#error "graspmc.hpp needs C++17 or later; C code includes graspmc.h"
#endif

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "graspmc.h"

/// The C++ API of graspmc.
namespace graspmc {

/// A rigid pose, `x ↦ R(orientation) x + position` (see gmc_pose).
using Pose = gmc_pose;
/// A contact on the object: point and unit inward normal, object frame (see gmc_contact).
using Contact = gmc_contact;
/// The friction model and torque normalisation of the Grasp Wrench Space (see gmc_gws_params).
using GwsParams = gmc_gws_params;
/// The Grasp Wrench Space quality of a contact set (see gmc_gws_result).
using GwsResult = gmc_gws_result;
/// How to read an object mesh (see gmc_object_options).
using ObjectOptions = gmc_object_options;
/// The properties of an object (see gmc_object_info).
using ObjectInfo = gmc_object_info;
/// A joint of a gripper (see gmc_joint_info).
using JointInfo = gmc_joint_info;
/// The grasp spec of a gripper (see gmc_grasp_spec_info).
using GraspSpecInfo = gmc_grasp_spec_info;
/// A joint a finger drives (see gmc_finger_joint).
using FingerJoint = gmc_finger_joint;
/// Settings of the built-in evaluator (see gmc_evaluator_options).
using EvaluatorOptions = gmc_evaluator_options;
/// The verdict of one grasp evaluation (see gmc_grasp_result).
using GraspResult = gmc_grasp_result;
/// The search of demonstrate() (see gmc_demonstration_options).
using DemonstrationOptions = gmc_demonstration_options;
/// A demonstrated grasp (see gmc_demonstration).
using Demonstration = gmc_demonstration;
/// Where a demonstration search is (see gmc_demonstration_progress).
using DemonstrationProgress = gmc_demonstration_progress;
/// What a demonstration search did (see gmc_demonstration_statistics).
using DemonstrationStatistics = gmc_demonstration_statistics;
/// How a sampler sets up its chain (see gmc_sampler_options).
using SamplerOptions = gmc_sampler_options;
/// What a sampler has done (see gmc_sampler_stats).
using SamplerStats = gmc_sampler_stats;
/// How a learner is set up (see gmc_learner_options).
using LearnerOptions = gmc_learner_options;
/// Where a learner's run is (see gmc_learner_progress).
using LearnerProgress = gmc_learner_progress;
/// What a learner did and found (see gmc_learner_statistics).
using LearnerStatistics = gmc_learner_statistics;
/// A learned grasp (see gmc_learned_grasp).
using LearnedGrasp = gmc_learned_grasp;
/// One post-burn-in state of a learner's chain (see gmc_chain_sample).
using ChainSample = gmc_chain_sample;
/// A valid grasp a learner evaluated anywhere (see gmc_found_grasp).
using FoundGrasp = gmc_found_grasp;

/// A failed graspmc call: its status and the library's message.
class Error : public std::runtime_error {
 public:
  /// An error of `status` with `message` (what()).
  Error(gmc_status status, const std::string &message) : std::runtime_error(message), status_(status) {}

  /// The status the C function returned (never GMC_STATUS_OK).
  gmc_status status() const noexcept { return status_; }

 private:
  gmc_status status_;
};

/// The last-error message of this thread (empty after a successful call); see
/// gmc_last_error_message.
inline std::string last_error_message() {
  std::string message(gmc_last_error_length(), '\0');
  std::size_t length = 0;
  // The message cannot change between the two calls: only this thread writes it.
  if (gmc_last_error_message(&message[0], message.size() + 1, &length) != GMC_STATUS_OK) return {};
  message.resize(length);
  return message;
}

/// Short static description of a status code (gmc_status_str).
inline const char *status_str(gmc_status status) noexcept { return gmc_status_str(status); }

/// Internals: not part of the API, may change in any release.
namespace detail {

/// The exception a callback on this thread threw and the C call it ran in has not yet
/// reported. graspmc runs callbacks on the thread that called it, so a per-thread slot is
/// race-free even when several threads share one evaluator.
inline thread_local std::exception_ptr pending_exception;

/// Throws for a failed status: the caller's pending callback exception for
/// GMC_STATUS_CALLBACK_FAILED, else graspmc::Error with this thread's message. Every C call
/// of this header goes through it, and it always clears the pending slot.
inline void check(gmc_status status) {
  std::exception_ptr pending = std::exchange(pending_exception, nullptr);
  if (status == GMC_STATUS_OK) return;
  if (status == GMC_STATUS_CALLBACK_FAILED && pending) std::rethrow_exception(pending);
  std::string message = last_error_message();
  if (message.empty()) message = gmc_status_str(status);
  throw Error(status, message);
}

/// Where the contact trampoline running on this thread hands its contacts to the
/// Evaluator::evaluate() that called it (nullptr: nobody asked), so that they need no second
/// buffer and no second call of the caller's function.
inline thread_local std::vector<Contact> *contact_capture = nullptr;

/// Sets contact_capture for one C call; restores the previous one after it (nested
/// evaluations from inside a callback).
class ContactCapture {
 public:
  explicit ContactCapture(std::vector<Contact> *target) noexcept : previous_(std::exchange(contact_capture, target)) {}
  ~ContactCapture() { contact_capture = previous_; }
  ContactCapture(const ContactCapture &) = delete;
  ContactCapture &operator=(const ContactCapture &) = delete;

 private:
  std::vector<Contact> *previous_;
};

/// What a trampoline returns when the caller's callback threw (not 0, not
/// GMC_CALLBACK_BUFFER_TOO_SMALL).
constexpr int32_t callback_threw = -1;

/// Runs a callback body for C: its result, or callback_threw with the exception kept for
/// check(). Nothing escapes into the C library.
template <typename Body>
int32_t guard_callback(Body &&body) noexcept {
  pending_exception = nullptr;  // a stale one, left by a raw C call that no check() saw
  try {
    return body();
  } catch (...) {
    pending_exception = std::current_exception();
    return callback_threw;
  }
}

/// A progress callback for C calling the `std::function<bool(const Progress &)>` that
/// `user_data` points to: 0 to go on, 1 to stop, callback_threw with the exception kept.
template <typename Progress>
int32_t progress_trampoline(void *user_data, const Progress *progress) noexcept {
  return guard_callback([&]() -> int32_t {
    return (*static_cast<const std::function<bool(const Progress &)> *>(user_data))(*progress) ? 0 : 1;
  });
}

/// The user_data of a C callback: owns the caller's function; `destroy` deletes it.
template <typename Function, typename State = char>
struct CallbackHolder {
  Function function;
  State state{};

  /// The C `destroy`: runs once, from the library.
  static void destroy(void *user_data) noexcept { delete static_cast<CallbackHolder *>(user_data); }
};

/// Fails like the C API does for a NULL callback, for an empty std::function.
template <typename Function>
void require_callable(const Function &function, const char *what) {
  if (!function) throw Error(GMC_STATUS_NULL_POINTER, std::string(what) + " is an empty std::function");
}

/// Reads an array through a C copy function `copy(items, capacity, &count)` with the
/// buffer-too-small protocol.
template <typename Item, typename Copy>
std::vector<Item> copy_array(Copy &&copy) {
  std::size_t count = 0;
  const gmc_status status = copy(nullptr, 0, &count);
  if (status == GMC_STATUS_OK && count == 0) return {};
  if (status != GMC_STATUS_BUFFER_TOO_SMALL) check(status);
  std::vector<Item> items(count);
  check(copy(items.data(), items.size(), &count));
  return items;
}

/// Reads a string through a C copy function with the buffer-too-small protocol.
template <typename Copy>
std::string copy_string(Copy &&copy) {
  char small[64];
  std::size_t length = 0;
  gmc_status status = copy(small, sizeof small, &length);
  if (status == GMC_STATUS_OK) return std::string(small, length);
  if (status != GMC_STATUS_BUFFER_TOO_SMALL) check(status);
  std::string text(length, '\0');
  check(copy(&text[0], length + 1, &length));
  text.resize(length);
  return text;
}

/// A move-only owner of one C handle of type `T *` released by `Free`; the base of every
/// handle class. A new C handle type gets its class by deriving from
/// `UniqueHandle<gmc_x, gmc_x_free>` and adding its factories and methods.
template <typename T, void (*Free)(T *)>
class UniqueHandle {
 public:
  /// The raw C handle, still owned by this object; nullptr when empty.
  T *get() const noexcept { return handle_; }

  /// Whether this object holds a handle.
  explicit operator bool() const noexcept { return handle_ != nullptr; }

  UniqueHandle(const UniqueHandle &) = delete;
  UniqueHandle &operator=(const UniqueHandle &) = delete;

 protected:
  /// Takes ownership of `handle` (may be nullptr).
  explicit UniqueHandle(T *handle) noexcept : handle_(handle) {}
  UniqueHandle(UniqueHandle &&other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}
  UniqueHandle &operator=(UniqueHandle &&other) noexcept {
    if (this != &other) {
      Free(handle_);
      handle_ = std::exchange(other.handle_, nullptr);
    }
    return *this;
  }
  ~UniqueHandle() { Free(handle_); }

 private:
  T *handle_;
};

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Versions

/// The loaded library's version, "MAJOR.MINOR.PATCH" (gmc_version).
inline std::string version() { return gmc_version(); }

/// The loaded library's ABI revision (gmc_abi_version); compare with GMC_ABI_VERSION.
inline uint32_t abi_version() noexcept { return gmc_abi_version(); }

// ---------------------------------------------------------------------------------------------
// Poses

/// The identity pose.
[[nodiscard]] inline Pose identity_pose() noexcept { return Pose{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}}; }

/// `outer ∘ inner`: apply `inner`, then `outer` (gmc_pose_compose); for example
/// `compose(object_in_world, grasp_in_object)` is the grasp in the world.
[[nodiscard]] inline Pose compose(const Pose &outer, const Pose &inner) {
  Pose out;
  detail::check(gmc_pose_compose(&outer, &inner, &out));
  return out;
}

/// `pose⁻¹` (gmc_pose_inverse).
[[nodiscard]] inline Pose inverse(const Pose &pose) {
  Pose out;
  detail::check(gmc_pose_inverse(&pose, &out));
  return out;
}

/// Maps `point` from the pose's child frame into its parent frame (gmc_pose_transform_point).
[[nodiscard]] inline std::array<double, 3> transform_point(const Pose &pose, const std::array<double, 3> &point) {
  std::array<double, 3> out;
  detail::check(gmc_pose_transform_point(&pose, point.data(), out.data()));
  return out;
}

/// The 4×4 homogeneous matrix of `pose`, row-major (gmc_pose_to_matrix).
[[nodiscard]] inline std::array<double, 16> to_matrix(const Pose &pose) {
  std::array<double, 16> out;
  detail::check(gmc_pose_to_matrix(&pose, out.data()));
  return out;
}

/// The pose of a 4×4 homogeneous matrix, row-major (gmc_pose_from_matrix); Error with
/// GMC_STATUS_INVALID_ARGUMENT unless it is a rigid transform.
[[nodiscard]] inline Pose pose_from_matrix(const std::array<double, 16> &matrix) {
  Pose out;
  detail::check(gmc_pose_from_matrix(matrix.data(), &out));
  return out;
}

/// The unit dual quaternion of `pose`, real part then dual part (gmc_pose_to_dual_quaternion).
[[nodiscard]] inline std::array<double, 8> to_dual_quaternion(const Pose &pose) {
  std::array<double, 8> out;
  detail::check(gmc_pose_to_dual_quaternion(&pose, out.data()));
  return out;
}

/// The pose of a unit dual quaternion (gmc_pose_from_dual_quaternion).
[[nodiscard]] inline Pose pose_from_dual_quaternion(const std::array<double, 8> &dual_quaternion) {
  Pose out;
  detail::check(gmc_pose_from_dual_quaternion(dual_quaternion.data(), &out));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Grasp Wrench Space

/// The default GWS parameters (gmc_gws_params_default).
[[nodiscard]] inline GwsParams gws_params_default() {
  GwsParams params;
  detail::check(gmc_gws_params_default(&params));
  return params;
}

/// The Grasp Wrench Space quality of `contacts` (gmc_gws_evaluate).
[[nodiscard]] inline GwsResult gws_evaluate(const std::vector<Contact> &contacts,
                                            const GwsParams &params = gws_params_default()) {
  GwsResult out;
  detail::check(gmc_gws_evaluate(contacts.data(), contacts.size(), &params, &out));
  return out;
}

// ---------------------------------------------------------------------------------------------
// Grippers

/// One joint of a finger in an inline grasp spec (gmc_closing_joint with an owned name).
struct ClosingJoint {
  /// The URDF joint name.
  std::string joint;
  /// Which finger it belongs to (0-based).
  uint32_t finger = 0;
  /// Its value with the gripper open.
  double open = 0.0;
  /// Its value with the finger fully closed.
  double closed = 0.0;
};

/// How to load a gripper (gmc_gripper_options with owned strings). Empty fields mean what the
/// NULL / zero C fields mean: the spec is `closing_joints` when not empty, else the TOML file
/// `spec_path` when not empty, else the spec inferred from the URDF.
struct GripperOptions {
  /// Folders searched for `package://` and relative mesh URIs after the URDF's folder.
  std::vector<std::string> search_paths;
  /// A TOML grasp-spec file, or empty.
  std::string spec_path;
  /// The gripper-frame link of an inline spec (required with `closing_joints`).
  std::string frame_link;
  /// The approach axis of an inline spec, gripper frame.
  std::array<double, 3> approach_axis{{0.0, 0.0, 1.0}};
  /// The joints of an inline spec; empty = no inline spec.
  std::vector<ClosingJoint> closing_joints;
  /// The gripper frame of an inline spec in its frame link's frame.
  Pose frame_origin{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0, 0.0}};
};

/// A gripper loaded from URDF: immutable, shareable between threads (a gmc_gripper).
/// Evaluators made from it keep their own reference, so it may be destroyed first.
class Gripper : public detail::UniqueHandle<const gmc_gripper, gmc_gripper_free> {
 public:
  /// Takes ownership of a handle from gmc_gripper_load_urdf (nullptr gives an empty Gripper).
  explicit Gripper(const gmc_gripper *handle) noexcept : UniqueHandle(handle) {}

  /// The bundled parallel-jaw gripper with its default grasp spec (gmc_gripper_new_bundled).
  [[nodiscard]] static Gripper bundled() {
    const gmc_gripper *handle = nullptr;
    detail::check(gmc_gripper_new_bundled(&handle));
    return Gripper(handle);
  }

  /// Loads `path` with the default options (gmc_gripper_load_urdf); Error names the file.
  [[nodiscard]] static Gripper load_urdf(const std::string &path) {
    const gmc_gripper *handle = nullptr;
    detail::check(gmc_gripper_load_urdf(path.c_str(), nullptr, &handle));
    return Gripper(handle);
  }

  /// Loads `path` with `options` (gmc_gripper_load_urdf); Error names the file or joint.
  [[nodiscard]] static Gripper load_urdf(const std::string &path, const GripperOptions &options) {
    gmc_gripper_options c_options;
    detail::check(gmc_gripper_options_default(&c_options));
    std::vector<const char *> search_paths;
    search_paths.reserve(options.search_paths.size());
    for (const std::string &folder : options.search_paths) search_paths.push_back(folder.c_str());
    std::vector<gmc_closing_joint> joints;
    joints.reserve(options.closing_joints.size());
    for (const ClosingJoint &joint : options.closing_joints) {
      joints.push_back(gmc_closing_joint{joint.joint.c_str(), joint.finger, joint.open, joint.closed});
    }
    c_options.search_paths = search_paths.data();
    c_options.search_path_count = search_paths.size();
    c_options.spec_path = options.spec_path.empty() ? nullptr : options.spec_path.c_str();
    c_options.frame_link = options.frame_link.empty() ? nullptr : options.frame_link.c_str();
    for (std::size_t i = 0; i < 3; i++) c_options.approach_axis[i] = options.approach_axis[i];
    c_options.closing_joints = joints.data();
    c_options.closing_joint_count = joints.size();
    c_options.frame_origin = options.frame_origin;
    const gmc_gripper *handle = nullptr;
    detail::check(gmc_gripper_load_urdf(path.c_str(), &c_options, &handle));
    return Gripper(handle);
  }

  /// Number of links.
  [[nodiscard]] std::size_t link_count() const {
    std::size_t links = 0;
    detail::check(gmc_gripper_counts(get(), &links, nullptr, nullptr));
    return links;
  }

  /// Number of joints.
  [[nodiscard]] std::size_t joint_count() const {
    std::size_t joints = 0;
    detail::check(gmc_gripper_counts(get(), nullptr, &joints, nullptr));
    return joints;
  }

  /// Number of fingers of the grasp spec.
  [[nodiscard]] std::size_t finger_count() const {
    std::size_t fingers = 0;
    detail::check(gmc_gripper_counts(get(), nullptr, nullptr, &fingers));
    return fingers;
  }

  /// The name of link `index`; Error with GMC_STATUS_INVALID_ARGUMENT out of range.
  [[nodiscard]] std::string link_name(std::size_t index) const {
    return detail::copy_string([&](char *buffer, std::size_t capacity, std::size_t *length) {
      return gmc_gripper_link_name(get(), index, buffer, capacity, length);
    });
  }

  /// The name of joint `index`; Error with GMC_STATUS_INVALID_ARGUMENT out of range.
  [[nodiscard]] std::string joint_name(std::size_t index) const {
    return detail::copy_string([&](char *buffer, std::size_t capacity, std::size_t *length) {
      return gmc_gripper_joint_name(get(), index, buffer, capacity, length);
    });
  }

  /// Joint `index` (parents first); Error with GMC_STATUS_INVALID_ARGUMENT out of range.
  [[nodiscard]] JointInfo joint(std::size_t index) const {
    JointInfo info;
    detail::check(gmc_gripper_joint(get(), index, &info));
    return info;
  }

  /// The grasp spec in use, given or inferred (gmc_gripper_spec).
  [[nodiscard]] GraspSpecInfo spec() const {
    GraspSpecInfo info;
    detail::check(gmc_gripper_spec(get(), &info));
    return info;
  }

  /// The grasp spec in use as TOML text, to edit and load again (gmc_gripper_spec_toml).
  [[nodiscard]] std::string spec_toml() const {
    return detail::copy_string([&](char *buffer, std::size_t capacity, std::size_t *length) {
      return gmc_gripper_spec_toml(get(), buffer, capacity, length);
    });
  }

  /// The name of finger `index`; Error with GMC_STATUS_INVALID_ARGUMENT out of range.
  [[nodiscard]] std::string finger_name(std::size_t index) const {
    return detail::copy_string([&](char *buffer, std::size_t capacity, std::size_t *length) {
      return gmc_gripper_finger_name(get(), index, buffer, capacity, length);
    });
  }

  /// The joints finger `index` drives with their open and closed values
  /// (gmc_gripper_finger_joints).
  [[nodiscard]] std::vector<FingerJoint> finger_joints(std::size_t index) const {
    return detail::copy_array<FingerJoint>([&](FingerJoint *joints, std::size_t capacity, std::size_t *count) {
      return gmc_gripper_finger_joints(get(), index, joints, capacity, count);
    });
  }

  /// Every joint value with the fingers closed by `closure`, one per finger in [0, 1]
  /// (gmc_gripper_joint_values).
  [[nodiscard]] std::vector<double> joint_values(const std::vector<double> &closure) const {
    return detail::copy_array<double>([&](double *values, std::size_t capacity, std::size_t *count) {
      return gmc_gripper_joint_values(get(), closure.data(), closure.size(), values, capacity, count);
    });
  }

  /// The pose of every link in the gripper frame for one value per joint, as given
  /// (gmc_gripper_link_poses).
  [[nodiscard]] std::vector<Pose> link_poses(const std::vector<double> &joint_values) const {
    return detail::copy_array<Pose>([&](Pose *poses, std::size_t capacity, std::size_t *count) {
      return gmc_gripper_link_poses(get(), joint_values.data(), joint_values.size(), poses, capacity, count);
    });
  }
};

// ---------------------------------------------------------------------------------------------
// Objects

/// The default mesh options (gmc_object_options_default): metres.
[[nodiscard]] inline ObjectOptions object_options_default() {
  ObjectOptions options;
  detail::check(gmc_object_options_default(&options));
  return options;
}

/// An object to grasp: immutable, shareable between threads (a gmc_object). Evaluators keep
/// their own reference, so it may be destroyed first.
class Object : public detail::UniqueHandle<const gmc_object, gmc_object_free> {
 public:
  /// Takes ownership of a handle from gmc_object_load_mesh or gmc_object_from_triangles.
  explicit Object(const gmc_object *handle) noexcept : UniqueHandle(handle) {}

  /// The bundled object `name`: "pitcher", "pan" or "plate" (gmc_object_new_bundled); Error
  /// with GMC_STATUS_INVALID_ARGUMENT for another name.
  [[nodiscard]] static Object bundled(const std::string &name, const ObjectOptions &options = object_options_default()) {
    const gmc_object *handle = nullptr;
    detail::check(gmc_object_new_bundled(name.c_str(), &options, &handle));
    return Object(handle);
  }

  /// Loads an STL, OBJ or DAE mesh (gmc_object_load_mesh); Error (GMC_STATUS_IO_ERROR,
  /// GMC_STATUS_PARSE_ERROR, ...) names the file.
  [[nodiscard]] static Object load_mesh(const std::string &path,
                                        const ObjectOptions &options = object_options_default()) {
    const gmc_object *handle = nullptr;
    detail::check(gmc_object_load_mesh(path.c_str(), &options, &handle));
    return Object(handle);
  }

  /// Builds an object from `vertices` (x y z each) and `indices` (three per triangle,
  /// counter-clockwise seen from outside), copied (gmc_object_from_triangles). Error with
  /// GMC_STATUS_INVALID_ARGUMENT when a size is not a multiple of 3 or the C call refuses it.
  [[nodiscard]] static Object from_triangles(const std::vector<double> &vertices, const std::vector<uint32_t> &indices,
                                             const ObjectOptions &options = object_options_default()) {
    if (vertices.size() % 3 != 0 || indices.size() % 3 != 0) {
      throw Error(GMC_STATUS_INVALID_ARGUMENT,
                  "Object::from_triangles: `vertices` and `indices` need three values per vertex and triangle");
    }
    const gmc_object *handle = nullptr;
    detail::check(gmc_object_from_triangles(vertices.data(), vertices.size() / 3, indices.data(), indices.size() / 3,
                                            &options, &handle));
    return Object(handle);
  }

  /// The object's properties (gmc_object_properties).
  [[nodiscard]] ObjectInfo properties() const {
    ObjectInfo info;
    detail::check(gmc_object_properties(get(), &info));
    return info;
  }

  /// The load warnings (e.g. "not watertight"), in order (gmc_object_warning).
  [[nodiscard]] std::vector<std::string> warnings() const {
    std::vector<std::string> warnings;
    const std::size_t count = properties().warning_count;
    warnings.reserve(count);
    for (std::size_t i = 0; i < count; i++) {
      warnings.push_back(detail::copy_string([&](char *buffer, std::size_t capacity, std::size_t *length) {
        return gmc_object_warning(get(), i, buffer, capacity, length);
      }));
    }
    return warnings;
  }
};

// ---------------------------------------------------------------------------------------------
// Evaluators

/// The default settings of the built-in evaluator (gmc_evaluator_options_default).
[[nodiscard]] inline EvaluatorOptions evaluator_options_default() {
  EvaluatorOptions options;
  detail::check(gmc_evaluator_options_default(&options));
  return options;
}

/// A contact callback: the contacts (object frame, unit normals pointing into the object) of
/// the fingers closed at `grasp` (gripper frame in the object frame). Any number may be
/// returned; the buffer protocol of gmc_contact_callback is handled here, and the function
/// runs once per evaluation.
using ContactFunction = std::function<std::vector<Contact>(const Pose &grasp)>;

/// A quality callback: a finite, non-negative quality of `grasp` (0 = no grasp).
using QualityFunction = std::function<double(const Pose &grasp)>;

/// One evaluation: the verdict, the contacts and the final joint values.
struct Evaluation {
  /// Status (GMC_GRASP_*), quality ε and the full counts.
  GraspResult result{};
  /// The contacts found (object frame); empty for quality-callback evaluators.
  std::vector<Contact> contacts;
  /// The gripper's final joint values (built-in evaluators only).
  std::vector<double> joint_values;
};

/// A grasp evaluator: built-in, or the caller's callbacks (a gmc_evaluator). Shareable:
/// evaluate() may be called from several threads; callback evaluators run one callback at a
/// time. A callback evaluator's function lives until the last reference to the C evaluator
/// (this object, or a learner made from it) goes.
class Evaluator : public detail::UniqueHandle<const gmc_evaluator, gmc_evaluator_free> {
 public:
  /// Takes ownership of a handle from a gmc_evaluator_new_* function. evaluate() then sizes
  /// its buffers from the counts the library reports.
  explicit Evaluator(const gmc_evaluator *handle) noexcept : UniqueHandle(handle) {}

  /// The built-in evaluator of `gripper` on `object` (gmc_evaluator_new_builtin); both may be
  /// destroyed afterwards.
  [[nodiscard]] static Evaluator builtin(const Gripper &gripper, const Object &object,
                                         const EvaluatorOptions &options = evaluator_options_default()) {
    const std::size_t contacts = gripper.finger_count() * options.contacts_per_finger;
    const std::size_t joints = gripper.joint_count();
    const gmc_evaluator *handle = nullptr;
    detail::check(gmc_evaluator_new_builtin(gripper.get(), object.get(), &options, &handle));
    Evaluator evaluator(handle);
    evaluator.contact_capacity_ = contacts;
    evaluator.joint_capacity_ = joints;
    return evaluator;
  }

  /// An evaluator that asks `contacts_of` for the contacts of each grasp and computes ε with
  /// `params` (torque reference and scale should be the object's centre of mass and ρ;
  /// gmc_evaluator_new_contact_callback). An exception from `contacts_of` propagates out of
  /// evaluate() or demonstrate(). Error with GMC_STATUS_NULL_POINTER for an empty function.
  [[nodiscard]] static Evaluator from_contacts(ContactFunction contacts_of,
                                               const GwsParams &params = gws_params_default()) {
    detail::require_callable(contacts_of, "Evaluator::from_contacts: `contacts_of`");
    auto holder = std::make_unique<ContactHolder>(ContactHolder{std::move(contacts_of), {}});
    const gmc_contact_callback callback{sizeof(gmc_contact_callback), holder.get(), &contacts_trampoline,
                                        &ContactHolder::destroy};
    const gmc_evaluator *handle = nullptr;
    const gmc_status status = gmc_evaluator_new_contact_callback(&callback, &params, &handle);
    if (status == GMC_STATUS_OK) holder.release();  // the evaluator's destroy owns it now
    detail::check(status);                           // else `holder` frees it: destroy never runs
    Evaluator evaluator(handle);
    evaluator.from_contacts_ = true;
    return evaluator;
  }

  /// An evaluator whose quality is `quality_of`'s (gmc_evaluator_new_quality_callback). An
  /// exception from `quality_of` propagates out of evaluate() or demonstrate(); a NaN,
  /// infinite or negative quality is an Error with GMC_STATUS_CALLBACK_FAILED. Error with
  /// GMC_STATUS_NULL_POINTER for an empty function.
  [[nodiscard]] static Evaluator from_quality(QualityFunction quality_of) {
    detail::require_callable(quality_of, "Evaluator::from_quality: `quality_of`");
    auto holder = std::make_unique<QualityHolder>(QualityHolder{std::move(quality_of), {}});
    const gmc_quality_callback callback{sizeof(gmc_quality_callback), holder.get(), &quality_trampoline,
                                        &QualityHolder::destroy};
    const gmc_evaluator *handle = nullptr;
    const gmc_status status = gmc_evaluator_new_quality_callback(&callback, &handle);
    if (status == GMC_STATUS_OK) holder.release();
    detail::check(status);
    return Evaluator(handle);
  }

  /// Evaluates `grasp` (gripper frame in the object frame; gmc_evaluator_evaluate), with all
  /// its contacts and joint values. Throws Error (GMC_STATUS_CALLBACK_FAILED for unusable
  /// callback data, GMC_STATUS_NUMERICAL_ERROR, ...) or a callback's own exception.
  [[nodiscard]] Evaluation evaluate(const Pose &grasp) const {
    Evaluation evaluation;
    if (from_contacts_) {
      // The contacts are the callback's own, handed over by its trampoline on this thread.
      detail::ContactCapture capture(&evaluation.contacts);
      run(grasp, evaluation, 0);
      if (evaluation.result.contact_count == evaluation.contacts.size()) return evaluation;
    } else {
      evaluation.joint_values.resize(joint_capacity_);
      run(grasp, evaluation, contact_capacity_);
    }
    const GraspResult &result = evaluation.result;
    if (result.contact_count > evaluation.contacts.size() || result.joint_count > evaluation.joint_values.size()) {
      // Only for a handle adopted from C, whose sizes were unknown: evaluate again with room.
      evaluation.joint_values.resize(result.joint_count);
      run(grasp, evaluation, result.contact_count);
    }
    evaluation.contacts.resize(evaluation.result.contact_count);
    evaluation.joint_values.resize(evaluation.result.joint_count);
    return evaluation;
  }

  /// Evaluates `grasp` for its verdict only: status, quality and counts.
  [[nodiscard]] GraspResult evaluate_result(const Pose &grasp) const {
    GraspResult result;
    detail::check(gmc_evaluator_evaluate(get(), &grasp, &result, nullptr, 0, nullptr, 0));
    return result;
  }

 private:
  struct ContactState {
    std::vector<Contact> kept;  // a set too large for the library's buffer
    Pose kept_for{};            // the grasp it belongs to
    bool has_kept = false;
  };
  using ContactHolder = detail::CallbackHolder<ContactFunction, ContactState>;
  using QualityHolder = detail::CallbackHolder<QualityFunction>;

  /// gmc_contact_callback.evaluate: calls the function once per evaluation. When its contacts
  /// do not fit, it keeps them and asks for room; the library's second call for the same grasp
  /// with that room gets the kept set instead of a second call of the function.
  static int32_t contacts_trampoline(void *user_data, const gmc_contact_query *query,
                                     gmc_contact_result *out) noexcept {
    return detail::guard_callback([&]() -> int32_t {
      ContactHolder &holder = *static_cast<ContactHolder *>(user_data);
      ContactState &state = holder.state;
      std::vector<Contact> contacts;
      if (state.has_kept && out->capacity >= state.kept.size() &&
          std::memcmp(&state.kept_for, &query->grasp, sizeof(Pose)) == 0) {
        contacts = std::move(state.kept);
      } else {
        contacts = holder.function(query->grasp);
      }
      state.kept.clear();
      state.has_kept = false;
      out->count = contacts.size();
      if (contacts.size() > out->capacity) {
        state.kept = std::move(contacts);
        state.kept_for = query->grasp;
        state.has_kept = true;
        return GMC_CALLBACK_BUFFER_TOO_SMALL;
      }
      if (!contacts.empty()) std::memcpy(out->contacts, contacts.data(), contacts.size() * sizeof(Contact));
      if (detail::contact_capture != nullptr) *detail::contact_capture = std::move(contacts);
      return 0;
    });
  }

  /// gmc_quality_callback.evaluate.
  static int32_t quality_trampoline(void *user_data, const gmc_pose *grasp, double *quality) noexcept {
    return detail::guard_callback([&]() -> int32_t {
      *quality = static_cast<QualityHolder *>(user_data)->function(*grasp);
      return 0;
    });
  }

  /// Evaluates with room for `contact_capacity` contacts and the joint values' size; an empty
  /// array is passed as NULL ("not wanted"). Too little room is no error here: the counts in
  /// `evaluation.result` tell evaluate() to run again with enough.
  void run(const Pose &grasp, Evaluation &evaluation, std::size_t contact_capacity) const {
    evaluation.contacts.resize(contact_capacity);
    std::vector<double> &joints = evaluation.joint_values;
    const gmc_status status = gmc_evaluator_evaluate(
        get(), &grasp, &evaluation.result, contact_capacity > 0 ? evaluation.contacts.data() : nullptr,
        contact_capacity, joints.empty() ? nullptr : joints.data(), joints.size());
    if (status != GMC_STATUS_BUFFER_TOO_SMALL) detail::check(status);
  }

  std::size_t contact_capacity_ = 0;  // the most contacts an evaluation can have, when known
  std::size_t joint_capacity_ = 0;    // the gripper's joints, when known
  bool from_contacts_ = false;        // a contact-callback evaluator: contacts come by capture
};

/// The default demonstration search (gmc_demonstration_options_default).
[[nodiscard]] inline DemonstrationOptions demonstration_options_default() {
  DemonstrationOptions options;
  detail::check(gmc_demonstration_options_default(&options));
  return options;
}

/// `options.count` demonstrations on `object` judged by `evaluator` (gmc_demonstrate).
/// Deterministic for a given seed. Throws Error with GMC_STATUS_INCOMPLETE when the surface is
/// exhausted with fewer found (the message gives the verdicts; gmc_demonstrate itself returns
/// those found). A callback evaluator's exception propagates.
[[nodiscard]] inline std::vector<Demonstration> demonstrate(
    const Evaluator &evaluator, const Object &object,
    const DemonstrationOptions &options = demonstration_options_default()) {
  std::vector<Demonstration> demonstrations(options.count);
  std::size_t count = 0;
  detail::check(gmc_demonstrate(evaluator.get(), object.get(), &options, demonstrations.data(),
                                demonstrations.size(), &count));
  demonstrations.resize(count);
  return demonstrations;
}

/// Called after every evaluation of demonstrate_with_progress() and every surface point it
/// passes over; return false to stop the search there.
using DemonstrationProgressFunction = std::function<bool(const DemonstrationProgress &)>;

/// What demonstrate_with_progress() found, with what the search did.
struct DemonstrationOutcome {
  /// The demonstrations found: `options.count` of them when `status` is GMC_STATUS_OK.
  std::vector<Demonstration> demonstrations;
  /// What the search did.
  DemonstrationStatistics statistics;
  /// GMC_STATUS_OK (all found), GMC_STATUS_INCOMPLETE (the surface or `max_surface_points`
  /// ran out first) or GMC_STATUS_CANCELLED (`progress` returned false).
  gmc_status status;
};

/// As demonstrate(), calling `progress` (unless empty) after every evaluation and every surface
/// point passed over (gmc_demonstrate_with_progress). Fewer found than asked, or a search
/// stopped by `progress`, is no error: the outcome holds what was found, the statistics and
/// the status. An exception from `progress` or from a callback evaluator stops the search and
/// propagates; other failures throw Error.
[[nodiscard]] inline DemonstrationOutcome demonstrate_with_progress(
    const Evaluator &evaluator, const Object &object,
    const DemonstrationOptions &options = demonstration_options_default(),
    const DemonstrationProgressFunction &progress = {}) {
  DemonstrationOutcome outcome{std::vector<Demonstration>(options.count), DemonstrationStatistics{}, GMC_STATUS_OK};
  outcome.statistics.struct_size = sizeof(DemonstrationStatistics);
  std::size_t count = 0;
  const DemonstrationProgressFunction *function = progress ? &progress : nullptr;
  const gmc_status status = gmc_demonstrate_with_progress(
      evaluator.get(), object.get(), &options, outcome.demonstrations.data(), outcome.demonstrations.size(), &count,
      &outcome.statistics, function ? &detail::progress_trampoline<DemonstrationProgress> : nullptr,
      const_cast<DemonstrationProgressFunction *>(function));
  if (status == GMC_STATUS_CANCELLED && detail::pending_exception) {
    std::rethrow_exception(std::exchange(detail::pending_exception, nullptr));
  }
  if (status == GMC_STATUS_INCOMPLETE || status == GMC_STATUS_CANCELLED) {
    detail::pending_exception = nullptr;
  } else {
    detail::check(status);  // rethrows a callback evaluator's exception
  }
  outcome.demonstrations.resize(count);
  outcome.status = status;
  return outcome;
}

// ---------------------------------------------------------------------------------------------
// Samplers

/// The default sampler options (gmc_sampler_options_default).
[[nodiscard]] inline SamplerOptions sampler_options_default() {
  SamplerOptions options;
  detail::check(gmc_sampler_options_default(&options));
  return options;
}

/// A log density over R^d: `log π(x)` up to a constant for the `dim` doubles at `x` (valid
/// during the call only); `-INFINITY` outside the support. NaN or `+INFINITY` stops the run.
using LogDensityFunction = std::function<double(const double *x, std::size_t dim)>;

/// An MCMC chain over R^d (a gmc_sampler): exclusive, used by one thread at a time.
class Sampler : public detail::UniqueHandle<gmc_sampler, gmc_sampler_free> {
 public:
  /// A chain at `start` targeting `log_density` (gmc_sampler_new_euclidean), which is
  /// evaluated once, at `start`: its exception propagates from here, and from run(). The
  /// arrays `options` points to are read during this call only. Error with
  /// GMC_STATUS_NULL_POINTER for an empty function.
  [[nodiscard]] static Sampler euclidean(const std::vector<double> &start, LogDensityFunction log_density,
                                         const SamplerOptions &options = sampler_options_default()) {
    detail::require_callable(log_density, "Sampler::euclidean: `log_density`");
    auto holder = std::make_unique<Holder>(Holder{std::move(log_density), {}});
    const gmc_log_density target{sizeof(gmc_log_density), holder.get(), &trampoline, &Holder::destroy};
    gmc_sampler *handle = nullptr;
    const gmc_status status = gmc_sampler_new_euclidean(start.size(), start.data(), &target, &options, &handle);
    if (status == GMC_STATUS_OK) holder.release();  // gmc_sampler_free's destroy owns it now
    detail::check(status);
    return Sampler(handle, start.size());
  }

  /// The dimension d.
  std::size_t dim() const noexcept { return dim_; }

  /// Runs `iterations` iterations (the burn-in first, on the first run; gmc_sampler_run) and
  /// returns their states, `iterations × dim()` doubles, row-major.
  [[nodiscard]] std::vector<double> run(std::size_t iterations) {
    std::vector<double> samples;
    run(iterations, samples);
    return samples;
  }

  /// As run(iterations), into `samples`, which holds the completed iterations' states
  /// (`stats().run_iterations × dim()` doubles) even when the run throws: after a callback
  /// failure or a numerical error the chain stays at its last completed state.
  void run(std::size_t iterations, std::vector<double> &samples) {
    if (dim_ != 0 && iterations > std::numeric_limits<std::size_t>::max() / sizeof(double) / dim_) {
      throw Error(GMC_STATUS_INVALID_ARGUMENT, "Sampler::run: `iterations` x dim overflows");
    }
    samples.resize(iterations * dim_);
    SamplerStats stats{};
    stats.struct_size = sizeof(SamplerStats);
    const gmc_status status = gmc_sampler_run(get(), iterations, samples.data(), &stats);
    if (status == GMC_STATUS_OK || status == GMC_STATUS_CALLBACK_FAILED || status == GMC_STATUS_NUMERICAL_ERROR) {
      stats_ = stats;  // written by the library in these three cases
      samples.resize(static_cast<std::size_t>(stats.run_iterations) * dim_);
    } else {
      samples.clear();
    }
    detail::check(status);
  }

  /// The statistics of the last run() that did any work (zero before the first).
  const SamplerStats &stats() const noexcept { return stats_; }

 private:
  using Holder = detail::CallbackHolder<LogDensityFunction>;

  Sampler(gmc_sampler *handle, std::size_t dim) noexcept : UniqueHandle(handle), dim_(dim) {}

  /// gmc_log_density.evaluate.
  static int32_t trampoline(void *user_data, const double *x, std::size_t dim, double *log_density) noexcept {
    return detail::guard_callback([&]() -> int32_t {
      *log_density = static_cast<Holder *>(user_data)->function(x, dim);
      return 0;
    });
  }

  std::size_t dim_ = 0;
  SamplerStats stats_{};
};

// ---------------------------------------------------------------------------------------------
// The grasp learner

/// The paper's learner parameters (gmc_learner_options_default).
[[nodiscard]] inline LearnerOptions learner_options_default() {
  LearnerOptions options;
  detail::check(gmc_learner_options_default(&options));
  return options;
}

/// graspmc's default learner (gmc_learner_options_graspmc): a random-walk chain at each valid
/// demonstration and an exploration beside the chains.
[[nodiscard]] inline LearnerOptions learner_options_graspmc() {
  LearnerOptions options;
  detail::check(gmc_learner_options_graspmc(&options));
  return options;
}

/// Called after every iteration of Learner::run(); return false to stop the run there.
using ProgressFunction = std::function<bool(const LearnerProgress &)>;

/// The grasp learner (gmc_learner): one chain on grasp poses over an evaluator, started at the
/// best demonstration, with Kameleon (or random-walk) steps and darts between the
/// demonstrations. Used by one thread at a time; keeps its own reference to the evaluator.
class Learner : public detail::UniqueHandle<gmc_learner, gmc_learner_free> {
 public:
  /// Takes ownership of a handle from gmc_learner_new.
  explicit Learner(gmc_learner *handle) noexcept : UniqueHandle(handle) {}

  /// A learner over `evaluator` from `demonstrations` (gmc_learner_new): evaluates them and
  /// draws the rough sketch, so it takes a while. An exception of the evaluator's callback
  /// propagates from here and from run().
  [[nodiscard]] static Learner create(const Evaluator &evaluator, const std::vector<Pose> &demonstrations,
                                      const LearnerOptions &options = learner_options_default()) {
    gmc_learner *handle = nullptr;
    detail::check(gmc_learner_new(evaluator.get(), demonstrations.data(), demonstrations.size(), &options, &handle));
    return Learner(handle);
  }

  /// As create(), calling `progress` (unless empty) after every proposal of the rough sketch
  /// (phase GMC_LEARNER_PHASE_SKETCH; gmc_learner_new_with_progress). Empty when `progress`
  /// returned false: no learner is made then. An exception from `progress` or the evaluator
  /// propagates.
  [[nodiscard]] static std::optional<Learner> create_with_progress(const Evaluator &evaluator,
                                                                   const std::vector<Pose> &demonstrations,
                                                                   const LearnerOptions &options,
                                                                   const ProgressFunction &progress) {
    const ProgressFunction *function = progress ? &progress : nullptr;
    gmc_learner *handle = nullptr;
    const gmc_status status = gmc_learner_new_with_progress(
        evaluator.get(), demonstrations.data(), demonstrations.size(), &options,
        function ? &detail::progress_trampoline<LearnerProgress> : nullptr, const_cast<ProgressFunction *>(function),
        &handle);
    if (status == GMC_STATUS_CANCELLED) {
      std::exception_ptr pending = std::exchange(detail::pending_exception, nullptr);
      if (pending) std::rethrow_exception(pending);
      return std::nullopt;
    }
    detail::check(status);
    return Learner(handle);
  }

  /// Runs the burn-in (on the first run) and `iterations` post-burn-in iterations
  /// (gmc_learner_run), calling `progress` after each unless it is empty. Returns true when
  /// every iteration ran, false when `progress` returned false (the iterations done stand; a
  /// later run continues). An exception from `progress` or the evaluator stops the run and
  /// propagates; the chain so far stands then too.
  bool run(std::size_t iterations, const ProgressFunction &progress = {}) {
    const ProgressFunction *function = progress ? &progress : nullptr;
    const gmc_status status =
        gmc_learner_run(get(), iterations, function ? &detail::progress_trampoline<LearnerProgress> : nullptr,
                        const_cast<ProgressFunction *>(function));
    if (status == GMC_STATUS_CANCELLED) {
      std::exception_ptr pending = std::exchange(detail::pending_exception, nullptr);
      if (pending) std::rethrow_exception(pending);
      return false;
    }
    detail::check(status);
    return true;
  }

  /// The learned grasps: distinct valid states of the post-burn-in chain (gmc_learner_grasps).
  [[nodiscard]] std::vector<LearnedGrasp> grasps() const { return copy_items<LearnedGrasp>(&gmc_learner_grasps); }

  /// Every distinct valid grasp the learner evaluated: the sketch's walk, burn-in, the chain's
  /// proposals accepted or not, in the order first evaluated (gmc_learner_found_grasps).
  [[nodiscard]] std::vector<FoundGrasp> found_grasps() const {
    return copy_items<FoundGrasp>(&gmc_learner_found_grasps);
  }

  /// The post-burn-in chain, one state per iteration (gmc_learner_chain).
  [[nodiscard]] std::vector<ChainSample> chain() const { return copy_items<ChainSample>(&gmc_learner_chain); }

  /// What the learner did and found so far (gmc_learner_stats).
  [[nodiscard]] LearnerStatistics stats() const {
    LearnerStatistics stats{};
    stats.struct_size = sizeof(LearnerStatistics);
    detail::check(gmc_learner_stats(get(), &stats));
    return stats;
  }

 private:
  /// Copies a list through a gmc_learner_* copy function with the buffer-too-small protocol.
  template <typename Item, typename Copy>
  std::vector<Item> copy_items(Copy copy) const {
    std::size_t count = 0;
    const gmc_status status = copy(get(), nullptr, 0, &count);
    if (status != GMC_STATUS_BUFFER_TOO_SMALL) detail::check(status);
    std::vector<Item> items(count);
    detail::check(copy(get(), items.data(), items.size(), &count));
    return items;
  }
};

}  // namespace graspmc

#endif /* GRASPMC_HPP */

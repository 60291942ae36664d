//! graspmc learns robot grasps from a handful of demonstrations by MCMC sampling
//! (Zech & Piater, "Grasp Learning by Sampling from Demonstration").
//!
//! A grasp is the pose of the gripper frame in the object frame ([`pose::Pose`]). The pure
//! Rust core (this crate's modules other than [`ffi`]) knows nothing of C; the [`ffi`] module
//! is the one layer that translates it into the C ABI declared in `include/graspmc.h`.
//!
//! Units are metres and radians throughout; quaternions are stored `w, x, y, z`.
#![warn(missing_docs)]

/// Bundled assets: a parallel-jaw gripper URDF and procedural pitcher, pan and plate meshes.
pub mod assets;
/// Grasp evaluation: the built-in parry evaluator, callback evaluators, demonstrations.
pub mod evaluate;
pub mod ffi;
/// Triangle meshes: loading STL, OBJ and DAE (welded, scaled, guarded), solid properties, writing.
pub mod geometry;
/// Grippers: URDF models, grasp specs and the finger kinematics.
pub mod gripper;
/// Kernels with their chart gradients: Gaussian on R^d, dual-quaternion on poses, median heuristic.
pub mod kernel;
/// The grasp learner: the rough sketch, the chain on grasp poses, the learned grasps.
pub mod learner;
pub mod measure;
/// The object to grasp: its welded mesh, parry collision mesh, centre of mass and torque scale.
pub mod object;
pub mod pose;
/// Grasp Wrench Space quality: the Ferrari–Canny ε of a set of contacts.
pub mod quality;
/// The samplers: random walk with vMF steps, MCMC Kameleon, Generalized Darting, and the driver.
pub mod sampler;
/// State spaces with a chart at every point: Euclidean R^d and rigid poses.
pub mod space;

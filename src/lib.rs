//! graspmc learns robot grasps from a handful of demonstrations by MCMC sampling
//! (Zech & Piater, "Grasp Learning by Sampling from Demonstration").
//!
//! A grasp is the pose of the gripper frame in the object frame ([`pose::Pose`]). The pure
//! Rust core (this crate's modules other than [`ffi`]) knows nothing of C; the [`ffi`] module
//! is the one layer that translates it into the C ABI declared in `include/graspmc.h`.
//!
//! Units are metres and radians throughout; quaternions are stored `w, x, y, z`.
#![warn(missing_docs)]

pub mod ffi;
pub mod pose;

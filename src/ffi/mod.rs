//! The C ABI: the one layer that turns the Rust core into the functions of `include/graspmc.h`.
//!
//! Every exported function runs inside the panic guard `ffi_guard!`: errors become a
//! [`gmc_status`] and a thread-local message, a panic becomes [`gmc_status::GMC_STATUS_PANIC`].
//! Types here carry their C names, as in the header.
#![allow(non_camel_case_types)]

#[macro_use]
mod panic;
mod error;
mod pointer;
mod pose;
mod status;
mod version;

pub use error::{gmc_last_error_length, gmc_last_error_message};
pub use pose::{
    gmc_pose, gmc_pose_compose, gmc_pose_from_dual_quaternion, gmc_pose_from_matrix, gmc_pose_inverse,
    gmc_pose_to_dual_quaternion, gmc_pose_to_matrix, gmc_pose_transform_point,
};
pub use status::{gmc_status, gmc_status_str};
pub use version::{
    GMC_ABI_VERSION, GMC_VERSION_MAJOR, GMC_VERSION_MINOR, GMC_VERSION_PATCH, gmc_abi_version, gmc_version,
};

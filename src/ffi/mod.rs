//! The C ABI: the one layer that turns the Rust core into the functions of `include/graspmc.h`.
//!
//! Types here carry their C names, as in the header. docs/design.md ("The C ABI") gives the
//! same rules to users; every exported function follows them:
//!
//! - **Status.** Every exported function runs inside the panic guard `ffi_guard!`: errors
//!   become a [`gmc_status`] and a thread-local message naming the argument or field at fault
//!   ("argument `learner` is NULL"), a panic becomes [`gmc_status::GMC_STATUS_PANIC`] and
//!   poisons the exclusive handle it ran on.
//! - **Handles.** Grippers, objects and evaluators are shared, immutable, `const` everywhere
//!   (`shared`); learners and samplers are exclusive (`handle`), and a call that only reads one
//!   (`gmc_learner_grasps`, `_found_grasps`, `_chain`, `_stats`) takes it `const`. A handle argument is named
//!   by what it is (`learner`, `sampler`, `evaluator`), so the messages read well.
//! - **Outputs** are written only on success, except the counts of the array rule and what a
//!   function documents (the demonstrations found on `GMC_STATUS_INCOMPLETE`, the samples of
//!   the completed iterations after a failing callback).
//! - **Arrays and text.** An output array comes with its capacity and a count output; the
//!   count (for text, the length without the NUL) is written in any case. When all items fit
//!   they are copied; when they do not, nothing is copied and the call returns
//!   `GMC_STATUS_BUFFER_TOO_SMALL`, so a NULL array with capacity 0 asks for the count
//!   (`pointer::write_items`, `pointer::write_str`). The exceptions say so on their function:
//!   `gmc_evaluator_evaluate` (NULL with capacity 0 means "not wanted") and `gmc_demonstrate`
//!   (its room, `options->count`, is checked before the search). Arrays whose length the
//!   caller chose (`gmc_sampler_run`'s samples, `iterations × dim`) have no capacity.
//! - **Versioned structs** start with `uint32_t struct_size`. The minimum is the end of the
//!   struct's first published layout, spelled `first_layout_size!(struct, last field then)`;
//!   a smaller size is refused, a larger one accepted with only the known fields read or
//!   written (`pointer::read_sized`, `sized_output::SizedOutput`).
#![allow(non_camel_case_types)]

#[macro_use]
mod panic;
mod callback;
mod error;
mod evaluator;
mod gripper;
mod gws;
mod handle;
mod learner;
mod object;
mod pointer;
mod pose;
mod sampler;
mod shared;
mod sized_output;
mod status;
mod version;

pub use error::{gmc_last_error_length, gmc_last_error_message};
pub use evaluator::{
    GMC_CALLBACK_BUFFER_TOO_SMALL, GMC_GRASP_COLLISION, GMC_GRASP_NO_CONTACT, GMC_GRASP_NO_FORCE_CLOSURE,
    GMC_GRASP_VALID, gmc_contact_callback, gmc_contact_query, gmc_contact_result, gmc_demonstrate,
    gmc_demonstration, gmc_demonstration_options, gmc_demonstration_options_default_sized, gmc_evaluator,
    gmc_evaluator_evaluate, gmc_evaluator_free, gmc_evaluator_new_builtin,
    gmc_evaluator_new_contact_callback, gmc_evaluator_new_quality_callback, gmc_evaluator_options,
    gmc_evaluator_options_default_sized, gmc_grasp_result, gmc_quality_callback,
};
pub use gripper::{
    GMC_JOINT_CONTINUOUS, GMC_JOINT_FIXED, GMC_JOINT_PRISMATIC, GMC_JOINT_REVOLUTE, GMC_SHAPE_BOX,
    GMC_SHAPE_CAPSULE, GMC_SHAPE_CYLINDER, GMC_SHAPE_MESH, GMC_SHAPE_SPHERE, gmc_closing_joint,
    gmc_collision_shape, gmc_gripper, gmc_gripper_collision_mesh, gmc_gripper_counts, gmc_gripper_free,
    gmc_gripper_joint, gmc_gripper_joint_frame, gmc_gripper_joint_name, gmc_gripper_link_collisions,
    gmc_gripper_link_name, gmc_gripper_load_urdf, gmc_gripper_new_bundled, gmc_gripper_options,
    gmc_gripper_options_default_sized, gmc_joint_frame, gmc_joint_info,
};
pub use gws::{
    GMC_GWS_MAX_WRENCHES, GMC_GWS_METHOD_FAST, GMC_GWS_METHOD_HULL, gmc_contact, gmc_gws_evaluate,
    gmc_gws_params, gmc_gws_params_default_sized, gmc_gws_result,
};
pub use learner::{
    GMC_BIAS_IMPARTIAL, GMC_BIAS_STRONG, GMC_BIAS_WEAK, gmc_chain_sample, gmc_found_grasp, gmc_learned_grasp,
    gmc_learner, gmc_learner_chain, gmc_learner_found_grasps, gmc_learner_free, gmc_learner_grasps,
    gmc_learner_new, gmc_learner_options, gmc_learner_options_default_sized, gmc_learner_progress,
    gmc_learner_progress_fn, gmc_learner_run, gmc_learner_statistics, gmc_learner_stats,
};
pub use object::{
    gmc_object, gmc_object_free, gmc_object_from_triangles, gmc_object_info, gmc_object_load_mesh,
    gmc_object_mesh, gmc_object_new_bundled, gmc_object_options, gmc_object_options_default_sized,
    gmc_object_properties, gmc_object_warning,
};
pub use pose::{
    gmc_pose, gmc_pose_compose, gmc_pose_from_dual_quaternion, gmc_pose_from_matrix, gmc_pose_inverse,
    gmc_pose_to_dual_quaternion, gmc_pose_to_matrix, gmc_pose_transform_point,
};
pub use sampler::{
    GMC_ALGORITHM_KAMELEON, GMC_ALGORITHM_RANDOM_WALK, gmc_log_density, gmc_sampler, gmc_sampler_free,
    gmc_sampler_new_euclidean, gmc_sampler_options, gmc_sampler_options_default_sized, gmc_sampler_run,
    gmc_sampler_stats,
};
pub use status::{gmc_status, gmc_status_str};
pub use version::{
    GMC_ABI_VERSION, GMC_VERSION_MAJOR, GMC_VERSION_MINOR, GMC_VERSION_PATCH, gmc_abi_version, gmc_version,
};

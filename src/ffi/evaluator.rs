//! `gmc_evaluator`: the built-in evaluator and the caller's contact and quality callbacks.

use std::ffi::c_void;
use std::mem::size_of;
use std::ops::ControlFlow;
use std::sync::Arc;

use nalgebra::{Unit, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::callback::Finalizer;
use super::error::FfiError;
use super::gmc_status;
use super::gripper::gmc_gripper;
use super::gws::{gmc_contact, gmc_gws_params, gws_error, read_gws_params};
use super::object::gmc_object;
use super::pointer::{Output, OutputArray, first_layout_size, read_options, read_sized, write_sized};
use super::pose::{gmc_pose, read_pose};
use super::shared::SharedHandle;
use super::sized_output::SizedOutput;
use crate::evaluate::{
    BuiltinEvaluator, BuiltinOptions, ContactCallbackEvaluator, DemonstrationError, DemonstrationOptions,
    DemonstrationStats, EvaluateError, GraspEvaluator, GraspStatus, QualityCallbackEvaluator,
    demonstrate_with_progress,
};
use crate::pose::Pose;
use crate::quality::{Contact, MAX_WRENCHES};

/// A grasp evaluator: built-in, or the caller's callbacks. Shareable: `gmc_evaluator_evaluate`
/// may be called from several threads; callback evaluators run one callback at a time.
pub struct gmc_evaluator {
    _private: [u8; 0],
}

/// What the evaluator handle holds.
pub(crate) struct EvaluatorHandle {
    pub(crate) evaluator: Arc<dyn GraspEvaluator>,
}

impl SharedHandle for gmc_evaluator {
    type Target = EvaluatorHandle;
}

/// The fingers closed onto the object in force closure (ε > 0).
pub const GMC_GRASP_VALID: u32 = 0;
/// The opened gripper at the pose collides with the object.
pub const GMC_GRASP_COLLISION: u32 = 1;
/// A finger closed without touching, or fewer than two contacts formed.
pub const GMC_GRASP_NO_CONTACT: u32 = 2;
/// Contacts formed but do not hold the object (ε = 0).
pub const GMC_GRASP_NO_FORCE_CLOSURE: u32 = 3;

/// Returned by a contact callback that needs room for more contacts than `out->capacity`,
/// after setting `out->count` to the number it needs; graspmc calls it once more with a buffer
/// that large (up to `GMC_GWS_MAX_WRENCHES` contacts).
pub const GMC_CALLBACK_BUFFER_TOO_SMALL: i32 = 1;

/// Contacts room offered to a contact callback on its first call.
const INITIAL_CONTACT_CAPACITY: usize = 64;

fn status_code(status: GraspStatus) -> u32 {
    match status {
        GraspStatus::Valid => GMC_GRASP_VALID,
        GraspStatus::Collision => GMC_GRASP_COLLISION,
        GraspStatus::NoContact => GMC_GRASP_NO_CONTACT,
        GraspStatus::NoForceClosure => GMC_GRASP_NO_FORCE_CLOSURE,
    }
}

/// The status of an evaluation failure.
pub(crate) fn evaluate_error(error: EvaluateError) -> FfiError {
    let status = match &error {
        EvaluateError::InvalidPose(_) | EvaluateError::InvalidOptions(_) => gmc_status::InvalidArgument,
        EvaluateError::Quality(gws) => return gws_error(gws.clone()),
        EvaluateError::Geometry(_) => gmc_status::NumericalError,
        EvaluateError::CallbackFailed(_) | EvaluateError::CallbackInvalid(_) => gmc_status::CallbackFailed,
    };
    FfiError {
        status,
        message: error.to_string(),
    }
}

/// Settings of the built-in evaluator.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_evaluator_options {
    /// `sizeof(gmc_evaluator_options)`, set by `gmc_evaluator_options_default`.
    pub struct_size: u32,
    /// Friction, cone edges, soft fingers and method; torque reference and scale are taken
    /// from the object (its centre of mass and ρ).
    pub gws: gmc_gws_params,
    /// Contact points within this distance of the object count (metres, >= 0).
    pub contact_prediction: f64,
    /// At most this many representative contacts per finger (>= 1).
    pub contacts_per_finger: u32,
    /// Reach of a revolute finger's closing steps: gaps up to this size are measured exactly,
    /// a farther shape advances by this much per step (metres, > 0).
    pub closing_step: f64,
    /// A revolute finger stops this close to what it hits (metres, > 0).
    pub closing_tolerance: f64,
    /// 1: query the link meshes themselves; 0: their convex hulls or decompositions (faster).
    /// Other values are refused. Added after the first layout: an older caller's struct gets 0.
    pub exact_link_meshes: u32,
}

/// The minimum `struct_size` of `gmc_evaluator_options`: its first published layout ended at
/// `closing_tolerance`.
const EVALUATOR_OPTIONS_MINIMUM_SIZE: usize = first_layout_size!(gmc_evaluator_options, closing_tolerance);

/// The minimum `struct_size` of `gmc_contact_callback` (its only layout so far).
const CONTACT_CALLBACK_MINIMUM_SIZE: usize = first_layout_size!(gmc_contact_callback, destroy);

/// The minimum `struct_size` of `gmc_quality_callback` (its only layout so far).
const QUALITY_CALLBACK_MINIMUM_SIZE: usize = first_layout_size!(gmc_quality_callback, destroy);

impl Default for gmc_evaluator_options {
    fn default() -> Self {
        let rust = BuiltinOptions::default();
        gmc_evaluator_options {
            struct_size: std::mem::size_of::<Self>() as u32,
            gws: gmc_gws_params::default(),
            contact_prediction: rust.contact_prediction,
            contacts_per_finger: rust.contacts_per_finger as u32,
            closing_step: rust.closing_step,
            closing_tolerance: rust.closing_tolerance,
            exact_link_meshes: u32::from(rust.exact_link_meshes),
        }
    }
}

/// The result of `gmc_evaluator_evaluate`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gmc_grasp_result {
    /// `GMC_GRASP_VALID`, `GMC_GRASP_COLLISION`, `GMC_GRASP_NO_CONTACT` or
    /// `GMC_GRASP_NO_FORCE_CLOSURE`.
    pub status: u32,
    /// The quality ε (0 unless valid).
    pub quality: f64,
    /// How many contacts the evaluation found (may exceed the buffer's capacity).
    pub contact_count: usize,
    /// How many joint values it has (the gripper's joint count; 0 for callback evaluators).
    pub joint_count: usize,
}

/// What a contact callback is asked: the grasp pose, gripper frame in the object frame.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_contact_query {
    /// `sizeof(gmc_contact_query)` of the library; fields beyond what the caller's header
    /// knows may follow in later versions.
    pub struct_size: u32,
    /// The grasp to evaluate.
    pub grasp: gmc_pose,
}

/// Where a contact callback writes its contacts.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_contact_result {
    /// A graspmc-owned buffer of `capacity` contacts, valid during the call only.
    pub contacts: *mut gmc_contact,
    /// Its capacity.
    pub capacity: usize,
    /// Set by the callback: the contacts written (<= capacity), or the number needed when it
    /// returns `GMC_CALLBACK_BUFFER_TOO_SMALL`.
    pub count: usize,
}

/// A caller's contact evaluation (a simulator closing its fingers).
///
/// `evaluate(user_data, query, out)` writes the contacts of `query->grasp` (object frame,
/// unit normals pointing into the object) into `out->contacts` and sets `out->count`; it
/// returns 0 on success, `GMC_CALLBACK_BUFFER_TOO_SMALL` to ask for more room, any other value
/// for a failure (graspmc then returns `GMC_STATUS_CALLBACK_FAILED` with the code in the
/// message). `query` and `out` are valid during the call only. Calls come one at a time,
/// never re-entrantly; a callback must not call back into the same evaluator. C++ must catch
/// every exception inside. `destroy(user_data)` (may be NULL) runs exactly once, when the
/// evaluator is freed — not when its creation fails.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_contact_callback {
    /// `sizeof(gmc_contact_callback)`.
    pub struct_size: u32,
    /// Passed to `evaluate` and `destroy`.
    pub user_data: *mut c_void,
    /// The evaluation (not NULL).
    pub evaluate: Option<
        unsafe extern "C" fn(
            user_data: *mut c_void,
            query: *const gmc_contact_query,
            out: *mut gmc_contact_result,
        ) -> i32,
    >,
    /// The finaliser of `user_data`, or NULL.
    pub destroy: Option<unsafe extern "C" fn(user_data: *mut c_void)>,
}

/// A caller's quality function.
///
/// `evaluate(user_data, grasp, quality)` writes a finite, non-negative quality of `grasp`
/// (gripper frame in the object frame; 0 = no grasp) and returns 0, or returns nonzero for a
/// failure (`GMC_STATUS_CALLBACK_FAILED`). NaN, infinite or negative qualities are errors, not
/// densities. Threading, re-entrancy and `destroy` as for `gmc_contact_callback`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_quality_callback {
    /// `sizeof(gmc_quality_callback)`.
    pub struct_size: u32,
    /// Passed to `evaluate` and `destroy`.
    pub user_data: *mut c_void,
    /// The quality function (not NULL).
    pub evaluate: Option<
        unsafe extern "C" fn(user_data: *mut c_void, grasp: *const gmc_pose, quality: *mut f64) -> i32,
    >,
    /// The finaliser of `user_data`, or NULL.
    pub destroy: Option<unsafe extern "C" fn(user_data: *mut c_void)>,
}

/// A caller's callback struct whose fields (a `struct_size`, pointers, optional functions) are
/// all valid as zero bytes: 0, NULL, `None`.
///
/// # Safety
/// Only for such structs: [`read_callback`] starts from all zero bytes.
unsafe trait CallbackStruct: Copy {}

// SAFETY: a u32, a pointer and two optional functions.
unsafe impl CallbackStruct for gmc_contact_callback {}

// SAFETY: a u32, a pointer and two optional functions.
unsafe impl CallbackStruct for gmc_quality_callback {}

/// Reads the caller's callback struct, argument `callback` (`minimum` its smallest
/// `struct_size`), and the `evaluate` function that `evaluate_of` picks from it, refused when
/// NULL.
///
/// # Safety
/// `callback` is NULL or valid for reading its `struct_size` bytes.
unsafe fn read_callback<C: CallbackStruct, E>(
    callback: *const C,
    minimum: usize,
    evaluate_of: impl FnOnce(&C) -> Option<E>,
) -> Result<(C, E), FfiError> {
    // SAFETY: all zero bytes are a `C`, by the trait's contract.
    let empty = unsafe { std::mem::zeroed() };
    // SAFETY: per the caller's contract.
    let callback = unsafe { read_sized(callback, empty, minimum, "callback") }?;
    let evaluate = evaluate_of(&callback).ok_or_else(|| FfiError::null_pointer("callback->evaluate"))?;
    Ok((callback, evaluate))
}

/// Hands an evaluator to C.
fn into_evaluator_handle(evaluator: Arc<dyn GraspEvaluator>) -> *const gmc_evaluator {
    gmc_evaluator::into_handle(Arc::new(EvaluatorHandle { evaluator }))
}

/// Fills `options` with the built-in evaluator's defaults: μ = 0.5 with 8 cone edges, 0.5 mm
/// contact prediction, 4 contacts per finger, a 1 mm closing reach, revolute fingers stopping
/// 1 µm short.
///
/// `size` is the caller's `sizeof(gmc_evaluator_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_evaluator_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `options`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `options` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_evaluator_options_default_sized(
    options: *mut gmc_evaluator_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                options,
                gmc_evaluator_options::default(),
                size,
                EVALUATOR_OPTIONS_MINIMUM_SIZE,
                "options",
            )
        }
    })
}

/// The built-in evaluator of `gripper` on `object` (docs/design.md, "The built-in evaluator"), with `options` (NULL = the
/// defaults). It keeps its own references: the gripper and object handles may be freed first.
/// `*out` is written only on success; free it with `gmc_evaluator_free`.
///
/// # Safety
/// `gripper` and `object` are NULL or live handles; `options` NULL or filled; `out` NULL or
/// valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_evaluator_new_builtin(
    gripper: *const gmc_gripper,
    object: *const gmc_object,
    options: *const gmc_evaluator_options,
    out: *mut *const gmc_evaluator,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let (gripper, object) = unsafe {
            (
                gmc_gripper::clone_arc(gripper, "gripper")?,
                gmc_object::clone_arc(object, "object")?,
            )
        };
        // SAFETY: per the contract.
        let raw = unsafe { read_options(options, EVALUATOR_OPTIONS_MINIMUM_SIZE) }?;
        // SAFETY: the nested params live inside the struct just read.
        let gws = unsafe { read_gws_params(&raw.gws, "options.gws") }?;
        let options = BuiltinOptions {
            gws,
            contact_prediction: raw.contact_prediction,
            contacts_per_finger: raw.contacts_per_finger as usize,
            closing_step: raw.closing_step,
            closing_tolerance: raw.closing_tolerance,
            exact_link_meshes: match raw.exact_link_meshes {
                0 => false,
                1 => true,
                other => {
                    return Err(FfiError::invalid_argument(
                        "options",
                        format!("exact_link_meshes is {other}; it must be 0 or 1"),
                    ));
                }
            },
        };
        let evaluator = BuiltinEvaluator::new(gripper, object, options).map_err(evaluate_error)?;
        // SAFETY: per the contract.
        unsafe { out.write(into_evaluator_handle(Arc::new(evaluator))) };
        Ok(())
    })
}

/// An evaluator that asks `callback` for the contacts of each grasp and computes ε with
/// `params` (its torque reference and scale should be the object's centre of mass and ρ;
/// NULL = `gmc_gws_params_default`). `*callback` is copied. On failure `destroy` is not
/// called and `*out` is not written.
///
/// # Safety
/// `callback` is NULL or a filled `gmc_contact_callback` whose functions honour its contract;
/// `params` NULL or filled; `out` NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_evaluator_new_contact_callback(
    callback: *const gmc_contact_callback,
    params: *const gmc_gws_params,
    out: *mut *const gmc_evaluator,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let (callback, evaluate) =
            unsafe { read_callback(callback, CONTACT_CALLBACK_MINIMUM_SIZE, |c| c.evaluate) }?;
        let gws = if params.is_null() {
            crate::quality::GwsParams::default()
        } else {
            // SAFETY: per the contract.
            unsafe { read_gws_params(params, "params") }?
        };
        gws.validate().map_err(gws_error)?;
        let foreign = Finalizer::new(callback.destroy, callback.user_data);
        let mut buffer = vec![gmc_contact::default(); INITIAL_CONTACT_CAPACITY];
        let contacts_of = move |grasp: &Pose, contacts: &mut Vec<Contact>| -> Result<(), EvaluateError> {
            let query = gmc_contact_query {
                struct_size: std::mem::size_of::<gmc_contact_query>() as u32,
                grasp: (*grasp).into(),
            };
            let call = |buffer: &mut Vec<gmc_contact>| {
                let mut result = gmc_contact_result {
                    contacts: buffer.as_mut_ptr(),
                    capacity: buffer.len(),
                    count: 0,
                };
                // SAFETY: the caller's function, with the arguments its contract describes.
                let code = unsafe { evaluate(foreign.user_data(), &query, &mut result) };
                (code, result.count)
            };
            let (mut code, mut count) = call(&mut buffer);
            if code == GMC_CALLBACK_BUFFER_TOO_SMALL && count > buffer.len() && count <= MAX_WRENCHES {
                buffer.resize(count, gmc_contact::default());
                (code, count) = call(&mut buffer);
            }
            match code {
                0 if count <= buffer.len() => {
                    contacts.extend(buffer[..count].iter().map(|c| Contact::from(*c)));
                    Ok(())
                }
                0 => Err(EvaluateError::CallbackInvalid(format!(
                    "reported {count} contacts in a buffer of {}",
                    buffer.len()
                ))),
                GMC_CALLBACK_BUFFER_TOO_SMALL => Err(EvaluateError::CallbackInvalid(format!(
                    "asked for room for {count} contacts (offered {}, at most {MAX_WRENCHES})",
                    buffer.len()
                ))),
                failure => Err(EvaluateError::CallbackFailed(failure)),
            }
        };
        let evaluator = ContactCallbackEvaluator::new(contacts_of, gws).map_err(evaluate_error)?;
        // SAFETY: per the contract.
        unsafe { out.write(into_evaluator_handle(Arc::new(evaluator))) };
        Ok(())
    })
}

/// An evaluator whose quality is `callback`'s. `*callback` is copied. On failure `destroy` is
/// not called and `*out` is not written.
///
/// # Safety
/// `callback` is NULL or a filled `gmc_quality_callback` whose functions honour its contract;
/// `out` NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_evaluator_new_quality_callback(
    callback: *const gmc_quality_callback,
    out: *mut *const gmc_evaluator,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let (callback, evaluate) =
            unsafe { read_callback(callback, QUALITY_CALLBACK_MINIMUM_SIZE, |c| c.evaluate) }?;
        let foreign = Finalizer::new(callback.destroy, callback.user_data);
        let quality_of = move |grasp: &Pose| -> Result<f64, EvaluateError> {
            let grasp: gmc_pose = (*grasp).into();
            let mut quality = f64::NAN;
            // SAFETY: the caller's function, with the arguments its contract describes.
            match unsafe { evaluate(foreign.user_data(), &grasp, &mut quality) } {
                0 => Ok(quality),
                failure => Err(EvaluateError::CallbackFailed(failure)),
            }
        };
        let evaluator = QualityCallbackEvaluator::new(quality_of);
        // SAFETY: per the contract.
        unsafe { out.write(into_evaluator_handle(Arc::new(evaluator))) };
        Ok(())
    })
}

/// Releases an evaluator handle; NULL is fine. A callback evaluator's `destroy` runs when the
/// last reference (this handle, or a learner made from it) goes. Must not be called twice.
///
/// # Safety
/// `evaluator` is NULL or a handle from a `gmc_evaluator_new_*` not freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gmc_evaluator_free(evaluator: *const gmc_evaluator) {
    // SAFETY: per the contract.
    ffi_guard!((), { unsafe { gmc_evaluator::free(evaluator) } })
}

/// Evaluates the grasp `grasp` (gripper frame in the object frame).
///
/// Writes the verdict into `*out`, with `out->contact_count` and `out->joint_count`, the
/// numbers of contacts and final joint values the evaluation has; the contacts go into
/// `contacts` (room for `contact_capacity`) and the joint values into `joint_values` (room for
/// `joint_capacity`). The array rule holds with one difference, because the verdict is the
/// result and the arrays its details: a NULL array with capacity 0 means "not wanted", and the
/// call succeeds without it. A non-NULL array too small for all of its items is
/// `GMC_STATUS_BUFFER_TOO_SMALL`: `*out` (verdict and counts) is written, nothing is copied
/// into either array. Fails besides with `GMC_STATUS_CALLBACK_FAILED` when a callback fails or
/// returns unusable data and `GMC_STATUS_NUMERICAL_ERROR` for a Qhull failure (nothing
/// written then).
///
/// # Safety
/// `evaluator` is NULL or a live handle; `grasp` NULL or valid; `out` NULL or valid for one
/// `gmc_grasp_result`; `contacts` valid for `contact_capacity` contacts; `joint_values` for
/// `joint_capacity` doubles.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_evaluator_evaluate(
    evaluator: *const gmc_evaluator,
    grasp: *const gmc_pose,
    out: *mut gmc_grasp_result,
    contacts: *mut gmc_contact,
    contact_capacity: usize,
    joint_values: *mut f64,
    joint_capacity: usize,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        let contact_array = OutputArray::new(contacts, contact_capacity, "contacts")?;
        let joint_array = OutputArray::new(joint_values, joint_capacity, "joint_values")?;
        // SAFETY: per the contract.
        let (handle, grasp) = unsafe {
            (
                gmc_evaluator::borrow(evaluator, "evaluator")?,
                read_pose(grasp, "grasp")?,
            )
        };
        let evaluation = handle.evaluator.evaluate(&grasp).map_err(evaluate_error)?;
        let result = gmc_grasp_result {
            status: status_code(evaluation.status),
            quality: evaluation.quality,
            contact_count: evaluation.contacts.len(),
            joint_count: evaluation.joint_values.len(),
        };
        // SAFETY: per the contract.
        unsafe { out.write(result) };
        if !contacts.is_null() {
            contact_array.check_room(evaluation.contacts.len(), "contacts")?;
        }
        if !joint_values.is_null() {
            joint_array.check_room(evaluation.joint_values.len(), "joint values")?;
        }
        // SAFETY: per the contract; a NULL array has capacity 0, so nothing is written to it.
        unsafe {
            contact_array.write(evaluation.contacts.iter().map(gmc_contact::from));
            joint_array.write(evaluation.joint_values.iter().copied());
        }
        Ok(())
    })
}

/// The search of `gmc_demonstrate` (see `DemonstrationOptions` in the Rust docs).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_demonstration_options {
    /// `sizeof(gmc_demonstration_options)`, set by `gmc_demonstration_options_default`.
    pub struct_size: u32,
    /// Seed of the surface-point draws; the same seed gives the same demonstrations.
    pub seed: u64,
    /// Demonstrations wanted.
    pub count: usize,
    /// The gripper's approach axis in its own frame; all zero (the default) takes the
    /// approach axis of the built-in evaluator's gripper spec (+z for callback evaluators).
    pub approach_axis: [f64; 3],
    /// Largest tilt of the approach direction from the inward normal (radians).
    pub max_tilt: f64,
    /// Rings of tilted directions (0 = along the normal only).
    pub tilt_rings: u32,
    /// Directions per ring.
    pub ring_directions: u32,
    /// Roll angles about the approach direction.
    pub rolls: u32,
    /// Nearest position of the gripper frame along the approach, from the surface point
    /// (metres; negative = outside); NaN here and in `max_depth` (the default): the range of
    /// the built-in evaluator's gripper, from its fingertips short of the surface point to its
    /// palm at it (2 cm outside to 1 cm inside for callback evaluators).
    pub min_depth: f64,
    /// Farthest position; NaN with `min_depth`.
    pub max_depth: f64,
    /// Positions tried between them, ends included.
    pub depth_steps: u32,
    /// Smallest distance between two demonstrations (metres).
    pub min_separation: f64,
    /// Surface points searched before giving up; 0 (default): on until the surface is
    /// exhausted.
    pub max_surface_points: usize,
    /// Spacing of the surface points at the finest level (metres, > 0; default 0.005): the
    /// surface is exhausted when points this far apart cover it. Absent from a struct of an
    /// older header: the default.
    pub surface_spacing: f64,
}

impl Default for gmc_demonstration_options {
    fn default() -> Self {
        let rust = DemonstrationOptions::default();
        gmc_demonstration_options {
            struct_size: std::mem::size_of::<Self>() as u32,
            seed: 0,
            count: rust.count,
            approach_axis: rust
                .approach_axis
                .map_or([0.0; 3], |axis| axis.into_inner().into()),
            max_tilt: rust.max_tilt,
            tilt_rings: rust.tilt_rings as u32,
            ring_directions: rust.ring_directions as u32,
            rolls: rust.rolls as u32,
            min_depth: rust.depth_range.map_or(f64::NAN, |range| range.0),
            max_depth: rust.depth_range.map_or(f64::NAN, |range| range.1),
            depth_steps: rust.depth_steps as u32,
            min_separation: rust.min_separation,
            max_surface_points: rust.max_surface_points.unwrap_or(0),
            surface_spacing: rust.surface_spacing,
        }
    }
}

/// The minimum `struct_size` of `gmc_demonstration_options`: its first published layout ended
/// at `max_surface_points`; `surface_spacing` came after it.
const DEMONSTRATION_OPTIONS_MINIMUM_SIZE: usize =
    first_layout_size!(gmc_demonstration_options, max_surface_points);

/// The minimum `struct_size` of `gmc_demonstration_statistics` (its only layout so far).
const DEMONSTRATION_STATISTICS_MINIMUM_SIZE: usize =
    first_layout_size!(gmc_demonstration_statistics, evaluating_seconds);

/// A demonstrated grasp.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_demonstration {
    /// The grasp, gripper frame in the object frame.
    pub pose: gmc_pose,
    /// Its quality ε.
    pub quality: f64,
    /// The surface point it was searched from (object frame).
    pub surface_point: [f64; 3],
}

/// What a demonstration search did, written by `gmc_demonstrate_with_progress`; set
/// `struct_size` to `sizeof(gmc_demonstration_statistics)` first.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gmc_demonstration_statistics {
    /// Set by the caller: `sizeof(gmc_demonstration_statistics)`.
    pub struct_size: u32,
    /// Surface points the search goes through, all levels together.
    pub surface_points: usize,
    /// Their spacing at the finest level (metres): `surface_spacing`, or coarser on a surface
    /// that would need more than 65536 points.
    pub spacing: f64,
    /// Surface points whose grid was evaluated.
    pub searched: usize,
    /// Surface points passed over, within `min_separation` of a demonstration's surface point.
    pub skipped: usize,
    /// Searched points with no valid grasp in their grid.
    pub without_valid_grasp: usize,
    /// Searched points whose best valid grasp was within `min_separation` of a demonstration.
    pub too_close: usize,
    /// Evaluations by verdict: valid.
    pub evaluations_valid: u64,
    /// ... the open gripper collided.
    pub evaluations_collision: u64,
    /// ... a finger closed without touching.
    pub evaluations_no_contact: u64,
    /// ... contacts without force closure.
    pub evaluations_no_force_closure: u64,
    /// ... Qhull could not score the contacts (taken as invalid).
    pub evaluations_unscored: u64,
    /// Every evaluation made: the sum of the counts by verdict.
    pub evaluations: u64,
    /// Whether every surface point was gone through.
    pub exhausted: bool,
    /// Seconds the search took.
    pub elapsed_seconds: f64,
    /// Of those, seconds inside the evaluator.
    pub evaluating_seconds: f64,
}

/// Where a demonstration search is; passed to the progress callback of
/// `gmc_demonstrate_with_progress` after every evaluation and every surface point passed over.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_demonstration_progress {
    /// `sizeof(gmc_demonstration_progress)` of the library: fields beyond the caller's header
    /// are newer ones.
    pub struct_size: u32,
    /// Demonstrations found so far.
    pub found: usize,
    /// Demonstrations asked for.
    pub count: usize,
    /// Surface points searched or passed over so far, of `surface_points`.
    pub surface_points_done: usize,
    /// Surface points the search goes through when it finds too few.
    pub surface_points: usize,
    /// Evaluations made so far.
    pub evaluations: u64,
}

/// The progress callback of `gmc_demonstrate_with_progress`, with the convention of
/// `gmc_learner_progress_fn`: called with the caller's `user_data` on the calling thread;
/// return 0 to go on, anything else to stop (`GMC_STATUS_CANCELLED`). `progress` is valid
/// during the call only; the callback must not call into the same evaluator, and C++ must not
/// throw out of it.
pub type gmc_demonstration_progress_fn =
    Option<unsafe extern "C" fn(user_data: *mut c_void, progress: *const gmc_demonstration_progress) -> i32>;

/// Fills `options` with the defaults of `gmc_demonstrate`: 5 demonstrations 2 cm apart, seed
/// 0, the gripper's approach axis (all zero), tilts up to 40° in 2 rings of 6, 8 rolls, the
/// gripper's depth range (NaN) in 5 steps, surface points down to 5 mm apart, searched until
/// the surface is exhausted.
///
/// `size` is the caller's `sizeof(gmc_demonstration_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_demonstration_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `options`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `options` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_demonstration_options_default_sized(
    options: *mut gmc_demonstration_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                options,
                gmc_demonstration_options::default(),
                size,
                DEMONSTRATION_OPTIONS_MINIMUM_SIZE,
                "options",
            )
        }
    })
}

/// Makes demonstrations as the paper does in simulation: from surface points of `object`,
/// spread over it coarse to fine, the valid grasp of highest ε over approach directions,
/// rolls and depths, judged by `evaluator`. `gmc_demonstrate_with_progress` without
/// statistics or progress.
///
/// Writes the demonstrations into `out` and their number into `*out_count`. Deterministic for
/// a given seed. Returns `GMC_STATUS_INCOMPLETE` when the surface is exhausted (or
/// `max_surface_points` searched) with fewer than `options->count` found: those found are
/// written all the same, and the message gives the verdicts of the evaluations and what
/// became of the surface points. Fails before any evaluation with `GMC_STATUS_NULL_POINTER`,
/// `GMC_STATUS_INVALID_ARGUMENT` (an option out of its domain) or
/// `GMC_STATUS_BUFFER_TOO_SMALL`, and with the evaluator's status when an evaluation fails
/// (nothing written then).
///
/// An exception to the array rule: the search is costly and its count is asked for, so
/// the room is checked before it, not after. `capacity` must hold `options->count`; a smaller
/// one is `GMC_STATUS_BUFFER_TOO_SMALL` before any evaluation, with nothing written, not even
/// `*out_count`.
///
/// # Safety
/// `evaluator` and `object` are NULL or live handles; `options` NULL or filled; `out` valid
/// for `capacity` demonstrations; `out_count` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_demonstrate(
    evaluator: *const gmc_evaluator,
    object: *const gmc_object,
    options: *const gmc_demonstration_options,
    out: *mut gmc_demonstration,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    // SAFETY: per the contract, which is that of `gmc_demonstrate_with_progress` without
    // statistics or progress.
    unsafe {
        gmc_demonstrate_with_progress(
            evaluator,
            object,
            options,
            out,
            capacity,
            out_count,
            std::ptr::null_mut(),
            None,
            std::ptr::null_mut(),
        )
    }
}

/// `gmc_demonstrate`, writing what the search did into `*statistics` (NULL: not wanted) and
/// calling `progress(user_data, ...)` (NULL: none) after every evaluation and every surface
/// point passed over.
///
/// The demonstrations found, `*out_count` and `*statistics` are written on `GMC_STATUS_OK`,
/// on `GMC_STATUS_INCOMPLETE` (fewer found than asked, see `gmc_demonstrate`) and on
/// `GMC_STATUS_CANCELLED` (`progress` returned nonzero: the search stopped there). Fails
/// besides as `gmc_demonstrate` does, and with `GMC_STATUS_INVALID_ARGUMENT` for a
/// `statistics->struct_size` below the first version's.
///
/// # Safety
/// As `gmc_demonstrate`; `statistics` NULL or valid for its `struct_size` bytes; `progress`
/// honours `gmc_demonstration_progress_fn`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_demonstrate_with_progress(
    evaluator: *const gmc_evaluator,
    object: *const gmc_object,
    options: *const gmc_demonstration_options,
    out: *mut gmc_demonstration,
    capacity: usize,
    out_count: *mut usize,
    statistics: *mut gmc_demonstration_statistics,
    progress: gmc_demonstration_progress_fn,
    user_data: *mut c_void,
) -> gmc_status {
    ffi_guard!({
        let out_count = Output::new(out_count, "out_count")?;
        if out.is_null() && capacity > 0 {
            return Err(FfiError::null_pointer("out"));
        }
        // SAFETY: per the contract.
        let (handle, object) = unsafe {
            (
                gmc_evaluator::borrow(evaluator, "evaluator")?,
                gmc_object::borrow(object, "object")?,
            )
        };
        // SAFETY: per the contract.
        let statistics =
            unsafe { SizedOutput::new(statistics, DEMONSTRATION_STATISTICS_MINIMUM_SIZE, "statistics") }?;
        // SAFETY: per the contract.
        let raw = unsafe { read_options(options, DEMONSTRATION_OPTIONS_MINIMUM_SIZE) }?;
        let (options, seed) = demonstration_options(&raw)?;
        if capacity < options.count {
            return Err(FfiError::buffer_too_small(
                "out",
                capacity,
                options.count,
                "demonstrations (options.count)",
            ));
        }
        let mut stopped_with = 0;
        let searched = demonstrate_with_progress(
            handle.evaluator.as_ref(),
            object,
            &options,
            &mut ChaCha8Rng::seed_from_u64(seed),
            |report| {
                let Some(progress) = progress else {
                    return ControlFlow::Continue(());
                };
                let report = gmc_demonstration_progress {
                    struct_size: size_of::<gmc_demonstration_progress>() as u32,
                    found: report.found,
                    count: report.count,
                    surface_points_done: report.surface_points_done,
                    surface_points: report.surface_points,
                    evaluations: report.evaluations,
                };
                // SAFETY: the caller's contract for `progress`; `report` lives across the call.
                stopped_with = unsafe { progress(user_data, &report) };
                if stopped_with == 0 {
                    ControlFlow::Continue(())
                } else {
                    ControlFlow::Break(())
                }
            },
        );
        let (found, stats, ending) = match searched {
            Ok(outcome) => (outcome.demonstrations, outcome.stats, Ok(())),
            Err(error) => {
                let message = error.to_string();
                match error {
                    DemonstrationError::TooFew { found, stats, .. } => {
                        let status = gmc_status::Incomplete;
                        (found, *stats, Err(FfiError { status, message }))
                    }
                    DemonstrationError::Cancelled { found, stats } => {
                        let message = format!("the progress callback returned {stopped_with}: {message}");
                        let status = gmc_status::Cancelled;
                        (found, *stats, Err(FfiError { status, message }))
                    }
                    DemonstrationError::Evaluate(error) => return Err(evaluate_error(error)),
                    DemonstrationError::InvalidOptions(reason) => {
                        return Err(FfiError::invalid_argument("options", reason));
                    }
                }
            }
        };
        for (index, demo) in found.iter().enumerate() {
            let demonstration = gmc_demonstration {
                pose: demo.pose.into(),
                quality: demo.quality,
                surface_point: demo.surface_point.into(),
            };
            // SAFETY: index < found.len() <= options.count <= capacity, valid per the contract.
            unsafe { out.add(index).write(demonstration) };
        }
        // SAFETY: per the contract.
        unsafe { out_count.write(found.len()) };
        if let Some(statistics) = statistics {
            statistics.write(&c_demonstration_statistics(&stats));
        }
        ending
    })
}

/// The Rust options and the seed of the C options.
fn demonstration_options(raw: &gmc_demonstration_options) -> Result<(DemonstrationOptions, u64), FfiError> {
    let axis = Vector3::from(raw.approach_axis);
    let approach_axis = if axis == Vector3::zeros() {
        None
    } else {
        Some(
            Unit::try_new(axis, 1e-9)
                .filter(|_| axis.iter().all(|v| v.is_finite()))
                .ok_or_else(|| {
                    FfiError::invalid_argument(
                        "options.approach_axis",
                        "must be finite and non-zero, or all zero for the gripper's",
                    )
                })?,
        )
    };
    let depth_range = match (raw.min_depth.is_nan(), raw.max_depth.is_nan()) {
        (true, true) => None,
        (false, false) => Some((raw.min_depth, raw.max_depth)),
        _ => {
            return Err(FfiError::invalid_argument(
                "options.min_depth, options.max_depth",
                "must be both NaN (the gripper's depth range) or both numbers",
            ));
        }
    };
    let options = DemonstrationOptions {
        count: raw.count,
        approach_axis,
        max_tilt: raw.max_tilt,
        tilt_rings: raw.tilt_rings as usize,
        ring_directions: raw.ring_directions as usize,
        rolls: raw.rolls as usize,
        depth_range,
        depth_steps: raw.depth_steps as usize,
        min_separation: raw.min_separation,
        surface_spacing: raw.surface_spacing,
        max_surface_points: (raw.max_surface_points > 0).then_some(raw.max_surface_points),
    };
    Ok((options, raw.seed))
}

fn c_demonstration_statistics(stats: &DemonstrationStats) -> gmc_demonstration_statistics {
    gmc_demonstration_statistics {
        struct_size: size_of::<gmc_demonstration_statistics>() as u32,
        surface_points: stats.surface_points,
        spacing: stats.spacing,
        searched: stats.searched,
        skipped: stats.skipped,
        without_valid_grasp: stats.without_valid_grasp,
        too_close: stats.too_close,
        evaluations_valid: stats.evaluations.valid,
        evaluations_collision: stats.evaluations.collision,
        evaluations_no_contact: stats.evaluations.no_contact,
        evaluations_no_force_closure: stats.evaluations.no_force_closure,
        evaluations_unscored: stats.evaluations.unscored,
        evaluations: stats.evaluations.total(),
        exhausted: stats.exhausted,
        elapsed_seconds: stats.elapsed.as_secs_f64(),
        evaluating_seconds: stats.evaluating_time.as_secs_f64(),
    }
}

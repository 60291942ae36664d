//! The bundled parallel-jaw gripper: a URDF of boxes, and the names and values a grasp spec
//! needs to use it.

use std::path::Path;

use crate::gripper::{Gripper, GripperError, GripperModel, UrdfOptions};

/// The bundled parallel-jaw gripper's URDF (only box geometry: no mesh files needed).
///
/// Links and frames (metres; all frames parallel to the palm's):
/// - `palm`, the root: origin at the centre of the mounting face, +z the approach axis
///   (from the palm towards the fingertips), fingers closing along ±y; a box
///   0.08 × 0.12 × 0.05 spanning z ∈ [0, 0.05].
/// - `gripper_frame`: fixed at (0, 0, 0.085) in `palm`, midway between the pads' centres; the
///   frame a grasp pose places ([`PARALLEL_JAW_GRIPPER_FRAME`]).
/// - `left_finger` (+y) and `right_finger` (−y): boxes 0.02 × 0.01 × 0.05 over z ∈ [0.05, 0.10],
///   each carrying a pad (`left_pad`, `right_pad`, fixed joints): a box 0.02 × 0.002 × 0.03 on
///   the inner face at the tip, z ∈ [0.07, 0.10].
///
/// Joints: `left_finger_joint`, prismatic along +y ([`PARALLEL_JAW_FINGER_JOINT`]), and
/// `right_finger_joint`, prismatic along −y, a `mimic` of it with multiplier 1 and offset 0.
/// The joint value q is the distance from the centre plane y = 0 to each pad's contact face,
/// so the pads are 2q apart: open at q = [`PARALLEL_JAW_OPEN`] (0.085 m between the pads),
/// closed at q = [`PARALLEL_JAW_CLOSED`] (pads touching); the joint limits are [0, 0.0425].
pub const PARALLEL_JAW_URDF: &str = include_str!("parallel_jaw.urdf");

/// The link of [`PARALLEL_JAW_URDF`] whose frame a grasp pose places.
pub const PARALLEL_JAW_GRIPPER_FRAME: &str = "gripper_frame";

/// The closing joint of [`PARALLEL_JAW_URDF`] (the other finger mimics it).
pub const PARALLEL_JAW_FINGER_JOINT: &str = "left_finger_joint";

/// The finger joint's value when the gripper is fully open: 0.085 m between the pads.
pub const PARALLEL_JAW_OPEN: f64 = 0.0425;

/// The finger joint's value when the gripper is closed: the pads touch.
pub const PARALLEL_JAW_CLOSED: f64 = 0.0;

/// The bundled parallel-jaw gripper ([`PARALLEL_JAW_URDF`]) with its default grasp spec.
pub fn parallel_jaw_gripper() -> Result<Gripper, GripperError> {
    let source = "parallel_jaw.urdf";
    let model =
        GripperModel::from_urdf_str(PARALLEL_JAW_URDF, source, Path::new("."), &UrdfOptions::default())?;
    Gripper::new(model, None, source)
}

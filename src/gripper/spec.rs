//! The grasp spec of a gripper: which link is the gripper frame, the approach axis, and the
//! fingers — groups of joints that close together from an open to a closed value.
//!
//! A spec comes from [`GraspSpec::parallel_jaw_default`] (prismatic parallel-jaw grippers),
//! from code, or from a small TOML sidecar file:
//!
//! ```toml
//! frame_link = "fr3_hand_tcp"
//! approach_axis = [0.0, 0.0, 1.0]
//!
//! [[finger]]
//! name = "left"
//! joints = [{ joint = "fr3_finger_joint1", open = 0.04, closed = 0.0 }]
//!
//! [[finger]]
//! name = "right"
//! joints = [{ joint = "fr3_finger_joint2", open = 0.04, closed = 0.0 }]
//! ```
//!
//! Each finger closes on its own (the object stays put, as in GraspIt!'s autoGrasp): a joint
//! listed in a finger ignores its URDF `mimic`. A mimic joint listed in no finger follows its
//! leader; any other joint stays at 0 clamped into its limits.

use std::path::Path;

use nalgebra::Vector3;
use serde::Deserialize;

use super::error::{GripperError, GripperErrorKind};
use super::model::{GripperModel, JointKind};

/// One joint of a finger with its value when the gripper is open and when fully closed.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClosingJoint {
    /// The URDF joint name.
    pub joint: String,
    /// The value with the gripper open (metres or radians).
    pub open: f64,
    /// The value with the finger fully closed.
    pub closed: f64,
}

/// A finger: joints that move together, linearly from their open to their closed values.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FingerSpec {
    /// A name for messages and results.
    pub name: String,
    /// The joints it moves.
    pub joints: Vec<ClosingJoint>,
}

/// How a gripper grasps: its frame, its approach axis and its fingers.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    /// The link whose frame is the gripper frame (grasp poses place this frame).
    pub frame_link: String,
    /// The approach direction in the gripper frame (towards the object), unit length.
    #[serde(default = "default_approach")]
    pub approach_axis: [f64; 3],
    /// The fingers, each closed independently.
    #[serde(rename = "finger")]
    pub fingers: Vec<FingerSpec>,
}

fn default_approach() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

/// Link names taken for the gripper frame by the default spec, in order of preference: the
/// first link whose name contains one of them.
const FRAME_NAME_HINTS: [&str; 5] = ["tcp", "grasp", "tool", "endpoint", "gripper_frame"];

impl GraspSpec {
    /// The spec of a prismatic parallel-jaw gripper: every movable joint prismatic, each one a
    /// finger of its own, open at the limit that puts its link farther from the other fingers,
    /// closed at the other limit. The frame is the first link named like a TCP (`tcp`, `grasp`,
    /// `tool`, `endpoint`, `gripper_frame`), else the root link; the approach axis is +z.
    pub fn parallel_jaw_default(model: &GripperModel, source: &str) -> Result<GraspSpec, GripperError> {
        let bad = |reason: String| GripperError::new(source, "grasp spec", GripperErrorKind::BadSpec(reason));
        let movable: Vec<usize> = (0..model.joints().len())
            .filter(|j| model.joints()[*j].is_movable())
            .collect();
        if let Some(other) = movable
            .iter()
            .find(|j| model.joints()[**j].kind != JointKind::Prismatic)
        {
            return Err(bad(format!(
                "no default spec: joint `{}` is not prismatic; give a spec (options or a sidecar file)",
                model.joints()[*other].name
            )));
        }
        if movable.len() < 2 {
            return Err(bad(format!(
                "no default spec: a parallel-jaw gripper needs two prismatic joints, this one has {}",
                movable.len()
            )));
        }
        // The joint values at the middle of every range, and the link of each finger there.
        let middle: Vec<f64> = model
            .joints()
            .iter()
            .map(|joint| {
                if joint.is_movable() {
                    0.5 * (joint.limits.0 + joint.limits.1)
                } else {
                    0.0
                }
            })
            .collect();
        let poses = model.link_poses(&middle);
        let centre = movable
            .iter()
            .map(|j| poses[model.joints()[*j].child].position())
            .sum::<Vector3<f64>>()
            / movable.len() as f64;
        let fingers = movable
            .iter()
            .map(|&index| {
                let joint = &model.joints()[index];
                let distance_at = |value: f64| {
                    let mut values = middle.clone();
                    values[index] = value;
                    (model.link_poses(&values)[joint.child].position() - centre).norm()
                };
                let (lower, upper) = joint.limits;
                if !(lower.is_finite() && upper.is_finite() && lower < upper) {
                    return Err(bad(format!(
                        "joint `{}` needs finite limits lower < upper",
                        joint.name
                    )));
                }
                let (open, closed) = if distance_at(upper) >= distance_at(lower) {
                    (upper, lower)
                } else {
                    (lower, upper)
                };
                Ok(FingerSpec {
                    name: model.links()[joint.child].name.clone(),
                    joints: vec![ClosingJoint {
                        joint: joint.name.clone(),
                        open,
                        closed,
                    }],
                })
            })
            .collect::<Result<Vec<_>, _>>()?;
        let frame_link = FRAME_NAME_HINTS
            .iter()
            .find_map(|hint| model.links().iter().find(|link| link.name.contains(hint)))
            .unwrap_or(&model.links()[model.root()])
            .name
            .clone();
        Ok(GraspSpec {
            frame_link,
            approach_axis: default_approach(),
            fingers,
        })
    }

    /// Reads a spec from TOML text (see the module documentation); `source` names it in errors.
    pub fn from_toml_str(text: &str, source: &str) -> Result<GraspSpec, GripperError> {
        toml::from_str(text).map_err(|error| {
            GripperError::new(
                source,
                "",
                GripperErrorKind::Malformed(error.message().to_owned()),
            )
        })
    }

    /// Reads a spec from a TOML sidecar file.
    pub fn from_toml_file(path: &Path) -> Result<GraspSpec, GripperError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|error| GripperError::new(&source, "", GripperErrorKind::Io(error)))?;
        Self::from_toml_str(&text, &source)
    }
}

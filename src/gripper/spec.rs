//! The grasp spec of a gripper: which link is the gripper frame, the approach axis, and the
//! fingers — groups of joints that close together from an open to a closed value.
//!
//! A spec is inferred from the URDF ([`GraspSpec::infer`], used whenever no spec is given),
//! written in code, or read from a small TOML sidecar file (`graspmc inspect gripper
//! --write-spec` writes the inferred one, to edit):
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
//! `frame_origin = { xyz = [x, y, z], rpy = [roll, pitch, yaw] }` (optional, as a URDF
//! `<origin>`) places the gripper frame relative to `frame_link`, for grippers without a link
//! where a grasp frame belongs.
//!
//! Each finger closes on its own (the object stays put, as in GraspIt!'s autoGrasp): a joint
//! listed in a finger ignores its URDF `mimic`. A mimic joint listed in no finger follows its
//! leader; any other joint stays at 0 clamped into its limits.

use std::path::Path;
use std::sync::Arc;

use nalgebra::{UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::error::{GripperError, GripperErrorKind};
use crate::pose::Pose;

/// One joint of a finger with its value when the gripper is open and when fully closed.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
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
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FingerSpec {
    /// A name for messages and results.
    pub name: String,
    /// The joints it moves.
    pub joints: Vec<ClosingJoint>,
}

/// The gripper frame relative to the frame link: a translation (metres) and fixed-axis roll,
/// pitch and yaw (radians), as a URDF `<origin>`. Zero by default: the link's own frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FrameOrigin {
    /// Translation in the frame link's frame.
    #[serde(default)]
    pub xyz: [f64; 3],
    /// Roll, pitch, yaw.
    #[serde(default)]
    pub rpy: [f64; 3],
}

impl FrameOrigin {
    /// The pose it describes, `None` when a value is not finite.
    pub fn pose(&self) -> Option<Pose> {
        let [x, y, z] = self.xyz;
        let [roll, pitch, yaw] = self.rpy;
        [x, y, z, roll, pitch, yaw]
            .iter()
            .all(|v| v.is_finite())
            .then(|| {
                Pose::new(
                    Vector3::new(x, y, z),
                    UnitQuaternion::from_euler_angles(roll, pitch, yaw),
                )
            })
    }

    fn is_zero(&self) -> bool {
        *self == FrameOrigin::default()
    }
}

/// How a gripper grasps: its frame, its approach axis and its fingers.
#[derive(Clone, Debug, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSpec {
    /// The link whose frame (moved by `frame_origin`) is the gripper frame: grasp poses place
    /// this frame.
    pub frame_link: String,
    /// The gripper frame in the frame link's frame.
    #[serde(default, skip_serializing_if = "FrameOrigin::is_zero")]
    pub frame_origin: FrameOrigin,
    /// The approach direction in the gripper frame (towards the object), unit length.
    #[serde(default = "default_approach")]
    pub approach_axis: [f64; 3],
    /// The fingers, each closed independently.
    #[serde(rename = "finger")]
    pub fingers: Vec<FingerSpec>,
    /// Where the spec was read from, for messages; not part of its value.
    #[serde(skip)]
    pub(crate) origin: SpecOrigin,
}

fn default_approach() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}

/// The file a spec was read from and the lines of its fingers and their joints, so that a
/// spec that does not fit its gripper is reported where it was written. Always equal to any
/// other: it says where a spec came from, not what it is.
#[derive(Clone, Debug, Default)]
pub(crate) struct SpecOrigin(Option<Arc<SpecLines>>);

#[derive(Debug)]
struct SpecLines {
    file: String,
    /// Per finger, the line of its table and the line of each of its joints (1-based).
    fingers: Vec<(usize, Vec<usize>)>,
}

impl PartialEq for SpecOrigin {
    fn eq(&self, _: &SpecOrigin) -> bool {
        true
    }
}

/// A part of a spec that an error is about.
#[derive(Clone, Copy, Debug)]
pub(crate) enum SpecPart {
    /// The spec as a whole (its frame, its axis, its finger list).
    Whole,
    /// One finger.
    Finger(usize),
    /// One joint of a finger.
    Joint(usize, usize),
}

impl GraspSpec {
    /// A spec with the gripper frame at `frame_link`'s own frame.
    pub fn new(
        frame_link: impl Into<String>,
        approach_axis: [f64; 3],
        fingers: Vec<FingerSpec>,
    ) -> GraspSpec {
        GraspSpec {
            frame_link: frame_link.into(),
            frame_origin: FrameOrigin::default(),
            approach_axis,
            fingers,
            origin: SpecOrigin::default(),
        }
    }

    /// Reads a spec from TOML text (see the module documentation); `source` names it in errors,
    /// which give the line.
    pub fn from_toml_str(text: &str, source: &str) -> Result<GraspSpec, GripperError> {
        let line_of = |offset: usize| text[..offset.min(text.len())].matches('\n').count() + 1;
        let malformed = |error: toml::de::Error| {
            let element = error
                .span()
                .map(|span| format!("line {}", line_of(span.start)))
                .unwrap_or_default();
            GripperError::new(
                source,
                element,
                GripperErrorKind::Malformed(error.message().trim_end().to_owned()),
            )
        };
        let mut spec: GraspSpec = toml::from_str(text).map_err(malformed)?;
        let located: LocatedSpec = toml::from_str(text).map_err(malformed)?;
        let fingers = located
            .finger
            .iter()
            .map(|finger| {
                let joints = finger
                    .get_ref()
                    .joints
                    .iter()
                    .map(|j| line_of(j.span().start))
                    .collect();
                (line_of(finger.span().start), joints)
            })
            .collect();
        spec.origin = SpecOrigin(Some(Arc::new(SpecLines {
            file: source.to_owned(),
            fingers,
        })));
        Ok(spec)
    }

    /// Reads a spec from a TOML sidecar file.
    pub fn from_toml_file(path: &Path) -> Result<GraspSpec, GripperError> {
        let source = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|error| GripperError::new(&source, "", GripperErrorKind::Io(error)))?;
        Self::from_toml_str(&text, &source)
    }

    /// The spec as TOML text that [`GraspSpec::from_toml_str`] reads back to an equal spec.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a grasp spec is plain TOML data")
    }

    /// The error that `part` of this spec does not fit its gripper: located in the spec's file
    /// (and line) when it was read from one, else in `gripper_source` (the URDF).
    pub(crate) fn error(&self, gripper_source: &str, part: SpecPart, reason: String) -> GripperError {
        let finger_name = |finger: usize| {
            self.fingers
                .get(finger)
                .map_or(String::new(), |f| format!("finger `{}`", f.name))
        };
        let described = match part {
            SpecPart::Whole => String::new(),
            SpecPart::Finger(finger) | SpecPart::Joint(finger, _) => finger_name(finger),
        };
        let kind = GripperErrorKind::BadSpec(reason);
        match &self.origin.0 {
            Some(lines) => {
                let line = match part {
                    SpecPart::Whole => None,
                    SpecPart::Finger(finger) => lines.fingers.get(finger).map(|f| f.0),
                    SpecPart::Joint(finger, joint) => lines
                        .fingers
                        .get(finger)
                        .and_then(|f| f.1.get(joint).or(Some(&f.0)).copied()),
                };
                let element = match line {
                    Some(line) if described.is_empty() => format!("line {line}"),
                    Some(line) => format!("line {line}, {described}"),
                    None => described,
                };
                GripperError::new(&lines.file, element, kind)
            }
            None if described.is_empty() => GripperError::new(gripper_source, "grasp spec", kind),
            None => GripperError::new(gripper_source, format!("grasp spec, {described}"), kind),
        }
    }
}

/// The spec's fingers and joints with their places in the text.
#[derive(Deserialize)]
struct LocatedSpec {
    #[serde(default)]
    finger: Vec<toml::Spanned<LocatedFinger>>,
}

#[derive(Deserialize)]
struct LocatedFinger {
    #[serde(default)]
    joints: Vec<toml::Spanned<toml::Value>>,
}

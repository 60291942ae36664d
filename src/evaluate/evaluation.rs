//! What evaluating a grasp gives, and the trait every evaluator implements.

use std::fmt;

use nalgebra::{Unit, Vector3};

use crate::gripper::{ApproachReach, Gripper};
use crate::pose::Pose;
use crate::quality::{Contact, GwsError};

/// The verdict on one grasp pose.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GraspStatus {
    /// The fingers closed onto the object in force closure: ε > 0.
    Valid,
    /// The opened gripper at the pose already collides with the object.
    Collision,
    /// Some finger closed without touching the object, or fewer than two contacts formed.
    NoContact,
    /// Contacts formed but they do not hold the object: ε = 0.
    NoForceClosure,
}

/// The result of evaluating one grasp pose.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspEvaluation {
    /// The verdict.
    pub status: GraspStatus,
    /// The grasp quality ε (0 unless [`GraspStatus::Valid`]); the learner's target density.
    pub quality: f64,
    /// The contacts, in the object frame, with normals pointing into the object. Empty for a
    /// quality callback, which reports none.
    pub contacts: Vec<Contact>,
    /// The joint values where the fingers stopped, one per joint of the gripper model (empty
    /// when the evaluator has no gripper model).
    pub joint_values: Vec<f64>,
}

impl GraspEvaluation {
    /// An evaluation with a quality: [`GraspStatus::Valid`] when it is positive, else
    /// [`GraspStatus::NoForceClosure`].
    pub fn scored(quality: f64, contacts: Vec<Contact>, joint_values: Vec<f64>) -> Self {
        let status = if quality > 0.0 {
            GraspStatus::Valid
        } else {
            GraspStatus::NoForceClosure
        };
        Self {
            status,
            quality,
            contacts,
            joint_values,
        }
    }

    /// An evaluation that ended before any quality was computed.
    pub fn rejected(status: GraspStatus, joint_values: Vec<f64>) -> Self {
        Self {
            status,
            quality: 0.0,
            contacts: Vec::new(),
            joint_values,
        }
    }
}

/// A failure to evaluate (not a bad grasp: that is a [`GraspStatus`]).
#[derive(Debug)]
pub enum EvaluateError {
    /// The pose is not finite.
    InvalidPose(String),
    /// Evaluator options out of their domain.
    InvalidOptions(String),
    /// The quality computation failed (for example a Qhull precision error).
    Quality(GwsError),
    /// A geometric query is not supported for a pair of shapes.
    Geometry(String),
    /// A caller's callback returned this nonzero code.
    CallbackFailed(i32),
    /// A caller's callback returned an unusable value.
    CallbackInvalid(String),
}

impl fmt::Display for EvaluateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvaluateError::InvalidPose(reason) => write!(f, "invalid grasp pose: {reason}"),
            EvaluateError::InvalidOptions(reason) => write!(f, "invalid evaluator options: {reason}"),
            EvaluateError::Quality(error) => write!(f, "grasp wrench space: {error}"),
            EvaluateError::Geometry(reason) => write!(f, "geometric query failed: {reason}"),
            EvaluateError::CallbackFailed(code) => write!(f, "the evaluation callback returned {code}"),
            EvaluateError::CallbackInvalid(reason) => write!(f, "the evaluation callback {reason}"),
        }
    }
}

impl std::error::Error for EvaluateError {}

impl From<GwsError> for EvaluateError {
    fn from(error: GwsError) -> Self {
        EvaluateError::Quality(error)
    }
}

/// Anything that can judge a grasp pose (the gripper frame in the object frame): the built-in
/// parry evaluator, a caller's contact callback, a caller's quality callback.
///
/// Implementations are `Send + Sync`: the learner and the experiment share one evaluator
/// between threads. Evaluators that wrap a thread-unsafe simulator serialise calls inside.
pub trait GraspEvaluator: Send + Sync {
    /// Evaluates the grasp `grasp` (`T_object_gripper`).
    fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError>;

    /// The direction in the gripper frame along which the gripper approaches an object, when
    /// the evaluator knows its gripper; the demonstration search aligns it with its approach
    /// directions.
    fn approach_axis(&self) -> Option<Unit<Vector3<f64>>> {
        None
    }

    /// How far the evaluator's open gripper reaches along its approach axis, when it knows its
    /// gripper; the demonstration search derives its depths from it.
    fn approach_reach(&self) -> Option<ApproachReach> {
        None
    }

    /// The gripper the evaluator grasps with, when it knows it; the default learner's
    /// exploration takes the gripper's symmetries from it.
    fn gripper(&self) -> Option<&Gripper> {
        None
    }
}

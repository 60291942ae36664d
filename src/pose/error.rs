//! Why a pose could not be built from raw numbers.

use std::fmt;

/// A set of numbers that does not describe a rigid transform.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseError {
    /// A component is NaN or infinite; `what` names the part (`position`, `orientation`, ...).
    NonFinite {
        /// The offending part of the input.
        what: &'static str,
    },
    /// A quaternion whose norm is off 1 by more than [`crate::pose::UNIT_TOLERANCE`].
    NotUnitQuaternion {
        /// The offending part of the input.
        what: &'static str,
        /// The norm that was found.
        norm: f64,
    },
    /// A matrix or dual quaternion that is not a proper rigid transform.
    NotRigid {
        /// What is wrong with it, in words.
        reason: String,
    },
}

impl fmt::Display for PoseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PoseError::NonFinite { what } => write!(f, "{what} has a NaN or infinite component"),
            PoseError::NotUnitQuaternion { what, norm } => write!(
                f,
                "{what} is not a unit quaternion: its norm is {norm}, off 1 by more than {}",
                crate::pose::UNIT_TOLERANCE
            ),
            PoseError::NotRigid { reason } => write!(f, "not a rigid transform: {reason}"),
        }
    }
}

impl std::error::Error for PoseError {}

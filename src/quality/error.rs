//! Why a Grasp Wrench Space evaluation was refused or failed.

use std::fmt;

/// An invalid input to [`evaluate`](super::evaluate) or [`primitive_wrenches`](super::primitive_wrenches),
/// or a failure of the hull engine.
///
/// Every input variant names the offending contact (by its index in the slice) or parameter
/// (by its field name in [`GwsParams`](super::GwsParams)). A grasp that is merely poor — too few
/// wrenches, rank-deficient, not force closure — is never an error: it is an `Ok` result with
/// ε = 0.
#[derive(Clone, Debug, PartialEq)]
pub enum GwsError {
    /// A coordinate of contact `index`'s point is NaN or infinite.
    NonFinitePoint {
        /// Index of the contact in the input slice.
        index: usize,
    },
    /// A coordinate of contact `index`'s normal is NaN or infinite.
    NonFiniteNormal {
        /// Index of the contact in the input slice.
        index: usize,
    },
    /// Contact `index`'s normal is zero or its length differs from 1 by more than
    /// [`NORMAL_TOLERANCE`](super::NORMAL_TOLERANCE).
    NonUnitNormal {
        /// Index of the contact in the input slice.
        index: usize,
        /// The normal's Euclidean length.
        norm: f64,
    },
    /// A parameter is NaN or infinite (a component of it, for `torque_reference`).
    NonFiniteParameter {
        /// The field of [`GwsParams`](super::GwsParams): `"friction"`, `"torque_reference"`,
        /// `"torque_scale"` or `"torsional_friction"`.
        name: &'static str,
    },
    /// The friction coefficient is negative.
    NegativeFriction {
        /// The value given.
        friction: f64,
    },
    /// Friction is positive but the cone has fewer than 3 edges (no cone can be spanned).
    TooFewConeEdges {
        /// The value given.
        cone_edges: u32,
    },
    /// The torque scale ρ is zero or negative.
    NonPositiveTorqueScale {
        /// The value given.
        torque_scale: f64,
    },
    /// The torsional friction length γ_t is negative.
    NegativeTorsionalFriction {
        /// The value given.
        torsional_friction: f64,
    },
    /// The contacts and parameters would generate more than
    /// [`MAX_WRENCHES`](super::MAX_WRENCHES) primitive wrenches.
    TooManyWrenches {
        /// The number of wrenches the input would generate (saturated at `usize::MAX`).
        count: usize,
    },
    /// A wrench of contact `index` is longer than
    /// [`MAX_WRENCH_NORM`](super::MAX_WRENCH_NORM) or not finite: the contact's point is too far
    /// from the torque reference for the torque scale, or the friction is too large.
    WrenchOverflow {
        /// Index of the contact in the input slice.
        index: usize,
    },
    /// Qhull failed (for example a precision error, or it built a hull wider than the accepted
    /// tolerance, see the module `quality::hull`): its error code and the first line of its
    /// message. Only the
    /// [`GwsMethod::Hull`](super::GwsMethod::Hull) computation, or a fallback to it, runs Qhull.
    Hull(String),
}

impl fmt::Display for GwsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinitePoint { index } => write!(f, "contact {index}: point is not finite"),
            Self::NonFiniteNormal { index } => write!(f, "contact {index}: normal is not finite"),
            Self::NonUnitNormal { index, norm } => write!(
                f,
                "contact {index}: normal has length {norm}, expected 1 within {}",
                super::NORMAL_TOLERANCE
            ),
            Self::NonFiniteParameter { name } => write!(f, "{name} is not finite"),
            Self::NegativeFriction { friction } => {
                write!(f, "friction is {friction}, must be >= 0")
            }
            Self::TooFewConeEdges { cone_edges } => {
                write!(f, "cone_edges is {cone_edges}, must be >= 3 when friction > 0")
            }
            Self::NonPositiveTorqueScale { torque_scale } => {
                write!(f, "torque_scale is {torque_scale}, must be > 0")
            }
            Self::NegativeTorsionalFriction { torsional_friction } => {
                write!(f, "torsional_friction is {torsional_friction}, must be >= 0")
            }
            Self::TooManyWrenches { count } => write!(
                f,
                "{count} wrenches requested, at most {} allowed",
                super::MAX_WRENCHES
            ),
            Self::WrenchOverflow { index } => write!(
                f,
                "contact {index}: its wrench is longer than {:e} (the point is too far from \
                 torque_reference for torque_scale, or the friction is too large)",
                super::MAX_WRENCH_NORM
            ),
            Self::Hull(message) => write!(f, "qhull failed: {message}"),
        }
    }
}

impl std::error::Error for GwsError {}

//! Targets: log densities over a state space.

use std::fmt;

/// A target density, as its logarithm (up to an additive constant) with respect to the state
/// space's reference measure.
///
/// `−∞` marks points outside the support (an invalid grasp). A target that cannot be evaluated
/// returns an error; the samplers stop there and keep what they have. A NaN or `+∞` from a
/// target is turned into [`TargetError::InvalidValue`] by the samplers.
///
/// Every closure `Fn(&P) -> f64` is a target.
pub trait LogDensity<P> {
    /// `log π(x)`.
    fn log_density(&self, x: &P) -> Result<f64, TargetError>;
}

impl<P, F: Fn(&P) -> f64> LogDensity<P> for F {
    fn log_density(&self, x: &P) -> Result<f64, TargetError> {
        Ok(self(x))
    }
}

/// Why a target could not give a log density.
#[derive(Clone, Debug, PartialEq)]
pub enum TargetError {
    /// The target returned NaN or `+∞`.
    InvalidValue(f64),
    /// The target reported a failure (for example a callback's nonzero code), in words.
    Failed(String),
}

impl fmt::Display for TargetError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TargetError::InvalidValue(value) => {
                write!(f, "the log density is {value}, which is neither finite nor -inf")
            }
            TargetError::Failed(reason) => f.write_str(reason),
        }
    }
}

impl std::error::Error for TargetError {}

/// Evaluates a target, turning NaN and `+∞` into errors.
pub(crate) fn evaluate<P, T: LogDensity<P> + ?Sized>(target: &T, x: &P) -> Result<f64, TargetError> {
    let value = target.log_density(x)?;
    if value.is_nan() || value == f64::INFINITY {
        return Err(TargetError::InvalidValue(value));
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_plus_infinity_are_errors_minus_infinity_is_not() {
        let target = |x: &f64| *x;
        assert_eq!(evaluate(&target, &1.5), Ok(1.5));
        assert_eq!(evaluate(&target, &f64::NEG_INFINITY), Ok(f64::NEG_INFINITY));
        assert!(matches!(evaluate(&target, &f64::NAN), Err(TargetError::InvalidValue(v)) if v.is_nan()));
        assert_eq!(
            evaluate(&target, &f64::INFINITY),
            Err(TargetError::InvalidValue(f64::INFINITY))
        );
    }
}

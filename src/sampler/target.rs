//! Targets: log densities over a state space, with what else an evaluation found.

use std::convert::Infallible;

/// A target density, as its logarithm (up to an additive constant) with respect to the state
/// space's reference measure, together with an auxiliary value the evaluation yields (for the
/// grasp learner: the grasp's quality ε and verdict) and a typed error.
///
/// `−∞` marks points outside the support (an invalid grasp). A target that cannot be evaluated
/// returns its error; the samplers stop there and keep what they have. A NaN or `+∞` from a
/// target is turned into [`StepError::InvalidValue`](super::StepError::InvalidValue) by the
/// samplers.
///
/// Every closure `Fn(&P) -> f64` is a target with no auxiliary value that never fails.
pub trait LogDensity<P> {
    /// What an evaluation yields besides the log density; kept with each chain state.
    type Aux: Clone;
    /// Why an evaluation failed.
    type Error;

    /// `log π(x)` and the auxiliary value of the evaluation at `x`.
    fn log_density(&self, x: &P) -> Result<(f64, Self::Aux), Self::Error>;
}

/// The auxiliary value of target `T` on points `P`.
pub type AuxOf<P, T> = <T as LogDensity<P>>::Aux;

/// The error of target `T` on points `P`.
pub type ErrorOf<P, T> = <T as LogDensity<P>>::Error;

impl<P, F: Fn(&P) -> f64> LogDensity<P> for F {
    type Aux = ();
    type Error = Infallible;

    fn log_density(&self, x: &P) -> Result<(f64, ()), Infallible> {
        Ok((self(x), ()))
    }
}

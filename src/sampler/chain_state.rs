//! What every sampler carries between steps, and what a local step reports.

use rand::{Rng, RngExt};

use super::{LogDensity, StepError};

/// A chain's position, its log density and the auxiliary value of the evaluation there: the
/// part of the state every sampler shares.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainState<P, A = ()> {
    /// The current point.
    pub point: P,
    /// `log π(point)`, possibly `−∞`.
    pub log_density: f64,
    /// What the target's evaluation at `point` yielded besides the log density.
    pub aux: A,
}

impl<P, A> ChainState<P, A> {
    /// The state at `point`: evaluates the target there, refusing NaN and `+∞`.
    pub fn at<T>(point: P, target: &T) -> Result<Self, StepError<T::Error>>
    where
        T: LogDensity<P, Aux = A> + ?Sized,
    {
        let (log_density, aux) = target.log_density(&point).map_err(StepError::Target)?;
        if log_density.is_nan() || log_density == f64::INFINITY {
            return Err(StepError::InvalidValue(log_density));
        }
        Ok(Self {
            point,
            log_density,
            aux,
        })
    }
}

/// What one local (random-walk or Kameleon) Metropolis–Hastings step did.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalStepInfo<P, A = ()> {
    /// The proposed point with its log density; `None` when the draw left the chart
    /// (`|δ_r| ≥ π`), which is a rejection without a target evaluation.
    pub proposal: Option<ChainState<P, A>>,
    /// `min(1, α)`, 0 for a proposal outside the chart or the support.
    pub acceptance_probability: f64,
    /// Whether the chain moved to the proposal.
    pub accepted: bool,
}

impl<P, A> LocalStepInfo<P, A> {
    /// The info of a draw that left the chart.
    pub(crate) fn outside_chart() -> Self {
        Self {
            proposal: None,
            acceptance_probability: 0.0,
            accepted: false,
        }
    }
}

/// The Metropolis–Hastings test: returns `(accepted, min(1, exp(log_ratio)))`. A NaN ratio
/// (`−∞ − (−∞)`) rejects.
pub(crate) fn metropolis_accept<R: Rng + ?Sized>(log_ratio: f64, rng: &mut R) -> (bool, f64) {
    let probability = if log_ratio.is_nan() {
        0.0
    } else {
        log_ratio.min(0.0).exp()
    };
    let accepted = rng.random::<f64>() < probability;
    (accepted, probability)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nan_and_plus_infinity_are_errors_minus_infinity_is_not() {
        let target = |x: &f64| *x;
        let at = |x: f64| ChainState::at(x, &target).map(|state| state.log_density);
        assert_eq!(at(1.5), Ok(1.5));
        assert_eq!(at(f64::NEG_INFINITY), Ok(f64::NEG_INFINITY));
        assert!(matches!(at(f64::NAN), Err(StepError::InvalidValue(v)) if v.is_nan()));
        assert_eq!(at(f64::INFINITY), Err(StepError::InvalidValue(f64::INFINITY)));
    }
}

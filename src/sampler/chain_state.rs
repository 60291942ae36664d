//! What every sampler carries between steps, and what a local step reports.

use rand::{Rng, RngExt};

use super::target::evaluate;
use super::{LogDensity, TargetError};

/// A chain's position and its log density, the part of the state every sampler shares.
#[derive(Clone, Debug, PartialEq)]
pub struct ChainState<P> {
    /// The current point.
    pub point: P,
    /// `log π(point)`, possibly `−∞`.
    pub log_density: f64,
}

impl<P> ChainState<P> {
    /// The state at `point`: evaluates the target there.
    pub fn at<T: LogDensity<P> + ?Sized>(point: P, target: &T) -> Result<Self, TargetError> {
        let log_density = evaluate(target, &point)?;
        Ok(Self { point, log_density })
    }
}

/// What one local (random-walk or Kameleon) Metropolis–Hastings step did.
#[derive(Clone, Debug, PartialEq)]
pub struct LocalStepInfo<P> {
    /// The proposed point with its log density; `None` when the draw left the chart
    /// (`|δ_r| ≥ π`), which is a rejection without a target evaluation.
    pub proposal: Option<ChainState<P>>,
    /// `min(1, α)`, 0 for a proposal outside the chart or the support.
    pub acceptance_probability: f64,
    /// Whether the chain moved to the proposal.
    pub accepted: bool,
}

impl<P> LocalStepInfo<P> {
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

//! Why a sampler could not be built or could not go on.

use std::fmt;

/// A parameter out of its domain; `parameter` names it as the C options do where they have it.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The parameter's name (`noise`, `dart_radius`, `start`, ...).
    pub parameter: &'static str,
    /// What is wrong with it.
    pub reason: String,
}

impl ParamError {
    pub(crate) fn new(parameter: &'static str, reason: impl Into<String>) -> Self {
        Self {
            parameter,
            reason: reason.into(),
        }
    }
}

impl fmt::Display for ParamError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "parameter `{}`: {}", self.parameter, self.reason)
    }
}

impl std::error::Error for ParamError {}

/// Why one step could not be completed; the state before the step is kept.
#[derive(Clone, Debug, PartialEq)]
pub enum StepError<E> {
    /// The target failed with its own error.
    Target(E),
    /// The target returned this value, NaN or `+∞`, which is no log density.
    InvalidValue(f64),
    /// The Kameleon proposal covariance `R(x)` at the current state is not positive definite
    /// (only possible for extreme `γ` against `ν`).
    ProposalCovariance,
    /// The dart covariances could not be estimated in burn-in: the chain hardly moved in its
    /// first half.
    DartCovariances,
}

impl<E: fmt::Display> fmt::Display for StepError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Target(error) => write!(f, "the target failed: {error}"),
            StepError::InvalidValue(value) => write!(
                f,
                "the target failed: the log density is {value}, which is neither finite nor -inf"
            ),
            StepError::ProposalCovariance => f.write_str(
                "the Kameleon proposal covariance R(x) at the current state is not positive definite",
            ),
            StepError::DartCovariances => f.write_str(
                "the dart covariances could not be estimated: the chain hardly moved in the first half \
                 of burn-in (give dart covariances, or a longer burn-in)",
            ),
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for StepError<E> {}

/// Where in a chain's life something happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// Evaluating the start point, when the sampler is built.
    Start,
    /// During burn-in.
    BurnIn,
    /// After burn-in.
    Sampling,
}

/// An error of the [`Sampler`](super::Sampler) driver; `E` is the target's error.
#[derive(Clone, Debug, PartialEq)]
pub enum SamplerError<E> {
    /// A parameter was out of its domain; nothing was run.
    InvalidParameter(ParamError),
    /// A step failed; the chain keeps the state and the samples it had before that iteration,
    /// and a later `run` retries from there.
    Step {
        /// Burn-in or sampling.
        phase: Phase,
        /// The failing iteration, counted from 1 within its phase (0 for [`Phase::Start`]).
        iteration: u64,
        /// What failed.
        error: StepError<E>,
    },
}

impl<E> From<ParamError> for SamplerError<E> {
    fn from(error: ParamError) -> Self {
        SamplerError::InvalidParameter(error)
    }
}

impl<E: fmt::Display> fmt::Display for SamplerError<E> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SamplerError::InvalidParameter(error) => error.fmt(f),
            SamplerError::Step {
                phase,
                iteration,
                error,
            } => match phase {
                Phase::Start => write!(f, "{error}, at the start point"),
                Phase::BurnIn => write!(f, "{error}, in burn-in iteration {iteration}"),
                Phase::Sampling => write!(f, "{error}, in iteration {iteration} after burn-in"),
            },
        }
    }
}

impl<E: fmt::Debug + fmt::Display> std::error::Error for SamplerError<E> {}

//! Why a sampler could not be built or could not go on.

use std::fmt;

use super::TargetError;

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
pub enum StepError {
    /// The target failed.
    Target(TargetError),
    /// A numerical failure, such as a proposal covariance that is not positive definite at the
    /// current state or dart covariances that could not be estimated.
    Numerical(String),
}

impl From<TargetError> for StepError {
    fn from(error: TargetError) -> Self {
        StepError::Target(error)
    }
}

impl fmt::Display for StepError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            StepError::Target(error) => write!(f, "the target failed: {error}"),
            StepError::Numerical(reason) => f.write_str(reason),
        }
    }
}

impl std::error::Error for StepError {}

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

/// An error of the [`Sampler`](super::Sampler) driver.
#[derive(Clone, Debug, PartialEq)]
pub enum SamplerError {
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
        error: StepError,
    },
}

impl From<ParamError> for SamplerError {
    fn from(error: ParamError) -> Self {
        SamplerError::InvalidParameter(error)
    }
}

impl fmt::Display for SamplerError {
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

impl std::error::Error for SamplerError {}

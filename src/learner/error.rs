//! Why a learner could not be built or could not go on.

use std::fmt;

use crate::evaluate::EvaluateError;
use crate::sampler::{ParamError, Phase, SamplerError};

/// An error of the [`Learner`](super::Learner) or of drawing a [`RoughSketch`](super::RoughSketch).
#[derive(Debug)]
pub enum LearnerError {
    /// An option out of its domain; nothing was run.
    InvalidOption(ParamError),
    /// No demonstrations were given, or one is not a finite pose.
    InvalidDemonstrations(String),
    /// The evaluator failed (for example a caller's callback returned an error code). The
    /// learner keeps its chain and grasps so far and can be run on.
    Evaluate {
        /// Where: drawing the sketch, evaluating the demonstrations ([`Phase::Start`]), burn-in
        /// or sampling.
        phase: Option<Phase>,
        /// The failing iteration within its phase, counted from 1 (0 for the start and the
        /// sketch).
        iteration: u64,
        /// The evaluator's error.
        error: EvaluateError,
    },
    /// The sampler failed for another reason (a numerical failure); the learner can be run on.
    Sampler(SamplerError),
}

impl fmt::Display for LearnerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LearnerError::InvalidOption(error) => write!(f, "learner option {error}"),
            LearnerError::InvalidDemonstrations(reason) => write!(f, "demonstrations: {reason}"),
            LearnerError::Evaluate {
                phase,
                iteration,
                error,
            } => match phase {
                None => write!(f, "{error}, while drawing the rough sketch"),
                Some(Phase::Start) => write!(f, "{error}, evaluating the demonstrations"),
                Some(Phase::BurnIn) => write!(f, "{error}, in burn-in iteration {iteration}"),
                Some(Phase::Sampling) => write!(f, "{error}, in iteration {iteration} after burn-in"),
            },
            LearnerError::Sampler(error) => error.fmt(f),
        }
    }
}

impl std::error::Error for LearnerError {}

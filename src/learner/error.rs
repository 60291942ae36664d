//! Why a learner could not be built or could not go on.

use std::fmt;

use super::FailedEvaluation;
use crate::evaluate::{EvaluateError, EvaluationCounts};
use crate::sampler::{ParamError, Phase, SamplerError, StepError};

/// An error of the [`Learner`](super::Learner) or of drawing a [`RoughSketch`](super::RoughSketch).
#[derive(Debug)]
pub enum LearnerError {
    /// An option out of its domain; nothing was run.
    InvalidOption(ParamError),
    /// No demonstrations were given, or one is not a finite pose.
    InvalidDemonstrations(String),
    /// Every demonstration is an invalid grasp for the evaluator: a chain has nowhere to
    /// start.
    NoValidDemonstration {
        /// The verdicts of the demonstrations' evaluations, one each.
        evaluations: EvaluationCounts,
    },
    /// The progress callback asked to stop while the rough sketch was drawn; nothing was
    /// built.
    Cancelled {
        /// The verdicts of the evaluations made until then.
        evaluations: EvaluationCounts,
    },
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
    /// The evaluator failed on a proposal of the exploration beside the chains; the learner
    /// keeps its chains and grasps so far and can be run on.
    Exploration {
        /// The failing proposal, counted from 1 over the learner's life.
        proposal: u64,
        /// The evaluator's error.
        error: EvaluateError,
    },
    /// The sampler failed for another reason (a numerical failure); the learner can be run on.
    Sampler(SamplerError<FailedEvaluation>),
}

impl fmt::Display for LearnerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LearnerError::InvalidOption(error) => write!(f, "learner option {error}"),
            LearnerError::InvalidDemonstrations(reason) => write!(f, "demonstrations: {reason}"),
            LearnerError::NoValidDemonstration { evaluations } => {
                write!(f, "demonstrations: {}", no_valid_demonstration(evaluations))
            }
            LearnerError::Cancelled { evaluations } => {
                write!(f, "cancelled while drawing the rough sketch, after {evaluations}")
            }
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
            LearnerError::Exploration { proposal, error } => {
                write!(f, "{error}, in exploration proposal {proposal}")
            }
            LearnerError::Sampler(error) => error.fmt(f),
        }
    }
}

impl std::error::Error for LearnerError {}

/// Why demonstrations whose evaluations found `evaluations` cannot start a learner.
pub(crate) fn no_valid_demonstration(evaluations: &EvaluationCounts) -> String {
    format!(
        "none of the {} is a valid grasp for the evaluator, {evaluations}; a learner starts from a \
         valid one",
        evaluations.total()
    )
}

impl LearnerError {
    /// The learner error of a step that failed with `error` at `phase` (`None`: drawing the
    /// sketch) and `iteration`: the evaluator's failures (a failing evaluator, or a quality
    /// whose log is NaN) become [`LearnerError::Evaluate`], the others [`LearnerError::Sampler`].
    pub(crate) fn from_step(
        error: StepError<FailedEvaluation>,
        phase: Option<Phase>,
        iteration: u64,
    ) -> Self {
        let error = match error {
            StepError::Target(failure) => failure.error,
            StepError::InvalidValue(value) => {
                EvaluateError::CallbackInvalid(format!("gave a quality whose log is {value}"))
            }
            numerical => {
                return LearnerError::Sampler(SamplerError::Step {
                    phase: phase.unwrap_or(Phase::Start),
                    iteration,
                    error: numerical,
                });
            }
        };
        LearnerError::Evaluate {
            phase,
            iteration,
            error,
        }
    }

    /// The learner error of a sampler error.
    pub(crate) fn from_sampler(error: SamplerError<FailedEvaluation>) -> Self {
        match error {
            SamplerError::InvalidParameter(error) => LearnerError::InvalidOption(error),
            SamplerError::Step {
                phase,
                iteration,
                error,
            } => Self::from_step(error, Some(phase), iteration),
        }
    }
}

//! The learner's target: `log π(g) = log ε(g)`, the log of the grasp quality, `−∞` for an
//! invalid grasp; each evaluation's verdict travels with it.

use std::fmt;
use std::sync::Arc;
use std::time::Duration;

use crate::evaluate::{EvaluateError, EvaluationTally, GraspEvaluator, GraspStatus, evaluate_timed};
use crate::pose::Pose;
use crate::sampler::{ChainState, LogDensity, StepError};

/// The grasp quality as a log density over poses. A grasp whose contacts Qhull cannot score (a
/// precision failure) is an invalid grasp; any other evaluator error is the target's error,
/// which stops the run.
///
/// Each evaluation's [`GraspVerdict`] is the auxiliary value of the chain state it made, and a
/// failure comes back as a [`FailedEvaluation`]: whoever drives the chain counts them.
#[derive(Clone)]
pub struct GraspDensity {
    evaluator: Arc<dyn GraspEvaluator>,
}

/// What one evaluation of a grasp found: the auxiliary value of [`GraspDensity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GraspVerdict {
    /// The quality ε, exactly as the evaluator gave it (0 for an unscored grasp).
    pub quality: f64,
    /// The evaluator's verdict; `None` for a grasp Qhull could not score.
    pub status: Option<GraspStatus>,
    /// The time spent inside the evaluator.
    pub evaluating: Duration,
}

/// An evaluation of [`GraspDensity`] that failed: the evaluator's error, and the time it took.
#[derive(Debug)]
pub struct FailedEvaluation {
    /// The evaluator's error.
    pub error: EvaluateError,
    /// The time spent inside the evaluator.
    pub evaluating: Duration,
}

impl fmt::Display for FailedEvaluation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.error.fmt(f)
    }
}

impl GraspDensity {
    /// The density of `evaluator`'s quality.
    pub fn new(evaluator: Arc<dyn GraspEvaluator>) -> Self {
        Self { evaluator }
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &Arc<dyn GraspEvaluator> {
        &self.evaluator
    }
}

impl LogDensity<Pose> for GraspDensity {
    type Aux = GraspVerdict;
    type Error = FailedEvaluation;

    fn log_density(&self, grasp: &Pose) -> Result<(f64, GraspVerdict), FailedEvaluation> {
        let (evaluation, evaluating) = evaluate_timed(self.evaluator.as_ref(), grasp);
        match evaluation {
            Ok(Some(evaluation)) => {
                let log_density = if evaluation.status == GraspStatus::Valid {
                    evaluation.quality.ln()
                } else {
                    f64::NEG_INFINITY
                };
                let verdict = GraspVerdict {
                    quality: evaluation.quality,
                    status: Some(evaluation.status),
                    evaluating,
                };
                Ok((log_density, verdict))
            }
            Ok(None) => {
                let verdict = GraspVerdict {
                    quality: 0.0,
                    status: None,
                    evaluating,
                };
                Ok((f64::NEG_INFINITY, verdict))
            }
            Err(error) => Err(FailedEvaluation { error, evaluating }),
        }
    }
}

impl EvaluationTally {
    /// Counts an evaluation of the learner's target.
    pub(crate) fn record_verdict(&mut self, verdict: &GraspVerdict) {
        self.record(verdict.status, verdict.evaluating);
    }

    /// Counts the evaluation that made `state`, or its failure, and passes it on.
    pub(crate) fn record_state(
        &mut self,
        state: Result<ChainState<Pose, GraspVerdict>, StepError<FailedEvaluation>>,
    ) -> Result<ChainState<Pose, GraspVerdict>, StepError<FailedEvaluation>> {
        self.record_step(state, |state| Some(state))
    }

    /// Counts the evaluation of a step's proposal (found by `proposal` in its outcome), or its
    /// failure, and passes the outcome on.
    pub(crate) fn record_step<T>(
        &mut self,
        outcome: Result<T, StepError<FailedEvaluation>>,
        proposal: impl Fn(&T) -> Option<&ChainState<Pose, GraspVerdict>>,
    ) -> Result<T, StepError<FailedEvaluation>> {
        match &outcome {
            Ok(value) => {
                if let Some(state) = proposal(value) {
                    self.record_verdict(&state.aux);
                }
            }
            Err(error) => self.record_step_error(error),
        }
        outcome
    }

    /// Counts the failed evaluation behind a step's `error`, if there was one (a quality whose
    /// log is NaN counts as a failure with no time measured).
    pub(crate) fn record_step_error(&mut self, error: &StepError<FailedEvaluation>) {
        match error {
            StepError::Target(failure) => self.record_failure(failure.evaluating),
            StepError::InvalidValue(_) => self.record_failure(Duration::ZERO),
            StepError::ProposalCovariance | StepError::DartCovariances => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::GraspEvaluation;
    use crate::quality::GwsError;
    use nalgebra::Vector3;

    /// Scores poses by their x coordinate: Qhull "fails" below 0, the callback fails above 1.
    struct Scripted;

    impl GraspEvaluator for Scripted {
        fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError> {
            let x = grasp.position().x;
            if x < 0.0 {
                Err(EvaluateError::Quality(GwsError::Hull(
                    "qhull error code 4: QH6347".to_owned(),
                )))
            } else if x > 1.0 {
                Err(EvaluateError::CallbackFailed(3))
            } else {
                Ok(GraspEvaluation::scored(x, Vec::new(), Vec::new()))
            }
        }
    }

    #[test]
    fn an_unscorable_grasp_is_invalid_and_a_failing_evaluator_an_error() {
        let density = GraspDensity::new(Arc::new(Scripted));
        let at = |x: f64| Pose::from_translation(Vector3::new(x, 0.0, 0.0));
        let mut tally = EvaluationTally::default();
        let (log_density, verdict) = density.log_density(&at(0.5)).unwrap();
        assert_eq!(log_density, 0.5f64.ln());
        assert_eq!((verdict.quality, verdict.status), (0.5, Some(GraspStatus::Valid)));
        tally.record_verdict(&verdict);
        for x in [-1.0, 0.0] {
            let (log_density, verdict) = density.log_density(&at(x)).unwrap();
            assert_eq!(log_density, f64::NEG_INFINITY);
            tally.record_verdict(&verdict);
        }
        let failure = density.log_density(&at(2.0)).unwrap_err();
        assert!(failure.to_string().contains("returned 3"), "{failure}");
        assert!(matches!(failure.error, EvaluateError::CallbackFailed(3)));
        tally.record_failure(failure.evaluating);
        let counts = tally.counts;
        assert_eq!(
            (
                counts.valid,
                counts.unscored,
                counts.no_force_closure,
                counts.failed
            ),
            (1, 1, 1, 1)
        );
        assert_eq!(counts.total(), 4);
    }
}

//! The learner's target: `log π(g) = log ε(g)`, the log of the grasp quality, `−∞` for an
//! invalid grasp; with counts of what the evaluations found.

use std::cell::Cell;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::Duration;

use super::LearnerError;
use crate::evaluate::{EvaluateError, EvaluationCounts, EvaluationTally, GraspEvaluator, GraspStatus};
use crate::pose::Pose;
use crate::sampler::{LogDensity, Phase, TargetError};

/// The grasp quality as a log density over poses, with the evaluator's verdicts counted and
/// the time spent in it measured. A grasp whose contacts Qhull cannot score (a precision
/// failure) counts as invalid ([`EvaluationCounts::unscored`]); any other evaluator error stops
/// the run.
///
/// An evaluator error becomes [`TargetError::Failed`] for the sampler; the error itself is
/// kept for whoever reports the failure.
pub struct GraspDensity {
    evaluator: Arc<dyn GraspEvaluator>,
    tally: Cell<EvaluationTally>,
    failure: FailureSlot,
    last: Cell<Option<(Pose, f64)>>,
    known: Cell<Option<KnownEvaluation>>,
}

/// An evaluation made before, that the next request for its grasp is answered with.
#[derive(Clone, Copy)]
struct KnownEvaluation {
    grasp: Pose,
    log_density: f64,
    quality: f64,
}

/// Where a [`GraspDensity`] leaves the evaluator error of its last failed evaluation; shared,
/// so that the error can be reported after the density moved into a sampler that failed.
#[derive(Clone, Default)]
pub(crate) struct FailureSlot(Arc<Mutex<Option<EvaluateError>>>);

impl FailureSlot {
    fn put(&self, error: EvaluateError) {
        *self.0.lock().unwrap_or_else(PoisonError::into_inner) = Some(error);
    }

    fn take(&self) -> Option<EvaluateError> {
        self.0.lock().unwrap_or_else(PoisonError::into_inner).take()
    }

    /// The learner error for a failure reported as `error` at `phase` (`None`: drawing the
    /// sketch) and `iteration`.
    pub(crate) fn learner_error(
        &self,
        error: &TargetError,
        phase: Option<Phase>,
        iteration: u64,
    ) -> LearnerError {
        let error = self
            .take()
            .unwrap_or_else(|| EvaluateError::CallbackInvalid(error.to_string()));
        LearnerError::Evaluate {
            phase,
            iteration,
            error,
        }
    }
}

impl GraspDensity {
    /// The density of `evaluator`'s quality.
    pub fn new(evaluator: Arc<dyn GraspEvaluator>) -> Self {
        Self {
            evaluator,
            tally: Cell::new(EvaluationTally::default()),
            failure: FailureSlot::default(),
            last: Cell::new(None),
            known: Cell::new(None),
        }
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &Arc<dyn GraspEvaluator> {
        &self.evaluator
    }

    /// What the evaluations so far found.
    pub fn counts(&self) -> EvaluationCounts {
        self.tally.get().counts
    }

    /// The time spent inside the evaluator so far.
    pub fn evaluating_time(&self) -> Duration {
        self.tally.get().evaluating
    }

    /// Answers the next request for the log density of `grasp` with `log_density` (and the
    /// quality `quality`) instead of evaluating it again: the learner evaluates every
    /// demonstration before the sampler asks for its start, one of them, and each grasp is
    /// evaluated once. Only the latest such answer is kept.
    pub(crate) fn remember(&self, grasp: Pose, log_density: f64, quality: f64) {
        self.known.set(Some(KnownEvaluation {
            grasp,
            log_density,
            quality,
        }));
    }

    /// The quality the last evaluation gave, if it was of `grasp` (bit for bit): the exact ε,
    /// which `exp(log ε)` may miss by an ulp.
    pub fn last_quality(&self, grasp: &Pose) -> Option<f64> {
        self.last
            .get()
            .filter(|(pose, _)| pose == grasp)
            .map(|(_, quality)| quality)
    }

    /// Where the error of a failed evaluation is left.
    pub(crate) fn failure(&self) -> &FailureSlot {
        &self.failure
    }
}

impl LogDensity<Pose> for GraspDensity {
    fn log_density(&self, grasp: &Pose) -> Result<f64, TargetError> {
        if let Some(known) = self.known.take() {
            if known.grasp == *grasp {
                self.last.set(Some((*grasp, known.quality)));
                return Ok(known.log_density);
            }
            self.known.set(Some(known));
        }
        let mut tally = self.tally.get();
        let result = tally.evaluate(self.evaluator.as_ref(), grasp);
        self.tally.set(tally);
        match result {
            Ok(Some(evaluation)) => {
                self.last.set(Some((*grasp, evaluation.quality)));
                Ok(if evaluation.status == GraspStatus::Valid {
                    evaluation.quality.ln()
                } else {
                    f64::NEG_INFINITY
                })
            }
            Ok(None) => Ok(f64::NEG_INFINITY),
            Err(error) => {
                let reason = error.to_string();
                self.failure.put(error);
                Err(TargetError::Failed(reason))
            }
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
        assert_eq!(density.log_density(&at(0.5)), Ok(0.5f64.ln()));
        assert_eq!(density.log_density(&at(-1.0)), Ok(f64::NEG_INFINITY));
        assert_eq!(density.log_density(&at(0.0)), Ok(f64::NEG_INFINITY));
        let error = density.log_density(&at(2.0)).unwrap_err();
        assert!(error.to_string().contains("returned 3"), "{error}");
        let counts = density.counts();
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
        assert!(matches!(
            density.failure().learner_error(&error, None, 0),
            LearnerError::Evaluate {
                error: EvaluateError::CallbackFailed(3),
                ..
            }
        ));
    }
}

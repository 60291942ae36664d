//! The learner's target: `log π(g) = log ε(g)`, the log of the grasp quality, `−∞` for an
//! invalid grasp; with counts of what the evaluations found.

use std::cell::Cell;
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use super::LearnerError;
use crate::evaluate::{EvaluateError, GraspEvaluator, GraspStatus};
use crate::pose::Pose;
use crate::quality::GwsError;
use crate::sampler::{LogDensity, Phase, TargetError};

/// How many evaluations ended with each verdict.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EvaluationCounts {
    /// Valid grasps (ε > 0).
    pub valid: u64,
    /// The opened gripper collided with the object.
    pub collision: u64,
    /// Some finger closed without touching the object.
    pub no_contact: u64,
    /// Contacts without force closure (ε = 0).
    pub no_force_closure: u64,
    /// Contacts whose quality Qhull could not compute (a precision failure on a
    /// near-degenerate contact set): taken as invalid grasps, so the run goes on.
    pub unscored: u64,
    /// Evaluations that failed (the run stopped there).
    pub failed: u64,
}

impl EvaluationCounts {
    /// Every evaluation counted.
    pub fn total(&self) -> u64 {
        self.valid + self.collision + self.no_contact + self.no_force_closure + self.unscored + self.failed
    }

    fn count(&mut self, status: GraspStatus) {
        match status {
            GraspStatus::Valid => self.valid += 1,
            GraspStatus::Collision => self.collision += 1,
            GraspStatus::NoContact => self.no_contact += 1,
            GraspStatus::NoForceClosure => self.no_force_closure += 1,
        }
    }
}

/// The grasp quality as a log density over poses, with the evaluator's verdicts counted and
/// the time spent in it measured. A grasp whose contacts Qhull cannot score (a precision
/// failure) counts as invalid ([`EvaluationCounts::unscored`]); any other evaluator error stops
/// the run.
///
/// An evaluator error becomes [`TargetError::Failed`] for the sampler; the error itself is
/// kept for whoever reports the failure.
pub struct GraspDensity {
    evaluator: Arc<dyn GraspEvaluator>,
    counts: Cell<EvaluationCounts>,
    evaluating: Cell<Duration>,
    failure: FailureSlot,
    last: Cell<Option<(Pose, f64)>>,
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
            counts: Cell::new(EvaluationCounts::default()),
            evaluating: Cell::new(Duration::ZERO),
            failure: FailureSlot::default(),
            last: Cell::new(None),
        }
    }

    /// The evaluator.
    pub fn evaluator(&self) -> &Arc<dyn GraspEvaluator> {
        &self.evaluator
    }

    /// What the evaluations so far found.
    pub fn counts(&self) -> EvaluationCounts {
        self.counts.get()
    }

    /// The time spent inside the evaluator so far.
    pub fn evaluating_time(&self) -> Duration {
        self.evaluating.get()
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
        let started = Instant::now();
        let evaluation = self.evaluator.evaluate(grasp).and_then(|evaluation| {
            if evaluation.quality.is_infinite() {
                Err(EvaluateError::CallbackInvalid(
                    "returned an infinite quality".to_owned(),
                ))
            } else {
                Ok(evaluation)
            }
        });
        self.evaluating.set(self.evaluating.get() + started.elapsed());
        let mut counts = self.counts.get();
        let result = match evaluation {
            Ok(evaluation) => {
                counts.count(evaluation.status);
                self.last.set(Some((*grasp, evaluation.quality)));
                Ok(if evaluation.status == GraspStatus::Valid {
                    evaluation.quality.ln()
                } else {
                    f64::NEG_INFINITY
                })
            }
            Err(EvaluateError::Quality(GwsError::Hull(_))) => {
                counts.unscored += 1;
                Ok(f64::NEG_INFINITY)
            }
            Err(error) => {
                counts.failed += 1;
                let reason = error.to_string();
                self.failure.put(error);
                Err(TargetError::Failed(reason))
            }
        };
        self.counts.set(counts);
        result
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::evaluate::GraspEvaluation;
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

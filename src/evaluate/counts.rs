//! Counting what evaluations found: the verdicts of a search or a chain, and the time spent
//! inside the evaluator.

use std::fmt;
use std::time::{Duration, Instant};

use super::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};
use crate::pose::Pose;
use crate::quality::GwsError;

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
    /// near-degenerate contact set): taken as invalid grasps, so the work goes on.
    pub unscored: u64,
    /// Evaluations that failed (the work stopped there).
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

impl fmt::Display for EvaluationCounts {
    /// `N evaluations (v valid, c collision, n no contact, f no force closure, u unscored)`,
    /// with the failed ones when there are any.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} evaluations ({} valid, {} collision, {} no contact, {} no force closure, {} unscored",
            self.total(),
            self.valid,
            self.collision,
            self.no_contact,
            self.no_force_closure,
            self.unscored
        )?;
        if self.failed > 0 {
            write!(f, ", {} failed", self.failed)?;
        }
        write!(f, ")")
    }
}

/// Verdicts counted and evaluator time measured over a series of evaluations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct EvaluationTally {
    /// The verdicts so far.
    pub(crate) counts: EvaluationCounts,
    /// The time spent inside the evaluator so far.
    pub(crate) evaluating: Duration,
}

impl EvaluationTally {
    /// Evaluates `grasp` with `evaluator`, counting the verdict and timing the call.
    ///
    /// `Ok(None)` for a grasp whose contacts Qhull cannot score (counted as unscored: an
    /// invalid grasp). An infinite quality is the evaluator's error; any error is counted as
    /// failed and returned.
    pub(crate) fn evaluate(
        &mut self,
        evaluator: &dyn GraspEvaluator,
        grasp: &Pose,
    ) -> Result<Option<GraspEvaluation>, EvaluateError> {
        let (evaluation, evaluating) = evaluate_timed(evaluator, grasp);
        match &evaluation {
            Ok(evaluation) => self.record(evaluation.as_ref().map(|e| e.status), evaluating),
            Err(_) => self.record_failure(evaluating),
        }
        evaluation
    }

    /// Counts an evaluation that took `evaluating` and gave `status` (`None`: unscored).
    pub(crate) fn record(&mut self, status: Option<GraspStatus>, evaluating: Duration) {
        match status {
            Some(status) => self.counts.count(status),
            None => self.counts.unscored += 1,
        }
        self.evaluating += evaluating;
    }

    /// Counts an evaluation that failed after `evaluating`.
    pub(crate) fn record_failure(&mut self, evaluating: Duration) {
        self.counts.failed += 1;
        self.evaluating += evaluating;
    }
}

/// Evaluates `grasp` with `evaluator` and times the call: `Ok(None)` for a grasp whose contacts
/// Qhull cannot score (an invalid grasp); an infinite quality is the evaluator's error.
pub(crate) fn evaluate_timed(
    evaluator: &dyn GraspEvaluator,
    grasp: &Pose,
) -> (Result<Option<GraspEvaluation>, EvaluateError>, Duration) {
    let started = Instant::now();
    let evaluation = evaluator.evaluate(grasp).and_then(|evaluation| {
        if evaluation.quality.is_infinite() {
            Err(EvaluateError::CallbackInvalid(
                "returned an infinite quality".to_owned(),
            ))
        } else {
            Ok(evaluation)
        }
    });
    let evaluating = started.elapsed();
    let evaluation = match evaluation {
        Ok(evaluation) => Ok(Some(evaluation)),
        Err(EvaluateError::Quality(GwsError::Hull(_))) => Ok(None),
        Err(error) => Err(error),
    };
    (evaluation, evaluating)
}

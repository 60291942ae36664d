//! Every valid grasp a learner evaluated, wherever the evaluation was made (docs/design.md,
//! "The measures").

use std::collections::{HashMap, HashSet};

use super::grasps::{PoseKey, pose_key};
use crate::pose::Pose;

/// Where a learner evaluated a grasp, in the order a learner's phases come.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum SearchPhase {
    /// A proposal of the rough sketch's random walk.
    Sketch,
    /// A proposal (local step or dart) during burn-in.
    BurnIn,
    /// A proposal (local step or dart) after burn-in, accepted or not.
    Sampling,
    /// A proposal of the default learner's exploration (beside the chains).
    Exploration,
}

/// A valid grasp a learner evaluated: a proposal of the sketch's walk, of burn-in or of the
/// post-burn-in chain, accepted or not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FoundGrasp {
    /// The grasp, `T_object_gripper`.
    pub pose: Pose,
    /// Its quality ε.
    pub quality: f64,
    /// How many evaluations the learner had spent when it first evaluated this grasp, this
    /// one included (from 1; the sketch's come first, the demonstrations' are not counted).
    pub evaluation: u64,
    /// Where it was evaluated.
    pub phase: SearchPhase,
}

/// The distinct valid grasps among a learner's evaluations, in the order first evaluated.
///
/// Poses are distinct when their [`PoseKey`]s differ (1 nm, 1e-9 per quaternion component):
/// two evaluations of one pose, or of poses apart only by rounding, are one grasp. The
/// demonstrations are the learner's input, never found grasps.
#[derive(Clone, Debug, Default)]
pub(crate) struct FoundSet {
    grasps: Vec<FoundGrasp>,
    seen: HashMap<PoseKey, usize>,
    given: HashSet<PoseKey>,
}

impl FoundSet {
    /// An empty set that never counts `demonstrations`.
    pub(crate) fn excluding(demonstrations: &[Pose]) -> Self {
        Self {
            given: demonstrations.iter().map(pose_key).collect(),
            ..Self::default()
        }
    }

    /// Records an evaluation of `pose` with quality `quality` (nothing for an invalid grasp,
    /// a demonstration or a grasp found before); true when the grasp is new.
    pub(crate) fn record(&mut self, pose: &Pose, quality: f64, evaluation: u64, phase: SearchPhase) -> bool {
        if quality <= 0.0 {
            return false;
        }
        let key = pose_key(pose);
        if self.given.contains(&key) || self.seen.contains_key(&key) {
            return false;
        }
        self.seen.insert(key, self.grasps.len());
        self.grasps.push(FoundGrasp {
            pose: *pose,
            quality,
            evaluation,
            phase,
        });
        true
    }

    /// The grasps found, in the order first evaluated.
    pub(crate) fn grasps(&self) -> &[FoundGrasp] {
        &self.grasps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn one_grasp_per_pose_never_a_demonstration_nor_an_invalid_one() {
        let at = |x: f64| Pose::from_translation(Vector3::new(x, 0.0, 0.0));
        let mut set = FoundSet::excluding(&[at(0.0)]);
        assert!(
            !set.record(&at(0.0), 0.5, 1, SearchPhase::Sketch),
            "a demonstration"
        );
        assert!(set.record(&at(0.1), 0.5, 2, SearchPhase::Sketch));
        assert!(!set.record(&at(0.2), 0.0, 3, SearchPhase::BurnIn), "invalid");
        assert!(
            !set.record(&at(0.1), 0.5, 4, SearchPhase::Sampling),
            "found before"
        );
        assert!(set.record(&at(0.2), 0.3, 5, SearchPhase::Sampling));
        let found = set.grasps();
        assert_eq!(found.len(), 2);
        assert_eq!((found[0].evaluation, found[0].phase), (2, SearchPhase::Sketch));
        assert_eq!(
            (found[1].evaluation, found[1].phase, found[1].quality),
            (5, SearchPhase::Sampling, 0.3)
        );
    }
}

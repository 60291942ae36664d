//! The distinct valid grasps of a chain.

use std::collections::HashMap;

use crate::pose::Pose;

/// A distinct valid state of the post-burn-in chain: a learned grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnedGrasp {
    /// The grasp, `T_object_gripper`.
    pub pose: Pose,
    /// Its quality ε.
    pub quality: f64,
    /// Post-burn-in iterations the chain spent there.
    pub visits: u64,
    /// The post-burn-in iteration (from 0) that first reached it.
    pub first_iteration: u64,
}

/// The identity of a pose for counting distinct grasps: its position in nanometres and its
/// canonical quaternion in units of 1e-9, rounded. A dart there and back returns to a state
/// that differs from the one it left only by rounding; it is the same grasp.
pub(crate) type PoseKey = [i64; 7];

/// The resolution of a [`PoseKey`]: 1 nm, and 1e-9 in each quaternion component.
const KEY_RESOLUTION: f64 = 1e-9;

/// The [`PoseKey`] of `pose`.
pub(crate) fn pose_key(pose: &Pose) -> PoseKey {
    let p = pose.position_array();
    let q = pose.orientation_wxyz();
    [p[0], p[1], p[2], q[0], q[1], q[2], q[3]].map(|v| (v / KEY_RESOLUTION).round() as i64)
}

/// The learned grasps in the order the chain first reached them.
#[derive(Clone, Debug, Default)]
pub(crate) struct GraspSet {
    grasps: Vec<LearnedGrasp>,
    index: HashMap<PoseKey, usize>,
}

impl GraspSet {
    /// Counts a visit of the chain, at post-burn-in iteration `iteration`, to `pose` of
    /// quality `quality` (nothing for an invalid state).
    pub(crate) fn visit(&mut self, pose: &Pose, quality: f64, iteration: u64) {
        if quality <= 0.0 {
            return;
        }
        let next = self.grasps.len();
        let slot = *self.index.entry(pose_key(pose)).or_insert(next);
        if slot == next {
            self.grasps.push(LearnedGrasp {
                pose: *pose,
                quality,
                visits: 0,
                first_iteration: iteration,
            });
        }
        self.grasps[slot].visits += 1;
    }

    /// The grasps.
    pub(crate) fn grasps(&self) -> &[LearnedGrasp] {
        &self.grasps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn poses_apart_by_rounding_are_one_grasp() {
        let a = Pose::new(
            Vector3::new(0.1, 0.02, 0.3),
            UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
        );
        let nudged = Pose::new(a.position() * (1.0 + 4.0 * f64::EPSILON), *a.orientation());
        assert_ne!(a, nudged);
        assert_eq!(pose_key(&a), pose_key(&nudged));
        let apart = Pose::new(a.position() + Vector3::new(1e-8, 0.0, 0.0), *a.orientation());
        assert_ne!(pose_key(&a), pose_key(&apart));
    }

    #[test]
    fn repeated_states_are_one_grasp_and_invalid_states_none() {
        let a = Pose::from_translation(Vector3::new(0.1, 0.0, 0.0));
        let b = Pose::new(Vector3::zeros(), UnitQuaternion::from_euler_angles(0.1, 0.0, 0.0));
        let mut set = GraspSet::default();
        for (iteration, (pose, quality)) in [(a, 0.2), (a, 0.2), (b, 0.0), (b, 0.3), (a, 0.2)]
            .iter()
            .enumerate()
        {
            set.visit(pose, *quality, iteration as u64);
        }
        let grasps = set.grasps();
        assert_eq!(grasps.len(), 2);
        assert_eq!((grasps[0].visits, grasps[0].first_iteration), (3, 0));
        assert_eq!(
            (grasps[1].visits, grasps[1].first_iteration, grasps[1].quality),
            (1, 3, 0.3)
        );
    }
}

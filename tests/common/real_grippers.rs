//! The real grippers of ../shared/data (the one list of them) with the specs inferred from
//! their URDFs, the YCB pitcher, and grasp poses drawn around demonstrations as the learner
//! draws its proposals. Shared by the tests, benchmarks and examples that use real grippers.

use std::sync::Arc;

use graspmc::evaluate::Demonstration;
use graspmc::gripper::{Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::{ChartVector, Pose};
use rand::RngExt;

/// Every gripper of ../shared/data (`grippers/<name>/<name>.urdf`): the one list of the
/// tests, benchmarks and examples.
pub const REAL_GRIPPERS: [&str; 8] = [
    "franka_hand",
    "robotiq_2f_85",
    "robotiq_2f_140",
    "barrett_bh282",
    "schunk_sdh",
    "pr2_gripper",
    "baxter_electric_gripper",
    "wsg_50",
];

#[path = "shared_data.rs"]
mod shared_data;

#[allow(unused_imports)] // `shared_data_path` serves tests/common; benchmarks and examples take the rest
pub use shared_data::{shared_data, shared_data_path};

/// The gripper `name` of ../shared/data with its inferred spec; `None` without the data.
pub fn real_gripper(name: &str) -> Option<Arc<Gripper>> {
    let urdf = shared_data()?.join(format!("grippers/{name}/{name}.urdf"));
    let gripper = Gripper::from_urdf_file(&urdf, None, &UrdfOptions::default()).expect("the gripper loads");
    Some(Arc::new(gripper))
}

/// The YCB pitcher (15,728 triangles); `None` without the data.
pub fn ycb_pitcher() -> Option<Arc<GraspObject>> {
    let path = shared_data()?.join("objects/019_pitcher_base.obj");
    Some(Arc::new(
        GraspObject::load(&path, &ObjectOptions::default()).expect("the pitcher loads"),
    ))
}

/// `count` poses around the demonstrations in turn, each moved by up to 1 cm and 0.15 rad
/// per chart coordinate (uniformly), as the learner proposes.
pub fn poses_around(demos: &[Demonstration], count: usize, rng: &mut (impl RngExt + ?Sized)) -> Vec<Pose> {
    (0..count)
        .map(|i| {
            let demo = &demos[i % demos.len()];
            let mut delta = ChartVector::zeros();
            for k in 0..6 {
                let scale = if k < 3 { 0.01 } else { 0.15 };
                delta[k] = scale * (rng.random::<f64>() * 2.0 - 1.0);
            }
            demo.pose.retract(&delta)
        })
        .collect()
}

/// How the fast evaluation (convex stand-ins of the link meshes) and the exact-mesh evaluation
/// of the same poses compare.
#[derive(Clone, Debug, Default)]
pub struct Agreement {
    /// Poses evaluated.
    pub poses: usize,
    /// `confusion[fast][exact]`: poses by the verdict of each (Valid, Collision, NoContact,
    /// NoForceClosure).
    pub confusion: [[usize; 4]; 4],
    /// Poses valid for both.
    pub both_valid: usize,
    /// Of those, the ones whose ε agree within 1e-6 relative.
    pub epsilon_within_1e6: usize,
    /// Of those, the ones whose ε agree within 5 % relative.
    pub epsilon_within_5_percent: usize,
    /// The median relative difference of ε over the poses valid for both.
    pub median_epsilon_difference: f64,
    /// Seconds spent by the fast and the exact evaluator.
    pub seconds: (f64, f64),
}

impl Agreement {
    /// The fraction of poses with the same verdict.
    pub fn verdict_agreement(&self) -> f64 {
        (0..4).map(|k| self.confusion[k][k]).sum::<usize>() as f64 / self.poses as f64
    }
}

/// The index of a verdict in [`Agreement::confusion`].
pub fn verdict_index(status: graspmc::evaluate::GraspStatus) -> usize {
    use graspmc::evaluate::GraspStatus;
    match status {
        GraspStatus::Valid => 0,
        GraspStatus::Collision => 1,
        GraspStatus::NoContact => 2,
        GraspStatus::NoForceClosure => 3,
    }
}

/// Evaluates `poses` with both evaluators and compares them.
pub fn compare(
    fast: &dyn graspmc::evaluate::GraspEvaluator,
    exact: &dyn graspmc::evaluate::GraspEvaluator,
    poses: &[Pose],
) -> Agreement {
    use graspmc::evaluate::GraspStatus;
    let mut agreement = Agreement {
        poses: poses.len(),
        ..Agreement::default()
    };
    let mut differences = Vec::new();
    for pose in poses {
        let started = std::time::Instant::now();
        let quick = fast.evaluate(pose).expect("the fast evaluation");
        let middle = std::time::Instant::now();
        let slow = exact.evaluate(pose).expect("the exact evaluation");
        agreement.seconds.0 += (middle - started).as_secs_f64();
        agreement.seconds.1 += middle.elapsed().as_secs_f64();
        agreement.confusion[verdict_index(quick.status)][verdict_index(slow.status)] += 1;
        if quick.status == GraspStatus::Valid && slow.status == GraspStatus::Valid {
            agreement.both_valid += 1;
            let difference = (quick.quality - slow.quality).abs() / slow.quality.abs().max(f64::MIN_POSITIVE);
            agreement.epsilon_within_1e6 += usize::from(difference <= 1e-6);
            agreement.epsilon_within_5_percent += usize::from(difference <= 0.05);
            differences.push(difference);
        }
    }
    differences.sort_by(f64::total_cmp);
    agreement.median_epsilon_difference = differences
        .get(differences.len() / 2)
        .copied()
        .unwrap_or(f64::NAN);
    agreement
}

//! The real grippers of ../shared/data with the specs inferred from their URDFs, the YCB pitcher, and grasp poses drawn around demonstrations as the learner draws its
//! proposals. Shared by `benches/evaluate.rs`, `examples/fast_vs_exact.rs` and
//! `tests/evaluate_fast_geometry.rs`.

use std::sync::Arc;

use graspmc::evaluate::{Demonstration, DemonstrationOptions};
use graspmc::gripper::{Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::{ChartVector, Pose};
use rand::RngExt;

/// The real grippers measured: name (folder, URDF and spec file stem) and whether its fingers
/// are long (a hand rather than a parallel jaw).
pub const REAL_GRIPPERS: [(&str, bool); 5] = [
    ("franka_hand", false),
    ("robotiq_2f_85", true),
    ("robotiq_2f_140", true),
    ("barrett_bh282", true),
    ("schunk_sdh", true),
];

#[path = "shared_data.rs"]
mod shared_data;

pub use shared_data::shared_data;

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

/// How far the open gripper reaches along its approach axis from its frame (metres): the
/// largest coordinate along the axis of any corner of its shapes' bounding boxes.
pub fn approach_reach(gripper: &Gripper) -> f64 {
    let axis = gripper.approach_axis().into_inner();
    let open = gripper.link_poses_in_frame(&gripper.joint_values(&vec![0.0; gripper.fingers().len()]));
    let shapes = gripper.query_shapes(false);
    shapes
        .shapes()
        .iter()
        .map(|shape| {
            let pose = graspmc::geometry::to_parry_pose(&open[shape.link].compose(&shape.origin));
            let bounds = shape.shape.compute_aabb(&pose);
            let [low, high] = [bounds.mins, bounds.maxs].map(graspmc::geometry::from_parry_vector);
            (0..8)
                .map(|corner| {
                    let pick = |bit: usize, k: usize| if corner & bit == 0 { low[k] } else { high[k] };
                    nalgebra::Vector3::new(pick(1, 0), pick(2, 1), pick(4, 2)).dot(&axis)
                })
                .fold(f64::NEG_INFINITY, f64::max)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The demonstration search for `gripper` (along its approach axis, the default): for long fingers with
/// the gripper frame held back by the fingers' reach (the finger tips from 1 cm short of the
/// surface point to 7 cm past it, in 9 steps; the default −2 to +1 cm suits a parallel jaw
/// whose frame is between its fingertips, and puts a hand's palm into the object).
pub fn demonstration_options(gripper: &Gripper, long_fingers: bool) -> DemonstrationOptions {
    let mut options = DemonstrationOptions::default();
    if long_fingers {
        let reach = approach_reach(gripper);
        options.depth_range = (-reach - 0.01, -reach + 0.07);
        options.depth_steps = 9;
    }
    options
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

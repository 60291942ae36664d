//! The fast evaluation (link meshes as convex hulls or convex decompositions) agrees with the
//! exact-mesh evaluation on a real gripper with mesh links, and fingers stop on each other.

use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, GraspStatus, demonstrate,
};
use graspmc::gripper::ShapeRepresentation;
use graspmc::pose::Pose;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "common/real_grippers.rs"]
#[allow(dead_code)] // each user takes the part it needs
mod real_grippers;
use real_grippers::{compare, poses_around, real_gripper, ycb_pitcher};

#[test]
fn franka_fast_and_exact_verdicts_agree_on_poses_around_demonstrations() {
    let (Some(gripper), Some(object)) = (real_gripper("franka_hand"), ycb_pitcher()) else {
        eprintln!("skipped: ../shared/data not found");
        return;
    };
    let fast = BuiltinEvaluator::new(gripper.clone(), object.clone(), BuiltinOptions::default()).unwrap();
    let hull_links = fast
        .query_shapes()
        .shapes()
        .iter()
        .filter(|shape| shape.representation == ShapeRepresentation::ConvexHull)
        .count();
    assert_eq!(
        hull_links, 1,
        "the hand's mesh is nearly convex: its hull stands in"
    );
    let exact_options = BuiltinOptions {
        exact_link_meshes: true,
        ..BuiltinOptions::default()
    };
    let exact = BuiltinEvaluator::new(gripper.clone(), Arc::clone(&object), exact_options).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let demos = demonstrate(&fast, &object, &DemonstrationOptions::default(), &mut rng).unwrap();
    let poses = poses_around(&demos, 200, &mut rng);
    let agreement = compare(&fast, &exact, &poses);
    eprintln!("{agreement:?}");
    assert!(
        agreement.verdict_agreement() >= 0.95,
        "verdicts agree on {:.1} % of the poses",
        100.0 * agreement.verdict_agreement()
    );
    assert!(agreement.both_valid > 0);
    assert!(agreement.epsilon_within_5_percent as f64 >= 0.9 * agreement.both_valid as f64);
}

#[test]
fn parallel_fingers_closing_on_nothing_stop_on_each_other() {
    let (Some(gripper), Some(object)) = (real_gripper("robotiq_2f_140"), ycb_pitcher()) else {
        eprintln!("skipped: ../shared/data not found");
        return;
    };
    let evaluator = BuiltinEvaluator::new(gripper.clone(), object, BuiltinOptions::default()).unwrap();
    // Far from the object, the left finger closes fully; the right one stops on it short of
    // its closed value, and the grasp holds nothing.
    let far = evaluator
        .evaluate(&Pose::from_translation(Vector3::new(1.0, 0.0, 0.0)))
        .unwrap();
    assert_eq!(far.status, GraspStatus::NoContact);
    let joint = |name: &str| far.joint_values[gripper.model().joint_index(name).unwrap()];
    assert!((joint("finger_joint") - 0.7).abs() < 1e-12);
    let right = joint("right_outer_knuckle_joint");
    assert!(
        right > -0.7 + 1e-4 && right < -0.6,
        "the right finger stopped at {right}"
    );
}

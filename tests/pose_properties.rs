//! Seeded property tests of the pose maths: round trips, q/−q invariance, associativity and the
//! chart identity `Log(x⁻¹ (x ⊕ δ)) = δ`.

mod common;

use common::random_pose;
use graspmc::pose::{ChartVector, Pose, TranslationWeight, exp_rotation};
use nalgebra::{UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const CASES: usize = 2000;

/// How far from the origin the random poses' positions reach (metres).
const SPREAD: f64 = 2.0;

fn assert_same_pose(a: &Pose, b: &Pose, tolerance: f64) {
    assert!((a.position() - b.position()).norm() < tolerance, "{a:?} vs {b:?}");
    assert!(a.rotation_angle_to(b) < tolerance, "{a:?} vs {b:?}");
    // Canonical sign: equal rotations store (nearly) equal numbers.
    let (qa, qb) = (a.orientation_wxyz(), b.orientation_wxyz());
    assert!(
        qa.iter().zip(qb).all(|(x, y)| (x - y).abs() < tolerance),
        "{qa:?} vs {qb:?}"
    );
}

#[test]
fn matrix_and_dual_quaternion_round_trips() {
    let mut rng = ChaCha8Rng::seed_from_u64(101);
    for _ in 0..CASES {
        let pose = random_pose(&mut rng, SPREAD);
        assert_same_pose(
            &Pose::try_from_homogeneous(&pose.to_homogeneous()).unwrap(),
            &pose,
            1e-12,
        );
        let dq = pose.to_dual_quaternion();
        assert_same_pose(&Pose::try_from_dual_quaternion(&dq).unwrap(), &pose, 1e-12);
        let negated = nalgebra::DualQuaternion::from_real_and_dual(-dq.real, -dq.dual);
        assert_same_pose(&Pose::try_from_dual_quaternion(&negated).unwrap(), &pose, 1e-12);
        let point = Vector3::new(0.3, -0.7, 1.1);
        let by_matrix = pose.to_homogeneous() * point.push(1.0);
        assert!((by_matrix.xyz() - pose.transform_point(&point)).norm() < 1e-12);
    }
}

#[test]
fn a_negated_quaternion_is_the_same_rotation() {
    let mut rng = ChaCha8Rng::seed_from_u64(102);
    let weight = TranslationWeight::default();
    for _ in 0..CASES {
        let (a, b) = (random_pose(&mut rng, SPREAD), random_pose(&mut rng, SPREAD));
        let flipped = Pose::new(
            *a.position(),
            UnitQuaternion::new_unchecked(-*a.orientation().quaternion()),
        );
        assert_eq!(flipped, a);
        assert_same_pose(&flipped.compose(&b), &a.compose(&b), 1e-12);
        let d = a.transformation_distance_squared(&b, &weight);
        assert!((flipped.transformation_distance_squared(&b, &weight) - d).abs() < 1e-12);
        assert!(d >= 0.0);
    }
}

#[test]
fn composition_is_associative_and_inverse_cancels() {
    let mut rng = ChaCha8Rng::seed_from_u64(103);
    for _ in 0..CASES {
        let (a, b, c) = (
            random_pose(&mut rng, SPREAD),
            random_pose(&mut rng, SPREAD),
            random_pose(&mut rng, SPREAD),
        );
        assert_same_pose(&a.compose(&b).compose(&c), &a.compose(&b.compose(&c)), 1e-12);
        assert_same_pose(&a.compose(&a.inverse()), &Pose::identity(), 1e-12);
        assert_same_pose(&a.inverse().compose(&a), &Pose::identity(), 1e-12);
        assert_same_pose(&(a * b).inverse(), &(b.inverse() * a.inverse()), 1e-12);
    }
}

#[test]
fn the_chart_inverts_its_retraction() {
    let mut rng = ChaCha8Rng::seed_from_u64(104);
    for _ in 0..CASES {
        let x = random_pose(&mut rng, SPREAD);
        let mut delta = ChartVector::from_fn(|_, _| rng.random_range(-1.0..1.0));
        // Rotation parts of norm up to just below π.
        let rotation_norm = rng.random_range(0.0..std::f64::consts::PI - 1e-3);
        let direction = delta.fixed_rows::<3>(3).normalize();
        delta
            .fixed_rows_mut::<3>(3)
            .copy_from(&(direction * rotation_norm));
        let recovered = x.local_coordinates(&x.retract(&delta)).unwrap();
        assert!((recovered - delta).norm() < 1e-9, "{delta:?} → {recovered:?}");
        // The rotation increment is in the body frame.
        let body = exp_rotation(&delta.fixed_rows::<3>(3).into_owned());
        assert!(
            x.retract(&delta)
                .orientation()
                .angle_to(&(x.orientation() * body))
                < 1e-12
        );
    }
}

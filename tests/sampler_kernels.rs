//! The kernels' chart gradients against central finite differences, and the reversibility of
//! the Kameleon proposal on both spaces (the reverse of `x* = x ⊕ δ` is exactly `−δ`).

mod common;

use common::random_pose;
use graspmc::kernel::{DualQuaternionKernel, GaussianKernel, Kernel};
use graspmc::pose::TranslationWeight;
use graspmc::sampler::Kameleon;
use graspmc::space::{EuclideanSpace, PoseSpace, StateSpace, Tangent};
use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Step of the central differences: their relative error is about (h/L)², below 1e-7 for the
/// shortest length scale here (L = ℓu/√c ≈ 7 mm), their rounding about ε L/h ≈ 1e-12.
const STEP: f64 = 1e-6;

fn central_difference<S: StateSpace, K: Kernel<S::Point>>(
    space: &S,
    kernel: &K,
    x: &S::Point,
    z: &S::Point,
) -> Vec<f64> {
    (0..space.dimension())
        .map(|i| {
            let mut delta = Tangent::zeros(space.dimension());
            delta[i] = STEP;
            let forward = kernel.value(&space.retract(x, &delta), z);
            let backward = kernel.value(&space.retract(x, &-&delta), z);
            (forward - backward) / (2.0 * STEP)
        })
        .collect()
}

fn assert_gradient<S: StateSpace, K: Kernel<S::Point>>(space: &S, kernel: &K, x: &S::Point, z: &S::Point) {
    let mut analytic = vec![0.0; space.dimension()];
    kernel.gradient(x, z, &mut analytic);
    let numeric = central_difference(space, kernel, x, z);
    let scale = numeric
        .iter()
        .fold(1e-3 * kernel.value(x, z), |m, v| m.max(v.abs()));
    for (a, n) in analytic.iter().zip(&numeric) {
        assert!(
            (a - n).abs() < 1e-6 * scale,
            "analytic {analytic:?} vs numeric {numeric:?}"
        );
    }
}

#[test]
fn gaussian_kernel_gradient_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(1101);
    let space = EuclideanSpace::new(5);
    for width in [0.5, 2.0, 5.0] {
        let kernel = GaussianKernel::new(width);
        for _ in 0..50 {
            let x = DVector::from_fn(5, |_, _| rng.random_range(-2.0..2.0));
            let z = DVector::from_fn(5, |_, _| rng.random_range(-2.0..2.0));
            assert_gradient(&space, &kernel, &x, &z);
        }
    }
}

#[test]
fn dual_quaternion_kernel_gradient_matches_central_differences_through_retract() {
    let mut rng = ChaCha8Rng::seed_from_u64(1102);
    let mut signs = [0usize; 2];
    for weight in [0.0, 0.05, 0.2] {
        let translation = TranslationWeight {
            weight,
            length_unit: 0.01,
        };
        for width in [0.3, 1.0] {
            let kernel = DualQuaternionKernel::new(translation, width);
            for _ in 0..100 {
                let x = random_pose(&mut rng, 0.05);
                let z = random_pose(&mut rng, 0.05);
                // Both signs of r_w = ⟨q, q_z⟩ occur: the |·| in D flips the rotation gradient.
                signs[usize::from(x.orientation().coords.dot(&z.orientation().coords) < 0.0)] += 1;
                assert_gradient(&PoseSpace, &kernel, &x, &z);
            }
        }
    }
    assert!(signs[0] > 100 && signs[1] > 100, "sign cases {signs:?}");
}

#[test]
fn the_kameleon_move_is_undone_by_minus_delta_on_both_spaces() {
    let mut rng = ChaCha8Rng::seed_from_u64(1103);
    // R^d: x* ⊕ (−δ) = x.
    let space = EuclideanSpace::new(4);
    let mut kameleon = Kameleon::new(
        space,
        GaussianKernel::new(1.0),
        &DVector::from_element(4, 0.3),
        1.2,
    )
    .unwrap();
    kameleon.set_subsample(
        (0..20)
            .map(|_| DVector::from_fn(4, |_, _| rng.random_range(-2.0..2.0)))
            .collect(),
    );
    for _ in 0..200 {
        let x = DVector::from_fn(4, |_, _| rng.random_range(-2.0..2.0));
        let delta = draw(&kameleon.proposal_covariance(&x), &mut rng);
        let moved = space.retract(&x, &delta);
        assert!((space.retract(&moved, &-&delta) - &x).amax() < 1e-14);
        assert!((space.local_coordinates(&moved, &x).unwrap() + &delta).amax() < 1e-14);
    }
    // Poses: local_coordinates(x*, x) = −δ, and x* ⊕ (−δ) = x.
    let kernel = DualQuaternionKernel::new(TranslationWeight::default(), 0.8);
    let noise = DVector::from_vec(vec![0.01, 0.01, 0.01, 0.3, 0.3, 0.3]);
    let mut kameleon = Kameleon::new(PoseSpace, kernel, &noise, 1.0).unwrap();
    kameleon.set_subsample((0..30).map(|_| random_pose(&mut rng, 0.05)).collect());
    let mut checked = 0;
    for _ in 0..300 {
        let x = random_pose(&mut rng, 0.05);
        let delta = draw(&kameleon.proposal_covariance(&x), &mut rng);
        if !PoseSpace.in_chart_domain(&delta) {
            continue;
        }
        checked += 1;
        let moved = PoseSpace.retract(&x, &delta);
        let back = PoseSpace.local_coordinates(&moved, &x).unwrap();
        assert!((back + &delta).amax() < 1e-12, "δ = {delta}");
        let returned = PoseSpace.retract(&moved, &-&delta);
        assert!((returned.position() - x.position()).norm() < 1e-15 * (1.0 + delta.norm()) * 10.0);
        assert!(returned.rotation_angle_to(&x) < 1e-7);
    }
    assert!(checked > 250, "{checked} draws inside the chart");
}

/// A draw of `N(0, covariance)`.
fn draw(covariance: &nalgebra::DMatrix<f64>, rng: &mut ChaCha8Rng) -> DVector<f64> {
    let factor = covariance
        .clone()
        .cholesky()
        .expect("R(x) is positive definite")
        .unpack();
    let standard = DVector::from_fn(covariance.nrows(), |_, _| {
        rng.sample::<f64, _>(rand_distr::StandardNormal)
    });
    factor * standard
}

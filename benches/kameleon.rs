//! The cost of one MCMC Kameleon step without the target's: the proposal covariance `R(x)` at
//! the current and the proposed point, the draw and the acceptance test, on a target that costs
//! nothing (a constant log density, so every in-chart proposal is accepted and `R` is always
//! recomputed at the new point).
//!
//! - poses, d = 6, subsample n = 100, the dual-quaternion kernel (the learner's setting);
//! - R^d, d = 8, n = 1000, the Gaussian kernel (the banana setting of Sejdinovic et al.).

use criterion::{Criterion, criterion_group, criterion_main};
use graspmc::kernel::{DualQuaternionKernel, GaussianKernel, Kernel};
use graspmc::pose::{Pose, TranslationWeight};
use graspmc::sampler::{Kameleon, KameleonParams};
use graspmc::space::{EuclideanSpace, PoseSpace, StateSpace};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn bench_step<S: StateSpace, K: Kernel<S::Point>>(
    c: &mut Criterion,
    name: &str,
    kameleon: &Kameleon<S, K>,
    start: S::Point,
) {
    let flat = |_: &S::Point| 0.0;
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut state = kameleon.init(start, &flat).unwrap();
    c.bench_function(name, |b| {
        b.iter(|| {
            let (next, info) = kameleon.step(&mut rng, &state, &flat).unwrap();
            state = next;
            info.accepted
        })
    });
}

fn kameleon_step(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let random_pose = |rng: &mut ChaCha8Rng| {
        Pose::new(
            Vector3::from_fn(|_, _| rng.random_range(-0.05..0.05)),
            UnitQuaternion::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))),
        )
    };
    let params = KameleonParams::pose(0.002, 0.02);
    let kernel = DualQuaternionKernel::new(TranslationWeight::default(), 0.8);
    let mut poses = Kameleon::new(PoseSpace, kernel, &params.noise, params.scale).unwrap();
    poses.set_subsample((0..100).map(|_| random_pose(&mut rng)).collect());
    bench_step(
        c,
        "kameleon step, poses d=6, n=100",
        &poses,
        random_pose(&mut rng),
    );

    let params = KameleonParams::euclidean(8, 0.2);
    let mut euclidean = Kameleon::new(
        EuclideanSpace::new(8),
        GaussianKernel::new(5.0),
        &params.noise,
        params.scale,
    )
    .unwrap();
    euclidean.set_subsample(
        (0..1000)
            .map(|_| DVector::from_fn(8, |_, _| rng.random_range(-5.0..5.0)))
            .collect(),
    );
    bench_step(c, "kameleon step, R^8, n=1000", &euclidean, DVector::zeros(8));
}

criterion_group!(benches, kameleon_step);
criterion_main!(benches);

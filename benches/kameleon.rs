//! The cost of one post-burn-in MCMC Kameleon step: the proposal covariance `R(x*)` at the
//! proposed point, the draw, both proposal densities and the acceptance test, over chains of
//! many seeds (each its own subsample and start, the steps taken in turn), so that no lucky
//! draw sets the figure.
//!
//! - poses, d = 6, subsample n = 100, the dual-quaternion kernel, a target that costs nothing
//!   (the learner's setting without its evaluator);
//! - R^8, n = 1000, the Gaussian kernel of width 5 on the banana target (the setting of
//!   Sejdinovic et al., and of `kameleon_vs_numpy.py --steps`).

#[path = "../tests/common/banana.rs"]
#[allow(dead_code)] // the target alone, not its quantile check
mod banana;

use criterion::{Criterion, criterion_group, criterion_main};
use graspmc::kernel::{DualQuaternionKernel, GaussianKernel, Kernel};
use graspmc::pose::{Pose, TranslationWeight};
use graspmc::sampler::{ChainState, Kameleon, KameleonParams, KameleonState, LogDensity};
use graspmc::space::{EuclideanSpace, PoseSpace, StateSpace};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Chains of this many seeds.
const SEEDS: u64 = 32;

/// One chain: its parameters, state and generator.
struct Chain<S: StateSpace, K> {
    kameleon: Kameleon<S, K>,
    state: KameleonState<S::Point>,
    rng: ChaCha8Rng,
}

fn bench_steps<S, K, T>(c: &mut Criterion, name: &str, target: &T, mut chains: Vec<Chain<S, K>>)
where
    S: StateSpace,
    K: Kernel<S::Point>,
    T: LogDensity<S::Point, Aux = (), Error: std::fmt::Debug>,
{
    let mut turn = 0;
    let count = chains.len();
    c.bench_function(name, |b| {
        b.iter(|| {
            let chain = &mut chains[turn % count];
            turn += 1;
            let (next, info) = chain.kameleon.step(&mut chain.rng, &chain.state, target).unwrap();
            chain.state = next;
            info.accepted
        })
    });
}

/// A chain of `seed` whose subsample and start `draw` makes.
fn chain<S: StateSpace, K: Kernel<S::Point>, T: LogDensity<S::Point, Aux = (), Error: std::fmt::Debug>>(
    mut kameleon: Kameleon<S, K>,
    seed: u64,
    subsample_size: usize,
    target: &T,
    draw: impl Fn(&mut ChaCha8Rng) -> S::Point,
) -> Chain<S, K> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    kameleon.set_subsample((0..subsample_size).map(|_| draw(&mut rng)).collect());
    let start = ChainState::at(draw(&mut rng), target).unwrap();
    let mut state = kameleon.init(start);
    // The first step computes R(x) at the start: take it before measuring.
    let (next, _) = kameleon.step(&mut rng, &state, target).unwrap();
    state = next;
    Chain { kameleon, state, rng }
}

fn kameleon_steps(c: &mut Criterion) {
    let random_pose = |rng: &mut ChaCha8Rng| {
        Pose::new(
            Vector3::from_fn(|_, _| rng.random_range(-0.05..0.05)),
            UnitQuaternion::from_scaled_axis(Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0))),
        )
    };
    let flat = |_: &Pose| 0.0;
    let params = KameleonParams::pose(0.002, 0.02);
    let kernel = DualQuaternionKernel::new(TranslationWeight::default(), 0.8);
    let poses = (0..SEEDS)
        .map(|seed| {
            let kameleon = Kameleon::new(PoseSpace, kernel, &params.noise, params.scale).unwrap();
            chain(kameleon, seed, 100, &flat, random_pose)
        })
        .collect();
    bench_steps(c, "kameleon step, poses d=6, n=100", &flat, poses);

    let dimension = banana::DIMENSION;
    let params = KameleonParams::euclidean(dimension, 0.2);
    let space = EuclideanSpace::new(dimension);
    let uniform = |rng: &mut ChaCha8Rng| DVector::from_fn(dimension, |_, _| rng.random_range(-5.0..5.0));
    let euclidean = (0..SEEDS)
        .map(|seed| {
            let kameleon =
                Kameleon::new(space, GaussianKernel::new(5.0), &params.noise, params.scale).unwrap();
            chain(kameleon, seed, 1000, &banana::log_density, uniform)
        })
        .collect();
    bench_steps(
        c,
        "kameleon step, banana R^8, n=1000",
        &banana::log_density,
        euclidean,
    );
}

criterion_group!(benches, kameleon_steps);
criterion_main!(benches);

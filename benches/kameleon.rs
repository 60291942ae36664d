//! The cost of one post-burn-in MCMC Kameleon step: the proposal covariance `R(x*)` at the
//! proposed point, the draw, both proposal densities and the acceptance test, over chains of
//! many seeds (each its own subsample and start, the steps taken in turn), so that no lucky
//! draw sets the figure.
//!
//! - poses, d = 6, subsample n = 100, the dual-quaternion kernel, a target that costs nothing
//!   (the learner's setting without its evaluator);
//! - R^8, n = 1000, the Gaussian kernel of width 5 on the banana target (the setting of
//!   Sejdinovic et al., and of `kameleon_vs_numpy.py --steps`).
//!
//! Times are the thread's CPU time (`CLOCK_THREAD_CPUTIME_ID`) on Unix, so that other work on a
//! shared machine does not count; wall-clock time elsewhere.

#[path = "../tests/common/banana.rs"]
#[allow(dead_code)] // the target alone, not its quantile check
mod banana;

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::{Criterion, criterion_group, criterion_main};
use graspmc::kernel::{DualQuaternionKernel, GaussianKernel, Kernel};
use graspmc::pose::{Pose, TranslationWeight};
use graspmc::sampler::{ChainState, Kameleon, KameleonParams, KameleonState, LogDensity};
use graspmc::space::{EuclideanSpace, PoseSpace, StateSpace};
use nalgebra::{DVector, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The calling thread's CPU time in nanoseconds, on Unix.
#[cfg(unix)]
fn thread_cpu_nanoseconds() -> Option<f64> {
    let mut time = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `time` is a valid timespec to write to.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut time) };
    (status == 0).then_some(time.tv_sec as f64 * 1e9 + time.tv_nsec as f64)
}

/// No thread CPU clock here: wall-clock time is measured instead.
#[cfg(not(unix))]
fn thread_cpu_nanoseconds() -> Option<f64> {
    None
}

/// The thread's CPU time, or the wall-clock time without it.
struct CpuTime {
    wall: WallTime,
}

impl Measurement for CpuTime {
    type Intermediate = (Option<f64>, std::time::Instant);
    type Value = f64;

    fn start(&self) -> Self::Intermediate {
        (thread_cpu_nanoseconds(), std::time::Instant::now())
    }

    fn end(&self, (cpu, wall): Self::Intermediate) -> f64 {
        match (cpu, thread_cpu_nanoseconds()) {
            (Some(start), Some(end)) => end - start,
            _ => wall.elapsed().as_nanos() as f64,
        }
    }

    fn add(&self, a: &f64, b: &f64) -> f64 {
        a + b
    }

    fn zero(&self) -> f64 {
        0.0
    }

    fn to_f64(&self, value: &f64) -> f64 {
        *value
    }

    fn formatter(&self) -> &dyn ValueFormatter {
        self.wall.formatter()
    }
}

/// Chains of this many seeds.
const SEEDS: u64 = 32;

/// One chain: its parameters, state and generator.
struct Chain<S: StateSpace, K> {
    kameleon: Kameleon<S, K>,
    state: KameleonState<S::Point>,
    rng: ChaCha8Rng,
}

fn bench_steps<S, K, T>(c: &mut Criterion<CpuTime>, name: &str, target: &T, mut chains: Vec<Chain<S, K>>)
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

fn kameleon_steps(c: &mut Criterion<CpuTime>) {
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

criterion_group! {
    name = benches;
    config = Criterion::default().with_measurement(CpuTime { wall: WallTime });
    targets = kameleon_steps
}
criterion_main!(benches);

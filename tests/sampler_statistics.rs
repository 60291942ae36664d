//! Statistical known-answer tests of the samplers at realistic lengths (release builds only:
//! `scripts/test-all.sh` runs them with `--include-ignored`).
//!
//! - the banana of Sejdinovic et al.: MCMC Kameleon's quantile-coverage error below 0.03 and
//!   below the random walk's at the same budget;
//! - a three-Gaussian mixture in R⁶: darting recovers the weights, Kameleon alone stays in its
//!   mode;
//! - a two-mode density on R³ × SO(3): Kameleon with darting reproduces the weights, position
//!   moments and orientation moments; the Gaussian × vMF random walk the one-mode moments.

#[path = "common/banana.rs"]
mod banana;
#[path = "common/mixture.rs"]
mod mixture;

use graspmc::kernel::{DualQuaternionKernel, GaussianKernel};
use graspmc::pose::{Pose, TranslationWeight};
use graspmc::sampler::{
    DartingParams, EuclideanSampler, GaussianRandomWalk, KameleonParams, LocalAlgorithm, PoseRandomWalk,
    PoseSampler, SamplerParams, default_scale,
};
use graspmc::space::{EuclideanSpace, PoseSpace};
use nalgebra::{DVector, Matrix3, UnitQuaternion, Vector3};

/// Runs a Euclidean chain from `start` and returns its samples after burn-in.
fn euclidean_samples(
    dimension: usize,
    target: fn(&DVector<f64>) -> f64,
    start: DVector<f64>,
    params: SamplerParams<DVector<f64>, GaussianKernel, GaussianRandomWalk>,
    iterations: usize,
) -> Vec<DVector<f64>> {
    let mut sampler = EuclideanSampler::new(EuclideanSpace::new(dimension), target, start, params).unwrap();
    let mut samples = Vec::with_capacity(iterations);
    sampler.run(iterations, |x| samples.push(x.clone())).unwrap();
    samples
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn on_the_banana_kameleon_beats_the_random_walk() {
    // Sejdinovic et al.'s setting: 20 000 burn-in iterations, 40 000 samples, n = 1000, a
    // kernel of width 5, γ = 0.2, ν = 2.38/√8; the random walk at the classic 2.38/√d. The
    // error of one chain is noisy: compare the means over three chains.
    let seeds = [1, 2, 3];
    let run = |local: LocalAlgorithm<GaussianKernel, GaussianRandomWalk>, seed| {
        let params = SamplerParams {
            burn_in: 20_000,
            seed,
            ..SamplerParams::new(local)
        };
        let samples = euclidean_samples(
            banana::DIMENSION,
            banana::log_density,
            DVector::zeros(8),
            params,
            40_000,
        );
        banana::quantile_error(&samples)
    };
    let kameleon = || LocalAlgorithm::Kameleon {
        kernel: GaussianKernel::new(5.0),
        params: KameleonParams {
            subsample_size: 1000,
            median_heuristic: false,
            ..KameleonParams::euclidean(banana::DIMENSION, 0.2)
        },
    };
    let walk = || LocalAlgorithm::RandomWalk(GaussianRandomWalk::isotropic(8, default_scale(8)).unwrap());
    let kameleon_errors: Vec<f64> = seeds.iter().map(|&seed| run(kameleon(), seed)).collect();
    let walk_errors: Vec<f64> = seeds.iter().map(|&seed| run(walk(), seed)).collect();
    println!("quantile errors: Kameleon {kameleon_errors:.4?}, random walk {walk_errors:.4?}");
    assert!(
        kameleon_errors.iter().all(|e| *e < 0.03),
        "Kameleon {kameleon_errors:?}"
    );
    let mean = |errors: &[f64]| errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(
        mean(&kameleon_errors) < mean(&walk_errors),
        "Kameleon {kameleon_errors:?} vs random walk {walk_errors:?}"
    );
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn darting_recovers_the_mixture_weights_and_a_local_chain_stays_in_its_mode() {
    let kameleon = || LocalAlgorithm::Kameleon {
        kernel: GaussianKernel::new(1.0),
        params: KameleonParams::euclidean(mixture::DIMENSION, 0.3),
    };
    // The chain starts in the lightest component; the region covariances are estimated.
    let start = mixture::means()[0].clone();
    let darting = SamplerParams {
        darting: Some(DartingParams {
            radius: 2.5,
            ..DartingParams::new(mixture::means())
        }),
        burn_in: 10_000,
        seed: 1401,
        ..SamplerParams::new(kameleon())
    };
    let samples = euclidean_samples(
        mixture::DIMENSION,
        mixture::log_density,
        start.clone(),
        darting,
        40_000,
    );
    let fractions = mixture::component_fractions(&samples);
    println!(
        "with darting: fractions {fractions:.3?}, weights {:?}",
        mixture::WEIGHTS
    );
    for (fraction, weight) in fractions.iter().zip(mixture::WEIGHTS) {
        assert!((fraction - weight).abs() < 0.05, "fractions {fractions:?}");
    }
    let local = SamplerParams {
        burn_in: 10_000,
        seed: 1402,
        ..SamplerParams::new(kameleon())
    };
    let samples = euclidean_samples(mixture::DIMENSION, mixture::log_density, start, local, 40_000);
    let fractions = mixture::component_fractions(&samples);
    println!("without darting: fractions {fractions:.3?}");
    assert!(fractions[0] > 0.999, "fractions {fractions:?}");
}

/// One mode of the pose target: position `N(mean, s² I)`, orientation density
/// `∝ exp(κ ⟨q, orientation⟩²)` with respect to Haar measure.
struct PoseMode {
    weight: f64,
    position: Vector3<f64>,
    position_sd: f64,
    orientation: UnitQuaternion<f64>,
    concentration: f64,
    /// `log ∫ e^{κt²} dHaar`, computed once.
    log_orientation_normaliser: f64,
}

impl PoseMode {
    /// `∫_{SO(3)} f(t) e^{κt²} dHaar` with `t = |⟨q, μ⟩|`, whose law under the normalised Haar
    /// measure is `(4/π) √(1 − t²) dt` on `[0, 1]`; with `t = cos φ` the integrand is smooth.
    fn orientation_integral(&self, f: impl Fn(f64) -> f64) -> f64 {
        let intervals = 4000;
        let h = std::f64::consts::FRAC_PI_2 / intervals as f64;
        let g = |phi: f64| {
            let t = phi.cos();
            f(t) * (self.concentration * t * t).exp() * phi.sin().powi(2) * 4.0 / std::f64::consts::PI
        };
        let inner: f64 = (1..intervals)
            .map(|i| g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
            .sum();
        (g(0.0) + inner + g(std::f64::consts::FRAC_PI_2)) * h / 3.0
    }

    /// `log(weight · density)`, normalised.
    fn log_density(&self, x: &Pose) -> f64 {
        let variance = self.position_sd * self.position_sd;
        let t = x.orientation().coords.dot(&self.orientation.coords);
        self.weight.ln()
            - 1.5 * (std::f64::consts::TAU * variance).ln()
            - 0.5 * (x.position() - self.position).norm_squared() / variance
            - self.log_orientation_normaliser
            + self.concentration * t * t
    }

    /// `E[⟨q, μ⟩²]` under this mode.
    fn expected_alignment(&self) -> f64 {
        self.orientation_integral(|t| t * t) / self.orientation_integral(|_| 1.0)
    }

    fn pose(&self) -> Pose {
        Pose::new(self.position, self.orientation)
    }
}

fn pose_modes() -> [PoseMode; 2] {
    let modes = [
        PoseMode {
            weight: 0.4,
            position: Vector3::zeros(),
            position_sd: 0.01,
            orientation: UnitQuaternion::identity(),
            concentration: 20.0,
            log_orientation_normaliser: 0.0,
        },
        PoseMode {
            weight: 0.6,
            position: Vector3::new(0.05, 0.0, 0.02),
            position_sd: 0.007,
            orientation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.0),
            concentration: 40.0,
            log_orientation_normaliser: 0.0,
        },
    ];
    modes.map(|mode| PoseMode {
        log_orientation_normaliser: mode.orientation_integral(|_| 1.0).ln(),
        ..mode
    })
}

fn pose_log_density(modes: &[PoseMode], x: &Pose) -> f64 {
    let terms: Vec<f64> = modes.iter().map(|m| m.log_density(x)).collect();
    let largest = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    largest + terms.iter().map(|t| (t - largest).exp()).sum::<f64>().ln()
}

/// Checks each mode's share, position mean and variance, `E[⟨q, μ⟩²]` and the mean rotation
/// axis of `samples` (assigned to the mode of the nearest orientation).
fn assert_pose_moments(name: &str, modes: &[PoseMode], samples: &[Pose]) {
    for (k, mode) in modes.iter().enumerate() {
        let mine: Vec<&Pose> = samples
            .iter()
            .filter(|x| {
                let angles: Vec<f64> = modes
                    .iter()
                    .map(|m| x.orientation().angle_to(&m.orientation))
                    .collect();
                angles.iter().all(|a| *a >= angles[k])
            })
            .collect();
        let n = mine.len() as f64;
        let share = n / samples.len() as f64;
        let mean = mine.iter().fold(Vector3::zeros(), |s, x| s + x.position()) / n;
        let variance = mine.iter().fold(Vector3::zeros(), |s, x| {
            let d = x.position() - mean;
            s + d.component_mul(&d)
        }) / n;
        let alignment = mine
            .iter()
            .map(|x| x.orientation().coords.dot(&mode.orientation.coords).powi(2))
            .sum::<f64>()
            / n;
        let axis = mine.iter().fold(Vector3::zeros(), |s, x| {
            let relative = mode.orientation.inverse() * *x.orientation();
            let sign = relative.quaternion().w.signum();
            s + relative.quaternion().imag() * sign
        }) / n;
        let expected_variance = mode.position_sd * mode.position_sd;
        println!(
            "{name}, mode {k}: share {share:.3} ({}), position error {:.2e} m, variance ratio {:.3?}, \
             E[<q,mu>^2] {alignment:.4} ({:.4}), mean axis {:.3?}",
            mode.weight,
            (mean - mode.position).amax(),
            (variance / expected_variance).as_slice(),
            mode.expected_alignment(),
            axis.as_slice()
        );
        assert!(
            (share - mode.weight).abs() < 0.05,
            "{name}: mode {k} share {share}"
        );
        assert!(
            (mean - mode.position).amax() < 0.25 * mode.position_sd,
            "{name}: mode {k} mean {mean}"
        );
        assert!(
            variance.iter().all(|v| (v / expected_variance - 1.0).abs() < 0.2),
            "{name}: mode {k} variance {variance}"
        );
        assert!(
            (alignment - mode.expected_alignment()).abs() < 0.1 * (1.0 - mode.expected_alignment()),
            "{name}: mode {k} E[<q,mu>^2] = {alignment}"
        );
        assert!(axis.amax() < 0.05, "{name}: mode {k} mean axis {axis}");
    }
}

fn pose_samples(
    target: impl Fn(&Pose) -> f64,
    params: SamplerParams<Pose, DualQuaternionKernel, PoseRandomWalk>,
    start: Pose,
    iterations: usize,
) -> Vec<Pose> {
    let mut sampler = PoseSampler::new(PoseSpace, target, start, params).unwrap();
    let mut samples = Vec::with_capacity(iterations);
    sampler.run(iterations, |x| samples.push(*x)).unwrap();
    let stats = sampler.stats();
    println!(
        "local acceptance {:.3}, darts accepted {} of {}",
        stats.sampling.local_accepted as f64 / stats.sampling.local_proposals as f64,
        stats.sampling.darts_accepted,
        stats.sampling.darts_attempted
    );
    samples
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn kameleon_with_darting_reproduces_a_two_mode_pose_density() {
    let modes = pose_modes();
    let local = LocalAlgorithm::Kameleon {
        kernel: DualQuaternionKernel::new(TranslationWeight::default(), 1.0),
        // ν = 2.38/√6 makes steps of radians with n = 100: learn it.
        params: KameleonParams {
            learn_scale: true,
            ..KameleonParams::pose(0.003, 0.1)
        },
    };
    let params = SamplerParams {
        darting: Some(DartingParams {
            radius: 2.0,
            probability: 0.3,
            ..DartingParams::new(modes.iter().map(PoseMode::pose).collect())
        }),
        burn_in: 5000,
        seed: 1501,
        ..SamplerParams::new(local)
    };
    let samples = pose_samples(|x| pose_log_density(&modes, x), params, modes[0].pose(), 150_000);
    assert_pose_moments("Kameleon with darting", &modes, &samples);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn the_pose_random_walk_reproduces_a_one_mode_pose_density() {
    let mut modes = pose_modes();
    modes[1].weight = 1.0;
    let mode = &modes[1..];
    let walk = PoseRandomWalk::new(Matrix3::identity() * 0.006f64.powi(2), 60.0).unwrap();
    let params = SamplerParams {
        burn_in: 2000,
        seed: 1502,
        ..SamplerParams::new(LocalAlgorithm::RandomWalk(walk))
    };
    let samples = pose_samples(|x| pose_log_density(mode, x), params, mode[0].pose(), 60_000);
    assert_pose_moments("random walk", mode, &samples);
}

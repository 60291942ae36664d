//! The driver on a correlated Gaussian in R³, with known mean and covariance: Kameleon and the
//! random walk reproduce them; the same seed gives the same chain, in one run or several; a
//! failing target stops the run cleanly and the chain continues afterwards.

use std::cell::Cell;
use std::rc::Rc;

use graspmc::kernel::GaussianKernel;
use graspmc::sampler::{
    EuclideanSampler, GaussianRandomWalk, KameleonParams, LocalAlgorithm, Phase, SamplerError, SamplerParams,
    StepError,
};
use graspmc::space::EuclideanSpace;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

fn mean() -> Vector3<f64> {
    Vector3::new(1.0, -2.0, 0.5)
}

fn covariance() -> Matrix3<f64> {
    Matrix3::new(1.0, 0.6, 0.0, 0.6, 2.0, -0.3, 0.0, -0.3, 0.5)
}

fn log_density(x: &DVector<f64>) -> f64 {
    let offset = Vector3::new(x[0], x[1], x[2]) - mean();
    -0.5 * offset.dot(&(covariance().try_inverse().unwrap() * offset))
}

fn kameleon() -> LocalAlgorithm<GaussianKernel, GaussianRandomWalk> {
    LocalAlgorithm::Kameleon {
        kernel: GaussianKernel::new(1.0),
        params: KameleonParams {
            subsample_size: 50,
            learn_scale: true,
            ..KameleonParams::euclidean(3, 0.2)
        },
    }
}

fn random_walk() -> LocalAlgorithm<GaussianKernel, GaussianRandomWalk> {
    LocalAlgorithm::RandomWalk(GaussianRandomWalk::isotropic(3, 1.0).unwrap())
}

fn sample<T: graspmc::sampler::LogDensity<DVector<f64>, Error: std::fmt::Debug>>(
    local: LocalAlgorithm<GaussianKernel, GaussianRandomWalk>,
    target: T,
    seed: u64,
    runs: &[usize],
) -> (Vec<DVector<f64>>, EuclideanSampler<T>) {
    let params = SamplerParams {
        burn_in: 1000,
        seed,
        ..SamplerParams::new(local)
    };
    let mut sampler =
        EuclideanSampler::new(EuclideanSpace::new(3), target, DVector::zeros(3), params).unwrap();
    let mut samples = Vec::new();
    for &iterations in runs {
        sampler.run(iterations, |x| samples.push(x.clone())).unwrap();
    }
    (samples, sampler)
}

/// Sample mean and covariance.
fn moments(samples: &[DVector<f64>]) -> (Vector3<f64>, Matrix3<f64>) {
    let n = samples.len() as f64;
    let mean = samples
        .iter()
        .fold(Vector3::zeros(), |s, x| s + Vector3::new(x[0], x[1], x[2]))
        / n;
    let covariance = samples.iter().fold(Matrix3::zeros(), |s, x| {
        let d = Vector3::new(x[0], x[1], x[2]) - mean;
        s + d * d.transpose()
    }) / n;
    (mean, covariance)
}

/// 10 000 correlated samples have an effective size of a few hundred to a few thousand:
/// the tolerances are about four standard errors of an effective size of 500.
fn assert_moments(samples: &[DVector<f64>], name: &str) {
    let (m, c) = moments(samples);
    let mean_error = (m - mean()).amax();
    let covariance_error = (c - covariance()).amax();
    println!("{name}: mean error {mean_error:.3}, covariance error {covariance_error:.3}");
    assert!(mean_error < 0.25, "{name}: mean {m} vs {}", mean());
    assert!(
        covariance_error < 0.45,
        "{name}: covariance {c} vs {}",
        covariance()
    );
}

#[test]
fn kameleon_reproduces_the_mean_and_covariance() {
    let (samples, sampler) = sample(kameleon(), log_density, 1301, &[10_000]);
    assert_moments(&samples, "Kameleon");
    let stats = sampler.stats();
    let acceptance = stats.sampling.local_accepted as f64 / stats.sampling.local_proposals as f64;
    assert!((0.1..0.6).contains(&acceptance), "acceptance {acceptance}");
    assert_eq!(stats.burn_in.iterations, 1000);
    assert_eq!(stats.sampling.iterations, 10_000);
    // One evaluation per iteration, plus the start point.
    assert_eq!(stats.target_evaluations, 11_001);
    let kameleon = sampler.kameleon().unwrap();
    assert_eq!(kameleon.subsample().len(), 50);
    assert!(
        kameleon.scale() != KameleonParams::euclidean(3, 0.2).scale,
        "ν was learnt"
    );
}

#[test]
fn the_random_walk_reproduces_the_mean_and_covariance() {
    let (samples, _) = sample(random_walk(), log_density, 1302, &[10_000]);
    assert_moments(&samples, "random walk");
}

#[test]
fn the_same_seed_gives_the_same_chain_in_one_run_or_several() {
    let (whole, _) = sample(kameleon(), log_density, 1303, &[500]);
    let (pieces, _) = sample(kameleon(), log_density, 1303, &[0, 200, 1, 299]);
    assert_eq!(whole, pieces);
    let (other, _) = sample(kameleon(), log_density, 1304, &[500]);
    assert_ne!(whole, other);
}

#[test]
fn a_failing_target_stops_the_run_and_the_chain_goes_on_afterwards() {
    let evaluations = Rc::new(Cell::new(0u64));
    let fail_at = Rc::new(Cell::new(1500u64));
    let target = {
        let (evaluations, fail_at) = (Rc::clone(&evaluations), Rc::clone(&fail_at));
        move |x: &DVector<f64>| {
            evaluations.set(evaluations.get() + 1);
            if evaluations.get() == fail_at.get() {
                f64::NAN
            } else {
                log_density(x)
            }
        }
    };
    let params = SamplerParams {
        burn_in: 1000,
        seed: 1305,
        ..SamplerParams::new(kameleon())
    };
    let mut sampler =
        EuclideanSampler::new(EuclideanSpace::new(3), target, DVector::zeros(3), params).unwrap();
    let mut samples = Vec::new();
    let error = sampler.run(1000, |x| samples.push(x.clone())).unwrap_err();
    // Evaluation 1500: the start point, 1000 burn-in iterations, then iteration 499.
    let SamplerError::Step {
        phase: Phase::Sampling,
        iteration: 499,
        error: StepError::InvalidValue(value),
    } = error
    else {
        panic!("unexpected error {error:?}");
    };
    assert!(value.is_nan());
    assert!(
        error.to_string().contains("in iteration 499 after burn-in"),
        "{error}"
    );
    assert_eq!(samples.len(), 498);
    assert_eq!(&samples[497], &sampler.state().point);
    assert_eq!(sampler.stats().sampling.iterations, 498);
    fail_at.set(0);
    sampler.run(2, |x| samples.push(x.clone())).unwrap();
    assert_eq!(samples.len(), 500);
    assert_eq!(sampler.stats().sampling.iterations, 500);
}

#[test]
fn parameters_out_of_their_domain_are_refused_by_name() {
    let build = |params: SamplerParams<DVector<f64>, GaussianKernel, GaussianRandomWalk>,
                 start: DVector<f64>| {
        match EuclideanSampler::new(EuclideanSpace::new(3), log_density, start, params) {
            Err(SamplerError::InvalidParameter(error)) => error.parameter,
            other => panic!("expected a parameter error, got {:?}", other.map(|_| ())),
        }
    };
    assert_eq!(build(SamplerParams::new(kameleon()), DVector::zeros(2)), "start");
    assert_eq!(
        build(SamplerParams::new(kameleon()), DVector::from_element(3, f64::NAN)),
        "start"
    );
    let no_noise = LocalAlgorithm::Kameleon {
        kernel: GaussianKernel::new(1.0),
        params: KameleonParams::euclidean(3, 0.0),
    };
    assert_eq!(build(SamplerParams::new(no_noise), DVector::zeros(3)), "noise");
    let empty_subsample = LocalAlgorithm::Kameleon {
        kernel: GaussianKernel::new(1.0),
        params: KameleonParams {
            subsample_size: 0,
            ..KameleonParams::euclidean(3, 0.1)
        },
    };
    assert_eq!(
        build(SamplerParams::new(empty_subsample), DVector::zeros(3)),
        "subsample"
    );
    let mut darting = graspmc::sampler::DartingParams::new(vec![DVector::zeros(3)]);
    darting.probability = 1.5;
    let params = SamplerParams {
        darting: Some(darting.clone()),
        ..SamplerParams::new(random_walk())
    };
    assert_eq!(build(params, DVector::zeros(3)), "dart_probability");
    darting.probability = 0.5;
    darting.covariances = Some(vec![DMatrix::identity(3, 3), DMatrix::identity(3, 3)]);
    let params = SamplerParams {
        darting: Some(darting.clone()),
        ..SamplerParams::new(random_walk())
    };
    assert_eq!(build(params, DVector::zeros(3)), "dart_covariances");
    darting.covariances = None;
    let params = SamplerParams {
        darting: Some(darting),
        burn_in: 1,
        ..SamplerParams::new(random_walk())
    };
    assert_eq!(build(params, DVector::zeros(3)), "burn_in");
}

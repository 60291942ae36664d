//! The von Mises–Fisher distribution on S³: its normaliser integrates to 1 and Wood's sampler
//! reproduces the moments of the density, integrated numerically.

use graspmc::sampler::{VonMisesFisher, log_normaliser};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand::distr::Distribution;
use rand_chacha::ChaCha8Rng;

/// `∫₀^π f(φ) e^{κ(cos φ − 1)} sin²φ dφ` by Simpson's rule: with `w = cos φ` this is
/// `e^{−κ} ∫ f e^{κw} √(1 − w²) dw`, the law of the component along the mean (the
/// surface measure of S³ is `4π √(1 − w²) dw`).
fn integrate(kappa: f64, f: impl Fn(f64) -> f64) -> f64 {
    let intervals = 20_000;
    let h = std::f64::consts::PI / intervals as f64;
    let g = |phi: f64| f(phi.cos()) * (kappa * (phi.cos() - 1.0)).exp() * phi.sin().powi(2);
    let inner: f64 = (1..intervals)
        .map(|i| g(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 })
        .sum();
    (g(0.0) + inner + g(std::f64::consts::PI)) * h / 3.0
}

const CONCENTRATIONS: [f64; 5] = [0.0, 0.5, 4.0, 60.0, 2000.0];

#[test]
fn the_normaliser_integrates_the_density_to_one() {
    for kappa in CONCENTRATIONS {
        // log ∫_{S³} C exp(κw) = log C + log 4π + κ + log ∫ e^{κ(w−1)} √(1−w²) dw.
        let log_total = log_normaliser(kappa)
            + (4.0 * std::f64::consts::PI).ln()
            + kappa
            + integrate(kappa, |_| 1.0).ln();
        assert!(log_total.abs() < 1e-9, "κ = {kappa}: log ∫ = {log_total}");
    }
}

#[test]
fn samples_have_the_moments_of_the_density() {
    let samples = 100_000;
    let mut rng = ChaCha8Rng::seed_from_u64(1201);
    let mean = UnitQuaternion::from_euler_angles(0.4, -1.1, 2.0);
    for kappa in CONCENTRATIONS {
        let mass = integrate(kappa, |_| 1.0);
        let expected_w = integrate(kappa, |w| w) / mass;
        let expected_w2 = integrate(kappa, |w| w * w) / mass;
        let sd_of_mean = ((expected_w2 - expected_w * expected_w) / samples as f64).sqrt();
        let distribution = VonMisesFisher::new(mean, kappa).unwrap();
        let mut sum_w = 0.0;
        let mut sum_direction = Vector3::zeros();
        let mut sum_squares = Vector3::zeros();
        for _ in 0..samples {
            let x: UnitQuaternion<f64> = distribution.sample(&mut rng);
            // The draw relative to the mean, μ⁻¹ ⊗ x: its scalar part is ⟨μ, x⟩.
            let relative: Quaternion<f64> = mean.inverse().into_inner() * x.into_inner();
            sum_w += relative.w;
            sum_direction += relative.imag();
            sum_squares += relative.imag().component_mul(&relative.imag());
        }
        let n = samples as f64;
        let mean_w = sum_w / n;
        // Five standard errors: a correct sampler fails this once in 10⁶ runs.
        assert!(
            (mean_w - expected_w).abs() < 5.0 * sd_of_mean,
            "κ = {kappa}: E[w] = {mean_w}, expected {expected_w} ± {sd_of_mean}"
        );
        // The vector part is isotropic: mean 0 and equal second moments (1 − E[w²])/3.
        let per_axis = (1.0 - expected_w2) / 3.0;
        let sd_axis = (per_axis / n).sqrt();
        for axis in 0..3 {
            assert!(
                (sum_direction[axis] / n).abs() < 5.0 * sd_axis,
                "κ = {kappa}: E[v] = {}",
                sum_direction / n
            );
            let second = sum_squares[axis] / n;
            assert!(
                (second - per_axis).abs() < 0.03 * per_axis + 1e-6,
                "κ = {kappa}: E[v_{axis}²] = {second}, expected {per_axis}"
            );
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_draws() {
    let distribution = VonMisesFisher::about_identity(3.0).unwrap();
    let draws = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..10)
            .map(|_| distribution.sample(&mut rng))
            .collect::<Vec<UnitQuaternion<f64>>>()
    };
    assert_eq!(draws(1202), draws(1202));
    assert_ne!(draws(1202), draws(1203));
}

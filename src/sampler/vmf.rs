//! The von Mises–Fisher distribution on the unit quaternions S³ (m = 4), sampled by Wood's
//! algorithm.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::distr::Distribution;
use rand::{Rng, RngExt};
use rand_distr::Beta;

use super::ParamError;

/// `vMF(μ, κ)` on S³: density `C₄(κ) exp(κ ⟨μ, x⟩)` with respect to the surface measure of
/// S³, `C₄(κ) = κ / (4π² I₁(κ))` ([`log_normaliser`]).
///
/// A draw is `μ ⊗ X` with `X ~ vMF((1,0,0,0), κ)`, whose scalar part `w` has density
/// `∝ exp(κ w) √(1 − w²)` on `[−1, 1]` and whose vector part points uniformly. `X` and `X⁻¹`
/// have the same law, so `q* = q ⊗ X` is a symmetric random walk on the rotations.
///
/// Immutable; draws are reproducible with a seeded generator.
#[derive(Clone, Debug)]
pub struct VonMisesFisher {
    mean: UnitQuaternion<f64>,
    concentration: f64,
    /// Wood's `b`, `x₀ = (1 − b)/(1 + b)` and `c = κ x₀ + (m − 1) log(1 − x₀²)`.
    b: f64,
    x0: f64,
    c: f64,
    envelope: Beta<f64>,
}

/// m − 1 for the sphere S³ ⊂ R⁴.
const SPHERE_DIMENSION: f64 = 3.0;

impl VonMisesFisher {
    /// `vMF(mean, κ)`; `κ = 0` is the uniform distribution.
    pub fn new(mean: UnitQuaternion<f64>, concentration: f64) -> Result<Self, ParamError> {
        if !(concentration.is_finite() && concentration >= 0.0) {
            return Err(ParamError::new(
                "concentration",
                format!("must be finite and >= 0, not {concentration}"),
            ));
        }
        let m1 = SPHERE_DIMENSION;
        // b = (−2κ + √(4κ² + (m−1)²)) / (m−1), rationalised so large κ keeps its digits.
        let b = m1 / (2.0 * concentration + (4.0 * concentration * concentration + m1 * m1).sqrt());
        let x0 = (1.0 - b) / (1.0 + b);
        let c = concentration * x0 + m1 * (1.0 - x0 * x0).ln();
        let envelope = Beta::new(0.5 * m1, 0.5 * m1).expect("Beta(3/2, 3/2) is valid");
        Ok(Self {
            mean,
            concentration,
            b,
            x0,
            c,
            envelope,
        })
    }

    /// `vMF((1,0,0,0), κ)`, the distribution of the rotation increment `X`.
    pub fn about_identity(concentration: f64) -> Result<Self, ParamError> {
        Self::new(UnitQuaternion::identity(), concentration)
    }

    /// The concentration κ.
    pub fn concentration(&self) -> f64 {
        self.concentration
    }

    /// `log f(x)` for a unit quaternion `x`, with respect to the surface measure of S³ (so `x`
    /// and `−x` differ unless κ = 0).
    pub fn log_density(&self, x: &Quaternion<f64>) -> f64 {
        log_normaliser(self.concentration) + self.concentration * self.mean.coords.dot(&x.coords)
    }

    /// Wood's rejection sampler for the component `w` along the mean.
    fn sample_mean_component<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        loop {
            let z: f64 = self.envelope.sample(rng);
            let w = (1.0 - (1.0 + self.b) * z) / (1.0 - (1.0 - self.b) * z);
            let u: f64 = rng.random();
            if self.concentration * w + SPHERE_DIMENSION * (1.0 - self.x0 * w).ln() - self.c >= u.ln() {
                return w;
            }
        }
    }
}

impl Distribution<UnitQuaternion<f64>> for VonMisesFisher {
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> UnitQuaternion<f64> {
        let w = self.sample_mean_component(rng);
        // A uniform direction on S²: z uniform in [−1, 1], azimuth uniform.
        let z: f64 = rng.random_range(-1.0..=1.0);
        let azimuth: f64 = rng.random_range(0.0..std::f64::consts::TAU);
        let ring = (1.0 - z * z).max(0.0).sqrt();
        let direction = Vector3::new(ring * azimuth.cos(), ring * azimuth.sin(), z);
        let increment = Quaternion::from_parts(w, direction * (1.0 - w * w).max(0.0).sqrt());
        self.mean * UnitQuaternion::new_normalize(increment)
    }
}

/// `log C₄(κ) = log κ − log(4π²) − log I₁(κ)`, the log normaliser of `vMF(·, κ)` on S³ with
/// respect to its surface measure (`log(1/(2π²))` at κ = 0).
pub fn log_normaliser(concentration: f64) -> f64 {
    let four_pi_squared = 4.0 * std::f64::consts::PI * std::f64::consts::PI;
    if concentration < 1e-8 {
        // I₁(κ) = κ/2 (1 + κ²/8 + …): log C → −log(2π²) − κ²/8.
        return -(0.5 * four_pi_squared).ln() - concentration * concentration / 8.0;
    }
    concentration.ln() - four_pi_squared.ln() - log_bessel_i1(concentration)
}

/// `log I₁(κ)` for `κ > 0`: the power series below 50, the large-argument expansion above.
pub fn log_bessel_i1(kappa: f64) -> f64 {
    if kappa < 50.0 {
        log_bessel_i1_series(kappa)
    } else {
        log_bessel_i1_expansion(kappa)
    }
}

/// `I₁(κ) = Σ (κ/2)^(2k+1) / (k! (k+1)!)`; the terms peak near `k = κ/2`, below `e^κ`.
fn log_bessel_i1_series(kappa: f64) -> f64 {
    let quarter_square = 0.25 * kappa * kappa;
    let mut term = 0.5 * kappa;
    let mut sum = term;
    let mut k = 0.0;
    while term > sum * 1e-17 || k < 0.5 * kappa {
        k += 1.0;
        term *= quarter_square / (k * (k + 1.0));
        sum += term;
    }
    sum.ln()
}

/// `I₁(κ) ~ e^κ / √(2πκ) Σ_k (−1)^k a_k / κ^k`, `a_k = Π_{j≤k} (4 − (2j−1)²) / (8j)`; the terms
/// shrink like `k/(2κ)`, so 20 of them reach double precision from κ = 50 on.
fn log_bessel_i1_expansion(kappa: f64) -> f64 {
    let mut term = 1.0;
    let mut sum = 1.0;
    for j in 1..=20 {
        let odd = (2 * j - 1) as f64;
        term *= -(4.0 - odd * odd) / (8.0 * j as f64 * kappa);
        sum += term;
    }
    kappa - 0.5 * (std::f64::consts::TAU * kappa).ln() + sum.ln()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bessel_i1_matches_reference_values() {
        // Abramowitz & Stegun, Table 9.8: I₁(1) = 0.5651591040, I₁(10) = 2670.988304.
        assert!((log_bessel_i1(1.0).exp() - 0.565_159_103_992_485).abs() < 1e-13);
        assert!((log_bessel_i1(10.0).exp() / 2_670.988_303_701_255 - 1.0).abs() < 1e-12);
        // Both branches agree where they meet and beyond.
        for kappa in [50.0, 80.0, 300.0] {
            let (series, expansion) = (log_bessel_i1_series(kappa), log_bessel_i1_expansion(kappa));
            assert!(
                (series - expansion).abs() < 1e-13 * series,
                "κ = {kappa}: {series} vs {expansion}"
            );
        }
        // Far out the expansion stays finite where I₁ itself overflows.
        assert!(log_bessel_i1(1e6).is_finite());
    }

    #[test]
    fn the_uniform_case_is_one_over_the_area_of_s3() {
        let area = 2.0 * std::f64::consts::PI * std::f64::consts::PI;
        assert!((log_normaliser(0.0) + area.ln()).abs() < 1e-15);
        assert!((log_normaliser(1e-6) - log_normaliser(0.0)).abs() < 1e-12);
    }

    #[test]
    fn a_negative_concentration_is_refused() {
        let error = VonMisesFisher::about_identity(-1.0).unwrap_err();
        assert_eq!(error.parameter, "concentration");
    }
}

//! The banana target of Sejdinovic et al. (2014), "Kernel Adaptive Metropolis–Hastings":
//! `x = φ(y)` with `y ~ N(0, diag(V, 1, …, 1))` in R⁸ and `x₂ = y₂ + b(y₁² − V)`, b = 0.03,
//! V = 100; and the paper's measure of a sample, the quantile-coverage error. Shared by the
//! statistical tests and `examples/banana.rs`.

use nalgebra::DVector;

/// The dimension d of the banana.
pub const DIMENSION: usize = 8;
/// The bananicity b.
pub const BANANICITY: f64 = 0.03;
/// The variance V of the first coordinate.
pub const VARIANCE: f64 = 100.0;

/// `yᵀ Σ⁻¹ y` of the Gaussian pre-image `y = φ⁻¹(x)`; `χ²_d`-distributed under the target.
pub fn preimage_norm_squared(x: &DVector<f64>) -> f64 {
    let y2 = x[1] - BANANICITY * (x[0] * x[0] - VARIANCE);
    x[0] * x[0] / VARIANCE + y2 * y2 + x.rows(2, DIMENSION - 2).norm_squared()
}

/// `log π(x)` up to a constant (φ has unit Jacobian).
pub fn log_density(x: &DVector<f64>) -> f64 {
    -0.5 * preimage_norm_squared(x)
}

/// The mean over p = 0.1, 0.2, …, 0.9 of |fraction of samples in the true p-level set − p|;
/// the p-level set is where the pre-image lies inside the χ²₈ quantile of p.
pub fn quantile_error(samples: &[DVector<f64>]) -> f64 {
    let levels = 1..=9;
    let norms: Vec<f64> = samples.iter().map(preimage_norm_squared).collect();
    let errors: f64 = levels
        .clone()
        .map(|i| {
            let p = i as f64 / 10.0;
            let threshold = chi_squared_8_quantile(p);
            let inside = norms.iter().filter(|n| **n <= threshold).count() as f64 / norms.len() as f64;
            (inside - p).abs()
        })
        .sum();
    errors / levels.count() as f64
}

/// `P(χ²₈ ≤ t) = 1 − e^{−t/2} Σ_{k<4} (t/2)^k / k!`.
fn chi_squared_8_cdf(t: f64) -> f64 {
    let half = 0.5 * t;
    1.0 - (-half).exp() * (1.0 + half + half * half / 2.0 + half * half * half / 6.0)
}

/// The χ²₈ quantile of p, by bisection.
fn chi_squared_8_quantile(p: f64) -> f64 {
    let (mut low, mut high) = (0.0, 100.0);
    for _ in 0..200 {
        let middle = 0.5 * (low + high);
        if chi_squared_8_cdf(middle) < p {
            low = middle;
        } else {
            high = middle;
        }
    }
    0.5 * (low + high)
}

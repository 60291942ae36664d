//! A zero-mean multivariate normal distribution through its Cholesky factor.

use nalgebra::{DMatrix, DVector};
use rand::{Rng, RngExt};
use rand_distr::StandardNormal;

use super::ParamError;

/// `N(0, Σ)` with `Σ = L Lᵀ`: draws `L ε` and evaluates the log density exactly.
#[derive(Clone, Debug, PartialEq)]
pub struct CentredGaussian {
    factor: DMatrix<f64>,
    log_normaliser: f64,
}

impl CentredGaussian {
    /// `N(0, covariance)`; `None` unless the covariance is symmetric positive definite (as
    /// far as its Cholesky factorisation can tell).
    pub fn new(covariance: DMatrix<f64>) -> Option<Self> {
        let dimension = covariance.nrows();
        if !covariance.iter().all(|v| v.is_finite()) {
            return None;
        }
        let factor = covariance.cholesky()?.unpack();
        let log_determinant_half: f64 = factor.diagonal().iter().map(|v| v.ln()).sum();
        let log_normaliser =
            -log_determinant_half - 0.5 * dimension as f64 * (2.0 * std::f64::consts::PI).ln();
        Some(Self {
            factor,
            log_normaliser,
        })
    }

    /// `N(0, covariance)` for a covariance given from outside: refused, naming `parameter`,
    /// unless it is symmetric, finite and positive definite.
    pub fn checked(covariance: DMatrix<f64>, parameter: &'static str) -> Result<Self, ParamError> {
        if covariance != covariance.transpose() {
            return Err(ParamError::new(parameter, "is not symmetric"));
        }
        Self::new(covariance).ok_or_else(|| ParamError::new(parameter, "is not finite and positive definite"))
    }

    /// The lower-triangular factor `L`.
    pub fn factor(&self) -> &DMatrix<f64> {
        &self.factor
    }

    /// `log(√det Σ)`, the log of the volume factor `Π √λ_k`.
    pub fn log_sqrt_determinant(&self) -> f64 {
        self.factor.diagonal().iter().map(|v| v.ln()).sum()
    }

    /// A draw `L ε`, `ε ~ N(0, I)`.
    pub fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> DVector<f64> {
        let standard = DVector::from_fn(self.factor.nrows(), |_, _| rng.sample::<f64, _>(StandardNormal));
        &self.factor * standard
    }

    /// `L⁻¹ x`, the standardised coordinates of `x`.
    pub fn standardise(&self, x: &DVector<f64>) -> DVector<f64> {
        self.factor
            .solve_lower_triangular(x)
            .expect("a Cholesky factor has a positive diagonal")
    }

    /// `log N(x; 0, Σ)`.
    pub fn log_density(&self, x: &DVector<f64>) -> f64 {
        self.log_normaliser - 0.5 * self.standardise(x).norm_squared()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_density_of_a_hand_computed_case() {
        // Σ = diag(4, 1): log N((2, 1)) = −½(1 + 1) − ½ log(4) − log(2π).
        let gaussian =
            CentredGaussian::new(DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 1.0]))).unwrap();
        let expected = -1.0 - 0.5 * 4f64.ln() - (2.0 * std::f64::consts::PI).ln();
        assert!((gaussian.log_density(&DVector::from_vec(vec![2.0, 1.0])) - expected).abs() < 1e-14);
        assert!((gaussian.log_sqrt_determinant() - 2f64.ln()).abs() < 1e-15);
    }

    #[test]
    fn indefinite_and_non_finite_covariances_are_refused() {
        let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert!(CentredGaussian::new(indefinite).is_none());
        let nan = DMatrix::from_row_slice(1, 1, &[f64::NAN]);
        assert!(CentredGaussian::new(nan).is_none());
    }
}

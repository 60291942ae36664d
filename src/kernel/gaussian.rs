//! The Gaussian kernel on R^d.

use nalgebra::DVector;

use super::Kernel;
use super::kernel_function::checked_width;

/// `k(x, z) = exp(−|x − z|² / (2σ²))` on R^d, with gradient `∇_x k = k (z − x) / σ²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussianKernel {
    width: f64,
    /// `1/σ²`.
    inverse_variance: f64,
}

impl GaussianKernel {
    /// The Gaussian kernel of width `σ`.
    ///
    /// # Panics
    /// If `width` is not finite and positive.
    pub fn new(width: f64) -> Self {
        let width = checked_width(width);
        Self {
            width,
            inverse_variance: 1.0 / (width * width),
        }
    }
}

impl Kernel<DVector<f64>> for GaussianKernel {
    #[inline]
    fn distance_squared(&self, x: &DVector<f64>, z: &DVector<f64>) -> f64 {
        x.as_slice()
            .iter()
            .zip(z.as_slice())
            .map(|(a, b)| (a - b) * (a - b))
            .sum()
    }

    fn width(&self) -> f64 {
        self.width
    }

    fn set_width(&mut self, width: f64) {
        *self = Self::new(width);
    }

    #[inline]
    fn gradient(&self, x: &DVector<f64>, z: &DVector<f64>, gradient: &mut [f64]) {
        let mut distance_squared = 0.0;
        for ((g, a), b) in gradient.iter_mut().zip(x.as_slice()).zip(z.as_slice()) {
            *g = b - a;
            distance_squared += *g * *g;
        }
        let factor = (-0.5 * distance_squared * self.inverse_variance).exp() * self.inverse_variance;
        gradient.iter_mut().for_each(|g| *g *= factor);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_value_and_gradient() {
        let kernel = GaussianKernel::new(2.0);
        let x = DVector::from_vec(vec![1.0, 0.0]);
        let z = DVector::from_vec(vec![1.0, 2.0]);
        // |x − z|² = 4, σ² = 4: k = exp(−1/2); ∇ = k (0, 2)/4.
        let k = (-0.5f64).exp();
        assert!((kernel.value(&x, &z) - k).abs() < 1e-15);
        let mut gradient = [0.0; 2];
        kernel.gradient(&x, &z, &mut gradient);
        assert_eq!(gradient[0], 0.0);
        assert!((gradient[1] - k * 0.5).abs() < 1e-15);
    }

    #[test]
    #[should_panic(expected = "finite and positive")]
    fn a_zero_width_is_refused() {
        let _ = GaussianKernel::new(0.0);
    }
}

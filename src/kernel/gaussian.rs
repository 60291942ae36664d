//! The Gaussian kernel on R^d.

use nalgebra::DVector;

use super::Kernel;
use super::exponential::exp_in_place;
use super::kernel_function::checked_width;
use super::wide_vectors::with_wide_vectors;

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

    /// Replaces each squared distance with `k/σ²` there: the gradient is this times `z − x`.
    #[inline(always)]
    fn gradient_factors<const N: usize>(&self, distances_squared: &mut [f64; N]) {
        for value in distances_squared.iter_mut() {
            *value = -0.5 * *value * self.inverse_variance;
        }
        exp_in_place(distances_squared);
        for value in distances_squared.iter_mut() {
            *value *= self.inverse_variance;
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
        let mut factor = distance_squared;
        self.gradient_factors(std::array::from_mut(&mut factor));
        gradient.iter_mut().for_each(|g| *g *= factor);
    }

    /// The subsample's coordinates, coordinate by coordinate (`z_i[j]` at `j * n + i`).
    fn subsample_layout(&self, subsample: &[DVector<f64>]) -> Vec<f64> {
        let count = subsample.len();
        let dimension = subsample.first().map_or(0, |z| z.len());
        let mut layout = vec![0.0; count * dimension];
        for (i, z) in subsample.iter().enumerate() {
            for (j, value) in z.iter().enumerate() {
                layout[j * count + i] = *value;
            }
        }
        layout
    }

    /// The same values as [`Kernel::gradient`] point by point, in passes over the contiguous
    /// coordinates that the compiler vectorises, a block of points at a time (which keeps the
    /// block in the first-level cache): the squared distances summed four coordinates a pass,
    /// the factors `k(x, z_i)/σ²` a group of [`EXPONENTIAL_GROUP`] at a time, then each
    /// coordinate's differences `z_i − x` formed again and times them (one store per entry).
    fn subsample_gradients(
        &self,
        x: &DVector<f64>,
        subsample: &[DVector<f64>],
        layout: &[f64],
        columns: &mut [f64],
    ) {
        let count = subsample.len();
        if count == 0 {
            return;
        }
        debug_assert_eq!(layout.len(), columns.len(), "a layout of another subsample");
        with_wide_vectors(
            #[inline(always)]
            || {
                for start in (0..count).step_by(GRADIENT_BLOCK) {
                    let block = start..(start + GRADIENT_BLOCK).min(count);
                    let mut factors = [0.0; GRADIENT_BLOCK];
                    let factors = &mut factors[..block.len()];
                    let coordinates = |j: usize| &layout[j * count..][block.clone()];
                    let whole = x.len() - x.len() % 4;
                    for first in (0..whole).step_by(4) {
                        let quad: [&[f64]; 4] = std::array::from_fn(|k| coordinates(first + k));
                        let x_quad = std::array::from_fn(|k| x[first + k]);
                        add_squared_differences(factors, &quad, &x_quad);
                    }
                    for j in whole..x.len() {
                        add_squared_differences(factors, &[coordinates(j)], &[x[j]]);
                    }
                    let (groups, rest) = factors.as_chunks_mut::<EXPONENTIAL_GROUP>();
                    for group in groups {
                        self.gradient_factors(group);
                    }
                    for factor in rest {
                        self.gradient_factors(std::array::from_mut(factor));
                    }
                    for (j, (column, x_j)) in columns.chunks_exact_mut(count).zip(x.iter()).enumerate() {
                        let gradients = column[block.clone()].iter_mut().zip(coordinates(j));
                        for ((g, z), f) in gradients.zip(&*factors) {
                            *g = (z - x_j) * f;
                        }
                    }
                }
            },
        );
    }
}

/// Adds `(z_j − x_j)²` for the `N` coordinates `j` in turn to each point's squared distance:
/// `coordinates[j]` holds coordinate `j` of the points, as many as `distances_squared`.
#[inline(always)]
fn add_squared_differences<const N: usize>(
    distances_squared: &mut [f64],
    coordinates: &[&[f64]; N],
    x: &[f64; N],
) {
    let coordinates = coordinates.map(|column| &column[..distances_squared.len()]);
    for (i, distance_squared) in distances_squared.iter_mut().enumerate() {
        let mut sum = *distance_squared;
        for (column, x_j) in coordinates.iter().zip(x) {
            let difference = column[i] - x_j;
            sum += difference * difference;
        }
        *distance_squared = sum;
    }
}

/// The points per block of [`GaussianKernel`]'s [`Kernel::subsample_gradients`].
const GRADIENT_BLOCK: usize = 256;

/// The factors computed together in [`GaussianKernel`]'s [`Kernel::subsample_gradients`]: four
/// AVX2 vectors, whose exponentials' long chains of dependent operations interleave.
const EXPONENTIAL_GROUP: usize = 16;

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
    fn subsample_gradients_are_the_pointwise_gradients() {
        // 3 coordinates (no whole pass of four) and 21 points (one group and a rest); 6
        // coordinates (a pass of four and two single ones) and 300 points (two blocks, the
        // second with a rest after its groups).
        for (dimension, count) in [(3, 21), (6, 300)] {
            let kernel = GaussianKernel::new(0.8);
            let point =
                |i: usize| DVector::from_fn(dimension, |j, _| ((i * 7 + j * 3) % 11) as f64 * 0.3 - 1.5);
            let subsample: Vec<_> = (0..count).map(point).collect();
            let x = DVector::from_fn(dimension, |j, _| 0.1 - 0.25 * j as f64);
            let layout = kernel.subsample_layout(&subsample);
            let mut columns = vec![f64::NAN; dimension * count];
            kernel.subsample_gradients(&x, &subsample, &layout, &mut columns);
            for (i, z) in subsample.iter().enumerate() {
                let mut gradient = vec![0.0; dimension];
                kernel.gradient(&x, z, &mut gradient);
                for (j, g) in gradient.iter().enumerate() {
                    assert_eq!(columns[j * count + i], *g, "point {i}, coordinate {j}");
                }
            }
        }
    }

    #[test]
    #[should_panic(expected = "finite and positive")]
    fn a_zero_width_is_refused() {
        let _ = GaussianKernel::new(0.0);
    }
}

//! A mixture of three well-separated isotropic Gaussians in R⁶ with unequal weights and
//! widths: the darting validation target. Shared by the statistical tests and
//! `examples/mixture.rs`.

use nalgebra::DVector;

/// The dimension of the mixture.
pub const DIMENSION: usize = 6;
/// The weights of the components.
pub const WEIGHTS: [f64; 3] = [0.2, 0.3, 0.5];
/// The standard deviations of the components.
pub const SCALES: [f64; 3] = [1.0, 0.9, 1.1];

/// The component means: the origin, 15 along the first axis, 15 along the second.
pub fn means() -> Vec<DVector<f64>> {
    (0..3)
        .map(|k| DVector::from_fn(DIMENSION, |i, _| if k > 0 && i == k - 1 { 15.0 } else { 0.0 }))
        .collect()
}

/// `log π(x)`, exactly normalised.
pub fn log_density(x: &DVector<f64>) -> f64 {
    let d = DIMENSION as f64;
    let terms: Vec<f64> = means()
        .iter()
        .zip(WEIGHTS.iter().zip(SCALES))
        .map(|(mean, (weight, scale))| {
            weight.ln()
                - d * (scale * (2.0 * std::f64::consts::PI).sqrt()).ln()
                - 0.5 * (x - mean).norm_squared() / (scale * scale)
        })
        .collect();
    let largest = terms.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    largest + terms.iter().map(|t| (t - largest).exp()).sum::<f64>().ln()
}

/// The index of the component whose mean is nearest to `x`.
pub fn nearest_component(x: &DVector<f64>) -> usize {
    let means = means();
    (0..3)
        .min_by(|&a, &b| (x - &means[a]).norm().total_cmp(&(x - &means[b]).norm()))
        .expect("three components")
}

/// The fraction of `samples` nearest to each component.
pub fn component_fractions(samples: &[DVector<f64>]) -> [f64; 3] {
    let mut counts = [0usize; 3];
    samples.iter().for_each(|x| counts[nearest_component(x)] += 1);
    counts.map(|c| c as f64 / samples.len() as f64)
}

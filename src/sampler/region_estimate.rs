//! Dart covariances estimated from chain samples near each mode, in that mode's chart.

use nalgebra::DMatrix;

use super::centred_gaussian::CentredGaussian;
use crate::space::{StateSpace, Tangent};

/// A mode needs at least this many samples per chart dimension for a covariance of its own;
/// with fewer it gets the pooled estimate.
pub const MIN_SAMPLES_PER_DIMENSION: usize = 10;

/// Covariances of the chart coordinates `ξ` of samples about the modes they were assigned to.
#[derive(Clone, Debug, PartialEq)]
pub struct RegionEstimate {
    /// Per mode: `(1/m) Σ ξξᵀ` over its `m` samples, when `m ≥ MIN_SAMPLES_PER_DIMENSION · d`
    /// and the result is positive definite; else `None`.
    pub per_mode: Vec<Option<DMatrix<f64>>>,
    /// The same over all assigned samples, each about its own mode (the shared estimate);
    /// `None` when it is not positive definite (a chain that never moved).
    pub pooled: Option<DMatrix<f64>>,
    /// How many samples each mode was assigned.
    pub counts: Vec<usize>,
}

/// Assigns each sample to the mode whose chart coordinates `ξ` minimise `distance(ξ)` (samples
/// no chart reaches are left out) and estimates second moments about the modes.
///
/// Moments are taken about the mode, not about the samples' mean: a region is centred on its
/// mode, and should cover the mass around it.
pub fn estimate_region_covariances<S: StateSpace>(
    space: &S,
    modes: &[S::Point],
    samples: &[S::Point],
    distance: impl Fn(&Tangent) -> f64,
) -> RegionEstimate {
    let dimension = space.dimension();
    let mut sums = vec![DMatrix::<f64>::zeros(dimension, dimension); modes.len()];
    let mut counts = vec![0usize; modes.len()];
    for sample in samples {
        let nearest = modes
            .iter()
            .enumerate()
            .filter_map(|(i, mode)| space.local_coordinates(mode, sample).map(|xi| (i, xi)))
            .min_by(|(_, a), (_, b)| distance(a).total_cmp(&distance(b)));
        if let Some((mode, xi)) = nearest {
            sums[mode].ger(1.0, &xi, &xi, 1.0);
            counts[mode] += 1;
        }
    }
    let positive_definite = |m: DMatrix<f64>| CentredGaussian::new(m.clone()).map(|_| m);
    let total: usize = counts.iter().sum();
    let pooled = (total > 0)
        .then(|| sums.iter().sum::<DMatrix<f64>>() / total as f64)
        .and_then(positive_definite);
    let per_mode = sums
        .into_iter()
        .zip(&counts)
        .map(|(sum, &count)| {
            (count >= MIN_SAMPLES_PER_DIMENSION * dimension)
                .then(|| sum / count as f64)
                .and_then(positive_definite)
        })
        .collect();
    RegionEstimate {
        per_mode,
        pooled,
        counts,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::EuclideanSpace;
    use nalgebra::DVector;

    #[test]
    fn samples_go_to_their_nearest_mode_and_small_groups_get_nothing_of_their_own() {
        let space = EuclideanSpace::new(1);
        let modes = [DVector::from_vec(vec![0.0]), DVector::from_vec(vec![10.0])];
        // Ten samples at ±1 around mode 0 (second moment 1), three at ±2 around mode 1.
        let mut samples: Vec<_> = (0..10)
            .map(|i| DVector::from_vec(vec![if i % 2 == 0 { 1.0 } else { -1.0 }]))
            .collect();
        samples.extend([8.0, 12.0, 12.0].map(|v| DVector::from_vec(vec![v])));
        let estimate = estimate_region_covariances(&space, &modes, &samples, |xi| xi.norm_squared());
        assert_eq!(estimate.counts, vec![10, 3]);
        assert_eq!(estimate.per_mode[0], Some(DMatrix::from_element(1, 1, 1.0)));
        assert_eq!(estimate.per_mode[1], None);
        // Pooled: (10 · 1 + 3 · 4) / 13.
        let pooled = estimate.pooled.unwrap()[(0, 0)];
        assert!((pooled - 22.0 / 13.0).abs() < 1e-15);
    }

    #[test]
    fn a_chain_that_never_moved_gives_no_estimate() {
        let space = EuclideanSpace::new(2);
        let modes = [DVector::from_vec(vec![0.0, 0.0])];
        let samples = vec![DVector::from_vec(vec![0.5, 0.5]); 50];
        let estimate = estimate_region_covariances(&space, &modes, &samples, |xi| xi.norm_squared());
        assert_eq!(estimate.pooled, None);
        assert_eq!(estimate.per_mode, vec![None]);
    }
}

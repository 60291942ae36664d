//! The median heuristic for a kernel's width.

use super::Kernel;

/// At most this many points (the first ones) enter [`median_heuristic_width`], which bounds its
/// cost at `MEDIAN_HEURISTIC_POINTS²/2` distances; a random subsample's first points are a
/// random subset of it.
pub const MEDIAN_HEURISTIC_POINTS: usize = 256;

/// The median heuristic: `w = sqrt(median D(z_i, z_j))` over the pairs `i < j` of the first
/// [`MEDIAN_HEURISTIC_POINTS`] points with `D > 0`, so that `k = exp(−1/2)` at the median
/// distance. Pairs at distance 0 (a chain's repeated states) are left out.
///
/// The upper median is taken for an even count. `None` when no pair is at a positive distance.
pub fn median_heuristic_width<P, K: Kernel<P>>(kernel: &K, points: &[P]) -> Option<f64> {
    let points = &points[..points.len().min(MEDIAN_HEURISTIC_POINTS)];
    let mut distances: Vec<f64> = points
        .iter()
        .enumerate()
        .flat_map(|(i, a)| points[i + 1..].iter().map(move |b| (a, b)))
        .map(|(a, b)| kernel.distance_squared(a, b))
        .filter(|d| *d > 0.0 && d.is_finite())
        .collect();
    if distances.is_empty() {
        return None;
    }
    let middle = distances.len() / 2;
    let (_, median, _) = distances.select_nth_unstable_by(middle, f64::total_cmp);
    Some(median.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::GaussianKernel;
    use nalgebra::DVector;

    #[test]
    fn median_of_hand_computed_distances() {
        let point = |x: f64| DVector::from_vec(vec![x]);
        // Points 0, 1, 3, 3: positive squared distances 1, 9, 9, 4, 4 (the 3–3 pair is 0);
        // sorted 1, 4, 4, 9, 9, median 4, width 2.
        let points = [point(0.0), point(1.0), point(3.0), point(3.0)];
        let kernel = GaussianKernel::new(1.0);
        assert_eq!(median_heuristic_width(&kernel, &points), Some(2.0));
        assert_eq!(median_heuristic_width(&kernel, &points[2..]), None);
        assert_eq!(median_heuristic_width(&kernel, &points[..1]), None);
    }
}

//! Affine rank of a wrench set: the dimension of its affine hull.

use nalgebra::DMatrix;

use super::Wrench;

/// Relative singular-value threshold of the affine rank: a direction counts when its singular
/// value (of the centred wrench matrix) exceeds this times the largest one. Sets flatter than
/// that are treated as flat: rank < 6 and ε = 0, for both methods alike, so Qhull never sees them.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// Coordinates beyond `2^±OUT_OF_RANGE_EXPONENT` are scaled before the rank is taken.
const OUT_OF_RANGE_EXPONENT: i32 = 256;

/// The affine rank of `wrenches` (0 for fewer than two distinct points, at most 6): the number
/// of singular values of the centred n×6 wrench matrix above [`RANK_TOLERANCE`] times the
/// largest. Any finite coordinates will do: a set whose coordinates reach `2^±256` is first
/// scaled by a power of two (exactly), since squares of 1e154 overflow and the SVD of an
/// overflowed matrix never converges. A NaN or infinite coordinate gives 0.
pub fn affine_rank(wrenches: &[Wrench]) -> u32 {
    if wrenches.len() < 2 {
        return 0;
    }
    if !wrenches.iter().flatten().all(|c| c.is_finite()) {
        return 0;
    }
    let largest = wrenches.iter().map(|w| w.amax()).fold(0.0, f64::max);
    if largest == 0.0 {
        return 0;
    }
    let exponent = largest.log2().round() as i32;
    let unit = if exponent.abs() >= OUT_OF_RANGE_EXPONENT {
        2f64.powi(-exponent)
    } else {
        1.0
    };
    let mean = wrenches.iter().map(|w| w * unit).sum::<Wrench>() / wrenches.len() as f64;
    let centred = DMatrix::from_fn(wrenches.len(), 6, |i, j| wrenches[i][j] * unit - mean[j]);
    // The singular values of R (QR of the tall matrix) are those of the matrix: a 6×6 SVD.
    let reduced = if wrenches.len() > 6 {
        centred.qr().r()
    } else {
        centred
    };
    let singular = reduced.singular_values();
    let largest = singular.max();
    if largest == 0.0 {
        return 0;
    }
    singular.iter().filter(|&&s| s > RANK_TOLERANCE * largest).count() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(values: [f64; 6]) -> Wrench {
        Wrench::from(values)
    }

    #[test]
    fn rank_of_simple_configurations() {
        assert_eq!(affine_rank(&[]), 0);
        assert_eq!(affine_rank(&[w([1.0; 6])]), 0);
        assert_eq!(affine_rank(&[w([1.0; 6]); 9]), 0);
        let segment = [w([0.0; 6]), w([1.0, 2.0, 0.0, 0.0, 0.0, 0.0])];
        assert_eq!(affine_rank(&segment), 1);
        // The standard simplex: 7 affinely independent points.
        let mut simplex = vec![w([0.0; 6])];
        simplex.extend((0..6).map(|k| Wrench::ith(k, 1.0)));
        assert_eq!(affine_rank(&simplex), 6);
        // Points in the hyperplane x_6 = 3 (an affine, not linear, hyperplane).
        let flat: Vec<Wrench> = simplex
            .iter()
            .map(|p| w([p[0], p[1], p[2], p[3], p[4], 3.0]))
            .collect();
        assert_eq!(affine_rank(&flat), 5);
    }

    #[test]
    fn coordinates_whose_squares_overflow_or_underflow_keep_their_rank() {
        // Before the scaling, the SVD of the 1e200 simplex never converged.
        for size in [1e200, 1e-200, f64::MAX / 4.0] {
            let mut simplex = vec![w([0.0; 6])];
            simplex.extend((0..6).map(|k| Wrench::ith(k, size)));
            assert_eq!(affine_rank(&simplex), 6, "size {size:e}");
            simplex.pop();
            assert_eq!(affine_rank(&simplex), 5, "size {size:e}");
        }
        assert_eq!(affine_rank(&[w([0.0; 6]), w([f64::NAN; 6])]), 0);
        assert_eq!(affine_rank(&[w([0.0; 6]), w([f64::INFINITY; 6])]), 0);
        let one_nan = w([1.0, f64::NAN, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            affine_rank(&[w([0.0; 6]), one_nan, w([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])]),
            0
        );
    }

    #[test]
    fn tolerance_is_relative() {
        let mut simplex = vec![w([0.0; 6])];
        simplex.extend((0..6).map(|k| Wrench::ith(k, 1e6)));
        assert_eq!(affine_rank(&simplex), 6);
        // Thickness 1e-4 of a unit-sized set is a direction; 1e-11 is not.
        for (thickness, rank) in [(1e-4, 6), (1e-11, 5)] {
            let mut pts: Vec<Wrench> = (0..5).map(|k| Wrench::ith(k, 1.0)).collect();
            pts.push(w([0.0; 6]));
            pts.push(w([0.2, 0.2, 0.2, 0.2, 0.2, thickness]));
            assert_eq!(affine_rank(&pts), rank, "thickness {thickness}");
        }
    }
}

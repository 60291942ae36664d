//! The spread of learned grasps: the area of the convex hull of their positions (the circle
//! areas of the paper's Fig. 2).

use nalgebra::{Matrix3, Vector3};
use qhull::Qh;

/// Directions along which the positions spread less than this fraction of the largest spread
/// count as flat.
const FLAT_TOLERANCE: f64 = 1e-9;

/// The surface area (m²) of the convex hull of `positions`.
///
/// A flat set (all positions on one plane) has a hull of two faces, each the polygon the
/// positions span, so its area is twice the polygon's; positions on a line or at one point
/// give 0. Fewer than three positions give 0.
pub fn position_hull_area(positions: &[Vector3<f64>]) -> f64 {
    if positions.len() < 3 {
        return 0.0;
    }
    let mean = positions.iter().sum::<Vector3<f64>>() / positions.len() as f64;
    let scatter: Matrix3<f64> = positions
        .iter()
        .map(|p| (p - mean) * (p - mean).transpose())
        .sum();
    let eigen = scatter.symmetric_eigen();
    let mut order = [0, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[b].total_cmp(&eigen.eigenvalues[a]));
    let largest = eigen.eigenvalues[order[0]];
    let spanned = order
        .iter()
        .filter(|&&k| eigen.eigenvalues[k] > FLAT_TOLERANCE * largest && largest > 0.0)
        .count();
    match spanned {
        3 => hull_measures(positions.iter().map(|p| [p.x, p.y, p.z])).map_or(0.0, |(area, _)| area),
        2 => {
            let (u, v) = (
                eigen.eigenvectors.column(order[0]),
                eigen.eigenvectors.column(order[1]),
            );
            let projected = positions.iter().map(|p| [(p - mean).dot(&u), (p - mean).dot(&v)]);
            // In 2-D Qhull's "volume" is the polygon's area.
            2.0 * hull_measures(projected).map_or(0.0, |(_, area)| area)
        }
        _ => 0.0,
    }
}

/// Qhull's total facet area and volume of the hull of `points` (`D` = 2 or 3), or `None`
/// when Qhull refuses them (a set flat within its precision).
fn hull_measures<const D: usize>(points: impl Iterator<Item = [f64; D]>) -> Option<(f64, f64)> {
    let mut qh = Qh::builder()
        .compute(false)
        .qhull_args(["FA"])
        .ok()?
        .build_from_iter(points)
        .ok()?;
    qh.compute().ok()?;
    qh.prepare_output().ok()?;
    // SAFETY: `qh` is alive and finished (`prepare_output` ran without error); reading plain
    // `f64` fields of its `qhT` neither mutates nor invalidates anything. The `qhull` crate has
    // no accessors for the totals that `FA` makes `qh_prepare_output` compute.
    let (area, volume) = unsafe {
        let raw = Qh::raw_ptr(&qh);
        ((*raw).totarea, (*raw).totvol)
    };
    Some((area, volume))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_a_square_and_a_line() {
        let cube: Vec<Vector3<f64>> = (0..8)
            .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 0.02)
            .chain(std::iter::once(Vector3::repeat(0.01)))
            .collect();
        assert!((position_hull_area(&cube) - 6.0 * 0.02 * 0.02).abs() < 1e-15);
        let square: Vec<Vector3<f64>> = (0..4)
            .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, 0.5) * 0.03)
            .collect();
        assert!((position_hull_area(&square) - 2.0 * 0.03 * 0.03).abs() < 1e-15);
        let line: Vec<Vector3<f64>> = (0..5).map(|i| Vector3::x() * i as f64).collect();
        assert_eq!(position_hull_area(&line), 0.0);
        assert_eq!(position_hull_area(&cube[..2]), 0.0);
    }
}

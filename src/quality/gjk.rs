//! The force-closure pre-test: is the origin in the convex hull of the wrenches?
//!
//! GJK's distance query for a polytope given by its points, in the form of Wolfe's minimum-norm
//! point algorithm (Wolfe 1976): a *corral* (affinely independent points, at most 7 in R⁶)
//! with positive convex weights carries the current point x; each major cycle adds the support
//! point in −x, each minor cycle projects the origin onto the corral's affine hull (an
//! orthonormal frame, not Johnson's determinants, so nearly dependent corrals are detected
//! instead of silently mis-weighted) and, when that projection leaves the simplex, steps to
//! its boundary and drops the vertex whose weight vanished.
//!
//! It stops as soon as the answer is certain for ε: a hyperplane through the origin with every
//! wrench strictly on one side (not force closure, with no need to converge to the distance),
//! or a corral whose hull contains the origin within the boundary tolerance, which the
//! expanding polytope then starts from.

use super::affine::AffineFrame;
use super::{BOUNDARY_TOLERANCE, Wrench};

/// Where the origin lies relative to the convex hull of the wrenches.
#[derive(Debug, PartialEq)]
pub(crate) enum Proximity {
    /// Every wrench is strictly on the positive side of a hyperplane through the origin: the
    /// origin is outside the hull (or on it within rounding), so ε = 0.
    Separated,
    /// Indices of affinely independent wrenches whose hull contains the origin (within
    /// [`BOUNDARY_TOLERANCE`] times the wrench scale) in its relative interior.
    Touching(Vec<usize>),
    /// Rounding stopped progress (a corral turned dependent, or the iteration bound was hit).
    Stalled,
}

/// Runs the pre-test on `wrenches` (non-empty) with `scale` their largest norm.
pub(crate) fn origin_proximity(wrenches: &[Wrench], scale: f64) -> Proximity {
    let touch = BOUNDARY_TOLERANCE * scale;
    let Some(start) = (0..wrenches.len())
        .min_by(|&a, &b| wrenches[a].norm_squared().total_cmp(&wrenches[b].norm_squared()))
    else {
        return Proximity::Stalled;
    };
    let mut corral = vec![start];
    let mut weights = vec![1.0];
    let mut x = wrenches[start];
    for _major in 0..10 * wrenches.len() + 50 {
        if x.norm() <= touch {
            return Proximity::Touching(corral);
        }
        let (support, lowest) = support_min(wrenches, &x);
        if lowest > 0.0 {
            return Proximity::Separated;
        }
        if corral.contains(&support) {
            return Proximity::Stalled;
        }
        corral.push(support);
        weights.push(0.0);
        loop {
            let mut points = [Wrench::zeros(); 8];
            for (slot, &index) in points.iter_mut().zip(&corral) {
                *slot = wrenches[index];
            }
            let Some(frame) = AffineFrame::new(&points[..corral.len()]) else {
                return Proximity::Stalled;
            };
            let (affine, nearest) = frame.nearest_to_origin();
            let affine = &affine[..corral.len()];
            if affine.iter().all(|&a| a > 0.0) {
                weights.copy_from_slice(affine);
                x = nearest;
                break;
            }
            // Step from x (carried by `weights`) towards the affine minimiser until a weight
            // reaches zero, and drop that vertex; the next minor cycle projects again.
            let (step, leaving) = weights
                .iter()
                .zip(affine)
                .enumerate()
                .filter(|(_, (_, a))| **a <= 0.0)
                .map(|(i, (&w, &a))| (w / (w - a), i))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .expect("some affine coordinate is not positive");
            for (w, &a) in weights.iter_mut().zip(affine) {
                *w += step * (a - *w);
            }
            weights[leaving] = 0.0;
            let mut i = 0;
            while i < corral.len() {
                if weights[i] <= 0.0 {
                    corral.swap_remove(i);
                    weights.swap_remove(i);
                } else {
                    i += 1;
                }
            }
        }
    }
    Proximity::Stalled
}

/// The index of the wrench minimising `⟨w, direction⟩` (lowest index on ties) and that value.
fn support_min(wrenches: &[Wrench], direction: &Wrench) -> (usize, f64) {
    wrenches
        .iter()
        .map(|w| w.dot(direction))
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |best, (i, value)| {
                if value < best.1 { (i, value) } else { best }
            },
        )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quality::fixtures::cross_polytope;

    #[test]
    fn interior_origin_is_touching_with_a_corral_around_it() {
        let points = cross_polytope(Wrench::new(0.1, -0.05, 0.02, 0.0, 0.03, -0.01));
        let Proximity::Touching(corral) = origin_proximity(&points, 1.2) else {
            panic!("expected touching");
        };
        let corral_points: Vec<Wrench> = corral.iter().map(|&i| points[i]).collect();
        let (coefficients, nearest) = AffineFrame::new(&corral_points).unwrap().nearest_to_origin();
        assert!(nearest.norm() < 1e-12);
        assert!(coefficients[..corral.len()].iter().all(|&c| c > 0.0));
    }

    #[test]
    fn symmetric_set_ends_on_a_lower_dimensional_corral() {
        // The origin is the midpoint of ±e_k: the corral can stop at a segment.
        let Proximity::Touching(corral) = origin_proximity(&cross_polytope(Wrench::zeros()), 1.0) else {
            panic!("expected touching");
        };
        assert!((2..=7).contains(&corral.len()), "{corral:?}");
    }

    #[test]
    fn outside_origin_is_separated() {
        let points = cross_polytope(Wrench::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0 + 1e-9));
        assert_eq!(origin_proximity(&points, 2.0), Proximity::Separated);
        // Far outside along a diagonal, where the closest feature is a facet.
        let points = cross_polytope(Wrench::repeat(0.5));
        assert_eq!(origin_proximity(&points, 2.5), Proximity::Separated);
    }

    #[test]
    fn origin_on_a_facet_is_touching() {
        // Shift so that the facet Σx = 1 of the cross-polytope passes through the origin.
        let points = cross_polytope(Wrench::repeat(-1.0 / 6.0));
        assert!(matches!(origin_proximity(&points, 1.2), Proximity::Touching(_)));
    }
}

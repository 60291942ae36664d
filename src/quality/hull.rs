//! The reference computation: the full convex hull of the wrenches by Qhull, without joggling.

use qhull::{Qh, QhError};

use super::{GwsError, Wrench};

/// What the full hull tells about the origin and the Grasp Wrench Space.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HullOutcome {
    /// min over facets of the origin's signed distance to the facet hyperplane, positive
    /// inside: `min(−offset)` for Qhull's planes `n·x + offset = 0` with outward unit `n`.
    pub min_signed_distance: f64,
    /// The hull's 6-D volume (Qhull's `FA` total volume).
    pub volume: f64,
    /// The number of Qhull facets (merged, not triangulated: Qhull's default output).
    pub facet_count: u32,
}

/// Builds the hull of `wrenches` (at least 7 points of affine rank 6) with Qhull's default
/// options plus `FA` (volume): exact pre-merging (`Qx`, the default in 6-D), no joggle (`QJ`),
/// no triangulation (`Qt`).
///
/// # Errors
/// [`GwsError::Hull`] with Qhull's error code and message when Qhull fails (for example a
/// precision error, or a flat input when called on a rank-deficient set).
pub(crate) fn qhull_hull(wrenches: &[Wrench]) -> Result<HullOutcome, GwsError> {
    let builder = Qh::builder()
        .compute(false)
        .qhull_args(["FA"])
        .map_err(|e| GwsError::Hull(e.to_string()))?;
    let points = wrenches.iter().map(|w| <[f64; 6]>::from(*w));
    let mut qh = builder.build_from_iter(points).map_err(|e| hull_error(&e))?;
    qh.compute().map_err(|e| hull_error(&e))?;
    qh.prepare_output().map_err(|e| hull_error(&e))?;

    let mut min_signed_distance = f64::INFINITY;
    let mut facet_count = 0u32;
    for facet in qh.facets() {
        if facet.normal().is_none() {
            return Err(GwsError::Hull(format!("facet {} has no hyperplane", facet.id())));
        }
        min_signed_distance = min_signed_distance.min(-facet.offset());
        facet_count += 1;
    }
    // SAFETY: `qh` is alive and finished (`prepare_output` ran without error); reading a plain
    // `f64` field of its `qhT` neither mutates nor invalidates anything. The `qhull` crate has
    // no accessor for the total volume that `FA` makes `qh_prepare_output` compute.
    let volume = unsafe { (*Qh::raw_ptr(&qh)).totvol };
    Ok(HullOutcome {
        min_signed_distance,
        volume,
        facet_count,
    })
}

/// Qhull's error code and message, without the facet/ridge/vertex dumps of its `Display`.
fn hull_error(error: &QhError<'_>) -> GwsError {
    let message = error
        .error_message
        .as_deref()
        .map(str::trim)
        .unwrap_or("no message");
    GwsError::Hull(format!("qhull error code {}: {message}", error.kind.error_code()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cross-polytope `conv{±e_k}`: 12 vertices, 2⁶ = 64 simplicial facets at distance
    /// 1/√6, volume 2⁶/6! = 4/45.
    #[test]
    fn cross_polytope_matches_closed_form() {
        let points = crate::quality::fixtures::cross_polytope(Wrench::zeros());
        let hull = qhull_hull(&points).unwrap();
        assert_eq!(hull.facet_count, 64);
        assert!((hull.min_signed_distance - 1.0 / 6f64.sqrt()).abs() < 1e-14);
        assert!((hull.volume - 4.0 / 45.0).abs() < 1e-14, "{}", hull.volume);
    }

    /// The cube `[−1, 1]⁶` shifted by 0.25 along e_1: 12 merged (non-simplicial) facets, the
    /// closest, x_1 = −0.75, at distance 0.75 from the origin; volume 2⁶.
    #[test]
    fn shifted_cube_gives_merged_facets_and_signed_distance() {
        let points: Vec<Wrench> = (0..64u32)
            .map(|bits| {
                let mut w = Wrench::from_fn(|k, _| if bits >> k & 1 == 1 { 1.0 } else { -1.0 });
                w[0] += 0.25;
                w
            })
            .collect();
        let hull = qhull_hull(&points).unwrap();
        assert_eq!(hull.facet_count, 12);
        assert!((hull.min_signed_distance - 0.75).abs() < 1e-14);
        assert!((hull.volume - 64.0).abs() < 1e-12);
        // Shifted by 1.5 the origin is outside, 0.5 beyond the facet x_1 = 0.5.
        let outside: Vec<Wrench> = points.iter().map(|w| w + Wrench::ith(0, 1.25)).collect();
        let hull = qhull_hull(&outside).unwrap();
        assert!((hull.min_signed_distance + 0.5).abs() < 1e-14);
    }

    /// Without joggling Qhull refuses a flat (rank-5) input; the error carries its message.
    #[test]
    fn qhull_failure_is_an_error_with_its_message() {
        let mut points: Vec<Wrench> = (0..5).map(|k| Wrench::ith(k, 1.0)).collect();
        points.push(Wrench::zeros());
        points.push(Wrench::new(0.3, 0.3, 0.3, 0.3, 0.3, 0.0));
        points.push(Wrench::new(-0.3, 0.1, 0.2, 0.0, 0.4, 0.0));
        match qhull_hull(&points) {
            Err(GwsError::Hull(message)) => {
                assert!(message.contains("qhull error code"), "{message}");
                assert!(message.contains("QH"), "{message}");
            }
            other => panic!("expected a qhull error, got {other:?}"),
        }
    }
}

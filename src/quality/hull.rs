//! The reference computation: the full convex hull of the wrenches by Qhull, without joggling.
//!
//! Nearly degenerate but legitimate wrench sets are common: the cone edges of one contact are
//! coplanar (an affine 2-plane in 6-D), the contacts of one flat pad share their normal, and a
//! contact evaluator may report two points of one patch a few micrometres apart. Qhull then
//! merges facets; when such a merge makes a facet wider than its default bound (a few times
//! the roundoff), Qhull stops with "QH6347 … wide merge" unless `Q12` allows it. We allow it
//! and check the result instead: the hull is accepted only if every input point and vertex
//! lies within [`HULL_WIDTH_TOLERANCE`] (relative to the wrench scale) of its facets' planes,
//! which bounds the error of every facet distance, and so of ε, by that width. The input is
//! never perturbed (no joggle, `QJ`).
//!
//! Qhull never prints: both its output and its error stream go to temporary files, and only
//! the first line of an error message is kept.

use qhull::{Qh, QhError};

use super::{GwsError, Wrench};

/// The widest hull accepted, relative to the wrench scale: the largest distance of an input
/// point above, or of a vertex below, its facet's plane after Qhull's merges. It bounds the
/// error of ε computed from the hull; the fast path agrees with Qhull to the same 1e-9. On
/// ordinary sets the width is about 1e-14; a wide merge (allowed by `Q12`) reaches 1e-12.
pub(crate) const HULL_WIDTH_TOLERANCE: f64 = 1e-9;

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

/// Builds the hull of `wrenches` (at least 7 points of affine rank 6, largest norm `scale`)
/// with Qhull's default options plus `FA` (volume) and `Q12` (allow wide merges, checked
/// afterwards against [`HULL_WIDTH_TOLERANCE`]): exact pre-merging (`Qx`, the default in 6-D),
/// no joggle (`QJ`), no triangulation (`Qt`).
///
/// # Errors
/// [`GwsError::Hull`] with Qhull's error code and message when Qhull fails (for example a
/// flat input when called on a rank-deficient set), or when the hull it built is wider than
/// the tolerance.
pub(crate) fn qhull_hull(wrenches: &[Wrench], scale: f64) -> Result<HullOutcome, GwsError> {
    let builder = Qh::builder()
        .compute(false)
        .capture_stdout(true)
        .capture_stderr(true)
        .qhull_args(["FA", "Q12"])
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
    // SAFETY: `qh` is alive and finished (`prepare_output` ran without error); reading plain
    // `f64` fields of its `qhT` neither mutates nor invalidates anything. The `qhull` crate has
    // no accessor for the total volume that `FA` makes `qh_prepare_output` compute, nor for the
    // extreme point and vertex distances Qhull maintains through its merges.
    let (volume, width) = unsafe {
        let raw = &*Qh::raw_ptr(&qh);
        (
            raw.totvol,
            raw.max_outside.max(raw.max_vertex).max(-raw.min_vertex),
        )
    };
    if width.is_nan() || width > HULL_WIDTH_TOLERANCE * scale {
        return Err(GwsError::Hull(format!(
            "the hull's facets are {width:e} wide, more than {HULL_WIDTH_TOLERANCE:e} of the \
             wrench scale {scale:e}"
        )));
    }
    Ok(HullOutcome {
        min_signed_distance,
        volume,
        facet_count,
    })
}

/// Qhull's error code and the first line of its message (`QHnnnn …`), without the facet,
/// ridge and statistics dumps that follow it.
fn hull_error(error: &QhError<'_>) -> GwsError {
    let message = error
        .error_message
        .as_deref()
        .and_then(|text| text.lines().map(str::trim).find(|line| !line.is_empty()))
        .unwrap_or("no message");
    GwsError::Hull(format!("qhull error code {}: {message}", error.kind.error_code()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quality::wrench::wrench_scale as scale;

    /// The unit cross-polytope `conv{±e_k}`: 12 vertices, 2⁶ = 64 simplicial facets at distance
    /// 1/√6, volume 2⁶/6! = 4/45.
    #[test]
    fn cross_polytope_matches_closed_form() {
        let points = crate::quality::fixtures::cross_polytope(Wrench::zeros());
        let hull = qhull_hull(&points, scale(&points)).unwrap();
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
        let hull = qhull_hull(&points, scale(&points)).unwrap();
        assert_eq!(hull.facet_count, 12);
        assert!((hull.min_signed_distance - 0.75).abs() < 1e-14);
        assert!((hull.volume - 64.0).abs() < 1e-12);
        // Shifted by 1.5 the origin is outside, 0.5 beyond the facet x_1 = 0.5.
        let outside: Vec<Wrench> = points.iter().map(|w| w + Wrench::ith(0, 1.25)).collect();
        let hull = qhull_hull(&outside, scale(&outside)).unwrap();
        assert!((hull.min_signed_distance + 0.5).abs() < 1e-14);
    }

    /// Without joggling Qhull refuses a flat (rank-5) input; the error carries its message.
    #[test]
    fn qhull_failure_is_an_error_with_its_message() {
        let mut points: Vec<Wrench> = (0..5).map(|k| Wrench::ith(k, 1.0)).collect();
        points.push(Wrench::zeros());
        points.push(Wrench::new(0.3, 0.3, 0.3, 0.3, 0.3, 0.0));
        points.push(Wrench::new(-0.3, 0.1, 0.2, 0.0, 0.4, 0.0));
        match qhull_hull(&points, scale(&points)) {
            Err(GwsError::Hull(message)) => {
                assert!(message.contains("qhull error code"), "{message}");
                assert!(message.contains("QH"), "{message}");
            }
            other => panic!("expected a qhull error, got {other:?}"),
        }
    }

    /// Qhull writes nothing to the process's stdout or stderr, neither on success nor on
    /// failure. The test runs itself again as a child process (this test binary, filtered to
    /// this test) and reads the child's streams: Qhull's C code would bypass libtest's capture.
    #[test]
    fn qhull_prints_nothing() {
        const CHILD: &str = "GRASPMC_QHULL_SILENCE_CHILD";
        if std::env::var_os(CHILD).is_some() {
            let cube = crate::quality::fixtures::cross_polytope(Wrench::zeros());
            assert!(qhull_hull(&cube, 1.0).is_ok());
            let mut flat: Vec<Wrench> = (0..5).map(|k| Wrench::ith(k, 1.0)).collect();
            flat.push(Wrench::zeros());
            flat.push(Wrench::new(0.3, 0.3, 0.3, 0.3, 0.3, 0.0));
            assert!(qhull_hull(&flat, 1.0).is_err());
            return;
        }
        let output = std::process::Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "quality::hull::tests::qhull_prints_nothing"])
            .args(["--nocapture", "--test-threads=1", "-q"])
            .env(CHILD, "1")
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&output.stdout);
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(output.status.success(), "child failed:\n{stdout}\n{stderr}");
        // What remains of the child's stdout once libtest's own report is taken out.
        let foreign: Vec<&str> = stdout
            .lines()
            .filter(|line| {
                !(line.is_empty()
                    || line.starts_with("running ")
                    || line.starts_with("test result:")
                    || line.chars().all(|c| c == '.'))
            })
            .collect();
        assert!(foreign.is_empty(), "printed to stdout: {foreign:?}");
        assert!(stderr.is_empty(), "printed to stderr: {stderr}");
        assert!(stdout.contains("1 passed"), "the child ran no test:\n{stdout}");
    }
}

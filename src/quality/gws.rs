//! The Grasp Wrench Space quality ε of a set of contacts, and its diagnostics.

use super::epa::{self, Expansion};
use super::gjk::{self, Proximity};
use super::hull::qhull_hull;
use super::rank::affine_rank;
use super::wrench::wrench_scale;
use super::{Contact, GwsError, GwsMethod, GwsParams, Wrench, primitive_wrenches};

/// The origin counts as strictly inside the GWS only when it is farther than this (relative to
/// the largest wrench norm) from the boundary; closer, or outside, ε = 0 and there is no force
/// closure. Both methods apply the same rule, so an origin lying on a facet up to rounding
/// (a computed distance of ±1e-17) gives exactly 0, never a spurious tiny positive ε.
pub const BOUNDARY_TOLERANCE: f64 = 1e-12;

/// Which computation produced a [`GwsResult`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GwsPath {
    /// Fewer than 7 wrenches or affine rank below 6: the GWS has no interior, ε = 0. No hull is
    /// built by either method.
    Degenerate,
    /// The fast path proved without a hull that the origin is not strictly inside: ε = 0.
    Rejected,
    /// The fast path's expanding polytope found the nearest facet: ε > 0.
    Expanded,
    /// Qhull built the full hull: [`GwsMethod::Hull`], or the fast path's fallback. The fast
    /// path falls back when rounding defeats it: the pre-test's corral turns affinely dependent
    /// or stalls, or the expanding polytope meets a degenerate facet, a ridge it cannot pair, a
    /// convexity or growth violation beyond 1e-9 (relative), or a vertex reported beyond a
    /// facet. An origin within the boundary tolerance of a facet is *not* such a case (it is
    /// resolved as ε = 0). On the test suite's 10,000 random sets it never fell back.
    Hull,
}

/// Volume and facet count of the full hull (known only when Qhull ran).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullStats {
    /// The 6-D volume of the GWS (in the units of the scaled wrenches).
    pub volume: f64,
    /// Number of Qhull facets, merged and not triangulated (Qhull's default output, no `Qt`).
    pub facet_count: u32,
}

/// The quality of a grasp and how it was obtained.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GwsResult {
    /// ε: the radius of the largest ball about the origin inside the GWS when the origin is
    /// strictly inside (see [`BOUNDARY_TOLERANCE`]), else 0.
    pub epsilon: f64,
    /// Whether the origin is strictly inside the GWS (then `epsilon > 0`).
    pub force_closure: bool,
    /// Affine rank of the primitive wrenches (0 to 6), see [`affine_rank`](super::affine_rank).
    pub rank: u32,
    /// Number of primitive wrenches.
    pub wrench_count: usize,
    /// The smallest signed distance from the origin to a hull facet hyperplane, positive
    /// inside (`min(−offset)` over Qhull's facets; negative when the origin is outside).
    /// Known when Qhull ran ([`GwsPath::Hull`]) and on [`GwsPath::Expanded`] (where it equals
    /// ε); `None` on [`GwsPath::Degenerate`] and [`GwsPath::Rejected`].
    pub min_signed_distance: Option<f64>,
    /// Volume and facet count, only when Qhull ran ([`GwsPath::Hull`]).
    pub hull: Option<HullStats>,
    /// Which computation produced this result.
    pub path: GwsPath,
}

/// The Grasp Wrench Space quality of `contacts` (docs/design.md, "Grasp quality"): the L1
/// (Ferrari–Canny) hull of the primitive wrenches ([`primitive_wrenches`]) and ε, the distance
/// from the origin to its boundary when the origin is strictly inside, else 0.
///
/// Fewer than 7 wrenches (in particular no contact at all) or an affine rank below 6 give
/// ε = 0 without error. Deterministic; a pure function, safe to call from many threads.
///
/// # Errors
/// Invalid input, as [`primitive_wrenches`] reports it; [`GwsError::Hull`] when Qhull fails
/// ([`GwsMethod::Hull`], or a fallback of the fast path).
pub fn evaluate(contacts: &[Contact], params: &GwsParams) -> Result<GwsResult, GwsError> {
    let wrenches = primitive_wrenches(contacts, params)?;
    let degenerate = GwsResult {
        epsilon: 0.0,
        force_closure: false,
        rank: affine_rank(&wrenches),
        wrench_count: wrenches.len(),
        min_signed_distance: None,
        hull: None,
        path: GwsPath::Degenerate,
    };
    if wrenches.len() < 7 || degenerate.rank < 6 {
        return Ok(degenerate);
    }
    let scale = wrench_scale(&wrenches);
    if params.method == GwsMethod::Fast {
        match fast_epsilon(&wrenches, scale) {
            Some(Expansion::Interior(epsilon)) => {
                return Ok(GwsResult {
                    epsilon,
                    force_closure: true,
                    min_signed_distance: Some(epsilon),
                    path: GwsPath::Expanded,
                    ..degenerate
                });
            }
            Some(Expansion::Exterior) => {
                return Ok(GwsResult {
                    path: GwsPath::Rejected,
                    ..degenerate
                });
            }
            None => {}
        }
    }
    let hull = qhull_hull(&wrenches, scale)?;
    let force_closure = hull.min_signed_distance > BOUNDARY_TOLERANCE * scale;
    Ok(GwsResult {
        epsilon: if force_closure {
            hull.min_signed_distance
        } else {
            0.0
        },
        force_closure,
        min_signed_distance: Some(hull.min_signed_distance),
        hull: Some(HullStats {
            volume: hull.volume,
            facet_count: hull.facet_count,
        }),
        path: GwsPath::Hull,
        ..degenerate
    })
}

/// The fast path on a set of at least 7 wrenches of rank 6: the pre-test, then the expansion
/// from its corral. `None` when rounding defeated it (then Qhull decides).
fn fast_epsilon(wrenches: &[Wrench], scale: f64) -> Option<Expansion> {
    match gjk::origin_proximity(wrenches, scale) {
        Proximity::Separated => Some(Expansion::Exterior),
        Proximity::Touching(corral) => epa::expand(wrenches, &corral, scale),
        Proximity::Stalled => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_send_sync<T: Send + Sync>() {}

    #[test]
    fn public_types_are_send_and_sync() {
        assert_send_sync::<Contact>();
        assert_send_sync::<GwsParams>();
        assert_send_sync::<GwsResult>();
        assert_send_sync::<GwsError>();
    }

    #[test]
    fn no_contacts_is_zero_without_error() {
        for method in [GwsMethod::Fast, GwsMethod::Hull] {
            let params = GwsParams {
                method,
                ..GwsParams::default()
            };
            let result = evaluate(&[], &params).unwrap();
            assert_eq!(result.epsilon, 0.0);
            assert!(!result.force_closure);
            assert_eq!(result.rank, 0);
            assert_eq!(result.wrench_count, 0);
            assert_eq!(result.path, GwsPath::Degenerate);
        }
    }
}

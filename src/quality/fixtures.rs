//! Wrench sets with known hulls, shared by the unit tests of the quality module.

use super::Wrench;

/// The 6-D cross-polytope `±e_i` moved by `shift`: 12 points, 64 facets at distance 1/√6
/// from its centre, volume 4/45.
pub(crate) fn cross_polytope(shift: Wrench) -> Vec<Wrench> {
    (0..12)
        .map(|i| Wrench::ith(i / 2, if i % 2 == 0 { 1.0 } else { -1.0 }) + shift)
        .collect()
}

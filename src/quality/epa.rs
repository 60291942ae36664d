//! ε without the whole hull: an expanding polytope (EPA) grown from the force-closure
//! pre-test's corral towards the hull facet nearest the origin.
//!
//! The polytope P is a simplicial complex of wrench points (so P ⊂ GWS). A facet's hyperplane
//! is kept in polar form about a fixed interior point c of the first simplex,
//! `⟨a, x − c⟩ = 1`, from which its unit normal `a/|a|` (pointing away from c) and the
//! origin's signed distance `d = (1 + ⟨a, c⟩)/|a|` (positive inside) follow. Each step takes
//! the facet F with the smallest `d` and queries the support point `argmax_i ⟨w_i, a_F⟩`:
//! - if no wrench lies beyond F by more than [`COPLANAR_TOLERANCE`] (relative to the wrench
//!   scale), F's plane supports the GWS. Every facet of P has `d ≥ d_F`, so when `d_F > 0` the
//!   origin is inside P and the ball of radius `d_F` lies in P ⊂ GWS, while the supporting
//!   plane bounds ε from above by `d_F` plus the tolerance: ε = d_F. If instead
//!   `d_F ≤` [`BOUNDARY_TOLERANCE`] (relative), the origin is outside the GWS or on its boundary:
//!   ε = 0.
//! - otherwise the support point is added beneath-beyond style: the facets it sees (connected
//!   to F) are replaced by the cone from it over their horizon. A new facet's plane is found in
//!   the pencil of planes through its horizon ridge (the two old facets on either side of the
//!   ridge span it), checked by its residual at the six vertices and solved afresh when that
//!   check fails; its neighbours across the ridges through the new point are found by walking
//!   around the ridge's codimension-2 faces through the removed facets.
//!
//! Every step adds a wrench, so it ends after at most n steps. The guards against rounding —
//! a degenerate new facet, a broken ridge walk, a new facet closer than the one it replaced
//! (P only grows), a neighbour's vertex above a new facet (local convexity), a vertex of P
//! reported beyond a facet — abandon the search (`None`), and the caller falls back to Qhull.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use super::affine::{AffineFrame, solve_unit_rhs};
use super::{BOUNDARY_TOLERANCE, Wrench};

/// A wrench within this distance (relative to the wrench scale) of a facet's plane lies on it:
/// the termination test and the visibility test of the expansion.
pub(crate) const COPLANAR_TOLERANCE: f64 = 1e-13;

/// Consistency slack (relative to the wrench scale) of the rounding guards: local convexity
/// and the growth of the closest distance. Violations this large mean the polytope is wrong.
const CONSISTENCY_TOLERANCE: f64 = 1e-9;

/// Largest residual `|⟨a, v − c⟩ − 1|` at a facet's vertices accepted from the pencil
/// construction before the plane is solved afresh.
const RESIDUAL_TOLERANCE: f64 = 1e-14;

/// Marks a neighbour slot not yet linked.
const UNLINKED: u32 = u32::MAX;

/// How the search ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Expansion {
    /// A supporting facet at this distance (> the boundary tolerance) is the nearest: ε.
    Interior(f64),
    /// A supporting facet has the origin outside or within the boundary tolerance: ε = 0.
    Exterior,
}

/// One facet: a 5-simplex of wrench indices with its hyperplane and neighbours.
#[derive(Debug)]
struct Facet {
    vertices: [u32; 6],
    /// `neighbors[k]`: the facet across the ridge that omits `vertices[k]`. Once the facet
    /// is removed, a horizon slot is redirected to the new facet built on that ridge.
    neighbors: [u32; 6],
    /// `a` of the polar form `⟨a, x − c⟩ = 1`.
    polar: Wrench,
    /// `1 + ⟨a, c⟩`: a point x is beyond the plane by `(⟨a, x⟩ − offset) / |a|`.
    offset: f64,
    inverse_norm: f64,
    alive: bool,
}

impl Facet {
    /// The origin's signed distance to the plane, positive inside.
    fn distance(&self) -> f64 {
        self.offset * self.inverse_norm
    }

    /// How far `x` lies beyond the plane (negative beneath it).
    fn height(&self, x: &Wrench) -> f64 {
        (self.polar.dot(x) - self.offset) * self.inverse_norm
    }

    fn slot_of(&self, vertex: u32) -> Option<usize> {
        self.vertices.iter().position(|&v| v == vertex)
    }
}

/// Heap key: smallest distance first, then lowest index (determinism).
#[derive(PartialEq)]
struct Nearest(f64, u32);

impl Eq for Nearest {}

impl Ord for Nearest {
    fn cmp(&self, other: &Self) -> Ordering {
        other.0.total_cmp(&self.0).then(other.1.cmp(&self.1))
    }
}

impl PartialOrd for Nearest {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// The polytope under expansion.
struct Polytope<'a> {
    wrenches: &'a [Wrench],
    interior: Wrench,
    facets: Vec<Facet>,
    is_vertex: Vec<bool>,
    heap: BinaryHeap<Nearest>,
    coplanar: f64,
    slack: f64,
    /// Scratch of `add_point`: the removed facets, and the horizon as (removed facet, slot).
    visible: Vec<u32>,
    horizon: Vec<(u32, usize)>,
}

/// Expands from `corral` (affinely independent wrench indices whose hull holds the origin, as
/// returned by the pre-test) over `wrenches` with largest norm `scale`. `None` when rounding
/// made the search unreliable.
pub(crate) fn expand(wrenches: &[Wrench], corral: &[usize], scale: f64) -> Option<Expansion> {
    let simplex = initial_simplex(wrenches, corral, scale)?;
    let mut polytope = Polytope::new(wrenches, &simplex, scale)?;
    let boundary = BOUNDARY_TOLERANCE * scale;
    for _step in 0..=wrenches.len() {
        let closest = polytope.closest()?;
        let facet = &polytope.facets[closest as usize];
        let (support, _) = support_max(wrenches, &facet.polar);
        if facet.height(&wrenches[support]) <= polytope.coplanar {
            // Report the distance of a freshly solved plane, not of a pencil construction.
            let distance = polytope.solved(facet.vertices)?.distance();
            return Some(if distance > boundary {
                Expansion::Interior(distance)
            } else {
                Expansion::Exterior
            });
        }
        if polytope.is_vertex[support] {
            return None;
        }
        polytope.add_point(closest, support)?;
    }
    None
}

/// The corral completed to a 6-simplex: in each direction orthogonal to the current affine
/// hull, the wrench farthest from it (on either side).
fn initial_simplex(wrenches: &[Wrench], corral: &[usize], scale: f64) -> Option<[u32; 7]> {
    let mut simplex: Vec<usize> = corral.to_vec();
    while simplex.len() < 7 {
        let points: Vec<Wrench> = simplex.iter().map(|&i| wrenches[i]).collect();
        let direction = AffineFrame::new(&points)?.orthogonal_direction()?;
        let base = points[0].dot(&direction);
        let (farthest, spread) = wrenches
            .iter()
            .map(|w| (w.dot(&direction) - base).abs())
            .enumerate()
            .fold((0, 0.0), |best, (i, s)| if s > best.1 { (i, s) } else { best });
        if spread <= CONSISTENCY_TOLERANCE * scale {
            return None;
        }
        simplex.push(farthest);
    }
    let mut out = [0u32; 7];
    for (slot, &index) in out.iter_mut().zip(&simplex) {
        *slot = u32::try_from(index).ok()?;
    }
    Some(out)
}

impl<'a> Polytope<'a> {
    /// The simplex as a polytope: facet k omits vertex k, and its neighbour across the ridge
    /// that omits vertex j is facet j.
    fn new(wrenches: &'a [Wrench], simplex: &[u32; 7], scale: f64) -> Option<Self> {
        let interior = simplex.iter().map(|&i| wrenches[i as usize]).sum::<Wrench>() / 7.0;
        let mut polytope = Self {
            wrenches,
            interior,
            facets: Vec::with_capacity(256),
            is_vertex: vec![false; wrenches.len()],
            heap: BinaryHeap::with_capacity(256),
            coplanar: COPLANAR_TOLERANCE * scale,
            slack: CONSISTENCY_TOLERANCE * scale,
            visible: Vec::new(),
            horizon: Vec::new(),
        };
        for &v in simplex {
            polytope.is_vertex[v as usize] = true;
        }
        for omitted in 0..7u32 {
            let mut vertices = [0u32; 6];
            let mut neighbors = [0u32; 6];
            for (slot, j) in (0..7u32).filter(|&j| j != omitted).enumerate() {
                vertices[slot] = simplex[j as usize];
                neighbors[slot] = j;
            }
            let mut facet = polytope.solved(vertices)?;
            facet.neighbors = neighbors;
            polytope.push(facet);
        }
        Some(polytope)
    }

    /// The facet on `vertices` with its plane solved from scratch (neighbours unlinked);
    /// `None` if the vertices are (nearly) affinely dependent.
    fn solved(&self, vertices: [u32; 6]) -> Option<Facet> {
        let rows = vertices.map(|v| self.wrenches[v as usize] - self.interior);
        Some(self.facet_with_polar(vertices, solve_unit_rhs(&rows)?))
    }

    fn facet_with_polar(&self, vertices: [u32; 6], polar: Wrench) -> Facet {
        Facet {
            vertices,
            neighbors: [UNLINKED; 6],
            polar,
            offset: 1.0 + polar.dot(&self.interior),
            inverse_norm: 1.0 / polar.norm(),
            alive: true,
        }
    }

    /// The facet replacing `removed` over its ridge opposite `slot`, whose other side is
    /// `beneath`, with `apex` in place of the omitted vertex: its plane from the pencil through
    /// the ridge when that is accurate, else solved.
    fn cone_facet(&self, removed: &Facet, beneath: &Facet, slot: usize, apex: u32) -> Option<Facet> {
        let mut vertices = removed.vertices;
        vertices[slot] = apex;
        let q = self.wrenches[apex as usize] - self.interior;
        let along = beneath.polar - removed.polar;
        let denominator = along.dot(&q);
        if denominator != 0.0 {
            let polar = removed.polar + along * ((1.0 - removed.polar.dot(&q)) / denominator);
            let accurate = vertices.iter().all(|&v| {
                let residual = polar.dot(&(self.wrenches[v as usize] - self.interior)) - 1.0;
                residual.abs() <= RESIDUAL_TOLERANCE
            });
            if accurate && polar.iter().all(|c| c.is_finite()) {
                return Some(self.facet_with_polar(vertices, polar));
            }
        }
        self.solved(vertices)
    }

    fn push(&mut self, facet: Facet) -> u32 {
        let index = self.facets.len() as u32;
        self.heap.push(Nearest(facet.distance(), index));
        self.facets.push(facet);
        index
    }

    /// The live facet nearest the origin (most negative distance first). Facets that died
    /// since they were queued are discarded here.
    fn closest(&mut self) -> Option<u32> {
        while let Some(&Nearest(_, index)) = self.heap.peek() {
            if self.facets[index as usize].alive {
                return Some(index);
            }
            self.heap.pop();
        }
        None
    }

    /// Adds wrench `point`, which lies beyond facet `seen`.
    fn add_point(&mut self, seen: u32, point: usize) -> Option<()> {
        let apex = u32::try_from(point).ok()?;
        let apex_point = self.wrenches[point];
        let floor = self.facets[seen as usize].distance();
        let mut visible = std::mem::take(&mut self.visible);
        let mut horizon = std::mem::take(&mut self.horizon);
        visible.clear();
        horizon.clear();

        // The visible facets connected to `seen`, and the horizon ridges around them.
        visible.push(seen);
        self.facets[seen as usize].alive = false;
        let mut next = 0;
        while next < visible.len() {
            let f = visible[next] as usize;
            next += 1;
            for slot in 0..6 {
                let g = self.facets[f].neighbors[slot] as usize;
                if !self.facets[g].alive {
                    continue;
                }
                if self.facets[g].height(&apex_point) > self.coplanar {
                    self.facets[g].alive = false;
                    visible.push(g as u32);
                } else {
                    horizon.push((f as u32, slot));
                }
            }
        }

        // The cone from the apex over the horizon; each removed facet's horizon slot is
        // redirected to the new facet built on it, for the ridge walks below.
        let first_new = self.facets.len() as u32;
        for &(f, slot) in &horizon {
            let beneath = self.facets[f as usize].neighbors[slot];
            let mut facet = self.cone_facet(
                &self.facets[f as usize],
                &self.facets[beneath as usize],
                slot,
                apex,
            )?;
            if floor > self.coplanar && facet.distance() < floor - self.slack {
                return None;
            }
            let back = self.facets[beneath as usize]
                .neighbors
                .iter()
                .position(|&n| n == f)?;
            let across = self.facets[beneath as usize].vertices[back];
            if facet.height(&self.wrenches[across as usize]) > self.slack {
                return None;
            }
            facet.neighbors[slot] = beneath;
            let new = self.push(facet);
            self.facets[beneath as usize].neighbors[back] = new;
            self.facets[f as usize].neighbors[slot] = new;
        }

        // Link the new facets across the ridges through the apex, both sides at once.
        for (k, &(origin, slot)) in horizon.iter().enumerate() {
            let new = first_new + k as u32;
            for r in (0..6).filter(|&r| r != slot) {
                if self.facets[new as usize].neighbors[r] != UNLINKED {
                    continue;
                }
                let omit = self.facets[origin as usize].vertices[r];
                let keep = self.facets[origin as usize].vertices[slot];
                let (other, other_slot) = self.walk(origin, omit, keep, first_new)?;
                if other == new || self.facets[other as usize].neighbors[other_slot] != UNLINKED {
                    return None;
                }
                self.facets[new as usize].neighbors[r] = other;
                self.facets[other as usize].neighbors[other_slot] = new;
            }
        }
        self.is_vertex[point] = true;
        self.visible = visible;
        self.horizon = horizon;
        Some(())
    }

    /// Around the codimension-2 face S = `start` minus {`omit`, `keep`}: leave `start`
    /// across its ridge that omits `omit` and keep turning through removed facets until a
    /// redirected horizon slot names the new facet on the far side. Returns that facet and
    /// the slot of its ridge shared with the new facet that `start` carries (the slot of the
    /// vertex it has and that one lacks).
    fn walk(&self, start: u32, mut omit: u32, mut keep: u32, first_new: u32) -> Option<(u32, usize)> {
        let mut current = start;
        for _ in 0..self.facets.len() {
            let facet = &self.facets[current as usize];
            let next = facet.neighbors[facet.slot_of(omit)?];
            if next >= first_new {
                // `next` was built on `current` with the apex in place of `omit`: it holds
                // S ∪ {keep, apex}, and `keep` keeps its slot.
                return Some((next, facet.slot_of(keep)?));
            }
            // `next` is a removed facet holding S ∪ {keep, x}: turn past `keep`.
            let next_facet = &self.facets[next as usize];
            let x = next_facet.vertices[next_facet.neighbors.iter().position(|&n| n == current)?];
            current = next;
            omit = keep;
            keep = x;
        }
        None
    }
}

/// The index of the wrench maximising `⟨w, direction⟩` (lowest index on ties) and that value.
fn support_max(wrenches: &[Wrench], direction: &Wrench) -> (usize, f64) {
    wrenches
        .iter()
        .map(|w| w.dot(direction))
        .enumerate()
        .fold((0, f64::NEG_INFINITY), |best, (i, value)| {
            if value > best.1 { (i, value) } else { best }
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quality::fixtures::cross_polytope;

    /// Symmetric corral (a segment through the origin): no simplex of the cross-polytope's
    /// vertices holds the origin in its interior, yet the expansion reaches ε = 1/√6.
    #[test]
    fn cross_polytope_from_a_segment() {
        let points = cross_polytope(Wrench::zeros());
        let result = expand(&points, &[0, 1], 1.0);
        let Some(Expansion::Interior(epsilon)) = result else {
            panic!("{result:?}");
        };
        assert!((epsilon - 1.0 / 6f64.sqrt()).abs() < 1e-14, "{epsilon}");
    }

    /// Shifted by s along e_1 the nearest facets of the cross-polytope are those with
    /// x_1 coefficient −1: distance (1 − s)/√6.
    #[test]
    fn shifted_cross_polytope() {
        let s = 0.3;
        let points = cross_polytope(Wrench::ith(0, s));
        let result = expand(&points, &[0, 1], 1.0 + s);
        let Some(Expansion::Interior(epsilon)) = result else {
            panic!("{result:?}");
        };
        assert!((epsilon - (1.0 - s) / 6f64.sqrt()).abs() < 1e-14, "{epsilon}");
    }

    /// The 6-cube's facets are not simplices: 32 vertices lie on the nearest one.
    #[test]
    fn cube_with_coplanar_points() {
        let points: Vec<Wrench> = (0..64u32)
            .map(|bits| {
                let mut w = Wrench::from_fn(|k, _| if bits >> k & 1 == 1 { 1.0 } else { -1.0 });
                w[2] -= 0.4;
                w
            })
            .collect();
        // Shifted by −0.4 along e_3 the nearest facet is x_3 = 0.6; the corral comes from the
        // pre-test.
        let scale = points.iter().map(|w| w.norm()).fold(0.0, f64::max);
        let super::super::gjk::Proximity::Touching(corral) =
            super::super::gjk::origin_proximity(&points, scale)
        else {
            panic!("origin is inside the cube");
        };
        let result = expand(&points, &corral, scale);
        let Some(Expansion::Interior(epsilon)) = result else {
            panic!("{result:?}");
        };
        assert!((epsilon - 0.6).abs() < 1e-14, "{epsilon}");
    }

    /// Origin on a facet: the supporting facet through the origin ends the search with ε = 0.
    #[test]
    fn origin_on_a_facet_is_exterior() {
        let points = cross_polytope(Wrench::repeat(-1.0 / 6.0));
        let scale = points.iter().map(|w| w.norm()).fold(0.0, f64::max);
        let super::super::gjk::Proximity::Touching(corral) =
            super::super::gjk::origin_proximity(&points, scale)
        else {
            panic!("origin is on the hull");
        };
        assert_eq!(expand(&points, &corral, scale), Some(Expansion::Exterior));
    }
}

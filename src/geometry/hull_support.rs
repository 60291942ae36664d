//! Support points of a convex polyhedron found by climbing its vertex graph instead of
//! scanning every vertex.
//!
//! GJK asks a convex shape for its farthest point along a direction many times per query,
//! and parry's convex polyhedron answers by visiting all its vertices. On a convex
//! polyhedron the dot product with a direction has no local maximum over the vertex graph
//! of its surface triangulation that is not global (the edges from a vertex to its
//! neighbours span the cone of the solid at that vertex), so walking from any vertex to a
//! better neighbour while there is one ends at a farthest vertex. Successive GJK directions
//! are close, so a walk started where the last one ended takes a step or two.

use std::cell::Cell;

use parry3d_f64::math::Vector;
use parry3d_f64::shape::{ConvexPolyhedron, SupportMap};

/// The vertices of a convex polyhedron with their neighbours on its surface.
#[derive(Clone, Debug)]
pub struct HullSupport {
    points: Vec<Vector>,
    /// `neighbours[neighbour_start[v]..neighbour_start[v + 1]]` are the neighbours of `v`.
    neighbour_start: Vec<u32>,
    neighbours: Vec<u32>,
}

impl HullSupport {
    /// The vertex graph of `polyhedron`'s surface triangulation.
    pub fn new(polyhedron: &ConvexPolyhedron) -> HullSupport {
        let (points, triangles) = polyhedron.to_trimesh();
        let mut edges: Vec<(u32, u32)> = triangles
            .iter()
            .flat_map(|&[a, b, c]| [(a, b), (b, a), (b, c), (c, b), (c, a), (a, c)])
            .collect();
        edges.sort_unstable();
        edges.dedup();
        let mut neighbour_start = vec![0u32; points.len() + 1];
        for &(from, _) in &edges {
            neighbour_start[from as usize + 1] += 1;
        }
        for v in 0..points.len() {
            neighbour_start[v + 1] += neighbour_start[v];
        }
        HullSupport {
            points,
            neighbour_start,
            neighbours: edges.into_iter().map(|(_, to)| to).collect(),
        }
    }

    /// The number of vertices.
    pub fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// A vertex farthest along `direction`, walking from vertex `start`, with its index.
    fn climb(&self, direction: Vector, start: u32) -> (u32, Vector) {
        let mut current = start;
        let mut best = self.points[current as usize].dot(direction);
        loop {
            let range = self.neighbour_start[current as usize] as usize
                ..self.neighbour_start[current as usize + 1] as usize;
            let mut next = current;
            for &neighbour in &self.neighbours[range] {
                let value = self.points[neighbour as usize].dot(direction);
                if value > best {
                    best = value;
                    next = neighbour;
                }
            }
            if next == current {
                return (current, self.points[current as usize]);
            }
            current = next;
        }
    }

    /// A support map of the polyhedron for one query, each walk starting where the last ended.
    pub fn warm(&self) -> WarmHullSupport<'_> {
        WarmHullSupport {
            hull: self,
            last: Cell::new(0),
        }
    }
}

/// A [`HullSupport`] that remembers where its last walk ended; made for one query at a time.
pub struct WarmHullSupport<'a> {
    hull: &'a HullSupport,
    last: Cell<u32>,
}

impl SupportMap for WarmHullSupport<'_> {
    fn local_support_point(&self, direction: Vector) -> Vector {
        let (vertex, point) = self.hull.climb(direction, self.last.get());
        self.last.set(vertex);
        point
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The walk finds a vertex as far along every direction as the scan over all vertices,
    /// on hulls of random points and of points on a sphere (many vertices, flat neighbours).
    #[test]
    fn climbing_reaches_as_far_as_scanning() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for cloud in 0..6 {
            let points: Vec<Vector> = (0..300)
                .map(|_| {
                    let p = Vector::new(
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                        rng.random::<f64>() - 0.5,
                    );
                    if cloud % 2 == 0 { p } else { p.normalize() * 0.03 }
                })
                .collect();
            let polyhedron = ConvexPolyhedron::from_convex_hull(&points).unwrap();
            let support = HullSupport::new(&polyhedron);
            let warm = support.warm();
            for _ in 0..500 {
                let direction = Vector::new(
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                    rng.random::<f64>() - 0.5,
                );
                let climbed = warm.local_support_point(direction).dot(direction);
                let scanned = polyhedron.local_support_point(direction).dot(direction);
                assert!(
                    climbed >= scanned - 1e-15,
                    "cloud {cloud}: climbed to {climbed}, the scan reaches {scanned}"
                );
            }
        }
    }
}

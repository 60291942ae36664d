//! What a mesh's surface says about its solid: volume and centre of mass (divergence theorem),
//! area centroid, distances, bounds, and the edge topology that tells whether it is closed.

use nalgebra::Vector3;

use super::TriangleMesh;

/// An axis-aligned box, `min ≤ max` component-wise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingBox {
    /// The smallest coordinates.
    pub min: Vector3<f64>,
    /// The largest coordinates.
    pub max: Vector3<f64>,
}

impl BoundingBox {
    /// The box's size along each axis.
    pub fn extent(&self) -> Vector3<f64> {
        self.max - self.min
    }

    /// The box's centre.
    pub fn center(&self) -> Vector3<f64> {
        (self.min + self.max) / 2.0
    }
}

/// How the triangles of a mesh meet along their edges (on welded vertices: see
/// [`TriangleMesh::welded`]; a triangle soup has only boundary edges).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Topology {
    /// Distinct undirected edges.
    pub edges: usize,
    /// Edges used by one triangle only: holes or open borders.
    pub boundary_edges: usize,
    /// Edges shared by more than two triangles.
    pub non_manifold_edges: usize,
    /// Edges shared by two triangles that run along them in the same direction, so the two
    /// disagree about which side is outside.
    pub inconsistent_edges: usize,
    /// Connected pieces (triangles linked through shared vertices).
    pub shells: usize,
}

impl Topology {
    /// Whether every edge is shared by exactly two consistently oriented triangles: the surface
    /// encloses a solid, and volume, centre of mass and inside tests mean what they say.
    ///
    /// Pinched vertices (two cones of triangles meeting at one vertex) are not detected.
    pub fn is_watertight(&self) -> bool {
        self.boundary_edges == 0 && self.non_manifold_edges == 0 && self.inconsistent_edges == 0
    }
}

impl TriangleMesh {
    /// The volume enclosed, by the divergence theorem (a sum of signed tetrahedra): positive for
    /// a closed, outward-oriented surface, negative when inside out, meaningless when not closed.
    pub fn signed_volume(&self) -> f64 {
        self.volume_moments().0
    }

    /// The centre of mass of the enclosed solid at uniform density, or `None` when the signed
    /// volume is zero. Meaningful for a closed, outward-oriented surface only.
    pub fn volume_centroid(&self) -> Option<Vector3<f64>> {
        let (volume, center) = self.volume_moments();
        (volume != 0.0).then_some(center)
    }

    /// The total area of the triangles.
    pub fn surface_area(&self) -> f64 {
        self.corners()
            .map(|[a, b, c]| (b - a).cross(&(c - a)).norm() / 2.0)
            .sum()
    }

    /// The centre of mass of the surface itself (a uniform shell), or `None` if its area is zero.
    /// The fallback centre for surfaces that enclose no well-defined solid.
    pub fn area_centroid(&self) -> Option<Vector3<f64>> {
        let reference = self.reference_point();
        let (area, moment) = self
            .corners()
            .fold((0.0, Vector3::zeros()), |(area, moment), [a, b, c]| {
                let triangle_area = (b - a).cross(&(c - a)).norm() / 2.0;
                let centroid = (a + b + c) / 3.0 - reference;
                (area + triangle_area, moment + centroid * triangle_area)
            });
        (area > 0.0).then(|| reference + moment / area)
    }

    /// The largest distance from `point` to the surface. The farthest point of a triangle is
    /// one of its corners, so this is the largest distance to a used vertex.
    pub fn max_distance_from(&self, point: &Vector3<f64>) -> f64 {
        self.corners()
            .flatten()
            .map(|v| (v - point).norm())
            .fold(0.0, f64::max)
    }

    /// The axis-aligned bounds of the vertices used by triangles.
    pub fn bounds(&self) -> BoundingBox {
        let first = self.triangle_corners(0)[0];
        self.corners().flatten().fold(
            BoundingBox {
                min: first,
                max: first,
            },
            |bounds, v| BoundingBox {
                min: bounds.min.inf(&v),
                max: bounds.max.sup(&v),
            },
        )
    }

    /// Counts boundary, non-manifold and inconsistently oriented edges, and shells.
    pub fn topology(&self) -> Topology {
        // Each triangle side as (smaller index, larger index, +1 if it runs from smaller to
        // larger, −1 otherwise); sorting groups the uses of each undirected edge.
        let mut sides: Vec<(u32, u32, i8)> = self
            .triangles()
            .iter()
            .flat_map(|&[a, b, c]| [(a, b), (b, c), (c, a)])
            .map(|(from, to)| if from < to { (from, to, 1) } else { (to, from, -1) })
            .collect();
        sides.sort_unstable();
        let mut topology = Topology {
            edges: 0,
            boundary_edges: 0,
            non_manifold_edges: 0,
            inconsistent_edges: 0,
            shells: self.count_shells(),
        };
        for uses in sides.chunk_by(|x, y| (x.0, x.1) == (y.0, y.1)) {
            topology.edges += 1;
            match uses {
                [_] => topology.boundary_edges += 1,
                [first, second] if first.2 == second.2 => topology.inconsistent_edges += 1,
                [_, _] => {}
                _ => topology.non_manifold_edges += 1,
            }
        }
        topology
    }

    /// (signed volume, centroid of the signed volume) by the divergence theorem, relative to the
    /// bounds' centre for accuracy.
    fn volume_moments(&self) -> (f64, Vector3<f64>) {
        let reference = self.reference_point();
        let (six_volume, moment) =
            self.corners()
                .fold((0.0, Vector3::zeros()), |(six_volume, moment), corners| {
                    let [a, b, c] = corners.map(|v| v - reference);
                    let tetrahedron = a.dot(&b.cross(&c));
                    // The tetrahedron (reference, a, b, c) has its centroid at (a + b + c) / 4.
                    (
                        six_volume + tetrahedron,
                        moment + (a + b + c) * (tetrahedron / 4.0),
                    )
                });
        let center = if six_volume != 0.0 {
            reference + moment / six_volume
        } else {
            reference
        };
        (six_volume / 6.0, center)
    }

    fn reference_point(&self) -> Vector3<f64> {
        self.bounds().center()
    }

    /// The number of connected pieces, by union–find over the triangles' vertices.
    fn count_shells(&self) -> usize {
        let mut parent: Vec<u32> = (0..self.vertices().len() as u32).collect();
        fn root(parent: &mut [u32], mut v: u32) -> u32 {
            while parent[v as usize] != v {
                let grandparent = parent[parent[v as usize] as usize];
                parent[v as usize] = grandparent;
                v = grandparent;
            }
            v
        }
        for &[a, b, c] in self.triangles() {
            let ra = root(&mut parent, a);
            for other in [b, c] {
                let ro = root(&mut parent, other);
                parent[ro as usize] = ra;
            }
        }
        let mut roots: Vec<u32> = self.triangles().iter().map(|t| root(&mut parent, t[0])).collect();
        roots.sort_unstable();
        roots.dedup();
        roots.len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit cube [0, 1]³, outward, 12 triangles.
    fn unit_cube() -> TriangleMesh {
        let vertices = (0..8)
            .map(|i| Vector3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
            .collect();
        let quads = [
            [0, 2, 3, 1], // z = 0, facing −z
            [4, 5, 7, 6], // z = 1
            [0, 1, 5, 4], // y = 0
            [2, 6, 7, 3], // y = 1
            [0, 4, 6, 2], // x = 0
            [1, 3, 7, 5], // x = 1
        ];
        let triangles = quads
            .iter()
            .flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]])
            .collect();
        TriangleMesh::from_parts(vertices, triangles).unwrap()
    }

    #[test]
    fn the_unit_cube_by_hand() {
        let cube = unit_cube();
        assert!((cube.signed_volume() - 1.0).abs() < 1e-15);
        let center = Vector3::repeat(0.5);
        assert!((cube.volume_centroid().unwrap() - center).norm() < 1e-15);
        assert!((cube.area_centroid().unwrap() - center).norm() < 1e-15);
        assert!((cube.surface_area() - 6.0).abs() < 1e-15);
        assert!((cube.max_distance_from(&center) - 3f64.sqrt() / 2.0).abs() < 1e-15);
        assert_eq!(cube.bounds().extent(), Vector3::repeat(1.0));
        let topology = cube.topology();
        assert!(topology.is_watertight(), "{topology:?}");
        assert_eq!((topology.edges, topology.shells), (18, 1));
    }

    #[test]
    fn an_inside_out_cube_has_negative_volume_and_the_same_centroid() {
        let mut cube = unit_cube();
        cube.flip_orientation();
        assert!((cube.signed_volume() + 1.0).abs() < 1e-15);
        assert!((cube.volume_centroid().unwrap() - Vector3::repeat(0.5)).norm() < 1e-15);
        assert!(cube.topology().is_watertight());
    }

    #[test]
    fn a_missing_face_and_a_flipped_face_are_seen_in_the_edges() {
        let (vertices, mut triangles) = unit_cube().into_parts();
        triangles[0].swap(1, 2);
        let flipped = TriangleMesh::from_parts(vertices.clone(), triangles.clone())
            .unwrap()
            .topology();
        assert_eq!((flipped.inconsistent_edges, flipped.boundary_edges), (3, 0));
        let open = TriangleMesh::from_parts(vertices, triangles[2..].to_vec())
            .unwrap()
            .topology();
        assert_eq!((open.boundary_edges, open.inconsistent_edges), (4, 0));
        assert!(!open.is_watertight());
    }

    #[test]
    fn three_triangles_on_one_edge_are_non_manifold_and_two_cubes_are_two_shells() {
        let fin = TriangleMesh::from_arrays(
            &[0., 0., 0., 1., 0., 0., 0., 1., 0., 0., -1., 0., 0., 0., 1.],
            &[0, 1, 2, 1, 0, 3, 0, 1, 4],
        )
        .unwrap();
        assert_eq!(fin.topology().non_manifold_edges, 1);
        let (mut vertices, mut triangles) = unit_cube().into_parts();
        let shifted: Vec<_> = vertices.iter().map(|v| v + Vector3::new(3.0, 0.0, 0.0)).collect();
        triangles.extend(unit_cube().triangles().iter().map(|t| t.map(|i| i + 8)));
        vertices.extend(shifted);
        let pair = TriangleMesh::from_parts(vertices, triangles).unwrap();
        assert_eq!(pair.topology().shells, 2);
        assert!((pair.volume_centroid().unwrap() - Vector3::new(2.0, 0.5, 0.5)).norm() < 1e-14);
    }
}

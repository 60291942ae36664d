//! The indexed triangle mesh: construction from caller arrays, validation, scaling, welding.

use std::collections::HashMap;

use nalgebra::Vector3;

use super::{MeshError, MeshErrorKind};

/// An indexed triangle mesh in f64: a vertex list and triangles of three vertex indices.
///
/// Every value of this type has finite coordinates, at least one triangle, and only indices in
/// range. Triangles are counter-clockwise seen from outside (the right-hand normal points out),
/// which is what the volume, centre of mass and inside tests assume. Nothing else is implied:
/// vertices may be duplicated or unused and triangles degenerate until [`TriangleMesh::welded`]
/// is applied ([`TriangleMesh::load`] always applies it).
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    vertices: Vec<Vector3<f64>>,
    triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// A mesh from a vertex list and triangles, kept exactly as given (no welding).
    ///
    /// Fails when there is no triangle, a coordinate is NaN or infinite, an index is out of
    /// range, or there are more vertices than `u32` indices address.
    pub fn from_parts(vertices: Vec<Vector3<f64>>, triangles: Vec<[u32; 3]>) -> Result<Self, MeshError> {
        if u32::try_from(vertices.len()).is_err() {
            return Err(MeshError::in_memory(MeshErrorKind::TooLarge {
                count: vertices.len(),
            }));
        }
        if triangles.is_empty() {
            return Err(MeshError::in_memory(MeshErrorKind::NoTriangles));
        }
        if let Some(vertex) = vertices.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(MeshError::in_memory(MeshErrorKind::NonFiniteVertex { vertex }));
        }
        for (triangle, corners) in triangles.iter().enumerate() {
            if let Some(&index) = corners.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(MeshError::in_memory(MeshErrorKind::IndexOutOfRange {
                    triangle,
                    index,
                    vertex_count: vertices.len(),
                }));
            }
        }
        Ok(Self { vertices, triangles })
    }

    /// A mesh from flat caller arrays: `vertices` holds `x, y, z` per vertex (3n values),
    /// `indices` three vertex indices per triangle (3m values); kept as given (no welding).
    ///
    /// Fails when a length is not a multiple of 3, and for the reasons of
    /// [`TriangleMesh::from_parts`].
    pub fn from_arrays(vertices: &[f64], indices: &[u32]) -> Result<Self, MeshError> {
        for (array, length) in [("vertex", vertices.len()), ("index", indices.len())] {
            if length % 3 != 0 {
                return Err(MeshError::in_memory(MeshErrorKind::ArrayLength { array, length }));
            }
        }
        Self::from_parts(
            vertices.chunks_exact(3).map(Vector3::from_column_slice).collect(),
            indices.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect(),
        )
    }

    /// A mesh the crate built itself and knows to be valid (the bundled assets), with unused
    /// vertices dropped and the others in first-use order, as [`TriangleMesh::welded`] leaves them.
    pub(crate) fn from_trusted_parts(vertices: Vec<Vector3<f64>>, triangles: Vec<[u32; 3]>) -> Self {
        debug_assert!(Self::from_parts(vertices.clone(), triangles.clone()).is_ok());
        compacted(&vertices, triangles)
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// The triangles, three indices into [`TriangleMesh::vertices`] each.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The three corners of triangle `triangle` (panics if it is out of range, like indexing).
    pub fn triangle_corners(&self, triangle: usize) -> [Vector3<f64>; 3] {
        self.triangles[triangle].map(|i| self.vertices[i as usize])
    }

    /// The corners of every triangle, in order.
    pub(crate) fn corners(&self) -> impl Iterator<Item = [Vector3<f64>; 3]> + '_ {
        self.triangles
            .iter()
            .map(|t| t.map(|i| self.vertices[i as usize]))
    }

    /// The vertex list and the triangles.
    pub fn into_parts(self) -> (Vec<Vector3<f64>>, Vec<[u32; 3]>) {
        (self.vertices, self.triangles)
    }

    /// The mesh scaled per axis (`v ↦ (sx·x, sy·y, sz·z)`, as a URDF `<mesh scale>`).
    ///
    /// A scale with an odd number of negative components mirrors the mesh; the triangles are then
    /// reversed so that they still face outwards. Fails on a zero, NaN or infinite component, or
    /// when a scaled coordinate overflows to infinity.
    pub fn scaled(mut self, scale: Vector3<f64>) -> Result<Self, MeshError> {
        check_scale(&scale).map_err(MeshError::in_memory)?;
        if scale == Vector3::repeat(1.0) {
            return Ok(self);
        }
        for (vertex, v) in self.vertices.iter_mut().enumerate() {
            v.component_mul_assign(&scale);
            if !v.iter().all(|c| c.is_finite()) {
                return Err(MeshError::in_memory(MeshErrorKind::NonFiniteVertex { vertex }));
            }
        }
        if scale.iter().filter(|s| **s < 0.0).count() % 2 == 1 {
            self.flip_orientation();
        }
        Ok(self)
    }

    /// Reverses every triangle (turns the mesh inside out).
    pub fn flip_orientation(&mut self) {
        for triangle in &mut self.triangles {
            triangle.swap(1, 2);
        }
    }

    /// The mesh with equal vertices merged, degenerate triangles dropped and unused vertices
    /// removed: what the topology, inside tests and contact normals need.
    ///
    /// Vertices are equal when their coordinates are equal as numbers (exactly; `-0.0 == 0.0`),
    /// which is what a de-indexed triangle soup of a closed surface repeats. A triangle is
    /// degenerate when two of its corners are the same vertex or when its area is exactly zero.
    /// The vertices come out in the order in which the kept triangles first use them. Fails when
    /// no triangle is left.
    pub fn welded(&self) -> Result<Self, MeshError> {
        let mut canonical: HashMap<[u64; 3], u32> = HashMap::with_capacity(self.vertices.len());
        let merged: Vec<u32> = self
            .vertices
            .iter()
            .enumerate()
            .map(|(index, v)| {
                // Adding 0.0 turns -0.0 into 0.0, so the bit patterns compare as the numbers do.
                let key = [v.x + 0.0, v.y + 0.0, v.z + 0.0].map(f64::to_bits);
                *canonical.entry(key).or_insert(index as u32)
            })
            .collect();
        let triangles: Vec<[u32; 3]> = self
            .triangles
            .iter()
            .map(|triangle| triangle.map(|i| merged[i as usize]))
            .filter(|&[a, b, c]| {
                let [pa, pb, pc] = [a, b, c].map(|i| self.vertices[i as usize]);
                a != b && b != c && a != c && (pb - pa).cross(&(pc - pa)) != Vector3::zeros()
            })
            .collect();
        if triangles.is_empty() {
            return Err(MeshError::in_memory(MeshErrorKind::NoTriangles));
        }
        Ok(compacted(&self.vertices, triangles))
    }
}

/// The mesh of the vertices `triangles` use, renumbered in the order of first use.
fn compacted(vertices: &[Vector3<f64>], mut triangles: Vec<[u32; 3]>) -> TriangleMesh {
    let mut new_index = vec![u32::MAX; vertices.len()];
    let mut used = Vec::new();
    for index in triangles.iter_mut().flatten() {
        let slot = &mut new_index[*index as usize];
        if *slot == u32::MAX {
            *slot = used.len() as u32;
            used.push(vertices[*index as usize]);
        }
        *index = *slot;
    }
    TriangleMesh {
        vertices: used,
        triangles,
    }
}

/// A scale must have finite, non-zero components.
pub(super) fn check_scale(scale: &Vector3<f64>) -> Result<(), MeshErrorKind> {
    if scale.iter().all(|s| s.is_finite() && *s != 0.0) {
        Ok(())
    } else {
        Err(MeshErrorKind::InvalidScale((*scale).into()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_square_soup() -> TriangleMesh {
        let v = |x, y| Vector3::new(x, y, 0.0);
        TriangleMesh::from_parts(
            vec![
                v(0.0, 0.0),
                v(1.0, 0.0),
                v(1.0, 1.0),
                v(-0.0, 0.0),
                v(1.0, 1.0),
                v(0.0, 1.0),
            ],
            vec![[0, 1, 2], [3, 4, 5]],
        )
        .unwrap()
    }

    #[test]
    fn welding_merges_equal_vertices_including_signed_zeros() {
        let welded = unit_square_soup().welded().unwrap();
        assert_eq!(welded.vertices().len(), 4);
        assert_eq!(welded.triangles(), &[[0, 1, 2], [0, 2, 3]]);
    }

    #[test]
    fn welding_drops_repeated_index_and_zero_area_triangles() {
        let v = |x| Vector3::new(x, 0.0, 0.0);
        let mesh = TriangleMesh::from_parts(
            vec![v(0.0), v(1.0), v(2.0), Vector3::new(0.0, 1.0, 0.0), v(5.0)],
            vec![[0, 1, 3], [0, 0, 1], [0, 1, 2], [4, 4, 4]],
        )
        .unwrap();
        let welded = mesh.welded().unwrap();
        assert_eq!(welded.triangles(), &[[0, 1, 2]]);
        // The vertex used only by dropped triangles is gone.
        assert_eq!(welded.vertices(), &[v(0.0), v(1.0), Vector3::new(0.0, 1.0, 0.0)]);
    }

    #[test]
    fn welding_an_all_degenerate_mesh_fails() {
        let mesh = TriangleMesh::from_arrays(&[0.0; 9], &[0, 1, 2]).unwrap();
        assert!(matches!(
            mesh.welded().unwrap_err().kind(),
            MeshErrorKind::NoTriangles
        ));
    }

    #[test]
    fn a_mirroring_scale_reverses_the_triangles() {
        let mesh = unit_square_soup();
        let mirrored = mesh.clone().scaled(Vector3::new(-2.0, 1.0, 1.0)).unwrap();
        assert_eq!(mirrored.vertices()[1], Vector3::new(-2.0, 0.0, 0.0));
        assert_eq!(mirrored.triangles()[0], [0, 2, 1]);
        let twice_mirrored = mesh.scaled(Vector3::new(-1.0, -1.0, 3.0)).unwrap();
        assert_eq!(twice_mirrored.triangles()[0], [0, 1, 2]);
    }

    #[test]
    fn bad_scales_and_overflowing_coordinates_are_errors() {
        for scale in [[0.0, 1.0, 1.0], [f64::NAN, 1.0, 1.0], [1.0, f64::INFINITY, 1.0]] {
            let error = unit_square_soup().scaled(Vector3::from(scale)).unwrap_err();
            assert!(matches!(error.kind(), MeshErrorKind::InvalidScale(_)), "{error}");
        }
        let huge =
            TriangleMesh::from_arrays(&[1e300, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0], &[0, 1, 2]).unwrap();
        let error = huge.scaled(Vector3::repeat(1e10)).unwrap_err();
        assert!(
            matches!(error.kind(), MeshErrorKind::NonFiniteVertex { vertex: 0 }),
            "{error}"
        );
    }
}

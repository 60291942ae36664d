//! [`GraspObject`]: the mesh, its collision mesh and its mass properties, built once and shared.

use std::fmt;
use std::path::Path;

use nalgebra::Vector3;
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

use super::ObjectError;
use crate::geometry::{BoundingBox, Topology, TriangleMesh, to_parry_vector};

/// How to read an object mesh.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ObjectOptions {
    /// The length of one mesh unit in metres: 1.0 for a mesh in metres (the default), 0.001 for
    /// one in millimetres. Must be finite and positive.
    pub unit_scale: f64,
}

impl Default for ObjectOptions {
    fn default() -> Self {
        Self { unit_scale: 1.0 }
    }
}

/// The object to grasp, in its own frame (metres): its welded surface, the parry [`TriMesh`]
/// the contact queries run against, and the mass properties of the grasp quality.
///
/// Built once and then only read: it is `Send + Sync`, and sharing it means sharing an
/// `Arc<GraspObject>`. The centre of mass and the volume are those of the solid the surface
/// encloses at uniform density when the surface is watertight; otherwise the centre is the
/// centroid of the surface area, and [`GraspObject::warnings`] says so.
pub struct GraspObject {
    mesh: TriangleMesh,
    trimesh: TriMesh,
    topology: Topology,
    volume: Option<f64>,
    center_of_mass: Vector3<f64>,
    torque_scale: f64,
    bounds: BoundingBox,
    bounding_radius: f64,
    warnings: Vec<String>,
}

impl GraspObject {
    /// Loads an object mesh file (STL, OBJ or DAE; see [`TriangleMesh::load`]) scaled by
    /// `options.unit_scale`, and builds the object as [`GraspObject::from_mesh`] does.
    pub fn load(path: &Path, options: &ObjectOptions) -> Result<GraspObject, ObjectError> {
        let scale = checked_unit_scale(options)?;
        Self::from_welded(TriangleMesh::load(path, Vector3::repeat(scale))?)
    }

    /// Builds the object from a mesh in `options.unit_scale` units.
    ///
    /// The mesh is scaled to metres and welded ([`TriangleMesh::welded`]) before anything else,
    /// so a triangle soup is fine. A closed surface that is inside out (negative volume) is
    /// reversed. A surface that is not watertight, that encloses no volume, or that is made of
    /// several closed shells is accepted with a warning. Fails when the unit scale is not finite
    /// and positive, when no non-degenerate triangle is left, or when parry refuses the mesh.
    pub fn from_mesh(mesh: TriangleMesh, options: &ObjectOptions) -> Result<GraspObject, ObjectError> {
        let scale = checked_unit_scale(options)?;
        Self::from_welded(mesh.scaled(Vector3::repeat(scale))?.welded()?)
    }

    fn from_welded(mut mesh: TriangleMesh) -> Result<GraspObject, ObjectError> {
        let mut warnings = Vec::new();
        let topology = mesh.topology();
        let mut volume = None;
        if topology.is_watertight() {
            let signed_volume = mesh.signed_volume();
            if signed_volume < 0.0 {
                mesh.flip_orientation();
                // Re-welding changes nothing but the vertex order, back to first use.
                mesh = mesh.welded()?;
                warnings.push(format!(
                    "the mesh is oriented inwards (signed volume {signed_volume:e} m³); its triangles were reversed"
                ));
            }
            if signed_volume != 0.0 {
                volume = Some(signed_volume.abs());
            } else {
                warnings.push(
                    "the closed mesh encloses no volume; the centre of mass is the centroid of its surface area"
                        .to_string(),
                );
            }
            if topology.shells > 1 {
                warnings.push(format!(
                    "the mesh is {} separate closed shells; where shells overlap, the volume and centre of mass count the overlap more than once",
                    topology.shells
                ));
            }
        } else {
            warnings.push(format!(
                "mesh is not watertight: {} boundary edges, {} non-manifold edges, {} inconsistently oriented edges; \
                 the centre of mass is the centroid of its surface area, and inside tests are unreliable",
                topology.boundary_edges, topology.non_manifold_edges, topology.inconsistent_edges
            ));
        }
        let bounds = mesh.bounds();
        let center_of_mass = volume
            .and_then(|_| mesh.volume_centroid())
            .or_else(|| mesh.area_centroid())
            .unwrap_or_else(|| bounds.center());
        let trimesh = collision_mesh(&mesh, topology.is_watertight(), &mut warnings)?;
        Ok(GraspObject {
            torque_scale: mesh.max_distance_from(&center_of_mass),
            bounding_radius: mesh.max_distance_from(&Vector3::zeros()),
            mesh,
            trimesh,
            topology,
            volume,
            center_of_mass,
            bounds,
            warnings,
        })
    }

    /// The welded surface in metres, outward-oriented when it is watertight. Its vertices and
    /// triangles are those of [`GraspObject::trimesh`], index for index.
    pub fn mesh(&self) -> &TriangleMesh {
        &self.mesh
    }

    /// parry's triangle mesh with its BVH, built with the flags `ORIENTED` (pseudo-normals, for
    /// [`GraspObject::contains_point`]) and `FIX_INTERNAL_EDGES` (contact-manifold normals that
    /// are face normals, not edge normals).
    pub fn trimesh(&self) -> &TriMesh {
        &self.trimesh
    }

    /// The edge topology of the welded surface.
    pub fn topology(&self) -> &Topology {
        &self.topology
    }

    /// The enclosed volume in m³, when the surface is watertight and encloses one.
    pub fn volume(&self) -> Option<f64> {
        self.volume
    }

    /// The centre of mass in the object frame: of the enclosed solid at uniform density, or of
    /// the surface area when the mesh is not watertight. The torque reference point `c_o` of the
    /// grasp wrench space.
    pub fn center_of_mass(&self) -> Vector3<f64> {
        self.center_of_mass
    }

    /// ρ, the largest distance from the centre of mass to the surface: the default torque scale
    /// of the grasp wrench space (torques are divided by it).
    pub fn torque_scale(&self) -> f64 {
        self.torque_scale
    }

    /// The axis-aligned bounds in the object frame.
    pub fn bounds(&self) -> &BoundingBox {
        &self.bounds
    }

    /// The radius of the smallest sphere about the object frame's origin that contains the
    /// object (the largest distance from the origin to the surface).
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// What was accepted but is worth knowing (not watertight, reversed, several shells, ...).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// Whether `point` (object frame) is inside the solid, by parry's pseudo-normal test.
    /// Reliable for a watertight mesh only; near the open border of another mesh it may be wrong.
    pub fn contains_point(&self, point: &Vector3<f64>) -> bool {
        self.trimesh.contains_local_point(to_parry_vector(point))
    }
}

impl fmt::Debug for GraspObject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GraspObject")
            .field("vertices", &self.mesh.vertices().len())
            .field("triangles", &self.mesh.triangles().len())
            .field("topology", &self.topology)
            .field("volume", &self.volume)
            .field("center_of_mass", &self.center_of_mass)
            .field("torque_scale", &self.torque_scale)
            .field("bounds", &self.bounds)
            .field("warnings", &self.warnings)
            .finish_non_exhaustive()
    }
}

fn checked_unit_scale(options: &ObjectOptions) -> Result<f64, ObjectError> {
    let scale = options.unit_scale;
    if scale.is_finite() && scale > 0.0 {
        Ok(scale)
    } else {
        Err(ObjectError::InvalidUnitScale(scale))
    }
}

/// parry's mesh of the welded surface, with pseudo-normals and fixed internal edges.
///
/// `FIX_INTERNAL_EDGES` includes `MERGE_DUPLICATE_VERTICES`, which parry always runs; on a
/// mesh welded by [`TriangleMesh::welded`] it changes nothing (its vertices are already
/// distinct and in first-use order), so parry's indices stay ours. A topology error from parry
/// fails a watertight mesh and is a warning for one that is not (which is expected to have one).
fn collision_mesh(
    mesh: &TriangleMesh,
    watertight: bool,
    warnings: &mut Vec<String>,
) -> Result<TriMesh, ObjectError> {
    let vertices = mesh.vertices().iter().map(to_parry_vector).collect();
    let mut trimesh = TriMesh::new(vertices, mesh.triangles().to_vec())
        .map_err(|error| ObjectError::CollisionMesh(error.to_string()))?;
    if let Err(error) = trimesh.set_flags(TriMeshFlags::ORIENTED | TriMeshFlags::FIX_INTERNAL_EDGES) {
        if watertight {
            return Err(ObjectError::CollisionMesh(error.to_string()));
        }
        warnings.push(format!("parry reports a topology error: {error}"));
    }
    Ok(trimesh)
}

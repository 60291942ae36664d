//! The gripper's collision shapes prepared for fast queries, as physics engines prepare
//! collision meshes: each link mesh is replaced by its convex hull where the hull stays close
//! to the mesh, by a convex decomposition (V-HACD) elsewhere; primitives stay as they are.
//!
//! Convex shapes are what parry's queries against the object's triangle mesh are fast for: a
//! distance or contact query of a convex piece visits only the object triangles near it, while
//! a mesh link pairs its own triangles with the object's. The hull of a mesh is kept when no
//! point of the hull's surface lies farther than [`HULL_TOLERANCE`] from the mesh (checked on
//! points spread over every hull face at most [`HULL_SAMPLE_SPACING`] apart), a test that
//! needs no closed mesh, so that open and inside-out link meshes are judged alike.
//!
//! A convex piece's query cost grows with its vertex count (parry finds a support point by
//! visiting every vertex), and a hull of a finely tessellated link keeps hundreds of vertices
//! on its rounded parts. Each hull and each decomposition piece is therefore simplified to the
//! hull of a subset of its vertices that leaves none of them farther than
//! [`HULL_SIMPLIFICATION_TOLERANCE`] outside: the simplified piece lies inside the piece and
//! its surface within that distance of the piece's. A piece still of many vertices keeps its
//! vertex graph ([`PieceQuery`]), on which the evaluator's gap and cast queries climb to
//! support points rather than scan for them.

use std::ops::Range;
use std::sync::Arc;

use nalgebra::Vector3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Pose as ParryPose, Vector as ParryVector};
use parry3d_f64::query::PointQuery;
use parry3d_f64::shape::{ConvexPolyhedron, SharedShape, TriMesh};

use super::model::{CollisionGeometry, GripperModel};
use crate::geometry::{HullSupport, from_parry_vector};
use crate::pose::Pose;

/// The largest distance from a link mesh's convex hull to the mesh for which the hull stands
/// in for the mesh (metres).
pub const HULL_TOLERANCE: f64 = 1e-3;

/// The largest spacing of the points on each hull face at which the hull's distance to its
/// mesh is measured (metres).
pub const HULL_SAMPLE_SPACING: f64 = 5e-4;

/// The largest distance of a convex piece's vertex outside its simplified hull (metres).
pub const HULL_SIMPLIFICATION_TOLERANCE: f64 = 2e-4;

/// Convex pieces with at most this many vertices are kept as they are (not simplified).
const SIMPLE_PIECE_VERTICES: usize = 24;

/// Convex pieces with at most this many vertices have their support points found by scanning
/// their vertices; more, and climbing their vertex graph takes fewer steps (a vertex of a
/// triangulated hull has about six neighbours).
const SCANNED_PIECE_VERTICES: usize = 8;

/// The most sample points along a hull triangle's edge, whatever its length.
const MAX_EDGE_SAMPLES: usize = 64;

/// What a [`QueryShape`] is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShapeRepresentation {
    /// The URDF's box, cylinder, capsule or sphere itself.
    Primitive,
    /// The link's triangle mesh itself.
    Mesh,
    /// The convex hull of the link's mesh.
    ConvexHull,
    /// Convex pieces of the link's mesh (a parry compound of convex polyhedra).
    ConvexDecomposition,
}

/// One collision shape of a link as the evaluator queries it.
#[derive(Clone)]
pub struct QueryShape {
    /// Index of its link.
    pub link: usize,
    /// The pose of `shape` in its link's frame.
    pub origin: Pose,
    /// The parry shape, in its own frame.
    pub shape: SharedShape,
    /// What `shape` is made of.
    pub representation: ShapeRepresentation,
    /// The convex pieces of `shape` with their poses in its frame (one for a primitive or a
    /// hull); empty for a mesh.
    pub pieces: Vec<(ParryPose, SharedShape)>,
    /// What the queries of each piece of `pieces` need, index for index.
    pub piece_queries: Vec<PieceQuery>,
    /// A point of the shape (on its surface), in the shape's frame.
    pub surface_point: Vector3<f64>,
    /// The centre of a sphere that contains the shape, in the shape's frame.
    pub sphere_center: Vector3<f64>,
    /// The radius of that sphere.
    pub sphere_radius: f64,
}

impl std::fmt::Debug for QueryShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("QueryShape")
            .field("link", &self.link)
            .field("origin", &self.origin)
            .field("representation", &self.representation)
            .field("sphere_center", &self.sphere_center)
            .field("sphere_radius", &self.sphere_radius)
            .finish_non_exhaustive()
    }
}

/// What the queries of one convex piece of a [`QueryShape`] need, computed once: its box and
/// bounding sphere (in its own frame), and for a convex polyhedron of more than a few vertices
/// its vertex graph, for support points found by climbing it rather than by scanning them.
#[derive(Clone, Debug)]
pub struct PieceQuery {
    /// The piece's bounding box in its own frame.
    pub local_box: Aabb,
    /// The centre of a sphere that contains the piece, in its own frame.
    pub sphere_center: ParryVector,
    /// The radius of that sphere.
    pub sphere_radius: f64,
    /// The vertex graph of a polyhedron piece of many vertices.
    pub support: Option<Arc<HullSupport>>,
}

impl PieceQuery {
    /// What the queries of `piece` need.
    pub fn new(piece: &SharedShape) -> PieceQuery {
        let sphere = piece.compute_local_bounding_sphere();
        PieceQuery {
            local_box: piece.compute_local_aabb(),
            sphere_center: sphere.center(),
            sphere_radius: sphere.radius(),
            support: piece
                .as_convex_polyhedron()
                .filter(|polyhedron| polyhedron.points().len() > SCANNED_PIECE_VERTICES)
                .map(|polyhedron| Arc::new(HullSupport::new(polyhedron))),
        }
    }
}

/// Every collision shape of a gripper as the evaluator queries it, grouped by link.
#[derive(Clone, Debug)]
pub struct QueryShapes {
    shapes: Vec<QueryShape>,
    link_ranges: Vec<Range<usize>>,
}

impl QueryShapes {
    /// The shapes of `model`: each mesh link as it is when `exact_meshes` holds, otherwise as
    /// its convex hull or convex decomposition (see the module documentation).
    pub fn new(model: &GripperModel, exact_meshes: bool) -> QueryShapes {
        let mut shapes = Vec::new();
        let mut link_ranges = Vec::with_capacity(model.links().len());
        for (index, link) in model.links().iter().enumerate() {
            let start = shapes.len();
            for collision in &link.collisions {
                let (shape, representation) = match (&collision.geometry, collision.shape.as_trimesh()) {
                    (CollisionGeometry::Mesh { .. }, Some(mesh)) if !exact_meshes => convex_stand_in(mesh)
                        .unwrap_or_else(|| (collision.shape.clone(), ShapeRepresentation::Mesh)),
                    (CollisionGeometry::Mesh { .. }, _) => {
                        (collision.shape.clone(), ShapeRepresentation::Mesh)
                    }
                    _ => (collision.shape.clone(), ShapeRepresentation::Primitive),
                };
                let sphere = shape.compute_local_bounding_sphere();
                let pieces = match representation {
                    ShapeRepresentation::Mesh => Vec::new(),
                    ShapeRepresentation::ConvexDecomposition => shape
                        .as_compound()
                        .map_or_else(Vec::new, |compound| compound.shapes().to_vec()),
                    ShapeRepresentation::Primitive | ShapeRepresentation::ConvexHull => {
                        vec![(ParryPose::IDENTITY, shape.clone())]
                    }
                };
                let piece_queries = pieces.iter().map(|(_, piece)| PieceQuery::new(piece)).collect();
                let surface_point = match (pieces.first(), shape.as_trimesh()) {
                    (Some((piece_pose, piece)), _) => piece.as_support_map().map(|support| {
                        piece_pose.transform_point(support.local_support_point(ParryVector::X))
                    }),
                    (None, Some(mesh)) => mesh.vertices().first().copied(),
                    (None, None) => None,
                }
                .unwrap_or_else(|| sphere.center());
                shapes.push(QueryShape {
                    link: index,
                    origin: collision.origin,
                    surface_point: from_parry_vector(surface_point),
                    pieces,
                    piece_queries,
                    sphere_center: from_parry_vector(sphere.center()),
                    sphere_radius: sphere.radius(),
                    shape,
                    representation,
                });
            }
            link_ranges.push(start..shapes.len());
        }
        QueryShapes { shapes, link_ranges }
    }

    /// Every shape, links in model order.
    pub fn shapes(&self) -> &[QueryShape] {
        &self.shapes
    }

    /// The indices in [`QueryShapes::shapes`] of the shapes of link `link`.
    pub fn of_link(&self, link: usize) -> Range<usize> {
        self.link_ranges[link].clone()
    }
}

/// The convex hull of `mesh` when it is within [`HULL_TOLERANCE`] of it, else its convex
/// decomposition; `None` when neither can be built (a flat or degenerate mesh).
fn convex_stand_in(mesh: &TriMesh) -> Option<(SharedShape, ShapeRepresentation)> {
    let hull = ConvexPolyhedron::from_convex_hull(mesh.vertices())?;
    if hull_within_tolerance(&hull, mesh) {
        return Some((
            SharedShape::new(simplified(hull)),
            ShapeRepresentation::ConvexHull,
        ));
    }
    let decomposition = SharedShape::convex_decomposition(mesh.vertices(), mesh.indices());
    let pieces: Vec<(ParryPose, SharedShape)> = decomposition
        .as_compound()
        .map_or_else(Vec::new, |compound| compound.shapes().to_vec())
        .into_iter()
        .map(|(pose, piece)| match piece.as_convex_polyhedron() {
            Some(polyhedron) => (pose, SharedShape::new(simplified(polyhedron.clone()))),
            None => (pose, piece),
        })
        .collect();
    (!pieces.is_empty()).then(|| {
        (
            SharedShape::compound(pieces),
            ShapeRepresentation::ConvexDecomposition,
        )
    })
}

/// The hull of the fewest vertices of `polyhedron`, added farthest first, that leaves no
/// vertex farther than [`HULL_SIMPLIFICATION_TOLERANCE`] outside it; `polyhedron` itself when
/// it has few vertices or no smaller hull does.
fn simplified(polyhedron: ConvexPolyhedron) -> ConvexPolyhedron {
    let points = polyhedron.points();
    if points.len() <= SIMPLE_PIECE_VERTICES {
        return polyhedron;
    }
    // Start from the extreme vertices along the axes and the cube's diagonals.
    let mut chosen: Vec<usize> = Vec::new();
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                let direction = ParryVector::new(x as f64, y as f64, z as f64);
                if direction == ParryVector::ZERO {
                    continue;
                }
                let extreme = (0..points.len())
                    .max_by(|&a, &b| points[a].dot(direction).total_cmp(&points[b].dot(direction)))
                    .unwrap_or(0);
                if !chosen.contains(&extreme) {
                    chosen.push(extreme);
                }
            }
        }
    }
    while chosen.len() < points.len() {
        let subset: Vec<ParryVector> = chosen.iter().map(|&i| points[i]).collect();
        let next = match ConvexPolyhedron::from_convex_hull(&subset) {
            Some(candidate) => {
                let (index, distance) = (0..points.len())
                    .map(|i| (i, candidate.distance_to_local_point(points[i], true)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap_or((0, 0.0));
                if distance <= HULL_SIMPLIFICATION_TOLERANCE {
                    return candidate;
                }
                Some(index).filter(|index| !chosen.contains(index))
            }
            // A flat subset has no hull: take the next vertex not yet chosen.
            None => (0..points.len()).find(|i| !chosen.contains(i)),
        };
        match next {
            Some(index) => chosen.push(index),
            None => break,
        }
    }
    polyhedron
}

/// Whether every sampled point of the hull's surface is within [`HULL_TOLERANCE`] of `mesh`.
fn hull_within_tolerance(hull: &ConvexPolyhedron, mesh: &TriMesh) -> bool {
    let (vertices, triangles) = hull.to_trimesh();
    triangles.iter().all(|triangle| {
        let [a, b, c] = triangle.map(|i| vertices[i as usize]);
        let longest = (b - a).length().max((c - b).length()).max((a - c).length());
        let steps = ((longest / HULL_SAMPLE_SPACING).ceil() as usize).clamp(1, MAX_EDGE_SAMPLES);
        (0..=steps).all(|i| {
            (0..=steps - i).all(|j| {
                let (u, v) = (i as f64 / steps as f64, j as f64 / steps as f64);
                let point: ParryVector = a + (b - a) * u + (c - a) * v;
                mesh.distance_to_local_point(point, false) <= HULL_TOLERANCE
            })
        })
    })
}

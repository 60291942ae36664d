//! Contacts between a closed finger (or the palm) and the object: parry contact manifolds, each
//! point given the normal of the feature that touches, then reduced to a few representative
//! points per finger before the wrench-space hull.
//!
//! # What a contact is
//!
//! A point of a parry contact manifold between one of the gripper's shapes (or one part of it:
//! a triangle of a mesh link, a convex piece of a compound) and one triangle of the object
//! mesh, no farther apart than the contact prediction. Its point is the one on the object's
//! surface, its normal the unit direction in which the finger pushes, into the object.
//!
//! # Normals
//!
//! The normal comes from the features in touch, not from the order in which parry visits them:
//!
//! - **An object face** (a finger vertex, edge or face on the inside of an object triangle):
//!   that triangle's inward normal.
//! - **An object edge or vertex under a flat finger face** (a face of a mesh finger's triangle,
//!   of a box, a convex piece, a cylinder's cap; the face parry clipped, the point in it or on
//!   its border): the normal of that face of the very triangle or piece in the manifold. A flat
//!   pad resting on a faceted surface's edge or vertex pushes along its own normal, which the
//!   object has none of there. A face that rests on the edge or vertex is a supporting plane of
//!   the object, its normal within the object's normal cone there (the directions between the
//!   inward normals of the triangles meeting at the edge or vertex), but where the object passes
//!   beyond the face's border at the contact it may tilt beyond; one tilted by more than 20°
//!   (`FACE_TILT_BEYOND_SURFACE`) hovers over the edge or vertex within the contact prediction
//!   rather than resting on it, and its normal is turned towards the cone until it is 20° out.
//!   A point on the face's border out of the cone is an edge of the finger across the object's
//!   edge or vertex (a pad's edge over the diagonal of a flat face), as below.
//! - **A finger edge across an object edge or vertex, a curved finger surface on one** (a ball,
//!   a capsule, a cylinder's side): of the object's normal cone there, the direction nearest to
//!   the finger's own normal (the face's whose border the point is on, the manifold's for a
//!   curved surface). A pad lying on a face whose edge crosses the cube's rim pushes along the
//!   face's normal, not into the rim; parry's separating direction between two triangles is
//!   undefined where they touch (closing stops at first touch), the faces' normals are not.
//!
//! A point within 1 nm (`ON_FEATURE`) of an object triangle's border is on that border's edge
//! or vertex, not on the face: a finger's edge or vertex first touches the object's edge or
//! vertex, and the point parry projects onto the face lands on its border, inside or outside by
//! rounding; the normal must not flip with it.
//!
//! Where the object mesh is not watertight its triangles may be oriented either way; each
//! triangle normal is then turned to the finger's side. A point reported by several manifolds
//! (neighbouring triangles report a shared vertex each, an edge crossing may end on it) is one
//! contact, with the mean normal of its most telling reports (an object face before a finger
//! face in the object's normal cone, before one tilted out of it, before a finger edge),
//! whatever the order parry visited them in.
//!
//! # Reduction
//!
//! Against a triangle mesh parry returns one manifold per triangle in range, hundreds of points
//! for a pad on a face. Each finger's patch is reduced to its extreme points: the points
//! farthest along `k` directions spread evenly in the patch's tangent plane, half a step off
//! its principal axis. They span the patch, so the torques they can resist are kept.

use nalgebra::{Matrix2, Vector2, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::query::TrackedContact;
use parry3d_f64::shape::{PolygonalFeature, Shape};

use super::{EvaluateError, proximity};
use crate::geometry::from_parry_vector;
use crate::gripper::QueryShape;
use crate::object::GraspObject;
use crate::pose::Pose;
use crate::quality::Contact;

/// The object's surface as the contact normals need it: the unit outward normal of every
/// triangle and the triangles around every vertex. Built once per evaluator.
#[derive(Debug)]
pub(crate) struct SurfaceNormals {
    /// Unit normal of each triangle (right-handed in its vertex order); `None` if degenerate.
    normals: Vec<Option<Vector3<f64>>>,
    /// The vertex indices of each triangle.
    triangles: Vec<[u32; 3]>,
    /// `vertex_triangles[vertex_start[v]..vertex_start[v + 1]]` are the triangles around `v`.
    vertex_start: Vec<usize>,
    vertex_triangles: Vec<u32>,
    /// Whether every normal points out of the solid (a watertight, outward-oriented mesh).
    outward: bool,
}

impl SurfaceNormals {
    /// The normals and vertex neighbourhoods of `object`'s mesh (the triangles of its parry
    /// mesh, index for index).
    pub(crate) fn new(object: &GraspObject) -> SurfaceNormals {
        let mesh = object.mesh();
        let triangles = mesh.triangles().to_vec();
        let normals = (0..triangles.len())
            .map(|t| {
                let [a, b, c] = mesh.triangle_corners(t);
                (b - a).cross(&(c - a)).try_normalize(0.0)
            })
            .collect();
        let mut vertex_start = vec![0usize; mesh.vertices().len() + 1];
        for triangle in &triangles {
            for &v in triangle {
                vertex_start[v as usize + 1] += 1;
            }
        }
        for v in 0..mesh.vertices().len() {
            vertex_start[v + 1] += vertex_start[v];
        }
        let mut filled = vertex_start.clone();
        let mut vertex_triangles = vec![0u32; vertex_start[mesh.vertices().len()]];
        for (t, triangle) in triangles.iter().enumerate() {
            for &v in triangle {
                vertex_triangles[filled[v as usize]] = t as u32;
                filled[v as usize] += 1;
            }
        }
        SurfaceNormals {
            normals,
            triangles,
            vertex_start,
            vertex_triangles,
            outward: object.topology().is_watertight(),
        }
    }

    /// The triangles around vertex `vertex`.
    fn around(&self, vertex: u32) -> &[u32] {
        &self.vertex_triangles[self.vertex_start[vertex as usize]..self.vertex_start[vertex as usize + 1]]
    }

    /// The inward normal of triangle `triangle`, or, when the mesh may be oriented either way,
    /// the normal on the side of `towards`.
    fn inward(&self, triangle: u32, towards: &Vector3<f64>) -> Option<Vector3<f64>> {
        let outward = self.normals.get(triangle as usize).copied().flatten()?;
        Some(if self.outward || outward.dot(towards) <= 0.0 {
            -outward
        } else {
            outward
        })
    }

    /// The inward normals of the triangles meeting at `feature` of triangle `triangle`: the
    /// triangle's own for its face, the triangles on the edge for an edge, those around the
    /// vertex for a vertex.
    fn cone(&self, triangle: u32, feature: ObjectFeature, towards: &Vector3<f64>) -> Vec<Vector3<f64>> {
        let Some(corners) = self.triangles.get(triangle as usize) else {
            return Vec::new();
        };
        let meeting: Vec<u32> = match feature {
            ObjectFeature::Face => vec![triangle],
            ObjectFeature::Vertex(i) => self.around(corners[i]).to_vec(),
            ObjectFeature::Edge(i) => {
                let (a, b) = (corners[i], corners[(i + 1) % 3]);
                self.around(a)
                    .iter()
                    .copied()
                    .filter(|t| self.triangles[*t as usize].contains(&b))
                    .collect()
            }
        };
        meeting
            .into_iter()
            .filter_map(|t| self.inward(t, towards))
            .collect()
    }
}

/// Which feature of an object triangle a contact point is on: its face, edge `i` (from its
/// vertex `i` to vertex `i + 1`), or vertex `i`.
#[derive(Clone, Copy, Debug, PartialEq)]
enum ObjectFeature {
    Face,
    Edge(usize),
    Vertex(usize),
}

/// Points of an object triangle closer than this (metres) to one of its vertices or edges are
/// on that vertex or edge: a finger first touches an object edge or vertex with an edge or
/// vertex of its own, and the point parry projects from one onto the other's face falls on the
/// face's border, inside or outside by rounding. Points of a finger part this close to the plane
/// of its face are on the face.
const ON_FEATURE: f64 = 1e-9;

/// The feature of object triangle `triangle` that contact point `point` (object frame) is on:
/// a vertex when within [`ON_FEATURE`] of one, else an edge when within it of one, else the
/// face. Found from where the point lies rather than from parry's feature ids, which name the
/// face or the edge whose clipping made the point even where it lands on a vertex.
fn object_feature(object: &GraspObject, triangle: u32, point: &Vector3<f64>) -> ObjectFeature {
    let corners = object.mesh().triangle_corners(triangle as usize);
    if let Some(i) = (0..3).find(|&i| (point - corners[i]).norm() <= ON_FEATURE) {
        return ObjectFeature::Vertex(i);
    }
    let off_edge = |i: usize| {
        let (a, b) = (corners[i], corners[(i + 1) % 3]);
        let along = b - a;
        let t = ((point - a).dot(&along) / along.norm_squared()).clamp(0.0, 1.0);
        (point - (a + along * t)).norm()
    };
    (0..3)
        .find(|&i| off_edge(i) <= ON_FEATURE)
        .map_or(ObjectFeature::Face, ObjectFeature::Edge)
}

/// The unit direction within the cone spanned by `generators` (unit vectors) nearest in angle
/// to the unit vector `direction`: `direction` itself when it lies in the cone.
fn nearest_in_cone(direction: &Vector3<f64>, generators: &[Vector3<f64>]) -> Vector3<f64> {
    let Some(first) = generators.first() else {
        return *direction;
    };
    // Inside the cone: inside the cone of some three generators (or two, or one).
    for (i, a) in generators.iter().enumerate() {
        for (j, b) in generators.iter().enumerate().skip(i + 1) {
            for c in generators.iter().skip(j + 1) {
                // The weights of `direction` in the basis a, b, c by Cramer's rule.
                let across = b.cross(c);
                let determinant = a.dot(&across);
                if determinant.abs() < 1e-9 {
                    continue;
                }
                let weights = [
                    direction.dot(&across),
                    a.dot(&direction.cross(c)),
                    a.dot(&b.cross(direction)),
                ];
                if weights.iter().all(|w| *w / determinant >= 0.0) {
                    return *direction;
                }
            }
        }
    }
    // Outside: the nearest direction is on a side of the cone (spanned by two generators)
    // or on one of its edges (a generator).
    let mut best = *first;
    let mut best_cos = direction.dot(first);
    let mut consider = |candidate: Vector3<f64>| {
        let cos = direction.dot(&candidate);
        if cos > best_cos {
            best = candidate;
            best_cos = cos;
        }
    };
    for (i, a) in generators.iter().enumerate() {
        consider(*a);
        for b in generators.iter().skip(i + 1) {
            let cos_ab = a.dot(b);
            let det = 1.0 - cos_ab * cos_ab;
            if det < 1e-12 {
                continue;
            }
            let (da, db) = (direction.dot(a), direction.dot(b));
            let (wa, wb) = ((da - cos_ab * db) / det, (db - cos_ab * da) / det);
            if wa >= 0.0
                && wb >= 0.0
                && let Some(side) = (a * wa + b * wb).try_normalize(1e-12)
            {
                consider(side);
            }
        }
    }
    best
}

/// How far (radians) a finger face's normal may lie outside the object's normal cone at the
/// edge or vertex it rests on: 20°. A face resting on an edge or vertex is a supporting plane
/// of the object there, its normal in the cone, except where the object passes beyond the
/// face's border at the contact; a face tilted farther against the surface hovers over that
/// edge or vertex within the contact prediction but does not rest on it (the gap closes
/// elsewhere first), and its normal is turned towards the cone until it is this far out.
pub(crate) const FACE_TILT_BEYOND_SURFACE: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// `direction` (unit) if it lies within `angle` of the cone spanned by `generators`, else the
/// direction `angle` away from the cone's nearest direction towards it (continuous in
/// `direction`); and whether `direction` lies in the cone.
fn within_angle_of_cone(
    direction: &Vector3<f64>,
    generators: &[Vector3<f64>],
    angle: f64,
) -> (Vector3<f64>, bool) {
    let nearest = nearest_in_cone(direction, generators);
    let off = nearest.angle(direction);
    if off <= angle {
        return (*direction, off <= IN_CONE);
    }
    match (direction - nearest * direction.dot(&nearest)).try_normalize(1e-12) {
        Some(towards) => (nearest * angle.cos() + towards * angle.sin(), false),
        None => (nearest, false),
    }
}

/// A direction this close (radians) to a cone is in it: the rounding of the triangle normals.
const IN_CONE: f64 = 1e-9;

/// The outward unit normal (in the part's frame) of the flat face of finger part `part` that
/// manifold point `point` lies on, when it lies on one: the part's support polygon along the
/// manifold normal `normal` (the face parry clipped), if the point is in its plane; and whether
/// the point is on the face's border (within [`ON_FEATURE`] of one of its edges). `None` on a
/// curved part (a ball, a capsule, a cylinder's side).
fn finger_face_normal(
    part: &dyn Shape,
    point: &TrackedContact<()>,
    normal: Vector,
) -> Option<(Vector, bool)> {
    let (map, _) = part.as_polygonal_feature_map()?;
    let mut face = PolygonalFeature::default();
    map.local_support_feature_toward(normal, point.local_p1, &mut face);
    if !face.fid.is_face() || face.num_vertices < 3 {
        return None;
    }
    let corners = &face.vertices[..face.num_vertices];
    let face_normal = (corners[2] - corners[1])
        .cross(corners[0] - corners[1])
        .try_normalize()?;
    if (point.local_p1 - corners[0]).dot(face_normal).abs() > ON_FEATURE {
        return None;
    }
    let on_border = (0..corners.len()).any(|i| {
        let (a, b) = (corners[i], corners[(i + 1) % corners.len()]);
        let along = b - a;
        let t = ((point.local_p1 - a).dot(along) / along.length_squared()).clamp(0.0, 1.0);
        (point.local_p1 - (a + along * t)).length() <= ON_FEATURE
    });
    let outward = if face_normal.dot(normal) < 0.0 {
        -face_normal
    } else {
        face_normal
    };
    Some((outward, on_border))
}

/// The contact points (object frame) and inward normals between a shape at `pose` and the
/// object, within `prediction` metres (see the module documentation).
pub(crate) fn touching_points(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    surface: &SurfaceNormals,
    prediction: f64,
    out: &mut Vec<TouchingPoint>,
) -> Result<(), EvaluateError> {
    proximity::object_manifolds(
        shape,
        pose,
        object,
        prediction,
        &mut |part, to_object, manifold| {
            // local_n1 is the finger part's outward normal in the part's frame: where it pushes.
            let Some(manifold_normal) = manifold.local_n1.try_normalize() else {
                return;
            };
            for point in manifold.points.iter().filter(|point| point.dist <= prediction) {
                let on_object = manifold
                    .subshape_pos2()
                    .map_or(point.local_p2, |p| p.transform_point(point.local_p2));
                let on_object = from_parry_vector(on_object);
                let to_object_frame = |normal: Vector| from_parry_vector(to_object.rotation * normal);
                let along_manifold = to_object_frame(manifold_normal);
                let feature = object_feature(object, manifold.subshape2, &on_object);
                let (normal, source) = match (feature, finger_face_normal(part, point, manifold_normal)) {
                    (ObjectFeature::Face, _) => (
                        surface
                            .inward(manifold.subshape2, &along_manifold)
                            .unwrap_or(along_manifold),
                        NormalSource::ObjectFace,
                    ),
                    (_, finger_face) => {
                        let cone = surface.cone(manifold.subshape2, feature, &along_manifold);
                        let tilted = finger_face.map(|(normal, on_border)| {
                            let normal = to_object_frame(normal);
                            (
                                within_angle_of_cone(&normal, &cone, FACE_TILT_BEYOND_SURFACE),
                                on_border,
                            )
                        });
                        match tilted {
                            Some(((normal, true), _)) => (normal, NormalSource::FingerFace),
                            Some(((normal, false), false)) => (normal, NormalSource::TiltedFingerFace),
                            Some((_, true)) => (
                                nearest_in_cone(
                                    &to_object_frame(finger_face.map_or(manifold_normal, |f| f.0)),
                                    &cone,
                                ),
                                NormalSource::FingerEdge,
                            ),
                            None => (nearest_in_cone(&along_manifold, &cone), NormalSource::FingerEdge),
                        }
                    }
                };
                out.push(TouchingPoint {
                    contact: Contact::new(on_object, normal),
                    source,
                });
            }
        },
    )
}

/// Points closer than this (metres) are one contact: neighbouring triangles of a mesh report
/// the same touching point in their own manifolds.
const SAME_POINT: f64 = 1e-7;

/// What a touching point's normal was taken from, most telling first: where several manifolds
/// report one point, the normals of the most telling kind stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum NormalSource {
    /// The object's face touches.
    ObjectFace,
    /// A flat finger face on an object edge or vertex, its normal in the object's normal cone
    /// there (a supporting plane of the object).
    FingerFace,
    /// A flat finger face on an object edge or vertex, its normal outside the object's normal
    /// cone (a face that the object passes beyond, or one that only reaches the point with its
    /// border: the side of a box whose pad lies on the object).
    TiltedFingerFace,
    /// A finger edge across an object edge or vertex, or a curved finger on one: the direction
    /// of the object's normal cone nearest to the finger's normal.
    FingerEdge,
}

/// A point of a contact manifold with its normal and where the normal came from.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TouchingPoint {
    /// The point (object frame) and the inward normal.
    pub contact: Contact,
    /// What the normal was taken from.
    pub source: NormalSource,
}

/// The contacts of `points` at distinct points ([`SAME_POINT`]-sized grid cells), in the order
/// each point was first reported. Where several report one point, its normal is the mean of
/// those of the most telling [`NormalSource`] among them, whatever the order they came in.
fn distinct_points(points: &[TouchingPoint]) -> Vec<Contact> {
    let mut cells = std::collections::HashMap::new();
    let mut merged: Vec<(Vector3<f64>, Vector3<f64>, NormalSource)> = Vec::new();
    for point in points {
        let cell = (point.contact.point / SAME_POINT).map(|v| v.round() as i64);
        let slot = *cells.entry(cell).or_insert(merged.len());
        match merged.get_mut(slot) {
            None => merged.push((point.contact.point, point.contact.normal, point.source)),
            Some((_, normal, source)) if point.source < *source => {
                (*normal, *source) = (point.contact.normal, point.source);
            }
            Some((_, normal, source)) if point.source == *source => *normal += point.contact.normal,
            Some(_) => {}
        }
    }
    merged
        .into_iter()
        .map(|(point, normal, _)| {
            let normal = normal.try_normalize(1e-12).unwrap_or(normal);
            Contact::new(point, normal)
        })
        .collect()
}

/// At most `count` contacts at distinct points that span the patch `contacts` (see the module
/// documentation); all its distinct points when there are no more than `count`.
pub(crate) fn representative_contacts(contacts: &[TouchingPoint], count: usize) -> Vec<Contact> {
    let contacts = distinct_points(contacts);
    if contacts.len() <= count {
        return contacts;
    }
    let normal = contacts.iter().map(|c| c.normal).sum::<Vector3<f64>>();
    let normal = normal.try_normalize(1e-12).unwrap_or(contacts[0].normal);
    let helper = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = normal.cross(&helper).normalize();
    let t2 = normal.cross(&t1);
    let planar: Vec<Vector2<f64>> = contacts
        .iter()
        .map(|c| Vector2::new(c.point.dot(&t1), c.point.dot(&t2)))
        .collect();
    let centre = planar.iter().sum::<Vector2<f64>>() / planar.len() as f64;
    let covariance = planar
        .iter()
        .map(|q| (q - centre) * (q - centre).transpose())
        .sum::<Matrix2<f64>>();
    let eigen = covariance.symmetric_eigen();
    let principal = eigen.eigenvectors.column(eigen.eigenvalues.imax()).into_owned();
    let mut chosen: Vec<usize> = Vec::with_capacity(count);
    for k in 0..count {
        // Half a step off the principal axis, so that a rectangular patch gives its corners
        // rather than ties between them.
        let angle = std::f64::consts::TAU * (k as f64 + 0.5) / count as f64;
        let rotation = nalgebra::Rotation2::new(angle);
        let direction = rotation * principal;
        let farthest = (0..planar.len())
            .max_by(|a, b| planar[*a].dot(&direction).total_cmp(&planar[*b].dot(&direction)))
            .unwrap_or(0);
        if !chosen.contains(&farthest) {
            chosen.push(farthest);
        }
    }
    chosen.into_iter().map(|index| contacts[index]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{TriangleMesh, from_parry_vector, to_parry_pose, to_parry_vector};
    use crate::gripper::{PieceQuery, ShapeRepresentation};
    use crate::object::ObjectOptions;
    use nalgebra::UnitQuaternion;
    use parry3d_f64::shape::{Compound, ConvexPolyhedron, Cuboid, SharedShape};

    /// A 4 cm cube turned by 45° about z: a vertical edge at y = 2√2 cm, along z.
    fn turned_cube() -> GraspObject {
        let (vertices, triangles) = Cuboid::new(Vector::splat(0.02)).to_trimesh();
        let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_4);
        let vertices = vertices
            .into_iter()
            .map(|v| turn * from_parry_vector(v))
            .collect();
        let mesh = TriangleMesh::from_parts(vertices, triangles).unwrap();
        GraspObject::from_mesh(mesh, &ObjectOptions::default()).unwrap()
    }

    #[test]
    fn a_compound_finger_pushes_along_the_face_of_the_piece_that_touches() {
        let object = turned_cube();
        let surface = SurfaceNormals::new(&object);
        // A pad 2 × 1 × 5 cm above the edge (its face y = 0 of the shape frame 0.1 mm above it),
        // in two convex pieces, each described in a frame turned by 90° about z: a normal read
        // in a piece's own frame would be +x, not −y.
        let turn = UnitQuaternion::from_euler_angles(0.0, 0.0, std::f64::consts::FRAC_PI_2);
        let pieces = [(-0.01, 0.0), (0.0, 0.01)]
            .map(|(x0, x1)| {
                let offset = Vector3::new(0.5 * (x0 + x1), 0.005, 0.0);
                let piece_pose = Pose::new(offset, turn);
                let corners: Vec<Vector> = (0..8)
                    .map(|i| {
                        let corner = Vector3::new(
                            if i & 1 == 0 { x0 } else { x1 },
                            if i & 2 == 0 { 0.0 } else { 0.01 },
                            if i & 4 == 0 { -0.025 } else { 0.025 },
                        );
                        to_parry_vector(&piece_pose.inverse().transform_point(&corner))
                    })
                    .collect();
                let piece = ConvexPolyhedron::from_convex_hull(&corners).unwrap();
                (to_parry_pose(&piece_pose), SharedShape::new(piece))
            })
            .to_vec();
        // Queried piece by piece (a convex decomposition), and as one shape through parry's
        // composite query (as a mesh link is): the same normals either way.
        let finger = QueryShape {
            link: 0,
            origin: Pose::identity(),
            shape: SharedShape::new(Compound::new(pieces.clone())),
            representation: ShapeRepresentation::ConvexDecomposition,
            piece_queries: pieces.iter().map(|(_, piece)| PieceQuery::new(piece)).collect(),
            pieces,
            surface_point: Vector3::zeros(),
            sphere_center: Vector3::zeros(),
            sphere_radius: 0.03,
        };
        let as_one_shape = QueryShape {
            pieces: Vec::new(),
            piece_queries: Vec::new(),
            ..finger.clone()
        };
        let edge = 0.02 * 2f64.sqrt();
        let pose = Pose::from_translation(Vector3::new(0.0013, edge + 1e-4, 0.0));
        for shape in [finger, as_one_shape] {
            let mut points = Vec::new();
            touching_points(&shape, &pose, &object, &surface, 5e-4, &mut points).unwrap();
            let on_edge: Vec<_> = points
                .iter()
                .filter(|p| (p.contact.point.y - edge).abs() < 1e-9)
                .collect();
            assert!(!on_edge.is_empty(), "{points:?}");
            for point in on_edge {
                assert!((point.contact.normal + Vector3::y()).norm() < 1e-9, "{point:?}");
                assert_eq!(point.source, NormalSource::FingerFace);
            }
        }
    }

    #[test]
    fn the_nearest_direction_of_a_cone_is_the_direction_itself_inside_and_on_its_side_outside() {
        let (x, y, z) = (Vector3::x(), Vector3::y(), Vector3::z());
        let inside = Vector3::new(1.0, 2.0, 3.0).normalize();
        assert_eq!(nearest_in_cone(&inside, &[x, y, z]), inside);
        let above = Vector3::new(1.0, 1.0, 1.0).normalize();
        let side = nearest_in_cone(&above, &[x, y]);
        assert!(
            (side - Vector3::new(1.0, 1.0, 0.0).normalize()).norm() < 1e-12,
            "{side:?}"
        );
        let beyond = Vector3::new(-1.0, 0.5, 0.0).normalize();
        assert!((nearest_in_cone(&beyond, &[x, y]) - y).norm() < 1e-12);
        // Within 20° of the cone a direction stands; farther out it is turned to 20° out.
        let tilted = UnitQuaternion::from_euler_angles(0.3, 0.0, 0.0) * y;
        assert_eq!(
            within_angle_of_cone(&tilted, &[x, y], FACE_TILT_BEYOND_SURFACE),
            (tilted, false)
        );
        let far = UnitQuaternion::from_euler_angles(0.6, 0.0, 0.0) * y;
        let (turned, inside) = within_angle_of_cone(&far, &[x, y], FACE_TILT_BEYOND_SURFACE);
        assert!(!inside && (turned.angle(&y) - FACE_TILT_BEYOND_SURFACE).abs() < 1e-12);
        assert!(within_angle_of_cone(&y, &[x, y], FACE_TILT_BEYOND_SURFACE).1);
    }
}

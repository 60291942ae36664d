//! Contacts between a closed finger and the object: parry contact manifolds, reduced to a few
//! representative points per finger before the wrench-space hull.
//!
//! Against a triangle mesh parry returns one manifold per triangle in range, hundreds of points
//! for a pad on a face (CRATES.md §3). Each finger's patch is reduced to its extreme points: the
//! points farthest along `k` directions spread evenly in the patch's tangent plane, half a step
//! off its principal axis. They span the patch, so the torques they can resist are kept.

use nalgebra::{Matrix2, Vector2, Vector3};
use parry3d_f64::math::Vector;
use parry3d_f64::query::{
    ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher, TrackedContact,
};
use parry3d_f64::shape::{FeatureId, Shape};

use super::EvaluateError;
use crate::geometry::{from_parry_vector, to_parry_pose};
use crate::object::GraspObject;
use crate::pose::Pose;
use crate::quality::Contact;

/// The contact points (object frame) and inward normals between a shape at `pose` and the
/// object, within `prediction` metres.
pub(crate) fn touching_points(
    shape: &dyn Shape,
    pose: &Pose,
    object: &GraspObject,
    prediction: f64,
    out: &mut Vec<Contact>,
) -> Result<(), EvaluateError> {
    let mut manifolds: Vec<ContactManifold<(), ()>> = Vec::new();
    let shape_pose = to_parry_pose(pose);
    // The object sits at the identity, so the object's pose in the shape frame is the inverse.
    DefaultQueryDispatcher
        .contact_manifolds(
            &shape_pose.inverse(),
            shape,
            object.trimesh(),
            prediction,
            &mut manifolds,
            &mut None,
        )
        .map_err(|unsupported| EvaluateError::Geometry(format!("{unsupported:?}")))?;
    for manifold in &manifolds {
        // local_n1 is the shape's outward normal: the direction the finger pushes.
        let Some(manifold_normal) = manifold.local_n1.try_normalize() else {
            continue;
        };
        for point in manifold.points.iter().filter(|point| point.dist <= prediction) {
            let subshape = manifold.subshape_poses.as_ref().and_then(|poses| poses.pos2);
            let local = subshape.map_or(point.local_p2, |p| p.transform_point(point.local_p2));
            let normal = finger_face_normal(shape, point).unwrap_or(manifold_normal);
            out.push(Contact::new(
                from_parry_vector(local),
                from_parry_vector(shape_pose.rotation * normal),
            ));
        }
    }
    Ok(())
}

/// The finger's own outward normal (shape frame) at a contact where a face of the finger
/// touches an edge or a vertex of the mesh, if the shape can tell it.
///
/// A mesh has no normal on its edges and vertices: a flat pad resting on a convex edge (a
/// faceted cylinder's side, a box's rim) pushes along the pad's normal, whereas each triangle
/// meeting there reports its own face normal (up to one per triangle for a single pad point).
/// Where the mesh touches with a face, that face's normal (the manifold's) stands.
fn finger_face_normal(shape: &dyn Shape, point: &TrackedContact<()>) -> Option<Vector> {
    if !point.fid1.is_face() || point.fid2.is_face() {
        return None;
    }
    // The manifold's feature ids follow the clipping's numbering, not the shape's own: ask the
    // shape which of its faces the point is on.
    let (_, feature) = shape.project_local_point_and_get_feature(point.local_p1);
    if !matches!(feature, FeatureId::Face(_)) {
        return None;
    }
    shape
        .feature_normal_at_point(0, feature, point.local_p1)
        .and_then(|normal| normal.try_normalize())
}

/// Points closer than this (metres) are one contact: neighbouring triangles of a mesh report
/// the same touching point in their own manifolds.
const SAME_POINT: f64 = 1e-7;

/// The contacts of `contacts` at distinct points (the first of each cluster of
/// [`SAME_POINT`]-sized grid cells).
fn distinct_points(contacts: &[Contact]) -> Vec<Contact> {
    let mut seen = std::collections::HashSet::new();
    contacts
        .iter()
        .filter(|contact| seen.insert((contact.point / SAME_POINT).map(|v| v.round() as i64)))
        .copied()
        .collect()
}

/// At most `count` contacts at distinct points that span the patch `contacts` (see the module
/// documentation); all its distinct points when there are no more than `count`.
pub(crate) fn representative_contacts(contacts: &[Contact], count: usize) -> Vec<Contact> {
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

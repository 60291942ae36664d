//! Queries of a gripper shape against the object's triangle mesh, piece by convex piece.
//!
//! parry's queries of a shape against a mesh visit every triangle inside the shape's
//! axis-aligned box in the object frame, and run GJK against the shape for each: a palm hull
//! near the object meets thousands of triangles that way. Here the object's bounding-volume
//! tree is walked with each convex piece's oriented box (its local box, loosened by the query's
//! reach or swept by its motion): a node or triangle is skipped when its box misses the piece's
//! box in the object frame or in the piece's own frame, so only the few triangles right at the
//! piece reach the exact convex–triangle query, which stops as soon as the answer is known. A
//! shape without convex pieces (an exact link mesh) goes to parry's mesh query as it is.

use nalgebra::Vector3;
use parry3d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry3d_f64::math::{Pose as ParryPose, Vector};
use parry3d_f64::query::details::NormalConstraints;
use parry3d_f64::query::{
    self, ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher, ShapeCastOptions,
};
use parry3d_f64::shape::{Shape, Triangle};

use super::EvaluateError;
use crate::geometry::{to_parry_pose, to_parry_vector};
use crate::gripper::QueryShape;
use crate::object::GraspObject;
use crate::pose::Pose;

pub(crate) fn geometry_error(unsupported: impl std::fmt::Debug) -> EvaluateError {
    EvaluateError::Geometry(format!("{unsupported:?}"))
}

/// The object's triangles (index and triangle) whose boxes meet `local_box` placed at `pose`
/// (object frame), in the frame of the box and the object frame both.
fn candidates<'a>(
    object: &'a GraspObject,
    pose: &ParryPose,
    local_box: Aabb,
) -> impl Iterator<Item = (u32, Triangle)> + 'a {
    let world_box = local_box.transform_by(pose);
    let inverse = pose.inverse();
    let mesh = object.trimesh();
    mesh.bvh()
        .leaves(move |node| {
            let node_box = node.aabb();
            node_box.intersects(&world_box) && node_box.transform_by(&inverse).intersects(&local_box)
        })
        .map(|index| (index, mesh.triangle(index)))
        .filter(move |(_, triangle)| {
            let corners = [triangle.a, triangle.b, triangle.c].map(|corner| inverse.transform_point(corner));
            Aabb::from_points(corners).intersects(&local_box)
        })
}

/// Each convex piece of `shape` placed at `pose` (object frame).
fn placed_pieces<'a>(
    shape: &'a QueryShape,
    pose: &Pose,
) -> impl Iterator<Item = (ParryPose, &'a dyn Shape)> + 'a {
    let placed = to_parry_pose(pose);
    shape
        .pieces
        .iter()
        .map(move |(piece_pose, piece)| (placed * *piece_pose, piece.as_ref()))
}

/// Whether `shape` at `pose` (object frame) intersects the object's surface.
pub(crate) fn intersects_object(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
) -> Result<bool, EvaluateError> {
    if shape.pieces.is_empty() {
        let hit = query::intersection_test(
            &to_parry_pose(pose),
            shape.shape.as_ref(),
            &ParryPose::IDENTITY,
            object.trimesh(),
        )
        .map_err(geometry_error)?;
        return Ok(hit.intersecting);
    }
    for (piece_pose, piece) in placed_pieces(shape, pose) {
        for (_, triangle) in candidates(object, &piece_pose, piece.compute_local_aabb()) {
            let hit = query::intersection_test(&piece_pose, piece, &ParryPose::IDENTITY, &triangle)
                .map_err(geometry_error)?;
            if hit.intersecting {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// The gap between `shape` at `pose` and the object's surface when it is below `reach`, else
/// `reach` (0 when they touch or overlap).
pub(crate) fn object_gap(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    reach: f64,
) -> Result<f64, EvaluateError> {
    if shape.pieces.is_empty() {
        let contact = query::contact(
            &to_parry_pose(pose),
            shape.shape.as_ref(),
            &ParryPose::IDENTITY,
            object.trimesh(),
            reach,
        )
        .map_err(geometry_error)?;
        return Ok(contact.map_or(reach, |contact| contact.dist.clamp(0.0, reach)));
    }
    let mut gap = reach;
    for (piece_pose, piece) in placed_pieces(shape, pose) {
        let local_box = piece.compute_local_aabb();
        let inverse = piece_pose.inverse();
        for (_, triangle) in candidates(object, &piece_pose, local_box.loosened(reach)) {
            // A triangle whose box misses the piece's box loosened by the smallest gap found
            // so far cannot be nearer.
            let corners = [triangle.a, triangle.b, triangle.c].map(|corner| inverse.transform_point(corner));
            if gap < reach && !Aabb::from_points(corners).intersects(&local_box.loosened(gap)) {
                continue;
            }
            let contact = query::contact(&piece_pose, piece, &ParryPose::IDENTITY, &triangle, gap)
                .map_err(geometry_error)?;
            if let Some(contact) = contact {
                gap = gap.min(contact.dist.max(0.0));
                if gap == 0.0 {
                    return Ok(0.0);
                }
            }
        }
    }
    Ok(gap)
}

/// The first time `t ∈ [0, 1]` at which `shape`, moving from `start` (object frame) by
/// `travel` in a straight line, touches the object's surface, if it does.
pub(crate) fn object_impact(
    shape: &QueryShape,
    start: &Pose,
    travel: &Vector3<f64>,
    object: &GraspObject,
) -> Result<Option<f64>, EvaluateError> {
    let options = ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    let velocity = to_parry_vector(travel);
    let still = to_parry_vector(&Vector3::zeros());
    let cast = |pose: &ParryPose, piece: &dyn Shape, target: &dyn Shape, before: f64| {
        let options = ShapeCastOptions {
            max_time_of_impact: before,
            ..options
        };
        query::cast_shapes(
            pose,
            velocity,
            piece,
            &ParryPose::IDENTITY,
            still,
            target,
            options,
        )
        .map(|hit| hit.map(|hit| hit.time_of_impact))
        .map_err(geometry_error)
    };
    if shape.pieces.is_empty() {
        return cast(&to_parry_pose(start), shape.shape.as_ref(), object.trimesh(), 1.0);
    }
    let mut first: Option<f64> = None;
    for (piece_pose, piece) in placed_pieces(shape, start) {
        let local_box = piece.compute_local_aabb();
        let local_travel = piece_pose.rotation.inverse() * velocity;
        let swept = local_box.merged(&Aabb::new(
            local_box.mins + local_travel,
            local_box.maxs + local_travel,
        ));
        for (_, triangle) in candidates(object, &piece_pose, swept) {
            // Only an earlier impact than the first found so far matters.
            if let Some(time) = cast(&piece_pose, piece, &triangle, first.unwrap_or(1.0))? {
                first = Some(first.map_or(time, |earlier| earlier.min(time)));
            }
        }
    }
    Ok(first)
}

/// Calls `visit` with every contact manifold between `shape` at `pose` (object frame) and an
/// object triangle within `prediction`, with the part of the shape it is of (a convex piece, a
/// mesh link's triangle, or the shape itself) and that part's pose in the object frame. Each
/// manifold is computed afresh (no cached normal or points of another pose), its `subshape2`
/// the object triangle's index, and against the object's normal constraints (its pseudo-normals
/// at internal edges), as parry's mesh manifolds are.
pub(crate) fn object_manifolds(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    prediction: f64,
    visit: &mut dyn FnMut(&dyn Shape, &ParryPose, &ContactManifold<(), ()>),
) -> Result<(), EvaluateError> {
    let shape_pose = to_parry_pose(pose);
    if shape.pieces.is_empty() {
        let mut manifolds: Vec<ContactManifold<(), ()>> = Vec::new();
        // The object sits at the identity: its pose in the shape frame is the inverse.
        DefaultQueryDispatcher
            .contact_manifolds(
                &shape_pose.inverse(),
                shape.shape.as_ref(),
                object.trimesh(),
                prediction,
                &mut manifolds,
                &mut None,
            )
            .map_err(geometry_error)?;
        for manifold in &manifolds {
            match shape.shape.as_composite_shape() {
                Some(composite) => composite.map_part_at(manifold.subshape1, &mut |part_pose, part, _| {
                    visit(part, &part_pose.map_or(shape_pose, |p| shape_pose * *p), manifold)
                }),
                None => visit(shape.shape.as_ref(), &shape_pose, manifold),
            }
        }
        return Ok(());
    }
    let mesh = object.trimesh();
    let mut manifold = ContactManifold::<(), ()>::new();
    for (index, (piece_pose, piece)) in shape.pieces.iter().enumerate() {
        let placed = shape_pose * *piece_pose;
        let to_piece = placed.inverse();
        let near = piece.compute_local_aabb().loosened(prediction);
        for (triangle_index, triangle) in candidates(object, &placed, near) {
            let constraints = mesh.triangle_normal_constraints(triangle_index);
            manifold.clear();
            manifold.subshape1 = index as u32;
            manifold.subshape2 = triangle_index;
            manifold.local_n1 = Vector::ZERO;
            manifold.local_n2 = Vector::ZERO;
            DefaultQueryDispatcher
                .contact_manifold_convex_convex(
                    &to_piece,
                    piece.as_ref(),
                    &triangle,
                    None,
                    constraints.as_ref().map(|c| c as &dyn NormalConstraints),
                    prediction,
                    &mut manifold,
                )
                .map_err(geometry_error)?;
            visit(piece.as_ref(), &placed, &manifold);
        }
    }
    Ok(())
}

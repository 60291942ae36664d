//! Queries of a gripper shape against the object's triangle mesh, piece by convex piece.
//!
//! parry's queries of a shape against a mesh visit every triangle inside the shape's
//! axis-aligned box in the object frame, and run GJK against the shape for each: a palm hull
//! near the object meets thousands of triangles that way. Here the object's bounding-volume
//! tree is walked with each convex piece's oriented box (its local box, loosened by the query's
//! reach or swept by its motion): a node or triangle is skipped when its box misses the piece's
//! box in the object frame or in the piece's own frame, so only the few triangles right at the
//! piece reach the exact convex–triangle query, which stops as soon as the answer is known. A
//! triangle of a gap or cast is skipped as well when the piece lies wholly on one side of its
//! plane, farther than the query needs (or reaching the plane too late or never): a pad over a
//! finely meshed face is as far from the planes of all the triangles under it as from the
//! nearest, and each needs only the piece's two support points along the normal. A gap is
//! found by walking the tree nearest node first, skipping what lies no nearer than the
//! smallest gap found so far (from the start, the gap to the triangle nearest at the caller's
//! previous pose); a linear cast walks the tree in the order the moving box reaches its nodes
//! and skips what it cannot reach before the first impact found; contact manifolds are
//! computed only for the triangles within the contact prediction of a piece's box. Pieces with
//! a vertex graph ([`PieceQuery`](crate::gripper::PieceQuery)) give GJK its support points by
//! climbing it. A shape without convex pieces (an exact link mesh) goes to parry's mesh query
//! as it is.

use nalgebra::Vector3;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::{Matrix, Pose as ParryPose, Vector};
use parry3d_f64::query::details::NormalConstraints;
use parry3d_f64::query::{
    self, ContactManifold, DefaultQueryDispatcher, PersistentQueryDispatcher, ShapeCastOptions,
};
use parry3d_f64::shape::{Shape, Triangle};

use super::EvaluateError;
use crate::geometry::{HullSupport, to_parry_pose, to_parry_vector};
use crate::gripper::QueryShape;
use crate::object::GraspObject;
use crate::pose::Pose;

pub(crate) fn geometry_error(unsupported: impl std::fmt::Debug) -> EvaluateError {
    EvaluateError::Geometry(format!("{unsupported:?}"))
}

/// A convex piece placed in the object frame, with a box of it in its own frame (its local
/// box, or that box swept by a motion) and what the box tests need.
struct PlacedPiece<'a> {
    piece: &'a dyn Shape,
    /// Its vertex graph for climbing support points, if it has one.
    support: Option<&'a HullSupport>,
    /// From the piece's frame to the object frame.
    pose: ParryPose,
    /// From the object frame to the piece's frame.
    to_local: ParryPose,
    /// The absolute values of the rotation from the object frame to the piece's frame.
    abs_to_local: Matrix,
    /// The box, in the piece's frame.
    local_box: Aabb,
    /// The box's bounding box in the object frame.
    world_box: Aabb,
}

impl<'a> PlacedPiece<'a> {
    fn new(
        piece: &'a dyn Shape,
        support: Option<&'a HullSupport>,
        pose: ParryPose,
        local_box: Aabb,
    ) -> PlacedPiece<'a> {
        let to_local = pose.inverse();
        PlacedPiece {
            piece,
            support,
            pose,
            to_local,
            abs_to_local: Matrix::from_quat(to_local.rotation).abs(),
            local_box,
            world_box: local_box.transform_by(&pose),
        }
    }

    /// A lower bound of the distance from the box to `world` (a box in the object frame): the
    /// larger of their distances in the object frame and in the piece's frame (0 when they
    /// meet in both), or only the first when it exceeds `limit`.
    fn box_gap(&self, world: &Aabb, limit: f64) -> f64 {
        let in_object_frame = box_distance(&self.world_box, world);
        if in_object_frame > limit {
            return in_object_frame;
        }
        let centre = self.to_local.transform_point(world.center());
        let half = self.abs_to_local * world.half_extents();
        let in_piece_frame = Aabb::new(centre - half, centre + half);
        in_object_frame.max(box_distance(&self.local_box, &in_piece_frame))
    }

    /// The corners of `triangle` (object frame) in the piece's frame.
    fn local_corners(&self, triangle: &Triangle) -> [Vector; 3] {
        [triangle.a, triangle.b, triangle.c].map(|corner| self.to_local.transform_point(corner))
    }

    /// A lower bound of the distance from the piece to `triangle` (object frame): the distance
    /// of the triangle's box in the piece's frame, and, when that is below `limit` and
    /// `beyond_plane` holds, the distance of the piece's box to the triangle's plane if the box
    /// lies wholly on one side of it (a pad over a finely meshed face is as far from the plane
    /// of every triangle under it as from the nearest one).
    fn triangle_bound(&self, triangle: &Triangle, beyond_plane: bool, limit: f64) -> f64 {
        let corners = self.local_corners(triangle);
        let boxed = box_distance(&self.local_box, &Aabb::from_points(corners));
        if !beyond_plane || boxed >= limit {
            return boxed;
        }
        plane_separation(&corners, &self.local_box).map_or(boxed, |(_, distance)| boxed.max(distance))
    }
}

/// When the box `local_box` lies wholly on one side of the plane of the triangle `corners` (in
/// the box's frame): the plane's unit normal towards the box and the box's distance to the
/// plane; `None` when the plane cuts the box or the triangle is degenerate.
fn plane_separation(corners: &[Vector; 3], local_box: &Aabb) -> Option<(Vector, f64)> {
    let [a, b, c] = *corners;
    let mut normal = (b - a).cross(c - a).try_normalize()?;
    let mut centre = normal.dot(local_box.center() - a);
    if centre < 0.0 {
        normal = -normal;
        centre = -centre;
    }
    let distance = centre - normal.abs().dot(local_box.half_extents());
    (distance >= 0.0).then_some((normal, distance))
}

/// The distance between two boxes (0 when they meet).
fn box_distance(a: &Aabb, b: &Aabb) -> f64 {
    (a.mins - b.maxs).max(b.mins - a.maxs).max(Vector::ZERO).length()
}

/// The object's triangles (index and triangle) within `margin` of the piece's box, as far as
/// the box tests of the object's bounding-volume tree and of each triangle tell (the plane
/// test saves less than it costs here: a triangle near a pad's box is mostly near the pad).
fn candidates<'a>(
    object: &'a GraspObject,
    piece: &'a PlacedPiece,
    margin: f64,
) -> impl Iterator<Item = (u32, Triangle)> + 'a {
    let mesh = object.trimesh();
    mesh.bvh()
        .leaves(move |node| piece.box_gap(&node.aabb(), margin) <= margin)
        .map(|index| (index, mesh.triangle(index)))
        .filter(move |(_, triangle)| piece.triangle_bound(triangle, false, margin) <= margin)
}

/// Each convex piece of `shape` placed at `pose` (object frame), with its local box.
fn placed_pieces<'a>(shape: &'a QueryShape, pose: &Pose) -> impl Iterator<Item = PlacedPiece<'a>> + 'a {
    let placed = to_parry_pose(pose);
    shape
        .pieces
        .iter()
        .zip(&shape.piece_queries)
        .map(move |((piece_pose, piece), query)| {
            PlacedPiece::new(
                piece.as_ref(),
                query.support.as_deref(),
                placed * *piece_pose,
                query.local_box,
            )
        })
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
    for piece in placed_pieces(shape, pose) {
        for (_, triangle) in candidates(object, &piece, 0.0) {
            let hit = query::intersection_test(&piece.pose, piece.piece, &ParryPose::IDENTITY, &triangle)
                .map_err(geometry_error)?;
            if hit.intersecting {
                return Ok(true);
            }
        }
    }
    Ok(false)
}

/// What a gap query of one convex piece of a shape starts from and leaves behind.
#[derive(Clone, Copy, Debug)]
pub(crate) struct PieceGap {
    /// The object triangle last found nearest to the piece, `u32::MAX` when none (a shape's
    /// successive poses while a finger closes keep the same triangles near).
    pub nearest: u32,
    /// A lower bound of the piece's gap at the queried pose.
    pub lower_bound: f64,
    /// Whether the last query measured the piece; one whose lower bound was no smaller than
    /// the shape's gap is skipped and keeps its bound.
    pub measured: bool,
}

impl PieceGap {
    /// A piece of which nothing is known yet.
    pub(crate) const UNKNOWN: PieceGap = PieceGap {
        nearest: u32::MAX,
        lower_bound: f64::NEG_INFINITY,
        measured: false,
    };
}

/// The gap between `shape` at `pose` and the object's surface when it is below `reach`, else
/// `reach` (0 when they touch or overlap).
///
/// `pieces[i]` is what is known of piece `i` at this pose: the triangle last found nearest to
/// it, whose gap bounds the tree walk from the start, and a lower bound of its gap (raised
/// here by its bounding sphere's distance to the object's box). The piece of the smallest
/// bound is measured first, then the others in turn, each skipped when its bound is no smaller
/// than the smallest gap found so far: it cannot be the nearest. A measured piece gets its gap
/// as its bound (or the bound of its walk when it found nothing nearer) and the triangle found
/// nearest.
pub(crate) fn object_gap(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    reach: f64,
    pieces: &mut [PieceGap],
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
    let placed = to_parry_pose(pose);
    let bounds = object.bounds();
    let object_box = Aabb::new(to_parry_vector(&bounds.min), to_parry_vector(&bounds.max));
    let queries = shape.pieces.iter().zip(&shape.piece_queries);
    for (((piece_pose, _), query), known) in queries.zip(pieces.iter_mut()) {
        let centre = (placed * *piece_pose).transform_point(query.sphere_center);
        let sphere_gap = box_distance(&object_box, &Aabb::new(centre, centre)) - query.sphere_radius;
        known.lower_bound = known.lower_bound.max(sphere_gap);
        known.measured = false;
    }
    let first = (0..pieces.len())
        .min_by(|&a, &b| pieces[a].lower_bound.total_cmp(&pieces[b].lower_bound))
        .unwrap_or(0);
    let mut gap = reach;
    let failure = std::cell::Cell::new(None);
    let mesh = object.trimesh();
    for index in std::iter::once(first).chain((0..pieces.len()).filter(|&index| index != first)) {
        let known = &mut pieces[index];
        if known.lower_bound >= gap {
            continue;
        }
        let ((piece_pose, piece), query) = (&shape.pieces[index], &shape.piece_queries[index]);
        let piece = PlacedPiece::new(
            piece.as_ref(),
            query.support.as_deref(),
            placed * *piece_pose,
            query.local_box,
        );
        let climbing = piece.support.map(HullSupport::warm);
        // The gap to triangle `index` when it is below `best`.
        let triangle_gap = |index: u32, best: f64| {
            let triangle = mesh.triangle(index);
            if piece.triangle_bound(&triangle, true, best) >= best {
                return None;
            }
            let contact = match &climbing {
                Some(support) => Ok(query::details::contact_support_map_support_map(
                    &piece.to_local,
                    support,
                    &triangle,
                    best,
                )),
                None => query::contact(&piece.pose, piece.piece, &ParryPose::IDENTITY, &triangle, best),
            };
            match contact {
                Ok(contact) => contact.map(|contact| contact.dist.max(0.0)),
                Err(unsupported) => {
                    failure.set(Some(geometry_error(unsupported)));
                    None
                }
            }
        };
        // The last nearest triangle's gap bounds the walk; the tree's nodes nearest the piece
        // come first, and a node or triangle no nearer than the smallest gap found so far is
        // skipped.
        let hinted = (known.nearest != u32::MAX)
            .then(|| triangle_gap(known.nearest, gap))
            .flatten()
            .filter(|&hinted| hinted < gap);
        let bound = hinted.unwrap_or(gap);
        let walked = mesh.bvh().find_best(
            bound,
            |node, best| piece.box_gap(&node.aabb(), best),
            triangle_gap,
        );
        if let Some(error) = failure.take() {
            return Err(error);
        }
        known.measured = true;
        known.lower_bound = known.lower_bound.max(bound);
        match (walked, hinted) {
            (Some((triangle, nearer)), _) => {
                gap = nearer;
                known.nearest = triangle;
                known.lower_bound = nearer;
            }
            (None, Some(hinted)) => gap = hinted,
            (None, None) => {}
        }
        if gap == 0.0 {
            return Ok(0.0);
        }
    }
    Ok(gap)
}

/// Just above the latest time of impact a cast looks for (1): the bound of the tree walk,
/// which keeps what it finds strictly below its bound.
const LATEST_IMPACT: f64 = 1.0 + f64::EPSILON;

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
    let failure = std::cell::Cell::new(None);
    let mesh = object.trimesh();
    for piece in placed_pieces(shape, start) {
        let local_travel = piece.to_local.rotation * velocity;
        let climbing = piece.support.map(HullSupport::warm);
        // The tree's nodes in the order the moving box reaches them (the time it first meets a
        // node's box, in the object frame and in the piece's, is a lower bound of the times of
        // impact inside it): a node or triangle the box cannot reach before the first impact
        // found is skipped, as is a triangle whose plane the piece, wholly on one side of it,
        // reaches no earlier or never.
        let entry = |world: &Aabb, best: f64| {
            let Some(in_object_frame) =
                sweep_entry(&piece.world_box, velocity, world).filter(|&entry| entry < best)
            else {
                return f64::MAX;
            };
            let centre = piece.to_local.transform_point(world.center());
            let half = piece.abs_to_local * world.half_extents();
            let in_piece_frame = Aabb::new(centre - half, centre + half);
            sweep_entry(&piece.local_box, local_travel, &in_piece_frame)
                .map_or(f64::MAX, |entry| entry.max(in_object_frame))
        };
        let before = first.unwrap_or(LATEST_IMPACT);
        let hit = mesh.bvh().find_best(
            before,
            |node, best| entry(&node.aabb(), best),
            |index, best| {
                let triangle = mesh.triangle(index);
                let corners = piece.local_corners(&triangle);
                let reached = sweep_entry(&piece.local_box, local_travel, &Aabb::from_points(corners))?;
                if reached >= best {
                    return None;
                }
                if let Some((normal, distance)) = plane_separation(&corners, &piece.local_box) {
                    let approach = -normal.dot(local_travel);
                    // Apart from the plane and not closing in, or reaching it too late.
                    if (approach <= 0.0 && distance > 0.0) || (approach > 0.0 && distance >= best * approach)
                    {
                        return None;
                    }
                }
                let before = best.min(1.0);
                let time = match &climbing {
                    // The triangle as seen from the piece, moving towards it.
                    Some(support) => Ok(query::details::cast_shapes_support_map_support_map(
                        &piece.to_local,
                        -local_travel,
                        support,
                        &triangle,
                        ShapeCastOptions {
                            max_time_of_impact: before,
                            ..options
                        },
                    )
                    .map(|hit| hit.time_of_impact)),
                    None => cast(&piece.pose, piece.piece, &triangle, before),
                };
                match time {
                    Ok(time) => time,
                    Err(error) => {
                        failure.set(Some(error));
                        None
                    }
                }
            },
        );
        if let Some(error) = failure.take() {
            return Err(error);
        }
        if let Some((_, time)) = hit {
            first = Some(first.map_or(time, |earlier: f64| earlier.min(time)));
        }
    }
    Ok(first)
}

/// The first time `t ∈ [0, 1]` at which `moving`, translated by `t · travel`, meets `still`
/// (boxes in one frame), if it does.
fn sweep_entry(moving: &Aabb, travel: Vector, still: &Aabb) -> Option<f64> {
    let (mut entry, mut exit) = (0.0f64, 1.0f64);
    for axis in 0..3 {
        let (low, high, speed) = (
            still.mins[axis] - moving.maxs[axis],
            still.maxs[axis] - moving.mins[axis],
            travel[axis],
        );
        if speed == 0.0 {
            if low > 0.0 || high < 0.0 {
                return None;
            }
            continue;
        }
        let (a, b) = (low / speed, high / speed);
        entry = entry.max(a.min(b));
        exit = exit.min(a.max(b));
    }
    (entry <= exit).then_some(entry)
}

/// A contact manifold of a part of a gripper shape (the part, its pose in the object frame)
/// with an object triangle.
pub(crate) type ManifoldVisitor<'a> = dyn FnMut(&dyn Shape, &ParryPose, &ContactManifold<(), ()>) + 'a;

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
    visit: &mut ManifoldVisitor,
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
    for (index, piece) in placed_pieces(shape, pose).enumerate() {
        for (triangle_index, triangle) in candidates(object, &piece, prediction) {
            let constraints = mesh.triangle_normal_constraints(triangle_index);
            manifold.clear();
            manifold.subshape1 = index as u32;
            manifold.subshape2 = triangle_index;
            manifold.local_n1 = Vector::ZERO;
            manifold.local_n2 = Vector::ZERO;
            DefaultQueryDispatcher
                .contact_manifold_convex_convex(
                    &piece.to_local,
                    piece.piece,
                    &triangle,
                    None,
                    constraints.as_ref().map(|c| c as &dyn NormalConstraints),
                    prediction,
                    &mut manifold,
                )
                .map_err(geometry_error)?;
            visit(piece.piece, &piece.pose, &manifold);
        }
    }
    Ok(())
}

//! Closing one finger to its first contact with the object, the palm or another finger.
//!
//! A finger moves its shapes along a path parameterised by `t ∈ [0, 1]` (open to closed);
//! everything else stays put: the object, the palm, and the other fingers at their current
//! closure. A finger whose joints are all prismatic translates its shapes linearly: parry's
//! linear shape cast gives the exact time of impact. Any other finger closes by conservative
//! advancement: the gap between each of its shapes and what it may hit is measured, and the
//! finger advances no farther than lets any point of the shape travel the gap; it stops when
//! a gap falls within the closing tolerance. The finger never passes through anything,
//! whatever its path. How far a point can travel comes from two bounds, the larger step of the
//! two standing: one on its speed over the whole closure, and one from the joints' axes where
//! the finger is (the speed of the shape's bounding sphere there, with a bound on how fast
//! the points' velocities change), which is the tighter near contact where the joints' motions
//! partly cancel (a parallel linkage keeps its pad from turning). Only the shape whose bound
//! limits the advance is measured again at each step; the others keep the closure their last
//! measurement let them reach.
//!
//! Gaps are measured cheaply where they are large: a bounding sphere against the object's
//! bounding box or against another shape's bounding sphere first, then a contact query within
//! the closing reach (a shape farther than the reach advances by the reach), against the object
//! through [`proximity`].
//!
//! Pairs of gripper shapes that overlap with the gripper open, belong to the same finger, or
//! whose links are parent and child or grandparent and grandchild (skipping links without
//! shapes) are never tested: URDF links overlap at their joints, and a finger's own links move
//! together.

use nalgebra::Vector3;
use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::{SharedShape, SupportMap};

use super::EvaluateError;
use super::proximity::{self, PieceGap, geometry_error};
use crate::geometry::{BoundingBox, HullSupport, WarmHullSupport, to_parry_pose, to_parry_vector};
use crate::gripper::{Gripper, JointKind, PieceQuery, QueryShape, QueryShapes};
use crate::object::GraspObject;
use crate::pose::Pose;

/// The largest number of advancement steps of one finger.
const MAX_STEPS: usize = 20_000;

/// How closely a non-linear finger is brought to what it hits.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClosingResolution {
    /// Gaps up to this size are measured exactly; a shape farther away advances by it (metres).
    pub reach: f64,
    /// A finger stops when a gap is at most this (metres).
    pub tolerance: f64,
}

/// What stopped a closing finger.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Stop {
    /// The object.
    Object,
    /// The palm or another finger.
    Gripper,
}

/// Where a finger stopped: its closure and what it touched.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Impact {
    /// The finger's closure, `0 ≤ t ≤ 1`.
    pub t: f64,
    /// What it touched.
    pub stop: Stop,
}

/// A shape of a closing finger.
#[derive(Clone, Debug)]
pub(crate) struct Mover {
    /// Its index in the gripper's [`QueryShapes`].
    pub shape: usize,
    /// A bound on the speed of any of its points, metres per unit of closure.
    pub speed: f64,
    /// A bound on the rate of change of any of its points' velocities, metres per unit of
    /// closure squared.
    acceleration: f64,
    /// The moving joints between the palm and its link.
    chain: Vec<ChainJoint>,
}

/// A joint that moves a closing shape, with its rate (joint units per unit of closure).
#[derive(Clone, Debug)]
struct ChainJoint {
    parent: usize,
    origin: Pose,
    axis: Vector3<f64>,
    revolute: bool,
    rate: f64,
}

impl Mover {
    /// A bound on the speed of the mover's points at the closure whose link poses (object
    /// frame) are `links`: the speed of its bounding sphere's centre plus the angular speed
    /// times the sphere's radius, from the joints' axes there.
    fn speed_at(&self, shape: &QueryShape, links: &[Pose]) -> f64 {
        let centre = links[shape.link]
            .compose(&shape.origin)
            .transform_point(&shape.sphere_center);
        let (mut angular, mut linear) = (Vector3::zeros(), Vector3::zeros());
        for joint in &self.chain {
            let frame = links[joint.parent].compose(&joint.origin);
            let axis = frame.orientation() * joint.axis * joint.rate;
            if joint.revolute {
                angular += axis;
                linear += axis.cross(&(centre - frame.position()));
            } else {
                linear += axis;
            }
        }
        linear.norm() + angular.norm() * shape.sphere_radius
    }

    /// How far the finger may close from a closure at which the mover's gap is at least `gap`
    /// and its speed bound there `speed_there` without the mover's points travelling `gap`:
    /// the larger of the steps the bound over the whole closure and the bound there (with the
    /// most its points' velocities can change over the step) allow.
    fn safe_advance(&self, gap: f64, speed_there: f64) -> f64 {
        if gap <= 0.0 {
            return 0.0;
        }
        let overall = if self.speed > 0.0 {
            gap / self.speed
        } else {
            f64::INFINITY
        };
        // speed_there · s + acceleration · s² / 2 = gap, for s ≥ 0.
        let root = speed_there * speed_there + 2.0 * self.acceleration * gap;
        let local = 2.0 * gap / (speed_there + root.sqrt());
        overall.max(local)
    }

    /// A bound on how far any of the mover's points travels while the finger closes by `span`
    /// from a closure where its speed bound is `speed_there`: the smaller of what the bound over
    /// the whole closure and the bound there (with the change of the velocities) allow.
    fn travel(&self, speed_there: f64, span: f64) -> f64 {
        (self.speed * span).min(speed_there * span + self.acceleration * span * span / 2.0)
    }

    /// A lower bound at closure `t` of a gap that `record` bounded from below earlier: it
    /// shrinks by no more than the mover's points can travel in between.
    fn gap_bound(&self, record: &GapRecord, t: f64) -> f64 {
        record.gap - self.travel(record.speed_there, t - record.closure)
    }
}

/// A lower bound of a closing shape's gap to one piece of what it may hit, from a measurement
/// at an earlier closure of the finger.
#[derive(Clone, Copy, Debug)]
struct GapRecord {
    /// The bound at that closure (metres).
    gap: f64,
    /// That closure.
    closure: f64,
    /// The mover's speed bound there ([`Mover::speed_at`]).
    speed_there: f64,
}

impl GapRecord {
    /// Nothing known.
    const UNKNOWN: GapRecord = GapRecord {
        gap: f64::NEG_INFINITY,
        closure: 0.0,
        speed_there: 0.0,
    };
}

/// The pose (object frame) of each mover's shape given the links' poses (object frame).
pub(crate) fn mover_poses(shapes: &QueryShapes, movers: &[Mover], links: &[Pose], out: &mut Vec<Pose>) {
    out.clear();
    out.extend(movers.iter().map(|mover| {
        let shape = &shapes.shapes()[mover.shape];
        links[shape.link].compose(&shape.origin)
    }));
}

/// What the evaluator knows about closing the gripper's fingers, built once.
#[derive(Clone, Debug)]
pub(crate) struct ClosingPlan {
    /// The shapes each finger moves, with their speed bounds.
    pub movers: Vec<Vec<Mover>>,
    /// Row-major over shape indices: whether a pair of shapes is tested while closing.
    tested: Vec<bool>,
    shape_count: usize,
}

impl ClosingPlan {
    /// The plan of `gripper` with its shapes `shapes`.
    pub fn new(gripper: &Gripper, shapes: &QueryShapes) -> Result<ClosingPlan, EvaluateError> {
        let finger_count = gripper.fingers().len();
        let open = gripper.joint_values(&vec![0.0; finger_count]);
        let movers = (0..finger_count)
            .map(|index| {
                let mut closure = vec![0.0; finger_count];
                closure[index] = 1.0;
                let closed = gripper.joint_values(&closure);
                gripper.fingers()[index]
                    .links
                    .iter()
                    .flat_map(|&link| shapes.of_link(link))
                    .map(|shape| motion_bounds(gripper, shape, &shapes.shapes()[shape], &open, &closed))
                    .collect()
            })
            .collect::<Vec<Vec<Mover>>>();
        // The finger of each link, or None for the palm.
        let finger_of = |link: usize| {
            gripper
                .fingers()
                .iter()
                .position(|finger| finger.links.contains(&link))
        };
        let open_poses = gripper.link_poses_in_frame(&open);
        let all = shapes.shapes();
        let shape_count = all.len();
        let mut tested = vec![false; shape_count * shape_count];
        for a in 0..shape_count {
            for b in a + 1..shape_count {
                let (link_a, link_b) = (all[a].link, all[b].link);
                let (finger_a, finger_b) = (finger_of(link_a), finger_of(link_b));
                if finger_a == finger_b || joined(gripper, link_a, link_b) {
                    continue;
                }
                let pose_a = open_poses[link_a].compose(&all[a].origin);
                let pose_b = open_poses[link_b].compose(&all[b].origin);
                let overlapping = query::intersection_test(
                    &to_parry_pose(&pose_a),
                    all[a].shape.as_ref(),
                    &to_parry_pose(&pose_b),
                    all[b].shape.as_ref(),
                )
                .map_err(|unsupported| EvaluateError::Geometry(format!("{unsupported:?}")))?
                .intersecting;
                tested[a * shape_count + b] = !overlapping;
                tested[b * shape_count + a] = !overlapping;
            }
        }
        Ok(ClosingPlan {
            movers,
            tested,
            shape_count,
        })
    }

    /// Whether a closing finger's shape `mover` stops on the gripper shape `other`.
    pub fn is_tested(&self, mover: usize, other: usize) -> bool {
        self.tested[mover * self.shape_count + other]
    }
}

/// Whether links `a` and `b` are near each other in the kinematic tree: one is the parent or
/// grandparent of the other, skipping links without shapes. Their shapes meet at the joints
/// between them, the more so as convex stand-ins, which fill the notches that let a real
/// phalanx turn against its neighbours.
fn joined(gripper: &Gripper, a: usize, b: usize) -> bool {
    const GENERATIONS: usize = 2;
    let model = gripper.model();
    let reaches = |from: usize, to: usize| {
        let mut current = from;
        let mut generations = 0;
        while let Some(joint) = model.joints().iter().find(|joint| joint.child == current) {
            current = joint.parent;
            if current == to {
                return true;
            }
            if !model.links()[current].collisions.is_empty() {
                generations += 1;
                if generations == GENERATIONS {
                    return false;
                }
            }
        }
        false
    };
    reaches(a, b) || reaches(b, a)
}

/// The mover of `shape` (index `index`) while its finger closes, the joints moving linearly
/// from `open` to `closed` values, with its bounds: on the speed of its points, each joint on
/// the chain above the shape's link adding its rate times the farthest the shape's points can
/// be from it (revolute) or its rate (prismatic); and on the rate of change of their
/// velocities, each revolute joint's contribution (its rate times its axis crossed with the
/// point's offset from it) changing at most by its rate times the turning of the axis (the
/// revolute rates above it times the offset) and the relative speed of the point and the axis
/// (twice the speed bound), a prismatic joint's by its rate times the turning of its axis.
fn motion_bounds(gripper: &Gripper, index: usize, shape: &QueryShape, open: &[f64], closed: &[f64]) -> Mover {
    let model = gripper.model();
    let centre = shape.origin.transform_point(&shape.sphere_center);
    // The farthest a point of the shape can be from the frame origin of the current link.
    let mut reach = centre.norm() + shape.sphere_radius;
    let mut speed = 0.0;
    let mut chain = Vec::new();
    let mut link = shape.link;
    while let Some(joint_index) = model.joints().iter().position(|joint| joint.child == link) {
        let joint = &model.joints()[joint_index];
        let rate = closed[joint_index] - open[joint_index];
        let revolute = matches!(joint.kind, JointKind::Revolute | JointKind::Continuous);
        match joint.kind {
            JointKind::Fixed => {}
            JointKind::Prismatic => {
                speed += rate.abs();
                reach += open[joint_index].abs().max(closed[joint_index].abs());
            }
            JointKind::Revolute | JointKind::Continuous => speed += rate.abs() * reach,
        }
        if joint.kind != JointKind::Fixed && rate != 0.0 {
            chain.push(ChainJoint {
                parent: joint.parent,
                origin: joint.origin,
                axis: joint.axis.into_inner(),
                revolute,
                rate,
            });
        }
        reach += joint.origin.position().norm();
        link = joint.parent;
    }
    // `reach` now bounds the offset of the shape's points from every joint of the chain.
    let turning: f64 = chain.iter().filter(|j| j.revolute).map(|j| j.rate.abs()).sum();
    let acceleration = chain
        .iter()
        .map(|joint| {
            if joint.revolute {
                joint.rate.abs() * (turning * reach + 2.0 * speed)
            } else {
                joint.rate.abs() * turning
            }
        })
        .sum();
    Mover {
        shape: index,
        speed,
        acceleration,
        chain,
    }
}

/// A shape of the gripper that stays put while a finger closes, placed in the object frame.
pub(crate) struct Obstacle<'a> {
    /// Its index in the gripper's [`QueryShapes`].
    pub index: usize,
    /// The shape.
    pub shape: &'a QueryShape,
    /// Its pose in the object frame.
    pub pose: Pose,
}

/// The distance from `point` to the box (0 inside).
fn box_distance(bounds: &BoundingBox, point: &Vector3<f64>) -> f64 {
    let outside = (bounds.min - point)
        .sup(&(point - bounds.max))
        .sup(&Vector3::zeros());
    outside.norm()
}

/// A lower bound of the gap between a placed shape and the object, exact below `reach`;
/// `pieces` as [`proximity::object_gap`] takes them (none measured when the shape's bounding
/// sphere is farther than `reach` from the object's box).
fn object_gap(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    reach: f64,
    pieces: &mut [PieceGap],
) -> Result<f64, EvaluateError> {
    let centre = pose.transform_point(&shape.sphere_center);
    let bound = box_distance(object.bounds(), &centre) - shape.sphere_radius;
    if bound >= reach {
        for piece in pieces {
            piece.measured = false;
        }
        return Ok(bound);
    }
    proximity::object_gap(shape, pose, object, reach, pieces)
}

/// A lower bound of the gap between a placed shape and an obstacle, exact below `reach`.
fn obstacle_gap(
    shape: &QueryShape,
    pose: &Pose,
    obstacle: &Obstacle,
    reach: f64,
) -> Result<f64, EvaluateError> {
    let centre = pose.transform_point(&shape.sphere_center);
    let other_centre = obstacle.pose.transform_point(&obstacle.shape.sphere_center);
    let bound = (centre - other_centre).norm() - shape.sphere_radius - obstacle.shape.sphere_radius;
    if bound >= reach {
        return Ok(bound);
    }
    // Two convex shapes, one of many vertices: GJK with the climbing support points. Anything
    // else (a mesh, a convex decomposition, whose pieces parry's composite query prunes by
    // their boxes) through parry's dispatch.
    if let (
        [(piece_pose, piece)],
        [(other_pose, other)],
        [PieceQuery { support, .. }],
        [
            PieceQuery {
                support: other_support,
                ..
            },
        ],
    ) = (
        shape.pieces.as_slice(),
        obstacle.shape.pieces.as_slice(),
        shape.piece_queries.as_slice(),
        obstacle.shape.piece_queries.as_slice(),
    ) && (support.is_some() || other_support.is_some())
    {
        let (warm, other_warm) = (
            support.as_deref().map(HullSupport::warm),
            other_support.as_deref().map(HullSupport::warm),
        );
        if let (Some(a), Some(b)) = (gjk_support(piece, &warm), gjk_support(other, &other_warm)) {
            let pose12 =
                (to_parry_pose(pose) * *piece_pose).inv_mul(&(to_parry_pose(&obstacle.pose) * *other_pose));
            let contact = query::details::contact_support_map_support_map(&pose12, a, b, reach);
            return Ok(contact.map_or(reach, |contact| contact.dist.max(0.0)));
        }
    }
    let contact = query::contact(
        &to_parry_pose(pose),
        shape.shape.as_ref(),
        &to_parry_pose(&obstacle.pose),
        obstacle.shape.shape.as_ref(),
        reach,
    )
    .map_err(geometry_error)?;
    Ok(contact.map_or(reach, |contact| contact.dist.max(0.0)))
}

/// The support map GJK takes for `piece`: its climbing one when it has one (`warm`), else
/// parry's, but none for a ball (parry's dispatch measures a ball exactly).
fn gjk_support<'a>(
    piece: &'a SharedShape,
    warm: &'a Option<WarmHullSupport<'_>>,
) -> Option<&'a dyn SupportMap> {
    match warm {
        Some(warm) => Some(warm),
        None if piece.as_ball().is_none() => piece.as_support_map(),
        None => None,
    }
}

/// What the measurements of a closing finger's shape left known of its gaps: to each convex
/// piece of the object's nearest triangles, and to each obstacle.
struct MoverMemory {
    /// What the object gap query knows of each of the shape's pieces.
    pieces: Vec<PieceGap>,
    /// The lower bound last measured of each piece's gap to the object.
    piece_records: Vec<GapRecord>,
    /// The lower bound last measured of the gap to each obstacle.
    obstacle_records: Vec<GapRecord>,
}

impl MoverMemory {
    /// Nothing known of a shape of `pieces` convex pieces among `obstacles` obstacles.
    fn new(pieces: usize, obstacles: usize) -> MoverMemory {
        MoverMemory {
            pieces: vec![PieceGap::UNKNOWN; pieces],
            piece_records: vec![GapRecord::UNKNOWN; pieces],
            obstacle_records: vec![GapRecord::UNKNOWN; obstacles],
        }
    }
}

/// What is known of a closing finger's shape: the closure up to which it cannot touch
/// anything, and its gap at the current closure if that was measured there.
#[derive(Clone, Copy, Debug)]
struct SafeUntil {
    /// The shape cannot come within its gap of anything before this closure.
    closure: f64,
    /// The gap measured at the current closure, and what it was to.
    measured: Option<(f64, Stop)>,
}

/// The first closure at which a finger moving along any path comes within the tolerance of
/// the object or of an obstacle, or `None` if it closes fully without. `link_poses_at(t)` is
/// the pose (object frame) of every link at closure `t`.
///
/// Each shape's measured gap gives a closure up to which it cannot touch anything (see
/// [`Mover::safe_advance`]); the finger advances to the earliest of these, and only the shape
/// that set it is measured afresh, until the earliest is set by a shape measured at the
/// current closure: shapes far from anything are measured once in many steps.
pub(crate) fn advancing_time_of_impact(
    shapes: &QueryShapes,
    movers: &[Mover],
    link_poses_at: &mut dyn FnMut(f64) -> Vec<Pose>,
    obstacles: &[Obstacle],
    plan: &ClosingPlan,
    object: &GraspObject,
    resolution: ClosingResolution,
) -> Result<Option<Impact>, EvaluateError> {
    // Gaps are measured no farther than the reach, and always beyond the tolerance, so that a
    // gap cut short never reads as a stop.
    let reach = |bound: f64| bound.max(2.0 * resolution.tolerance).min(resolution.reach);
    let mut poses = Vec::with_capacity(movers.len());
    let mut memories: Vec<MoverMemory> = movers
        .iter()
        .map(|mover| MoverMemory::new(shapes.shapes()[mover.shape].pieces.len(), obstacles.len()))
        .collect();
    // Mover `index` measured at closure `t` (links `links`, shapes `poses`) up to `limit`:
    // the pieces and obstacles whose recorded bounds show they cannot be the nearest are
    // skipped.
    let mut measure = |index: usize, t: f64, links: &[Pose], poses: &[Pose], limit: f64| {
        let mover = &movers[index];
        let shape = &shapes.shapes()[mover.shape];
        let pose = &poses[index];
        let memory = &mut memories[index];
        let speed_there = mover.speed_at(shape, links);
        let record = |gap: f64| GapRecord {
            gap,
            closure: t,
            speed_there,
        };
        for (piece, earlier) in memory.pieces.iter_mut().zip(&memory.piece_records) {
            piece.lower_bound = mover.gap_bound(earlier, t);
        }
        let gap = object_gap(shape, pose, object, limit, &mut memory.pieces)?;
        for (piece, earlier) in memory.pieces.iter().zip(memory.piece_records.iter_mut()) {
            if piece.measured {
                *earlier = record(piece.lower_bound);
            }
        }
        let mut nearest = (gap, Stop::Object);
        for (obstacle, earlier) in obstacles.iter().zip(memory.obstacle_records.iter_mut()) {
            if !plan.is_tested(mover.shape, obstacle.index) || mover.gap_bound(earlier, t) >= nearest.0 {
                continue;
            }
            let obstacle_clearance = obstacle_gap(shape, pose, obstacle, reach(nearest.0))?;
            *earlier = record(obstacle_clearance);
            nearest = nearest.min_by_gap((obstacle_clearance, Stop::Gripper));
        }
        let advance = mover.safe_advance(nearest.0, speed_there);
        Ok::<_, EvaluateError>(SafeUntil {
            closure: t + advance,
            measured: Some(nearest),
        })
    };
    let mut t = 0.0;
    let mut links = link_poses_at(t);
    mover_poses(shapes, movers, &links, &mut poses);
    // At the open finger every shape is measured, each as far as the shapes measured before
    // it let the finger advance.
    let mut safe: Vec<SafeUntil> = Vec::with_capacity(movers.len());
    let mut earliest = f64::INFINITY;
    for (index, mover) in movers.iter().enumerate() {
        let bound = measure(index, t, &links, &poses, reach((earliest - t) * mover.speed))?;
        earliest = earliest.min(bound.closure);
        safe.push(bound);
    }
    let mut posed = true;
    for _ in 0..MAX_STEPS {
        // The shape that limits the advance, measured afresh until it was measured here.
        let limiting = loop {
            let Some(index) = (0..movers.len()).min_by(|&a, &b| safe[a].closure.total_cmp(&safe[b].closure))
            else {
                return Ok(None);
            };
            if safe[index].measured.is_some() || !safe[index].closure.is_finite() {
                break index;
            }
            if !posed {
                links = link_poses_at(t);
                mover_poses(shapes, movers, &links, &mut poses);
                posed = true;
            }
            safe[index] = measure(index, t, &links, &poses, resolution.reach)?;
        };
        let bound = safe[limiting];
        if let Some((gap, stop)) = bound.measured
            && gap <= resolution.tolerance
        {
            return Ok(Some(Impact { t, stop }));
        }
        if t >= 1.0 || !bound.closure.is_finite() {
            return Ok(None);
        }
        t = bound.closure.min(1.0);
        for bound in &mut safe {
            bound.measured = None;
        }
        posed = false;
    }
    Ok(Some(Impact {
        t,
        stop: Stop::Object,
    }))
}

/// The smaller gap of two, the object's on a tie.
trait MinByGap {
    fn min_by_gap(self, other: Self) -> Self;
}

impl MinByGap for (f64, Stop) {
    fn min_by_gap(self, other: Self) -> Self {
        if other.0 < self.0 { other } else { self }
    }
}

/// The first closure at which a linearly moving finger touches the object or an obstacle, if
/// any. `start` and `end` are the poses (object frame) of each mover's shape open and closed.
pub(crate) fn linear_time_of_impact(
    shapes: &QueryShapes,
    movers: &[Mover],
    start: &[Pose],
    end: &[Pose],
    obstacles: &[Obstacle],
    plan: &ClosingPlan,
    object: &GraspObject,
) -> Result<Option<Impact>, EvaluateError> {
    let options = ShapeCastOptions {
        max_time_of_impact: 1.0,
        target_distance: 0.0,
        stop_at_penetration: true,
        compute_impact_geometry_on_penetration: false,
    };
    let still = to_parry_vector(&Vector3::zeros());
    let mut first: Option<Impact> = None;
    let mut record = |time: f64, stop: Stop| {
        if first.is_none_or(|impact| time < impact.t) {
            first = Some(Impact { t: time, stop });
        }
    };
    for ((mover, start), end) in movers.iter().zip(start).zip(end) {
        let shape = &shapes.shapes()[mover.shape];
        let travel = end.position() - start.position();
        let velocity = to_parry_vector(&travel);
        let start_pose = to_parry_pose(start);
        // The swept bounding sphere misses the object's box: no impact with the object.
        let centre = start.transform_point(&shape.sphere_center);
        let swept = shape.sphere_radius + travel.norm();
        if box_distance(object.bounds(), &centre) <= swept
            && let Some(time) = proximity::object_impact(shape, start, &travel, object)?
        {
            record(time, Stop::Object);
        }
        for obstacle in obstacles.iter().filter(|o| plan.is_tested(mover.shape, o.index)) {
            let other_centre = obstacle.pose.transform_point(&obstacle.shape.sphere_center);
            if (centre - other_centre).norm() > swept + obstacle.shape.sphere_radius {
                continue;
            }
            let hit = query::cast_shapes(
                &start_pose,
                velocity,
                shape.shape.as_ref(),
                &to_parry_pose(&obstacle.pose),
                still,
                obstacle.shape.shape.as_ref(),
                options,
            )
            .map_err(geometry_error)?;
            if let Some(hit) = hit {
                // The object wins a tie: it was recorded first.
                record(hit.time_of_impact, Stop::Gripper);
            }
        }
    }
    Ok(first)
}

/// Whether `point` (object frame) is inside the object: a bounding-box test first, since the
/// exact test costs ~20 µs on a fine mesh.
pub(crate) fn inside_object(object: &GraspObject, point: &Vector3<f64>) -> bool {
    box_distance(object.bounds(), point) == 0.0 && object.contains_point(point)
}

/// Whether a placed shape's bounding sphere reaches the object's bounding box.
pub(crate) fn near_object(shape: &QueryShape, pose: &Pose, object: &GraspObject) -> bool {
    box_distance(object.bounds(), &pose.transform_point(&shape.sphere_center)) <= shape.sphere_radius
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::from_parry_vector;
    use crate::gripper::UrdfOptions;

    /// The revolute grippers of ../shared/data (a parallel linkage with mimic joints, two
    /// multi-phalanx hands), if the data is there.
    fn revolute_grippers() -> Vec<Gripper> {
        let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/grippers");
        ["robotiq_2f_85", "barrett_bh282", "schunk_sdh"]
            .iter()
            .filter_map(|name| {
                let urdf = data.join(format!("{name}/{name}.urdf"));
                urdf.is_file()
                    .then(|| Gripper::from_urdf_file(&urdf, None, &UrdfOptions::default()).unwrap())
            })
            .collect()
    }

    /// No vertex of a closing shape moves farther over a step than the bounds the closing
    /// advances by allow: the speed bound over the whole closure, and the one at the step's
    /// start with the change of the velocities over the step. A rigid motion moves a convex
    /// piece's points farthest at its vertices.
    #[test]
    fn no_point_of_a_closing_shape_outruns_its_speed_bounds() {
        let grippers = revolute_grippers();
        if grippers.is_empty() {
            eprintln!("skipped: ../shared/data not found");
            return;
        }
        for gripper in grippers {
            let shapes = gripper.query_shapes(false);
            let plan = ClosingPlan::new(&gripper, &shapes).unwrap();
            let fingers = gripper.fingers().len();
            let links_at = |finger: usize, t: f64| {
                let mut closure = vec![0.0; fingers];
                closure[finger] = t;
                gripper.link_poses_in_frame(&gripper.joint_values(&closure))
            };
            for (finger, movers) in plan.movers.iter().enumerate() {
                for mover in movers {
                    let shape = &shapes.shapes()[mover.shape];
                    let vertices: Vec<Vector3<f64>> = shape
                        .pieces
                        .iter()
                        .flat_map(|(piece_pose, piece)| {
                            let corners = match (piece.as_convex_polyhedron(), piece.as_cuboid()) {
                                (Some(polyhedron), _) => polyhedron.points().to_vec(),
                                (None, Some(cuboid)) => cuboid.to_trimesh().0,
                                _ => panic!("a convex stand-in or a box"),
                            };
                            corners
                                .into_iter()
                                .map(|p| from_parry_vector(piece_pose.transform_point(p)))
                                .collect::<Vec<_>>()
                        })
                        .collect();
                    let placed = |links: &[Pose], vertex: &Vector3<f64>| {
                        links[shape.link].compose(&shape.origin).transform_point(vertex)
                    };
                    for start in 0..10 {
                        let t = start as f64 / 10.0;
                        let links = links_at(finger, t);
                        let speed_there = mover.speed_at(shape, &links);
                        for step in [0.002, 0.02, 0.1, 0.3].into_iter().filter(|step| t + step <= 1.0) {
                            let later = links_at(finger, t + step);
                            let allowed = (mover.speed * step)
                                .min(speed_there * step + mover.acceleration * step * step / 2.0);
                            for vertex in &vertices {
                                let moved = (placed(&later, vertex) - placed(&links, vertex)).norm();
                                assert!(
                                    moved <= allowed * (1.0 + 1e-9) + 1e-12,
                                    "{}: shape {} moved {moved} over {step} from {t}, bounds allow {allowed}",
                                    gripper.model().name(),
                                    mover.shape
                                );
                            }
                        }
                    }
                }
            }
        }
    }
}

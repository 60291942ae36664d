//! Closing one finger to its first contact with the object, the palm or another finger.
//!
//! A finger moves its shapes along a path parameterised by `t ∈ [0, 1]` (open to closed);
//! everything else stays put: the object, the palm, and the other fingers at their current
//! closure. A finger whose joints are all prismatic translates its shapes linearly: parry's
//! linear shape cast gives the exact time of impact. Any other finger closes by conservative
//! advancement: at each step the gap between each of its shapes and what it may hit is measured
//! and the finger advances by the gap divided by a bound on the speed of the shape's points,
//! so that no point can travel farther than the gap; it stops when a gap falls within the
//! closing tolerance. The finger never passes through anything, whatever its path.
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

use super::EvaluateError;
use super::proximity::{self, geometry_error};
use crate::geometry::{BoundingBox, to_parry_pose, to_parry_vector};
use crate::gripper::{Gripper, JointKind, QueryShape, QueryShapes};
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
#[derive(Clone, Copy, Debug)]
pub(crate) struct Mover {
    /// Its index in the gripper's [`QueryShapes`].
    pub shape: usize,
    /// A bound on the speed of any of its points, metres per unit of closure.
    pub speed: f64,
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
                    .map(|shape| Mover {
                        shape,
                        speed: point_speed_bound(gripper, &shapes.shapes()[shape], &open, &closed),
                    })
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

/// A bound on the speed (metres per unit of closure) of any point of `shape` while its finger
/// closes, the joints moving linearly from `open` to `closed` values: each joint on the chain
/// above the shape's link adds its rate times the farthest the shape's points can be from it
/// (revolute) or its rate (prismatic).
fn point_speed_bound(gripper: &Gripper, shape: &QueryShape, open: &[f64], closed: &[f64]) -> f64 {
    let model = gripper.model();
    let centre = shape.origin.transform_point(&shape.sphere_center);
    // The farthest a point of the shape can be from the frame origin of the current link.
    let mut reach = centre.norm() + shape.sphere_radius;
    let mut speed = 0.0;
    let mut link = shape.link;
    while let Some(index) = model.joints().iter().position(|joint| joint.child == link) {
        let joint = &model.joints()[index];
        let rate = (closed[index] - open[index]).abs();
        match joint.kind {
            JointKind::Fixed => {}
            JointKind::Prismatic => {
                speed += rate;
                reach += open[index].abs().max(closed[index].abs());
            }
            JointKind::Revolute | JointKind::Continuous => speed += rate * reach,
        }
        reach += joint.origin.position().norm();
        link = joint.parent;
    }
    speed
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

/// A lower bound of the gap between a placed shape and the object, exact below `reach`.
fn object_gap(
    shape: &QueryShape,
    pose: &Pose,
    object: &GraspObject,
    reach: f64,
) -> Result<f64, EvaluateError> {
    let centre = pose.transform_point(&shape.sphere_center);
    let bound = box_distance(object.bounds(), &centre) - shape.sphere_radius;
    if bound >= reach {
        return Ok(bound);
    }
    proximity::object_gap(shape, pose, object, reach)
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

/// The first closure at which a finger moving along any path comes within the tolerance of
/// the object or of an obstacle, or `None` if it closes fully without. `poses_at(t, out)`
/// writes the pose (object frame) of each mover's shape at closure `t`.
pub(crate) fn advancing_time_of_impact(
    shapes: &QueryShapes,
    movers: &[Mover],
    poses_at: &mut dyn FnMut(f64, &mut Vec<Pose>),
    obstacles: &[Obstacle],
    plan: &ClosingPlan,
    object: &GraspObject,
    resolution: ClosingResolution,
) -> Result<Option<Impact>, EvaluateError> {
    let mut poses = Vec::with_capacity(movers.len());
    let mut t = 0.0;
    for _ in 0..MAX_STEPS {
        poses_at(t, &mut poses);
        let mut advance = f64::INFINITY;
        let mut nearest = (f64::INFINITY, Stop::Object);
        for (mover, pose) in movers.iter().zip(&poses) {
            let shape = &shapes.shapes()[mover.shape];
            // Only a gap that would hold this step's advance below what the shapes measured so
            // far allow matters: gaps beyond that are measured no farther (but always beyond
            // the tolerance, so that a gap cut short never reads as a stop).
            let reach = |bound: f64| bound.max(2.0 * resolution.tolerance).min(resolution.reach);
            let mut clearance = object_gap(shape, pose, object, reach(advance * mover.speed))?;
            nearest = nearest.min_by_gap((clearance, Stop::Object));
            for obstacle in obstacles.iter().filter(|o| plan.is_tested(mover.shape, o.index)) {
                let obstacle_clearance = obstacle_gap(shape, pose, obstacle, reach(clearance))?;
                nearest = nearest.min_by_gap((obstacle_clearance, Stop::Gripper));
                clearance = clearance.min(obstacle_clearance);
            }
            advance = advance.min(clearance / mover.speed);
        }
        if nearest.0 <= resolution.tolerance {
            return Ok(Some(Impact { t, stop: nearest.1 }));
        }
        if t >= 1.0 || !advance.is_finite() {
            return Ok(None);
        }
        t = (t + advance).min(1.0);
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

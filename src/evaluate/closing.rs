//! Closing one finger onto the object to its exact time of impact.
//!
//! A finger moves its shapes along a path parameterised by `t ∈ [0, 1]` (open to closed). A
//! finger whose joints are all prismatic translates its shapes linearly: parry's linear shape
//! cast gives the exact time of impact. Any other finger is scanned in steps that move no shape
//! point by more than the closing step, and the first hit is refined by bisection to the
//! closing tolerance (CRATES.md: ~0.1 ms, where parry's nonlinear cast against a triangle mesh
//! takes 10–15 ms and reports `Failed`).

use parry3d_f64::query::{self, ShapeCastOptions};
use parry3d_f64::shape::Shape;

use super::EvaluateError;
use crate::geometry::{to_parry_pose, to_parry_vector};
use crate::object::GraspObject;
use crate::pose::Pose;

/// A shape of a moving finger, with its pose in the object frame along the closing path.
pub(crate) struct MovingShape<'a> {
    /// The parry shape.
    pub shape: &'a dyn Shape,
    /// Its pose in the object frame at closure `t`.
    pub pose_at: &'a dyn Fn(f64) -> Pose,
    /// A radius that bounds the shape around its frame origin, for rotation path lengths.
    pub radius: f64,
}

/// How finely a non-linear finger is scanned and refined.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ClosingResolution {
    /// Largest motion of any shape point between two scan steps, metres.
    pub step: f64,
    /// Largest motion of any shape point between the last free and first touching `t` found
    /// by bisection, metres.
    pub tolerance: f64,
}

/// The largest scan step count, whatever the path length.
const MAX_SCAN_STEPS: usize = 20_000;

fn intersects(shape: &MovingShape, t: f64, object: &GraspObject) -> Result<bool, EvaluateError> {
    let pose = (shape.pose_at)(t);
    let hit = query::intersection_test(
        &to_parry_pose(&pose),
        shape.shape,
        &parry_identity(),
        object.trimesh(),
    )
    .map_err(|unsupported| EvaluateError::Geometry(format!("{unsupported:?}")))?
    .intersecting;
    Ok(hit || inside_object(object, pose.position()))
}

/// Whether `point` (object frame) is inside the object: a bounding-box test first, since the
/// exact test costs ~20 µs on a fine mesh.
pub(crate) fn inside_object(object: &GraspObject, point: &nalgebra::Vector3<f64>) -> bool {
    let bounds = object.bounds();
    let within = (0..3).all(|axis| point[axis] >= bounds.min[axis] && point[axis] <= bounds.max[axis]);
    within && object.contains_point(point)
}

fn parry_identity() -> parry3d_f64::math::Pose {
    parry3d_f64::math::Pose::IDENTITY
}

/// The first `t ∈ [0, 1]` at which a linearly moving finger touches the object, if any.
pub(crate) fn linear_time_of_impact(
    shapes: &[MovingShape],
    object: &GraspObject,
) -> Result<Option<f64>, EvaluateError> {
    let mut first: Option<f64> = None;
    for shape in shapes {
        let start = (shape.pose_at)(0.0);
        let velocity = (shape.pose_at)(1.0).position() - start.position();
        let options = ShapeCastOptions {
            max_time_of_impact: 1.0,
            target_distance: 0.0,
            stop_at_penetration: true,
            compute_impact_geometry_on_penetration: false,
        };
        let hit = query::cast_shapes(
            &to_parry_pose(&start),
            to_parry_vector(&velocity),
            shape.shape,
            &parry_identity(),
            to_parry_vector(&nalgebra::Vector3::zeros()),
            object.trimesh(),
            options,
        )
        .map_err(|unsupported| EvaluateError::Geometry(format!("{unsupported:?}")))?;
        if let Some(hit) = hit {
            first = Some(first.map_or(hit.time_of_impact, |t| t.min(hit.time_of_impact)));
        }
    }
    Ok(first)
}

/// An upper bound of how far any point of any shape travels from `t = 0` to `t = 1`.
fn path_length(shapes: &[MovingShape]) -> f64 {
    const SAMPLES: usize = 16;
    shapes
        .iter()
        .map(|shape| {
            let poses: Vec<Pose> = (0..=SAMPLES)
                .map(|k| (shape.pose_at)(k as f64 / SAMPLES as f64))
                .collect();
            poses
                .windows(2)
                .map(|pair| {
                    (pair[1].position() - pair[0].position()).norm()
                        + pair[0].rotation_angle_to(&pair[1]) * shape.radius
                })
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// The last `t` at which a finger moving along any path is still free of the object, just
/// before it touches (within the tolerance), or `None` if it closes fully without touching.
pub(crate) fn scanned_time_of_impact(
    shapes: &[MovingShape],
    object: &GraspObject,
    resolution: ClosingResolution,
) -> Result<Option<f64>, EvaluateError> {
    let length = path_length(shapes);
    if length == 0.0 {
        return Ok(None);
    }
    let steps = ((length / resolution.step).ceil() as usize).clamp(1, MAX_SCAN_STEPS);
    let touching = |t: f64| -> Result<bool, EvaluateError> {
        for shape in shapes {
            if intersects(shape, t, object)? {
                return Ok(true);
            }
        }
        Ok(false)
    };
    let mut free = 0.0;
    for step in 1..=steps {
        let t = step as f64 / steps as f64;
        if touching(t)? {
            let mut hit = t;
            while (hit - free) * length > resolution.tolerance {
                let middle = 0.5 * (free + hit);
                if touching(middle)? {
                    hit = middle;
                } else {
                    free = middle;
                }
            }
            return Ok(Some(free));
        }
        free = t;
    }
    Ok(None)
}

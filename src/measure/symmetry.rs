//! The symmetries of a gripper: the turns about its approach axis that leave its fingers where
//! they were, so that a grasp and the grasp turned so are the same grasp (docs/design.md, "The
//! measures").

use nalgebra::{Unit, UnitQuaternion, Vector3};

use crate::gripper::Gripper;
use crate::pose::Pose;

/// The largest order of turn symmetry looked for: a hand with more fingers than this
/// around its axis is taken to have the largest order that fits its fingers.
const MAX_SYMMETRY_ORDER: usize = 8;

/// Finger closures at which the fingers' geometry is compared (0 = open, 1 = closed): the
/// symmetry must hold all along the closing, not only in one posture.
const PROBED_CLOSURES: [f64; 3] = [0.0, 0.5, 1.0];

/// How far apart (metres) points of the fingers may be and still match, at least: meshes of
/// mirrored fingers are exported with rounding.
const MIN_MATCH_TOLERANCE: f64 = 1e-3;

/// Of the fingers' greatest distance from the axis, the fraction that points may be apart and
/// still match.
const RELATIVE_MATCH_TOLERANCE: f64 = 0.02;

/// The transforms `S` under which a grasp `g` and `g ∘ S` are the same grasp: the identity
/// first, then the turns about the gripper's approach axis (through the fingers' centre) by
/// multiples of `2π / order`.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspSymmetry {
    transforms: Vec<Pose>,
}

impl GraspSymmetry {
    /// No symmetry: a grasp is only itself.
    pub fn none() -> Self {
        Self {
            transforms: vec![Pose::identity()],
        }
    }

    /// The `order` turns (`order >= 1`; 1 is [`GraspSymmetry::none`]) about the line through
    /// `point` along `axis`, in the gripper frame.
    pub fn about_axis(axis: &Unit<Vector3<f64>>, point: &Vector3<f64>, order: usize) -> Self {
        let transforms = (0..order.max(1))
            .map(|k| {
                let turn =
                    UnitQuaternion::from_axis_angle(axis, std::f64::consts::TAU * k as f64 / order as f64);
                Pose::new(point - turn * point, turn)
            })
            .collect();
        Self { transforms }
    }

    /// The symmetry of `gripper`'s fingers, derived from their geometry: the largest order
    /// `k <= 8` such that the turn by `2π / k` about the approach axis
    /// (through the centre of the fingers' geometry) carries every finger's collision
    /// geometry onto a finger's, at the open, half-closed and closed postures. The geometry
    /// is compared by the corners of each collision shape's bounding box in its own frame,
    /// within 1 mm or 2 % of the fingers' reach from the axis, whichever is more. A gripper
    /// whose fingers have no geometry has none.
    pub fn of_gripper(gripper: &Gripper) -> Self {
        let axis = *gripper.approach_axis();
        let fingers = finger_points(gripper);
        let all: Vec<Vector3<f64>> = fingers.iter().flatten().copied().collect();
        if all.is_empty() {
            return Self::none();
        }
        let mean = all.iter().sum::<Vector3<f64>>() / all.len() as f64;
        let centre = mean - axis.into_inner() * mean.dot(&axis);
        let radial = |p: &Vector3<f64>| {
            let offset = p - centre;
            (offset - axis.into_inner() * offset.dot(&axis)).norm()
        };
        let reach = all.iter().map(radial).fold(0.0, f64::max);
        let tolerance = MIN_MATCH_TOLERANCE.max(RELATIVE_MATCH_TOLERANCE * reach);
        let order = (2..=MAX_SYMMETRY_ORDER)
            .rev()
            .find(|&order| {
                let turn = Self::about_axis(&axis, &centre, order).transforms[1];
                carries_fingers_onto_fingers(&fingers, &turn, tolerance)
            })
            .unwrap_or(1);
        Self::about_axis(&axis, &centre, order)
    }

    /// The transforms, the identity first.
    pub fn transforms(&self) -> &[Pose] {
        &self.transforms
    }

    /// How many transforms there are (1: no symmetry).
    pub fn order(&self) -> usize {
        self.transforms.len()
    }
}

/// Per finger (the probed postures together, one finger's links at each), the corners of the
/// bounding boxes of its collision shapes in the gripper frame.
fn finger_points(gripper: &Gripper) -> Vec<Vec<Vector3<f64>>> {
    let count = gripper.fingers().len();
    let mut points = vec![Vec::new(); count];
    for closure in PROBED_CLOSURES {
        let poses = gripper.link_poses_in_frame(&gripper.joint_values(&vec![closure; count]));
        for (finger, out) in gripper.fingers().iter().zip(&mut points) {
            for &link in &finger.links {
                for collision in &gripper.model().links()[link].collisions {
                    let placed = poses[link].compose(&collision.origin);
                    let bounds = collision.shape.compute_local_aabb();
                    out.extend((0..8).map(|corner: usize| {
                        let pick = |k: usize| {
                            if corner >> k & 1 == 0 {
                                bounds.mins[k]
                            } else {
                                bounds.maxs[k]
                            }
                        };
                        placed.transform_point(&Vector3::new(pick(0), pick(1), pick(2)))
                    }));
                }
            }
        }
    }
    points
}

/// Whether `turn` carries the points of every finger onto those of some finger, posture by
/// posture, each within `tolerance` of a point of the other and back.
fn carries_fingers_onto_fingers(fingers: &[Vec<Vector3<f64>>], turn: &Pose, tolerance: f64) -> bool {
    let within = |from: &[Vector3<f64>], to: &[Vector3<f64>]| {
        from.iter()
            .all(|p| to.iter().any(|q| (p - q).norm() <= tolerance))
    };
    fingers.iter().all(|finger| {
        let turned: Vec<Vector3<f64>> = finger.iter().map(|p| turn.transform_point(p)).collect();
        fingers
            .iter()
            .any(|other| other.len() == turned.len() && within(&turned, other) && within(other, &turned))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turns_about_an_axis_off_the_origin_keep_points_on_it() {
        let axis = Vector3::z_axis();
        let point = Vector3::new(0.01, -0.02, 0.0);
        let symmetry = GraspSymmetry::about_axis(&axis, &point, 4);
        assert_eq!(symmetry.order(), 4);
        assert_eq!(symmetry.transforms()[0], Pose::identity());
        for transform in symmetry.transforms() {
            let on_axis = point + Vector3::new(0.0, 0.0, 0.3);
            assert!((transform.transform_point(&on_axis) - on_axis).norm() < 1e-15);
        }
        let quarter = symmetry.transforms()[1];
        let moved = quarter.transform_point(&(point + Vector3::x()));
        assert!((moved - (point + Vector3::y())).norm() < 1e-12, "{moved}");
        assert_eq!(GraspSymmetry::none().order(), 1);
    }
}

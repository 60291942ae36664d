//! Rigid poses R³ × SO(3) with the chart `x ⊕ δ = (p + δ_p, q ⊗ Exp(δ_r))` of docs/design.md,
//! "Units, frames and poses".

use nalgebra::Vector3;

use super::{StateSpace, Tangent};
use crate::pose::{ChartVector, Pose};

/// Poses with the 6D chart of [`Pose::retract`]: tangents are `(δ_p, δ_r)`, metres then radians.
///
/// The reference measure is Lebesgue on positions times Haar on rotations, so a target density
/// on this space is a function of the rotation, not of the quaternion sign.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PoseSpace;

/// The dimension of the pose chart.
const POSE_DIMENSION: usize = 6;

impl StateSpace for PoseSpace {
    type Point = Pose;

    fn dimension(&self) -> usize {
        POSE_DIMENSION
    }

    fn contains(&self, x: &Pose) -> bool {
        x.position()
            .iter()
            .chain(x.orientation().coords.iter())
            .all(|v| v.is_finite())
    }

    fn retract(&self, x: &Pose, delta: &Tangent) -> Pose {
        x.retract(&chart_vector(delta))
    }

    fn local_coordinates(&self, x: &Pose, y: &Pose) -> Option<Tangent> {
        x.local_coordinates(y)
            .map(|xi| Tangent::from_column_slice(xi.as_slice()))
    }

    fn in_chart_domain(&self, delta: &Tangent) -> bool {
        rotation_part(delta).norm() < std::f64::consts::PI
    }

    fn chart_density(&self, xi: &Tangent) -> f64 {
        haar_density(rotation_part(xi).norm())
    }
}

/// The Haar density of SO(3) in exponential coordinates, `J(θ) = 2(1 − cos θ)/θ²`, for a
/// rotation vector of norm `θ`; `J(0) = 1`.
pub fn haar_density(angle: f64) -> f64 {
    // 2(1 − cos θ)/θ² = (sin(θ/2)/(θ/2))², which keeps its digits near 0.
    let half = 0.5 * angle;
    let sinc = if half.abs() < 1e-4 {
        1.0 - half * half / 6.0
    } else {
        half.sin() / half
    };
    sinc * sinc
}

fn chart_vector(delta: &Tangent) -> ChartVector {
    assert_eq!(delta.len(), POSE_DIMENSION, "a pose tangent has 6 components");
    ChartVector::from_column_slice(delta.as_slice())
}

fn rotation_part(delta: &Tangent) -> Vector3<f64> {
    Vector3::new(delta[3], delta[4], delta[5])
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use std::f64::consts::PI;

    #[test]
    fn haar_density_matches_the_closed_form() {
        // Near 0 the closed form cancels digits away; there its series 1 − θ²/12 is the reference.
        assert!((haar_density(1e-5) - (1.0 - 1e-10 / 12.0)).abs() < 1e-16);
        for angle in [0.1, 1.0, 2.5, PI - 1e-3] {
            let closed_form = 2.0 * (1.0 - f64::cos(angle)) / (angle * angle);
            assert!((haar_density(angle) - closed_form).abs() < 1e-9, "θ = {angle}");
        }
        assert_eq!(haar_density(0.0), 1.0);
        // At a half turn the density is 4/π².
        assert!((haar_density(PI) - 4.0 / (PI * PI)).abs() < 1e-15);
    }

    #[test]
    fn the_chart_round_trips_and_ends_at_a_half_turn() {
        let space = PoseSpace;
        let x = Pose::new(
            Vector3::new(0.1, -0.2, 0.3),
            UnitQuaternion::from_euler_angles(0.3, -1.0, 2.0),
        );
        let delta = Tangent::from_vec(vec![0.01, 0.02, -0.03, 0.5, -1.0, 0.7]);
        let y = space.retract(&x, &delta);
        let back = space.local_coordinates(&x, &y).unwrap();
        assert!((back - &delta).norm() < 1e-12);
        assert!(space.in_chart_domain(&delta));
        let half_turn = Tangent::from_vec(vec![0.0, 0.0, 0.0, PI, 0.0, 0.0]);
        assert!(!space.in_chart_domain(&half_turn));
    }
}

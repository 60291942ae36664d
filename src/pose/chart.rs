//! The 6D chart every sampler moves in: `x ⊕ δ = (p + δ_p, q ⊗ Exp(δ_r))`.
//!
//! This is the product group R³ × SO(3) with a body-frame rotation increment, not SE(3) screw
//! motion: the position moves in the parent frame, independently of the orientation.

use nalgebra::{Quaternion, UnitQuaternion, Vector3, Vector6};

use super::Pose;

/// Chart coordinates `δ = (δ_p, δ_r)`: a position offset in metres (parent frame) followed by a
/// rotation vector in radians (body frame).
pub type ChartVector = Vector6<f64>;

/// `Exp(w) = (cos(|w|/2), sin(|w|/2) w/|w|)`: the rotation by `|w|` radians about `w`.
pub fn exp_rotation(w: &Vector3<f64>) -> UnitQuaternion<f64> {
    let angle = w.norm();
    let half = 0.5 * angle;
    // sin(|w|/2)/|w|, with its Taylor series where the quotient would lose digits.
    let sinc_half = if angle < 1e-4 {
        0.5 - angle * angle / 48.0
    } else {
        half.sin() / angle
    };
    UnitQuaternion::new_unchecked(Quaternion::from_parts(half.cos(), w * sinc_half))
}

/// `Log(q)`, the inverse of [`exp_rotation`]: the rotation vector of `q` (sign of `q` ignored),
/// with norm in `[0, π)`. `None` for a half turn, where the axis is not unique.
pub fn log_rotation(q: &UnitQuaternion<f64>) -> Option<Vector3<f64>> {
    let c = q.quaternion();
    let (w, v) = if c.w < 0.0 {
        (-c.w, -c.imag())
    } else {
        (c.w, c.imag())
    };
    if w <= 0.0 {
        return None;
    }
    let sin_half = v.norm();
    // angle / sin(angle/2), with its limit 2/w near the identity.
    let scale = if sin_half < 1e-8 {
        2.0 / w
    } else {
        2.0 * sin_half.atan2(w) / sin_half
    };
    Some(v * scale)
}

impl Pose {
    /// `self ⊕ δ = (p + δ_p, q ⊗ Exp(δ_r))`.
    pub fn retract(&self, delta: &ChartVector) -> Pose {
        let delta_position = delta.fixed_rows::<3>(0).into_owned();
        let delta_rotation = delta.fixed_rows::<3>(3).into_owned();
        Pose::new(
            self.position() + delta_position,
            self.orientation() * exp_rotation(&delta_rotation),
        )
    }

    /// The chart coordinates of `other` at `self`, `(p_o − p, Log(conj(q) ⊗ q_o))`, so that
    /// `self.retract(&self.local_coordinates(&other)?)` is `other`.
    ///
    /// `None` when the relative rotation is a half turn, where `Log` is not defined.
    pub fn local_coordinates(&self, other: &Pose) -> Option<ChartVector> {
        let relative = self.orientation().inverse() * other.orientation();
        let rotation = log_rotation(&relative)?;
        let position = other.position() - self.position();
        Some(ChartVector::new(
            position.x, position.y, position.z, rotation.x, rotation.y, rotation.z,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn exp_of_a_hand_computed_rotation_vector() {
        let q = exp_rotation(&Vector3::new(0.0, 0.0, PI / 2.0));
        let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), PI / 2.0);
        assert!(q.angle_to(&expected) < 1e-15);
        assert_eq!(exp_rotation(&Vector3::zeros()), UnitQuaternion::identity());
    }

    #[test]
    fn log_is_defined_below_a_half_turn_only() {
        let w = Vector3::new(0.3, -2.0, 1.1).normalize() * (PI - 1e-6);
        assert!((log_rotation(&exp_rotation(&w)).unwrap() - w).norm() < 1e-8);
        let half_turn = UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0));
        assert_eq!(log_rotation(&half_turn), None);
        let tiny = Vector3::new(1e-12, -3e-12, 2e-12);
        assert!((log_rotation(&exp_rotation(&tiny)).unwrap() - tiny).norm() < 1e-24);
    }

    #[test]
    fn position_moves_in_the_parent_frame_and_rotation_in_the_body_frame() {
        let x = Pose::new(
            Vector3::new(1.0, 0.0, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), PI / 2.0),
        );
        let moved = x.retract(&ChartVector::new(0.0, 0.0, 0.5, 0.1, 0.0, 0.0));
        assert!((moved.position() - Vector3::new(1.0, 0.0, 0.5)).norm() < 1e-15);
        let body_x = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.1);
        assert!(moved.orientation().angle_to(&(x.orientation() * body_x)) < 1e-15);
    }
}

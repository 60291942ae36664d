//! The seed's transformation-magnitude distance between two poses, with translation weight `c`.
//!
//! With the seed's linearisation of the arc length, the squared distance is
//! `D(x, z) = 2 − 2|⟨q, q_z⟩| + c |p − p_z|² / u²`: the rotation term is invariant under
//! `q → −q` and near `x` equals `θ²/4` for a relative rotation angle `θ`; `u` is the length unit
//! that makes `c` meaningful for positions in metres (docs/design.md, "The dual-quaternion
//! kernel").

use super::Pose;

/// How translation counts against rotation in [`Pose::transformation_distance_squared`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TranslationWeight {
    /// `c >= 0`; `0` ignores translation.
    pub weight: f64,
    /// `u > 0`, in metres: a translation of `u` with `c = 1` counts as much as `D = 1`.
    pub length_unit: f64,
}

impl Default for TranslationWeight {
    /// The paper's middle weight `c = 0.05` with the length unit of docs/design.md ("The
    /// dual-quaternion kernel"), one centimetre.
    fn default() -> Self {
        Self {
            weight: 0.05,
            length_unit: 0.01,
        }
    }
}

impl Pose {
    /// `D(self, other) = 2 − 2|⟨q, q_o⟩| + c |p − p_o|² / u²` (see the module documentation).
    pub fn transformation_distance_squared(&self, other: &Pose, weight: &TranslationWeight) -> f64 {
        let alignment = self.orientation().coords.dot(&other.orientation().coords).abs();
        let rotation_term = (2.0 - 2.0 * alignment).max(0.0);
        let offset = (self.position() - other.position()) / weight.length_unit;
        rotation_term + weight.weight * offset.norm_squared()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    #[test]
    fn hand_computed_distance() {
        let weight = TranslationWeight {
            weight: 0.1,
            length_unit: 0.01,
        };
        let a = Pose::identity();
        // A rotation of 0.2 rad: 2 − 2 cos(0.1); a 2 cm shift: 0.1 · 2² = 0.4.
        let b = Pose::new(
            Vector3::new(0.0, 0.02, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.2),
        );
        let expected = 2.0 - 2.0 * 0.1f64.cos() + 0.4;
        assert!((a.transformation_distance_squared(&b, &weight) - expected).abs() < 1e-14);
        assert!((b.transformation_distance_squared(&a, &weight) - expected).abs() < 1e-14);
        let no_translation = TranslationWeight {
            weight: 0.0,
            ..weight
        };
        assert!(
            (a.transformation_distance_squared(&b, &no_translation) - (2.0 - 2.0 * 0.1f64.cos())).abs()
                < 1e-15
        );
    }
}

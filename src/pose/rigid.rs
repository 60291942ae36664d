//! The rigid pose type and its conversions: raw arrays, 4×4 homogeneous matrices and unit dual
//! quaternions.

use nalgebra::{DualQuaternion, Matrix3, Matrix4, Quaternion, Rotation3, UnitQuaternion, Vector3};

use super::PoseError;

/// How far a quaternion norm, an orthonormality residual or a dual-quaternion constraint may be
/// off before an input is rejected as not rigid.
pub const UNIT_TOLERANCE: f64 = 1e-6;

/// A rigid transform: a rotation followed by a translation, `x ↦ R(q) x + position`.
///
/// The orientation is kept in canonical sign (`w >= 0`; for `w = 0` the first non-zero of
/// `x, y, z` is positive), so equal rotations store equal numbers. Every operation treats `q` and
/// `-q` as the same rotation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    position: Vector3<f64>,
    orientation: UnitQuaternion<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::identity()
    }
}

impl Pose {
    /// The identity transform.
    pub fn identity() -> Self {
        Self::new(Vector3::zeros(), UnitQuaternion::identity())
    }

    /// A pose from a translation and a rotation; the rotation is stored in canonical sign.
    ///
    /// An orientation whose norm has drifted from 1 by more than rounding ([`ROUNDING_NORM`]),
    /// as long products of rotations do, is renormalised; one that has not is kept bit for bit.
    pub fn new(position: Vector3<f64>, orientation: UnitQuaternion<f64>) -> Self {
        Self {
            position,
            orientation: canonical_sign(without_drift(orientation)),
        }
    }

    /// A pure translation.
    pub fn from_translation(position: Vector3<f64>) -> Self {
        Self::new(position, UnitQuaternion::identity())
    }

    /// A pose from raw numbers: a position and a quaternion `w, x, y, z`.
    ///
    /// Fails when a number is not finite or when the quaternion's norm is off 1 by more than
    /// [`UNIT_TOLERANCE`]; within it the quaternion is renormalised, unless its norm is already 1
    /// to rounding ([`ROUNDING_NORM`]), when it is kept bit for bit: a pose written out and read
    /// back is the same pose.
    pub fn try_from_arrays(position: [f64; 3], orientation_wxyz: [f64; 4]) -> Result<Self, PoseError> {
        if !position.iter().all(|v| v.is_finite()) {
            return Err(PoseError::NonFinite { what: "position" });
        }
        let [w, x, y, z] = orientation_wxyz;
        let orientation = unit_quaternion(Quaternion::new(w, x, y, z), "orientation")?;
        Ok(Self::new(Vector3::from(position), orientation))
    }

    /// The translation part.
    pub fn position(&self) -> &Vector3<f64> {
        &self.position
    }

    /// The rotation part, in canonical sign.
    pub fn orientation(&self) -> &UnitQuaternion<f64> {
        &self.orientation
    }

    /// The position as an array.
    pub fn position_array(&self) -> [f64; 3] {
        self.position.into()
    }

    /// The orientation as `[w, x, y, z]`, canonical sign.
    pub fn orientation_wxyz(&self) -> [f64; 4] {
        let q = self.orientation.quaternion();
        [q.w, q.i, q.j, q.k]
    }

    /// `self ∘ other`: first `other`, then `self` (`T_a_c = T_a_b.compose(&T_b_c)`).
    pub fn compose(&self, other: &Pose) -> Pose {
        Pose::new(
            self.position + self.orientation * other.position,
            self.orientation * other.orientation,
        )
    }

    /// The inverse transform: `self.compose(&self.inverse())` is the identity.
    pub fn inverse(&self) -> Pose {
        let inverse_rotation = self.orientation.inverse();
        Pose::new(-(inverse_rotation * self.position), inverse_rotation)
    }

    /// Maps a point from this pose's child frame into its parent frame.
    pub fn transform_point(&self, point: &Vector3<f64>) -> Vector3<f64> {
        self.orientation * point + self.position
    }

    /// The 4×4 homogeneous matrix `[R t; 0 1]`.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut matrix = self.orientation.to_homogeneous();
        matrix.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.position);
        matrix
    }

    /// A pose from a 4×4 homogeneous matrix.
    ///
    /// Fails unless every entry is finite, the last row is `0 0 0 1`, and the upper-left block is
    /// a rotation (orthonormal and `det = +1`), each within [`UNIT_TOLERANCE`].
    pub fn try_from_homogeneous(matrix: &Matrix4<f64>) -> Result<Pose, PoseError> {
        if !matrix.iter().all(|v| v.is_finite()) {
            return Err(PoseError::NonFinite { what: "matrix" });
        }
        let last_row = [
            matrix[(3, 0)],
            matrix[(3, 1)],
            matrix[(3, 2)],
            matrix[(3, 3)] - 1.0,
        ];
        if last_row.iter().any(|v| v.abs() > UNIT_TOLERANCE) {
            return Err(PoseError::NotRigid {
                reason: format!(
                    "the last row is {:?}, not [0, 0, 0, 1]",
                    [matrix[(3, 0)], matrix[(3, 1)], matrix[(3, 2)], matrix[(3, 3)]]
                ),
            });
        }
        let rotation: Matrix3<f64> = matrix.fixed_view::<3, 3>(0, 0).into_owned();
        let residual = (rotation.transpose() * rotation - Matrix3::identity()).amax();
        if residual > UNIT_TOLERANCE {
            return Err(PoseError::NotRigid {
                reason: format!("the 3x3 block is not orthonormal (|RᵀR − I| = {residual:e})"),
            });
        }
        let determinant = rotation.determinant();
        if determinant < 0.0 {
            return Err(PoseError::NotRigid {
                reason: format!("the 3x3 block is a reflection (det = {determinant})"),
            });
        }
        let orientation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(rotation));
        let position = matrix.fixed_view::<3, 1>(0, 3).into_owned();
        Ok(Pose::new(
            position,
            UnitQuaternion::new_normalize(*orientation.quaternion()),
        ))
    }

    /// The unit dual quaternion `q̂ = q + ε ½ t q` (real part in canonical sign).
    pub fn to_dual_quaternion(&self) -> DualQuaternion<f64> {
        let real = *self.orientation.quaternion();
        let translation = Quaternion::from_imag(self.position);
        DualQuaternion::from_real_and_dual(real, translation * real * 0.5)
    }

    /// A pose from a unit dual quaternion `q̂ = q + ε ½ t q`; `q̂` and `−q̂` give the same pose.
    ///
    /// Fails unless every component is finite, `|q|` is within [`UNIT_TOLERANCE`] of 1 and the
    /// real and dual parts are orthogonal (`⟨q, d⟩ = 0`, relative to `max(1, |d|)`).
    pub fn try_from_dual_quaternion(dual_quaternion: &DualQuaternion<f64>) -> Result<Pose, PoseError> {
        let (real, dual) = (dual_quaternion.real, dual_quaternion.dual);
        if !real
            .coords
            .iter()
            .chain(dual.coords.iter())
            .all(|v| v.is_finite())
        {
            return Err(PoseError::NonFinite {
                what: "dual quaternion",
            });
        }
        let orientation = unit_quaternion(real, "dual quaternion real part")?;
        let constraint = real.coords.dot(&dual.coords);
        if constraint.abs() > UNIT_TOLERANCE * dual.norm().max(1.0) {
            return Err(PoseError::NotRigid {
                reason: format!(
                    "the real and dual parts of the dual quaternion are not orthogonal (⟨q, d⟩ = {constraint:e})"
                ),
            });
        }
        let translation = dual * orientation.quaternion().conjugate() * 2.0;
        Ok(Pose::new(translation.imag(), orientation))
    }

    /// The angle of the rotation that takes this orientation to `other`'s, in `[0, π]`.
    pub fn rotation_angle_to(&self, other: &Pose) -> f64 {
        self.orientation.angle_to(&other.orientation)
    }
}

impl std::ops::Mul for Pose {
    type Output = Pose;

    /// Composition, `a * b = a.compose(&b)`.
    fn mul(self, rhs: Pose) -> Pose {
        self.compose(&rhs)
    }
}

/// How far from 1 the norm of a quaternion read from outside may be for it to be kept as given:
/// a few units of rounding, as far as the quaternions this library computes are off.
/// Renormalising such a quaternion would move it by as much again, and a learned grasp read
/// back from a file would then be evaluated at a pose one rounding away from the learner's.
const ROUNDING_NORM: f64 = 8.0 * f64::EPSILON;

/// Checks a quaternion read from outside and renormalises it unless its norm is 1 to rounding
/// ([`ROUNDING_NORM`]); `what` names it in the error.
fn unit_quaternion(q: Quaternion<f64>, what: &'static str) -> Result<UnitQuaternion<f64>, PoseError> {
    if !q.coords.iter().all(|v| v.is_finite()) {
        return Err(PoseError::NonFinite { what });
    }
    let norm = q.norm();
    if (norm - 1.0).abs() > UNIT_TOLERANCE {
        return Err(PoseError::NotUnitQuaternion { what, norm });
    }
    Ok(without_drift(UnitQuaternion::new_unchecked(q)))
}

/// `q` renormalised if its norm is off 1 by more than [`ROUNDING_NORM`], else `q` as it is.
fn without_drift(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    // |q|² − 1 ≈ 2 (|q| − 1), without the square root.
    if (q.norm_squared() - 1.0).abs() <= 2.0 * ROUNDING_NORM {
        q
    } else {
        UnitQuaternion::new_normalize(q.into_inner())
    }
}

/// The representative of `{q, −q}` with `w > 0`, or for `w = 0` the first non-zero of `x, y, z`
/// positive.
fn canonical_sign(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let c = q.quaternion();
    let leading = [c.w, c.i, c.j, c.k]
        .into_iter()
        .find(|v| *v != 0.0)
        .unwrap_or(1.0);
    if leading < 0.0 {
        UnitQuaternion::new_unchecked(-c)
    } else {
        q
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn quarter_turn_about_z() -> UnitQuaternion<f64> {
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), FRAC_PI_2)
    }

    #[test]
    fn stores_the_canonical_sign() {
        let q = quarter_turn_about_z();
        let flipped = Pose::new(Vector3::zeros(), UnitQuaternion::new_unchecked(-*q.quaternion()));
        assert!(flipped.orientation_wxyz()[0] > 0.0);
        assert_eq!(flipped, Pose::new(Vector3::zeros(), q));
        let half_turn = Pose::try_from_arrays([0.0; 3], [0.0, 0.0, -1.0, 0.0]).unwrap();
        assert_eq!(half_turn.orientation_wxyz(), [0.0, 0.0, 1.0, 0.0]);
    }

    #[test]
    fn composes_a_hand_computed_example() {
        // A quarter turn about z and a shift of 1 along x, applied to a point at (1, 0, 0):
        // rotation gives (0, 1, 0), translation (1, 1, 0).
        let pose = Pose::new(Vector3::new(1.0, 0.0, 0.0), quarter_turn_about_z());
        let point = pose.transform_point(&Vector3::new(1.0, 0.0, 0.0));
        assert!((point - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
        let twice = pose.compose(&pose);
        // Two quarter turns: a half turn; translation (1,0,0) + R(1,0,0) = (1,1,0).
        assert!((twice.position() - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
        assert!((twice.rotation_angle_to(&Pose::identity()) - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn rejects_a_non_unit_quaternion_and_non_finite_numbers() {
        assert_eq!(
            Pose::try_from_arrays([0.0; 3], [1.0, 0.0, 0.0, 0.01]),
            Err(PoseError::NotUnitQuaternion {
                what: "orientation",
                norm: (1.0f64 + 1e-4).sqrt()
            })
        );
        assert_eq!(
            Pose::try_from_arrays([f64::NAN, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0]),
            Err(PoseError::NonFinite { what: "position" })
        );
        assert!(Pose::try_from_arrays([0.0; 3], [1.0 + 5e-7, 0.0, 0.0, 0.0]).is_ok());
    }

    #[test]
    fn reads_back_the_poses_it_writes_bit_for_bit() {
        // Compositions leave the quaternion's norm a few roundings off 1; written out and read
        // back, the pose is the same pose, not one renormalised a rounding away.
        let step = Pose::new(
            Vector3::new(0.01, -0.02, 0.03),
            UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -0.7, 1.1)),
        );
        let mut pose = Pose::identity();
        for _ in 0..200 {
            pose = pose.compose(&step);
            let read = Pose::try_from_arrays((*pose.position()).into(), pose.orientation_wxyz()).unwrap();
            assert_eq!(read, pose);
        }
        // A norm off 1 by more than rounding is renormalised.
        let read = Pose::try_from_arrays([0.0; 3], [1.0 + 1e-9, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(read.orientation_wxyz(), [1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn rejects_matrices_that_are_not_rigid() {
        let mut scaled = Matrix4::identity();
        scaled[(0, 0)] = 2.0;
        assert!(matches!(
            Pose::try_from_homogeneous(&scaled),
            Err(PoseError::NotRigid { .. })
        ));
        let mut reflection = Matrix4::identity();
        reflection[(2, 2)] = -1.0;
        assert!(matches!(
            Pose::try_from_homogeneous(&reflection),
            Err(PoseError::NotRigid { .. })
        ));
        let mut projective = Matrix4::identity();
        projective[(3, 0)] = 0.5;
        assert!(matches!(
            Pose::try_from_homogeneous(&projective),
            Err(PoseError::NotRigid { .. })
        ));
        let mut nan = Matrix4::identity();
        nan[(1, 3)] = f64::NAN;
        assert_eq!(
            Pose::try_from_homogeneous(&nan),
            Err(PoseError::NonFinite { what: "matrix" })
        );
    }

    #[test]
    fn rejects_a_dual_quaternion_with_coupled_parts() {
        let mut dq = Pose::new(Vector3::new(0.1, 0.2, 0.3), quarter_turn_about_z()).to_dual_quaternion();
        dq.dual.coords += dq.real.coords * 0.01;
        assert!(matches!(
            Pose::try_from_dual_quaternion(&dq),
            Err(PoseError::NotRigid { .. })
        ));
    }
}

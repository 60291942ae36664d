//! Conversions between the crate's nalgebra types and parry's glam types (`DVec3`, `DPose3`).
//!
//! parry 0.31 does its maths in glam; these are written out by hand so that no feature of
//! nalgebra or glamx has to be switched on for them.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use parry3d_f64::math::{Pose as ParryPose, Rotation as ParryRotation, Vector as ParryVector};

use crate::pose::Pose;

/// A nalgebra vector as a parry vector (glam `DVec3`).
pub fn to_parry_vector(v: &Vector3<f64>) -> ParryVector {
    ParryVector::new(v.x, v.y, v.z)
}

/// A parry vector (glam `DVec3`) as a nalgebra vector.
pub fn from_parry_vector(v: ParryVector) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// A [`Pose`] as a parry pose (glam `DPose3`): the same rotation and translation.
pub fn to_parry_pose(pose: &Pose) -> ParryPose {
    let [w, x, y, z] = pose.orientation_wxyz();
    ParryPose::from_parts(
        to_parry_vector(pose.position()),
        ParryRotation::from_xyzw(x, y, z, w),
    )
}

/// A parry pose as a [`Pose`]; the quaternion is renormalised (parry's may drift off unit
/// length after many compositions) and put in canonical sign.
pub fn from_parry_pose(pose: &ParryPose) -> Pose {
    let q = pose.rotation;
    Pose::new(
        from_parry_vector(pose.translation),
        UnitQuaternion::new_normalize(Quaternion::new(q.w, q.x, q.y, q.z)),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poses_map_points_alike_and_round_trip() {
        let pose = Pose::try_from_arrays([0.1, -0.2, 0.3], [0.5, 0.5, -0.5, 0.5]).unwrap();
        let point = Vector3::new(0.7, 0.0, -1.1);
        let by_parry = to_parry_pose(&pose).transform_point(to_parry_vector(&point));
        assert!((from_parry_vector(by_parry) - pose.transform_point(&point)).norm() < 1e-15);
        let back = from_parry_pose(&to_parry_pose(&pose));
        assert!((back.position() - pose.position()).norm() < 1e-15);
        assert!(back.rotation_angle_to(&pose) < 1e-12);
    }

    #[test]
    fn composition_agrees() {
        let a = Pose::try_from_arrays([1.0, 2.0, 3.0], [0.0, 1.0, 0.0, 0.0]).unwrap();
        let b = Pose::try_from_arrays([-0.5, 0.25, 0.0], [0.6, 0.0, 0.8, 0.0]).unwrap();
        let composed = from_parry_pose(&(to_parry_pose(&a) * to_parry_pose(&b)));
        let expected = a.compose(&b);
        assert!((composed.position() - expected.position()).norm() < 1e-14);
        assert!(composed.rotation_angle_to(&expected) < 1e-12);
    }
}

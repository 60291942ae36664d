//! `gmc_pose` and the pose functions of the C API.

use nalgebra::{DualQuaternion, Matrix4, Quaternion, Vector3};

use super::error::FfiError;
use super::gmc_status;
use super::pointer::{Output, read_array, read_value};
use crate::pose::Pose;

/// A rigid pose: `x ↦ R(orientation) x + position`.
///
/// `orientation` is a unit quaternion stored `w, x, y, z`. Inputs must have a norm within 1e-6
/// of 1 (they are renormalised); outputs are unit and in canonical sign (`w >= 0`). `q` and
/// `-q` are the same rotation everywhere. Units: metres.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct gmc_pose {
    /// Translation, metres.
    pub position: [f64; 3],
    /// Unit quaternion `w, x, y, z`.
    pub orientation: [f64; 4],
}

impl From<Pose> for gmc_pose {
    fn from(pose: Pose) -> Self {
        gmc_pose {
            position: pose.position_array(),
            orientation: pose.orientation_wxyz(),
        }
    }
}

/// Reads and validates a caller's `gmc_pose`.
///
/// # Safety
/// `pointer` is NULL or valid for reading one `gmc_pose`.
pub(crate) unsafe fn read_pose(pointer: *const gmc_pose, argument: &str) -> Result<Pose, FfiError> {
    // SAFETY: forwarded contract.
    let raw = unsafe { read_value(pointer, argument) }?;
    Pose::try_from_arrays(raw.position, raw.orientation)
        .map_err(|error| FfiError::invalid_argument(argument, error))
}

/// `out = outer ∘ inner`: apply `inner`, then `outer`.
///
/// With `outer` the object in the world and `inner` a grasp in the object frame, `out` is the
/// grasp in the world (`T_world_gripper = T_world_object ∘ T_object_gripper`). `out` may point
/// to either input.
///
/// Returns `GMC_STATUS_NULL_POINTER` for a NULL argument and `GMC_STATUS_INVALID_ARGUMENT` for
/// a NaN or infinite value or a non-unit quaternion; `*out` is written only on success.
///
/// # Safety
/// Each pointer is NULL or valid for one `gmc_pose`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_compose(
    outer: *const gmc_pose,
    inner: *const gmc_pose,
    out: *mut gmc_pose,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the function's contract.
        let (outer, inner) = unsafe { (read_pose(outer, "outer")?, read_pose(inner, "inner")?) };
        // SAFETY: per the function's contract.
        unsafe { out.write(outer.compose(&inner).into()) };
        Ok(())
    })
}

/// `out = pose⁻¹`, so that `pose ∘ out` is the identity. `out` may point to `pose`.
///
/// Errors as `gmc_pose_compose`; `*out` is written only on success.
///
/// # Safety
/// Each pointer is NULL or valid for one `gmc_pose`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_inverse(pose: *const gmc_pose, out: *mut gmc_pose) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the function's contract.
        let pose = unsafe { read_pose(pose, "pose") }?;
        // SAFETY: per the function's contract.
        unsafe { out.write(pose.inverse().into()) };
        Ok(())
    })
}

/// Maps `point` (3 doubles, in the pose's child frame) into its parent frame:
/// `out = R point + position`. `out` (3 doubles) may point to `point`.
///
/// Errors as `gmc_pose_compose`, also for a NaN or infinite `point`; `out` is written only on
/// success.
///
/// # Safety
/// `pose` is NULL or valid for one `gmc_pose`; `point` and `out` are NULL or valid for 3 doubles.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_transform_point(
    pose: *const gmc_pose,
    point: *const f64,
    out: *mut f64,
) -> gmc_status {
    ffi_guard!({
        let out = Output::<[f64; 3]>::new(out.cast(), "out")?;
        // SAFETY: per the function's contract.
        let (pose, point) = unsafe { (read_pose(pose, "pose")?, read_array::<f64, 3>(point, "point")?) };
        if !point.iter().all(|v| v.is_finite()) {
            return Err(FfiError::invalid_argument(
                "point",
                "has a NaN or infinite component",
            ));
        }
        let mapped = pose.transform_point(&Vector3::from(point));
        // SAFETY: per the function's contract.
        unsafe { out.write(mapped.into()) };
        Ok(())
    })
}

/// Reads a 4×4 homogeneous matrix `[R t; 0 1]` (16 doubles, row-major: `matrix[4*row + col]`).
///
/// `GMC_STATUS_INVALID_ARGUMENT` unless every entry is finite, the last row is `0 0 0 1` and
/// `R` is a rotation (orthonormal, `det = +1`), each within 1e-6; `*out` is written only on
/// success.
///
/// # Safety
/// `matrix` is NULL or valid for 16 doubles; `out` is NULL or valid for one `gmc_pose`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_from_matrix(matrix: *const f64, out: *mut gmc_pose) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the function's contract.
        let entries = unsafe { read_array::<f64, 16>(matrix, "matrix") }?;
        let pose = Pose::try_from_homogeneous(&Matrix4::from_row_slice(&entries))
            .map_err(|error| FfiError::invalid_argument("matrix", error))?;
        // SAFETY: per the function's contract.
        unsafe { out.write(pose.into()) };
        Ok(())
    })
}

/// Writes the 4×4 homogeneous matrix of `pose` into `out` (16 doubles, row-major).
///
/// Errors as `gmc_pose_compose`; `out` is written only on success.
///
/// # Safety
/// `pose` is NULL or valid for one `gmc_pose`; `out` is NULL or valid for 16 doubles.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_to_matrix(pose: *const gmc_pose, out: *mut f64) -> gmc_status {
    ffi_guard!({
        let out = Output::<[f64; 16]>::new(out.cast(), "out")?;
        // SAFETY: per the function's contract.
        let pose = unsafe { read_pose(pose, "pose") }?;
        let mut entries = [0.0; 16];
        entries.copy_from_slice(pose.to_homogeneous().transpose().as_slice());
        // SAFETY: per the function's contract.
        unsafe { out.write(entries) };
        Ok(())
    })
}

/// Reads a unit dual quaternion `q̂ = q + ε ½ t q` (8 doubles: real part `w, x, y, z`, then dual
/// part `w, x, y, z`). `q̂` and `−q̂` give the same pose.
///
/// `GMC_STATUS_INVALID_ARGUMENT` unless every component is finite, `|q|` is within 1e-6 of 1
/// and the parts are orthogonal (`⟨q, d⟩ = 0` within 1e-6 · max(1, |d|)); `*out` is written
/// only on success.
///
/// # Safety
/// `dual_quaternion` is NULL or valid for 8 doubles; `out` is NULL or valid for one `gmc_pose`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_from_dual_quaternion(
    dual_quaternion: *const f64,
    out: *mut gmc_pose,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the function's contract.
        let [rw, rx, ry, rz, dw, dx, dy, dz] =
            unsafe { read_array::<f64, 8>(dual_quaternion, "dual_quaternion") }?;
        let dq = DualQuaternion::from_real_and_dual(
            Quaternion::new(rw, rx, ry, rz),
            Quaternion::new(dw, dx, dy, dz),
        );
        let pose = Pose::try_from_dual_quaternion(&dq)
            .map_err(|error| FfiError::invalid_argument("dual_quaternion", error))?;
        // SAFETY: per the function's contract.
        unsafe { out.write(pose.into()) };
        Ok(())
    })
}

/// Writes the unit dual quaternion of `pose` into `out` (8 doubles, as
/// `gmc_pose_from_dual_quaternion` reads them; real part in canonical sign `w >= 0`).
///
/// Errors as `gmc_pose_compose`; `out` is written only on success.
///
/// # Safety
/// `pose` is NULL or valid for one `gmc_pose`; `out` is NULL or valid for 8 doubles.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_pose_to_dual_quaternion(pose: *const gmc_pose, out: *mut f64) -> gmc_status {
    ffi_guard!({
        let out = Output::<[f64; 8]>::new(out.cast(), "out")?;
        // SAFETY: per the function's contract.
        let dq = unsafe { read_pose(pose, "pose") }?.to_dual_quaternion();
        let (r, d) = (dq.real, dq.dual);
        // SAFETY: per the function's contract.
        unsafe { out.write([r.w, r.i, r.j, r.k, d.w, d.i, d.j, d.k]) };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layout_is_the_header_layout() {
        assert_eq!(std::mem::size_of::<gmc_pose>(), 56);
        assert_eq!(std::mem::align_of::<gmc_pose>(), 8);
        assert_eq!(std::mem::offset_of!(gmc_pose, orientation), 24);
    }

    #[test]
    fn an_output_may_alias_an_input() {
        let mut pose = gmc_pose {
            position: [1.0, 2.0, 3.0],
            orientation: [0.0, 0.0, 0.0, 1.0],
        };
        let original = pose;
        let status = unsafe { gmc_pose_inverse(&pose, &mut pose) };
        assert_eq!(status, gmc_status::Ok);
        let mut identity = original;
        assert_eq!(
            unsafe { gmc_pose_compose(&original, &pose, &mut identity) },
            gmc_status::Ok
        );
        assert!(identity.position.iter().all(|v| v.abs() < 1e-15));
        assert_eq!(identity.orientation, [1.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_bad_input_leaves_the_output_untouched() {
        let bad = gmc_pose {
            position: [0.0, f64::INFINITY, 0.0],
            orientation: [1.0, 0.0, 0.0, 0.0],
        };
        let mut out = [7.0; 16];
        let status = unsafe { gmc_pose_to_matrix(&bad, out.as_mut_ptr()) };
        assert_eq!(status, gmc_status::InvalidArgument);
        assert_eq!(out, [7.0; 16]);
    }
}

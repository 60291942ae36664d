//! Pose maths: a pose is 7 floats `x, y, z, qw, qx, qy, qz` (metres; a unit quaternion), the
//! child frame in its parent frame (docs/design.md, "Units, frames and poses").

use graspmc::pose::Pose;
use nalgebra::{DualQuaternion, Matrix4, Quaternion, Vector3};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{
    FloatArray, float_array, invalid_argument, pose_from_row, pose_row, read_vector, rows_array,
};

/// One pose from a `(7,)` argument.
fn read_pose(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Pose> {
    pose_from_row(&read_vector::<7>(value, name)?, name)
}

/// A pose as a `(7,)` array.
fn pose_out<'py>(py: Python<'py>, pose: &Pose) -> Bound<'py, PyArray1<f64>> {
    float_array(py, pose_row(pose).to_vec())
}

/// `outer ∘ inner`: apply `inner`, then `outer`. With `outer` the object in the world and
/// `inner` a grasp in the object frame, the grasp in the world.
#[pyfunction]
pub fn pose_compose<'py>(
    outer: &Bound<'py, PyAny>,
    inner: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let composed = read_pose(outer, "outer")?.compose(&read_pose(inner, "inner")?);
    Ok(pose_out(outer.py(), &composed))
}

/// The inverse pose: `pose ∘ pose_inverse(pose)` is the identity.
#[pyfunction]
pub fn pose_inverse<'py>(pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    Ok(pose_out(pose.py(), &read_pose(pose, "pose")?.inverse()))
}

/// Maps `point` (3 floats, in the pose's child frame) into its parent frame.
#[pyfunction]
pub fn pose_transform_point<'py>(
    pose: &Bound<'py, PyAny>,
    point: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let moved = read_pose(pose, "pose")?.transform_point(&Vector3::from(read_vector::<3>(point, "point")?));
    Ok(float_array(pose.py(), moved.as_slice().to_vec()))
}

/// The pose as a 4×4 homogeneous matrix.
#[pyfunction]
pub fn pose_to_matrix<'py>(pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let matrix = read_pose(pose, "pose")?.to_homogeneous();
    let rows: Vec<[f64; 4]> = (0..4).map(|i| [0, 1, 2, 3].map(|j| matrix[(i, j)])).collect();
    Ok(rows_array(pose.py(), &rows))
}

/// The pose of a 4×4 homogeneous matrix (a rotation block within 1e-6 of orthonormal, last
/// row `0 0 0 1`).
#[pyfunction]
pub fn pose_from_matrix<'py>(matrix: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let array = FloatArray::read(matrix, "matrix")?;
    if array.shape != [4, 4] {
        return Err(PyValueError::new_err(format!(
            "argument `matrix` must have shape (4, 4), not {:?}",
            array.shape
        )));
    }
    let array = array.finite("matrix")?;
    let pose = Pose::try_from_homogeneous(&Matrix4::from_row_slice(&array.values))
        .map_err(|error| invalid_argument(format!("argument `matrix`: {error}")))?;
    Ok(pose_out(matrix.py(), &pose))
}

/// The pose as a unit dual quaternion: 8 floats, real part `w x y z` then dual part.
#[pyfunction]
pub fn pose_to_dual_quaternion<'py>(pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let dual = read_pose(pose, "pose")?.to_dual_quaternion();
    let (real, dual_part) = (dual.real, dual.dual);
    let values = vec![
        real.w,
        real.i,
        real.j,
        real.k,
        dual_part.w,
        dual_part.i,
        dual_part.j,
        dual_part.k,
    ];
    Ok(float_array(pose.py(), values))
}

/// The pose of a unit dual quaternion (8 floats, real part `w x y z` then dual part).
#[pyfunction]
pub fn pose_from_dual_quaternion<'py>(dual: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let [w, i, j, k, dw, di, dj, dk] = read_vector::<8>(dual, "dual")?;
    let quaternion =
        DualQuaternion::from_real_and_dual(Quaternion::new(w, i, j, k), Quaternion::new(dw, di, dj, dk));
    let pose = Pose::try_from_dual_quaternion(&quaternion)
        .map_err(|error| invalid_argument(format!("argument `dual`: {error}")))?;
    Ok(pose_out(dual.py(), &pose))
}

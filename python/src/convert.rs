//! Translation between Python values and the core's types: arrays in, arrays out, errors to
//! exceptions, and the Python exception a callback raised carried back out of the call.

use std::cell::RefCell;
use std::fmt::Display;

use graspmc::pose::Pose;
use graspmc::quality::Contact;
use nalgebra::{DMatrix, Vector3};
use numpy::ndarray::{Array1, Array2};
use numpy::{Element, IntoPyArray, PyArray1, PyArray2, PyReadonlyArrayDyn};
use pyo3::exceptions::{PyException, PyTypeError, PyValueError};
use pyo3::prelude::*;

pyo3::create_exception!(
    graspmc,
    GraspmcError,
    PyException,
    "A failure reported by the graspmc library; the message is the library's."
);

/// The class of `InvalidArgument`: a `GraspmcError` that is also a `ValueError`.
pub fn invalid_argument_type(py: Python<'_>) -> PyResult<Bound<'_, pyo3::types::PyType>> {
    let module = py.import("graspmc._native")?;
    Ok(module.getattr("InvalidArgument")?.cast_into()?)
}

/// A library failure as `GraspmcError` with the library's message.
pub fn library_error(error: impl Display) -> PyErr {
    GraspmcError::new_err(error.to_string())
}

/// An argument the library refused as `InvalidArgument` (a `GraspmcError` and a `ValueError`).
pub fn invalid_argument(error: impl Display) -> PyErr {
    let message = error.to_string();
    Python::attach(|py| match invalid_argument_type(py) {
        Ok(class) => PyErr::from_type(class, message),
        Err(error) => error,
    })
}

thread_local! {
    /// The exception a Python callback raised on this thread, waiting to be re-raised by the
    /// call that ran the callback. Callbacks run on the calling thread (the core spawns none).
    static PENDING: RefCell<Option<PyErr>> = const { RefCell::new(None) };
}

/// Keeps the exception a callback raised for the call that ran it; gives the message the
/// library carries in the meantime.
pub fn keep_callback_error(error: PyErr) -> String {
    let message = Python::attach(|py| error.value(py).to_string());
    PENDING.with(|pending| *pending.borrow_mut() = Some(error));
    format!("raised {message}")
}

/// The error of a call that may have run callbacks: the exception a callback raised when
/// there is one (the library's error only reports it), else the library's error.
pub fn call_error(library: PyErr) -> PyErr {
    take_callback_error().unwrap_or(library)
}

/// The exception a callback raised on this thread since the last call, if any.
pub fn take_callback_error() -> Option<PyErr> {
    PENDING.with(|pending| pending.borrow_mut().take())
}

/// Forgets a callback exception left over from a call that then succeeded anyway.
pub fn clear_callback_error() {
    take_callback_error();
}

/// A float64 array read from any array-like argument, with its shape. Integer and float
/// dtypes are converted; anything else (bool, complex, strings, objects) is refused by name.
pub struct FloatArray {
    /// The values in row-major order.
    pub values: Vec<f64>,
    /// The shape.
    pub shape: Vec<usize>,
}

impl FloatArray {
    /// Reads `value`, the argument `name`.
    pub fn read(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        let py = value.py();
        let array = py.import("numpy")?.getattr("asarray")?.call1((value,))?;
        let kind: String = array.getattr("dtype")?.getattr("kind")?.extract()?;
        if !matches!(kind.as_str(), "i" | "u" | "f") {
            let dtype = array.getattr("dtype")?.str()?.to_string();
            return Err(PyTypeError::new_err(format!(
                "argument `{name}` must hold real numbers, not dtype {dtype}"
            )));
        }
        let array = array.call_method1("astype", ("float64",))?;
        let array: PyReadonlyArrayDyn<'_, f64> = array.extract()?;
        let view = array.as_array();
        Ok(Self {
            values: view.iter().copied().collect(),
            shape: view.shape().to_vec(),
        })
    }

    /// Reads `value` and checks that it has `columns` columns: shape `(N, columns)`, or
    /// `(columns,)` when `single` allows one row (then N = 1). Gives the rows and whether the
    /// argument was a single row.
    pub fn rows(
        value: &Bound<'_, PyAny>,
        name: &str,
        columns: usize,
        single: bool,
    ) -> PyResult<(Self, bool)> {
        let array = Self::read(value, name)?;
        let is_single = array.shape.len() == 1;
        let fits = match array.shape.as_slice() {
            [n] => single && *n == columns,
            [_, c] => *c == columns,
            _ => false,
        };
        if !fits {
            let wanted = if single {
                format!("({columns},) or (N, {columns})")
            } else {
                format!("(N, {columns})")
            };
            return Err(PyValueError::new_err(format!(
                "argument `{name}` must have shape {wanted}, not {}",
                shape_text(&array.shape)
            )));
        }
        Ok((array, is_single))
    }

    /// Refuses NaN and infinite values, naming the first by its index.
    pub fn finite(self, name: &str) -> PyResult<Self> {
        if let Some(index) = self.values.iter().position(|v| !v.is_finite()) {
            let columns = self.shape.get(1).copied().unwrap_or(self.values.len()).max(1);
            return Err(PyValueError::new_err(format!(
                "argument `{name}` holds {} at row {}, column {}; every value must be finite",
                self.values[index],
                index / columns,
                index % columns
            )));
        }
        Ok(self)
    }

    /// The rows of a two-dimensional (or single-row) array.
    pub fn chunks(&self) -> impl Iterator<Item = &[f64]> {
        let columns = self.shape.last().copied().unwrap_or(0).max(1);
        self.values.chunks_exact(columns)
    }
}

/// A shape as Python writes it.
fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape.iter().map(usize::to_string).collect::<Vec<_>>().join(", ")
        ),
    }
}

/// A fixed-size float vector argument (a point, a torque reference), finite.
pub fn read_vector<const N: usize>(value: &Bound<'_, PyAny>, name: &str) -> PyResult<[f64; N]> {
    let array = FloatArray::read(value, name)?;
    if array.shape != [N] {
        return Err(PyValueError::new_err(format!(
            "argument `{name}` must have shape ({N},), not {}",
            shape_text(&array.shape)
        )));
    }
    let array = array.finite(name)?;
    let mut out = [0.0; N];
    out.copy_from_slice(&array.values);
    Ok(out)
}

/// A pose from 7 values `x, y, z, qw, qx, qy, qz`; the library checks the quaternion.
pub fn pose_from_row(row: &[f64], name: &str) -> PyResult<Pose> {
    Pose::try_from_arrays([row[0], row[1], row[2]], [row[3], row[4], row[5], row[6]])
        .map_err(|error| invalid_argument(format!("argument `{name}`: {error}")))
}

/// The poses of an `(N, 7)` or `(7,)` argument, and whether it was a single pose.
pub fn read_poses(value: &Bound<'_, PyAny>, name: &str) -> PyResult<(Vec<Pose>, bool)> {
    let (array, single) = FloatArray::rows(value, name, 7, true)?;
    let array = array.finite(name)?;
    let poses = array
        .chunks()
        .enumerate()
        .map(|(index, row)| pose_from_row(row, &format!("{name}[{index}]")))
        .collect::<PyResult<Vec<_>>>()?;
    Ok((poses, single))
}

/// A pose as its 7 values `x, y, z, qw, qx, qy, qz`.
pub fn pose_row(pose: &Pose) -> [f64; 7] {
    let [x, y, z] = pose.position_array();
    let [w, i, j, k] = pose.orientation_wxyz();
    [x, y, z, w, i, j, k]
}

/// Rows of equal length as a two-dimensional float array.
pub fn rows_array<'py, T: Element + Copy, const N: usize>(
    py: Python<'py>,
    rows: &[[T; N]],
) -> Bound<'py, PyArray2<T>> {
    let flat: Vec<T> = rows.iter().flatten().copied().collect();
    Array2::from_shape_vec((rows.len(), N), flat)
        .expect("rows of N values fill an (len, N) array")
        .into_pyarray(py)
}

/// Poses as an `(N, 7)` array.
pub fn poses_array<'py>(py: Python<'py>, poses: impl Iterator<Item = Pose>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<[f64; 7]> = poses.map(|pose| pose_row(&pose)).collect();
    rows_array(py, &rows)
}

/// A vector of floats as a one-dimensional array.
pub fn float_array<'py>(py: Python<'py>, values: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    Array1::from_vec(values).into_pyarray(py)
}

/// Contacts as `(K, 6)` rows: point then inward normal.
pub fn contact_rows(contacts: &[Contact]) -> Vec<[f64; 6]> {
    contacts
        .iter()
        .map(|c| {
            [
                c.point.x, c.point.y, c.point.z, c.normal.x, c.normal.y, c.normal.z,
            ]
        })
        .collect()
}

/// Contacts from a `(K, 6)` argument (point, then inward unit normal), finite.
pub fn read_contacts(value: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<Contact>> {
    let array = FloatArray::read(value, name)?;
    // No contact at all is a contact set too (ε = 0): an empty list or array.
    if array.values.is_empty() && array.shape.first() == Some(&0) {
        return Ok(Vec::new());
    }
    let (array, _) = FloatArray::rows(value, name, 6, false)?;
    let array = array.finite(name)?;
    Ok(array
        .chunks()
        .map(|row| {
            Contact::new(
                Vector3::new(row[0], row[1], row[2]),
                Vector3::new(row[3], row[4], row[5]),
            )
        })
        .collect())
}

/// The `(count, dimension, dimension)` array of the option `option` of `owner` ("learner",
/// "sampler") as matrices; `count: None` takes any number of them (shown as `N`).
pub fn read_square_matrices(
    value: &Bound<'_, PyAny>,
    owner: &str,
    option: &str,
    count: Option<usize>,
    dimension: usize,
) -> PyResult<Vec<DMatrix<f64>>> {
    let array = FloatArray::read(value, option)?;
    let shape_holds = array.shape.len() == 3
        && count.is_none_or(|count| array.shape[0] == count)
        && array.shape[1] == dimension
        && array.shape[2] == dimension;
    if !shape_holds {
        let count = count.map_or_else(|| "N".to_string(), |count| count.to_string());
        return Err(PyValueError::new_err(format!(
            "{owner} option `{option}` must have shape ({count}, {dimension}, {dimension}), not {:?}",
            array.shape
        )));
    }
    let array = array.finite(option)?;
    Ok(array
        .values
        .chunks_exact(dimension * dimension)
        .map(|block| DMatrix::from_row_slice(dimension, dimension, block))
        .collect())
}

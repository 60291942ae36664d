//! `Gripper` and `Object`: immutable, shareable between threads (docs/design.md, "Grippers and
//! grasp specs", "Objects").

use std::path::PathBuf;
use std::sync::Arc;

use graspmc::geometry::TriangleMesh;
use graspmc::gripper::{GraspSpec, Gripper as CoreGripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::convert::{FloatArray, float_array, library_error, rows_array};

/// A gripper: its URDF model and grasp spec (written or inferred from the URDF).
#[pyclass(module = "graspmc", frozen)]
pub struct Gripper {
    pub inner: Arc<CoreGripper>,
}

#[pymethods]
impl Gripper {
    /// Loads a URDF; `spec` is a TOML grasp-spec file, or None to infer the spec from the URDF.
    /// `search_paths` are folders for `package://` and relative mesh URIs.
    #[staticmethod]
    #[pyo3(signature = (path, spec=None, search_paths=Vec::new()))]
    fn load_urdf(
        py: Python<'_>,
        path: PathBuf,
        spec: Option<PathBuf>,
        search_paths: Vec<PathBuf>,
    ) -> PyResult<Self> {
        let gripper = py.detach(|| {
            let spec = spec.map(|file| GraspSpec::from_toml_file(&file)).transpose()?;
            CoreGripper::from_urdf_file(&path, spec, &UrdfOptions { search_paths })
        });
        Ok(Self {
            inner: Arc::new(gripper.map_err(library_error)?),
        })
    }

    /// The bundled parallel-jaw gripper.
    #[staticmethod]
    fn bundled() -> PyResult<Self> {
        let gripper = graspmc::assets::parallel_jaw_gripper().map_err(library_error)?;
        Ok(Self {
            inner: Arc::new(gripper),
        })
    }

    /// The grasp spec in use, as TOML (to edit and load again with `spec=`).
    fn spec_toml(&self) -> String {
        self.inner.spec().to_toml_string()
    }

    /// The approach axis in the gripper frame (unit, 3 floats).
    #[getter]
    fn approach_axis<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        float_array(py, self.inner.approach_axis().as_slice().to_vec())
    }

    /// The fingers' names, in the spec's order.
    #[getter]
    fn finger_names(&self) -> Vec<String> {
        self.inner
            .fingers()
            .iter()
            .map(|finger| finger.name.clone())
            .collect()
    }

    /// The joints' names, in the model's order (that of `Evaluation.joint_values`).
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.inner
            .model()
            .joints()
            .iter()
            .map(|joint| joint.name.clone())
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Gripper({} fingers, {} joints)",
            self.inner.fingers().len(),
            self.inner.model().joints().len()
        )
    }
}

/// The object to grasp: its welded mesh in metres, centre of mass and torque scale.
#[pyclass(module = "graspmc", frozen)]
pub struct Object {
    pub inner: Arc<GraspObject>,
}

#[pymethods]
impl Object {
    /// Loads a mesh file (STL, OBJ or DAE) whose unit is `unit_scale` metres.
    #[staticmethod]
    #[pyo3(signature = (path, unit_scale=1.0))]
    fn load_mesh(py: Python<'_>, path: PathBuf, unit_scale: f64) -> PyResult<Self> {
        let object = py.detach(|| GraspObject::load(&path, &ObjectOptions { unit_scale }));
        Ok(Self {
            inner: Arc::new(object.map_err(library_error)?),
        })
    }

    /// An object from `vertices` (V, 3) floats and `triangles` (T, 3) vertex indices
    /// (counter-clockwise seen from outside), in `unit_scale` metres.
    #[staticmethod]
    #[pyo3(signature = (vertices, triangles, unit_scale=1.0))]
    fn from_triangles(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        unit_scale: f64,
    ) -> PyResult<Self> {
        let (vertices, _) = FloatArray::rows(vertices, "vertices", 3, false)?;
        let vertices = vertices.finite("vertices")?;
        let indices = read_indices(triangles, vertices.values.len() / 3)?;
        let object = py.detach(|| {
            let mesh = TriangleMesh::from_arrays(&vertices.values, &indices).map_err(library_error)?;
            GraspObject::from_mesh(mesh, &ObjectOptions { unit_scale }).map_err(library_error)
        })?;
        Ok(Self {
            inner: Arc::new(object),
        })
    }

    /// A bundled object: `pitcher`, `pan` or `plate`.
    #[staticmethod]
    fn bundled(name: &str) -> PyResult<Self> {
        let mesh = graspmc::assets::object_mesh(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown bundled object `{name}`; the bundled objects are {}",
                graspmc::assets::OBJECT_NAMES.join(", ")
            ))
        })?;
        let object = GraspObject::from_mesh(mesh, &ObjectOptions::default()).map_err(library_error)?;
        Ok(Self {
            inner: Arc::new(object),
        })
    }

    /// The centre of mass (object frame, metres): the torque reference of the quality.
    #[getter]
    fn center_of_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        float_array(py, self.inner.center_of_mass().as_slice().to_vec())
    }

    /// ρ, the largest distance from the centre of mass to the surface (metres).
    #[getter]
    fn torque_scale(&self) -> f64 {
        self.inner.torque_scale()
    }

    /// The enclosed volume (m³), or None when the surface is not watertight.
    #[getter]
    fn volume(&self) -> Option<f64> {
        self.inner.volume()
    }

    /// What the loader warned about (an open surface, several shells...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings().to_vec()
    }

    /// The welded mesh's vertices, (V, 3) metres.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<[f64; 3]> = self
            .inner
            .mesh()
            .vertices()
            .iter()
            .map(|v| [v.x, v.y, v.z])
            .collect();
        rows_array(py, &rows)
    }

    /// The welded mesh's triangles, (T, 3) vertex indices.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<u32>> {
        rows_array(py, self.inner.mesh().triangles())
    }

    fn __repr__(&self) -> String {
        format!(
            "Object({} vertices, {} triangles)",
            self.inner.mesh().vertices().len(),
            self.inner.mesh().triangles().len()
        )
    }
}

/// Triangle indices from a `(T, 3)` integer argument, each below `vertex_count`.
fn read_indices(value: &Bound<'_, PyAny>, vertex_count: usize) -> PyResult<Vec<u32>> {
    let kind: String = value
        .py()
        .import("numpy")?
        .getattr("asarray")?
        .call1((value,))?
        .getattr("dtype")?
        .getattr("kind")?
        .extract()?;
    if !matches!(kind.as_str(), "i" | "u") {
        return Err(pyo3::exceptions::PyTypeError::new_err(format!(
            "argument `triangles` must hold integers (vertex indices), not dtype kind '{kind}'"
        )));
    }
    let (array, _) = FloatArray::rows(value, "triangles", 3, false)?;
    array
        .values
        .iter()
        .enumerate()
        .map(|(index, &v)| {
            if v >= 0.0 && (v as usize) < vertex_count {
                Ok(v as u32)
            } else {
                Err(PyValueError::new_err(format!(
                    "argument `triangles` row {} refers to vertex {v}; there are {vertex_count} vertices",
                    index / 3
                )))
            }
        })
        .collect()
}

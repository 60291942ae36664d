//! `Evaluator` (built-in, Python contact function, Python quality function), `evaluate` of one
//! pose or many, `demonstrate` and the GWS quality of a contact set (docs/design.md, "The
//! built-in evaluator", "Demonstrations", "Grasp quality").

use std::ops::ControlFlow;
use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, ContactCallbackEvaluator, DemonstrationError, DemonstrationOptions,
    DemonstrationStats, EvaluateError, EvaluationCounts, GraspEvaluation, GraspEvaluator, GraspStatus,
    QualityCallbackEvaluator, demonstrate_with_progress,
};
use graspmc::pose::Pose;
use graspmc::quality::{self, GwsParams};
use nalgebra::{Unit, Vector3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;

use crate::convert::{
    call_error, clear_callback_error, contact_rows, float_array, invalid_argument, keep_callback_error,
    library_error, pose_row, poses_array, read_contacts, read_poses, read_vector, rows_array,
};
use crate::model::{Gripper, Object};
use crate::options::{Keywords, read_gws};

/// The status codes of `Evaluations.statuses`, as in C (`GMC_GRASP_*`).
pub const STATUS_NAMES: [&str; 4] = ["valid", "collision", "no_contact", "no_force_closure"];

/// The code of a verdict (an index into [`STATUS_NAMES`]).
fn status_code(status: GraspStatus) -> i8 {
    match status {
        GraspStatus::Valid => 0,
        GraspStatus::Collision => 1,
        GraspStatus::NoContact => 2,
        GraspStatus::NoForceClosure => 3,
    }
}

/// A grasp evaluator: immutable, shareable by threads and learners.
#[pyclass(module = "graspmc", frozen)]
pub struct Evaluator {
    pub inner: Arc<dyn GraspEvaluator>,
}

/// The pose a callback is given, as a `(7,)` array.
fn pose_argument<'py>(py: Python<'py>, pose: &Pose) -> Bound<'py, PyArray1<f64>> {
    float_array(py, pose_row(pose).to_vec())
}

/// Runs `callback(pose)` with the GIL; an exception is kept for the call that ran it.
fn call_with_pose<T>(
    callback: &Py<PyAny>,
    pose: &Pose,
    read: impl FnOnce(&Bound<'_, PyAny>) -> PyResult<T>,
) -> Result<T, EvaluateError> {
    Python::attach(|py| {
        let result = callback.call1(py, (pose_argument(py, pose),));
        result.and_then(|value| read(value.bind(py)))
    })
    .map_err(|error| EvaluateError::CallbackInvalid(keep_callback_error(error)))
}

#[pymethods]
impl Evaluator {
    /// The built-in evaluator of `gripper` on `object`. Options (keywords, the library's
    /// defaults when absent): friction, cone_edges, torsional_friction, gws_method ("fast" or
    /// "hull"), contact_prediction, contacts_per_finger, closing_step, closing_tolerance,
    /// exact_link_meshes.
    #[staticmethod]
    #[pyo3(signature = (gripper, object, **options))]
    fn builtin(
        py: Python<'_>,
        gripper: &Gripper,
        object: &Object,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut keywords = Keywords::new("evaluator", options)?;
        let mut settings = BuiltinOptions::default();
        read_gws(&mut keywords, &mut settings.gws)?;
        keywords.set("contact_prediction", &mut settings.contact_prediction)?;
        keywords.set("contacts_per_finger", &mut settings.contacts_per_finger)?;
        keywords.set("closing_step", &mut settings.closing_step)?;
        keywords.set("closing_tolerance", &mut settings.closing_tolerance)?;
        keywords.set("exact_link_meshes", &mut settings.exact_link_meshes)?;
        keywords.finish()?;
        let (gripper, object) = (Arc::clone(&gripper.inner), Arc::clone(&object.inner));
        let evaluator = py
            .detach(|| BuiltinEvaluator::new(gripper, object, settings))
            .map_err(invalid_argument)?;
        Ok(Self {
            inner: Arc::new(evaluator),
        })
    }

    /// An evaluator whose contacts come from `contacts_of(pose) -> (K, 6)` (points in the object
    /// frame, then inward unit normals); graspmc computes ε with the object's `center_of_mass`
    /// as torque reference and `torque_scale` (or those of `object`). Friction options as
    /// `builtin`. Calls are serialised.
    #[staticmethod]
    #[pyo3(signature = (contacts_of, object=None, *, center_of_mass=None, torque_scale=None, **options))]
    fn from_contacts(
        contacts_of: Py<PyAny>,
        object: Option<&Object>,
        center_of_mass: Option<&Bound<'_, PyAny>>,
        torque_scale: Option<f64>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let mut gws = GwsParams::default();
        if let Some(object) = object {
            gws.torque_reference = object.inner.center_of_mass();
            gws.torque_scale = object.inner.torque_scale();
        }
        if let Some(center) = center_of_mass {
            gws.torque_reference = Vector3::from(read_vector::<3>(center, "center_of_mass")?);
        }
        if let Some(scale) = torque_scale {
            gws.torque_scale = scale;
        }
        let mut keywords = Keywords::new("evaluator", options)?;
        read_gws(&mut keywords, &mut gws)?;
        keywords.finish()?;
        let evaluator = ContactCallbackEvaluator::new(
            move |pose: &Pose, contacts: &mut Vec<_>| {
                *contacts = call_with_pose(&contacts_of, pose, |value| read_contacts(value, "contacts"))?;
                Ok(())
            },
            gws,
        )
        .map_err(invalid_argument)?;
        Ok(Self {
            inner: Arc::new(evaluator),
        })
    }

    /// An evaluator whose quality is `quality_of(pose) -> float` (finite, >= 0; 0 is no
    /// grasp). Calls are serialised.
    #[staticmethod]
    fn from_quality(quality_of: Py<PyAny>) -> Self {
        let evaluator = QualityCallbackEvaluator::new(move |pose: &Pose| {
            call_with_pose(&quality_of, pose, |value| value.extract::<f64>())
        });
        Self {
            inner: Arc::new(evaluator),
        }
    }

    /// Evaluates one pose `(7,)` (giving an `Evaluation`) or many `(N, 7)` (giving
    /// `Evaluations`). The GIL is released while it runs.
    fn evaluate<'py>(&self, py: Python<'py>, poses: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        let (poses, single) = read_poses(poses, "poses")?;
        let evaluator = Arc::clone(&self.inner);
        let results = py.detach(|| {
            let mut results = Vec::with_capacity(poses.len());
            for (index, pose) in poses.iter().enumerate() {
                match evaluator.evaluate(pose) {
                    Ok(result) => results.push(result),
                    Err(error) => return Err((index, error)),
                }
            }
            Ok(results)
        });
        let results = results.map_err(|(index, error)| {
            call_error(library_error(format!("evaluating poses[{index}]: {error}")))
        })?;
        clear_callback_error();
        if single {
            Ok(Bound::new(py, Evaluation::new(py, &results[0]))?.into_any())
        } else {
            Ok(Bound::new(py, Evaluations::new(py, &results)?)?.into_any())
        }
    }

    fn __repr__(&self) -> String {
        "Evaluator()".into()
    }
}

/// The evaluation of one pose.
#[pyclass(module = "graspmc", frozen, get_all)]
pub struct Evaluation {
    /// "valid", "collision", "no_contact" or "no_force_closure".
    status: &'static str,
    /// ε (0 unless valid).
    epsilon: f64,
    /// (K, 6): contact points (object frame), then inward unit normals.
    contacts: Py<PyAny>,
    /// The joint values where the fingers stopped (one per gripper joint; empty for callbacks).
    joint_values: Py<PyAny>,
}

impl Evaluation {
    fn new(py: Python<'_>, result: &GraspEvaluation) -> Self {
        Self {
            status: STATUS_NAMES[status_code(result.status) as usize],
            epsilon: result.quality,
            contacts: rows_array(py, &contact_rows(&result.contacts))
                .into_any()
                .unbind(),
            joint_values: float_array(py, result.joint_values.clone()).into_any().unbind(),
        }
    }
}

#[pymethods]
impl Evaluation {
    fn __repr__(&self) -> String {
        format!("Evaluation(status={:?}, epsilon={})", self.status, self.epsilon)
    }
}

/// The evaluations of N poses, as arrays.
#[pyclass(module = "graspmc", frozen, get_all)]
pub struct Evaluations {
    /// (N,) int8 status codes: indices into `STATUS_NAMES` (0 valid, 1 collision, 2 no
    /// contact, 3 no force closure).
    statuses: Py<PyAny>,
    /// (N,) ε.
    epsilons: Py<PyAny>,
    /// (M, 6): every pose's contacts, pose after pose (point, then inward unit normal).
    contacts: Py<PyAny>,
    /// (N,) int64: how many of `contacts` belong to each pose.
    contact_counts: Py<PyAny>,
    /// (N, J): the joint values where the fingers stopped (J = 0 for callbacks).
    joint_values: Py<PyAny>,
}

impl Evaluations {
    fn new(py: Python<'_>, results: &[GraspEvaluation]) -> PyResult<Self> {
        let statuses: Vec<i8> = results.iter().map(|r| status_code(r.status)).collect();
        let epsilons: Vec<f64> = results.iter().map(|r| r.quality).collect();
        let contacts: Vec<[f64; 6]> = results.iter().flat_map(|r| contact_rows(&r.contacts)).collect();
        let counts: Vec<i64> = results.iter().map(|r| r.contacts.len() as i64).collect();
        let joints = results.first().map_or(0, |r| r.joint_values.len());
        let flat_joints: Vec<f64> = results
            .iter()
            .flat_map(|r| r.joint_values.iter().copied())
            .collect();
        let joint_values = Array2::from_shape_vec((results.len(), joints), flat_joints)
            .map_err(|_| library_error("the evaluations gave different numbers of joint values"))?;
        Ok(Self {
            statuses: statuses.into_pyarray(py).into_any().unbind(),
            epsilons: float_array(py, epsilons).into_any().unbind(),
            contacts: rows_array(py, &contacts).into_any().unbind(),
            contact_counts: counts.into_pyarray(py).into_any().unbind(),
            joint_values: joint_values.into_pyarray(py).into_any().unbind(),
        })
    }
}

#[pymethods]
impl Evaluations {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.epsilons.bind(py).len()
    }
}

/// Demonstrations found by `demonstrate`.
#[pyclass(module = "graspmc", frozen, get_all)]
pub struct Demonstrations {
    /// (N, 7) grasp poses in the object frame.
    poses: Py<PyAny>,
    /// (N,) their ε.
    qualities: Py<PyAny>,
    /// (N, 3) the surface points they were searched from.
    surface_points: Py<PyAny>,
    /// "complete", "too_few" (with `allow_fewer`) or "cancelled" (by the progress callback).
    outcome: &'static str,
    /// What the search did (a dict).
    stats: Py<PyAny>,
}

#[pymethods]
impl Demonstrations {
    fn __len__(&self, py: Python<'_>) -> PyResult<usize> {
        self.qualities.bind(py).len()
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!(
            "Demonstrations({} found, {})",
            self.__len__(py)?,
            self.outcome
        ))
    }
}

/// The verdict counts as a dict.
pub fn counts_dict<'py>(py: Python<'py>, counts: &EvaluationCounts) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("valid", counts.valid)?;
    dict.set_item("collision", counts.collision)?;
    dict.set_item("no_contact", counts.no_contact)?;
    dict.set_item("no_force_closure", counts.no_force_closure)?;
    dict.set_item("unscored", counts.unscored)?;
    dict.set_item("failed", counts.failed)?;
    dict.set_item("total", counts.total())?;
    Ok(dict)
}

fn demonstration_stats<'py>(py: Python<'py>, stats: &DemonstrationStats) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("surface_points", stats.surface_points)?;
    dict.set_item("spacing", stats.spacing)?;
    dict.set_item("searched", stats.searched)?;
    dict.set_item("skipped", stats.skipped)?;
    dict.set_item("without_valid_grasp", stats.without_valid_grasp)?;
    dict.set_item("too_close", stats.too_close)?;
    dict.set_item("evaluations", counts_dict(py, &stats.evaluations)?)?;
    dict.set_item("exhausted", stats.exhausted)?;
    dict.set_item("elapsed_seconds", stats.elapsed.as_secs_f64())?;
    dict.set_item("evaluating_seconds", stats.evaluating_time.as_secs_f64())?;
    Ok(dict)
}

/// Calls a Python progress callback with keyword arguments; True stops. An exception is kept
/// for the call that ran it, and stops the work too.
pub fn progress_says_stop(
    callback: &Py<PyAny>,
    fill: impl FnOnce(&Bound<'_, PyDict>) -> PyResult<()>,
) -> bool {
    Python::attach(|py| {
        let outcome = (|| {
            let report = PyDict::new(py);
            fill(&report)?;
            let answer = callback.call(py, PyTuple::empty(py), Some(&report))?;
            let stop = answer.bind(py).is_truthy()?;
            py.check_signals()?;
            Ok::<_, PyErr>(stop)
        })();
        outcome.unwrap_or_else(|error| {
            keep_callback_error(error);
            true
        })
    })
}

/// Finds demonstrations of `object` with `evaluator` (docs/design.md, "Demonstrations").
/// Options (keywords, the library's defaults when absent): count, seed, approach_axis,
/// max_tilt, tilt_rings, ring_directions, rolls, depth_range, depth_steps, min_separation,
/// surface_spacing, max_surface_points. Too few found raises unless `allow_fewer`.
/// `progress(found=, count=, surface_points_done=, surface_points=, evaluations=)` is called
/// after every evaluation; returning True stops the search. The GIL is released.
#[pyfunction]
#[pyo3(signature = (evaluator, object, *, allow_fewer=false, progress=None, **options))]
pub fn demonstrate(
    py: Python<'_>,
    evaluator: &Evaluator,
    object: &Object,
    allow_fewer: bool,
    progress: Option<Py<PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Demonstrations> {
    let mut keywords = Keywords::new("demonstration", options)?;
    let mut settings = DemonstrationOptions::default();
    keywords.set("count", &mut settings.count)?;
    let seed: u64 = keywords.take("seed")?.unwrap_or(0);
    if let Some(axis) = keywords.take::<Bound<'_, PyAny>>("approach_axis")? {
        let axis = Vector3::from(read_vector::<3>(&axis, "approach_axis")?);
        settings.approach_axis = Some(
            Unit::try_new(axis, 1e-12)
                .ok_or_else(|| invalid_argument("option `approach_axis` is the zero vector"))?,
        );
    }
    keywords.set("max_tilt", &mut settings.max_tilt)?;
    keywords.set("tilt_rings", &mut settings.tilt_rings)?;
    keywords.set("ring_directions", &mut settings.ring_directions)?;
    keywords.set("rolls", &mut settings.rolls)?;
    settings.depth_range = keywords.take("depth_range")?;
    keywords.set("depth_steps", &mut settings.depth_steps)?;
    keywords.set("min_separation", &mut settings.min_separation)?;
    keywords.set("surface_spacing", &mut settings.surface_spacing)?;
    settings.max_surface_points = keywords.take("max_surface_points")?;
    keywords.finish()?;

    let (evaluator, object) = (Arc::clone(&evaluator.inner), Arc::clone(&object.inner));
    let searched = py.detach(|| {
        demonstrate_with_progress(
            evaluator.as_ref(),
            &object,
            &settings,
            &mut ChaCha8Rng::seed_from_u64(seed),
            |report| match &progress {
                Some(callback)
                    if progress_says_stop(callback, |d| {
                        d.set_item("found", report.found)?;
                        d.set_item("count", report.count)?;
                        d.set_item("surface_points_done", report.surface_points_done)?;
                        d.set_item("surface_points", report.surface_points)?;
                        d.set_item("evaluations", report.evaluations)
                    }) =>
                {
                    ControlFlow::Break(())
                }
                _ => ControlFlow::Continue(()),
            },
        )
    });
    let (found, stats, outcome) = match searched {
        Ok(outcome) => (outcome.demonstrations, outcome.stats, "complete"),
        Err(DemonstrationError::TooFew { found, stats, .. }) if allow_fewer => (found, *stats, "too_few"),
        Err(DemonstrationError::Cancelled { found, stats }) => {
            // A progress callback that raised cancelled the search: its exception comes out.
            if let Some(error) = crate::convert::take_callback_error() {
                return Err(error);
            }
            (found, *stats, "cancelled")
        }
        Err(error @ DemonstrationError::InvalidOptions(_)) => return Err(invalid_argument(error)),
        Err(error) => return Err(call_error(library_error(error))),
    };
    clear_callback_error();
    let points: Vec<[f64; 3]> = found.iter().map(|d| d.surface_point.into()).collect();
    Ok(Demonstrations {
        poses: poses_array(py, found.iter().map(|d| d.pose)).into_any().unbind(),
        qualities: float_array(py, found.iter().map(|d| d.quality).collect())
            .into_any()
            .unbind(),
        surface_points: rows_array(py, &points).into_any().unbind(),
        outcome,
        stats: demonstration_stats(py, &stats)?.into_any().unbind(),
    })
}

/// The GWS quality of a contact set (docs/design.md, "Grasp quality"): `contacts` (K, 6),
/// points then inward unit normals. Options: friction, cone_edges, torsional_friction,
/// gws_method. Gives a dict: epsilon, force_closure, rank, wrench_count, min_signed_distance
/// (None when not computed), volume and facet_count (None unless Qhull ran), path.
#[pyfunction]
#[pyo3(signature = (contacts, *, torque_reference=None, torque_scale=1.0, **options))]
pub fn gws_quality<'py>(
    py: Python<'py>,
    contacts: &Bound<'py, PyAny>,
    torque_reference: Option<&Bound<'py, PyAny>>,
    torque_scale: f64,
    options: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let contacts = read_contacts(contacts, "contacts")?;
    let mut params = GwsParams {
        torque_scale,
        ..GwsParams::default()
    };
    if let Some(reference) = torque_reference {
        params.torque_reference = Vector3::from(read_vector::<3>(reference, "torque_reference")?);
    }
    let mut keywords = Keywords::new("quality", options)?;
    read_gws(&mut keywords, &mut params)?;
    keywords.finish()?;
    let result = py.detach(|| quality::evaluate(&contacts, &params));
    let result = result.map_err(|error| match error {
        quality::GwsError::Hull(_) => library_error(error),
        invalid => invalid_argument(invalid),
    })?;
    let dict = PyDict::new(py);
    dict.set_item("epsilon", result.epsilon)?;
    dict.set_item("force_closure", result.force_closure)?;
    dict.set_item("rank", result.rank)?;
    dict.set_item("wrench_count", result.wrench_count)?;
    dict.set_item("min_signed_distance", result.min_signed_distance)?;
    dict.set_item("volume", result.hull.map(|hull| hull.volume))?;
    dict.set_item("facet_count", result.hull.map(|hull| hull.facet_count))?;
    dict.set_item("path", format!("{:?}", result.path).to_lowercase())?;
    Ok(dict)
}

//! `Learner`: the grasp learner over an evaluator from demonstrations (docs/design.md, "The
//! learner"), options as keyword arguments, runs that release the GIL and report progress.

use std::ops::ControlFlow;
use std::sync::{Arc, Mutex};

use graspmc::evaluate::GraspEvaluator;
use graspmc::learner::{
    Bias, ChainStarts, Learner as CoreLearner, LearnerError, LearnerOptions, LearnerStats, RegionCovariances,
    RunEnd, SearchPhase,
};
use graspmc::sampler::MoveCounts;
use numpy::IntoPyArray;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    call_error, clear_callback_error, float_array, invalid_argument, library_error, poses_array, read_poses,
    read_square_matrices, take_callback_error,
};
use crate::evaluator::{Evaluator, counts_dict, progress_says_stop};
use crate::options::Keywords;

/// The grasp learner: one chain on grasp poses whose target is ε (the paper's parameters by
/// default). Used by one thread at a time; runs release the GIL.
#[pyclass(module = "graspmc", frozen)]
pub struct Learner {
    inner: Mutex<CoreLearner>,
    /// The evaluator, for `Learner.evaluator`.
    evaluator: Py<Evaluator>,
}

/// The learner options of `options`, starting from the paper's (or the random walk's).
fn learner_options(options: Option<&Bound<'_, PyDict>>) -> PyResult<LearnerOptions> {
    let mut keywords = Keywords::new("learner", options)?;
    let algorithm = keywords.take::<String>("algorithm")?;
    let mut settings = match algorithm.as_deref() {
        None | Some("kameleon") => LearnerOptions::paper(),
        Some("random_walk") => LearnerOptions::random_walk(),
        Some("default") => LearnerOptions::default(),
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "learner option `algorithm` is `{other}`; it must be `kameleon`, `random_walk` or `default`"
            )));
        }
    };
    if let Some(chains) = keywords.take::<String>("chains")? {
        settings.chains = match chains.as_str() {
            "best" => ChainStarts::Best,
            "each_valid_demonstration" => ChainStarts::EachValidDemonstration,
            other => {
                return Err(PyValueError::new_err(format!(
                    "learner option `chains` is `{other}`; it must be `best` or `each_valid_demonstration`"
                )));
            }
        };
    }
    let exploration = &mut settings.exploration;
    keywords.set("exploration_proposals", &mut exploration.proposals_per_iteration)?;
    keywords.set("exploration_position_step", &mut exploration.steps.position)?;
    keywords.set("exploration_rotation_step", &mut exploration.steps.rotation)?;
    keywords.set(
        "exploration_neighbour_distance",
        &mut exploration.neighbour_distance,
    )?;
    keywords.set("exploration_neighbour_angle", &mut exploration.neighbour_angle)?;
    keywords.set("exploration_tournament", &mut exploration.tournament)?;
    keywords.set("exploration_candidates", &mut exploration.candidates)?;
    keywords.set(
        "exploration_relative_probability",
        &mut exploration.relative_probability,
    )?;
    if let Some(bias) = keywords.take::<String>("bias")? {
        settings.sketch.bias = *Bias::ALL.iter().find(|b| b.name() == bias).ok_or_else(|| {
            PyValueError::new_err(format!(
                "learner option `bias` is `{bias}`; it must be `impartial`, `weak` or `strong`"
            ))
        })?;
    }
    keywords.set("sketch_size", &mut settings.sketch.size)?;
    keywords.set("strong_valid", &mut settings.sketch.strong_valid)?;
    keywords.set("sketch_max_evaluations", &mut settings.sketch.max_evaluations)?;
    keywords.set("sketch_seed", &mut settings.sketch.seed)?;
    keywords.set("sketch_position_step", &mut settings.sketch.steps.position)?;
    keywords.set("sketch_rotation_step", &mut settings.sketch.steps.rotation)?;
    keywords.set("translation_weight", &mut settings.translation_weight)?;
    keywords.set("kernel_length_unit", &mut settings.kernel_length_unit)?;
    settings.kernel_width = keywords.take("kernel_width")?;
    keywords.set("burn_in", &mut settings.burn_in)?;
    keywords.set("subsample_size", &mut settings.subsample_size)?;
    keywords.set("scale", &mut settings.scale)?;
    keywords.set("learn_scale", &mut settings.learn_scale)?;
    keywords.set("position_noise", &mut settings.position_noise)?;
    keywords.set("rotation_noise", &mut settings.rotation_noise)?;
    keywords.set("walk_position_step", &mut settings.walk.position)?;
    keywords.set("walk_rotation_step", &mut settings.walk.rotation)?;
    keywords.set("dart_probability", &mut settings.dart_probability)?;
    keywords.set("dart_radius", &mut settings.dart_radius)?;
    if let Some(covariances) = keywords.take::<Bound<'_, PyAny>>("region_covariances")? {
        settings.region_covariances = RegionCovariances::Given(read_square_matrices(
            &covariances,
            "learner",
            "region_covariances",
            None,
            6,
        )?);
    }
    keywords.set("seed", &mut settings.seed)?;
    keywords.finish()?;
    Ok(settings)
}

/// A learner error as an exception: an option or demonstration refused is an
/// `InvalidArgument`; an exception a callback raised comes out as itself.
fn learner_error(error: LearnerError) -> PyErr {
    match error {
        LearnerError::InvalidOption(_) | LearnerError::InvalidDemonstrations(_) => invalid_argument(error),
        other => call_error(library_error(other)),
    }
}

fn moves_dict<'py>(py: Python<'py>, moves: &MoveCounts) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("iterations", moves.iterations)?;
    dict.set_item("local_proposals", moves.local_proposals)?;
    dict.set_item("local_accepted", moves.local_accepted)?;
    dict.set_item("darts_attempted", moves.darts_attempted)?;
    dict.set_item("darts_accepted", moves.darts_accepted)?;
    dict.set_item("darts_outside_regions", moves.darts_outside_regions)?;
    Ok(dict)
}

/// The name Python gives a learner's phase.
fn phase_name(phase: SearchPhase) -> &'static str {
    match phase {
        SearchPhase::Sketch => "sketch",
        SearchPhase::BurnIn => "burn_in",
        SearchPhase::Sampling => "sampling",
        SearchPhase::Exploration => "exploration",
    }
}

fn stats_dict<'py>(py: Python<'py>, stats: &LearnerStats) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item("burn_in", moves_dict(py, &stats.sampler.burn_in)?)?;
    dict.set_item("sampling", moves_dict(py, &stats.sampler.sampling)?)?;
    dict.set_item("target_evaluations", stats.sampler.target_evaluations)?;
    dict.set_item("evaluations", counts_dict(py, &stats.evaluations)?)?;
    dict.set_item("elapsed_seconds", stats.elapsed.as_secs_f64())?;
    dict.set_item("evaluating_seconds", stats.evaluating_time.as_secs_f64())?;
    dict.set_item("valid_demonstrations", stats.valid_demonstrations)?;
    dict.set_item("sketch_points", stats.sketch_points)?;
    dict.set_item("sketch_valid", stats.sketch_valid)?;
    dict.set_item("sketch_evaluations", counts_dict(py, &stats.sketch_evaluations)?)?;
    dict.set_item("sketch_elapsed_seconds", stats.sketch_elapsed.as_secs_f64())?;
    dict.set_item(
        "sketch_evaluating_seconds",
        stats.sketch_evaluating_time.as_secs_f64(),
    )?;
    dict.set_item("distinct_grasps", stats.distinct_grasps)?;
    dict.set_item("found_grasps", stats.found_grasps)?;
    dict.set_item("evaluations_spent", stats.evaluations_spent)?;
    dict.set_item("demonstration_evaluations", stats.demonstration_evaluations)?;
    dict.set_item("grasp_spread", stats.grasp_spread)?;
    dict.set_item("kernel_width", stats.kernel_width)?;
    dict.set_item("scale", stats.scale)?;
    Ok(dict)
}

impl Learner {
    /// The learner, locked; only ever called without the GIL, so that a thread waiting here
    /// never holds the GIL another thread's callback needs.
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, CoreLearner>> {
        self.inner
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the learner panicked earlier and is unusable"))
    }
}

#[pymethods]
impl Learner {
    /// A learner over `evaluator` from `demonstrations` (N, 7). Options (keywords; the paper's
    /// defaults when absent): algorithm ("kameleon", "random_walk", or "default": graspmc's
    /// default learner, chains at every valid demonstration and an exploration beside them),
    /// chains ("best" or "each_valid_demonstration"), exploration_proposals (0: none),
    /// exploration_position_step, exploration_rotation_step, exploration_neighbour_distance,
    /// exploration_neighbour_angle, exploration_tournament, exploration_candidates,
    /// exploration_relative_probability, bias ("impartial",
    /// "weak", "strong"), sketch_size, strong_valid, sketch_max_evaluations, sketch_seed,
    /// sketch_position_step, sketch_rotation_step, translation_weight, kernel_length_unit,
    /// kernel_width, burn_in, subsample_size, scale, learn_scale, position_noise,
    /// rotation_noise, walk_position_step, walk_rotation_step, dart_probability, dart_radius,
    /// region_covariances (N, 6, 6), seed. Draws the rough sketch (the GIL released).
    #[new]
    #[pyo3(signature = (evaluator, demonstrations, **options))]
    fn new(
        py: Python<'_>,
        evaluator: Py<Evaluator>,
        demonstrations: &Bound<'_, PyAny>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let (demonstrations, _) = read_poses(demonstrations, "demonstrations")?;
        let settings = learner_options(options)?;
        let core: Arc<dyn GraspEvaluator> = Arc::clone(&evaluator.get().inner);
        let learner = py.detach(|| CoreLearner::new(core, &demonstrations, &settings, None));
        let learner = learner.map_err(learner_error)?;
        clear_callback_error();
        Ok(Self {
            inner: Mutex::new(learner),
            evaluator,
        })
    }

    /// Runs the burn-in if it has not run yet, then `iterations` post-burn-in iterations.
    /// `progress(burn_in_done=, burn_in=, samples_done=, samples_planned=, distinct_grasps=)`
    /// is called after every iteration; returning True stops the run ("cancelled"), as does
    /// Ctrl-C (KeyboardInterrupt). Gives "completed" or "cancelled". The GIL is released; an
    /// exception a callback raised comes out of this call, and the chain so far stands.
    #[pyo3(signature = (iterations=graspmc::learner::DEFAULT_ITERATIONS, progress=None))]
    fn run(&self, py: Python<'_>, iterations: usize, progress: Option<Py<PyAny>>) -> PyResult<&'static str> {
        let ran = py.detach(|| {
            let mut learner = self.lock()?;
            Ok::<_, PyErr>(learner.run(iterations, |report| {
                let stop = match &progress {
                    Some(callback) => progress_says_stop(callback, |d| {
                        d.set_item("burn_in_done", report.burn_in_done)?;
                        d.set_item("burn_in", report.burn_in)?;
                        d.set_item("samples_done", report.samples_done)?;
                        d.set_item("samples_planned", report.samples_planned)?;
                        d.set_item("distinct_grasps", report.distinct_grasps)
                    }),
                    None => Python::attach(|py| match py.check_signals() {
                        Ok(()) => false,
                        Err(error) => {
                            crate::convert::keep_callback_error(error);
                            true
                        }
                    }),
                };
                if stop {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            }))
        })?;
        match ran.map_err(learner_error)? {
            RunEnd::Completed => Ok("completed"),
            RunEnd::Cancelled => match take_callback_error() {
                Some(error) => Err(error),
                None => Ok("cancelled"),
            },
        }
    }

    /// The learned grasps (distinct valid states of the post-burn-in chain) as a dict of
    /// arrays: poses (G, 7), qualities (G,), visits (G,) and first_iterations (G,).
    fn grasps<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let grasps = py.detach(|| self.lock().map(|learner| learner.grasps().to_vec()))?;
        let dict = PyDict::new(py);
        dict.set_item("poses", poses_array(py, grasps.iter().map(|g| g.pose)))?;
        dict.set_item(
            "qualities",
            float_array(py, grasps.iter().map(|g| g.quality).collect()),
        )?;
        let visits: Vec<u64> = grasps.iter().map(|g| g.visits).collect();
        dict.set_item("visits", visits.into_pyarray(py))?;
        let first: Vec<u64> = grasps.iter().map(|g| g.first_iteration).collect();
        dict.set_item("first_iterations", first.into_pyarray(py))?;
        Ok(dict)
    }

    /// Every distinct valid grasp the learner evaluated (the sketch's walk, burn-in and the
    /// chain's proposals, accepted or not; never the demonstrations), in the order first
    /// evaluated, as a dict of arrays: poses (F, 7), qualities (F,), evaluations (F,: how many
    /// evaluations had been spent when it was first evaluated, from 1) and phases (a list of
    /// "sketch", "burn_in" or "sampling").
    fn found<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let found = py.detach(|| self.lock().map(|learner| learner.found().to_vec()))?;
        let dict = PyDict::new(py);
        dict.set_item("poses", poses_array(py, found.iter().map(|g| g.pose)))?;
        dict.set_item(
            "qualities",
            float_array(py, found.iter().map(|g| g.quality).collect()),
        )?;
        let evaluations: Vec<u64> = found.iter().map(|g| g.evaluation).collect();
        dict.set_item("evaluations", evaluations.into_pyarray(py))?;
        let phases: Vec<&str> = found.iter().map(|g| phase_name(g.phase)).collect();
        dict.set_item("phases", phases)?;
        Ok(dict)
    }

    /// The post-burn-in chain: a dict of poses (C, 7) and qualities (C,), one state per
    /// iteration.
    fn chain<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let chain = py.detach(|| self.lock().map(|learner| learner.chain().to_vec()))?;
        let dict = PyDict::new(py);
        dict.set_item("poses", poses_array(py, chain.iter().map(|s| s.pose)))?;
        dict.set_item(
            "qualities",
            float_array(py, chain.iter().map(|s| s.quality).collect()),
        )?;
        Ok(dict)
    }

    /// What the learner did and found so far, as a dict.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let stats = py.detach(|| self.lock().map(|learner| learner.stats()))?;
        stats_dict(py, &stats)
    }

    /// The evaluator the learner runs on.
    #[getter]
    fn evaluator(&self, py: Python<'_>) -> Py<Evaluator> {
        self.evaluator.clone_ref(py)
    }
}

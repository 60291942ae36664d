//! `Sampler`: the generic MCMC chain over R^d with a Python log density (docs/design.md,
//! "Samplers"), as `gmc_sampler` is in C.

use std::fmt;
use std::sync::Mutex;

use graspmc::kernel::{GaussianKernel, Kernel};
use graspmc::sampler::{
    DartingParams, EuclideanSampler, GaussianRandomWalk, KameleonParams, LocalAlgorithm, LogDensity,
    SamplerError, SamplerParams, default_scale,
};
use graspmc::space::{EuclideanSpace, StateSpace};
use nalgebra::DVector;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{
    FloatArray, call_error, clear_callback_error, float_array, invalid_argument, keep_callback_error,
    library_error, read_square_matrices,
};
use crate::options::Keywords;

/// A log density computed by a Python function of a `(d,)` array.
struct PythonLogDensity {
    function: Py<PyAny>,
}

/// The exception a log density raised (kept for the call that ran it), as the library sees it.
#[derive(Debug)]
struct LogDensityRaised(String);

impl fmt::Display for LogDensityRaised {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the log density {}", self.0)
    }
}

impl LogDensity<DVector<f64>> for PythonLogDensity {
    type Aux = ();
    type Error = LogDensityRaised;

    fn log_density(&self, x: &DVector<f64>) -> Result<(f64, ()), LogDensityRaised> {
        Python::attach(|py| {
            let point = float_array(py, x.as_slice().to_vec());
            self.function
                .call1(py, (point,))
                .and_then(|value| value.extract::<f64>(py))
        })
        .map(|value| (value, ()))
        .map_err(|error| LogDensityRaised(keep_callback_error(error)))
    }
}

/// An MCMC chain over R^d targeting a Python log density. Used by one thread at a time; runs
/// release the GIL.
#[pyclass(module = "graspmc", frozen)]
pub struct Sampler {
    inner: Mutex<EuclideanSampler<PythonLogDensity>>,
}

/// The parameters of `options` for a chain in `dim` dimensions (the C API's defaults).
fn sampler_params(
    dim: usize,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<SamplerParams<DVector<f64>, GaussianKernel, GaussianRandomWalk>> {
    let mut keywords = Keywords::new("sampler", options)?;
    let algorithm: String = keywords.take("algorithm")?.unwrap_or_else(|| "kameleon".into());
    let scale: f64 = keywords
        .take("proposal_scale")?
        .unwrap_or_else(|| default_scale(dim));
    let noise: f64 = keywords.take("noise")?.unwrap_or(0.1);
    let mut kameleon = KameleonParams {
        scale,
        ..KameleonParams::euclidean(dim, noise)
    };
    keywords.set("subsample_size", &mut kameleon.subsample_size)?;
    keywords.set("learn_scale", &mut kameleon.learn_scale)?;
    let kernel_width: Option<f64> = keywords.take("kernel_width")?;
    let local = match algorithm.as_str() {
        "random_walk" => {
            LocalAlgorithm::RandomWalk(GaussianRandomWalk::isotropic(dim, scale).map_err(invalid_argument)?)
        }
        "kameleon" => {
            kameleon.median_heuristic = kernel_width.is_none();
            LocalAlgorithm::Kameleon {
                kernel: GaussianKernel::new(kernel_width.unwrap_or(1.0)),
                params: kameleon,
            }
        }
        other => {
            return Err(PyValueError::new_err(format!(
                "sampler option `algorithm` is `{other}`; it must be `kameleon` or `random_walk`"
            )));
        }
    };
    let mut params = SamplerParams::new(local);
    keywords.set("burn_in", &mut params.burn_in)?;
    keywords.set("seed", &mut params.seed)?;
    let probability: f64 = keywords.take("dart_probability")?.unwrap_or(0.0);
    let modes = keywords.take::<Bound<'_, PyAny>>("dart_modes")?;
    let covariances = keywords.take::<Bound<'_, PyAny>>("dart_covariances")?;
    let radius: Option<f64> = keywords.take("dart_radius")?;
    keywords.finish()?;
    if probability != 0.0 {
        let modes = match modes {
            Some(modes) => FloatArray::rows(&modes, "dart_modes", dim, false)?
                .0
                .finite("dart_modes")?,
            None => {
                return Err(PyValueError::new_err(
                    "darting (dart_probability > 0) needs `dart_modes`, (M, d)",
                ));
            }
        };
        let modes: Vec<DVector<f64>> = modes.chunks().map(DVector::from_column_slice).collect();
        let covariances = covariances
            .map(|value| read_square_matrices(&value, "sampler", "dart_covariances", Some(modes.len()), dim))
            .transpose()?;
        let defaults = DartingParams::new(modes);
        params.darting = Some(DartingParams {
            covariances,
            radius: radius.unwrap_or(defaults.radius),
            probability,
            ..defaults
        });
    }
    Ok(params)
}

/// A sampler error as an exception: a parameter refused is an `InvalidArgument`; an
/// exception the log density raised comes out as itself.
fn sampler_error(error: SamplerError<LogDensityRaised>) -> PyErr {
    match error {
        SamplerError::InvalidParameter(_) => invalid_argument(error),
        other => call_error(library_error(other)),
    }
}

#[pymethods]
impl Sampler {
    /// A chain at `start` (d,) targeting `log_density(x) -> float` (up to a constant; -inf
    /// outside the support). Options (keywords; the C API's defaults when absent): algorithm
    /// ("kameleon" or "random_walk"), seed, burn_in (100), proposal_scale (ν or σ; 2.38/√d),
    /// noise (γ, 0.1), subsample_size (100), kernel_width (None: the median heuristic),
    /// learn_scale (False), dart_probability (0), dart_radius (0.7), dart_modes (M, d),
    /// dart_covariances (M, d, d; None: estimated during burn-in).
    #[new]
    #[pyo3(signature = (log_density, start, **options))]
    fn new(
        py: Python<'_>,
        log_density: Py<PyAny>,
        start: &Bound<'_, PyAny>,
        options: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let start = FloatArray::read(start, "start")?;
        if start.shape.len() != 1 || start.shape[0] == 0 {
            return Err(PyValueError::new_err(format!(
                "argument `start` must have shape (d,) with d >= 1, not {:?}",
                start.shape
            )));
        }
        let start = DVector::from_vec(start.finite("start")?.values);
        let params = sampler_params(start.len(), options)?;
        let target = PythonLogDensity {
            function: log_density,
        };
        let sampler =
            py.detach(|| EuclideanSampler::new(EuclideanSpace::new(start.len()), target, start, params));
        let sampler = sampler.map_err(sampler_error)?;
        clear_callback_error();
        Ok(Self {
            inner: Mutex::new(sampler),
        })
    }

    /// Runs the burn-in if it has not run yet, then `iterations` iterations; gives their
    /// states, (iterations, d). Later calls continue the chain. The GIL is released; an
    /// exception the log density raised comes out of this call, and the chain stays at its
    /// last completed state.
    fn run<'py>(&self, py: Python<'py>, iterations: usize) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let (samples, dim) = py.detach(|| {
            let mut sampler = self.lock()?;
            let dim = sampler.space().dimension();
            let mut samples = Vec::with_capacity(iterations.saturating_mul(dim));
            let ran = sampler.run(iterations, |x| samples.extend_from_slice(x.as_slice()));
            ran.map_err(sampler_error)?;
            Ok::<_, PyErr>((samples, dim))
        })?;
        clear_callback_error();
        let samples = Array2::from_shape_vec((samples.len() / dim, dim), samples)
            .expect("each sample holds dim values");
        Ok(samples.into_pyarray(py))
    }

    /// What the chain has done, as a dict (the move counts are those after burn-in).
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let (stats, scale, width) = py.detach(|| {
            let sampler = self.lock()?;
            let kameleon = sampler.kameleon();
            Ok::<_, PyErr>((
                *sampler.stats(),
                kameleon.map(|k| k.scale()),
                kameleon.map(|k| k.kernel().width()),
            ))
        })?;
        let dict = PyDict::new(py);
        dict.set_item("burn_in_iterations", stats.burn_in.iterations)?;
        dict.set_item("iterations", stats.sampling.iterations)?;
        dict.set_item("local_proposals", stats.sampling.local_proposals)?;
        dict.set_item("local_accepted", stats.sampling.local_accepted)?;
        dict.set_item("darts_attempted", stats.sampling.darts_attempted)?;
        dict.set_item("darts_accepted", stats.sampling.darts_accepted)?;
        dict.set_item("darts_outside_regions", stats.sampling.darts_outside_regions)?;
        dict.set_item("target_evaluations", stats.target_evaluations)?;
        dict.set_item("elapsed_seconds", stats.elapsed.as_secs_f64())?;
        dict.set_item("proposal_scale", scale)?;
        dict.set_item("kernel_width", width)?;
        Ok(dict)
    }
}

impl Sampler {
    /// The chain, locked; only ever called without the GIL (as `Learner::lock`).
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, EuclideanSampler<PythonLogDensity>>> {
        self.inner
            .lock()
            .map_err(|_| PyRuntimeError::new_err("the sampler panicked earlier and is unusable"))
    }
}

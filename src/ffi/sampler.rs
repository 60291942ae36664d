//! `gmc_sampler`: an MCMC chain over R^d with a log-density callback (docs/design.md,
//! "Samplers" and "The C ABI").

use std::ffi::c_void;
use std::mem::size_of;

use nalgebra::{DMatrix, DVector};

use super::callback::{CallbackFailed, CallbackLogDensity, Finalizer, LogDensityFn};
use super::error::FfiError;
use super::gmc_status;
use super::handle::{self, Exclusive};
use super::pointer::{Output, first_layout_size, read_options, read_sized, read_slice, write_sized};
use super::sized_output::SizedOutput;
use crate::kernel::{GaussianKernel, Kernel};
use crate::sampler::{
    DEFAULT_BURN_IN, DEFAULT_DART_RADIUS, DEFAULT_SUBSAMPLE_SIZE, DartingParams, EuclideanSampler,
    GaussianRandomWalk, KameleonParams, LocalAlgorithm, SamplerError, SamplerParams, StepError,
    default_scale,
};
use crate::space::{EuclideanSpace, StateSpace};

/// `gmc_sampler_options.algorithm`: random-walk Metropolis–Hastings, `N(x, σ² I)` steps with
/// `σ = proposal_scale`.
pub const GMC_ALGORITHM_RANDOM_WALK: u32 = 0;
/// `gmc_sampler_options.algorithm`: MCMC Kameleon (the default).
pub const GMC_ALGORITHM_KAMELEON: u32 = 1;

/// The error for an `options.algorithm` that is neither `GMC_ALGORITHM_*` value, of the
/// sampler's options or the learner's.
pub(crate) fn unknown_algorithm(value: u32) -> FfiError {
    FfiError::invalid_argument(
        "options.algorithm",
        format!(
            "unknown value {value} (GMC_ALGORITHM_RANDOM_WALK = {GMC_ALGORITHM_RANDOM_WALK}, \
             GMC_ALGORITHM_KAMELEON = {GMC_ALGORITHM_KAMELEON})"
        ),
    )
}

/// The noise γ of `gmc_sampler_options_default`.
const DEFAULT_NOISE: f64 = 0.1;

/// A log density over R^d computed by the caller, copied by `gmc_sampler_new_euclidean`.
///
/// `evaluate(user_data, x, dim, log_density)` writes `log π(x)` (up to a constant) to
/// `*log_density` and returns 0; `-INFINITY` marks a point outside the support. A nonzero
/// return, or a NaN or `+INFINITY` value, stops the run with `GMC_STATUS_CALLBACK_FAILED`.
/// `x` (`dim` doubles) and `log_density` are valid during the call only. `destroy` (may be
/// NULL) is called with `user_data` exactly once, by `gmc_sampler_free`; not if
/// `gmc_sampler_new_euclidean` fails, when `user_data` stays the caller's. Both are called only
/// on the thread that is calling the sampler, one call at a time, never re-entrantly; they must
/// not call functions on the same sampler, and C++ must not throw out of them.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_log_density {
    /// `sizeof(gmc_log_density)`.
    pub struct_size: u32,
    /// Passed to `evaluate` and `destroy`; graspmc never reads it.
    pub user_data: *mut c_void,
    /// The log density; not NULL.
    pub evaluate: Option<
        unsafe extern "C" fn(user_data: *mut c_void, x: *const f64, dim: usize, log_density: *mut f64) -> i32,
    >,
    /// Releases `user_data`; may be NULL.
    pub destroy: Option<unsafe extern "C" fn(user_data: *mut c_void)>,
}

/// How `gmc_sampler_new_euclidean` sets up a chain; fill it with `gmc_sampler_options_default`.
///
/// The combined kernel takes, in each iteration, with probability `dart_probability` a dart
/// between regions around `dart_modes`, else a local step of `algorithm`. The first
/// `gmc_sampler_run` runs `burn_in` iterations first: Kameleon redraws its subsample (from the
/// chain's history) before each of them and learns `proposal_scale` if `learn_scale`; dart
/// covariances that were not given are estimated (first half local steps only, second half
/// with provisional regions from a shared estimate). After burn-in all is frozen.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_sampler_options {
    /// `sizeof(gmc_sampler_options)`.
    pub struct_size: u32,
    /// `GMC_ALGORITHM_KAMELEON` (default) or `GMC_ALGORITHM_RANDOM_WALK`.
    pub algorithm: u32,
    /// Seed of the chain's generator: equal seeds and options give equal chains (default 0).
    pub seed: u64,
    /// Burn-in iterations (default 100).
    pub burn_in: usize,
    /// Kameleon: ν, the scale of the kernel term; random walk: σ, the step size.
    /// `<= 0`: `2.38 / sqrt(dim)` (default 0).
    pub proposal_scale: f64,
    /// Kameleon: γ > 0, the standard deviation of the isotropic term `γ² I` (default 0.1).
    pub noise: f64,
    /// Kameleon: `n >= 1`, the subsample size (default 100).
    pub subsample: usize,
    /// Kameleon: the Gaussian kernel's width σ; `<= 0` for the median heuristic over the
    /// subsample (default 0).
    pub kernel_width: f64,
    /// Kameleon: learn ν during burn-in towards an acceptance rate of 0.234 (default false).
    pub learn_scale: bool,
    /// `P_check` in `[0, 1]`, the probability of a dart per iteration; 0 = no darting
    /// (default).
    pub dart_probability: f64,
    /// ω > 0, the dart regions' radius in standard deviations (default 0.7).
    pub dart_radius: f64,
    /// `dart_mode_count × dim` doubles, row-major: the modes the regions are centred on.
    pub dart_modes: *const f64,
    /// The number of modes (>= 1 when darting).
    pub dart_mode_count: usize,
    /// `dart_mode_count × dim × dim` doubles (one row-major symmetric positive-definite
    /// covariance per mode), or NULL: estimated during burn-in, which must then be >= 2.
    pub dart_covariances: *const f64,
}

/// What a sampler has done, written by `gmc_sampler_run`; set `struct_size` to
/// `sizeof(gmc_sampler_stats)` before the call.
///
/// The move counts are those after burn-in.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gmc_sampler_stats {
    /// Set by the caller: `sizeof(gmc_sampler_stats)`.
    pub struct_size: u32,
    /// Burn-in iterations done.
    pub burn_in_iterations: u64,
    /// Iterations done after burn-in, over all runs (one sample each).
    pub iterations: u64,
    /// Samples written to `samples` by the last `gmc_sampler_run`.
    pub run_iterations: u64,
    /// Local (random-walk or Kameleon) steps proposed.
    pub local_proposals: u64,
    /// Local steps accepted.
    pub local_accepted: u64,
    /// Darts tried, including those from a state in no region.
    pub darts_attempted: u64,
    /// Darts accepted.
    pub darts_accepted: u64,
    /// Darts tried from a state in no region (rejected moves).
    pub darts_outside_regions: u64,
    /// Log-density evaluations, burn-in and the start point included.
    pub target_evaluations: u64,
    /// Seconds spent in `gmc_sampler_new_euclidean` and `gmc_sampler_run`.
    pub elapsed_seconds: f64,
    /// ν (Kameleon, learnt or given) or σ (random walk) in use.
    pub proposal_scale: f64,
    /// The Kameleon kernel width in use; 0 for the random walk.
    pub kernel_width: f64,
}

/// An MCMC chain over R^d (opaque). Made by `gmc_sampler_new_euclidean`, released by
/// `gmc_sampler_free`; used by one thread at a time.
pub struct gmc_sampler {
    inner: Exclusive<CSampler>,
    /// Declared after `inner`, so `destroy` runs after the sampler is gone.
    _finalizer: Finalizer,
}

struct CSampler {
    sampler: EuclideanSampler<CallbackLogDensity>,
    /// ν or σ, for the stats.
    proposal_scale: f64,
}

/// The minimum `struct_size` of `gmc_sampler_options` (its only layout so far).
const OPTIONS_MINIMUM_SIZE: usize = first_layout_size!(gmc_sampler_options, dart_covariances);
/// The minimum `struct_size` of `gmc_log_density` (its only layout so far).
const LOG_DENSITY_MINIMUM_SIZE: usize = first_layout_size!(gmc_log_density, destroy);
/// The minimum `struct_size` of `gmc_sampler_stats` (its only layout so far).
const STATS_MINIMUM_SIZE: usize = first_layout_size!(gmc_sampler_stats, kernel_width);

impl Default for gmc_sampler_options {
    fn default() -> Self {
        Self {
            struct_size: size_of::<Self>() as u32,
            algorithm: GMC_ALGORITHM_KAMELEON,
            seed: 0,
            burn_in: DEFAULT_BURN_IN,
            proposal_scale: 0.0,
            noise: DEFAULT_NOISE,
            subsample: DEFAULT_SUBSAMPLE_SIZE,
            kernel_width: 0.0,
            learn_scale: false,
            dart_probability: 0.0,
            dart_radius: DEFAULT_DART_RADIUS,
            dart_modes: std::ptr::null(),
            dart_mode_count: 0,
            dart_covariances: std::ptr::null(),
        }
    }
}

/// Fills `*out` with the defaults (see `gmc_sampler_options`), `struct_size` included.
///
/// `size` is the caller's `sizeof(gmc_sampler_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_sampler_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `out`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `out` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_sampler_options_default_sized(
    out: *mut gmc_sampler_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                out,
                gmc_sampler_options::default(),
                size,
                OPTIONS_MINIMUM_SIZE,
                "out",
            )
        }
    })
}

/// Creates a chain over R^`dim` at `start` targeting the log density `target`; `options` may be
/// NULL for the defaults. Evaluates `target` once, at `start`.
///
/// `start` (`dim` doubles), `target`, `options` and the arrays it points to are read during
/// the call only: the callback struct is copied. On success `*out` owns the chain until
/// `gmc_sampler_free`, which calls `target->destroy` once.
///
/// Fails with `GMC_STATUS_NULL_POINTER` (`start`, `target`, `target.evaluate`, `out`, or the
/// mode array when darting), `GMC_STATUS_INVALID_ARGUMENT` (`dim` 0, a NaN or infinite `start`
/// component, a struct_size below the first version's, an unknown `algorithm`, an option out
/// of its domain; the message names the field) or `GMC_STATUS_CALLBACK_FAILED` (the callback
/// failed at `start`). On failure `*out` is not written and `destroy` is not called.
///
/// # Safety
/// Each pointer is NULL or valid as described; the callbacks honour `gmc_log_density`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_sampler_new_euclidean(
    dim: usize,
    start: *const f64,
    target: *const gmc_log_density,
    options: *const gmc_sampler_options,
    out: *mut *mut gmc_sampler,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        if dim == 0 {
            return Err(FfiError::invalid_argument("dim", "must be at least 1"));
        }
        // SAFETY: per the function's contract.
        let start = unsafe { read_finite(start, dim, "start") }?;
        // SAFETY: per the function's contract.
        let callback = unsafe {
            read_sized(
                target,
                gmc_log_density {
                    struct_size: 0,
                    user_data: std::ptr::null_mut(),
                    evaluate: None,
                    destroy: None,
                },
                LOG_DENSITY_MINIMUM_SIZE,
                "target",
            )
        }?;
        let evaluate: LogDensityFn = callback
            .evaluate
            .ok_or_else(|| FfiError::null_pointer("target.evaluate"))?;
        // SAFETY: per the contract.
        let options = unsafe { read_options(options, OPTIONS_MINIMUM_SIZE) }?;
        // SAFETY: per the function's contract, the option arrays are valid as documented.
        let (params, proposal_scale) = unsafe { sampler_params(dim, &options) }?;
        let sampler = EuclideanSampler::new(
            EuclideanSpace::new(dim),
            CallbackLogDensity::new(evaluate, callback.user_data),
            start,
            params,
        )
        .map_err(ffi_error)?;
        let handle = handle::into_raw(gmc_sampler {
            inner: Exclusive::new(CSampler {
                sampler,
                proposal_scale,
            }),
            _finalizer: Finalizer::new(callback.destroy, callback.user_data),
        });
        // SAFETY: per the function's contract.
        unsafe { out.write(handle) };
        Ok(())
    })
}

/// Runs the chain: the burn-in first if it has not run yet, then `iterations` iterations,
/// writing the state after each to `samples[k * dim ..]` (`iterations × dim` doubles,
/// row-major) unless `samples` is NULL, and the statistics to `*stats` unless it is NULL.
/// Later calls continue the chain.
///
/// Fails with `GMC_STATUS_NULL_POINTER` (`sampler`), `GMC_STATUS_INVALID_ARGUMENT` (a `stats`
/// struct_size below the first version's, `iterations × dim` overflowing), before any work;
/// `GMC_STATUS_CALLBACK_FAILED` when the callback returned nonzero, NaN or `+INFINITY` (the
/// message gives the code or value and the iteration) or `GMC_STATUS_NUMERICAL_ERROR` (the
/// dart covariances could not be estimated); `GMC_STATUS_PANIC` for a poisoned sampler. After
/// a CALLBACK_FAILED or NUMERICAL_ERROR, as after success, `samples` holds the samples of the
/// iterations completed and `*stats` is written: `stats->run_iterations` says how many there
/// are. The chain stays at its last completed state, and a later call retries from there.
///
/// # Safety
/// `sampler` is NULL or a live sampler used by this thread alone; `samples` is NULL or valid for
/// `iterations × dim` doubles; `stats` is NULL or valid for its `struct_size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_sampler_run(
    sampler: *mut gmc_sampler,
    iterations: usize,
    samples: *mut f64,
    stats: *mut gmc_sampler_stats,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the function's contract.
        let handle = unsafe { handle::borrow_mut(sampler, "sampler") }?;
        // SAFETY: per the function's contract.
        let stats = unsafe { SizedOutput::new(stats, STATS_MINIMUM_SIZE, "stats") }?;
        handle.inner.with_mut("sampler", |inner| {
            let dim = inner.sampler.space().dimension();
            let length = iterations.checked_mul(dim).ok_or_else(|| {
                FfiError::invalid_argument("iterations", "iterations × dim overflows size_t")
            })?;
            let mut buffer = (!samples.is_null()).then(|| {
                // SAFETY: per the function's contract, `samples` holds `length` doubles.
                unsafe { std::slice::from_raw_parts_mut(samples, length) }
            });
            let mut written = 0usize;
            let result = inner.sampler.run(iterations, |x| {
                if let Some(buffer) = buffer.as_deref_mut() {
                    buffer[written * dim..(written + 1) * dim].copy_from_slice(x.as_slice());
                }
                written += 1;
            });
            if let Some(stats) = &stats {
                stats.write(&inner.stats(written));
            }
            result.map_err(ffi_error)
        })
    })
}

/// Frees a sampler and calls its callback's `destroy`; NULL is fine, a poisoned sampler is
/// freed too. Must not be called twice for one sampler.
///
/// # Safety
/// `sampler` is NULL or a live sampler not used by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gmc_sampler_free(sampler: *mut gmc_sampler) {
    ffi_guard!((), {
        // SAFETY: per the function's contract.
        unsafe { handle::free(sampler) }
    })
}

impl CSampler {
    fn stats(&self, run_iterations: usize) -> gmc_sampler_stats {
        let stats = self.sampler.stats();
        let kameleon = self.sampler.kameleon();
        gmc_sampler_stats {
            struct_size: size_of::<gmc_sampler_stats>() as u32,
            burn_in_iterations: stats.burn_in.iterations,
            iterations: stats.sampling.iterations,
            run_iterations: run_iterations as u64,
            local_proposals: stats.sampling.local_proposals,
            local_accepted: stats.sampling.local_accepted,
            darts_attempted: stats.sampling.darts_attempted,
            darts_accepted: stats.sampling.darts_accepted,
            darts_outside_regions: stats.sampling.darts_outside_regions,
            target_evaluations: stats.target_evaluations,
            elapsed_seconds: stats.elapsed.as_secs_f64(),
            proposal_scale: kameleon.map_or(self.proposal_scale, |k| k.scale()),
            kernel_width: kameleon.map_or(0.0, |k| k.kernel().width()),
        }
    }
}

/// The parameters of the C API's sampler.
type EuclideanParams = SamplerParams<DVector<f64>, GaussianKernel, GaussianRandomWalk>;

/// The Rust parameters of the C options, and the proposal scale in use.
///
/// # Safety
/// The option arrays are NULL or valid as `gmc_sampler_options` documents.
unsafe fn sampler_params(
    dim: usize,
    options: &gmc_sampler_options,
) -> Result<(EuclideanParams, f64), FfiError> {
    let scale = if !options.proposal_scale.is_finite() {
        return Err(FfiError::invalid_argument(
            "options.proposal_scale",
            format!("must be finite, not {}", options.proposal_scale),
        ));
    } else if options.proposal_scale <= 0.0 {
        default_scale(dim)
    } else {
        options.proposal_scale
    };
    let local = match options.algorithm {
        GMC_ALGORITHM_RANDOM_WALK => {
            LocalAlgorithm::RandomWalk(GaussianRandomWalk::isotropic(dim, scale).map_err(option_error)?)
        }
        GMC_ALGORITHM_KAMELEON => {
            if !options.kernel_width.is_finite() {
                return Err(FfiError::invalid_argument(
                    "options.kernel_width",
                    format!("must be finite, not {}", options.kernel_width),
                ));
            }
            let median_heuristic = options.kernel_width <= 0.0;
            let params = KameleonParams {
                scale,
                subsample_size: options.subsample,
                median_heuristic,
                learn_scale: options.learn_scale,
                ..KameleonParams::euclidean(dim, options.noise)
            };
            let width = if median_heuristic {
                1.0
            } else {
                options.kernel_width
            };
            LocalAlgorithm::Kameleon {
                kernel: GaussianKernel::new(width),
                params,
            }
        }
        other => return Err(unknown_algorithm(other)),
    };
    // SAFETY: forwarded contract.
    let darting = unsafe { darting_params(dim, options) }?;
    let params = SamplerParams {
        darting,
        burn_in: options.burn_in,
        seed: options.seed,
        ..SamplerParams::new(local)
    };
    Ok((params, scale))
}

/// The darting parameters of the C options; `None` when `dart_probability` is 0.
///
/// # Safety
/// As [`sampler_params`].
unsafe fn darting_params(
    dim: usize,
    options: &gmc_sampler_options,
) -> Result<Option<DartingParams<DVector<f64>>>, FfiError> {
    if options.dart_probability == 0.0 {
        return Ok(None);
    }
    let count = options.dart_mode_count;
    let too_many =
        || FfiError::invalid_argument("options.dart_mode_count", "the arrays' sizes overflow size_t");
    let modes_length = count.checked_mul(dim).ok_or_else(too_many)?;
    if count == 0 {
        // The driver refuses darting without modes, by name.
        return Ok(Some(DartingParams {
            radius: options.dart_radius,
            probability: options.dart_probability,
            ..DartingParams::new(Vec::new())
        }));
    }
    // SAFETY: per the options' contract, `dart_modes` holds count × dim doubles.
    let flat_modes = unsafe { read_finite(options.dart_modes, modes_length, "options.dart_modes") }?;
    let modes = flat_modes
        .as_slice()
        .chunks_exact(dim)
        .map(DVector::from_column_slice)
        .collect();
    let covariances = if options.dart_covariances.is_null() {
        None
    } else {
        let block = dim.checked_mul(dim).ok_or_else(too_many)?;
        let length = modes_length.checked_mul(dim).ok_or_else(too_many)?;
        // SAFETY: per the options' contract, `dart_covariances` holds count × dim × dim doubles.
        let flat = unsafe { read_finite(options.dart_covariances, length, "options.dart_covariances") }?;
        Some(
            flat.as_slice()
                .chunks_exact(block)
                .map(|c| DMatrix::from_row_slice(dim, dim, c))
                .collect(),
        )
    };
    Ok(Some(DartingParams {
        modes,
        covariances,
        radius: options.dart_radius,
        probability: options.dart_probability,
    }))
}

/// Copies `length >= 1` doubles out of a caller array, refusing NaN and infinities by index.
///
/// # Safety
/// `pointer` is NULL or valid for reading `length` doubles.
unsafe fn read_finite(pointer: *const f64, length: usize, argument: &str) -> Result<DVector<f64>, FfiError> {
    // SAFETY: per the function's contract.
    let values = DVector::from_column_slice(unsafe { read_slice(pointer, length, argument) }?);
    if let Some(index) = values.iter().position(|v| !v.is_finite()) {
        return Err(FfiError::invalid_argument(
            argument,
            format!("element {index} is {}, not a finite number", values[index]),
        ));
    }
    Ok(values)
}

/// A Rust parameter error names the C option field of the same name.
fn option_error(error: crate::sampler::ParamError) -> FfiError {
    let field = if error.parameter == "start" {
        "start".to_owned()
    } else {
        format!("options.{}", error.parameter)
    };
    FfiError::invalid_argument(&field, error.reason)
}

fn ffi_error(error: SamplerError<CallbackFailed>) -> FfiError {
    let status = match &error {
        SamplerError::InvalidParameter(error) => return option_error(error.clone()),
        SamplerError::Step { error, .. } => match error {
            StepError::Target(_) | StepError::InvalidValue(_) => gmc_status::CallbackFailed,
            StepError::ProposalCovariance | StepError::DartCovariances => gmc_status::NumericalError,
        },
    };
    FfiError {
        status,
        message: error.to_string(),
    }
}

//! `gmc_learner`: the grasp learner over a `gmc_evaluator` (docs/design.md, "The learner" and
//! "The C ABI").

use std::ffi::c_void;
use std::mem::size_of;
use std::ops::ControlFlow;

use nalgebra::DMatrix;

use super::error::FfiError;
use super::evaluator::{evaluate_error, gmc_evaluator};
use super::gmc_status;
use super::handle::{self, Exclusive};
use super::pointer::{Output, first_layout_size, read_options, read_slice, write_items, write_sized};
use super::pose::{gmc_pose, read_pose};
use super::sampler::{GMC_ALGORITHM_KAMELEON, GMC_ALGORITHM_RANDOM_WALK, unknown_algorithm};
use super::shared::SharedHandle;
use super::sized_output::SizedOutput;
use crate::learner::{
    Bias, ChainStarts, ExplorationOptions, FoundGrasp, Learner, LearnerAlgorithm, LearnerError,
    LearnerOptions, LearnerStats, Progress, RegionCovariances, RunEnd, SearchPhase, SketchOptions,
    SketchProgress, WalkSteps, no_valid_demonstration,
};
use crate::pose::Pose;
use crate::sampler::SamplerError;

/// `gmc_learner_options.bias`: a sketch of random-walk proposals, none of them valid.
pub const GMC_BIAS_IMPARTIAL: u32 = 0;
/// `gmc_learner_options.bias`: the impartial sketch plus the demonstrations.
pub const GMC_BIAS_WEAK: u32 = 1;
/// `gmc_learner_options.bias`: a sketch with `strong_valid` valid grasps.
pub const GMC_BIAS_STRONG: u32 = 2;

/// `gmc_learner_options.chains`: one chain, at the demonstration of highest quality (the
/// paper's).
pub const GMC_CHAINS_BEST_DEMONSTRATION: u32 = 0;
/// `gmc_learner_options.chains`: one chain at each valid demonstration, advanced in turn, each
/// with its own burn-in and generator (graspmc's default learner).
pub const GMC_CHAINS_EACH_VALID_DEMONSTRATION: u32 = 1;

/// How `gmc_learner_new` sets up the learner. Metres and radians. Fill it with
/// `gmc_learner_options_default` for the paper's learner, or with `gmc_learner_options_graspmc`
/// for graspmc's default learner (the Rust API's default, docs/design.md, "The learner"); the
/// "default" of each field below is the paper's, which is also what a caller's struct built
/// against an older header (a smaller `struct_size`) gets for the fields it lacks.
///
/// The paper's learner: a Kameleon learner first draws a rough sketch: random-walk
/// Metropolis–Hastings chains from the demonstrations (steps `walk_position_step`,
/// `walk_rotation_step`) whose proposals make the points its subsample is drawn from, at the
/// `bias` level. The chain starts at the demonstration of highest quality; each iteration is,
/// with probability `dart_probability`, a dart between regions around the demonstrations, else
/// a local step of `algorithm`. The first `gmc_learner_run` runs `burn_in` iterations first
/// (the subsample redrawn before each, ν learnt if `learn_scale`); after it all is frozen.
///
/// graspmc's default learner: `chains = GMC_CHAINS_EACH_VALID_DEMONSTRATION` (a random-walk
/// chain at each valid demonstration, `burn_in` each), no sketch, no darts, and an exploration
/// beside the chains (`exploration_proposals` evaluations per iteration), which searches from
/// the least crowded valid grasps known; its finds are found grasps (`gmc_learner_found_grasps`,
/// phase `GMC_LEARNER_PHASE_EXPLORATION`), never chain states, so it changes no chain.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_learner_options {
    /// `sizeof(gmc_learner_options)`.
    pub struct_size: u32,
    /// `GMC_ALGORITHM_KAMELEON` (default) or `GMC_ALGORITHM_RANDOM_WALK` (the baseline).
    pub algorithm: u32,
    /// `GMC_BIAS_IMPARTIAL` (default), `GMC_BIAS_WEAK` or `GMC_BIAS_STRONG`.
    pub bias: u32,
    /// Seed of the chain's generator (default 0); the sketch has its own, `sketch_seed`.
    pub seed: u64,
    /// Burn-in iterations (default 100).
    pub burn_in: usize,
    /// `c >= 0`, the kernel's translation weight (default 0.05).
    pub translation_weight: f64,
    /// `u > 0`, the kernel's length unit in metres (default 0.01).
    pub kernel_length_unit: f64,
    /// The kernel width ℓ; `<= 0` for the median heuristic over the subsample (default 0).
    pub kernel_width: f64,
    /// `n >= 1`, the Kameleon subsample size (default 100).
    pub subsample: usize,
    /// ν > 0, the scale of the kernel term; its start value when learnt (default 2.38/√6).
    pub proposal_scale: f64,
    /// Learn ν during burn-in towards an acceptance rate of 0.234 (default true).
    pub learn_scale: bool,
    /// γ_p > 0, the Kameleon position noise in metres (default 0.001).
    pub position_noise: f64,
    /// γ_r > 0, the Kameleon rotation noise in radians (default 0.01).
    pub rotation_noise: f64,
    /// σ_p > 0, the random walk's position step in metres (default 0.01).
    pub walk_position_step: f64,
    /// σ_r > 0, the random walk's rotation step in radians (default 0.1).
    pub walk_rotation_step: f64,
    /// `P_check` in `[0, 1]`, the probability of a dart per iteration; 0 = no darting
    /// (default 0.5).
    pub dart_probability: f64,
    /// ω > 0, the dart regions' radius in standard deviations (default 0.7).
    pub dart_radius: f64,
    /// `count × 36` doubles, one row-major 6 × 6 covariance per demonstration in its chart
    /// (position then rotation vector), or NULL (default): estimated from the valid grasps the
    /// sketch's walk proposed.
    pub dart_covariances: *const f64,
    /// Random-walk proposals in the sketch (default 1000).
    pub sketch_size: usize,
    /// Valid grasps in a strong sketch (default 500).
    pub strong_valid: usize,
    /// Evaluations after which drawing the sketch stops, full or not (default 50000).
    pub sketch_max_evaluations: usize,
    /// Seed of the sketch's walk (default 0).
    pub sketch_seed: u64,
    /// Where the chains start: `GMC_CHAINS_BEST_DEMONSTRATION` (default) or
    /// `GMC_CHAINS_EACH_VALID_DEMONSTRATION`.
    pub chains: u32,
    /// Exploration proposals per iteration of the chains; 0 = no exploration (default 0;
    /// graspmc's default learner: 9).
    pub exploration_proposals: usize,
    /// The position step (metres, positive) of an exploration proposal from its parent
    /// (default 0.006).
    pub exploration_position_step: f64,
    /// The rotation step (radians, positive) of an exploration proposal (default 0.025).
    pub exploration_rotation_step: f64,
    /// How far apart (metres, positive) two valid grasps' positions may be to count as
    /// neighbours in the exploration's crowding (default 0.01)...
    pub exploration_neighbour_distance: f64,
    /// ... and their orientations (radians, positive; default 0.25).
    pub exploration_neighbour_angle: f64,
    /// How many valid grasps are drawn for each parent choice, the least crowded taken (at
    /// least 1; default 16).
    pub exploration_tournament: usize,
    /// Candidates drawn for each exploration evaluation: the first that is neither a known
    /// valid grasp's neighbour nor a failed evaluation's is evaluated, else the last (at
    /// least 1; default 4).
    pub exploration_candidates: usize,
    /// The probability (in [0, 1]) that an exploration candidate is a relative move, its parent
    /// moved as a known valid grasp lies from a neighbour of it, rather than a random-walk step
    /// (default 0.5).
    pub exploration_relative_probability: f64,
}

/// Where a run is; passed to the progress callback of `gmc_learner_run` after every iteration.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_learner_progress {
    /// `sizeof(gmc_learner_progress)` of the library: fields beyond the caller's header are
    /// newer ones.
    pub struct_size: u32,
    /// Burn-in iterations done, of `burn_in`.
    pub burn_in_done: u64,
    /// Burn-in iterations in all.
    pub burn_in: u64,
    /// Post-burn-in iterations done in this run, of `samples_planned`.
    pub samples_done: u64,
    /// Post-burn-in iterations this run was asked for.
    pub samples_planned: u64,
    /// Distinct valid grasps learned so far.
    pub distinct_grasps: u64,
    /// `GMC_LEARNER_PHASE_SKETCH` (in `gmc_learner_new_with_progress`, drawing the rough
    /// sketch: only the `sketch_*` fields move), `GMC_LEARNER_PHASE_BURN_IN` or
    /// `GMC_LEARNER_PHASE_SAMPLING` (in `gmc_learner_run`).
    pub phase: u32,
    /// Proposals kept in the sketch so far, of `sketch_size`; in a run, the sketch's points.
    pub sketch_points: u64,
    /// Proposals the sketch holds when full (`options.sketch_size`); 0 in a run.
    pub sketch_size: u64,
    /// Evaluations made for the sketch so far (the demonstrations' included), at most
    /// `sketch_max_evaluations`; 0 in a run.
    pub sketch_evaluations: u64,
    /// `options.sketch_max_evaluations`; 0 in a run.
    pub sketch_max_evaluations: u64,
    /// Distinct valid grasps among everything evaluated so far (see
    /// `gmc_learner_found_grasps`); 0 while drawing the sketch.
    pub found_grasps: u64,
    /// Evaluations spent so far, everything counted (see
    /// `gmc_learner_statistics.evaluations_spent`); 0 while drawing the sketch. A run can be
    /// held to a budget by stopping it when this reaches the budget (at most one evaluation
    /// per iteration).
    pub evaluations_spent: u64,
}

/// `gmc_learner_progress.phase`: drawing the rough sketch.
pub const GMC_LEARNER_PHASE_SKETCH: u32 = 0;
/// `gmc_learner_progress.phase`: a burn-in iteration.
pub const GMC_LEARNER_PHASE_BURN_IN: u32 = 1;
/// `gmc_learner_progress.phase`: a post-burn-in iteration.
pub const GMC_LEARNER_PHASE_SAMPLING: u32 = 2;
/// `gmc_found_grasp.phase`: a proposal of the exploration beside the chains (graspmc's
/// default learner, `gmc_learner_options_graspmc`; the paper's learner does not explore).
pub const GMC_LEARNER_PHASE_EXPLORATION: u32 = 3;

/// The progress callback of `gmc_learner_run` (after every iteration) and of
/// `gmc_learner_new_with_progress` (after every proposal of the rough sketch): called with
/// the caller's `user_data` on the calling thread; return 0 to go on, anything else to stop
/// there (`GMC_STATUS_CANCELLED`). `progress` is valid during the call only. It must not call
/// functions on the same learner or evaluator, and C++ must not throw out of it.
pub type gmc_learner_progress_fn =
    Option<unsafe extern "C" fn(user_data: *mut c_void, progress: *const gmc_learner_progress) -> i32>;

/// A learned grasp: a distinct valid state of the post-burn-in chain.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_learned_grasp {
    /// The grasp, gripper frame in the object frame.
    pub pose: gmc_pose,
    /// Its quality ε.
    pub quality: f64,
    /// Post-burn-in iterations the chain spent there.
    pub visits: u64,
    /// The post-burn-in iteration (from 0) that first reached it.
    pub first_iteration: u64,
}

/// A valid grasp the learner evaluated, anywhere: a proposal of the sketch's walk, of burn-in
/// or of the post-burn-in chain, accepted or not.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_found_grasp {
    /// The grasp, gripper frame in the object frame.
    pub pose: gmc_pose,
    /// Its quality ε.
    pub quality: f64,
    /// Evaluations the learner had spent when it first evaluated this grasp, this one
    /// included (from 1; the sketch's walk first, the demonstrations' not counted).
    pub evaluation: u64,
    /// Where it was evaluated: `GMC_LEARNER_PHASE_SKETCH`, `GMC_LEARNER_PHASE_BURN_IN` or
    /// `GMC_LEARNER_PHASE_SAMPLING`, or `GMC_LEARNER_PHASE_EXPLORATION` (found by the
    /// exploration beside the chains, when `exploration_proposals > 0`).
    pub phase: u32,
}

/// One post-burn-in state of the chain.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_chain_sample {
    /// The grasp pose.
    pub pose: gmc_pose,
    /// Its quality ε (0 for an invalid grasp).
    pub quality: f64,
}

/// What a learner did and found, written by `gmc_learner_stats`; set `struct_size` to
/// `sizeof(gmc_learner_statistics)` first. Move counts are those after burn-in.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct gmc_learner_statistics {
    /// Set by the caller: `sizeof(gmc_learner_statistics)`.
    pub struct_size: u32,
    /// Burn-in iterations done.
    pub burn_in_iterations: u64,
    /// Post-burn-in iterations done, over all runs.
    pub iterations: u64,
    /// Local (Kameleon or random-walk) steps proposed.
    pub local_proposals: u64,
    /// Local steps accepted.
    pub local_accepted: u64,
    /// Darts tried, including those from a state in no region.
    pub darts_attempted: u64,
    /// Darts accepted.
    pub darts_accepted: u64,
    /// Darts tried from a state in no region.
    pub darts_outside_regions: u64,
    /// Distinct valid grasps learned.
    pub distinct_grasps: u64,
    /// Area (m²) of the convex hull of the learned grasps' positions.
    pub grasp_spread: f64,
    /// Evaluations by the chain and of the demonstrations, by verdict: valid.
    pub evaluations_valid: u64,
    /// ... the open gripper collided.
    pub evaluations_collision: u64,
    /// ... a finger closed without touching.
    pub evaluations_no_contact: u64,
    /// ... contacts without force closure.
    pub evaluations_no_force_closure: u64,
    /// ... Qhull could not score the contacts (taken as invalid).
    pub evaluations_unscored: u64,
    /// ... the evaluator failed.
    pub evaluations_failed: u64,
    /// Seconds spent in `gmc_learner_new` (sketch excluded) and `gmc_learner_run`: at least
    /// `evaluating_seconds`.
    pub elapsed_seconds: f64,
    /// Of those, seconds inside the evaluator.
    pub evaluating_seconds: f64,
    /// Demonstrations that are valid grasps for the evaluator.
    pub valid_demonstrations: u64,
    /// Points in the rough sketch (0 for the random walk).
    pub sketch_points: u64,
    /// Valid grasps among them.
    pub sketch_valid: u64,
    /// Evaluations made to draw the sketch.
    pub sketch_evaluations: u64,
    /// Seconds spent drawing the sketch.
    pub sketch_seconds: f64,
    /// The kernel width ℓ in use (NAN for the random walk).
    pub kernel_width: f64,
    /// ν in use (NAN for the random walk).
    pub proposal_scale: f64,
    /// Every evaluation of the demonstrations and the chain: the sum of the `evaluations_*`
    /// counts (each grasp evaluated once: the chain's start is a demonstration's evaluation).
    pub evaluations: u64,
    /// Of `sketch_seconds`, seconds inside the evaluator.
    pub sketch_evaluating_seconds: f64,
    /// Evaluations spent, everything counted: the sketch's walk (charged to the learner
    /// whether it drew the sketch or not) and the chain's, burn-in included, failed ones too;
    /// the demonstrations' are not among them.
    pub evaluations_spent: u64,
    /// Evaluations of the demonstrations (the learner's, and the sketch walk's starts).
    pub demonstration_evaluations: u64,
    /// Distinct valid grasps among everything evaluated (`gmc_learner_found_grasps`).
    pub found_grasps: u64,
}

/// The grasp learner (opaque): one chain on grasp poses over an evaluator. Made by
/// `gmc_learner_new`, released by `gmc_learner_free`; used by one thread at a time.
pub struct gmc_learner {
    inner: Exclusive<Learner>,
}

/// The minimum `struct_size` of `gmc_learner_options`: its first published layout ended at
/// `sketch_seed`; `chains` and the `exploration_*` fields came after it.
const OPTIONS_MINIMUM_SIZE: usize = first_layout_size!(gmc_learner_options, sketch_seed);
/// The minimum `struct_size` of `gmc_learner_statistics`: its first published layout ended at
/// `proposal_scale`; `evaluations`, `sketch_evaluating_seconds`, `evaluations_spent`,
/// `demonstration_evaluations` and `found_grasps` came after it.
const STATISTICS_MINIMUM_SIZE: usize = first_layout_size!(gmc_learner_statistics, proposal_scale);

impl Default for gmc_learner_options {
    /// The paper's learner.
    fn default() -> Self {
        c_learner_options(&LearnerOptions::paper())
    }
}

/// The C options of `options` (whose region covariances, if given, C cannot carry: they are
/// never given here).
fn c_learner_options(options: &LearnerOptions) -> gmc_learner_options {
    let exploration = options.exploration;
    gmc_learner_options {
        struct_size: size_of::<gmc_learner_options>() as u32,
        algorithm: match options.algorithm {
            LearnerAlgorithm::Kameleon => GMC_ALGORITHM_KAMELEON,
            LearnerAlgorithm::RandomWalk => GMC_ALGORITHM_RANDOM_WALK,
        },
        bias: match options.sketch.bias {
            Bias::Impartial => GMC_BIAS_IMPARTIAL,
            Bias::Weak => GMC_BIAS_WEAK,
            Bias::Strong => GMC_BIAS_STRONG,
        },
        seed: options.seed,
        burn_in: options.burn_in,
        translation_weight: options.translation_weight,
        kernel_length_unit: options.kernel_length_unit,
        kernel_width: options.kernel_width.unwrap_or(0.0),
        subsample: options.subsample_size,
        proposal_scale: options.scale,
        learn_scale: options.learn_scale,
        position_noise: options.position_noise,
        rotation_noise: options.rotation_noise,
        walk_position_step: options.walk.position,
        walk_rotation_step: options.walk.rotation,
        dart_probability: options.dart_probability,
        dart_radius: options.dart_radius,
        dart_covariances: std::ptr::null(),
        sketch_size: options.sketch.size,
        strong_valid: options.sketch.strong_valid,
        sketch_max_evaluations: options.sketch.max_evaluations,
        sketch_seed: options.sketch.seed,
        chains: match options.chains {
            ChainStarts::Best => GMC_CHAINS_BEST_DEMONSTRATION,
            ChainStarts::EachValidDemonstration => GMC_CHAINS_EACH_VALID_DEMONSTRATION,
        },
        exploration_proposals: exploration.proposals_per_iteration,
        exploration_position_step: exploration.steps.position,
        exploration_rotation_step: exploration.steps.rotation,
        exploration_neighbour_distance: exploration.neighbour_distance,
        exploration_neighbour_angle: exploration.neighbour_angle,
        exploration_tournament: exploration.tournament,
        exploration_candidates: exploration.candidates,
        exploration_relative_probability: exploration.relative_probability,
    }
}

/// Fills `*out` with the paper's learner (the defaults of `gmc_learner_options`),
/// `struct_size` included.
///
/// `size` is the caller's `sizeof(gmc_learner_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_learner_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `out`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `out` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_options_default_sized(
    out: *mut gmc_learner_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                out,
                gmc_learner_options::default(),
                size,
                OPTIONS_MINIMUM_SIZE,
                "out",
            )
        }
    })
}

/// Fills `*out` with graspmc's default learner (see `gmc_learner_options`; the Rust API's
/// `LearnerOptions::default`), `struct_size` included.
///
/// `size` is the caller's `sizeof(gmc_learner_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_learner_options_graspmc`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `out`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `out` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_options_graspmc_sized(
    out: *mut gmc_learner_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                out,
                c_learner_options(&LearnerOptions::default()),
                size,
                OPTIONS_MINIMUM_SIZE,
                "out",
            )
        }
    })
}

/// Creates a learner over `evaluator` from `count >= 1` demonstrated grasps (gripper frame in
/// the object frame); `options` may be NULL for the defaults. Evaluates the demonstrations and
/// draws the rough sketch (a Kameleon learner: about `sketch_size` evaluations, more with the
/// strong bias), so this call takes a while; the learner keeps its own reference to the
/// evaluator, which the caller may free at any time.
///
/// Fails with `GMC_STATUS_NULL_POINTER` (`evaluator`, `demonstrations`, `out`),
/// `GMC_STATUS_INVALID_ARGUMENT` (no demonstrations, a non-finite or non-unit pose — the
/// message gives its index —, a struct_size below the first version's, an unknown
/// `algorithm` or `bias`, an option out of its domain; the message names the field) before
/// any evaluation; with `GMC_STATUS_INVALID_ARGUMENT` too when every demonstration is an
/// invalid grasp for the evaluator (the message gives how many were evaluated and their
/// verdicts); or with the evaluator's status when an evaluation fails
/// (`GMC_STATUS_CALLBACK_FAILED` for a callback evaluator). `*out` is written only on success.
/// `gmc_learner_new_with_progress` without progress.
///
/// # Safety
/// `evaluator` is NULL or a live handle; `demonstrations` is NULL or valid for `count` poses;
/// `options` NULL or filled, its `dart_covariances` NULL or valid for `count × 36` doubles;
/// `out` NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_new(
    evaluator: *const gmc_evaluator,
    demonstrations: *const gmc_pose,
    count: usize,
    options: *const gmc_learner_options,
    out: *mut *mut gmc_learner,
) -> gmc_status {
    // SAFETY: per the contract, which is that of `gmc_learner_new_with_progress` without
    // progress.
    unsafe {
        gmc_learner_new_with_progress(
            evaluator,
            demonstrations,
            count,
            options,
            None,
            std::ptr::null_mut(),
            out,
        )
    }
}

/// `gmc_learner_new`, calling `progress(user_data, ...)` (NULL: none) after every proposal
/// of the rough sketch it draws (phase `GMC_LEARNER_PHASE_SKETCH`). Returns
/// `GMC_STATUS_CANCELLED` when `progress` returned nonzero; no learner is made then.
///
/// # Safety
/// As `gmc_learner_new`; `progress` honours `gmc_learner_progress_fn`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_new_with_progress(
    evaluator: *const gmc_evaluator,
    demonstrations: *const gmc_pose,
    count: usize,
    options: *const gmc_learner_options,
    progress: gmc_learner_progress_fn,
    user_data: *mut c_void,
    out: *mut *mut gmc_learner,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the function's contract.
        let evaluator = unsafe { gmc_evaluator::borrow(evaluator, "evaluator") }?
            .evaluator
            .clone();
        if count == 0 {
            return Err(FfiError::invalid_argument(
                "count",
                "at least one demonstration is needed",
            ));
        }
        // SAFETY: per the function's contract.
        let raw_poses = unsafe { read_slice(demonstrations, count, "demonstrations") }?;
        let poses = raw_poses
            .iter()
            .enumerate()
            .map(|(index, pose)| {
                // SAFETY: `pose` is an element of the caller's array.
                unsafe { read_pose(pose, &format!("demonstrations[{index}]")) }
            })
            .collect::<Result<Vec<Pose>, _>>()?;
        // SAFETY: per the contract.
        let raw = unsafe { read_options(options, OPTIONS_MINIMUM_SIZE) }?;
        // SAFETY: per the function's contract.
        let options = unsafe { learner_options(&raw, count) }?;
        let mut stopped_with = 0;
        let burn_in = options.burn_in as u64;
        let learner = Learner::with_progress(evaluator, &poses, &options, None, |report| {
            // SAFETY: the caller's contract for `progress`.
            unsafe {
                call_progress(
                    progress,
                    user_data,
                    || c_sketch_progress(report, burn_in),
                    &mut stopped_with,
                )
            }
        })
        .map_err(|error| match error {
            LearnerError::Cancelled { .. } => FfiError {
                status: gmc_status::Cancelled,
                message: format!("the progress callback returned {stopped_with}: {error}"),
            },
            other => learner_error(other),
        })?;
        let handle = handle::into_raw(gmc_learner {
            inner: Exclusive::new(learner),
        });
        // SAFETY: per the function's contract.
        unsafe { out.write(handle) };
        Ok(())
    })
}

/// Runs the learner: the burn-in first if it has not run yet, then `iterations` post-burn-in
/// iterations, calling `progress(user_data, ...)` after every iteration unless `progress` is
/// NULL. Later calls continue the chain: runs of `a` then `b` iterations give the chain of one
/// run of `a + b`.
///
/// Returns `GMC_STATUS_CANCELLED` when `progress` returned nonzero; the iterations done stand
/// and a later call continues. Fails with `GMC_STATUS_NULL_POINTER` (`learner`), the evaluator's
/// status when an evaluation fails (`GMC_STATUS_CALLBACK_FAILED` for a callback; the message
/// gives the code and the iteration), `GMC_STATUS_NUMERICAL_ERROR`, or `GMC_STATUS_PANIC` for
/// a poisoned learner. After a failure, too, the chain and grasps so far stand and the
/// learner can be run on from the state before the failing iteration.
///
/// # Safety
/// `learner` is NULL or a live learner used by this thread alone; `progress` honours
/// `gmc_learner_progress_fn`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_run(
    learner: *mut gmc_learner,
    iterations: usize,
    progress: gmc_learner_progress_fn,
    user_data: *mut c_void,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the function's contract.
        let handle = unsafe { handle::borrow_mut(learner, "learner") }?;
        handle.inner.with_mut("learner", |learner| {
            let mut stopped_with = 0;
            let sketch_points = learner.sketch().map_or(0, |s| s.points().len() as u64);
            let end = learner
                .run(iterations, |report| {
                    // SAFETY: the caller's contract for `progress`.
                    unsafe {
                        call_progress(
                            progress,
                            user_data,
                            || c_progress(report, sketch_points),
                            &mut stopped_with,
                        )
                    }
                })
                .map_err(learner_error)?;
            match end {
                RunEnd::Completed => Ok(()),
                RunEnd::Cancelled => Err(FfiError {
                    status: gmc_status::Cancelled,
                    message: format!(
                        "the progress callback returned {stopped_with}: the run stopped after {} \
                         post-burn-in iterations in all",
                        learner.chain().len()
                    ),
                }),
            }
        })
    })
}

/// Copies the learned grasps (distinct valid states of the post-burn-in chain, in the order
/// the chain first reached them) into `out`, which holds `capacity`, and writes their number
/// to `*out_count` in any case. `GMC_STATUS_BUFFER_TOO_SMALL`, with nothing copied, when
/// `capacity` is below that number; `out` may be NULL with `capacity` 0 to ask for it.
///
/// # Safety
/// `learner` is NULL or a live learner not used by another thread; `out` valid for `capacity`
/// grasps; `out_count` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_grasps(
    learner: *const gmc_learner,
    out: *mut gmc_learned_grasp,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    // SAFETY: per the function's contract.
    ffi_guard!({
        unsafe {
            copy_out(learner, out, capacity, out_count, "grasps", |learner| {
                learner
                    .grasps()
                    .iter()
                    .map(|grasp| gmc_learned_grasp {
                        pose: grasp.pose.into(),
                        quality: grasp.quality,
                        visits: grasp.visits,
                        first_iteration: grasp.first_iteration,
                    })
                    .collect()
            })
        }
    })
}

/// Copies every distinct valid grasp the learner evaluated (the sketch's walk, burn-in, the
/// chain's proposals accepted or not; never a demonstration), in the order first evaluated,
/// into `out`, which holds `capacity`, as `gmc_learner_grasps` does. Poses within 1 nm and
/// 1e-9 per quaternion component are one grasp.
///
/// # Safety
/// As `gmc_learner_grasps`, with `out` valid for `capacity` found grasps.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_found_grasps(
    learner: *const gmc_learner,
    out: *mut gmc_found_grasp,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    // SAFETY: per the function's contract.
    ffi_guard!({
        unsafe {
            copy_out(learner, out, capacity, out_count, "found grasps", |learner| {
                learner.found().iter().map(c_found_grasp).collect()
            })
        }
    })
}

/// The C form of a found grasp.
fn c_found_grasp(grasp: &FoundGrasp) -> gmc_found_grasp {
    gmc_found_grasp {
        pose: grasp.pose.into(),
        quality: grasp.quality,
        evaluation: grasp.evaluation,
        phase: match grasp.phase {
            SearchPhase::Sketch => GMC_LEARNER_PHASE_SKETCH,
            SearchPhase::BurnIn => GMC_LEARNER_PHASE_BURN_IN,
            SearchPhase::Sampling => GMC_LEARNER_PHASE_SAMPLING,
            SearchPhase::Exploration => GMC_LEARNER_PHASE_EXPLORATION,
        },
    }
}

/// Copies the post-burn-in chain (one state per iteration, over all runs) into `out`, which
/// holds `capacity`, as `gmc_learner_grasps` does.
///
/// # Safety
/// As `gmc_learner_grasps`, with `out` valid for `capacity` samples.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_chain(
    learner: *const gmc_learner,
    out: *mut gmc_chain_sample,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    // SAFETY: per the function's contract.
    ffi_guard!({
        unsafe {
            copy_out(learner, out, capacity, out_count, "samples", |learner| {
                learner
                    .chain()
                    .iter()
                    .map(|sample| gmc_chain_sample {
                        pose: sample.pose.into(),
                        quality: sample.quality,
                    })
                    .collect()
            })
        }
    })
}

/// Copies the C items `items` makes of a learner into the caller's array `out`.
///
/// # Safety
/// As `gmc_learner_grasps`, with `out` valid for `capacity` items.
unsafe fn copy_out<T>(
    learner: *const gmc_learner,
    out: *mut T,
    capacity: usize,
    out_count: *mut usize,
    units: &str,
    items: impl FnOnce(&Learner) -> Vec<T>,
) -> Result<(), FfiError> {
    // SAFETY: per the function's contract.
    let handle = unsafe { handle::borrow(learner, "learner") }?;
    handle.inner.with("learner", |learner| {
        let items = items(learner);
        // SAFETY: per the function's contract.
        unsafe { write_items(items.into_iter(), out, capacity, out_count, "out", units) }
    })
}

/// Writes what the learner did and found so far to `*out` (the fields the caller's
/// `struct_size` covers).
///
/// Fails with `GMC_STATUS_NULL_POINTER` (`learner`, `out`) or `GMC_STATUS_INVALID_ARGUMENT` (a
/// struct_size below the first version's).
///
/// # Safety
/// `learner` is NULL or a live learner not used by another thread; `out` NULL or valid for its
/// `struct_size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_learner_stats(
    learner: *const gmc_learner,
    out: *mut gmc_learner_statistics,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the function's contract.
        let handle = unsafe { handle::borrow(learner, "learner") }?;
        // SAFETY: per the function's contract.
        let out = unsafe { SizedOutput::new(out, STATISTICS_MINIMUM_SIZE, "out") }?
            .ok_or_else(|| FfiError::null_pointer("out"))?;
        handle.inner.with("learner", |learner| {
            out.write(&c_stats(&learner.stats()));
            Ok(())
        })
    })
}

/// Frees a learner (its reference to the evaluator goes with it); NULL is fine, a poisoned
/// learner is freed too. Must not be called twice for one learner.
///
/// # Safety
/// `learner` is NULL or a live learner not used by another thread.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gmc_learner_free(learner: *mut gmc_learner) {
    ffi_guard!((), {
        // SAFETY: per the function's contract.
        unsafe { handle::free(learner) }
    })
}

/// The C progress of a run of a learner whose sketch holds `sketch_points`.
fn c_progress(progress: &Progress, sketch_points: u64) -> gmc_learner_progress {
    gmc_learner_progress {
        struct_size: size_of::<gmc_learner_progress>() as u32,
        burn_in_done: progress.burn_in_done,
        burn_in: progress.burn_in,
        samples_done: progress.samples_done,
        samples_planned: progress.samples_planned,
        distinct_grasps: progress.distinct_grasps,
        phase: if progress.burn_in_done < progress.burn_in {
            GMC_LEARNER_PHASE_BURN_IN
        } else {
            GMC_LEARNER_PHASE_SAMPLING
        },
        sketch_points,
        sketch_size: 0,
        sketch_evaluations: 0,
        sketch_max_evaluations: 0,
        found_grasps: progress.found_grasps,
        evaluations_spent: progress.evaluations_spent,
    }
}

/// The C progress of drawing the sketch of a learner with `burn_in` burn-in iterations.
fn c_sketch_progress(progress: &SketchProgress, burn_in: u64) -> gmc_learner_progress {
    gmc_learner_progress {
        struct_size: size_of::<gmc_learner_progress>() as u32,
        burn_in_done: 0,
        burn_in,
        samples_done: 0,
        samples_planned: 0,
        distinct_grasps: 0,
        phase: GMC_LEARNER_PHASE_SKETCH,
        sketch_points: progress.points as u64,
        sketch_size: progress.size as u64,
        sketch_evaluations: progress.evaluations,
        sketch_max_evaluations: progress.max_evaluations as u64,
        found_grasps: 0,
        evaluations_spent: 0,
    }
}

/// Calls the caller's `progress` (if any) with `report`, keeping its return value in
/// `stopped_with`: `Break` when it asked to stop.
///
/// # Safety
/// `progress` honours `gmc_learner_progress_fn` for `user_data`.
unsafe fn call_progress(
    progress: gmc_learner_progress_fn,
    user_data: *mut c_void,
    report: impl FnOnce() -> gmc_learner_progress,
    stopped_with: &mut i32,
) -> ControlFlow<()> {
    let Some(progress) = progress else {
        return ControlFlow::Continue(());
    };
    let report = report();
    // SAFETY: the caller's contract for `progress`; `report` lives across the call.
    *stopped_with = unsafe { progress(user_data, &report) };
    if *stopped_with == 0 {
        ControlFlow::Continue(())
    } else {
        ControlFlow::Break(())
    }
}

fn c_stats(stats: &LearnerStats) -> gmc_learner_statistics {
    let moves = stats.sampler.sampling;
    gmc_learner_statistics {
        struct_size: size_of::<gmc_learner_statistics>() as u32,
        burn_in_iterations: stats.sampler.burn_in.iterations,
        iterations: moves.iterations,
        local_proposals: moves.local_proposals,
        local_accepted: moves.local_accepted,
        darts_attempted: moves.darts_attempted,
        darts_accepted: moves.darts_accepted,
        darts_outside_regions: moves.darts_outside_regions,
        distinct_grasps: stats.distinct_grasps,
        grasp_spread: stats.grasp_spread,
        evaluations_valid: stats.evaluations.valid,
        evaluations_collision: stats.evaluations.collision,
        evaluations_no_contact: stats.evaluations.no_contact,
        evaluations_no_force_closure: stats.evaluations.no_force_closure,
        evaluations_unscored: stats.evaluations.unscored,
        evaluations_failed: stats.evaluations.failed,
        elapsed_seconds: stats.elapsed.as_secs_f64(),
        evaluating_seconds: stats.evaluating_time.as_secs_f64(),
        valid_demonstrations: stats.valid_demonstrations,
        sketch_points: stats.sketch_points,
        sketch_valid: stats.sketch_valid,
        sketch_evaluations: stats.sketch_evaluations.total(),
        sketch_seconds: stats.sketch_elapsed.as_secs_f64(),
        kernel_width: stats.kernel_width,
        proposal_scale: stats.scale,
        evaluations: stats.evaluations.total(),
        sketch_evaluating_seconds: stats.sketch_evaluating_time.as_secs_f64(),
        evaluations_spent: stats.evaluations_spent,
        demonstration_evaluations: stats.demonstration_evaluations,
        found_grasps: stats.found_grasps,
    }
}

/// The Rust options of the C options for `count` demonstrations.
///
/// # Safety
/// `raw.dart_covariances` is NULL or valid for `count × 36` doubles.
unsafe fn learner_options(raw: &gmc_learner_options, count: usize) -> Result<LearnerOptions, FfiError> {
    let algorithm = match raw.algorithm {
        GMC_ALGORITHM_KAMELEON => LearnerAlgorithm::Kameleon,
        GMC_ALGORITHM_RANDOM_WALK => LearnerAlgorithm::RandomWalk,
        other => return Err(unknown_algorithm(other)),
    };
    let bias = match raw.bias {
        GMC_BIAS_IMPARTIAL => Bias::Impartial,
        GMC_BIAS_WEAK => Bias::Weak,
        GMC_BIAS_STRONG => Bias::Strong,
        other => {
            return Err(FfiError::invalid_argument(
                "options.bias",
                format!(
                    "unknown value {other} (GMC_BIAS_IMPARTIAL = {GMC_BIAS_IMPARTIAL}, GMC_BIAS_WEAK = \
                     {GMC_BIAS_WEAK}, GMC_BIAS_STRONG = {GMC_BIAS_STRONG})"
                ),
            ));
        }
    };
    let chains = match raw.chains {
        GMC_CHAINS_BEST_DEMONSTRATION => ChainStarts::Best,
        GMC_CHAINS_EACH_VALID_DEMONSTRATION => ChainStarts::EachValidDemonstration,
        other => {
            return Err(FfiError::invalid_argument(
                "options.chains",
                format!(
                    "unknown value {other} (GMC_CHAINS_BEST_DEMONSTRATION = {GMC_CHAINS_BEST_DEMONSTRATION}, \
                     GMC_CHAINS_EACH_VALID_DEMONSTRATION = {GMC_CHAINS_EACH_VALID_DEMONSTRATION})"
                ),
            ));
        }
    };
    let region_covariances = if raw.dart_covariances.is_null() {
        RegionCovariances::FromSketch
    } else {
        let length = count
            .checked_mul(36)
            .ok_or_else(|| FfiError::invalid_argument("count", "count × 36 overflows size_t"))?;
        // SAFETY: per the function's contract.
        let flat = unsafe { read_slice(raw.dart_covariances, length, "options.dart_covariances") }?;
        if let Some(index) = flat.iter().position(|v| !v.is_finite()) {
            return Err(FfiError::invalid_argument(
                "options.dart_covariances",
                format!("element {index} is {}, not a finite number", flat[index]),
            ));
        }
        RegionCovariances::Given(
            flat.chunks_exact(36)
                .map(|c| DMatrix::from_row_slice(6, 6, c))
                .collect(),
        )
    };
    let walk = WalkSteps {
        position: raw.walk_position_step,
        rotation: raw.walk_rotation_step,
    };
    Ok(LearnerOptions {
        algorithm,
        sketch: SketchOptions {
            bias,
            size: raw.sketch_size,
            strong_valid: raw.strong_valid,
            steps: walk,
            max_evaluations: raw.sketch_max_evaluations,
            seed: raw.sketch_seed,
        },
        translation_weight: raw.translation_weight,
        kernel_length_unit: raw.kernel_length_unit,
        // `<= 0` asks for the median heuristic; NaN and the infinities go on to be refused.
        kernel_width: (raw.kernel_width > 0.0 || !raw.kernel_width.is_finite()).then_some(raw.kernel_width),
        burn_in: raw.burn_in,
        subsample_size: raw.subsample,
        scale: raw.proposal_scale,
        learn_scale: raw.learn_scale,
        position_noise: raw.position_noise,
        rotation_noise: raw.rotation_noise,
        walk,
        dart_probability: raw.dart_probability,
        dart_radius: raw.dart_radius,
        region_covariances,
        chains,
        exploration: ExplorationOptions {
            proposals_per_iteration: raw.exploration_proposals,
            steps: WalkSteps {
                position: raw.exploration_position_step,
                rotation: raw.exploration_rotation_step,
            },
            neighbour_distance: raw.exploration_neighbour_distance,
            neighbour_angle: raw.exploration_neighbour_angle,
            tournament: raw.exploration_tournament,
            candidates: raw.exploration_candidates,
            relative_probability: raw.exploration_relative_probability,
        },
        seed: raw.seed,
    })
}

/// The `gmc_learner_options` field of a Rust [`LearnerOptions`] parameter name.
fn c_option_name(parameter: &str) -> &str {
    match parameter {
        "scale" => "proposal_scale",
        "subsample_size" => "subsample",
        other => other,
    }
}

/// The status and message of a learner error; option errors name the C field.
fn learner_error(error: LearnerError) -> FfiError {
    let message = error.to_string();
    match error {
        LearnerError::InvalidOption(error) => FfiError::invalid_argument(
            &format!("options.{}", c_option_name(error.parameter)),
            error.reason,
        ),
        LearnerError::InvalidDemonstrations(reason) => FfiError::invalid_argument("demonstrations", reason),
        LearnerError::NoValidDemonstration { evaluations } => {
            FfiError::invalid_argument("demonstrations", no_valid_demonstration(&evaluations))
        }
        LearnerError::Cancelled { .. } => FfiError {
            status: gmc_status::Cancelled,
            message,
        },
        LearnerError::Evaluate { error, .. } | LearnerError::Exploration { error, .. } => FfiError {
            message,
            ..evaluate_error(error)
        },
        LearnerError::Sampler(error) => FfiError {
            status: match error {
                SamplerError::InvalidParameter(_) => gmc_status::InvalidArgument,
                SamplerError::Step { .. } => gmc_status::NumericalError,
            },
            message,
        },
    }
}

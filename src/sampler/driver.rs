//! The driver every API uses: one chain on a state space with its target, parameters, seeded
//! generator, burn-in (adaptation) and statistics.

use std::cell::Cell;
use std::time::{Duration, Instant};

use nalgebra::DMatrix;
use rand::seq::index;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::centred_gaussian::CentredGaussian;
use super::region_estimate::estimate_region_covariances;
use super::{
    ChainState, DartRegion, Darting, GaussianRandomWalk, Kameleon, KameleonParams, KameleonState,
    LocalStepInfo, LogDensity, ParamError, Phase, PoseRandomWalk, SamplerError, StepError, SymmetricProposal,
    TARGET_ACCEPTANCE, TargetError, random_walk,
};
use crate::kernel::{DualQuaternionKernel, GaussianKernel, Kernel, median_heuristic_width};
use crate::space::{EuclideanSpace, PoseSpace, StateSpace};

/// The burn-in length of [`SamplerParams::new`].
pub const DEFAULT_BURN_IN: usize = 1000;
/// The dart radius ω of the paper.
pub const DEFAULT_DART_RADIUS: f64 = 0.7;
/// The dart probability `P_check` of the paper.
pub const DEFAULT_DART_PROBABILITY: f64 = 0.5;

/// The local move of the combined kernel.
#[derive(Clone, Debug)]
pub enum LocalAlgorithm<K, Q> {
    /// Random-walk Metropolis–Hastings with a symmetric proposal.
    RandomWalk(Q),
    /// MCMC Kameleon with a kernel (whose width is kept unless `params.median_heuristic`).
    Kameleon {
        /// The kernel `k`.
        kernel: K,
        /// Noise, scale, subsample size and adaptation.
        params: KameleonParams,
    },
}

/// Generalized Darting between regions around known modes.
#[derive(Clone, Debug, PartialEq)]
pub struct DartingParams<P> {
    /// The modes `μ_i` (for the learner, the demonstrations).
    pub modes: Vec<P>,
    /// One covariance per mode (`d × d`, in the chart at the mode), or `None`: estimated during
    /// burn-in and fixed after it (see [`Sampler`]).
    pub covariances: Option<Vec<DMatrix<f64>>>,
    /// ω, the radius of the regions in standard deviations.
    pub radius: f64,
    /// `P_check`, the probability of a dart in each iteration.
    pub probability: f64,
}

impl<P> DartingParams<P> {
    /// Darting between `modes` with covariances estimated during burn-in and the paper's
    /// ω = 0.7 and `P_check` = 0.5.
    pub fn new(modes: Vec<P>) -> Self {
        Self {
            modes,
            covariances: None,
            radius: DEFAULT_DART_RADIUS,
            probability: DEFAULT_DART_PROBABILITY,
        }
    }
}

/// Everything a [`Sampler`] is built from besides its space, target and start.
#[derive(Clone, Debug)]
pub struct SamplerParams<P, K, Q> {
    /// The local move.
    pub local: LocalAlgorithm<K, Q>,
    /// Darting, or `None`.
    pub darting: Option<DartingParams<P>>,
    /// Iterations of burn-in, run by the first [`Sampler::run`] before any sample is given out.
    pub burn_in: usize,
    /// Seed of the chain's ChaCha8 generator: the same seed, parameters and target give the
    /// same chain (on any platform, for a given graspmc version).
    pub seed: u64,
    /// Points the Kameleon subsample is drawn from besides the chain's history (the rough
    /// sketch); unused by the random walk.
    pub sketch: Vec<P>,
}

impl<P, K, Q> SamplerParams<P, K, Q> {
    /// `local` alone: no darting, [`DEFAULT_BURN_IN`], seed 0, no sketch.
    pub fn new(local: LocalAlgorithm<K, Q>) -> Self {
        Self {
            local,
            darting: None,
            burn_in: DEFAULT_BURN_IN,
            seed: 0,
            sketch: Vec::new(),
        }
    }
}

/// Which kind of iteration [`Sampler::advance`] ran.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Iteration {
    /// A burn-in iteration: its state is not a sample.
    BurnIn,
    /// A sampling iteration: its state, [`Sampler::state`], is the next sample.
    Sample,
}

/// How the moves of one phase went.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MoveCounts {
    /// Completed iterations.
    pub iterations: u64,
    /// Local (random-walk or Kameleon) steps, including draws that left the chart.
    pub local_proposals: u64,
    /// Accepted local steps.
    pub local_accepted: u64,
    /// Darts tried, including those from outside every region.
    pub darts_attempted: u64,
    /// Accepted darts.
    pub darts_accepted: u64,
    /// Darts tried from a state in no region (`n(x) = 0`): counted, rejected moves.
    pub darts_outside_regions: u64,
}

/// What a [`Sampler`] has done so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SamplerStats {
    /// Moves during burn-in.
    pub burn_in: MoveCounts,
    /// Moves after burn-in: each of these iterations gave one sample.
    pub sampling: MoveCounts,
    /// Target evaluations, the start point's and failed ones included.
    pub target_evaluations: u64,
    /// Time spent in [`Sampler::new`] and [`Sampler::run`].
    pub elapsed: Duration,
}

/// A chain on a state space: the combined kernel of docs/design.md, "Samplers" (with
/// probability `P_check` a dart, else a local random-walk or Kameleon step), burn-in and
/// statistics.
///
/// # Burn-in
/// The first [`Sampler::run`] first runs `burn_in` iterations, during which
/// - a Kameleon chain redraws its subsample `z` of `n` points before every iteration from the
///   sketch plus the chain's history so far (and, with `median_heuristic`, resets the kernel
///   width), and learns `ν` if asked;
/// - dart covariances that were not given are estimated: the first half of burn-in takes local
///   steps only; then a shared covariance (the second moment of the chart coordinates of those
///   states about their nearest mode, nearest in the plain chart norm) makes provisional
///   regions for the second half, with darting on; at the end each mode gets the second moment
///   of the second half's states assigned to it (nearest in the provisional Mahalanobis norm)
///   when it has at least [`MIN_SAMPLES_PER_DIMENSION`](super::MIN_SAMPLES_PER_DIMENSION)` · d`
///   of them, else the pooled estimate of all of them.
///
/// At the end of burn-in the Kameleon subsample is drawn one last time and everything is
/// frozen: from then on the chain is a true MH chain, and its states are the samples.
///
/// # Errors and continuation
/// A failing target stops a run with [`SamplerError::Step`]; the samples given out so far
/// stand, the chain stays at its last state, and the next `run` continues from there. Runs can
/// be continued at will: `run(a)` then `run(b)` gives the same chain as `run(a + b)`.
pub struct Sampler<S: StateSpace, T, K, Q> {
    space: S,
    target: T,
    local: Local<S, K, Q>,
    darting: DartingStage<S>,
    rng: ChaCha8Rng,
    burn_in: usize,
    burned_in: bool,
    sketch: Vec<S::Point>,
    /// The chain's states during burn-in (emptied after it).
    history: Vec<S::Point>,
    stats: SamplerStats,
}

/// The sampler of the C API and the validation tests: R^d, Gaussian kernel, Gaussian walk.
pub type EuclideanSampler<T> = Sampler<EuclideanSpace, T, GaussianKernel, GaussianRandomWalk>;

/// The sampler of the grasp learner: poses, dual-quaternion kernel, Gaussian × vMF walk.
pub type PoseSampler<T> = Sampler<PoseSpace, T, DualQuaternionKernel, PoseRandomWalk>;

enum Local<S: StateSpace, K, Q> {
    RandomWalk {
        proposal: Q,
        state: ChainState<S::Point>,
    },
    Kameleon {
        kameleon: Kameleon<S, K>,
        params: KameleonParams,
        state: KameleonState<S::Point>,
        scale_learner: ScaleLearner,
    },
}

enum DartingStage<S: StateSpace> {
    Off,
    /// Covariances to be estimated: local steps only until the middle of burn-in.
    Waiting {
        modes: Vec<S::Point>,
        radius: f64,
        probability: f64,
    },
    /// Regions with the shared estimate, in the second half of burn-in; `from` is the index of
    /// the first history entry of that half.
    Provisional {
        darting: Darting<S>,
        shared: CentredGaussian,
        from: usize,
        probability: f64,
    },
    Fixed {
        darting: Darting<S>,
        probability: f64,
    },
}

impl<S: StateSpace, K, Q> Local<S, K, Q> {
    fn chain(&self) -> &ChainState<S::Point> {
        match self {
            Local::RandomWalk { state, .. } => state,
            Local::Kameleon { state, .. } => &state.chain,
        }
    }

    /// Puts the chain at `chain` (a start or an accepted dart; Kameleon recomputes `R` there).
    fn move_to(&mut self, chain: ChainState<S::Point>) {
        match self {
            Local::RandomWalk { state, .. } => *state = chain,
            Local::Kameleon { state, .. } => *state = KameleonState::new(chain),
        }
    }
}

/// Robbins–Monro on `log ν`: `log ν += t^(−0.6) (a_t − 0.234)` with `a_t` the acceptance
/// probability of local step `t`.
struct ScaleLearner {
    log_scale: f64,
    updates: u64,
}

impl ScaleLearner {
    fn update(&mut self, acceptance_probability: f64) -> f64 {
        self.updates += 1;
        let rate = (self.updates as f64).powf(-0.6);
        self.log_scale =
            (self.log_scale + rate * (acceptance_probability - TARGET_ACCEPTANCE)).clamp(-30.0, 30.0);
        self.log_scale.exp()
    }
}

/// Counts the evaluations of a target.
struct Counted<'a, T> {
    target: &'a T,
    evaluations: &'a Cell<u64>,
}

impl<P, T: LogDensity<P>> LogDensity<P> for Counted<'_, T> {
    fn log_density(&self, x: &P) -> Result<f64, TargetError> {
        self.evaluations.set(self.evaluations.get() + 1);
        self.target.log_density(x)
    }
}

impl<S, T, K, Q> Sampler<S, T, K, Q>
where
    S: StateSpace,
    T: LogDensity<S::Point>,
    K: Kernel<S::Point>,
    Q: SymmetricProposal<S::Point>,
{
    /// A chain at `start`. Checks the parameters and evaluates the target at `start` (which
    /// may be outside the support: the first proposal inside it is then accepted).
    pub fn new(
        space: S,
        target: T,
        start: S::Point,
        params: SamplerParams<S::Point, K, Q>,
    ) -> Result<Self, SamplerError> {
        let started = Instant::now();
        if !space.contains(&start) {
            return Err(ParamError::new("start", "is not a finite point of the space's dimension").into());
        }
        if !params.sketch.iter().all(|x| space.contains(x)) {
            return Err(
                ParamError::new("sketch", "holds a point that is not a finite point of the space").into(),
            );
        }
        let darting = darting_stage(&space, params.darting, params.burn_in)?;
        // Every parameter is checked before the target is first called; the chain state is
        // filled in after.
        let unevaluated = ChainState {
            point: start.clone(),
            log_density: f64::NAN,
        };
        let mut local = match params.local {
            LocalAlgorithm::RandomWalk(proposal) => Local::RandomWalk {
                proposal,
                state: unevaluated,
            },
            LocalAlgorithm::Kameleon { kernel, params } => {
                if params.subsample_size == 0 {
                    return Err(ParamError::new("subsample", "must be at least 1").into());
                }
                Local::Kameleon {
                    kameleon: Kameleon::new(space.clone(), kernel, &params.noise, params.scale)?,
                    scale_learner: ScaleLearner {
                        log_scale: params.scale.ln(),
                        updates: 0,
                    },
                    params,
                    state: KameleonState::new(unevaluated),
                }
            }
        };
        let evaluations = Cell::new(0);
        let counted = Counted {
            target: &target,
            evaluations: &evaluations,
        };
        let chain = ChainState::at(start, &counted).map_err(|error| SamplerError::Step {
            phase: Phase::Start,
            iteration: 0,
            error: error.into(),
        })?;
        let history = vec![chain.point.clone()];
        local.move_to(chain);
        let stats = SamplerStats {
            target_evaluations: evaluations.get(),
            elapsed: started.elapsed(),
            ..SamplerStats::default()
        };
        Ok(Self {
            space,
            target,
            local,
            darting,
            rng: ChaCha8Rng::seed_from_u64(params.seed),
            burn_in: params.burn_in,
            burned_in: false,
            sketch: params.sketch,
            history,
            stats,
        })
    }

    /// Runs the burn-in if it has not run yet, then `iterations` more iterations, calling
    /// `on_sample` with the state after each of them.
    ///
    /// On an error the samples given to `on_sample` stand and the chain can be run on.
    pub fn run(
        &mut self,
        iterations: usize,
        mut on_sample: impl FnMut(&S::Point),
    ) -> Result<(), SamplerError> {
        let mut samples = 0;
        while samples < iterations {
            if self.advance()? == Iteration::Sample {
                on_sample(&self.state().point);
                samples += 1;
            }
        }
        Ok(())
    }

    /// Runs one iteration: the next burn-in iteration while burn-in lasts (finishing burn-in
    /// after its last one), else one sampling iteration, whose state is then [`Sampler::state`].
    ///
    /// `run(n, ..)` is `advance` until `n` samples came out; drivers that report progress or
    /// may stop between iterations call this directly.
    pub fn advance(&mut self) -> Result<Iteration, SamplerError> {
        let started = Instant::now();
        let result = self.advance_untimed();
        self.stats.elapsed += started.elapsed();
        result
    }

    fn advance_untimed(&mut self) -> Result<Iteration, SamplerError> {
        if !self.burned_in {
            let done = self.stats.burn_in.iterations;
            let failed = |iteration| {
                move |error| SamplerError::Step {
                    phase: Phase::BurnIn,
                    iteration,
                    error,
                }
            };
            let burning = done < self.burn_in as u64;
            if burning {
                self.adapt(done as usize).map_err(failed(done + 1))?;
                self.iterate(Phase::BurnIn).map_err(failed(done + 1))?;
                self.history.push(self.state().point.clone());
            }
            if self.stats.burn_in.iterations == self.burn_in as u64 {
                self.finish_burn_in()
                    .map_err(failed(self.stats.burn_in.iterations))?;
            }
            if burning {
                return Ok(Iteration::BurnIn);
            }
        }
        self.iterate(Phase::Sampling)
            .map_err(|error| SamplerError::Step {
                phase: Phase::Sampling,
                iteration: self.stats.sampling.iterations + 1,
                error,
            })?;
        Ok(Iteration::Sample)
    }

    /// The current state.
    pub fn state(&self) -> &ChainState<S::Point> {
        self.local.chain()
    }

    /// What the chain has done so far.
    pub fn stats(&self) -> &SamplerStats {
        &self.stats
    }

    /// Whether the burn-in is over (the next iteration gives a sample).
    pub fn is_burned_in(&self) -> bool {
        self.burned_in
    }

    /// The state space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The target.
    pub fn target(&self) -> &T {
        &self.target
    }

    /// The Kameleon proposal (subsample, `ν`, kernel width), for a Kameleon chain.
    pub fn kameleon(&self) -> Option<&Kameleon<S, K>> {
        match &self.local {
            Local::RandomWalk { .. } => None,
            Local::Kameleon { kameleon, .. } => Some(kameleon),
        }
    }

    /// The dart regions in use: provisional during the second half of burn-in when they are
    /// estimated, fixed after it; `None` without darting or before they exist.
    pub fn darting(&self) -> Option<&Darting<S>> {
        match &self.darting {
            DartingStage::Off | DartingStage::Waiting { .. } => None,
            DartingStage::Provisional { darting, .. } | DartingStage::Fixed { darting, .. } => Some(darting),
        }
    }

    /// Burn-in work before burn-in iteration `done` (0-based): the Kameleon subsample, and the
    /// switch to provisional dart regions at the middle.
    fn adapt(&mut self, done: usize) -> Result<(), StepError> {
        if done == self.burn_in / 2
            && let DartingStage::Waiting {
                modes,
                radius,
                probability,
            } = &self.darting
        {
            let (radius, probability) = (*radius, *probability);
            let estimate =
                estimate_region_covariances(&self.space, modes, &self.history, |xi| xi.norm_squared());
            let shared = estimate.pooled.ok_or_else(|| {
                StepError::Numerical(
                    "the dart covariances could not be estimated: the chain hardly moved in the first half \
                     of burn-in (give dart covariances, or a longer burn-in)"
                        .to_owned(),
                )
            })?;
            let darting = regions(&self.space, modes, |_| shared.clone(), radius)?;
            self.darting = DartingStage::Provisional {
                darting,
                shared: CentredGaussian::new(shared).expect("the pooled estimate is positive definite"),
                from: self.history.len(),
                probability,
            };
        }
        self.draw_subsample();
        Ok(())
    }

    fn finish_burn_in(&mut self) -> Result<(), StepError> {
        if let DartingStage::Provisional {
            darting,
            shared,
            from,
            probability,
        } = &self.darting
        {
            let probability = *probability;
            let modes: Vec<S::Point> = darting.regions().iter().map(|r| r.mode().clone()).collect();
            let estimate = estimate_region_covariances(&self.space, &modes, &self.history[*from..], |xi| {
                shared.standardise(xi).norm_squared()
            });
            let fallback = estimate
                .pooled
                .unwrap_or_else(|| darting.regions()[0].covariance());
            let fixed = regions(
                &self.space,
                &modes,
                |i| estimate.per_mode[i].clone().unwrap_or_else(|| fallback.clone()),
                darting.radius(),
            )?;
            self.darting = DartingStage::Fixed {
                darting: fixed,
                probability,
            };
        }
        self.draw_subsample();
        self.burned_in = true;
        self.history = Vec::new();
        self.sketch = Vec::new();
        Ok(())
    }

    /// Draws the Kameleon subsample from the sketch and the history (uniformly, without
    /// replacement) and applies the median heuristic.
    fn draw_subsample(&mut self) {
        let Local::Kameleon { kameleon, params, .. } = &mut self.local else {
            return;
        };
        let pool = self.sketch.len() + self.history.len();
        let chosen = index::sample(&mut self.rng, pool, params.subsample_size.min(pool));
        let subsample: Vec<S::Point> = chosen
            .iter()
            .map(|i| match i.checked_sub(self.sketch.len()) {
                None => self.sketch[i].clone(),
                Some(h) => self.history[h].clone(),
            })
            .collect();
        if params.median_heuristic
            && let Some(width) = median_heuristic_width(kameleon.kernel(), &subsample)
        {
            kameleon.set_kernel_width(width);
        }
        kameleon.set_subsample(subsample);
    }

    /// One iteration of the combined kernel.
    fn iterate(&mut self, phase: Phase) -> Result<(), StepError> {
        let evaluations = Cell::new(0);
        let result = self.iterate_counted(phase, &evaluations);
        self.stats.target_evaluations += evaluations.get();
        result
    }

    fn iterate_counted(&mut self, phase: Phase, evaluations: &Cell<u64>) -> Result<(), StepError> {
        let target = Counted {
            target: &self.target,
            evaluations,
        };
        let darting = match &self.darting {
            DartingStage::Provisional {
                darting, probability, ..
            }
            | DartingStage::Fixed { darting, probability } => Some((darting, *probability)),
            DartingStage::Off | DartingStage::Waiting { .. } => None,
        };
        let dart = darting.filter(|(_, probability)| self.rng.random::<f64>() < *probability);
        let counts = match phase {
            Phase::Sampling => &mut self.stats.sampling,
            Phase::BurnIn | Phase::Start => &mut self.stats.burn_in,
        };
        if let Some((darting, _)) = dart {
            let (next, info) = darting.step(&mut self.rng, self.local.chain(), &target)?;
            counts.darts_attempted += 1;
            counts.darts_outside_regions += u64::from(info.regions_containing == 0);
            if info.accepted {
                counts.darts_accepted += 1;
                self.local.move_to(next);
            }
        } else {
            let info = local_step(&mut self.local, &mut self.rng, &target, phase)?;
            counts.local_proposals += 1;
            counts.local_accepted += u64::from(info.accepted);
        }
        counts.iterations += 1;
        Ok(())
    }
}

/// One local step, with the scale learning of burn-in.
fn local_step<S, K, Q, T>(
    local: &mut Local<S, K, Q>,
    rng: &mut ChaCha8Rng,
    target: &T,
    phase: Phase,
) -> Result<LocalStepInfo<S::Point>, StepError>
where
    S: StateSpace,
    K: Kernel<S::Point>,
    Q: SymmetricProposal<S::Point>,
    T: LogDensity<S::Point>,
{
    match local {
        Local::RandomWalk { proposal, state } => {
            let (next, info) = random_walk::step(proposal, rng, state, target)?;
            *state = next;
            Ok(info)
        }
        Local::Kameleon {
            kameleon,
            params,
            state,
            scale_learner,
        } => {
            let (next, info) = kameleon.step(rng, state, target)?;
            *state = next;
            if phase == Phase::BurnIn && params.learn_scale {
                kameleon.set_scale(scale_learner.update(info.acceptance_probability));
            }
            Ok(info)
        }
    }
}

/// Checks the darting parameters and sets up darting's first stage.
fn darting_stage<S: StateSpace>(
    space: &S,
    params: Option<DartingParams<S::Point>>,
    burn_in: usize,
) -> Result<DartingStage<S>, ParamError> {
    let Some(params) = params else {
        return Ok(DartingStage::Off);
    };
    if !(0.0..=1.0).contains(&params.probability) {
        return Err(ParamError::new(
            "dart_probability",
            format!("must be in [0, 1], not {}", params.probability),
        ));
    }
    if params.probability == 0.0 {
        return Ok(DartingStage::Off);
    }
    if params.modes.is_empty() {
        return Err(ParamError::new("dart_modes", "darting needs at least one mode"));
    }
    if !params.modes.iter().all(|m| space.contains(m)) {
        return Err(ParamError::new(
            "dart_modes",
            "holds a point that is not a finite point of the space",
        ));
    }
    if !(params.radius.is_finite() && params.radius > 0.0) {
        return Err(ParamError::new(
            "dart_radius",
            format!("must be finite and positive, not {}", params.radius),
        ));
    }
    match params.covariances {
        Some(covariances) => {
            if covariances.len() != params.modes.len() {
                return Err(ParamError::new(
                    "dart_covariances",
                    format!(
                        "{} covariances for {} modes",
                        covariances.len(),
                        params.modes.len()
                    ),
                ));
            }
            let darting = regions(space, &params.modes, |i| covariances[i].clone(), params.radius)?;
            Ok(DartingStage::Fixed {
                darting,
                probability: params.probability,
            })
        }
        None if burn_in < 2 => Err(ParamError::new(
            "burn_in",
            format!("must be at least 2 to estimate the dart covariances, not {burn_in}"),
        )),
        None => Ok(DartingStage::Waiting {
            modes: params.modes,
            radius: params.radius,
            probability: params.probability,
        }),
    }
}

/// Regions from estimated covariances: they are symmetric and positive definite by
/// construction, so a refusal is a numerical failure.
impl From<ParamError> for StepError {
    fn from(error: ParamError) -> Self {
        StepError::Numerical(format!("estimated dart regions were refused: {error}"))
    }
}

fn regions<S: StateSpace>(
    space: &S,
    modes: &[S::Point],
    covariance: impl Fn(usize) -> DMatrix<f64>,
    radius: f64,
) -> Result<Darting<S>, ParamError> {
    let regions = modes
        .iter()
        .enumerate()
        .map(|(i, mode)| DartRegion::new(mode.clone(), covariance(i)))
        .collect::<Result<Vec<_>, _>>()?;
    Darting::new(space.clone(), regions, radius)
}

//! The driver every API uses: one chain on a state space with its target, seeded generator,
//! burn-in adaptation, frozen kernel and statistics.

use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::target::{AuxOf, ErrorOf};
use super::{
    Adaptation, ChainState, Darting, GaussianRandomWalk, Kameleon, LogDensity, Mixture, MixtureInfo,
    MixtureState, MixtureStep, Phase, PoseRandomWalk, SamplerError, SamplerParams, StepError,
    SymmetricProposal,
};
use crate::kernel::{DualQuaternionKernel, GaussianKernel, Kernel};
use crate::space::{EuclideanSpace, PoseSpace, StateSpace};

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

impl MoveCounts {
    /// The counts of two sets of moves together (of several chains).
    pub fn combined(&self, other: &Self) -> Self {
        Self {
            iterations: self.iterations + other.iterations,
            local_proposals: self.local_proposals + other.local_proposals,
            local_accepted: self.local_accepted + other.local_accepted,
            darts_attempted: self.darts_attempted + other.darts_attempted,
            darts_accepted: self.darts_accepted + other.darts_accepted,
            darts_outside_regions: self.darts_outside_regions + other.darts_outside_regions,
        }
    }

    fn count<P, A>(&mut self, info: &MixtureInfo<P, A>) {
        match info {
            MixtureInfo::Local(info) => {
                self.local_proposals += 1;
                self.local_accepted += u64::from(info.accepted);
            }
            MixtureInfo::Dart(info) => {
                self.darts_attempted += 1;
                self.darts_accepted += u64::from(info.accepted);
                self.darts_outside_regions += u64::from(info.regions_containing == 0);
            }
        }
        self.iterations += 1;
    }
}

/// What a [`Sampler`] has done so far.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SamplerStats {
    /// Moves during burn-in.
    pub burn_in: MoveCounts,
    /// Moves after burn-in: each of these iterations gave one sample.
    pub sampling: MoveCounts,
    /// Target evaluations made by the sampler, failed ones included (and the start point's,
    /// when [`Sampler::new`] evaluated it).
    pub target_evaluations: u64,
    /// Time spent in [`Sampler::new`] and [`Sampler::run`].
    pub elapsed: Duration,
}

impl SamplerStats {
    /// What two chains did together.
    pub fn combined(&self, other: &Self) -> Self {
        Self {
            burn_in: self.burn_in.combined(&other.burn_in),
            sampling: self.sampling.combined(&other.sampling),
            target_evaluations: self.target_evaluations + other.target_evaluations,
            elapsed: self.elapsed + other.elapsed,
        }
    }
}

/// The outcome of one [`Sampler::advance`] with target `T`: which kind of iteration it was and
/// what its step did, or the error.
pub type Advance<P, T> = Result<(Iteration, MixtureInfo<P, AuxOf<P, T>>), SamplerError<ErrorOf<P, T>>>;

/// A chain on a state space: the combined kernel ([`Mixture`]: with probability `P_check` a
/// dart, else a local random-walk or Kameleon step), its burn-in ([`Adaptation`]), then the
/// frozen kernel, with statistics.
///
/// The first [`Sampler::run`] first runs `burn_in` iterations of adaptation; from then on the
/// chain is a true MH chain, and its states are the samples.
///
/// # Errors and continuation
/// A failing target stops a run with [`SamplerError::Step`]; the samples given out so far
/// stand, the chain stays at its last state, and the next `run` continues from there. Runs can
/// be continued at will: `run(a)` then `run(b)` gives the same chain as `run(a + b)`.
pub struct Sampler<S: StateSpace, T: LogDensity<S::Point>, K, Q> {
    space: S,
    target: T,
    kernel: Mixture<S, K, Q>,
    /// `Some` until burn-in is over.
    adaptation: Option<Adaptation<S>>,
    state: MixtureState<S::Point, T::Aux>,
    rng: ChaCha8Rng,
    stats: SamplerStats,
}

/// The sampler of the C API and the validation tests: R^d, Gaussian kernel, Gaussian walk.
pub type EuclideanSampler<T> = Sampler<EuclideanSpace, T, GaussianKernel, GaussianRandomWalk>;

/// The sampler of the grasp learner: poses, dual-quaternion kernel, Gaussian × vMF walk.
pub type PoseSampler<T> = Sampler<PoseSpace, T, DualQuaternionKernel, PoseRandomWalk>;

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
    ) -> Result<Self, SamplerError<T::Error>> {
        let started = Instant::now();
        let seed = params.seed;
        // Every parameter is checked before the target is first called.
        let (adaptation, kernel) = Adaptation::new(space.clone(), &start, params)?;
        let chain = ChainState::at(start, &target).map_err(|error| SamplerError::Step {
            phase: Phase::Start,
            iteration: 0,
            error,
        })?;
        let mut sampler = Self::assemble(space, target, chain, kernel, adaptation, seed);
        sampler.stats.target_evaluations = 1;
        sampler.stats.elapsed = started.elapsed();
        Ok(sampler)
    }

    /// A chain at `start`, a state the caller evaluated with `target`: as [`Sampler::new`]
    /// without evaluating it again (nor counting it in the statistics).
    pub fn from_state(
        space: S,
        target: T,
        start: ChainState<S::Point, T::Aux>,
        params: SamplerParams<S::Point, K, Q>,
    ) -> Result<Self, SamplerError<T::Error>> {
        let started = Instant::now();
        let seed = params.seed;
        let (adaptation, kernel) = Adaptation::new(space.clone(), &start.point, params)?;
        let mut sampler = Self::assemble(space, target, start, kernel, adaptation, seed);
        sampler.stats.elapsed = started.elapsed();
        Ok(sampler)
    }

    fn assemble(
        space: S,
        target: T,
        chain: ChainState<S::Point, T::Aux>,
        kernel: Mixture<S, K, Q>,
        adaptation: Adaptation<S>,
        seed: u64,
    ) -> Self {
        Self {
            state: kernel.init(chain),
            space,
            target,
            kernel,
            adaptation: Some(adaptation),
            rng: ChaCha8Rng::seed_from_u64(seed),
            stats: SamplerStats::default(),
        }
    }

    /// Runs the burn-in if it has not run yet, then `iterations` more iterations, calling
    /// `on_sample` with the state after each of them.
    ///
    /// On an error the samples given to `on_sample` stand and the chain can be run on.
    pub fn run(
        &mut self,
        iterations: usize,
        mut on_sample: impl FnMut(&S::Point),
    ) -> Result<(), SamplerError<T::Error>> {
        let mut samples = 0;
        while samples < iterations {
            if self.advance()?.0 == Iteration::Sample {
                on_sample(&self.state().point);
                samples += 1;
            }
        }
        Ok(())
    }

    /// Runs one iteration: the next burn-in iteration while burn-in lasts (freezing the kernel
    /// after its last one), else one sampling iteration, whose state is then
    /// [`Sampler::state`]. Returns which it was and what its step did.
    ///
    /// `run(n, ..)` is `advance` until `n` samples came out; drivers that report progress, may
    /// stop between iterations or look at every proposal call this directly.
    pub fn advance(&mut self) -> Advance<S::Point, T> {
        let started = Instant::now();
        let result = self.advance_untimed();
        self.stats.elapsed += started.elapsed();
        result
    }

    fn advance_untimed(&mut self) -> Advance<S::Point, T> {
        if let Some(adaptation) = self.adaptation.as_mut()
            && !adaptation.is_finished()
        {
            let iteration = adaptation.iterations() as u64 + 1;
            let stepped = adaptation.step(&mut self.kernel, &mut self.rng, &self.state, &self.target);
            let advanced = self.take_step(stepped, Phase::BurnIn, iteration)?;
            self.finish_burn_in()?;
            return Ok(advanced);
        }
        // Only due here for a burn-in of 0 iterations, or after freezing failed.
        self.finish_burn_in()?;
        let iteration = self.stats.sampling.iterations + 1;
        let stepped = self.kernel.step(&mut self.rng, &self.state, &self.target);
        self.take_step(stepped, Phase::Sampling, iteration)
    }

    /// Counts a step's evaluations and moves and takes its state.
    fn take_step(
        &mut self,
        stepped: MixtureStep<S::Point, T>,
        phase: Phase,
        iteration: u64,
    ) -> Advance<S::Point, T> {
        match stepped {
            Ok((next, info)) => {
                self.stats.target_evaluations += u64::from(info.proposal().is_some());
                let (counts, kind) = match phase {
                    Phase::Sampling => (&mut self.stats.sampling, Iteration::Sample),
                    Phase::BurnIn | Phase::Start => (&mut self.stats.burn_in, Iteration::BurnIn),
                };
                counts.count(&info);
                self.state = next;
                Ok((kind, info))
            }
            Err(error) => {
                let evaluated = matches!(error, StepError::Target(_) | StepError::InvalidValue(_));
                self.stats.target_evaluations += u64::from(evaluated);
                Err(SamplerError::Step {
                    phase,
                    iteration,
                    error,
                })
            }
        }
    }

    /// Freezes the kernel once every burn-in iteration ran; kept for a retry if that fails.
    fn finish_burn_in(&mut self) -> Result<(), SamplerError<T::Error>> {
        let Some(adaptation) = self.adaptation.as_mut().filter(|a| a.is_finished()) else {
            return Ok(());
        };
        let iteration = adaptation.burn_in() as u64;
        self.state = adaptation
            .finish(&mut self.kernel, &mut self.rng, self.state.chain().clone())
            .map_err(|error| SamplerError::Step {
                phase: Phase::BurnIn,
                iteration,
                error,
            })?;
        self.adaptation = None;
        Ok(())
    }

    /// The current state.
    pub fn state(&self) -> &ChainState<S::Point, T::Aux> {
        self.state.chain()
    }

    /// What the chain has done so far.
    pub fn stats(&self) -> &SamplerStats {
        &self.stats
    }

    /// Whether the burn-in is over (the next iteration gives a sample).
    pub fn is_burned_in(&self) -> bool {
        self.adaptation.is_none()
    }

    /// The state space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The target.
    pub fn target(&self) -> &T {
        &self.target
    }

    /// The combined kernel: adapted during burn-in, frozen after it.
    pub fn kernel(&self) -> &Mixture<S, K, Q> {
        &self.kernel
    }

    /// The Kameleon proposal (subsample, `ν`, kernel width), for a Kameleon chain.
    pub fn kameleon(&self) -> Option<&Kameleon<S, K>> {
        self.kernel.kameleon()
    }

    /// The dart regions in use: provisional during the second half of burn-in when they are
    /// estimated, fixed after it; `None` without darting or before they exist.
    pub fn darting(&self) -> Option<&Darting<S>> {
        self.kernel.darts().map(|darts| &darts.darting)
    }
}

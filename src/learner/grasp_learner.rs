//! The grasp learner: chains on grasp poses whose target is the grasp quality, started at the
//! demonstrations, with Kameleon (or random-walk) local moves and darts between regions around
//! the demonstrations, and the default learner's exploration beside them.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::{Duration, Instant};

use nalgebra::{DMatrix, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::explore::Explorer;
use super::found::FoundSet;
use super::grasps::GraspSet;
use super::sketch::{SketchProgress, check_demonstrations, refuse_all_invalid};
use super::{
    ChainStarts, FoundGrasp, GraspDensity, LearnedGrasp, LearnerAlgorithm, LearnerError, LearnerOptions,
    RegionCovariances, RoughSketch, SearchPhase, WalkSteps, position_hull_area,
};
use crate::evaluate::{EvaluationCounts, EvaluationTally, GraspEvaluator};
use crate::kernel::Kernel;
use crate::measure::GraspSymmetry;
use crate::pose::Pose;
use crate::sampler::{
    ChainState, DartingParams, Iteration, KameleonParams, LocalAlgorithm, Phase, PoseSampler, Sampler,
    SamplerError, SamplerParams, SamplerStats, estimate_region_covariances,
};
use crate::space::PoseSpace;

/// One post-burn-in state of the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ChainSample {
    /// The grasp pose.
    pub pose: Pose,
    /// Its quality ε (0 for an invalid grasp).
    pub quality: f64,
}

/// Where a run is, given to the progress callback after every iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    /// Burn-in iterations done (of [`Progress::burn_in`]), over the learner's life.
    pub burn_in_done: u64,
    /// Burn-in iterations in all.
    pub burn_in: u64,
    /// Post-burn-in iterations done in this run (of [`Progress::samples_planned`]).
    pub samples_done: u64,
    /// Post-burn-in iterations this run was asked for.
    pub samples_planned: u64,
    /// Distinct valid grasps learned so far (the paper's count), over the learner's life.
    pub distinct_grasps: u64,
    /// Distinct valid grasps among everything evaluated so far (see [`Learner::found`]).
    pub found_grasps: u64,
    /// Evaluations spent so far, everything counted (see [`LearnerStats::evaluations_spent`]).
    pub evaluations_spent: u64,
}

/// How a run ended without an error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RunEnd {
    /// Every iteration asked for ran.
    Completed,
    /// The progress callback asked to stop; the iterations done so far stand.
    Cancelled,
}

/// What a learner did and found.
///
/// Each evaluation is counted once: the demonstrations' and the chain's in
/// [`LearnerStats::evaluations`] (the chain starts at a demonstration without evaluating it
/// again), the sketch's in [`LearnerStats::sketch_evaluations`]. Everything counted
/// (docs/design.md, "The measures"), the learner spent [`LearnerStats::evaluations_spent`]:
/// the sketch's walk (charged to every learner that uses the sketch, given or drawn) and the
/// chain's, burn-in included; the demonstrations' evaluations, the learner's and the sketch's,
/// are its input and are counted apart in [`LearnerStats::demonstration_evaluations`]. Times
/// add up the same way:
/// [`LearnerStats::evaluating_time`] is part of [`LearnerStats::elapsed`], and the sketch's
/// evaluating time part of [`LearnerStats::sketch_elapsed`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnerStats {
    /// Moves, acceptance counts, target evaluations and time of the chain (the demonstrations'
    /// evaluations, its start's included, not counted there).
    pub sampler: SamplerStats,
    /// Verdicts of the demonstrations' evaluations and the chain's.
    pub evaluations: EvaluationCounts,
    /// Time spent building the learner (the sketch it drew excluded) and running it.
    pub elapsed: Duration,
    /// Of [`LearnerStats::elapsed`], the time inside the evaluator.
    pub evaluating_time: Duration,
    /// Demonstrations that are valid grasps for the evaluator.
    pub valid_demonstrations: u64,
    /// Points in the rough sketch (0 for the random walk, which uses none).
    pub sketch_points: u64,
    /// Valid grasps among them.
    pub sketch_valid: u64,
    /// Verdicts of the evaluations made to draw the sketch (zero when it was given).
    pub sketch_evaluations: EvaluationCounts,
    /// Time spent drawing the sketch (zero when it was given).
    pub sketch_elapsed: Duration,
    /// Of [`LearnerStats::sketch_elapsed`], the time inside the evaluator.
    pub sketch_evaluating_time: Duration,
    /// Distinct valid states of the post-burn-in chain: the learned grasps (the paper's count).
    pub distinct_grasps: u64,
    /// Distinct valid grasps among everything the learner evaluated: the sketch's walk,
    /// burn-in, the chain's proposals accepted or not ([`Learner::found`]).
    pub found_grasps: u64,
    /// Evaluations spent, everything counted: the sketch's walk (given or drawn) and the
    /// chain's (burn-in and after), failed ones included; the demonstrations' not.
    pub evaluations_spent: u64,
    /// Evaluations of the demonstrations: the learner's (one each) and, with a sketch, its
    /// walk's starts (one each).
    pub demonstration_evaluations: u64,
    /// The area (m²) of the convex hull of the learned grasps' positions.
    pub grasp_spread: f64,
    /// The kernel width `ℓ` in use (NaN for the random walk).
    pub kernel_width: f64,
    /// `ν` in use (learnt during burn-in; NaN for the random walk).
    pub scale: f64,
}

/// The grasp learner: chains on grasp poses (`T_object_gripper`) whose target is the grasp
/// quality ε of an evaluator (`log π = log ε`, invalid grasps outside the support).
///
/// Built from the evaluator, the demonstrated grasps and [`LearnerOptions`] (graspmc's
/// default learner by default, [`LearnerOptions::paper`] the paper's). The first chain starts
/// at the demonstration of highest quality, and with [`ChainStarts::EachValidDemonstration`]
/// one more at each other valid demonstration; the chains are advanced in turn, one iteration
/// each, and each has the grasp density as its stationary density. The dart regions are
/// centred on the demonstrations; a Kameleon chain draws its subsample from the rough sketch
/// and its own history during burn-in. Runs can be continued: `run(a)` then `run(b)` gives the
/// same chains as `run(a + b)`, and the same seed, options, evaluator and demonstrations give
/// the same chains.
pub struct Learner {
    /// The chains, the first at the best demonstration.
    samplers: Vec<PoseSampler<GraspDensity>>,
    /// The chain the next iteration advances.
    turn: usize,
    /// The exploration beside the chains, when the options ask for one.
    explorer: Option<Explorer>,
    /// Exploration proposals made.
    explored: u64,
    /// The verdicts of the demonstrations' and the chain's evaluations.
    tally: EvaluationTally,
    burn_in: u64,
    valid_demonstrations: u64,
    sketch: Option<RoughSketch>,
    sketch_drawn: bool,
    /// Evaluations of the sketch's walk, charged to this learner.
    sketch_spent: u64,
    /// Evaluations of the demonstrations made by this learner (one each).
    demonstrations: u64,
    elapsed: Duration,
    chain: Vec<ChainSample>,
    grasps: GraspSet,
    found: FoundSet,
}

/// Evaluations spent, everything counted: the sketch's `sketch_spent` and those of `tally`
/// (the chains' and the exploration's) but its `demonstrations`.
fn spent_evaluations(sketch_spent: u64, tally: &EvaluationTally, demonstrations: u64) -> u64 {
    sketch_spent + (tally.counts.total() - demonstrations)
}

/// A chain's state with its exact quality.
fn current_sample(sampler: &PoseSampler<GraspDensity>) -> ChainSample {
    let state = sampler.state();
    ChainSample {
        pose: state.point,
        quality: state.aux.quality,
    }
}

impl Learner {
    /// A learner over `evaluator` from `demonstrations`.
    ///
    /// A Kameleon learner uses `sketch` when given (drawn once and shared by runs that differ
    /// only in their chain options, as the experiment's sweep over `c` does), else draws one
    /// with `options.sketch`; the random walk uses none.
    ///
    /// # Errors
    /// [`LearnerError::InvalidOption`] or [`LearnerError::InvalidDemonstrations`] before any
    /// evaluation; [`LearnerError::NoValidDemonstration`] when every demonstration is an
    /// invalid grasp for the evaluator; [`LearnerError::Evaluate`] when evaluating the
    /// demonstrations or drawing the sketch fails.
    pub fn new(
        evaluator: Arc<dyn GraspEvaluator>,
        demonstrations: &[Pose],
        options: &LearnerOptions,
        sketch: Option<RoughSketch>,
    ) -> Result<Self, LearnerError> {
        Self::with_progress(evaluator, demonstrations, options, sketch, |_| {
            ControlFlow::Continue(())
        })
    }

    /// [`Learner::new`], calling `progress` after every proposal of the sketch it draws;
    /// `ControlFlow::Break` stops the drawing with [`LearnerError::Cancelled`].
    pub fn with_progress(
        evaluator: Arc<dyn GraspEvaluator>,
        demonstrations: &[Pose],
        options: &LearnerOptions,
        sketch: Option<RoughSketch>,
        progress: impl FnMut(&SketchProgress) -> ControlFlow<()>,
    ) -> Result<Self, LearnerError> {
        let started = Instant::now();
        check_demonstrations(demonstrations)?;
        options.check(demonstrations.len())?;
        let local = local_algorithm(options)?;
        let density = GraspDensity::new(Arc::clone(&evaluator));
        let mut tally = EvaluationTally::default();
        let mut states = Vec::with_capacity(demonstrations.len());
        for demonstration in demonstrations {
            let state = tally.record_state(ChainState::at(*demonstration, &density));
            states.push(state.map_err(|error| LearnerError::from_step(error, Some(Phase::Start), 0))?);
        }
        refuse_all_invalid(&states, tally.counts)?;
        let best = (0..states.len()).fold(0, |best, index| {
            if states[index].log_density > states[best].log_density {
                index
            } else {
                best
            }
        });
        let valid_demonstrations = states.iter().filter(|s| s.log_density.is_finite()).count() as u64;
        let states_valid: Vec<bool> = states.iter().map(|s| s.log_density.is_finite()).collect();
        let mut starts = vec![states[best].clone()];
        if options.chains == ChainStarts::EachValidDemonstration {
            starts.extend(
                (0..states.len())
                    .filter(|&index| index != best && states[index].log_density.is_finite())
                    .map(|index| states[index].clone()),
            );
        }

        let (sketch, sketch_drawn) = match (&local, sketch) {
            (LocalAlgorithm::RandomWalk(_), _) => (None, false),
            (LocalAlgorithm::Kameleon { .. }, Some(sketch)) => (Some(sketch), false),
            (LocalAlgorithm::Kameleon { .. }, None) => (
                Some(RoughSketch::build_with_progress(
                    Arc::clone(&evaluator),
                    demonstrations,
                    &options.sketch,
                    progress,
                )?),
                true,
            ),
        };
        let darting = (options.dart_probability > 0.0)
            .then(|| {
                let steps = sketch.as_ref().map_or(options.walk, RoughSketch::steps);
                Ok::<_, LearnerError>(DartingParams {
                    modes: demonstrations.to_vec(),
                    covariances: Some(region_covariances(
                        options,
                        demonstrations,
                        sketch.as_ref(),
                        steps,
                    )?),
                    radius: options.dart_radius,
                    probability: options.dart_probability,
                })
            })
            .transpose()?;
        let params = SamplerParams {
            local,
            darting,
            burn_in: options.burn_in,
            seed: options.seed,
            sketch: sketch.as_ref().map_or_else(Vec::new, |s| s.points().to_vec()),
        };
        // The first chain's generator is seeded with the seed, the others' with draws from it.
        let mut seeds = ChaCha8Rng::seed_from_u64(options.seed);
        let samplers = starts
            .into_iter()
            .enumerate()
            .map(|(index, start)| {
                let seed = if index == 0 {
                    options.seed
                } else {
                    seeds.random::<u64>()
                };
                let params = SamplerParams {
                    seed,
                    ..params.clone()
                };
                Sampler::from_state(PoseSpace, density.clone(), start, params)
                    .map_err(LearnerError::from_sampler)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let valid: Vec<Pose> = demonstrations
            .iter()
            .zip(&states_valid)
            .filter(|(_, valid)| **valid)
            .map(|(pose, _)| *pose)
            .collect();
        let mut explorer = (options.exploration.proposals_per_iteration > 0)
            .then(|| {
                let symmetry = evaluator
                    .gripper()
                    .map_or_else(GraspSymmetry::none, GraspSymmetry::of_gripper);
                Explorer::new(
                    options.exploration,
                    seeds.random::<u64>(),
                    &valid,
                    symmetry.transforms().to_vec(),
                )
            })
            .transpose()?;
        let sketch_elapsed = sketch
            .as_ref()
            .filter(|_| sketch_drawn)
            .map_or(Duration::ZERO, RoughSketch::elapsed);
        let sketch_spent = sketch.as_ref().map_or(0, RoughSketch::spent_evaluations);
        let mut found = FoundSet::excluding(demonstrations);
        for grasp in sketch.as_ref().map_or(&[][..], RoughSketch::found) {
            let new = found.record(&grasp.pose, grasp.quality, grasp.evaluation, grasp.phase);
            if let (true, Some(explorer)) = (new, explorer.as_mut()) {
                explorer.add(grasp.pose);
            }
        }
        Ok(Self {
            samplers,
            turn: 0,
            explorer,
            explored: 0,
            tally,
            burn_in: options.burn_in as u64,
            valid_demonstrations,
            sketch,
            sketch_drawn,
            sketch_spent,
            demonstrations: demonstrations.len() as u64,
            elapsed: started.elapsed().saturating_sub(sketch_elapsed),
            chain: Vec::new(),
            grasps: GraspSet::default(),
            found,
        })
    }

    /// Runs the burn-in if it has not run yet, then `iterations` post-burn-in iterations,
    /// calling `progress` after every iteration; `ControlFlow::Break` stops the run there.
    ///
    /// # Errors
    /// [`LearnerError::Evaluate`] when the evaluator fails, [`LearnerError::Sampler`] on a
    /// numerical failure. Either way the chain and grasps so far stand, and the learner can be
    /// run on from the state before the failing iteration.
    pub fn run(
        &mut self,
        iterations: usize,
        progress: impl FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<RunEnd, LearnerError> {
        let started = Instant::now();
        let ran = self.run_untimed(iterations, progress);
        self.elapsed += started.elapsed();
        ran
    }

    /// Runs on until the learner has spent at least `evaluations` evaluations, everything
    /// counted ([`LearnerStats::evaluations_spent`]; the last iteration may pass it by a few).
    /// Returns at once when it has spent them already.
    ///
    /// # Errors
    /// As [`Learner::run`].
    pub fn run_until_spent(&mut self, evaluations: u64) -> Result<(), LearnerError> {
        if self.evaluations_spent() >= evaluations {
            return Ok(());
        }
        self.run(usize::MAX, |progress| {
            if progress.evaluations_spent >= evaluations {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .map(|_| ())
    }

    fn run_untimed(
        &mut self,
        iterations: usize,
        mut progress: impl FnMut(&Progress) -> ControlFlow<()>,
    ) -> Result<RunEnd, LearnerError> {
        let mut done = 0u64;
        while done < iterations as u64 {
            let advanced = self.samplers[self.turn].advance().map_err(|error| {
                if let SamplerError::Step { error, .. } = &error {
                    self.tally.record_step_error(error);
                }
                LearnerError::from_sampler(error)
            });
            let (iteration, info) = advanced?;
            if let Some(proposal) = info.proposal() {
                self.tally.record_verdict(&proposal.aux);
                let phase = match iteration {
                    Iteration::BurnIn => SearchPhase::BurnIn,
                    Iteration::Sample => SearchPhase::Sampling,
                };
                let spent = self.evaluations_spent();
                let new = self
                    .found
                    .record(&proposal.point, proposal.aux.quality, spent, phase);
                if let Some(explorer) = self.explorer.as_mut() {
                    if new {
                        explorer.add(proposal.point);
                    } else if proposal.aux.quality <= 0.0 {
                        explorer.add_failure(proposal.point);
                    }
                }
            }
            let sample = current_sample(&self.samplers[self.turn]);
            self.turn = (self.turn + 1) % self.samplers.len();
            if iteration == Iteration::Sample {
                self.grasps
                    .visit(&sample.pose, sample.quality, self.chain.len() as u64);
                self.chain.push(sample);
                done += 1;
            }
            // After the chain's state is kept: a failing exploration leaves the chains whole.
            self.explore()?;
            let report = Progress {
                burn_in_done: self.sampler_stats().burn_in.iterations,
                burn_in: self.burn_in * self.samplers.len() as u64,
                samples_done: done,
                samples_planned: iterations as u64,
                distinct_grasps: self.grasps.grasps().len() as u64,
                found_grasps: self.found.grasps().len() as u64,
                evaluations_spent: self.evaluations_spent(),
            };
            if progress(&report).is_break() {
                return Ok(RunEnd::Cancelled);
            }
        }
        Ok(RunEnd::Completed)
    }

    /// The exploration's proposals of one iteration, each evaluated and recorded.
    fn explore(&mut self) -> Result<(), LearnerError> {
        let Some(explorer) = self.explorer.as_mut() else {
            return Ok(());
        };
        for _ in 0..explorer.proposals_per_iteration() {
            let pose = explorer.propose();
            self.explored += 1;
            let state = self
                .tally
                .record_state(ChainState::at(pose, self.samplers[0].target()))
                .map_err(|error| match LearnerError::from_step(error, None, 0) {
                    LearnerError::Evaluate { error, .. } => LearnerError::Exploration {
                        proposal: self.explored,
                        error,
                    },
                    other => other,
                })?;
            let spent = spent_evaluations(self.sketch_spent, &self.tally, self.demonstrations);
            if self
                .found
                .record(&pose, state.aux.quality, spent, SearchPhase::Exploration)
            {
                explorer.add(pose);
            } else if state.aux.quality <= 0.0 {
                explorer.add_failure(pose);
            }
        }
        Ok(())
    }

    /// The post-burn-in states so far, one per iteration: with several chains, theirs in
    /// turn (chain `i`'s `k`-th state at `k · chains + i` once every chain is burnt in).
    pub fn chain(&self) -> &[ChainSample] {
        &self.chain
    }

    /// The learned grasps (distinct valid states of the post-burn-in chain), in the order the
    /// chain first reached them.
    pub fn grasps(&self) -> &[LearnedGrasp] {
        self.grasps.grasps()
    }

    /// Every distinct valid grasp the learner evaluated, in the order first evaluated: the
    /// sketch's walk's, then burn-in's and the chain's proposals, accepted or not (darts
    /// included). Distinct as [`Learner::grasps`] are (1 nm, 1e-9 per quaternion component);
    /// the demonstrations are never among them.
    pub fn found(&self) -> &[FoundGrasp] {
        self.found.grasps()
    }

    /// Evaluations spent so far, everything counted: the sketch's walk (given or drawn), the
    /// chains' and the exploration's, failed ones included; the demonstrations' not.
    pub fn evaluations_spent(&self) -> u64 {
        spent_evaluations(self.sketch_spent, &self.tally, self.demonstrations)
    }

    /// The rough sketch in use (none for the random walk).
    pub fn sketch(&self) -> Option<&RoughSketch> {
        self.sketch.as_ref()
    }

    /// The chains' samplers (their Kameleon proposals and dart regions), the first at the
    /// best demonstration.
    pub fn samplers(&self) -> &[PoseSampler<GraspDensity>] {
        &self.samplers
    }

    /// What the chains did together.
    fn sampler_stats(&self) -> SamplerStats {
        self.samplers
            .iter()
            .fold(SamplerStats::default(), |sum, sampler| {
                sum.combined(sampler.stats())
            })
    }

    /// What the learner did and found so far.
    pub fn stats(&self) -> LearnerStats {
        let positions: Vec<Vector3<f64>> = self.grasps().iter().map(|g| *g.pose.position()).collect();
        let kameleon = self.samplers[0].kameleon();
        let drawn = self.sketch.as_ref().filter(|_| self.sketch_drawn);
        LearnerStats {
            sampler: self.sampler_stats(),
            evaluations: self.tally.counts,
            elapsed: self.elapsed,
            evaluating_time: self.tally.evaluating,
            valid_demonstrations: self.valid_demonstrations,
            sketch_points: self.sketch.as_ref().map_or(0, |s| s.points().len() as u64),
            sketch_valid: self.sketch.as_ref().map_or(0, |s| s.valid_count() as u64),
            sketch_evaluations: drawn.map_or_else(EvaluationCounts::default, RoughSketch::evaluations),
            sketch_elapsed: drawn.map_or(Duration::ZERO, RoughSketch::elapsed),
            sketch_evaluating_time: drawn.map_or(Duration::ZERO, RoughSketch::evaluating_time),
            distinct_grasps: self.grasps().len() as u64,
            found_grasps: self.found.grasps().len() as u64,
            evaluations_spent: self.evaluations_spent(),
            demonstration_evaluations: self.demonstrations
                + self
                    .sketch
                    .as_ref()
                    .map_or(0, |s| s.evaluations().total() - s.spent_evaluations()),
            grasp_spread: position_hull_area(&positions),
            kernel_width: kameleon.map_or(f64::NAN, |k| k.kernel().width()),
            scale: kameleon.map_or(f64::NAN, |k| k.scale()),
        }
    }
}

/// The local move of `options`.
fn local_algorithm(
    options: &LearnerOptions,
) -> Result<LocalAlgorithm<crate::kernel::DualQuaternionKernel, crate::sampler::PoseRandomWalk>, LearnerError>
{
    Ok(match options.algorithm {
        LearnerAlgorithm::RandomWalk => LocalAlgorithm::RandomWalk(options.walk.walk()?),
        LearnerAlgorithm::Kameleon => LocalAlgorithm::Kameleon {
            kernel: options.kernel()?,
            params: KameleonParams {
                scale: options.scale,
                subsample_size: options.subsample_size,
                median_heuristic: options.kernel_width.is_none(),
                learn_scale: options.learn_scale,
                ..KameleonParams::pose(options.position_noise, options.rotation_noise)
            },
        },
    })
}

/// The dart regions' covariances (see [`RegionCovariances`]).
fn region_covariances(
    options: &LearnerOptions,
    demonstrations: &[Pose],
    sketch: Option<&RoughSketch>,
    steps: WalkSteps,
) -> Result<Vec<DMatrix<f64>>, LearnerError> {
    match &options.region_covariances {
        RegionCovariances::Given(covariances) => Ok(covariances.clone()),
        RegionCovariances::FromSketch => {
            let valid: Vec<Pose> = sketch
                .map_or(&[][..], RoughSketch::found)
                .iter()
                .map(|grasp| grasp.pose)
                .collect();
            // Nearest demonstration in walk steps, so metres and radians weigh alike.
            let estimate = estimate_region_covariances(&PoseSpace, demonstrations, &valid, |xi| {
                (xi.rows(0, 3).norm_squared() / steps.position.powi(2))
                    + (xi.rows(3, 3).norm_squared() / steps.rotation.powi(2))
            });
            let fallback = estimate.pooled.unwrap_or_else(|| steps.chart_covariance());
            Ok(estimate
                .per_mode
                .into_iter()
                .map(|own| own.unwrap_or_else(|| fallback.clone()))
                .collect())
        }
    }
}

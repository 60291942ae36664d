//! The rough sketch: random-walk proposals around the demonstrations that seed the Kameleon
//! subsample, at one of three bias levels.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::{Duration, Instant};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use super::found::FoundSet;
use super::{
    Bias, FoundGrasp, GraspDensity, GraspVerdict, LearnerError, SearchPhase, SketchOptions, WalkSteps,
};
use crate::evaluate::EvaluationTally;
use crate::evaluate::{EvaluationCounts, GraspEvaluator};
use crate::pose::Pose;
use crate::sampler::{ChainState, random_walk};
use crate::space::{PoseSpace, StateSpace};

/// The points the Kameleon subsample is first drawn from, with what it took to find them.
///
/// Drawn by random-walk Metropolis–Hastings chains, one from each demonstration, taking turns:
/// every proposal, accepted or not, is a candidate. The impartial sketch keeps
/// [`SketchOptions::size`] invalid proposals (the chains still move through valid grasps, so
/// the proposals surround them); the weak sketch adds the demonstrations; the strong sketch
/// keeps [`SketchOptions::strong_valid`] distinct valid proposals and fills the rest with
/// invalid ones.
#[derive(Clone, Debug)]
pub struct RoughSketch {
    bias: Bias,
    steps: WalkSteps,
    points: Vec<Pose>,
    valid: usize,
    found: FoundSet,
    demonstrations: u64,
    evaluations: EvaluationCounts,
    elapsed: Duration,
    evaluating: Duration,
}

/// Where the drawing of a rough sketch is, given to the progress callback after every
/// proposal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SketchProgress {
    /// Proposals kept in the sketch so far, of [`SketchProgress::size`].
    pub points: usize,
    /// Proposals the sketch holds when full ([`SketchOptions::size`]).
    pub size: usize,
    /// Evaluations made so far (the demonstrations' included), of at most
    /// [`SketchProgress::max_evaluations`].
    pub evaluations: u64,
    /// [`SketchOptions::max_evaluations`].
    pub max_evaluations: usize,
}

impl RoughSketch {
    /// Draws the sketch around `demonstrations` with `evaluator`; reproducible from
    /// `options.seed`.
    ///
    /// Stops after `options.max_evaluations` evaluations even if the sketch is not full: what
    /// was found is kept ([`RoughSketch::valid_count`] tells how many valid grasps a strong
    /// sketch got).
    ///
    /// # Errors
    /// [`LearnerError::InvalidOption`] and [`LearnerError::InvalidDemonstrations`] before any
    /// evaluation; [`LearnerError::NoValidDemonstration`] when every demonstration is an
    /// invalid grasp; [`LearnerError::Evaluate`] when the evaluator fails.
    pub fn build(
        evaluator: Arc<dyn GraspEvaluator>,
        demonstrations: &[Pose],
        options: &SketchOptions,
    ) -> Result<Self, LearnerError> {
        Self::build_with_progress(evaluator, demonstrations, options, |_| ControlFlow::Continue(()))
    }

    /// [`RoughSketch::build`], calling `progress` after every proposal; `ControlFlow::Break`
    /// stops the drawing with [`LearnerError::Cancelled`].
    pub fn build_with_progress(
        evaluator: Arc<dyn GraspEvaluator>,
        demonstrations: &[Pose],
        options: &SketchOptions,
        mut progress: impl FnMut(&SketchProgress) -> ControlFlow<()>,
    ) -> Result<Self, LearnerError> {
        let started = Instant::now();
        options.check()?;
        check_demonstrations(demonstrations)?;
        let walk = options.steps.walk()?;
        let density = GraspDensity::new(evaluator);
        let mut tally = EvaluationTally::default();
        let mut chains = Vec::with_capacity(demonstrations.len());
        for demonstration in demonstrations {
            let state = random_walk::init(*demonstration, &density);
            chains.push(
                tally
                    .record_state(state)
                    .map_err(|error| LearnerError::from_step(error, None, 0))?,
            );
        }
        refuse_all_invalid(&chains, tally.counts)?;

        let wanted_valid = if options.bias == Bias::Strong {
            options.strong_valid
        } else {
            0
        };
        let wanted_invalid = options.size - wanted_valid;
        // Not reserved by the wanted sizes: `max_evaluations` may stop the drawing long before.
        let mut valid = Vec::new();
        let mut invalid = Vec::new();
        let mut found = FoundSet::excluding(demonstrations);
        let demonstration_evaluations = tally.counts.total();
        let mut rng = ChaCha8Rng::seed_from_u64(options.seed);
        let mut turn = 0;
        while (valid.len() < wanted_valid || invalid.len() < wanted_invalid)
            && (tally.counts.total() as usize) < options.max_evaluations
        {
            let chain = &mut chains[turn % demonstrations.len()];
            turn += 1;
            let stepped = random_walk::step(&walk, &mut rng, chain, &density);
            let (next, info) = tally
                .record_step(stepped, |step| step.1.proposal.as_ref())
                .map_err(|error| LearnerError::from_step(error, None, 0))?;
            *chain = next;
            let Some(proposal) = info.proposal else {
                continue;
            };
            if proposal.log_density.is_finite() {
                let spent = tally.counts.total() - demonstration_evaluations;
                let new = found.record(&proposal.point, proposal.aux.quality, spent, SearchPhase::Sketch);
                if new && valid.len() < wanted_valid {
                    valid.push(proposal.point);
                }
            } else if invalid.len() < wanted_invalid {
                invalid.push(proposal.point);
            }
            let report = SketchProgress {
                points: valid.len() + invalid.len(),
                size: options.size,
                evaluations: tally.counts.total(),
                max_evaluations: options.max_evaluations,
            };
            if progress(&report).is_break() {
                return Err(LearnerError::Cancelled {
                    evaluations: tally.counts,
                });
            }
        }
        if options.bias == Bias::Weak {
            valid.extend_from_slice(demonstrations);
        }
        let valid_count = valid.len();
        valid.append(&mut invalid);
        Ok(Self {
            bias: options.bias,
            steps: options.steps,
            points: valid,
            valid: valid_count,
            found,
            demonstrations: demonstration_evaluations,
            evaluations: tally.counts,
            elapsed: started.elapsed(),
            evaluating: tally.evaluating,
        })
    }

    /// The bias it was drawn with.
    pub fn bias(&self) -> Bias {
        self.bias
    }

    /// The steps of the walk it was drawn with.
    pub fn steps(&self) -> WalkSteps {
        self.steps
    }

    /// Its points: the valid grasps first ([`RoughSketch::valid`]), then the invalid
    /// proposals.
    pub fn points(&self) -> &[Pose] {
        &self.points
    }

    /// The valid grasps among the points (the demonstrations, with the weak bias).
    pub fn valid(&self) -> &[Pose] {
        &self.points[..self.valid]
    }

    /// Every distinct valid grasp the walk proposed (the demonstrations excluded), kept in the
    /// sketch or not, with the evaluation that found it: what the learner estimates the dart
    /// regions from, whatever the bias, and the first of the grasps a learner using this sketch
    /// found.
    pub fn found(&self) -> &[FoundGrasp] {
        self.found.grasps()
    }

    /// How many of the points are valid grasps.
    pub fn valid_count(&self) -> usize {
        self.valid
    }

    /// What the evaluations made for it found (the demonstrations' included).
    pub fn evaluations(&self) -> EvaluationCounts {
        self.evaluations
    }

    /// The evaluations its walk spent: [`RoughSketch::evaluations`] without the
    /// demonstrations' (each evaluated once, to start a walk from it).
    pub fn spent_evaluations(&self) -> u64 {
        self.evaluations.total() - self.demonstrations
    }

    /// The time it took to draw.
    pub fn elapsed(&self) -> Duration {
        self.elapsed
    }

    /// Of [`RoughSketch::elapsed`], the time spent inside the evaluator.
    pub fn evaluating_time(&self) -> Duration {
        self.evaluating
    }
}

/// Refuses demonstrations that are all invalid grasps (`states`, evaluated with the verdicts
/// `evaluations`): a chain cannot start from them.
pub(crate) fn refuse_all_invalid(
    states: &[ChainState<Pose, GraspVerdict>],
    evaluations: EvaluationCounts,
) -> Result<(), LearnerError> {
    if states.iter().any(|state| state.log_density.is_finite()) {
        Ok(())
    } else {
        Err(LearnerError::NoValidDemonstration { evaluations })
    }
}

/// Demonstrations must be at least one, each a finite pose.
pub(crate) fn check_demonstrations(demonstrations: &[Pose]) -> Result<(), LearnerError> {
    if demonstrations.is_empty() {
        return Err(LearnerError::InvalidDemonstrations(
            "at least one demonstration is needed".to_owned(),
        ));
    }
    match demonstrations.iter().position(|d| !PoseSpace.contains(d)) {
        Some(index) => Err(LearnerError::InvalidDemonstrations(format!(
            "demonstration {index} is not a finite pose"
        ))),
        None => Ok(()),
    }
}

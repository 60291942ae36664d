//! What the learning commands share: the method and bias arguments, the learner options they
//! make, the demonstrations, and the names of grasp verdicts.

use std::ops::ControlFlow;

use clap::ValueEnum;
use graspmc::evaluate::{
    Demonstration, DemonstrationOptions, DemonstrationProgress, GraspEvaluator, GraspStatus,
    demonstrate_with_progress,
};
use graspmc::learner::{Bias, LearnerOptions};
use graspmc::object::GraspObject;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use crate::error::{CliError, CliResult};

/// The learner's local move.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// MCMC Kameleon with darting between the demonstrations (the paper's method)
    Kameleon,
    /// graspmc's default learner: a random-walk chain at each valid demonstration and an
    /// exploration beside them, no sketch
    Default,
    /// Random-walk Metropolis–Hastings without darting (the baseline)
    RandomWalk,
}

impl MethodArg {
    /// `kameleon` or `random_walk`, as outputs name it.
    pub fn name(self) -> &'static str {
        match self {
            MethodArg::Kameleon => "kameleon",
            MethodArg::Default => "default",
            MethodArg::RandomWalk => "random_walk",
        }
    }
}

/// The bias of the rough sketch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum BiasArg {
    /// Random-walk proposals only, none of them valid
    Impartial,
    /// The impartial sketch plus the demonstrations
    Weak,
    /// A sketch of which half are valid grasps
    Strong,
}

impl BiasArg {
    /// The library's bias.
    pub fn bias(self) -> Bias {
        match self {
            BiasArg::Impartial => Bias::Impartial,
            BiasArg::Weak => Bias::Weak,
            BiasArg::Strong => Bias::Strong,
        }
    }
}

/// The learner options of `method` (the paper's values otherwise, graspmc's default learner's
/// for [`MethodArg::Default`]): for Kameleon the sketch of `bias` drawn with `sketch_seed`;
/// `c`, the burn-in and the chains' seed.
pub fn learner_options(
    method: MethodArg,
    bias: Bias,
    c: f64,
    burn_in: usize,
    seed: u64,
    sketch_seed: u64,
) -> LearnerOptions {
    let mut options = match method {
        MethodArg::Kameleon => LearnerOptions::paper(),
        MethodArg::Default => LearnerOptions::default(),
        MethodArg::RandomWalk => LearnerOptions::random_walk(),
    };
    options.sketch.bias = bias;
    options.sketch.seed = sketch_seed;
    options.translation_weight = c;
    options.burn_in = burn_in;
    options.seed = seed;
    options
}

/// `count` demonstrations of `object` made with `evaluator` ([`demonstrate_with_progress`]
/// with [`DemonstrationOptions::default`] otherwise) from `seed`, telling `progress` how the
/// search goes.
pub fn make_demonstrations(
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    object_label: &str,
    count: usize,
    seed: u64,
    progress: impl FnMut(&DemonstrationProgress) -> ControlFlow<()>,
) -> CliResult<Vec<Demonstration>> {
    let options = DemonstrationOptions {
        count,
        ..DemonstrationOptions::default()
    };
    demonstrate_with_progress(
        evaluator,
        object,
        &options,
        &mut ChaCha8Rng::seed_from_u64(seed),
        progress,
    )
    .map(|outcome| outcome.demonstrations)
    .map_err(|error| CliError::failure(format!("demonstrations on {object_label}: {error}")))
}

/// `valid`, `collision`, `no_contact` or `no_force_closure`.
pub fn status_name(status: GraspStatus) -> &'static str {
    match status {
        GraspStatus::Valid => "valid",
        GraspStatus::Collision => "collision",
        GraspStatus::NoContact => "no_contact",
        GraspStatus::NoForceClosure => "no_force_closure",
    }
}

mod density;
mod error;
mod explore;
mod found;
mod grasp_learner;
mod grasps;
mod options;
mod sketch;
mod spread;

pub use crate::evaluate::EvaluationCounts;
pub use density::{FailedEvaluation, GraspDensity, GraspVerdict};
pub use error::LearnerError;
pub(crate) use error::no_valid_demonstration;
pub use explore::{DEFAULT_EXPLORATION, ExplorationOptions};
pub use found::{FoundGrasp, SearchPhase};
pub use grasp_learner::{ChainSample, Learner, LearnerStats, Progress, RunEnd};
pub use grasps::LearnedGrasp;
pub use options::{
    Bias, ChainStarts, DEFAULT_CHAIN_BURN_IN, DEFAULT_ITERATIONS, DEFAULT_WALK_STEPS, LearnerAlgorithm,
    LearnerOptions, RegionCovariances, SketchOptions, WalkSteps,
};
pub use sketch::{RoughSketch, SketchProgress};
pub use spread::position_hull_area;

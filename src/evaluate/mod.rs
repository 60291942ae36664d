//! Grasp evaluation: the [`GraspEvaluator`] trait, the built-in parry evaluator and the
//! evaluators driven by the caller's callbacks.

mod builtin;
mod callback;
mod closing;
mod contacts;
mod counts;
mod demonstration;
mod evaluation;
mod proximity;

pub use builtin::{BuiltinEvaluator, BuiltinOptions};
pub use callback::{ContactCallbackEvaluator, QualityCallbackEvaluator};
pub use counts::EvaluationCounts;
pub(crate) use counts::{EvaluationTally, evaluate_timed};
pub use demonstration::{
    Demonstration, DemonstrationError, DemonstrationOptions, DemonstrationOutcome, DemonstrationProgress,
    DemonstrationStats, FALLBACK_DEPTH_RANGE, MAX_SURFACE_POINTS, demonstrate, demonstrate_with_progress,
    gripper_depth_range,
};
pub(crate) use demonstration::{SurfacePoint, SurfaceSampler, candidate_grasps, search_approach_axis};
pub use evaluation::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};

//! Grasp evaluation: the [`GraspEvaluator`] trait, the built-in parry evaluator and the
//! evaluators driven by the caller's callbacks.

mod builtin;
mod callback;
mod closing;
mod contacts;
mod demonstration;
mod evaluation;
mod proximity;

pub use builtin::{BuiltinEvaluator, BuiltinOptions};
pub use callback::{ContactCallbackEvaluator, QualityCallbackEvaluator};
pub use demonstration::{Demonstration, DemonstrationError, DemonstrationOptions, demonstrate};
pub use evaluation::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};

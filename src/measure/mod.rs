//! What a learning run is judged by (docs/design.md, "The measures"): reference grasp sets
//! found by no learner, the gripper's symmetries, and the coverage of a reference set by the
//! grasps a run found, against the evaluations it spent; and the floor, grasps drawn at random
//! near the surface.

mod coverage;
mod error;
mod random_search;
mod reference;
mod symmetry;

pub use coverage::{Coverage, CoverageIndex, CoverageTolerance};
pub use error::MeasureError;
pub use random_search::random_near_surface;
pub use reference::{ReferenceGrasp, ReferenceOptions, ReferenceProgress, ReferenceSet};
pub use symmetry::GraspSymmetry;

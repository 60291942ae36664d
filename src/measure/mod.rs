//! What a learning run is judged by (docs/design.md, "The measures"): reference grasp sets
//! found by no learner, the gripper's symmetries, and the coverage of a reference set by the
//! grasps a run found, against the evaluations it spent.

mod coverage;
mod error;
mod reference;
mod symmetry;

pub use coverage::{Coverage, CoverageIndex, CoverageTolerance};
pub use error::MeasureError;
pub use reference::{ReferenceGrasp, ReferenceOptions, ReferenceProgress, ReferenceSet};
pub use symmetry::{GraspSymmetry, MAX_SYMMETRY_ORDER};

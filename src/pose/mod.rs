//! Rigid poses: the grasp representation, its conversions, and the 6D chart the samplers use.
//!
//! A grasp is the pose of the gripper frame in the object frame (`T_object_gripper`); it maps to
//! the world by composition, `T_world_gripper = T_world_object ∘ T_object_gripper`.

mod chart;
mod distance;
mod error;
mod rigid;

pub use chart::{ChartVector, exp_rotation, log_rotation};
pub use distance::TranslationWeight;
pub use error::PoseError;
pub use rigid::{Pose, UNIT_TOLERANCE};

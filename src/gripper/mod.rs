//! Grippers: the kinematic model loaded from URDF, the grasp spec, and the resolved gripper
//! the evaluator closes onto objects.

mod collision;
mod error;
mod hand;
mod infer;
mod model;
mod spec;
mod urdf;

pub use collision::{
    HULL_SAMPLE_SPACING, HULL_TOLERANCE, PieceQuery, QueryShape, QueryShapes, ShapeRepresentation,
};
pub use error::{GripperError, GripperErrorKind};
pub use hand::{ApproachReach, Finger, Gripper};
pub use model::{CollisionGeometry, CollisionShape, GripperModel, Joint, JointKind, Link, Mimic};
pub use spec::{ClosingJoint, FingerSpec, FrameOrigin, GraspSpec};
pub use urdf::UrdfOptions;

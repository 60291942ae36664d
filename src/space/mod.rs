mod euclidean;
mod pose_space;
mod state_space;

pub use euclidean::EuclideanSpace;
pub use pose_space::{PoseSpace, haar_density};
pub use state_space::{StateSpace, Tangent};

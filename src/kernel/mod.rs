mod dual_quaternion;
mod exponential;
mod gaussian;
mod kernel_function;
mod median;
mod wide_vectors;

pub use dual_quaternion::DualQuaternionKernel;
pub use gaussian::GaussianKernel;
pub use kernel_function::Kernel;
pub use median::{MEDIAN_HEURISTIC_POINTS, median_heuristic_width};
pub(crate) use wide_vectors::with_wide_vectors;

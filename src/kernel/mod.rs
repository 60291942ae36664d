mod dual_quaternion;
mod gaussian;
mod kernel_function;
mod median;

pub use dual_quaternion::DualQuaternionKernel;
pub use gaussian::GaussianKernel;
pub use kernel_function::Kernel;
pub use median::{MEDIAN_HEURISTIC_POINTS, median_heuristic_width};

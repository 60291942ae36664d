//! The object to grasp: a welded triangle mesh in metres, its parry collision mesh, and the
//! mass properties the grasp quality needs (centre of mass, torque scale ρ).

mod error;
mod grasp_object;

pub use error::ObjectError;
pub use grasp_object::{GraspObject, ObjectOptions};

//! Why an object could not be built.

use std::fmt;

use crate::geometry::MeshError;

/// An object mesh that could not be loaded or turned into a [`super::GraspObject`].
#[derive(Debug)]
pub enum ObjectError {
    /// The mesh could not be read or is not a valid mesh (the error names the file).
    Mesh(MeshError),
    /// [`super::ObjectOptions::unit_scale`] is not a finite positive number.
    InvalidUnitScale(f64),
    /// parry could not build its triangle mesh or the topology its flags need.
    CollisionMesh(String),
}

impl fmt::Display for ObjectError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ObjectError::Mesh(error) => write!(f, "{error}"),
            ObjectError::InvalidUnitScale(scale) => {
                write!(f, "object unit scale {scale} must be finite and positive")
            }
            ObjectError::CollisionMesh(reason) => {
                write!(f, "cannot build the object's collision mesh: {reason}")
            }
        }
    }
}

impl std::error::Error for ObjectError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            ObjectError::Mesh(error) => Some(error),
            _ => None,
        }
    }
}

impl From<MeshError> for ObjectError {
    fn from(error: MeshError) -> Self {
        ObjectError::Mesh(error)
    }
}

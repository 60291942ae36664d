//! Triangle meshes, independent of grippers and objects: loading STL, OBJ and COLLADA files
//! (welded, scaled, checked against hostile input), the properties of the solid a closed
//! surface encloses, writing OBJ and STL, and the conversions to parry's glam types.

mod convert;
mod error;
mod guard;
mod hull_support;
mod load;
mod mesh;
mod properties;
mod write;

pub use convert::{from_parry_pose, from_parry_vector, to_parry_pose, to_parry_vector};
pub use error::{MeshError, MeshErrorKind};
pub use guard::MAX_XML_DEPTH;
pub(crate) use guard::check_xml_nesting;
pub use hull_support::{HullSupport, WarmHullSupport};
pub use load::{MAX_MESH_FILE_BYTES, MeshFormat};
pub use mesh::TriangleMesh;
pub use properties::{BoundingBox, Topology};

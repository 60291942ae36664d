//! The bundled assets, written by this project: a parallel-jaw gripper URDF and procedurally
//! built pitcher, pan and plate meshes of realistic size.
//!
//! Each mesh is one closed, consistently outward-oriented 2-manifold (handles are joined to the
//! body through openings in its wall, not overlapped with it), in metres, in the object's frame:
//! z up, origin at the centre of its base (the lowest face lies in z = 0).
//!
//! | mesh | size (m) | shape |
//! |---|---|---|
//! | [`pitcher`] | body Ø 0.136 at the belly, 0.228 high at the spout | wall 4 mm, bottom 8 mm; a lip spout towards +x; a handle on −x, standing 0.04 off the wall |
//! | [`pan`] | Ø 0.26, 0.05 high; handle 0.2 long towards −x | wall 4 mm, bottom 5 mm; a flat handle tilted up 12° |
//! | [`plate`] | Ø 0.256, 0.019 high | 4 mm thick; flat well of radius 0.07, rising rim with a rounded edge |
//!
//! At the default [`Resolution`] each has a few thousand to ten thousand triangles.

mod gripper;
mod pan;
mod pitcher;
mod plate;
mod revolve;
mod tube;

use std::path::{Path, PathBuf};

pub use gripper::{
    PARALLEL_JAW_CLOSED, PARALLEL_JAW_FINGER_JOINT, PARALLEL_JAW_GRIPPER_FRAME, PARALLEL_JAW_OPEN,
    PARALLEL_JAW_URDF, parallel_jaw_gripper,
};
pub use pan::pan_with;
pub use pitcher::pitcher_with;
pub use plate::plate_with;

use crate::geometry::{MeshError, TriangleMesh};

/// How finely the bundled meshes are tessellated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resolution {
    /// Vertices around the axis of revolution; used rounded up to a multiple of 4 within
    /// [16, 1024].
    pub segments: usize,
    /// The largest distance between neighbouring vertices along a profile, in metres; used
    /// clamped to [0.001, 0.02] (the default when not finite).
    pub step: f64,
}

impl Default for Resolution {
    /// 64 segments, 8 mm steps.
    fn default() -> Self {
        Self {
            segments: 64,
            step: 0.008,
        }
    }
}

impl Resolution {
    /// The resolution actually used (see the fields).
    fn clamped(&self) -> Resolution {
        Resolution {
            segments: self.segments.clamp(16, 1024).next_multiple_of(4),
            step: if self.step.is_finite() {
                self.step.clamp(0.001, 0.02)
            } else {
                Resolution::default().step
            },
        }
    }
}

/// The bundled pitcher at the default resolution (see the module doc for its shape).
pub fn pitcher() -> TriangleMesh {
    pitcher_with(&Resolution::default())
}

/// The bundled pan at the default resolution (see the module doc for its shape).
pub fn pan() -> TriangleMesh {
    pan_with(&Resolution::default())
}

/// The bundled plate at the default resolution (see the module doc for its shape).
pub fn plate() -> TriangleMesh {
    plate_with(&Resolution::default())
}

/// The names of the bundled objects, in the order of [`write_meshes`].
pub const OBJECT_NAMES: [&str; 3] = ["pitcher", "pan", "plate"];

/// The bundled mesh called `name` (one of [`OBJECT_NAMES`]) at the default resolution.
pub fn object_mesh(name: &str) -> Option<TriangleMesh> {
    match name {
        "pitcher" => Some(pitcher()),
        "pan" => Some(pan()),
        "plate" => Some(plate()),
        _ => None,
    }
}

/// Writes the bundled meshes at the default resolution into the existing folder `folder` as
/// `pitcher.obj`, `pan.obj` and `plate.obj`, each atomically; returns their paths in that order.
/// (The gripper is [`PARALLEL_JAW_URDF`], a string to write wherever it is wanted.)
pub fn write_meshes(folder: &Path) -> Result<Vec<PathBuf>, MeshError> {
    let meshes = [
        ("pitcher.obj", pitcher()),
        ("pan.obj", pan()),
        ("plate.obj", plate()),
    ];
    let mut written = Vec::new();
    for (name, mesh) in meshes {
        let path = folder.join(name);
        mesh.save_obj(&path)?;
        written.push(path);
    }
    Ok(written)
}

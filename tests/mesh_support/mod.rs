//! Helpers shared by the mesh, object, asset and evaluator tests: the shared test data, scratch
//! folders and a cube object.
// Each test crate compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;

use graspmc::geometry::TriangleMesh;
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::Vector3;

/// `../shared/data` beside the crate, or `None` (after saying so) when it is absent.
pub fn shared_data() -> Option<PathBuf> {
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data"));
    if path.is_dir() {
        Some(path.to_path_buf())
    } else {
        eprintln!("skipping: ../shared/data not found");
        None
    }
}

/// A fresh scratch folder under the system's temporary folder, removed on drop.
pub struct ScratchDir(PathBuf);

impl ScratchDir {
    /// A new empty folder named after the process and `test`.
    pub fn new(test: &str) -> Self {
        let path = std::env::temp_dir().join(format!("graspmc-{}-{test}", std::process::id()));
        let _ = std::fs::remove_dir_all(&path);
        std::fs::create_dir_all(&path).unwrap();
        Self(path)
    }

    /// A path inside the folder.
    pub fn join(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for ScratchDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `../shared/data` beside the crate; fails the test, saying where it looked, when it is
/// absent (it is always there in CI).
pub fn required_shared_data() -> PathBuf {
    let path = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data"));
    assert!(
        path.is_dir(),
        "the real grippers and objects are needed at {}",
        path.display()
    );
    path.to_path_buf()
}

/// A cube of side `side` centred at the origin, mapped by `placement`.
pub fn cube(side: f64, placement: &Pose) -> Arc<GraspObject> {
    let h = side / 2.0;
    let corners: Vec<f64> = (0..8)
        .flat_map(|i| {
            let corner = Vector3::new(
                if i & 1 == 0 { -h } else { h },
                if i & 2 == 0 { -h } else { h },
                if i & 4 == 0 { -h } else { h },
            );
            let placed = placement.transform_point(&corner);
            [placed.x, placed.y, placed.z]
        })
        .collect();
    // Outward counter-clockwise faces of the corner numbering above.
    let faces: [u32; 36] = [
        0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3,
        7, 5,
    ];
    let mesh = TriangleMesh::from_arrays(&corners, &faces).unwrap();
    let object = GraspObject::from_mesh(mesh, &ObjectOptions::default()).unwrap();
    assert!(object.warnings().is_empty(), "{:?}", object.warnings());
    Arc::new(object)
}

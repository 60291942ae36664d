//! Helpers shared by the mesh, object and asset tests: the shared test data and scratch folders.
// Each test crate compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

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

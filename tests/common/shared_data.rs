//! Where the real grippers and objects of the tests are: `../shared/data` beside the crate.
//! Included by `real_grippers.rs` (a submodule of `mod.rs`, and included alone by benchmarks and
//! examples).

use std::path::PathBuf;

/// `../shared/data` beside the crate, whether it is there or not.
pub fn shared_data_path() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data"))
}

/// `../shared/data` beside the crate. Where it is absent a test that needs it fails naming the
/// missing path when `CI` is set (the CI always has it), and elsewhere is skipped: `None`,
/// after printing why.
pub fn shared_data() -> Option<PathBuf> {
    let path = shared_data_path();
    if path.is_dir() {
        return Some(path);
    }
    let in_ci = std::env::var_os("CI").is_some_and(|value| !value.is_empty() && value != "false");
    assert!(
        !in_ci,
        "the real grippers and objects are missing at {} (CI is set: the CI must have them)",
        path.display()
    );
    eprintln!(
        "skipping: the real grippers and objects are not at {}",
        path.display()
    );
    None
}

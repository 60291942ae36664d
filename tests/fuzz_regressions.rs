//! The fuzz targets' seeds (`fuzz/seeds/<target>/`) and every input a target once crashed, hung
//! or blew up on (`tests/data/fuzz-regressions/<target>/`), replayed through the targets' own
//! bodies (`fuzz/src/lib.rs`): each must give `Ok` or an error with a message, quickly.

#[path = "../fuzz/src/lib.rs"]
mod targets;

use std::path::Path;
use std::time::{Duration, Instant};

use graspmc::geometry::MeshFormat;

/// Runs `target` on every seed and regression input of the fuzz target named `name`.
fn replay(name: &str, target: impl Fn(&[u8]) -> Result<(), String>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let folders = [
        root.join("fuzz/seeds").join(name),
        root.join("tests/data/fuzz-regressions").join(name),
    ];
    let mut replayed = 0;
    for folder in folders.iter().filter(|folder| folder.is_dir()) {
        for entry in std::fs::read_dir(folder).unwrap() {
            let path = entry.unwrap().path();
            let bytes = std::fs::read(&path).unwrap();
            let started = Instant::now();
            if let Err(message) = target(&bytes) {
                assert!(
                    !message.trim().is_empty(),
                    "{}: an error without a message",
                    path.display()
                );
            }
            let elapsed = started.elapsed();
            assert!(
                elapsed < Duration::from_secs(5),
                "{}: took {elapsed:?}",
                path.display()
            );
            replayed += 1;
        }
    }
    assert!(replayed > 0, "no inputs for the fuzz target {name}");
}

#[test]
fn urdf_inputs() {
    replay("urdf", targets::urdf);
}

#[test]
fn stl_inputs() {
    replay("mesh_stl", |data| targets::mesh(data, MeshFormat::Stl));
}

#[test]
fn obj_inputs() {
    replay("mesh_obj", |data| targets::mesh(data, MeshFormat::Obj));
}

#[test]
fn dae_inputs() {
    replay("mesh_dae", |data| targets::mesh(data, MeshFormat::Collada));
}

#[test]
fn gws_evaluate_inputs() {
    replay("gws_evaluate", targets::gws_evaluate);
}

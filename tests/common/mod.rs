//! Helpers shared by the integration tests (and, included by path, the benchmarks): the shared
//! test data, the real grippers, seeded random vectors and poses, a cube object, and a
//! tolerance check. The fixtures beside this file (`banana.rs`, `mixture.rs`,
//! `real_grippers.rs`) are included by path where they are used, examples and benchmarks too.
// Each test crate compiles this module on its own and uses only part of it (re-exports too).
#![allow(dead_code, unused_imports)]

pub mod real_grippers;

use std::path::PathBuf;
use std::sync::Arc;

use graspmc::geometry::TriangleMesh;
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, RngExt};

pub use real_grippers::REAL_GRIPPERS;
pub use real_grippers::{shared_data, shared_data_path};

/// `../shared/data` beside the crate; fails the test, naming the path, where it is absent
/// (inside CI or not).
pub fn required_shared_data() -> PathBuf {
    let path = shared_data_path();
    assert!(
        path.is_dir(),
        "the real grippers and objects are needed at {}",
        path.display()
    );
    path
}

/// A uniformly random unit vector: a point of the cube [-1, 1)³ drawn until it lies in the unit
/// ball (and not within 0.1 of its centre), normalised.
pub fn unit_vector(rng: &mut impl Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if (0.1..=1.0).contains(&v.norm()) {
            return v.normalize();
        }
    }
}

/// A random pose: the position uniform in [-spread, spread)³, the orientation a normalised
/// quaternion of components uniform in [-1, 1).
pub fn random_pose(rng: &mut impl Rng, spread: f64) -> Pose {
    let position = Vector3::from_fn(|_, _| rng.random_range(-spread..spread));
    let q = Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    Pose::new(position, UnitQuaternion::new_normalize(q))
}

/// Fails, naming `what`, unless `actual` is within `tolerance` of `expected`.
pub fn assert_close(what: &str, actual: f64, expected: f64, tolerance: f64) {
    assert!(
        (actual - expected).abs() <= tolerance,
        "{what}: {actual} vs expected {expected} ± {tolerance}"
    );
}

/// The mesh of a cube of side `side` centred at the origin, mapped by `placement`: corner `i`
/// at the `-`/`+` half side in x, y, z by its bits 0, 1, 2; twelve outward triangles.
pub fn cube_mesh(side: f64, placement: &Pose) -> TriangleMesh {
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
    TriangleMesh::from_arrays(&corners, &faces).unwrap()
}

/// The object of [`cube_mesh`], checked to load without warnings.
pub fn cube(side: f64, placement: &Pose) -> Arc<GraspObject> {
    let object = GraspObject::from_mesh(cube_mesh(side, placement), &ObjectOptions::default()).unwrap();
    assert!(object.warnings().is_empty(), "{:?}", object.warnings());
    Arc::new(object)
}

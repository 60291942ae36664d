//! Five valid demonstrations, made as the paper makes them in simulation, for each bundled
//! object with the bundled gripper, and for the YCB pitcher and the Drake plate with the Franka
//! hand. Long in a debug build: run in release by scripts/test-all.sh.

mod mesh_support;

use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, GraspStatus, demonstrate,
};
use graspmc::geometry::TriangleMesh;
use graspmc::gripper::{Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use mesh_support::shared_data;

/// Five demonstrations of `object` by `gripper`, each valid when evaluated again, 2 cm apart.
fn five_demonstrations(name: &str, gripper: Gripper, object: GraspObject, seed: u64) {
    let object = Arc::new(object);
    let evaluator =
        BuiltinEvaluator::new(Arc::new(gripper), object.clone(), BuiltinOptions::default()).unwrap();
    let options = DemonstrationOptions::default();
    let demos = demonstrate(
        &evaluator,
        &object,
        &options,
        &mut ChaCha8Rng::seed_from_u64(seed),
    )
    .unwrap_or_else(|error| panic!("{name}: {error}"));
    assert_eq!(demos.len(), 5, "{name}");
    for (i, demo) in demos.iter().enumerate() {
        let again = evaluator.evaluate(&demo.pose).unwrap();
        assert_eq!(again.status, GraspStatus::Valid, "{name}: demonstration {i}");
        assert!(
            demo.quality > 0.0 && again.quality == demo.quality,
            "{name}: demonstration {i}"
        );
        for other in &demos[..i] {
            assert!(
                (other.pose.position() - demo.pose.position()).norm() >= options.min_separation,
                "{name}"
            );
        }
    }
    eprintln!(
        "{name}: qualities {:?}",
        demos
            .iter()
            .map(|d| format!("{:.4}", d.quality))
            .collect::<Vec<_>>()
    );
}

fn bundled_gripper() -> Gripper {
    graspmc::assets::parallel_jaw_gripper().unwrap()
}

fn bundled(mesh: TriangleMesh) -> GraspObject {
    GraspObject::from_mesh(mesh, &ObjectOptions::default()).unwrap()
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn bundled_objects_with_the_bundled_gripper() {
    five_demonstrations(
        "pitcher",
        bundled_gripper(),
        bundled(graspmc::assets::pitcher()),
        1,
    );
    five_demonstrations("pan", bundled_gripper(), bundled(graspmc::assets::pan()), 2);
    five_demonstrations("plate", bundled_gripper(), bundled(graspmc::assets::plate()), 3);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn ycb_pitcher_and_drake_plate_with_the_franka_hand() {
    let Some(data) = shared_data() else { return };
    let franka = || {
        Gripper::from_urdf_file(
            &data.join("grippers/franka_hand/franka_hand.urdf"),
            None,
            &UrdfOptions::default(),
        )
        .unwrap()
    };
    for (file, seed) in [("019_pitcher_base.obj", 4), ("drake_plate_8in.obj", 5)] {
        let object = GraspObject::load(&data.join("objects").join(file), &ObjectOptions::default()).unwrap();
        five_demonstrations(file, franka(), object, seed);
    }
}

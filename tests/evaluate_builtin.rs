//! The built-in evaluator on shapes whose answer is known by hand (a box-finger gripper on a
//! cube), its invariances, its thread safety, and the Franka hand on real objects.

mod common;

use std::path::Path;
use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, GraspStatus, demonstrate,
};
use graspmc::gripper::{Gripper, GripperModel, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::{assert_close, cube, shared_data};

/// A parallel-jaw gripper of boxes: a palm 2 cm thick below, two fingers 2 × 1 × 5 cm whose
/// inner faces sit at y = ±(joint value), 5 cm apart each side when open, closing to 0. The
/// TCP is at the fingers' centre, 4.5 cm above the palm's centre.
const BOX_GRIPPER: &str = include_str!("../ffi-tests/data/box_gripper.urdf");

fn box_gripper() -> Arc<Gripper> {
    let model = GripperModel::from_urdf_str(
        BOX_GRIPPER,
        "box_gripper.urdf",
        Path::new("."),
        &UrdfOptions::default(),
    )
    .unwrap();
    Arc::new(Gripper::new(model, None, "box_gripper.urdf").unwrap())
}

fn evaluator(object: Arc<GraspObject>) -> BuiltinEvaluator {
    BuiltinEvaluator::new(box_gripper(), object, BuiltinOptions::default()).unwrap()
}

#[test]
fn box_fingers_touch_a_cube_where_geometry_puts_them() {
    let evaluator = evaluator(cube(0.04, &Pose::identity()));
    let result = evaluator.evaluate(&Pose::identity()).unwrap();
    assert_eq!(result.status, GraspStatus::Valid, "{result:?}");
    assert!(result.quality > 0.0);
    // The fingers stop at the faces y = ±0.02: both joints at 0.02.
    let model = evaluator.gripper().model();
    for name in ["left_joint", "right_joint"] {
        let value = result.joint_values[model.joint_index(name).unwrap()];
        assert!((value - 0.02).abs() < 1e-9, "{name} = {value}");
    }
    // Four contacts per finger at the corners of the pad patch (x = ±0.01, z = ±0.02), normals
    // pushing into the cube.
    assert_eq!(result.contacts.len(), 8);
    for contact in &result.contacts {
        let side = contact.point.y.signum();
        assert!((contact.point.y.abs() - 0.02).abs() < 1e-9, "{contact:?}");
        assert!(
            (contact.normal - Vector3::new(0.0, -side, 0.0)).norm() < 1e-9,
            "{contact:?}"
        );
        assert!(
            (contact.point.x.abs() - 0.01).abs() < 1e-9 && (contact.point.z.abs() - 0.02).abs() < 1e-9,
            "{contact:?}"
        );
    }
}

#[test]
fn a_pad_on_a_mesh_vertex_pushes_along_its_own_normal() {
    // The box gripper on the faceted bottle of examples-c (32 facets round, rings every 1 cm),
    // at a pose (from examples-c/bullet_agreement, seed 1) where the +y finger's pad rests on the
    // ring vertex (0, 0.03, 0.05). The mesh has no normal there: the pad pushes along its own,
    // the gripper's −y axis, not along a normal of one of the six triangles meeting there.
    let bottle = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples-c/data/bottle.obj");
    let object = Arc::new(GraspObject::load(&bottle, &ObjectOptions::default()).unwrap());
    let orientation =
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(0.69826, -0.02375, -0.70692, 0.11012));
    let grasp = Pose::new(Vector3::new(0.02351, 0.00958, 0.06389), orientation);
    let result = evaluator(object).evaluate(&grasp).unwrap();
    let vertex = Vector3::new(0.0, 0.03, 0.05);
    let at_vertex: Vec<_> = result
        .contacts
        .iter()
        .filter(|contact| (contact.point - vertex).norm() < 1e-6) // the mesh is single precision
        .collect();
    assert_eq!(at_vertex.len(), 1, "{:?}", result.contacts);
    let pad_normal = -(orientation * Vector3::y());
    assert!(
        (at_vertex[0].normal - pad_normal).norm() < 1e-9,
        "{:?} vs {pad_normal:?}",
        at_vertex[0]
    );
}

#[test]
fn collisions_and_misses_are_told_apart() {
    let evaluator = evaluator(cube(0.04, &Pose::identity()));
    // Lowered by 3 cm, the palm (z from −5.5 to −3.5 cm below the TCP) cuts into the cube.
    let lowered = evaluator
        .evaluate(&Pose::from_translation(Vector3::new(0.0, 0.0, 0.03)))
        .unwrap();
    assert_eq!(lowered.status, GraspStatus::Collision);
    // A finger inside the cube: the fingers' outer faces span y ±0.05..0.06; move by 0.045.
    let inside = evaluator
        .evaluate(&Pose::from_translation(Vector3::new(0.0, 0.045, 0.0)))
        .unwrap();
    assert_eq!(inside.status, GraspStatus::Collision);
    // Far away the fingers close fully on nothing.
    let away = evaluator
        .evaluate(&Pose::from_translation(Vector3::new(0.5, 0.0, 0.0)))
        .unwrap();
    assert_eq!(away.status, GraspStatus::NoContact);
    assert_eq!(away.quality, 0.0);
    // A cube wider than the opening (12 cm) collides with the open fingers.
    let wide = BuiltinEvaluator::new(
        box_gripper(),
        cube(0.12, &Pose::identity()),
        BuiltinOptions::default(),
    )
    .unwrap();
    assert_eq!(
        wide.evaluate(&Pose::identity()).unwrap().status,
        GraspStatus::Collision
    );
}

#[test]
fn moving_gripper_and_object_together_changes_nothing() {
    let placement = Pose::new(
        Vector3::new(0.3, -0.2, 0.9),
        UnitQuaternion::from_euler_angles(0.3, -1.1, 2.0),
    );
    let here = evaluator(cube(0.04, &Pose::identity()));
    let there = evaluator(cube(0.04, &placement));
    for offset in [0.0, 0.004, -0.007] {
        let grasp = Pose::new(
            Vector3::new(offset, 0.0, 0.002),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.1),
        );
        let a = here.evaluate(&grasp).unwrap();
        let b = there.evaluate(&placement.compose(&grasp)).unwrap();
        assert_eq!(a.status, b.status);
        assert_close(
            "quality of the moved scene",
            b.quality,
            a.quality,
            1e-9 * a.quality.max(1e-12),
        );
        for (x, y) in a.joint_values.iter().zip(&b.joint_values) {
            assert!((x - y).abs() < 1e-9);
        }
        assert_eq!(a.contacts.len(), b.contacts.len());
        // The same contacts, mapped by the placement.
        for contact in &b.contacts {
            let point = placement.inverse().transform_point(&contact.point);
            let normal = placement.orientation().inverse() * contact.normal;
            assert!(
                a.contacts
                    .iter()
                    .any(|c| (c.point - point).norm() < 1e-9 && (c.normal - normal).norm() < 1e-9),
                "{point:?} {normal:?} not among {:?}",
                a.contacts
            );
        }
    }
}

#[test]
fn two_threads_get_identical_results() {
    let evaluator = Arc::new(evaluator(cube(0.04, &Pose::identity())));
    let poses: Vec<Pose> = (0..40)
        .map(|i| {
            let f = i as f64;
            Pose::new(
                Vector3::new(
                    0.003 * (f * 0.7).sin(),
                    0.004 * (f * 1.3).cos(),
                    0.01 * (f * 0.4).sin(),
                ),
                UnitQuaternion::from_euler_angles(0.2 * (f * 0.9).sin(), 0.0, f * 0.3),
            )
        })
        .collect();
    let run = |evaluator: Arc<BuiltinEvaluator>, poses: Vec<Pose>| {
        std::thread::spawn(move || {
            poses
                .iter()
                .map(|p| evaluator.evaluate(p).unwrap())
                .collect::<Vec<_>>()
        })
    };
    let first = run(evaluator.clone(), poses.clone());
    let second = run(evaluator.clone(), poses.clone());
    let (first, second) = (first.join().unwrap(), second.join().unwrap());
    assert_eq!(first, second);
    assert!(first.iter().any(|r| r.status == GraspStatus::Valid));
}

fn franka_on(object_file: &str) -> Option<(BuiltinEvaluator, Arc<GraspObject>)> {
    let data = shared_data()?;
    let gripper = Gripper::from_urdf_file(
        &data.join("grippers/franka_hand/franka_hand.urdf"),
        None,
        &UrdfOptions::default(),
    )
    .unwrap();
    let object = Arc::new(
        GraspObject::load(&data.join("objects").join(object_file), &ObjectOptions::default()).unwrap(),
    );
    Some((
        BuiltinEvaluator::new(Arc::new(gripper), object.clone(), BuiltinOptions::default()).unwrap(),
        object,
    ))
}

/// Demonstrations on a real object are valid grasps whose contacts lie on the surface.
fn check_demonstrations(object_file: &str, seed: u64) {
    let Some((evaluator, object)) = franka_on(object_file) else {
        return;
    };
    let options = DemonstrationOptions {
        count: 2,
        ..DemonstrationOptions::default()
    };
    let demos = demonstrate(
        &evaluator,
        &object,
        &options,
        &mut ChaCha8Rng::seed_from_u64(seed),
    )
    .unwrap_or_else(|error| panic!("{object_file}: {error}"));
    assert_eq!(demos.len(), 2);
    for demo in demos {
        let result = evaluator.evaluate(&demo.pose).unwrap();
        assert_eq!(result.status, GraspStatus::Valid);
        assert_eq!(result.quality, demo.quality);
        for contact in &result.contacts {
            let projection = parry3d_f64::query::PointQuery::project_point(
                object.trimesh(),
                &parry3d_f64::math::Pose::IDENTITY,
                graspmc::geometry::to_parry_vector(&contact.point),
                false,
            );
            let distance = (graspmc::geometry::from_parry_vector(projection.point) - contact.point).norm();
            assert!(
                distance < 1e-4,
                "{object_file}: contact {distance} m off the surface"
            );
        }
    }
}

#[test]
fn franka_grasps_the_ycb_pitcher() {
    check_demonstrations("019_pitcher_base.obj", 7);
}

#[test]
fn franka_grasps_the_drake_plate() {
    check_demonstrations("drake_plate_8in.obj", 8);
}

//! Loading grippers from URDF: the eight real grippers of ../shared/data, kinematics checked by
//! hand, grasp specs, and clear errors for broken descriptions.

mod common;

use std::path::{Path, PathBuf};

use common::{REAL_GRIPPERS, shared_data};

use graspmc::gripper::{
    CollisionGeometry, GraspSpec, Gripper, GripperErrorKind, GripperModel, JointKind, UrdfOptions,
};
use nalgebra::Vector3;

fn urdf_path(data: &Path, name: &str) -> PathBuf {
    data.join("grippers").join(name).join(format!("{name}.urdf"))
}

fn spec(name: &str) -> GraspSpec {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/specs")
        .join(format!("{name}.toml"));
    GraspSpec::from_toml_file(&path).unwrap()
}

#[test]
fn every_shared_gripper_loads() {
    let Some(data) = shared_data() else { return };
    for name in REAL_GRIPPERS {
        let model = GripperModel::from_urdf_file(&urdf_path(&data, name), &UrdfOptions::default())
            .unwrap_or_else(|error| panic!("{name}: {error}"));
        let shapes: usize = model.links().iter().map(|link| link.collisions.len()).sum();
        assert!(shapes > 0, "{name} has no collision shapes");
        assert!(
            model.joints().iter().any(|joint| joint.is_movable()),
            "{name} has no movable joint"
        );
        // Every mesh is in metres: no collision shape reaches farther than 0.5 m.
        let values = vec![0.0; model.joints().len()];
        for (link, pose) in model.links().iter().zip(model.link_poses(&values)) {
            for collision in &link.collisions {
                let radius = collision.shape.compute_local_bounding_sphere().radius();
                assert!(radius < 0.3, "{name}: link {} shape radius {radius} m", link.name);
                assert!(
                    pose.position().norm() < 0.5,
                    "{name}: link {} at {}",
                    link.name,
                    pose.position()
                );
            }
        }
    }
}

#[test]
fn franka_kinematics_match_the_urdf() {
    let Some(data) = shared_data() else { return };
    let model =
        GripperModel::from_urdf_file(&urdf_path(&data, "franka_hand"), &UrdfOptions::default()).unwrap();
    let joint1 = model.joint_index("fr3_finger_joint1").unwrap();
    let joint2 = model.joint_index("fr3_finger_joint2").unwrap();
    assert_eq!(model.joints()[joint1].kind, JointKind::Prismatic);
    let mimic = model.joints()[joint2].mimic.expect("joint2 mimics joint1");
    assert_eq!((mimic.leader, mimic.multiplier, mimic.offset), (joint1, 1.0, 0.0));
    let mut values = vec![0.0; model.joints().len()];
    values[joint1] = 0.04;
    model.apply_mimic(&mut values, |_| true);
    assert_eq!(values[joint2], 0.04);
    let poses = model.link_poses(&values);
    let left = model.link_index("fr3_leftfinger").unwrap();
    let right = model.link_index("fr3_rightfinger").unwrap();
    let tcp = model.link_index("fr3_hand_tcp").unwrap();
    // Left: 0.0584 up, 0.04 along +y. Right: the same joint turned by π about z, so along −y.
    assert!((poses[left].position() - Vector3::new(0.0, 0.04, 0.0584)).norm() < 1e-12);
    assert!((poses[right].position() - Vector3::new(0.0, -0.04, 0.0584)).norm() < 1e-12);
    assert!((poses[tcp].position() - Vector3::new(0.0, 0.0, 0.1034)).norm() < 1e-12);
    let palm = &model.links()[model.link_index("fr3_hand").unwrap()];
    assert!(matches!(
        palm.collisions[0].geometry,
        CollisionGeometry::Mesh { triangles: 200, .. }
    ));
    assert_eq!(model.links()[left].collisions.len(), 4);
}

#[test]
fn robotiq_millimetre_meshes_are_scaled_to_metres() {
    let Some(data) = shared_data() else { return };
    let model =
        GripperModel::from_urdf_file(&urdf_path(&data, "robotiq_2f_85"), &UrdfOptions::default()).unwrap();
    let finger = &model.links()[model.link_index("left_inner_finger").unwrap()];
    let CollisionGeometry::Mesh { path, .. } = &finger.collisions[0].geometry else {
        panic!("the inner finger is a mesh")
    };
    assert!(path.extension().is_some_and(|e| e == "dae"));
    let aabb = finger.collisions[0].shape.compute_local_aabb();
    let extent = aabb.maxs - aabb.mins;
    // MESHES.tsv: 15 × 29.9 × 50.5 mm in the file, scale 0.001.
    assert!(
        (extent.z - 0.0505).abs() < 1e-3 && (extent.x - 0.015).abs() < 1e-3,
        "{extent:?}"
    );
}

#[test]
fn the_shipped_specs_fit_their_grippers() {
    let Some(data) = shared_data() else { return };
    for name in REAL_GRIPPERS {
        let gripper =
            Gripper::from_urdf_file(&urdf_path(&data, name), Some(spec(name)), &UrdfOptions::default())
                .unwrap_or_else(|error| panic!("{name}: {error}"));
        assert!(gripper.fingers().len() >= 2, "{name}");
        for finger in gripper.fingers() {
            assert!(
                !finger.links.is_empty(),
                "{name}: finger {} moves no shape",
                finger.name
            );
        }
        assert!(!gripper.palm_links().is_empty(), "{name} has no palm shape");
    }
    let robotiq = Gripper::from_urdf_file(
        &urdf_path(&data, "robotiq_2f_85"),
        Some(spec("robotiq_2f_85")),
        &UrdfOptions::default(),
    )
    .unwrap();
    assert!(robotiq.fingers().iter().all(|finger| !finger.is_linear));
}

#[test]
fn prismatic_grippers_get_their_spec_inferred() {
    let Some(data) = shared_data() else { return };
    let franka =
        Gripper::from_urdf_file(&urdf_path(&data, "franka_hand"), None, &UrdfOptions::default()).unwrap();
    assert_eq!(franka.spec().frame_link, "fr3_hand_tcp");
    let joints: Vec<(String, f64, f64)> = franka
        .spec()
        .fingers
        .iter()
        .flat_map(|finger| finger.joints.iter().map(|j| (j.joint.clone(), j.open, j.closed)))
        .collect();
    assert_eq!(
        joints,
        vec![
            ("fr3_finger_joint1".to_owned(), 0.04, 0.0),
            ("fr3_finger_joint2".to_owned(), 0.04, 0.0)
        ]
    );
    assert!(franka.fingers().iter().all(|finger| finger.is_linear));
    let wsg = Gripper::from_urdf_file(&urdf_path(&data, "wsg_50"), None, &UrdfOptions::default()).unwrap();
    // The shipped WSG spec says what the inference finds (finger names and frame origin aside).
    let shipped = spec("wsg_50");
    assert_eq!(wsg.spec().frame_link, shipped.frame_link);
    let joints = |spec: &GraspSpec| spec.fingers.iter().map(|f| f.joints.clone()).collect::<Vec<_>>();
    assert_eq!(joints(wsg.spec()), joints(&shipped));
}

const TWO_LINKS: &str = r#"<robot name="t">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="finger"><collision><geometry>GEOMETRY</geometry></collision></link>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="finger"/>
    <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <gazebo reference="palm"><material>Gazebo/Grey</material></gazebo>
  <transmission name="tr"><type>transmission_interface/SimpleTransmission</type>
    <joint name="slide"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="m"><mechanicalReduction>1</mechanicalReduction></actuator></transmission>
</robot>"#;

fn with_geometry(geometry: &str) -> String {
    TWO_LINKS.replace("GEOMETRY", geometry)
}

fn load(
    text: &str,
    base: &Path,
    options: &UrdfOptions,
) -> Result<GripperModel, graspmc::gripper::GripperError> {
    GripperModel::from_urdf_str(text, "test.urdf", base, options)
}

#[test]
fn gazebo_and_transmission_blocks_are_ignored() {
    let model = load(
        &with_geometry(r#"<cylinder radius="0.01" length="0.05"/>"#),
        Path::new("."),
        &UrdfOptions::default(),
    )
    .unwrap();
    assert_eq!(model.links().len(), 2);
    assert_eq!(model.joints().len(), 1);
    // parry cylinders run along y; the URDF one along z: the shape is turned onto z.
    let aabb = model.links()[1].collisions[0]
        .shape
        .compute_aabb(&graspmc_test_pose(&model.links()[1].collisions[0].origin));
    assert!(
        (aabb.maxs.z - 0.025).abs() < 1e-12 && (aabb.maxs.x - 0.01).abs() < 1e-12,
        "{aabb:?}"
    );
}

fn graspmc_test_pose(pose: &graspmc::pose::Pose) -> parry3d_f64::math::Pose {
    graspmc::geometry::to_parry_pose(pose)
}

#[test]
fn mesh_uris_resolve_against_the_folder_and_search_paths() {
    let Some(data) = shared_data() else { return };
    let franka_meshes = data.join("grippers/franka_hand");
    let mesh =
        r#"<mesh filename="package://franka_hand/meshes/robot_ee/franka_hand_white/collision/hand.stl"/>"#;
    let options = UrdfOptions {
        search_paths: vec![data.join("grippers")],
    };
    let model = load(&with_geometry(mesh), Path::new("/nonexistent"), &options).unwrap();
    assert!(matches!(
        model.links()[1].collisions[0].geometry,
        CollisionGeometry::Mesh { triangles: 200, .. }
    ));
    // A search path that is the package folder itself.
    let options = UrdfOptions {
        search_paths: vec![franka_meshes.clone()],
    };
    assert!(load(&with_geometry(mesh), Path::new("/nonexistent"), &options).is_ok());
    // Relative to the URDF's folder.
    let relative = r#"<mesh filename="meshes/robot_ee/franka_hand_white/collision/hand.stl"/>"#;
    assert!(load(&with_geometry(relative), &franka_meshes, &UrdfOptions::default()).is_ok());
}

#[test]
fn broken_descriptions_get_errors_naming_the_file_and_element() {
    let scratch = tempfile::tempdir().unwrap();
    let base = scratch.path().to_path_buf();
    let missing = load(
        &with_geometry(r#"<mesh filename="meshes/none.stl"/>"#),
        &base,
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(missing.kind, GripperErrorKind::MissingMesh { .. }));
    let text = missing.to_string();
    assert!(
        text.contains("test.urdf") && text.contains("link `finger` collision 1") && text.contains("none.stl"),
        "{text}"
    );

    let package = load(
        &with_geometry(r#"<mesh filename="package://nowhere/a.stl"/>"#),
        &base,
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(
        package.to_string().contains("unknown package `nowhere`"),
        "{package}"
    );

    std::fs::write(base.join("empty.stl"), "solid empty\nendsolid empty\n").unwrap();
    let empty = load(
        &with_geometry(r#"<mesh filename="empty.stl"/>"#),
        &base,
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(empty.kind, GripperErrorKind::BadMesh(_)), "{empty}");
    assert!(empty.to_string().contains("empty.stl"), "{empty}");

    let malformed = load(
        "<robot name=\"x\"><link name=\"a\"></robot>",
        &base,
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(
        matches!(malformed.kind, GripperErrorKind::Malformed(_)),
        "{malformed}"
    );

    let negative = load(
        &with_geometry(r#"<box size="0.1 -0.1 0.1"/>"#),
        &base,
        &UrdfOptions::default(),
    )
    .unwrap_err();
    assert!(negative.to_string().contains("box size"), "{negative}");

    let looped = r#"<robot name="l"><link name="a"/><link name="b"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
      <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>"#;
    let error = load(looped, &base, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(error.kind, GripperErrorKind::BadTree(_)) && error.to_string().contains("loop"),
        "{error}"
    );

    let two_roots = r#"<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let error = load(two_roots, &base, &UrdfOptions::default()).unwrap_err();
    assert!(error.to_string().contains("2 root links (`a`, `c`"), "{error}");

    let two_parents = r#"<robot name="p"><link name="a"/><link name="b"/><link name="c"/>
      <joint name="ac" type="fixed"><parent link="a"/><child link="c"/></joint>
      <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint></robot>"#;
    let error = load(two_parents, &base, &UrdfOptions::default()).unwrap_err();
    assert!(
        error.to_string().contains("joint `bc`") && error.to_string().contains("two parents"),
        "{error}"
    );

    let floating = TWO_LINKS
        .replace("type=\"prismatic\"", "type=\"floating\"")
        .replace("GEOMETRY", "<sphere radius=\"0.01\"/>");
    let error = load(&floating, &base, &UrdfOptions::default()).unwrap_err();
    assert!(
        matches!(error.kind, GripperErrorKind::UnsupportedJoint(_)),
        "{error}"
    );

    let missing_file =
        GripperModel::from_urdf_file(&base.join("absent.urdf"), &UrdfOptions::default()).unwrap_err();
    assert!(
        missing_file.is_io() && missing_file.to_string().contains("absent.urdf"),
        "{missing_file}"
    );
}

#[test]
fn bad_specs_are_refused() {
    let model = load(
        &with_geometry(r#"<sphere radius="0.01"/>"#),
        Path::new("."),
        &UrdfOptions::default(),
    )
    .unwrap();
    let good = GraspSpec::from_toml_str(
        "frame_link = \"palm\"\n[[finger]]\nname = \"f\"\njoints = [{ joint = \"slide\", open = 0.04, closed = 0.0 }]\n",
        "spec.toml",
    )
    .unwrap();
    assert!(Gripper::new(model.clone(), Some(good.clone()), "t").is_ok());
    let mut unknown = good.clone();
    unknown.fingers[0].joints[0].joint = "nope".into();
    let error = Gripper::new(model.clone(), Some(unknown), "t").unwrap_err();
    assert!(error.to_string().contains("unknown joint `nope`"), "{error}");
    let mut outside = good.clone();
    outside.fingers[0].joints[0].open = 0.05;
    assert!(
        Gripper::new(model.clone(), Some(outside), "t")
            .unwrap_err()
            .to_string()
            .contains("within [0, 0.04]")
    );
    let mut frame = good;
    frame.frame_link = "finger".into();
    assert!(
        Gripper::new(model, Some(frame), "t")
            .unwrap_err()
            .to_string()
            .contains("moves the frame link")
    );
    let typo = GraspSpec::from_toml_str("frame_lnk = \"palm\"\n", "spec.toml").unwrap_err();
    assert!(
        typo.to_string().contains("spec.toml") && typo.to_string().contains("frame_lnk"),
        "{typo}"
    );
}

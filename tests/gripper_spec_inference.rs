//! Grasp specs inferred from the URDF alone: the eight real grippers of ../shared/data close
//! each finger the way their hand-checked specs (tests/data/specs) do; hand-written specs that
//! close a finger away from the others, or leave a link moved by two fingers, are refused with
//! messages naming the spec file, the line, the finger and the joint.

mod common;

use std::path::{Path, PathBuf};

use common::{REAL_GRIPPERS, required_shared_data};
use graspmc::gripper::{GraspSpec, Gripper, GripperError, GripperModel, UrdfOptions};
use nalgebra::Vector3;
use tempfile::TempDir;

fn urdf_path(name: &str) -> PathBuf {
    required_shared_data()
        .join("grippers")
        .join(name)
        .join(format!("{name}.urdf"))
}

fn spec_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/specs")
        .join(format!("{name}.toml"))
}

fn load(name: &str, spec: Option<GraspSpec>) -> Result<Gripper, GripperError> {
    Gripper::from_urdf_file(&urdf_path(name), spec, &UrdfOptions::default())
}

fn hand_checked(name: &str) -> Gripper {
    let spec = GraspSpec::from_toml_file(&spec_path(name)).unwrap();
    load(name, Some(spec)).unwrap_or_else(|error| panic!("{name} with its hand-checked spec: {error}"))
}

/// For each finger of `a`, the finger of `b` that moves the same links.
fn matching_fingers(name: &str, a: &Gripper, b: &Gripper) -> Vec<usize> {
    a.fingers()
        .iter()
        .map(|finger| {
            b.fingers()
                .iter()
                .position(|other| other.links == finger.links)
                .unwrap_or_else(|| panic!("{name}: no inferred finger moves the links of `{}`", finger.name))
        })
        .collect()
}

#[test]
fn every_shared_gripper_loads_without_a_spec() {
    for name in REAL_GRIPPERS {
        let gripper = load(name, None).unwrap_or_else(|error| panic!("{name}: {error}"));
        assert_eq!(
            gripper.fingers().len(),
            hand_checked(name).fingers().len(),
            "{name}: {:?}",
            gripper.spec()
        );
    }
}

/// At every closure along the way, every joint of the inferred spec is where the hand-checked
/// spec puts it: the same fingers, closing the same way, by the same amounts.
#[test]
fn inferred_specs_close_each_finger_as_the_hand_checked_ones() {
    for name in REAL_GRIPPERS {
        let checked = hand_checked(name);
        let inferred = load(name, None).unwrap();
        let matching = matching_fingers(name, &checked, &inferred);
        for t in [0.0, 0.25, 0.5, 1.0] {
            for (finger, &other) in matching.iter().enumerate() {
                let mut closure = vec![0.0; checked.fingers().len()];
                closure[finger] = t;
                let mut inferred_closure = vec![0.0; closure.len()];
                inferred_closure[other] = t;
                let expected = checked.joint_values(&closure);
                let got = inferred.joint_values(&inferred_closure);
                for (joint, (e, g)) in expected.iter().zip(&got).enumerate() {
                    assert!(
                        (e - g).abs() < 1e-6,
                        "{name}: finger `{}` at closure {t}: joint `{}` is {g}, the hand-checked spec says {e}",
                        checked.fingers()[finger].name,
                        checked.model().joints()[joint].name
                    );
                }
            }
        }
    }
}

/// The approach axis points from the palm into the fingers, as in the hand-checked specs (the
/// frames may differ: the inferred frame of a gripper without a TCP link sits between the
/// fingertips).
#[test]
fn inferred_approach_axes_match_the_hand_checked_ones() {
    for name in REAL_GRIPPERS {
        let checked = hand_checked(name);
        let inferred = load(name, None).unwrap();
        let model = checked.model();
        let rotation_of = |gripper: &Gripper| {
            let frame = gripper.frame_link();
            let values = gripper.joint_values(&vec![0.0; gripper.fingers().len()]);
            let link = model.link_poses(&values)[frame];
            let origin = gripper.spec().frame_origin.pose().unwrap();
            *link.compose(&origin).orientation()
        };
        let checked_axis = rotation_of(&checked) * checked.approach_axis().into_inner();
        let inferred_axis = rotation_of(&inferred) * inferred.approach_axis().into_inner();
        assert!(
            checked_axis.dot(&inferred_axis) > 1.0 - 1e-9,
            "{name}: inferred approach {inferred_axis:?}, hand-checked {checked_axis:?}"
        );
    }
}

/// Grippers with a TCP-like link use it; the others get a frame between their fingertips.
#[test]
fn inferred_frames_sit_at_the_tool_centre_or_between_the_fingertips() {
    let expected = [
        ("franka_hand", "fr3_hand_tcp"),
        ("pr2_gripper", "l_gripper_tool_frame"),
        ("schunk_sdh", "sdh_grasp_link"),
        ("baxter_electric_gripper", "left_gripper"),
    ];
    for (name, frame) in expected {
        let gripper = load(name, None).unwrap();
        assert_eq!(gripper.spec().frame_link, frame, "{name}");
        assert_eq!(gripper.spec().frame_origin.xyz, [0.0; 3], "{name}");
    }
    for name in ["robotiq_2f_85", "robotiq_2f_140", "wsg_50", "barrett_bh282"] {
        let gripper = load(name, None).unwrap();
        let model = gripper.model();
        assert_eq!(
            gripper.spec().frame_link,
            model.links()[model.root()].name,
            "{name}"
        );
        // The frame is as far from each fingertip link sideways (off the approach axis): it
        // lies on the grasp axis.
        let poses = gripper.link_poses_in_frame(&gripper.joint_values(&vec![0.0; gripper.fingers().len()]));
        let axis = gripper.approach_axis().into_inner();
        let sideways: Vec<f64> = gripper
            .fingers()
            .iter()
            .map(|finger| {
                let tip = *finger.links.iter().max_by_key(|&&l| depth(model, l)).unwrap();
                let p = poses[tip].position();
                (p - axis * p.dot(&axis)).norm()
            })
            .collect();
        let spread = sideways.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
            - sideways.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(
            spread < 0.01,
            "{name}: fingertip links {sideways:?} m off the grasp axis"
        );
    }
}

fn depth(model: &GripperModel, link: usize) -> usize {
    let mut depth = 0;
    let mut current = link;
    while let Some(joint) = model.joints().iter().find(|j| j.child == current) {
        current = joint.parent;
        depth += 1;
    }
    depth
}

/// The inferred spec written as TOML reads back to the same spec, and loads the same gripper.
#[test]
fn inferred_specs_round_trip_through_toml() {
    for name in REAL_GRIPPERS {
        let inferred = load(name, None).unwrap();
        let text = inferred.spec().to_toml_string();
        let read = GraspSpec::from_toml_str(&text, "written.toml").unwrap();
        assert_eq!(&read, inferred.spec(), "{name}:\n{text}");
        let again = load(name, Some(read)).unwrap();
        assert_eq!(again.fingers().len(), inferred.fingers().len());
    }
}

fn write_spec(scratch: &TempDir, file: &str, text: &str) -> (PathBuf, GripperError) {
    let path = scratch.path().join(file);
    std::fs::write(&path, text).unwrap();
    let spec = GraspSpec::from_toml_file(&path).unwrap();
    let error = load("franka_hand", Some(spec)).expect_err("the spec is refused");
    (path, error)
}

const FRANKA_HEAD: &str = "frame_link = \"fr3_hand_tcp\"\n\n[[finger]]\nname = \"left\"\njoints = [{ joint = \"fr3_finger_joint1\", open = 0.04, closed = 0.0 }]\n\n";

#[test]
fn a_finger_closing_away_is_refused_naming_the_file_line_finger_and_joint() {
    let scratch = tempfile::tempdir().unwrap();
    let text = format!(
        "{FRANKA_HEAD}[[finger]]\nname = \"right\"\njoints = [\n  {{ joint = \"fr3_finger_joint2\", open = 0.0, closed = 0.04 }},\n]\n"
    );
    let (path, error) = write_spec(&scratch, "away.toml", &text);
    let message = error.to_string();
    assert_eq!(error.file, path.display().to_string(), "{message}");
    assert!(message.contains("line 10"), "{message}");
    assert!(message.contains("finger `right`"), "{message}");
    assert!(message.contains("fr3_finger_joint2"), "{message}");
    assert!(message.contains("closes away"), "{message}");
}

#[test]
fn a_link_moved_by_two_fingers_is_refused_naming_the_mimic_joint() {
    // The Robotiq 2F-85 with the right inner finger's joint (a mimic of the left finger's
    // driver) left out of the right finger: closing the left finger would move it.
    let scratch = tempfile::tempdir().unwrap();
    let text = "frame_link = \"robotiq_arg2f_base_link\"\n\n[[finger]]\nname = \"left\"\njoints = [\n  { joint = \"finger_joint\", open = 0.0, closed = 0.8 },\n]\n\n[[finger]]\nname = \"right\"\njoints = [\n  { joint = \"right_outer_knuckle_joint\", open = 0.0, closed = 0.8 },\n  { joint = \"right_inner_knuckle_joint\", open = 0.0, closed = 0.8 },\n]\n";
    let path = scratch.path().join("two.toml");
    std::fs::write(&path, text).unwrap();
    let spec = GraspSpec::from_toml_file(&path).unwrap();
    let error = load("robotiq_2f_85", Some(spec)).expect_err("the spec is refused");
    let message = error.to_string();
    assert_eq!(error.file, path.display().to_string(), "{message}");
    assert!(message.contains("right_inner_finger"), "{message}");
    assert!(message.contains("finger `right`"), "{message}");
    assert!(message.contains("line 9"), "{message}");
    assert!(message.contains("follows `finger_joint`"), "{message}");
}

#[test]
fn spec_file_errors_name_the_file_the_line_and_the_finger() {
    let scratch = tempfile::tempdir().unwrap();
    let text = format!(
        "{FRANKA_HEAD}[[finger]]\nname = \"right\"\njoints = [\n  {{ joint = \"fr3_finger_joint2\", open = 0.04, closed = 0.0 }},\n  {{ joint = \"no_such_joint\", open = 0.0, closed = 1.0 }},\n]\n"
    );
    let (path, error) = write_spec(&scratch, "unknown.toml", &text);
    let message = error.to_string();
    assert_eq!(error.file, path.display().to_string());
    assert!(message.contains("line 11, finger `right`"), "{message}");
    assert!(message.contains("unknown joint `no_such_joint`"), "{message}");
    // A malformed file: the line of the fault.
    let broken = scratch.path().join("broken.toml");
    std::fs::write(
        &broken,
        "frame_link = \"fr3_hand_tcp\"\n\n[[finger]]\nname = left\n",
    )
    .unwrap();
    let error = GraspSpec::from_toml_file(&broken).unwrap_err();
    assert!(error.to_string().contains("line 4"), "{error}");
}

#[test]
fn a_frame_origin_moves_the_gripper_frame() {
    let checked = hand_checked("franka_hand");
    let mut spec = checked.spec().clone();
    spec.frame_origin.xyz = [0.0, 0.0, 0.01];
    let moved = load("franka_hand", Some(spec)).unwrap();
    let values = checked.joint_values(&[0.0, 0.0]);
    let palm = checked.model().link_index("fr3_hand").unwrap();
    let before = checked.link_poses_in_frame(&values)[palm];
    let after = moved.link_poses_in_frame(&values)[palm];
    assert!((before.position() - after.position() - Vector3::new(0.0, 0.0, 0.01)).norm() < 1e-12);
}

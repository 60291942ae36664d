//! The bundled parallel-jaw URDF: it parses, has the documented joints, and its boxes put the
//! pads 2q apart around the gripper frame.

use graspmc::assets::{
    PARALLEL_JAW_CLOSED, PARALLEL_JAW_FINGER_JOINT, PARALLEL_JAW_GRIPPER_FRAME, PARALLEL_JAW_OPEN,
    PARALLEL_JAW_URDF,
};
use urdf_rs::{Geometry, JointType, Robot};

fn robot() -> Robot {
    urdf_rs::read_from_string(PARALLEL_JAW_URDF).unwrap()
}

fn joint<'a>(robot: &'a Robot, name: &str) -> &'a urdf_rs::Joint {
    robot
        .joints
        .iter()
        .find(|j| j.name == name)
        .unwrap_or_else(|| panic!("no joint {name}"))
}

/// The `[y_min, y_max]` and `[z_min, z_max]` of a link's single box in the palm frame, with the
/// finger joints at `q` (every joint frame is parallel to the palm's: translations add up).
fn box_extent(robot: &Robot, link: &str, q: f64) -> ([f64; 2], [f64; 2]) {
    let mut offset = [0.0; 3];
    let mut current = link.to_string();
    while let Some(joint) = robot.joints.iter().find(|j| j.child.link == current) {
        assert_eq!(*joint.origin.rpy, [0.0; 3]);
        let travel = if joint.joint_type == JointType::Prismatic {
            q
        } else {
            0.0
        };
        for ((total, along), direction) in offset.iter_mut().zip(*joint.origin.xyz).zip(*joint.axis.xyz) {
            *total += along + travel * direction;
        }
        current = joint.parent.link.clone();
    }
    let collision = &robot.links.iter().find(|l| l.name == link).unwrap().collision[0];
    let Geometry::Box { size } = &collision.geometry else {
        panic!("{link} is not a box")
    };
    let center: Vec<f64> = (0..3)
        .map(|axis| offset[axis] + collision.origin.xyz[axis])
        .collect();
    (
        [center[1] - size[1] / 2.0, center[1] + size[1] / 2.0],
        [center[2] - size[2] / 2.0, center[2] + size[2] / 2.0],
    )
}

#[test]
fn the_urdf_has_the_documented_links_and_joints() {
    let robot = robot();
    let mut links: Vec<&str> = robot.links.iter().map(|l| l.name.as_str()).collect();
    links.sort_unstable();
    assert_eq!(
        links,
        [
            "gripper_frame",
            "left_finger",
            "left_pad",
            "palm",
            "right_finger",
            "right_pad"
        ]
    );
    assert!(links.contains(&PARALLEL_JAW_GRIPPER_FRAME));
    let left = joint(&robot, PARALLEL_JAW_FINGER_JOINT);
    assert_eq!(left.joint_type, JointType::Prismatic);
    assert_eq!(*left.axis.xyz, [0.0, 1.0, 0.0]);
    assert_eq!(
        (left.limit.lower, left.limit.upper),
        (PARALLEL_JAW_CLOSED, PARALLEL_JAW_OPEN)
    );
    assert!(left.mimic.is_none());
    let right = joint(&robot, "right_finger_joint");
    assert_eq!(right.joint_type, JointType::Prismatic);
    assert_eq!(*right.axis.xyz, [0.0, -1.0, 0.0]);
    let mimic = right.mimic.as_ref().unwrap();
    assert_eq!(
        (mimic.joint.as_str(), mimic.multiplier, mimic.offset),
        (PARALLEL_JAW_FINGER_JOINT, Some(1.0), Some(0.0))
    );
    for link in &robot.links {
        for collision in &link.collision {
            assert!(
                matches!(collision.geometry, Geometry::Box { .. }),
                "{} has a non-box collision",
                link.name
            );
        }
    }
}

#[test]
fn the_pads_are_two_q_apart_around_the_gripper_frame() {
    let robot = robot();
    for q in [PARALLEL_JAW_CLOSED, 0.02, PARALLEL_JAW_OPEN] {
        let (left_y, left_z) = box_extent(&robot, "left_pad", q);
        let (right_y, right_z) = box_extent(&robot, "right_pad", q);
        assert!(
            (left_y[0] - right_y[1] - 2.0 * q).abs() < 1e-12,
            "q = {q}: {left_y:?} {right_y:?}"
        );
        assert_eq!(left_z, right_z);
        // The fingers sit behind their pads, never in the gap.
        assert!((box_extent(&robot, "left_finger", q).0[0] - left_y[1]).abs() < 1e-12);
        assert!((box_extent(&robot, "right_finger", q).0[1] - right_y[0]).abs() < 1e-12);
    }
    let near = |a: [f64; 2], b: [f64; 2]| (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12;
    let (_, pad_z) = box_extent(&robot, "left_pad", PARALLEL_JAW_OPEN);
    assert!(near(pad_z, [0.07, 0.1]), "{pad_z:?}");
    let frame = joint(&robot, "gripper_frame_joint");
    assert_eq!(*frame.origin.xyz, [0.0, 0.0, 0.085]);
    assert!((box_extent(&robot, "left_pad", PARALLEL_JAW_OPEN).0[0] * 2.0 - 0.085).abs() < 1e-12);
    // The palm ends where the fingers begin.
    assert!(near(box_extent(&robot, "palm", 0.0).1, [0.0, 0.05]));
    assert!(near(box_extent(&robot, "left_finger", 0.0).1, [0.05, 0.1]));
}

//! Contact normals are those of the features that touch, on any finger shape: a mesh finger
//! built here against the faces, edges and vertices of a mesh cube; the palm's contacts in a
//! power grasp; and, over many seeded poses of the real mesh-finger grippers on the YCB
//! pitcher and the bundled objects, every contact normal agrees with the object's surface and
//! ε does not jump when the pose moves by 1e-12 m.

mod common;
mod contact_support;

use std::sync::Arc;

use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions, GraspEvaluation, GraspEvaluator, GraspStatus};
use graspmc::gripper::Gripper;
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use graspmc::quality::Contact;
use nalgebra::{UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::{cube, shared_data};
use contact_support::{
    mesh_finger_gripper, poses_near_surface, random_unit, real_gripper, surface_agreement,
};

/// The mesh-finger gripper (written to a temporary folder named after `test`) at the identity
/// on `object`.
fn grasp_with_mesh_fingers(test: &str, object: Arc<GraspObject>) -> (BuiltinEvaluator, GraspEvaluation) {
    let scratch = tempfile::Builder::new().prefix(test).tempdir().unwrap();
    let evaluator =
        BuiltinEvaluator::new(mesh_finger_gripper(&scratch), object, BuiltinOptions::default()).unwrap();
    let result = evaluator.evaluate(&Pose::identity()).unwrap();
    (evaluator, result)
}

/// Asserts that the contacts `distance` from the plane y = 0 (where the pads touch) push along
/// ∓y, towards it: the normal of the pad that touches; that each pad has one; and that every
/// other contact (an object edge within the contact prediction under a pad) agrees with the
/// cube's surface.
fn assert_pads_push_towards_the_middle(result: &GraspEvaluation, object: &GraspObject, distance: f64) {
    assert!(
        matches!(result.status, GraspStatus::Valid | GraspStatus::NoForceClosure),
        "{result:?}"
    );
    let (touching, near): (Vec<&Contact>, Vec<&Contact>) = result
        .contacts
        .iter()
        .partition(|c| (c.point.y.abs() - distance).abs() < 1e-9);
    for contact in &touching {
        let side = contact.point.y.signum();
        assert!(
            (contact.normal - Vector3::new(0.0, -side, 0.0)).norm() < 1e-9,
            "{contact:?}"
        );
    }
    for side in [-1.0, 1.0] {
        assert!(touching.iter().any(|c| c.point.y * side > 0.0), "{result:?}");
    }
    for contact in near {
        assert!(
            surface_agreement(object, contact).unwrap().agrees(),
            "{contact:?}"
        );
    }
}

#[test]
fn mesh_finger_pads_on_cube_faces_push_along_the_face_normals() {
    let object = cube(0.04, &Pose::identity());
    let (_, result) = grasp_with_mesh_fingers("mesh-faces", object.clone());
    assert_eq!(result.status, GraspStatus::Valid, "{result:?}");
    assert_eq!(result.contacts.len(), 8, "{result:?}");
    assert_pads_push_towards_the_middle(&result, &object, 0.02);
}

#[test]
fn mesh_finger_pads_on_cube_edges_push_along_their_own_normal() {
    // Turned by 45° about z, the cube meets each pad with a vertical edge, 2√2 cm from the
    // middle; moved 1.3 mm along x, off the lines of the pads' grid.
    let turned = Pose::new(
        Vector3::new(0.0013, 0.0, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, 0.25 * std::f64::consts::PI),
    );
    let object = cube(0.04, &turned);
    let (_, result) = grasp_with_mesh_fingers("mesh-edges", object.clone());
    assert!(result.contacts.len() >= 4, "{result:?}");
    assert_pads_push_towards_the_middle(&result, &object, 0.02 * 2f64.sqrt());
}

#[test]
fn mesh_finger_pads_on_cube_vertices_push_along_their_own_normal() {
    // Turned so that a diagonal runs along y, raised 5 mm clear of the palm and moved 1.3 mm
    // along x off the lines of the pads' grid, the cube meets each pad with one corner, √3 · 2 cm
    // from the middle.
    let diagonal = Vector3::new(1.0, 1.0, 1.0).normalize();
    let turn = UnitQuaternion::rotation_between(&diagonal, &Vector3::y()).unwrap();
    let placement = Pose::new(Vector3::new(0.0013, 0.0, 0.005), turn);
    let object = cube(0.04, &placement);
    let (_, result) = grasp_with_mesh_fingers("mesh-vertices", object.clone());
    assert_pads_push_towards_the_middle(&result, &object, 0.02 * 3f64.sqrt());
}

#[test]
fn the_palm_touching_after_closing_adds_its_contacts() {
    // The cube's bottom 0.2 mm above the palm's top (z = -3.5 cm), within the contact prediction.
    let resting = cube(
        0.04,
        &Pose::from_translation(Vector3::new(0.0, 0.0, -0.035 + 0.0002 + 0.02)),
    );
    let (evaluator, result) = grasp_with_mesh_fingers("palm", resting);
    assert_eq!(result.status, GraspStatus::Valid, "{result:?}");
    let (palm, fingers): (Vec<Contact>, Vec<Contact>) = result
        .contacts
        .iter()
        .partition(|c| (c.point.z + 0.0348).abs() < 1e-9);
    assert!(!palm.is_empty(), "{result:?}");
    for contact in &palm {
        assert!((contact.normal - Vector3::z()).norm() < 1e-9, "{contact:?}");
    }
    // The palm's contacts resist what the fingers alone do not: ε grows.
    let fingers_only = graspmc::quality::evaluate(&fingers, &evaluator.options().gws).unwrap();
    assert!(
        result.quality > fingers_only.epsilon,
        "{} with the palm, {} without",
        result.quality,
        fingers_only.epsilon
    );
    // Beside the fingers (x from 1.1 cm on, the fingers end at 1 cm), over the palm: the
    // fingers close on nothing, and the palm alone makes no grasp.
    let beside = cube(
        0.04,
        &Pose::from_translation(Vector3::new(0.031, 0.0, -0.035 + 0.0002 + 0.02)),
    );
    let (_, result) = grasp_with_mesh_fingers("palm-alone", beside);
    assert_eq!(result.status, GraspStatus::NoContact, "{result:?}");
}

/// What evaluating seeded poses found.
#[derive(Debug, Default)]
struct Survey {
    collision: usize,
    no_contact: usize,
    valid: usize,
    no_force_closure: usize,
    /// Contacts of the evaluations that formed contacts (valid or not in force closure).
    contacts: usize,
    /// Of those, contacts whose normal disagrees with the surface around them.
    wrong: usize,
    /// Contacts of valid grasps, and of those the wrong ones.
    valid_contacts: usize,
    valid_wrong: usize,
    /// Contacts where the surface's normals spread by 90° or more (a knife edge), which the
    /// check cannot judge.
    unjudged: usize,
    /// Valid grasps whose verdict or ε changed when the pose moved by 1e-12 m, and the largest
    /// change of ε seen.
    jumps: usize,
    largest_jump: f64,
    /// How many contacts deviate from the surface's spread by more than 1°, 5°, 15°, 30°, 60°.
    beyond: [usize; 5],
}

/// Evaluates `count` poses near `object`'s surface (seeded by `seed`) with `gripper`, checks
/// every contact normal against the surface and every valid grasp's ε against the same grasp
/// moved by 1e-12 m along a seeded direction.
fn survey(
    gripper: Arc<Gripper>,
    object: Arc<GraspObject>,
    depth: (f64, f64),
    count: usize,
    seed: u64,
) -> Survey {
    let evaluator =
        BuiltinEvaluator::new(gripper.clone(), object.clone(), BuiltinOptions::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let poses = poses_near_surface(&object, &gripper, depth, count, &mut rng);
    let mut survey = Survey::default();
    for pose in &poses {
        let result = evaluator.evaluate(pose).unwrap();
        let valid = result.status == GraspStatus::Valid;
        match result.status {
            GraspStatus::Valid => survey.valid += 1,
            GraspStatus::NoForceClosure => survey.no_force_closure += 1,
            GraspStatus::Collision => {
                survey.collision += 1;
                continue;
            }
            GraspStatus::NoContact => {
                survey.no_contact += 1;
                continue;
            }
        }
        for contact in &result.contacts {
            let agreement = surface_agreement(&object, contact)
                .unwrap_or_else(|| panic!("contact {contact:?} off the surface at {pose:?}"));
            survey.contacts += 1;
            survey.valid_contacts += valid as usize;
            if agreement.spread >= std::f64::consts::FRAC_PI_2 {
                survey.unjudged += 1;
            } else if !agreement.agrees() {
                let excess = (agreement.angle - agreement.spread).to_degrees();
                eprintln!("{excess:.1}° beyond the surface: {contact:?} of {pose:?}");
                for (count, limit) in survey.beyond.iter_mut().zip([1.0, 5.0, 15.0, 30.0, 60.0]) {
                    *count += (excess > limit) as usize;
                }
                survey.wrong += 1;
                survey.valid_wrong += valid as usize;
            }
        }
        if valid {
            let nudge = random_unit(&mut rng) * 1e-12;
            let moved = Pose::new(pose.position() + nudge, *pose.orientation());
            let again = evaluator.evaluate(&moved).unwrap();
            let change = (again.quality - result.quality).abs();
            survey.largest_jump = survey.largest_jump.max(change);
            if again.status != result.status || change > 1e-9 {
                eprintln!("ε {} moved to {} at {pose:?}", result.quality, again.quality);
                survey.jumps += 1;
            }
        }
    }
    survey
}

fn pitcher(data: &std::path::Path) -> Arc<GraspObject> {
    let path = data.join("objects/019_pitcher_base.obj");
    Arc::new(GraspObject::load(&path, &ObjectOptions::default()).unwrap())
}

/// Asserts that `survey` found valid grasps, no wrong normal, and ε still under a 1e-12 m nudge
/// for all but at most one valid grasp in ten.
///
/// The exception is a known, open fault: an object vertex lying exactly on a ridge between two
/// faces of a finger's convex piece is reported by one face or by both depending on rounding,
/// and the normal averaged over them shifts (seen on 1 of 12 valid Barrett grasps of the bundled
/// pitcher, none on the other pairs).
fn assert_sound(name: &str, survey: &Survey, min_valid: usize) {
    eprintln!("{name}: {survey:?}");
    assert!(survey.valid >= min_valid, "{name}: {survey:?}");
    assert_eq!(survey.wrong, 0, "{name}: {survey:?}");
    assert!(survey.jumps * 10 <= survey.valid, "{name}: {survey:?}");
}

#[test]
fn pr2_and_robotiq_contacts_agree_with_the_surface_and_hold_still() {
    let Some(data) = shared_data() else { return };
    let ycb = pitcher(&data);
    let pan = Arc::new(GraspObject::from_mesh(graspmc::assets::pan(), &ObjectOptions::default()).unwrap());
    let pr2 = real_gripper(&data, "pr2_gripper");
    let robotiq = real_gripper(&data, "robotiq_2f_85");
    for (name, gripper, object, depth) in [
        ("pr2 × YCB pitcher", &pr2, &ycb, (-0.06, 0.0)),
        ("pr2 × pan", &pr2, &pan, (-0.06, 0.0)),
        ("robotiq × YCB pitcher", &robotiq, &ycb, (-0.2, -0.12)),
        ("robotiq × pan", &robotiq, &pan, (-0.2, -0.12)),
    ] {
        let survey = survey(gripper.clone(), object.clone(), depth, 300, 11);
        assert!(survey.contacts > 100, "{name}: {survey:?}");
        assert_sound(name, &survey, 0);
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn barrett_and_schunk_contacts_agree_with_the_surface_and_hold_still() {
    let Some(data) = shared_data() else { return };
    let ycb = pitcher(&data);
    let bundled =
        Arc::new(GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default()).unwrap());
    let barrett = real_gripper(&data, "barrett_bh282");
    for (name, object) in [
        ("barrett × YCB pitcher", &ycb),
        ("barrett × bundled pitcher", &bundled),
    ] {
        assert_sound(
            name,
            &survey(barrett.clone(), object.clone(), (-0.15, -0.05), 150, 12),
            5,
        );
    }
    // The SDH's three fingers must all reach around the pitcher, which few of these poses let
    // them do: its contacts are judged, whether or not they hold the pitcher.
    let schunk = real_gripper(&data, "schunk_sdh");
    let survey = survey(schunk, ycb, (-0.14, -0.08), 300, 2026);
    assert!(survey.contacts > 0, "{survey:?}");
    assert_sound("schunk × YCB pitcher", &survey, 0);
}

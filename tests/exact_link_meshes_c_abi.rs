//! `gmc_evaluator_options.exact_link_meshes` through the C ABI gives bit for bit the results
//! of the Rust evaluator with `BuiltinOptions::exact_link_meshes` (and 0 those of the convex
//! stand-ins), on the Robotiq 2F-85, whose links are meshes, near the bundled pan.

mod common;
mod contact_support;

use std::ffi::CString;
use std::sync::Arc;

use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions, GraspEvaluator, GraspStatus, gripper_depth_range};
use graspmc::ffi::{
    GMC_GRASP_COLLISION, GMC_GRASP_NO_CONTACT, GMC_GRASP_NO_FORCE_CLOSURE, GMC_GRASP_VALID, gmc_contact,
    gmc_evaluator, gmc_evaluator_evaluate, gmc_evaluator_free, gmc_evaluator_new_builtin,
    gmc_evaluator_options, gmc_evaluator_options_default_sized, gmc_grasp_result, gmc_gripper,
    gmc_gripper_free, gmc_gripper_load_urdf, gmc_object, gmc_object_free, gmc_object_new_bundled, gmc_pose,
    gmc_status,
};
use graspmc::gripper::{Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The C verdict code of a status.
fn status_code(status: GraspStatus) -> u32 {
    match status {
        GraspStatus::Valid => GMC_GRASP_VALID,
        GraspStatus::Collision => GMC_GRASP_COLLISION,
        GraspStatus::NoContact => GMC_GRASP_NO_CONTACT,
        GraspStatus::NoForceClosure => GMC_GRASP_NO_FORCE_CLOSURE,
    }
}

#[test]
fn the_c_option_gives_the_results_of_the_rust_evaluator_bit_for_bit() {
    let data = common::required_shared_data();
    let urdf = data.join("grippers/robotiq_2f_85/robotiq_2f_85.urdf");
    let gripper = Arc::new(Gripper::from_urdf_file(&urdf, None, &UrdfOptions::default()).unwrap());
    let object = Arc::new(
        GraspObject::from_mesh(
            graspmc::assets::object_mesh("pan").unwrap(),
            &ObjectOptions::default(),
        )
        .unwrap(),
    );
    let depths = gripper_depth_range(&gripper.approach_reach());
    let poses =
        contact_support::poses_near_surface(&object, &gripper, depths, 20, &mut ChaCha8Rng::seed_from_u64(9));

    let path = CString::new(urdf.to_str().unwrap()).unwrap();
    let name = CString::new("pan").unwrap();
    let mut c_gripper: *const gmc_gripper = std::ptr::null();
    let mut c_object: *const gmc_object = std::ptr::null();
    // SAFETY: valid NUL-terminated strings and out-pointers.
    unsafe {
        assert_eq!(
            gmc_gripper_load_urdf(path.as_ptr(), std::ptr::null(), &mut c_gripper),
            gmc_status::Ok
        );
        assert_eq!(
            gmc_object_new_bundled(name.as_ptr(), std::ptr::null(), &mut c_object),
            gmc_status::Ok
        );
    }
    let mut with_contacts = 0;
    for exact in [0u32, 1] {
        let rust = BuiltinEvaluator::new(
            gripper.clone(),
            object.clone(),
            BuiltinOptions {
                exact_link_meshes: exact == 1,
                ..BuiltinOptions::default()
            },
        )
        .unwrap();
        // SAFETY: a zeroed struct is filled by the defaults call before use.
        let mut options: gmc_evaluator_options = unsafe { std::mem::zeroed() };
        let mut evaluator: *const gmc_evaluator = std::ptr::null();
        // SAFETY: live handles and valid out-pointers.
        unsafe {
            assert_eq!(
                gmc_evaluator_options_default_sized(&mut options, size_of::<gmc_evaluator_options>()),
                gmc_status::Ok
            );
            options.exact_link_meshes = exact;
            assert_eq!(
                gmc_evaluator_new_builtin(c_gripper, c_object, &options, &mut evaluator),
                gmc_status::Ok
            );
        }
        for pose in &poses {
            let expected = rust.evaluate(pose).unwrap();
            let grasp = gmc_pose {
                position: pose.position_array(),
                orientation: pose.orientation_wxyz(),
            };
            // SAFETY: a zeroed plain-data struct, written by the call.
            let mut result: gmc_grasp_result = unsafe { std::mem::zeroed() };
            let mut contacts = vec![
                gmc_contact {
                    point: [0.0; 3],
                    normal: [0.0; 3],
                };
                64
            ];
            let mut joints = vec![0.0; 64];
            // SAFETY: a live handle, buffers of the capacities given.
            let status = unsafe {
                gmc_evaluator_evaluate(
                    evaluator,
                    &grasp,
                    &mut result,
                    contacts.as_mut_ptr(),
                    contacts.len(),
                    joints.as_mut_ptr(),
                    joints.len(),
                )
            };
            assert_eq!(status, gmc_status::Ok);
            assert_eq!(result.status, status_code(expected.status), "{pose:?}");
            assert_eq!(result.quality.to_bits(), expected.quality.to_bits(), "{pose:?}");
            assert_eq!(result.contact_count, expected.contacts.len());
            for (c, e) in contacts.iter().zip(&expected.contacts) {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&c.point), bits(e.point.as_slice()), "{pose:?}");
                assert_eq!(bits(&c.normal), bits(e.normal.as_slice()), "{pose:?}");
            }
            let joint_bits: Vec<u64> = joints[..result.joint_count].iter().map(|x| x.to_bits()).collect();
            let expected_bits: Vec<u64> = expected.joint_values.iter().map(|x| x.to_bits()).collect();
            assert_eq!(joint_bits, expected_bits, "{pose:?}");
            with_contacts += usize::from(!expected.contacts.is_empty());
        }
        // SAFETY: a live handle, freed once.
        unsafe { gmc_evaluator_free(evaluator) };
    }
    // SAFETY: live handles, freed once.
    unsafe {
        gmc_object_free(c_object);
        gmc_gripper_free(c_gripper);
    }
    assert!(with_contacts > 0, "no pose touched the pan");
}

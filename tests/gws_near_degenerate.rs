//! Nearly degenerate but legitimate contact sets, as contact evaluators report them: the
//! quality must be computed, by both methods, never fail.
// The contacts are written as the C++ program printed them (`%.17g`, which round-trips).
#![allow(clippy::excessive_precision)]

use graspmc::quality::{Contact, GwsMethod, GwsParams, GwsPath, evaluate, primitive_wrenches};
use nalgebra::Vector3;

fn contact(point: [f64; 3], normal: [f64; 3]) -> Contact {
    Contact::new(Vector3::from(point), Vector3::from(normal))
}

/// The contacts the Bullet example (examples-c/bullet_contacts.hpp) reported for pose 187 of
/// `bullet_agreement --seed 1`, box gripper on the bottle, printed with 17 digits: one finger's
/// pad flat on a facet (three points, one normal), the other finger on an edge, where Bullet's
/// closest point and a clipped triangle corner are 12 µm apart with the same normal. Qhull
/// stopped on it with "QH6347 … wide merge … (dupridge)".
fn bottle_pose_187() -> (Vec<Contact>, GwsParams) {
    let pad = [-0.052665931263253578, 0.99861218682938879, 2.4286128663655739e-12];
    let edge = [0.65934586171179865, -0.75183976660158502, -0.0];
    let contacts = vec![
        contact(
            [
                -0.0011536065382442701,
                -0.031924388750452878,
                0.047446272516933959,
            ],
            [-0.052665931261532788, 0.9986121868294795, -6.5919492087083014e-12],
        ),
        contact(
            [
                -3.4694469519536142e-18,
                -0.032000000000000001,
                0.067454858737777831,
            ],
            pad,
        ),
        contact(
            [0.0013131837928862349, -0.031913929520877821, 0.067293953921033101],
            pad,
        ),
        contact(
            [-0.019517474085415664, 0.025354764078433796, 0.069459427118663375],
            edge,
        ),
        contact(
            [-0.019511450685934694, 0.025360046458666449, 0.069467975378352351],
            edge,
        ),
    ];
    // graspmc's defaults (μ = 0.5, 8 cone edges) about the bottle's centre of mass and ρ.
    let params = GwsParams {
        torque_reference: Vector3::new(
            6.4250658412601175e-20,
            4.6121106820074926e-19,
            0.046779650787044366,
        ),
        torque_scale: 0.071277319802499225,
        ..GwsParams::default()
    };
    (contacts, params)
}

/// Both methods give one ε, and it lies where the near-duplicate allows: dropping either of
/// the two close contacts removes wrenches, so neither subset's ε exceeds the full set's
/// (hull inclusion), and each dropped wrench is within `d` of a kept one (the same cone edge
/// of the other contact), so the full set's ε exceeds neither subset's by more than `d`.
#[test]
fn near_duplicate_contacts_on_an_edge_have_a_quality() {
    let (contacts, params) = bottle_pose_187();
    let [fast, hull] = [GwsMethod::Fast, GwsMethod::Hull]
        .map(|method| evaluate(&contacts, &GwsParams { method, ..params }).unwrap());
    assert_eq!(fast, hull, "the fast path falls back to the same hull");
    assert_eq!(hull.path, GwsPath::Hull);
    assert!(hull.force_closure && hull.rank == 6, "{hull:?}");

    let wrenches = primitive_wrenches(&contacts, &params).unwrap();
    let per_contact = params.wrenches_per_contact();
    let d = (0..per_contact)
        .map(|k| (wrenches[3 * per_contact + k] - wrenches[4 * per_contact + k]).norm())
        .fold(0.0, f64::max);
    assert!(d > 1e-4, "the two contacts are not mere rounding apart: d = {d}");
    for dropped in [3, 4] {
        let mut subset = contacts.clone();
        subset.remove(dropped);
        let sub = evaluate(&subset, &params).unwrap();
        assert!(
            sub.epsilon <= hull.epsilon * (1.0 + 1e-9) && hull.epsilon <= sub.epsilon + d,
            "without contact {dropped}: ε = {} against {} (d = {d})",
            sub.epsilon,
            hull.epsilon
        );
    }
    // The volume grows with the extra contact too.
    let mut subset = contacts.clone();
    subset.remove(4);
    let sub = evaluate(
        &subset,
        &GwsParams {
            method: GwsMethod::Hull,
            ..params
        },
    )
    .unwrap();
    assert!(sub.hull.unwrap().volume < hull.hull.unwrap().volume);
}

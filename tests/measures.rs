//! The measures (docs/design.md, "The measures"): the gripper symmetries derived from the
//! fingers, coverage through the grid index against a brute-force count, reference sets
//! (reproducible, valid, stored and read back), and a small study on a closed-form quality
//! whose grasp set is known exactly.

mod common;

use std::ops::ControlFlow;
use std::sync::Arc;

use common::REAL_GRIPPERS;
use common::real_grippers::{real_gripper, ycb_pitcher};
use graspmc::assets::{parallel_jaw_gripper, pitcher};
use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, GraspEvaluator, GraspStatus, QualityCallbackEvaluator,
};
use graspmc::gripper::Gripper;
use graspmc::learner::{Learner, LearnerAlgorithm, LearnerOptions, SketchOptions};
use graspmc::measure::{
    CoverageIndex, CoverageTolerance, GraspSymmetry, MeasureError, ReferenceOptions, ReferenceSet,
};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A grasp and the grasp turned by each symmetry of the gripper evaluate alike: same verdict,
/// quality within 2 % (the meshes of mirrored fingers are not exact mirrors).
fn assert_symmetric_grasps_alike(gripper: Arc<Gripper>, object: Arc<GraspObject>, name: &str) {
    let symmetry = GraspSymmetry::of_gripper(&gripper);
    let evaluator = BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default()).unwrap();
    let options = ReferenceOptions {
        surface_points: 150,
        ..ReferenceOptions::default()
    };
    let reference =
        ReferenceSet::build(&evaluator, &object, &options, name, |_| ControlFlow::Continue(())).unwrap();
    assert!(
        !reference.grasps().is_empty(),
        "{name}: no valid grasp in the search"
    );
    let mut alike = 0;
    for grasp in reference.grasps() {
        for transform in &symmetry.transforms()[1..] {
            let turned = evaluator.evaluate(&grasp.pose.compose(transform)).unwrap();
            if turned.status == GraspStatus::Valid
                && (turned.quality - grasp.quality).abs() <= 0.02 * grasp.quality
            {
                alike += 1;
            }
        }
    }
    let turned = reference.grasps().len() * (symmetry.order() - 1);
    eprintln!("{name}: {alike} of {turned} turned grasps alike");
    assert!(
        alike as f64 >= 0.95 * turned as f64,
        "{name}: {alike} of {turned}"
    );
}

#[test]
fn the_symmetry_of_a_gripper_comes_from_its_fingers_and_turned_grasps_evaluate_alike() {
    let bundled = Arc::new(parallel_jaw_gripper().unwrap());
    assert_eq!(GraspSymmetry::of_gripper(&bundled).order(), 2);
    let pitcher = Arc::new(GraspObject::from_mesh(pitcher(), &ObjectOptions::default()).unwrap());
    assert_symmetric_grasps_alike(bundled, pitcher, "bundled gripper × pitcher");
    let (Some(franka), Some(ycb)) = (real_gripper("franka_hand"), ycb_pitcher()) else {
        return;
    };
    assert_eq!(GraspSymmetry::of_gripper(&franka).order(), 2);
    assert_symmetric_grasps_alike(franka, ycb, "franka_hand × YCB pitcher");
    for name in REAL_GRIPPERS {
        let gripper = real_gripper(name).unwrap();
        let order = GraspSymmetry::of_gripper(&gripper).order();
        eprintln!(
            "{name}: {} fingers, symmetry order {order}",
            gripper.fingers().len()
        );
        assert!(order <= gripper.fingers().len().max(1), "{name}: order {order}");
    }
}

/// Whether `found` covers `reference` by brute force.
fn covers(found: &Pose, reference: &Pose, symmetry: &GraspSymmetry, tolerance: CoverageTolerance) -> bool {
    symmetry.transforms().iter().any(|transform| {
        let seen = found.compose(transform);
        (seen.position() - reference.position()).norm() <= tolerance.position
            && seen.rotation_angle_to(reference) <= tolerance.angle
    })
}

fn pose_near(rng: &mut ChaCha8Rng, centre: &Pose, spread: f64, turn: f64) -> Pose {
    let offset = Vector3::from_fn(|_, _| spread * (2.0 * rng.random::<f64>() - 1.0));
    let axis = Vector3::from_fn(|_, _| turn * (2.0 * rng.random::<f64>() - 1.0));
    Pose::new(
        centre.position() + offset,
        centre.orientation() * UnitQuaternion::new(axis),
    )
}

#[test]
fn coverage_through_the_index_is_the_brute_force_count() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let centre = Pose::new(
        Vector3::new(0.1, -0.05, 0.2),
        UnitQuaternion::from_euler_angles(0.3, 0.2, 0.1),
    );
    // Spread so that about half are covered: positions within 3 cm, turns within 0.6 rad (and
    // a half turn about z for some).
    let half_turn = GraspSymmetry::about_axis(&Vector3::z_axis(), &Vector3::new(0.0, 0.004, 0.0), 2);
    let reference: Vec<Pose> = (0..600)
        .map(|k| {
            let pose = pose_near(&mut rng, &centre, 0.03, 0.6);
            if k % 3 == 0 {
                pose.compose(&half_turn.transforms()[1])
            } else {
                pose
            }
        })
        .collect();
    let found: Vec<(Pose, u64)> = (0..300)
        .map(|k| (pose_near(&mut rng, &centre, 0.03, 0.6), 1 + k as u64))
        .collect();
    for symmetry in [GraspSymmetry::none(), half_turn] {
        let tolerance = CoverageTolerance::default();
        let index = CoverageIndex::new(&reference, symmetry.clone(), tolerance).unwrap();
        let coverage = index.coverage(found.iter().copied());
        for (slot, reference) in reference.iter().enumerate() {
            let first = found
                .iter()
                .filter(|(pose, _)| covers(pose, reference, &symmetry, tolerance))
                .map(|(_, at)| *at)
                .min();
            assert_eq!(coverage.covered_at[slot], first, "reference grasp {slot}");
        }
        let fraction = coverage.fraction();
        eprintln!("order {}: coverage {fraction}", symmetry.order());
        assert!(fraction > 0.05 && fraction < 0.95, "{fraction}");
        let curve: Vec<f64> = (0..=300).step_by(30).map(|k| coverage.fraction_at(k)).collect();
        assert!(
            curve.is_sorted() && curve[0] == 0.0 && curve[10] == fraction,
            "{curve:?}"
        );
    }
}

fn bundled_pitcher_evaluator() -> (BuiltinEvaluator, Arc<GraspObject>) {
    let gripper = Arc::new(parallel_jaw_gripper().unwrap());
    let object = Arc::new(GraspObject::from_mesh(pitcher(), &ObjectOptions::default()).unwrap());
    let evaluator = BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default()).unwrap();
    (evaluator, object)
}

#[test]
fn a_reference_set_is_reproducible_valid_and_read_back_while_its_settings_hold() {
    let (evaluator, object) = bundled_pitcher_evaluator();
    let options = ReferenceOptions {
        surface_points: 150,
        seed: 4,
        ..ReferenceOptions::default()
    };
    let mut reports = 0;
    let set = ReferenceSet::build(&evaluator, &object, &options, "bundled × pitcher", |progress| {
        reports += 1;
        assert_eq!(progress.surface_points_done, reports);
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(reports, 150);
    assert_eq!(set.evaluations(), 150 * 13 * 8 * 5);
    // The bundled pitcher is grasped at its handle and rim only: few of the surface's points.
    assert!(!set.grasps().is_empty());
    for grasp in set.grasps() {
        let evaluation = evaluator.evaluate(&grasp.pose).unwrap();
        assert_eq!(
            (evaluation.status, evaluation.quality),
            (GraspStatus::Valid, grasp.quality)
        );
    }
    // The same on three threads.
    let threaded = ReferenceOptions {
        threads: 3,
        ..options.clone()
    };
    let again = ReferenceSet::build(&evaluator, &object, &threaded, "bundled × pitcher", |_| {
        ControlFlow::Continue(())
    })
    .unwrap();
    assert_eq!(
        (set.grasps(), set.evaluations()),
        (again.grasps(), again.evaluations())
    );
    assert_eq!(set.settings(), again.settings());

    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("reference.csv");
    assert!(
        ReferenceSet::read_if_current(&path, &options, "bundled × pitcher", &evaluator)
            .unwrap()
            .is_none()
    );
    set.write(&path).unwrap();
    let read = ReferenceSet::read_if_current(&path, &options, "bundled × pitcher", &evaluator)
        .unwrap()
        .expect("the settings hold");
    // Read back as written, but for the renormalisation of each quaternion.
    assert_eq!(read.grasps().len(), set.grasps().len());
    for (read, written) in read.grasps().iter().zip(set.grasps()) {
        assert_eq!(
            (read.pose.position(), read.quality),
            (written.pose.position(), written.quality)
        );
        assert!(read.pose.rotation_angle_to(&written.pose) < 1e-7);
    }
    assert_eq!(
        (read.evaluations(), read.settings()),
        (set.evaluations(), set.settings())
    );
    let other_seed = ReferenceOptions {
        seed: 5,
        ..options.clone()
    };
    for (options, scene) in [(&other_seed, "bundled × pitcher"), (&options, "bundled × plate")] {
        assert!(
            ReferenceSet::read_if_current(&path, options, scene, &evaluator)
                .unwrap()
                .is_none()
        );
    }

    // Bad files and options are refused by name.
    let text = set.to_text();
    let broken = text.replacen(",", ";", 40);
    std::fs::write(&path, &broken).unwrap();
    let error = ReferenceSet::read(&path).unwrap_err();
    assert!(
        matches!(error, MeasureError::Malformed { .. }) && error.to_string().contains("line"),
        "{error}"
    );
    std::fs::write(&path, "x,y\n").unwrap();
    assert!(
        ReferenceSet::read(&path)
            .unwrap_err()
            .to_string()
            .contains("line 1")
    );
    let missing = dir.path().join("missing").join("reference.csv");
    assert!(matches!(set.write(&missing), Err(MeasureError::Io { .. })));
    let none = ReferenceOptions {
        surface_points: 0,
        ..ReferenceOptions::default()
    };
    let error =
        ReferenceSet::build(&evaluator, &object, &none, "", |_| ControlFlow::Continue(())).unwrap_err();
    assert!(error.to_string().contains("surface_points"), "{error}");
    let stopped = ReferenceSet::build(&evaluator, &object, &options, "", |_| ControlFlow::Break(()));
    assert!(matches!(stopped, Err(MeasureError::Cancelled)));
}

/// Two regions of valid grasps, known exactly: within `RADIUS` and `TURN` of two handle poses.
const RADIUS: f64 = 0.02;
const TURN: f64 = 0.3;

fn handles() -> [Pose; 2] {
    [
        Pose::from_translation(Vector3::new(0.05, 0.0, 0.1)),
        Pose::new(
            Vector3::new(-0.05, 0.02, 0.08),
            UnitQuaternion::from_euler_angles(0.0, 0.4, 1.0),
        ),
    ]
}

fn handle_quality(grasp: &Pose) -> f64 {
    handles()
        .iter()
        .map(|handle| {
            let offset = (grasp.position() - handle.position()).norm() / RADIUS;
            let turn = grasp.rotation_angle_to(handle) / TURN;
            (1.0 - offset * offset - turn * turn).max(0.0)
        })
        .fold(0.0, f64::max)
}

/// The reference of the closed-form quality: poses drawn uniformly in the known set, by
/// rejection, alternately at the two handles.
fn handle_reference() -> Vec<Pose> {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut reference = Vec::new();
    while reference.len() < 2000 {
        let handle = handles()[reference.len() % 2];
        let pose = pose_near(&mut rng, &handle, RADIUS, TURN);
        if handle_quality(&pose) > 0.0 {
            reference.push(pose);
        }
    }
    reference
}

fn handle_evaluator() -> Arc<dyn GraspEvaluator> {
    Arc::new(QualityCallbackEvaluator::new(|grasp: &Pose| {
        Ok(handle_quality(grasp))
    }))
}

/// `options` run on the closed-form quality from the handles until `budget` evaluations.
fn run_to_budget(options: &LearnerOptions, budget: u64) -> Learner {
    let mut learner = Learner::new(handle_evaluator(), &handles(), options, None).unwrap();
    learner.run_until_spent(budget).unwrap();
    assert!(learner.evaluations_spent() >= budget);
    learner
}

/// The budget study of CI on the closed-form quality: graspmc's default learner covers more
/// of the known set and finds more grasps than the random walk, on average over 6 seeds.
#[test]
fn on_a_grasp_set_known_exactly_the_default_learner_beats_the_random_walk() {
    let index = CoverageIndex::new(
        &handle_reference(),
        GraspSymmetry::none(),
        CoverageTolerance::default(),
    )
    .unwrap();
    let budget = 1000;
    let mut totals = [(0.0, 0.0); 2];
    for seed in 0..6 {
        for (slot, options) in [LearnerOptions::random_walk(), LearnerOptions::default()]
            .into_iter()
            .enumerate()
        {
            let learner = run_to_budget(&LearnerOptions { seed, ..options }, budget);
            let found: Vec<_> = learner
                .found()
                .iter()
                .filter(|g| g.evaluation <= budget)
                .collect();
            let coverage = index
                .coverage(found.iter().map(|g| (g.pose, g.evaluation)))
                .fraction();
            totals[slot].0 += coverage / 6.0;
            totals[slot].1 += found.len() as f64 / 6.0;
        }
    }
    let [(walk_coverage, walk_found), (default_coverage, default_found)] = totals;
    eprintln!(
        "random walk: coverage {walk_coverage:.3}, {walk_found:.0} found; default: coverage \
         {default_coverage:.3}, {default_found:.0} found"
    );
    // The random walk starts at one handle and stays there (the handles are 10 cm apart): at
    // most half the set. The default learner has a chain and the exploration at both.
    assert!(walk_coverage <= 0.5 + 1e-9, "{walk_coverage}");
    assert!(
        default_coverage > 1.5 * walk_coverage,
        "{default_coverage} against {walk_coverage}"
    );
    assert!(
        default_found > 1.5 * walk_found,
        "{default_found} against {walk_found}"
    );
}

/// The small study of CI: learners on the closed-form quality, measured against a reference
/// drawn from the known grasp set itself.
#[test]
fn a_study_on_a_grasp_set_known_exactly_measures_what_it_should() {
    let reference = handle_reference();
    let index = CoverageIndex::new(&reference, GraspSymmetry::none(), CoverageTolerance::default()).unwrap();
    // Known answers: the set covers itself; one handle's half covers that half (the handles
    // are 10 cm apart); grasps 5 cm off cover nothing.
    let all: Vec<(Pose, u64)> = reference.iter().map(|pose| (*pose, 1)).collect();
    assert_eq!(index.coverage(all.iter().copied()).fraction(), 1.0);
    let first_handle = all.iter().step_by(2).copied();
    assert_eq!(index.coverage(first_handle).fraction(), 0.5);
    let away = all.iter().map(|(pose, at)| {
        (
            Pose::from_translation(Vector3::new(0.0, 0.05, 0.0)).compose(pose),
            *at,
        )
    });
    assert_eq!(index.coverage(away).fraction(), 0.0);

    for algorithm in [LearnerAlgorithm::RandomWalk, LearnerAlgorithm::Kameleon] {
        let options = LearnerOptions {
            algorithm,
            sketch: SketchOptions {
                size: 200,
                ..SketchOptions::default()
            },
            dart_radius: 2.5,
            ..LearnerOptions::paper()
        };
        let learner = run_to_budget(&options, 1500);
        assert_eq!(
            learner.evaluations_spent(),
            1500,
            "{algorithm:?}: held to the budget"
        );
        for grasp in learner.found() {
            assert!(
                handle_quality(&grasp.pose) > 0.0,
                "{algorithm:?}: a found grasp outside the set"
            );
        }
        let coverage = index.coverage(learner.found().iter().map(|g| (g.pose, g.evaluation)));
        let (half, whole) = (coverage.fraction_at(750), coverage.fraction());
        eprintln!(
            "{algorithm:?}: {} found grasps, coverage {half:.3} at 750 evaluations, {whole:.3} at 1500",
            learner.found().len()
        );
        // Every found grasp lies in the set, which is 4 cm across: a run that found hundreds
        // covers much of it, more with more evaluations.
        assert!(learner.found().len() > 100, "{algorithm:?}");
        assert!(whole > 0.2 && half <= whole, "{algorithm:?}: {half} then {whole}");
    }
}

//! Demonstrations made as the paper makes them in simulation: five valid ones for each bundled
//! object with the bundled gripper at every seed 0–19, and for the objects of the shared data
//! with the Franka hand (long in a debug build: run in release by scripts/test-all.sh); and,
//! with quality callbacks, how the search covers the surface, when it is exhausted, what it
//! counts, and how it is cancelled.

mod common;
mod contact_support;

use std::ops::ControlFlow;
use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationError, DemonstrationOptions, DemonstrationStats,
    GraspEvaluator, GraspStatus, QualityCallbackEvaluator, demonstrate, demonstrate_with_progress,
    gripper_depth_range,
};
use graspmc::geometry::TriangleMesh;
use graspmc::gripper::{ApproachReach, Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::shared_data;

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
fn bundled_objects_with_the_bundled_gripper_at_every_seed() {
    // 60 searches of ~10,000–80,000 evaluations: spread over the cores, each search on its own.
    let jobs: Vec<(&str, u64)> = graspmc::assets::OBJECT_NAMES
        .iter()
        .flat_map(|&name| (0..20).map(move |seed| (name, seed)))
        .collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                while let Some(&(name, seed)) =
                    jobs.get(next.fetch_add(1, std::sync::atomic::Ordering::Relaxed))
                {
                    let object = bundled(graspmc::assets::object_mesh(name).unwrap());
                    five_demonstrations(&format!("{name}, seed {seed}"), bundled_gripper(), object, seed);
                }
            });
        }
    });
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn ycb_pitcher_and_bowl_and_drake_plate_with_the_franka_hand() {
    let Some(data) = shared_data() else { return };
    let franka = || {
        Gripper::from_urdf_file(
            &data.join("grippers/franka_hand/franka_hand.urdf"),
            None,
            &UrdfOptions::default(),
        )
        .unwrap()
    };
    for (file, seed) in [
        ("019_pitcher_base.obj", 4),
        ("024_bowl.obj", 6),
        ("drake_plate_8in.obj", 5),
    ] {
        let object = GraspObject::load(&data.join("objects").join(file), &ObjectOptions::default()).unwrap();
        five_demonstrations(file, franka(), object, seed);
    }
}

/// The bundled plate, and an evaluator of it whose grasps are valid where `valid` says.
fn plate_judged_by(
    valid: impl Fn(&Pose) -> bool + Send + 'static,
) -> (
    GraspObject,
    QualityCallbackEvaluator<impl FnMut(&Pose) -> Result<f64, graspmc::evaluate::EvaluateError> + Send>,
) {
    let evaluator =
        QualityCallbackEvaluator::new(move |grasp: &Pose| Ok(if valid(grasp) { 1.0 } else { 0.0 }));
    (bundled(graspmc::assets::plate()), evaluator)
}

/// One grasp per surface point: the gripper frame on the point, along the normal.
fn one_pose_per_point(count: usize) -> DemonstrationOptions {
    DemonstrationOptions {
        count,
        tilt_rings: 0,
        rolls: 1,
        depth_range: Some((0.0, 0.0)),
        depth_steps: 1,
        ..DemonstrationOptions::default()
    }
}

/// The bookkeeping every finished search keeps: each surface point searched or passed over,
/// each searched point without a valid grasp, too close, or a demonstration; one evaluation
/// per searched point here.
fn assert_accounted(stats: &DemonstrationStats, found: usize) {
    assert_eq!(
        stats.without_valid_grasp + stats.too_close + found,
        stats.searched,
        "{stats:?}"
    );
    assert_eq!(stats.evaluations.total(), stats.searched as u64, "{stats:?}");
    assert_eq!(
        stats.evaluations.valid + stats.evaluations.no_force_closure,
        stats.evaluations.total()
    );
    assert!(stats.evaluating_time <= stats.elapsed);
}

#[test]
fn a_small_patch_under_the_thin_plate_is_found_at_every_seed() {
    // The valid grasps: within 7.5 mm of a point of the plate's underside, 4 mm below its top.
    let centre = Vector3::new(0.03, 0.02, 0.0);
    for seed in 0..6 {
        let (plate, evaluator) = plate_judged_by(move |grasp| {
            (grasp.position() - centre).norm() < 0.0075 && grasp.position().z < 0.002
        });
        let outcome = demonstrate_with_progress(
            &evaluator,
            &plate,
            &one_pose_per_point(1),
            &mut ChaCha8Rng::seed_from_u64(seed),
            |_| ControlFlow::Continue(()),
        )
        .unwrap_or_else(|error| panic!("seed {seed}: {error}"));
        assert_eq!(outcome.demonstrations.len(), 1);
        assert_accounted(&outcome.stats, 1);
        assert!(!outcome.stats.exhausted);
    }
}

#[test]
fn a_search_that_cannot_find_the_count_exhausts_the_surface_and_says_why() {
    // Valid only on the plate's outer rim (beyond 12 cm of the axis): room for a few dozen
    // demonstrations 2 cm apart, not a thousand.
    let (plate, evaluator) = plate_judged_by(|grasp| grasp.position().xy().norm() > 0.12);
    let options = one_pose_per_point(1000);
    let error = demonstrate(&evaluator, &plate, &options, &mut ChaCha8Rng::seed_from_u64(3)).unwrap_err();
    let message = error.to_string();
    let DemonstrationError::TooFew { found, wanted, stats } = error else {
        panic!("not TooFew: {message}")
    };
    assert_eq!(wanted, 1000);
    assert!(stats.exhausted, "{stats:?}");
    assert_eq!(stats.searched + stats.skipped, stats.surface_points);
    assert_eq!(stats.spacing, options.surface_spacing);
    assert_accounted(&stats, found.len());
    assert!(found.len() >= 10, "{} found, {stats:?}", found.len());
    for (i, demo) in found.iter().enumerate() {
        assert!(demo.pose.position().xy().norm() > 0.12);
        for other in &found[..i] {
            assert!((other.pose.position() - demo.pose.position()).norm() >= options.min_separation);
        }
    }
    for part in [
        format!("found {} of 1000", found.len()),
        "the surface is exhausted".to_owned(),
        format!("{} no force closure", stats.evaluations.no_force_closure),
        format!("{} whose best valid grasp was too close", stats.too_close),
    ] {
        assert!(message.contains(&part), "{part:?} not in {message}");
    }
    // The same seed searches the same points.
    let again = demonstrate(&evaluator, &plate, &options, &mut ChaCha8Rng::seed_from_u64(3)).unwrap_err();
    let DemonstrationError::TooFew {
        found: found_again, ..
    } = again
    else {
        panic!("{again}")
    };
    assert_eq!(found_again, found);
}

#[test]
fn max_surface_points_stops_the_search_before_the_surface_is_exhausted() {
    let (plate, evaluator) = plate_judged_by(|_| false);
    let options = DemonstrationOptions {
        max_surface_points: Some(25),
        ..one_pose_per_point(1)
    };
    let error = demonstrate(&evaluator, &plate, &options, &mut ChaCha8Rng::seed_from_u64(0)).unwrap_err();
    assert!(
        error.to_string().contains("max_surface_points reached (25 of"),
        "{error}"
    );
    let DemonstrationError::TooFew { found, stats, .. } = error else {
        panic!("{error}")
    };
    assert!(found.is_empty() && !stats.exhausted && stats.searched == 25);
    assert_eq!(stats.evaluations.no_force_closure, 25);
    assert_accounted(&stats, 0);
}

#[test]
fn progress_follows_every_evaluation_and_a_break_cancels_the_search() {
    let (plate, evaluator) = plate_judged_by(|grasp| grasp.position().xy().norm() > 0.12);
    let mut reports = Vec::new();
    let error = demonstrate_with_progress(
        &evaluator,
        &plate,
        &DemonstrationOptions::default(),
        &mut ChaCha8Rng::seed_from_u64(1),
        |progress| {
            reports.push(*progress);
            if progress.evaluations == 1000 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )
    .unwrap_err();
    let DemonstrationError::Cancelled { found, stats } = &error else {
        panic!("{error}")
    };
    assert_eq!(stats.evaluations.total(), 1000);
    let last = reports.last().unwrap();
    assert_eq!((last.found, last.count), (found.len(), 5));
    assert_eq!(last.surface_points, stats.surface_points);
    // 520 poses a point (13 directions × 8 rolls × 5 depths): the second point was being
    // searched.
    assert_eq!(stats.searched + stats.skipped, 2);
    assert!(
        reports
            .windows(2)
            .all(|pair| pair[1].evaluations >= pair[0].evaluations
                && pair[1].surface_points_done >= pair[0].surface_points_done)
    );
    assert!(error.to_string().starts_with("cancelled after"), "{error}");
}

#[test]
fn bad_search_options_are_refused_by_name() {
    let (plate, evaluator) = plate_judged_by(|_| true);
    let cases = [
        (
            DemonstrationOptions {
                surface_spacing: 0.0,
                ..DemonstrationOptions::default()
            },
            "surface_spacing",
        ),
        (
            DemonstrationOptions {
                surface_spacing: f64::NAN,
                ..DemonstrationOptions::default()
            },
            "surface_spacing",
        ),
        (
            DemonstrationOptions {
                max_surface_points: Some(0),
                ..DemonstrationOptions::default()
            },
            "max_surface_points",
        ),
    ];
    for (options, field) in cases {
        let error = demonstrate(&evaluator, &plate, &options, &mut ChaCha8Rng::seed_from_u64(0)).unwrap_err();
        assert!(
            matches!(error, DemonstrationError::InvalidOptions(ref reason) if reason.contains(field)),
            "{error}"
        );
    }
}

#[test]
fn both_faces_of_the_thin_plate_are_covered_as_densely() {
    // Exhausted searches of the plate, 4 mm thick: their points on the underside of the well
    // (z = 0) and on its top (z = 4 mm) are each about as dense as points 5 mm apart pack on
    // one face (≈ 0.58 per spacing²; were the faces to crowd each other, ≈ 0.5).
    let evaluated = Arc::new(std::sync::Mutex::new(Vec::new()));
    let record = Arc::clone(&evaluated);
    let evaluator = QualityCallbackEvaluator::new(move |grasp: &Pose| {
        record.lock().unwrap().push(*grasp.position());
        Ok(0.0)
    });
    let plate = bundled(graspmc::assets::plate());
    let options = one_pose_per_point(1);
    for seed in 0..3 {
        evaluated.lock().unwrap().clear();
        demonstrate(&evaluator, &plate, &options, &mut ChaCha8Rng::seed_from_u64(seed)).unwrap_err();
        let points = evaluated.lock().unwrap().clone();
        let radius: f64 = 0.065;
        let face = |low: f64, high: f64| {
            points
                .iter()
                .filter(|p| p.xy().norm() < radius && p.z > low && p.z < high)
                .count()
        };
        let (under, top) = (face(-0.001, 0.001), face(0.003, 0.005));
        let packed = 0.55 * std::f64::consts::PI * radius * radius / options.surface_spacing.powi(2);
        assert!(
            under as f64 > packed && top as f64 > packed,
            "{under} points under the well, {top} on it; at least {packed:.0} each"
        );
        eprintln!("{under} points under the well, {top} on it (at least {packed:.0} each)");
    }
}

/// The built-in evaluator, keeping every pose it was asked about.
struct Recording {
    evaluator: BuiltinEvaluator,
    poses: std::sync::Mutex<Vec<Pose>>,
}

impl GraspEvaluator for Recording {
    fn evaluate(
        &self,
        grasp: &Pose,
    ) -> Result<graspmc::evaluate::GraspEvaluation, graspmc::evaluate::EvaluateError> {
        self.poses.lock().unwrap().push(*grasp);
        self.evaluator.evaluate(grasp)
    }

    fn approach_axis(&self) -> Option<nalgebra::Unit<Vector3<f64>>> {
        self.evaluator.approach_axis()
    }

    fn approach_reach(&self) -> Option<ApproachReach> {
        self.evaluator.approach_reach()
    }
}

#[test]
fn the_default_depths_run_from_the_fingertips_short_of_the_point_to_the_palm_at_it() {
    // The box gripper of the C tests: palm top 3.5 cm below the TCP (the gripper frame),
    // fingertips 2.5 cm above it; and the same with fingers that are triangle meshes.
    let scratch = tempfile::tempdir().unwrap();
    let boxes = Gripper::from_urdf_file(
        &std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("ffi-tests/data/box_gripper.urdf"),
        None,
        &UrdfOptions::default(),
    )
    .unwrap();
    let meshes = contact_support::mesh_finger_gripper(&scratch);
    for gripper in [&boxes, meshes.as_ref()] {
        let reach = gripper.approach_reach();
        assert!((reach.fingertips - 0.025).abs() < 1e-9, "{reach:?}");
        assert!((reach.palm + 0.035).abs() < 1e-9, "{reach:?}");
        // Fingers 6 cm long: tips 1.5 cm short of the point, to the palm at it.
        let (near, far) = gripper_depth_range(&reach);
        assert!(
            (near + 0.04).abs() < 1e-9 && (far - 0.035).abs() < 1e-9,
            "{near} {far}"
        );
    }
    // A palm that reaches as far as the fingertips still leaves 1 cm of depths.
    let flush = ApproachReach {
        fingertips: 0.01,
        palm: 0.02,
    };
    assert_eq!(gripper_depth_range(&flush), (-0.0125, 0.0));

    // The search places the frame at those depths: 5 along the normal of one surface point.
    let cube = common::cube(0.04, &Pose::identity());
    let recording = Recording {
        evaluator: BuiltinEvaluator::new(Arc::new(boxes), cube.clone(), BuiltinOptions::default()).unwrap(),
        poses: std::sync::Mutex::new(Vec::new()),
    };
    let options = DemonstrationOptions {
        tilt_rings: 0,
        rolls: 1,
        max_surface_points: Some(1),
        ..DemonstrationOptions::default()
    };
    let error = demonstrate(&recording, &cube, &options, &mut ChaCha8Rng::seed_from_u64(3)).unwrap_err();
    let DemonstrationError::TooFew { stats, .. } = error else {
        panic!("{error}")
    };
    let poses = recording.poses.lock().unwrap();
    assert_eq!((stats.searched, poses.len()), (1, 5));
    // Along the approach direction, inwards by 7.5 cm / 4 a step from 4 cm outside a point
    // of the cube's surface.
    let inward = poses[0].orientation() * recording.approach_axis().unwrap().into_inner();
    let point = poses[0].position() + inward * 0.04;
    assert!((point.abs().max() - 0.02).abs() < 1e-9, "{point}");
    for (k, pose) in poses.iter().enumerate() {
        let offset = pose.position() - point;
        let expected = -0.04 + 0.075 * k as f64 / 4.0;
        assert!((offset.dot(&inward) - expected).abs() < 1e-9, "{k}: {offset}");
        assert!(offset.cross(&inward).norm() < 1e-9, "{k}: {offset}");
    }
}

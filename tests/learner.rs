//! The grasp learner: reproducibility, continuation, cancellation, failing evaluators, the
//! three sketch biases and the statistics, on a closed-form quality (fast), and on the bundled
//! gripper and pitcher with the built-in evaluator (long: release only).

use std::ops::ControlFlow;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, EvaluateError, GraspEvaluator, GraspStatus,
    QualityCallbackEvaluator, demonstrate,
};
use graspmc::learner::{
    Bias, Learner, LearnerAlgorithm, LearnerError, LearnerOptions, RegionCovariances, RoughSketch, RunEnd,
    SearchPhase, SketchOptions, SketchProgress,
};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use graspmc::sampler::Phase;
use nalgebra::{DMatrix, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Valid grasps lie within 2 cm and 0.3 rad of two poses ("handles"), with a quality falling
/// off towards the edge: a closed-form stand-in for an evaluator with two grasp regions.
fn handle_quality(grasp: &Pose) -> f64 {
    handles()
        .iter()
        .map(|handle| {
            let offset = (grasp.position() - handle.position()).norm() / 0.02;
            let turn = grasp.rotation_angle_to(handle) / 0.3;
            (1.0 - offset * offset - turn * turn).max(0.0)
        })
        .fold(0.0, f64::max)
}

fn handles() -> [Pose; 2] {
    [
        Pose::from_translation(Vector3::new(0.05, 0.0, 0.1)),
        Pose::new(
            Vector3::new(-0.05, 0.02, 0.08),
            UnitQuaternion::from_euler_angles(0.0, 0.4, 1.0),
        ),
    ]
}

fn handle_evaluator() -> Arc<dyn GraspEvaluator> {
    Arc::new(QualityCallbackEvaluator::new(|grasp: &Pose| {
        Ok(handle_quality(grasp))
    }))
}

/// Two demonstrations near each handle.
fn demonstrations() -> Vec<Pose> {
    let [a, b] = handles();
    let nudge = |pose: &Pose, dx: f64| pose.compose(&Pose::from_translation(Vector3::new(dx, 0.0, 0.0)));
    vec![
        nudge(&a, 0.003),
        nudge(&b, -0.004),
        nudge(&a, -0.005),
        nudge(&b, 0.002),
    ]
}

fn options(seed: u64) -> LearnerOptions {
    LearnerOptions {
        seed,
        sketch: SketchOptions {
            seed,
            size: 300,
            strong_valid: 100,
            ..SketchOptions::default()
        },
        ..LearnerOptions::paper()
    }
}

fn learned(options: &LearnerOptions, iterations: usize) -> Learner {
    let mut learner = Learner::new(handle_evaluator(), &demonstrations(), options, None).unwrap();
    let end = learner.run(iterations, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(end, RunEnd::Completed);
    learner
}

#[test]
fn the_same_seed_gives_the_same_chain_and_continuing_equals_one_run() {
    let whole = learned(&options(7), 400);
    let again = learned(&options(7), 400);
    assert_eq!(whole.chain(), again.chain());
    let mut parts = Learner::new(handle_evaluator(), &demonstrations(), &options(7), None).unwrap();
    for part in [1, 150, 249] {
        parts.run(part, |_| ControlFlow::Continue(())).unwrap();
    }
    assert_eq!(whole.chain(), parts.chain());
    assert_eq!(whole.grasps(), parts.grasps());
    let other = learned(&options(8), 400);
    assert_ne!(whole.chain(), other.chain());
}

#[test]
fn the_chain_finds_many_valid_grasps_and_the_statistics_add_up() {
    // Regions of 2.5 standard deviations: the paper's ω = 0.7 holds 0.3 % of a 6-D Gaussian's
    // mass, so a chain of 1000 iterations is hardly ever inside one.
    let wide = LearnerOptions {
        dart_radius: 2.5,
        ..options(3)
    };
    let learner = learned(&wide, 1000);
    let stats = learner.stats();
    eprintln!("{stats:#?}");
    let chain = learner.chain();
    assert_eq!(chain.len(), 1000);
    assert_eq!(stats.sampler.sampling.iterations, 1000);
    assert_eq!(stats.sampler.burn_in.iterations, 100);
    // Every state of the chain is valid (it starts at a valid demonstration and never accepts
    // an invalid proposal), with the quality the evaluator gives.
    for sample in chain {
        assert!(sample.quality > 0.0);
        assert_eq!(sample.quality, handle_quality(&sample.pose));
    }
    let grasps = learner.grasps();
    assert_eq!(stats.distinct_grasps, grasps.len() as u64);
    assert_eq!(grasps.iter().map(|g| g.visits).sum::<u64>(), 1000);
    assert!(grasps.len() > 150, "{} distinct grasps", grasps.len());
    // Both handles are visited: the darts jump between them.
    let near = |k: usize| {
        grasps
            .iter()
            .filter(|g| handle_quality_of(k, &g.pose) > 0.0)
            .count()
    };
    assert!(near(0) > 20 && near(1) > 20, "{} and {} grasps", near(0), near(1));
    assert!(stats.sampler.sampling.darts_accepted > 0);
    // Evaluations: the demonstrations', then the chain's, whose start (a demonstration) is
    // not evaluated again.
    assert_eq!(
        stats.evaluations.total(),
        demonstrations().len() as u64 + stats.sampler.target_evaluations
    );
    assert_eq!(stats.evaluations.failed, 0);
    assert_eq!(stats.valid_demonstrations, 4);
    assert!(stats.evaluating_time <= stats.elapsed);
    assert!(stats.sketch_evaluating_time <= stats.sketch_elapsed);
    assert!(stats.grasp_spread > 0.0 && stats.kernel_width > 0.0 && stats.scale > 0.0);
    assert_eq!(stats.sketch_points, 300);
}

fn handle_quality_of(k: usize, grasp: &Pose) -> f64 {
    let handle = handles()[k];
    let offset = (grasp.position() - handle.position()).norm() / 0.02;
    let turn = grasp.rotation_angle_to(&handle) / 0.3;
    (1.0 - offset * offset - turn * turn).max(0.0)
}

#[test]
fn a_cancelled_run_keeps_its_iterations_and_continues() {
    let whole = learned(&options(11), 300);
    let mut learner = Learner::new(handle_evaluator(), &demonstrations(), &options(11), None).unwrap();
    let mut reports = Vec::new();
    let end = learner
        .run(300, |progress| {
            reports.push(*progress);
            if progress.samples_done == 120 {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
        .unwrap();
    assert_eq!(end, RunEnd::Cancelled);
    assert_eq!(learner.chain().len(), 120);
    // One report per iteration: 100 of burn-in, then 120 samples.
    assert_eq!(reports.len(), 220);
    assert_eq!((reports[99].burn_in_done, reports[99].samples_done), (100, 0));
    assert_eq!(reports[219].samples_planned, 300);
    learner.run(180, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(learner.chain(), whole.chain());
}

#[test]
fn a_failing_evaluator_stops_the_run_keeps_the_chain_and_the_run_continues() {
    let calls = Arc::new(AtomicU64::new(0));
    let fail_at = Arc::new(AtomicU64::new(u64::MAX));
    let evaluator: Arc<dyn GraspEvaluator> = {
        let (calls, fail_at) = (calls.clone(), fail_at.clone());
        Arc::new(QualityCallbackEvaluator::new(move |grasp: &Pose| {
            let call = calls.fetch_add(1, Ordering::SeqCst);
            if call == fail_at.load(Ordering::SeqCst) {
                Err(EvaluateError::CallbackFailed(42))
            } else {
                Ok(handle_quality(grasp))
            }
        }))
    };
    let mut learner = Learner::new(evaluator, &demonstrations(), &options(5), None).unwrap();
    learner.run(50, |_| ControlFlow::Continue(())).unwrap();
    fail_at.store(calls.load(Ordering::SeqCst) + 3, Ordering::SeqCst);
    let error = learner.run(500, |_| ControlFlow::Continue(())).unwrap_err();
    let LearnerError::Evaluate {
        phase: Some(Phase::Sampling),
        iteration,
        error: EvaluateError::CallbackFailed(42),
    } = &error
    else {
        panic!("unexpected error {error:?}");
    };
    let kept = learner.chain().len();
    assert!(
        kept >= 50 && *iteration == kept as u64 + 1,
        "{kept} kept, failed in {iteration}"
    );
    assert!(error.to_string().contains("42"), "{error}");
    assert_eq!(learner.stats().evaluations.failed, 1);
    learner.run(100, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(learner.chain().len(), kept + 100);
}

#[test]
fn the_three_biases_make_their_sketches() {
    let sketch = |bias| {
        let options = SketchOptions {
            bias,
            size: 300,
            strong_valid: 100,
            seed: 2,
            ..SketchOptions::default()
        };
        RoughSketch::build(handle_evaluator(), &demonstrations(), &options).unwrap()
    };
    let impartial = sketch(Bias::Impartial);
    assert_eq!((impartial.points().len(), impartial.valid_count()), (300, 0));
    assert!(impartial.points().iter().all(|p| handle_quality(p) == 0.0));
    assert!(!impartial.found().is_empty());
    let weak = sketch(Bias::Weak);
    assert_eq!((weak.points().len(), weak.valid_count()), (304, 4));
    assert_eq!(weak.valid(), &demonstrations()[..]);
    assert_eq!(&weak.points()[4..], impartial.points());
    let strong = sketch(Bias::Strong);
    assert_eq!((strong.points().len(), strong.valid_count()), (300, 100));
    assert!(strong.valid().iter().all(|p| handle_quality(p) > 0.0));
    assert!(strong.points()[100..].iter().all(|p| handle_quality(p) == 0.0));
    let evaluations = strong.evaluations();
    assert_eq!(
        evaluations.total(),
        evaluations.valid + evaluations.no_force_closure
    );
}

#[test]
fn a_strong_sketch_stops_at_its_evaluation_budget() {
    let options = SketchOptions {
        bias: Bias::Strong,
        size: 300,
        strong_valid: 300,
        max_evaluations: 200,
        ..SketchOptions::default()
    };
    let sketch = RoughSketch::build(handle_evaluator(), &demonstrations(), &options).unwrap();
    assert_eq!(sketch.evaluations().total(), 200);
    assert!(sketch.valid_count() < 200 && sketch.valid_count() == sketch.points().len());
}

#[test]
fn the_random_walk_baseline_uses_no_sketch() {
    let options = LearnerOptions {
        seed: 4,
        ..LearnerOptions::random_walk()
    };
    let learner = learned(&options, 300);
    let stats = learner.stats();
    assert!(learner.sketch().is_none());
    assert_eq!(
        (stats.sketch_points, stats.sampler.sampling.darts_attempted),
        (0, 0)
    );
    assert_eq!(stats.sampler.sampling.local_proposals, 300);
    assert!(stats.kernel_width.is_nan());
}

#[test]
fn bad_options_and_demonstrations_are_refused_by_name_before_any_evaluation() {
    let calls = Arc::new(AtomicU64::new(0));
    let evaluator: Arc<dyn GraspEvaluator> = {
        let calls = calls.clone();
        Arc::new(QualityCallbackEvaluator::new(move |grasp: &Pose| {
            calls.fetch_add(1, Ordering::SeqCst);
            Ok(handle_quality(grasp))
        }))
    };
    let refused = |options: LearnerOptions, demonstrations: &[Pose]| match Learner::new(
        evaluator.clone(),
        demonstrations,
        &options,
        None,
    ) {
        Err(error) => error.to_string(),
        Ok(_) => panic!("accepted"),
    };
    let demos = demonstrations();
    let with = |change: fn(&mut LearnerOptions)| {
        let mut options = options(1);
        change(&mut options);
        options
    };
    for (options, name) in [
        (with(|o| o.translation_weight = -0.1), "translation_weight"),
        (with(|o| o.kernel_length_unit = 0.0), "kernel_length_unit"),
        (with(|o| o.kernel_width = Some(f64::NAN)), "kernel_width"),
        (with(|o| o.position_noise = 0.0), "noise"),
        (with(|o| o.walk.rotation = f64::INFINITY), "walk_rotation_step"),
        (
            with(|o| {
                o.algorithm = LearnerAlgorithm::RandomWalk;
                o.walk.position = -1.0
            }),
            "walk_position_step",
        ),
        (with(|o| o.sketch.size = 0), "sketch_size"),
    ] {
        let message = refused(options, &demos);
        assert!(message.contains(name), "{name}: {message}");
    }
    assert_eq!(calls.load(Ordering::SeqCst), 0);
    assert!(refused(options(1), &[]).contains("at least one demonstration"));
    let mut broken = demos.clone();
    broken[2] = Pose::from_translation(Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(refused(options(1), &broken).contains("demonstration 2"));
    assert_eq!(calls.load(Ordering::SeqCst), 0);
    // Checked by the sampler, after the demonstrations were evaluated.
    for (options, name) in [
        (with(|o| o.dart_probability = 1.5), "dart_probability"),
        (with(|o| o.dart_radius = 0.0), "dart_radius"),
        (
            with(|o| o.region_covariances = RegionCovariances::Given(vec![DMatrix::identity(6, 6)])),
            "dart_covariances",
        ),
    ] {
        let message = refused(options, &demos);
        assert!(message.contains(name), "{name}: {message}");
    }
}

/// The handle evaluator with a count of its calls.
fn counted_handle_evaluator() -> (Arc<dyn GraspEvaluator>, Arc<AtomicU64>) {
    let calls = Arc::new(AtomicU64::new(0));
    let counter = calls.clone();
    let evaluator = Arc::new(QualityCallbackEvaluator::new(move |grasp: &Pose| {
        counter.fetch_add(1, Ordering::SeqCst);
        Ok(handle_quality(grasp))
    }));
    (evaluator, calls)
}

#[test]
fn every_evaluation_is_counted_once_and_the_times_add_up() {
    for algorithm in [LearnerAlgorithm::Kameleon, LearnerAlgorithm::RandomWalk] {
        let (evaluator, calls) = counted_handle_evaluator();
        let options = LearnerOptions {
            algorithm,
            ..options(4)
        };
        let mut learner = Learner::new(evaluator, &demonstrations(), &options, None).unwrap();
        learner.run(150, |_| ControlFlow::Continue(())).unwrap();
        learner.run(50, |_| ControlFlow::Continue(())).unwrap();
        let stats = learner.stats();
        let counts = stats.evaluations;
        assert_eq!(
            counts.valid
                + counts.collision
                + counts.no_contact
                + counts.no_force_closure
                + counts.unscored
                + counts.failed,
            counts.total()
        );
        assert_eq!(
            calls.load(Ordering::SeqCst),
            counts.total() + stats.sketch_evaluations.total(),
            "{algorithm:?}"
        );
        // The chain's start is a demonstration, evaluated once, before the chain.
        assert_eq!(
            counts.total(),
            demonstrations().len() as u64 + stats.sampler.target_evaluations
        );
        assert!(stats.evaluating_time <= stats.elapsed, "{stats:?}");
        assert!(stats.sampler.elapsed <= stats.elapsed, "{stats:?}");
        assert!(stats.sketch_evaluating_time <= stats.sketch_elapsed, "{stats:?}");
        assert_eq!(
            stats.sketch_evaluations.total() > 0,
            algorithm == LearnerAlgorithm::Kameleon
        );
    }
}

/// Every pose an evaluator evaluated, in order, with the quality it gave.
type EvaluationLog = Arc<Mutex<Vec<(Pose, f64)>>>;

/// The handle evaluator with a log of every pose it evaluated and the quality it gave.
fn logged_handle_evaluator() -> (Arc<dyn GraspEvaluator>, EvaluationLog) {
    let log = Arc::new(Mutex::new(Vec::new()));
    let writer = log.clone();
    let evaluator = Arc::new(QualityCallbackEvaluator::new(move |grasp: &Pose| {
        let quality = handle_quality(grasp);
        writer.lock().unwrap().push((*grasp, quality));
        Ok(quality)
    }));
    (evaluator, log)
}

#[test]
fn every_valid_grasp_evaluated_is_found_once_with_the_evaluation_that_found_it() {
    for algorithm in [LearnerAlgorithm::Kameleon, LearnerAlgorithm::RandomWalk] {
        let (evaluator, log) = logged_handle_evaluator();
        let options = LearnerOptions {
            algorithm,
            dart_radius: 2.5,
            ..options(5)
        };
        let mut learner = Learner::new(evaluator, &demonstrations(), &options, None).unwrap();
        learner.run(300, |_| ControlFlow::Continue(())).unwrap();
        let stats = learner.stats();
        let log = log.lock().unwrap().clone();
        // The demonstrations are evaluated first: once by the learner, once more by the
        // sketch's walk (Kameleon only); everything after them is spent.
        let demonstrations = demonstrations();
        let given = demonstrations.len()
            * if algorithm == LearnerAlgorithm::Kameleon {
                2
            } else {
                1
            };
        assert_eq!(stats.demonstration_evaluations, given as u64, "{algorithm:?}");
        assert_eq!(
            log.len() as u64,
            stats.evaluations_spent + stats.demonstration_evaluations
        );
        assert_eq!(learner.evaluations_spent(), stats.evaluations_spent);
        // Found grasps: the first evaluation of each distinct valid pose that is not a
        // demonstration, numbered by the evaluations spent. A dart there and back comes back
        // to its pose but for rounding: the same grasp.
        let same = |a: &Pose, b: &Pose| {
            let (qa, qb) = (a.orientation_wxyz(), b.orientation_wxyz());
            (a.position() - b.position()).amax() < 1e-12 && (0..4).all(|k| (qa[k] - qb[k]).abs() < 1e-12)
        };
        let mut expected: Vec<(Pose, f64, u64)> = Vec::new();
        for (index, (pose, quality)) in log[given..].iter().enumerate() {
            let seen = expected.iter().any(|(p, _, _)| same(p, pose))
                || demonstrations.iter().any(|d| same(d, pose));
            if *quality > 0.0 && !seen {
                expected.push((*pose, *quality, index as u64 + 1));
            }
        }
        let found: Vec<(Pose, f64, u64)> = learner
            .found()
            .iter()
            .map(|g| (g.pose, g.quality, g.evaluation))
            .collect();
        assert_eq!(found.len(), expected.len(), "{algorithm:?}");
        for (k, (found, expected)) in found.iter().zip(&expected).enumerate() {
            assert!(
                found == expected,
                "{algorithm:?}: found grasp {k}: {found:?} against {expected:?}"
            );
        }
        assert_eq!(stats.found_grasps, found.len() as u64);
        // The phases come in order: the sketch's walk, burn-in, then the chain.
        let phases: Vec<SearchPhase> = learner.found().iter().map(|g| g.phase).collect();
        assert!(phases.is_sorted(), "{algorithm:?}");
        assert_eq!(
            phases.contains(&SearchPhase::Sketch),
            algorithm == LearnerAlgorithm::Kameleon
        );
        // Every learned grasp (a state of the chain) is a demonstration or a found grasp, and
        // rejected proposals make the found grasps many more.
        for grasp in learner.grasps() {
            assert!(
                demonstrations.contains(&grasp.pose)
                    || learner.found().iter().any(|g| same(&g.pose, &grasp.pose)),
                "{grasp:?}"
            );
        }
        assert!(
            stats.found_grasps > stats.distinct_grasps,
            "{algorithm:?}: {} found, {} learned",
            stats.found_grasps,
            stats.distinct_grasps
        );
    }
}

#[test]
fn a_shared_sketch_is_charged_to_every_learner_that_uses_it() {
    let sketch = RoughSketch::build(handle_evaluator(), &demonstrations(), &options(6).sketch).unwrap();
    assert_eq!(
        sketch.spent_evaluations() + demonstrations().len() as u64,
        sketch.evaluations().total()
    );
    let mut learner = Learner::new(
        handle_evaluator(),
        &demonstrations(),
        &options(6),
        Some(sketch.clone()),
    )
    .unwrap();
    let mut reported = Vec::new();
    learner
        .run(50, |progress| {
            reported.push((progress.evaluations_spent, progress.found_grasps));
            ControlFlow::Continue(())
        })
        .unwrap();
    let stats = learner.stats();
    // The sketch was not drawn here, yet its walk is charged, and its grasps found.
    assert_eq!(stats.sketch_evaluations.total(), 0);
    assert_eq!(
        stats.evaluations_spent,
        sketch.spent_evaluations() + stats.sampler.target_evaluations
    );
    assert_eq!(&learner.found()[..sketch.found().len()], sketch.found());
    assert_eq!(
        reported.last(),
        Some(&(stats.evaluations_spent, stats.found_grasps))
    );
    assert!(
        reported
            .windows(2)
            .all(|w| w[0].0 <= w[1].0 && w[1].0 <= w[0].0 + 1)
    );
}

#[test]
fn demonstrations_that_are_all_invalid_are_refused_with_their_verdicts() {
    let (evaluator, calls) = counted_handle_evaluator();
    let far = |dx: f64| Pose::from_translation(Vector3::new(1.0 + dx, 0.0, 0.0));
    let invalid = [far(0.0), far(0.1), far(0.2)];
    for algorithm in [LearnerAlgorithm::Kameleon, LearnerAlgorithm::RandomWalk] {
        let options = LearnerOptions {
            algorithm,
            ..options(1)
        };
        let Err(error) = Learner::new(evaluator.clone(), &invalid, &options, None) else {
            panic!("a learner from invalid demonstrations was made")
        };
        let message = error.to_string();
        let LearnerError::NoValidDemonstration { evaluations } = error else {
            panic!("{message}")
        };
        assert_eq!((evaluations.total(), evaluations.no_force_closure), (3, 3));
        assert!(
            message.contains("none of the 3") && message.contains("3 no force closure"),
            "{message}"
        );
    }
    // Evaluated once each, nothing more: no sketch was drawn.
    assert_eq!(calls.load(Ordering::SeqCst), 6);
    let error = RoughSketch::build(evaluator.clone(), &invalid, &options(1).sketch).unwrap_err();
    assert!(
        matches!(error, LearnerError::NoValidDemonstration { .. }),
        "{error}"
    );
    // One valid demonstration is enough.
    let mut some_valid = invalid.to_vec();
    some_valid.push(demonstrations()[0]);
    let learner = Learner::new(evaluator, &some_valid, &options(1), None).unwrap();
    assert_eq!(learner.stats().valid_demonstrations, 1);
}

#[test]
fn drawing_the_sketch_reports_progress_and_can_be_cancelled() {
    let (evaluator, calls) = counted_handle_evaluator();
    let mut reports: Vec<SketchProgress> = Vec::new();
    let learner = Learner::with_progress(
        evaluator.clone(),
        &demonstrations(),
        &options(2),
        None,
        |progress| {
            reports.push(*progress);
            ControlFlow::Continue(())
        },
    )
    .unwrap();
    let sketch = learner.sketch().unwrap();
    let last = reports.last().unwrap();
    assert_eq!((last.points, last.size), (sketch.points().len(), 300));
    assert_eq!(last.evaluations, sketch.evaluations().total());
    assert_eq!(last.max_evaluations, options(2).sketch.max_evaluations);
    assert!(
        reports
            .windows(2)
            .all(|pair| pair[1].evaluations == pair[0].evaluations + 1)
    );
    // Cancelled after 50 proposals: an error, and no evaluation after.
    calls.store(0, Ordering::SeqCst);
    let mut seen = 0;
    let error = Learner::with_progress(evaluator, &demonstrations(), &options(2), None, |_| {
        seen += 1;
        if seen == 50 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    })
    .err()
    .expect("cancelled");
    let LearnerError::Cancelled { evaluations } = error else {
        panic!("{error}")
    };
    let demos = demonstrations().len() as u64;
    // The learner's evaluations of the demonstrations, then the sketch's own and 50 proposals.
    assert_eq!(evaluations.total(), demos + 50);
    assert_eq!(calls.load(Ordering::SeqCst), 2 * demos + 50);
}

#[test]
#[cfg_attr(debug_assertions, ignore = "long: run in release by scripts/test-all.sh")]
fn learns_valid_grasps_of_the_bundled_pitcher_with_the_built_in_evaluator() {
    let object =
        Arc::new(GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default()).unwrap());
    let gripper = Arc::new(graspmc::assets::parallel_jaw_gripper().unwrap());
    let evaluator =
        Arc::new(BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default()).unwrap());
    let demos = demonstrate(
        evaluator.as_ref(),
        &object,
        &DemonstrationOptions::default(),
        &mut ChaCha8Rng::seed_from_u64(1),
    )
    .unwrap();
    let poses: Vec<Pose> = demos.iter().map(|d| d.pose).collect();
    let options = LearnerOptions {
        sketch: SketchOptions {
            bias: Bias::Weak,
            ..SketchOptions::default()
        },
        ..LearnerOptions::paper()
    };
    let mut learner = Learner::new(evaluator.clone(), &poses, &options, None).unwrap();
    learner.run(1000, |_| ControlFlow::Continue(())).unwrap();
    let stats = learner.stats();
    eprintln!("{stats:#?}");
    assert!(stats.distinct_grasps >= 50, "{} grasps", stats.distinct_grasps);
    for grasp in learner.grasps() {
        let again = evaluator.evaluate(&grasp.pose).unwrap();
        assert_eq!((again.status, again.quality), (GraspStatus::Valid, grasp.quality));
    }
    let overhead = 1.0 - stats.evaluating_time.as_secs_f64() / stats.elapsed.as_secs_f64();
    eprintln!("learner overhead beyond the evaluator: {:.1} %", 100.0 * overhead);
}

#[test]
fn learners_on_threads_sharing_one_evaluator_equal_sequential_runs() {
    // The handles C shares between threads are these types: immutable ones `Send + Sync`, a
    // learner `Send` (one thread at a time, any thread).
    fn shareable<T: Send + Sync + ?Sized>() {}
    fn movable<T: Send>() {}
    shareable::<graspmc::gripper::Gripper>();
    shareable::<GraspObject>();
    shareable::<BuiltinEvaluator>();
    shareable::<dyn GraspEvaluator>();
    movable::<Learner>();

    let evaluator = handle_evaluator();
    let run = |seed: u64| {
        let mut learner = Learner::new(evaluator.clone(), &demonstrations(), &options(seed), None).unwrap();
        learner.run(200, |_| ControlFlow::Continue(())).unwrap();
        (learner.chain().to_vec(), learner.grasps().to_vec())
    };
    let seeds = [3, 4, 5, 6];
    let sequential: Vec<_> = seeds.iter().map(|&seed| run(seed)).collect();
    let concurrent: Vec<_> = std::thread::scope(|scope| {
        let threads: Vec<_> = seeds.iter().map(|&seed| scope.spawn(move || run(seed))).collect();
        threads.into_iter().map(|thread| thread.join().unwrap()).collect()
    });
    assert_eq!(sequential, concurrent);
    assert_ne!(sequential[0].0, sequential[1].0);
}

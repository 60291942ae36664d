//! graspmc's default learner (docs/design.md, "The learner"): its chains sample the grasp
//! density (a known one, many seeds), the exploration beside them never changes them, runs
//! continue and reproduce, and every evaluation is counted once.

use std::ops::ControlFlow;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use graspmc::evaluate::{EvaluateError, GraspEvaluator, QualityCallbackEvaluator};
use graspmc::learner::{
    ChainStarts, ExplorationOptions, Learner, LearnerAlgorithm, LearnerError, LearnerOptions, SearchPhase,
};
use graspmc::pose::Pose;
use nalgebra::{UnitQuaternion, Vector3};

/// The one region of valid grasps: within `RADIUS` and `TURN` of `handle()`, quality
/// `1 − (r/R)² − (θ/T)²`.
const RADIUS: f64 = 0.02;
const TURN: f64 = 0.3;

fn handle() -> Pose {
    Pose::new(
        Vector3::new(0.03, -0.01, 0.1),
        UnitQuaternion::from_euler_angles(0.2, -0.3, 0.5),
    )
}

/// `(r/R)²` and `(θ/T)²` of `grasp`.
fn offsets(grasp: &Pose) -> (f64, f64) {
    let offset = (grasp.position() - handle().position()).norm() / RADIUS;
    let turn = grasp.rotation_angle_to(&handle()) / TURN;
    (offset * offset, turn * turn)
}

fn quality(grasp: &Pose) -> f64 {
    let (offset, turn) = offsets(grasp);
    (1.0 - offset - turn).max(0.0)
}

fn evaluator() -> Arc<dyn GraspEvaluator> {
    Arc::new(QualityCallbackEvaluator::new(|grasp: &Pose| Ok(quality(grasp))))
}

/// Four demonstrations inside the region.
fn demonstrations() -> Vec<Pose> {
    [(0.004, 0.0), (-0.006, 0.05), (0.0, -0.08), (0.008, 0.1)]
        .iter()
        .map(|&(dx, roll)| {
            handle().compose(&Pose::new(
                Vector3::new(dx, 0.0, 0.0),
                UnitQuaternion::from_euler_angles(roll, 0.0, 0.0),
            ))
        })
        .collect()
}

/// `E[(r/R)²]` and `E[(θ/T)²]` under the density `∝ quality` (or, not `by_quality`, the
/// uniform density on the region) with respect to Lebesgue × Haar measure: in the position
/// radius `r` the volume element is `r² dr`, in the rotation angle `θ` the Haar element is
/// `∝ sin²(θ/2) dθ`. Midpoint quadrature on a fine grid.
fn exact_moments(by_quality: bool) -> (f64, f64) {
    let steps = 2000;
    let (mut mass, mut offset_moment, mut turn_moment) = (0.0, 0.0, 0.0);
    for i in 0..steps {
        let u = (i as f64 + 0.5) / steps as f64; // r / R
        for j in 0..steps {
            let v = (j as f64 + 0.5) / steps as f64; // θ / T
            let q = 1.0 - u * u - v * v;
            if q <= 0.0 {
                continue;
            }
            let density = if by_quality { q } else { 1.0 };
            let weight = density * u * u * (v * TURN / 2.0).sin().powi(2);
            mass += weight;
            offset_moment += weight * u * u;
            turn_moment += weight * v * v;
        }
    }
    (offset_moment / mass, turn_moment / mass)
}

/// The default learner at `seed`, run `iterations` post-burn-in iterations.
fn learned(options: &LearnerOptions, iterations: usize) -> Learner {
    let mut learner = Learner::new(evaluator(), &demonstrations(), options, None).unwrap();
    learner.run(iterations, |_| ControlFlow::Continue(())).unwrap();
    learner
}

fn default_at(seed: u64) -> LearnerOptions {
    LearnerOptions {
        seed,
        ..LearnerOptions::default()
    }
}

#[test]
fn the_default_learner_is_chains_at_the_demonstrations_and_an_exploration() {
    let options = LearnerOptions::default();
    assert_eq!(options.algorithm, LearnerAlgorithm::RandomWalk);
    assert_eq!(options.chains, ChainStarts::EachValidDemonstration);
    assert_eq!(options.dart_probability, 0.0);
    assert!(options.exploration.proposals_per_iteration > 0);
    let paper = LearnerOptions::paper();
    assert_eq!(paper.algorithm, LearnerAlgorithm::Kameleon);
    assert_eq!(paper.chains, ChainStarts::Best);
    assert_eq!(paper.exploration.proposals_per_iteration, 0);
    let learner = learned(&options, 10);
    assert_eq!(learner.samplers().len(), 4, "one chain per valid demonstration");
    assert!(learner.sketch().is_none(), "no sketch");
}

/// The chains' states over many seeds have the moments of the grasp density: the
/// exploration beside them and the several chains change nothing of what each chain samples.
#[test]
fn the_chains_sample_the_grasp_density() {
    let (offset_exact, turn_exact) = exact_moments(true);
    let (offset_uniform, turn_uniform) = exact_moments(false);
    let seeds = 24;
    let mut means = Vec::new();
    for seed in 0..seeds {
        // Without the exploration, which never changes the chains (tested below).
        let options = LearnerOptions {
            exploration: ExplorationOptions::default(),
            ..default_at(seed)
        };
        let learner = learned(&options, 4000);
        let states = learner.chain();
        let n = states.len() as f64;
        let (offset, turn) = states.iter().fold((0.0, 0.0), |(a, b), state| {
            let (o, t) = offsets(&state.pose);
            (a + o / n, b + t / n)
        });
        means.push((offset, turn));
    }
    for (name, exact, uniform, values) in [
        (
            "(r/R)²",
            offset_exact,
            offset_uniform,
            means.iter().map(|m| m.0).collect::<Vec<_>>(),
        ),
        (
            "(θ/T)²",
            turn_exact,
            turn_uniform,
            means.iter().map(|m| m.1).collect::<Vec<_>>(),
        ),
    ] {
        let n = values.len() as f64;
        let mean = values.iter().sum::<f64>() / n;
        let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let error = sd / n.sqrt();
        eprintln!("E[{name}]: {mean:.4} ± {error:.4} over {seeds} seeds, exact {exact:.4}");
        assert!(
            (mean - exact).abs() < 4.0 * error + 0.002,
            "E[{name}] is {mean} ± {error}, the density's is {exact}"
        );
        // The test can tell: the uniform density on the region has another moment.
        assert!(
            (exact - uniform).abs() > 8.0 * error + 0.002,
            "{name}: {exact} against the uniform density's {uniform}"
        );
    }
}

#[test]
fn the_exploration_never_changes_the_chains() {
    let with = learned(&default_at(3), 600);
    let without = learned(
        &LearnerOptions {
            exploration: ExplorationOptions::default(),
            ..default_at(3)
        },
        600,
    );
    assert_eq!(with.chain(), without.chain());
    let explored = with
        .found()
        .iter()
        .filter(|g| g.phase == SearchPhase::Exploration)
        .count();
    assert!(explored > 100, "the exploration finds grasps: {explored}");
    assert!(
        without
            .found()
            .iter()
            .all(|g| g.phase != SearchPhase::Exploration)
    );
    assert!(with.found().len() > without.found().len());
    // Each iteration: one chain step and the exploration's proposals, every one counted once.
    let per_iteration = 1 + LearnerOptions::default().exploration.proposals_per_iteration as u64;
    let iterations = with.stats().sampler.burn_in.iterations + with.stats().sampler.sampling.iterations;
    assert_eq!(with.evaluations_spent(), iterations * per_iteration);
    assert_eq!(with.stats().evaluations.total(), with.evaluations_spent() + 4);
    for grasp in with.found() {
        assert!(quality(&grasp.pose) > 0.0 && grasp.evaluation <= with.evaluations_spent());
    }
}

#[test]
fn the_default_learner_reproduces_and_continues() {
    let whole = learned(&default_at(5), 300);
    let mut parts = Learner::new(evaluator(), &demonstrations(), &default_at(5), None).unwrap();
    for part in [1, 120, 179] {
        parts.run(part, |_| ControlFlow::Continue(())).unwrap();
    }
    assert_eq!(whole.chain(), parts.chain());
    assert_eq!(whole.found(), parts.found());
    assert_ne!(whole.chain(), learned(&default_at(6), 300).chain());
}

/// An evaluator failing in the exploration stops the run with an exploration error; the
/// chains' states so far stand and the learner runs on.
#[test]
fn a_failing_exploration_stops_the_run_and_the_chains_stand() {
    let calls = Arc::new(AtomicU64::new(0));
    let evaluator: Arc<dyn GraspEvaluator> = {
        let calls = calls.clone();
        Arc::new(QualityCallbackEvaluator::new(move |grasp: &Pose| {
            // Calls 0–3 are the demonstrations; an iteration is one chain step, then the
            // exploration's proposals: call 4 + 10 · 30 + 5 is an exploration proposal.
            if calls.fetch_add(1, Ordering::SeqCst) == 4 + 10 * 30 + 5 {
                Err(EvaluateError::CallbackFailed(7))
            } else {
                Ok(quality(grasp))
            }
        }))
    };
    let mut learner = Learner::new(evaluator, &demonstrations(), &default_at(2), None).unwrap();
    let error = learner.run(500, |_| ControlFlow::Continue(())).unwrap_err();
    assert!(
        matches!(
            error,
            LearnerError::Exploration {
                proposal: 275,
                error: EvaluateError::CallbackFailed(7)
            }
        ),
        "{error:?}"
    );
    assert!(error.to_string().contains("exploration proposal 275"), "{error}");
    let stats = learner.stats();
    assert_eq!(
        stats.sampler.burn_in.iterations + stats.sampler.sampling.iterations,
        31
    );
    assert_eq!(learner.chain().len() as u64, stats.sampler.sampling.iterations);
    assert_eq!(stats.evaluations.failed, 1);
    learner.run(100, |_| ControlFlow::Continue(())).unwrap();
    assert_eq!(
        learner.chain().len() as u64,
        learner.stats().sampler.sampling.iterations
    );
}

#[test]
fn bad_exploration_options_are_refused_by_name() {
    for (options, name) in [
        (
            ExplorationOptions {
                tournament: 0,
                ..LearnerOptions::default().exploration
            },
            "exploration_tournament",
        ),
        (
            ExplorationOptions {
                neighbour_angle: f64::NAN,
                ..LearnerOptions::default().exploration
            },
            "exploration_neighbour_angle",
        ),
        (
            ExplorationOptions {
                candidates: 0,
                ..LearnerOptions::default().exploration
            },
            "exploration_candidates",
        ),
        (
            ExplorationOptions {
                relative_probability: 1.5,
                ..LearnerOptions::default().exploration
            },
            "exploration_relative_probability",
        ),
    ] {
        let options = LearnerOptions {
            exploration: options,
            ..LearnerOptions::default()
        };
        match Learner::new(evaluator(), &demonstrations(), &options, None) {
            Err(LearnerError::InvalidOption(error)) => assert_eq!(error.parameter, name),
            Err(other) => panic!("{name}: {other}"),
            Ok(_) => panic!("{name}: accepted"),
        }
    }
}

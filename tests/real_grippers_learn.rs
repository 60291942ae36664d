//! Every gripper of ../shared/data, loaded with no spec file, demonstrates with the default
//! search (its own approach axis and depths, nothing tuned per gripper) on the YCB pitcher or
//! bowl, and learns from those demonstrations with the default learner: every learned grasp
//! re-evaluates as valid, with contact normals that agree with the object's surface.

mod common;
mod contact_support;

use std::ops::ControlFlow;
use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, GraspStatus, demonstrate,
};
use graspmc::gripper::Gripper;
use graspmc::learner::{Learner, LearnerOptions, SketchOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use common::real_grippers::{REAL_GRIPPERS, real_gripper};
use common::required_shared_data;
use contact_support::surface_agreement;

/// The objects tried, in turn, until one gives the demonstrations.
const OBJECTS: [&str; 2] = ["019_pitcher_base.obj", "024_bowl.obj"];

/// Demonstrations asked for.
const DEMONSTRATIONS: usize = 5;

/// What learning on one gripper gave.
struct Learned {
    object: &'static str,
    grasps: usize,
}

/// Demonstrates `gripper` on the first object that gives the demonstrations, learns briefly
/// from them and checks every learned grasp; the error says what failed.
fn demonstrate_and_learn(
    name: &str,
    gripper: Arc<Gripper>,
    objects: &[(&'static str, Arc<GraspObject>)],
) -> Result<Learned, String> {
    let mut failures = Vec::new();
    for (object_name, object) in objects {
        let evaluator = Arc::new(
            BuiltinEvaluator::new(gripper.clone(), object.clone(), BuiltinOptions::default())
                .map_err(|error| format!("{name}: {error}"))?,
        );
        let demonstrations = match demonstrate(
            evaluator.as_ref(),
            object,
            &DemonstrationOptions::default(),
            &mut ChaCha8Rng::seed_from_u64(0),
        ) {
            Ok(demonstrations) => demonstrations,
            Err(error) => {
                failures.push(format!("{object_name}: {error}"));
                continue;
            }
        };
        assert_eq!(demonstrations.len(), DEMONSTRATIONS);
        let poses: Vec<Pose> = demonstrations.iter().map(|d| d.pose).collect();
        // The default learner, with short counts: a sketch of 100 proposals, a burn-in of 20,
        // 40 iterations.
        let options = LearnerOptions {
            burn_in: 20,
            sketch: SketchOptions {
                size: 100,
                ..SketchOptions::default()
            },
            ..LearnerOptions::paper()
        };
        let mut learner = Learner::new(evaluator.clone(), &poses, &options, None)
            .map_err(|error| format!("{name} × {object_name}: the learner: {error}"))?;
        learner
            .run(40, |_| ControlFlow::Continue(()))
            .map_err(|error| format!("{name} × {object_name}: the run: {error}"))?;
        let grasps = learner.grasps();
        if grasps.is_empty() {
            return Err(format!("{name} × {object_name}: no grasp learned"));
        }
        for grasp in grasps {
            let evaluation = evaluator
                .evaluate(&grasp.pose)
                .map_err(|e| format!("{name}: {e}"))?;
            if evaluation.status != GraspStatus::Valid || evaluation.quality != grasp.quality {
                return Err(format!(
                    "{name} × {object_name}: learned grasp {:?} (ε {}) re-evaluates as {:?}, ε {}",
                    grasp.pose, grasp.quality, evaluation.status, evaluation.quality
                ));
            }
            for contact in &evaluation.contacts {
                let agreement = surface_agreement(object, contact).ok_or_else(|| {
                    format!("{name} × {object_name}: contact {contact:?} is off the surface")
                })?;
                if !agreement.agrees() {
                    return Err(format!(
                        "{name} × {object_name}: contact {contact:?} disagrees with the surface: {agreement:?}"
                    ));
                }
            }
        }
        return Ok(Learned {
            object: object_name,
            grasps: grasps.len(),
        });
    }
    Err(format!(
        "{name}: no {DEMONSTRATIONS} demonstrations: {}",
        failures.join("; ")
    ))
}

#[test]
fn every_real_gripper_demonstrates_and_learns_with_no_spec_file() {
    let data = required_shared_data();
    let objects: Vec<(&'static str, Arc<GraspObject>)> = OBJECTS
        .iter()
        .map(|file| {
            let object = GraspObject::load(&data.join("objects").join(file), &ObjectOptions::default())
                .unwrap_or_else(|error| panic!("{file}: {error}"));
            (*file, Arc::new(object))
        })
        .collect();
    // Two grippers at a time, each on its own thread.
    let results: Vec<(&str, Result<Learned, String>)> = REAL_GRIPPERS
        .chunks(2)
        .flat_map(|pair| {
            std::thread::scope(|scope| {
                let handles: Vec<_> = pair
                    .iter()
                    .map(|name| {
                        let gripper = real_gripper(name).expect("the shared data is there");
                        let objects = &objects;
                        (
                            *name,
                            scope.spawn(move || demonstrate_and_learn(name, gripper, objects)),
                        )
                    })
                    .collect();
                handles
                    .into_iter()
                    .map(|(name, handle)| (name, handle.join().expect("no panic")))
                    .collect::<Vec<_>>()
            })
        })
        .collect();
    let mut failures = Vec::new();
    for (name, result) in results {
        match result {
            Ok(learned) => eprintln!("{name}: {} grasps learned on {}", learned.grasps, learned.object),
            Err(error) => failures.push(error),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

//! A learned grasp re-evaluated alone, by a fresh evaluator, gives bit for bit the verdict, ε
//! and contacts of the evaluation the learner made of it: learning on a gripper whose fingers
//! are triangle meshes, on the bundled pitcher.

mod common;
mod contact_support;

use std::ops::ControlFlow;
use std::sync::{Arc, Mutex};

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, EvaluateError, GraspEvaluation, GraspEvaluator,
    GraspStatus, demonstrate,
};
use graspmc::learner::{Bias, Learner, LearnerOptions, SketchOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use contact_support::mesh_finger_gripper;

/// The built-in evaluator, keeping every evaluation it made with its pose.
struct Recording {
    evaluator: BuiltinEvaluator,
    evaluations: Mutex<Vec<(Pose, GraspEvaluation)>>,
}

impl GraspEvaluator for Recording {
    fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError> {
        let evaluation = self.evaluator.evaluate(grasp)?;
        self.evaluations
            .lock()
            .unwrap()
            .push((*grasp, evaluation.clone()));
        Ok(evaluation)
    }
}

#[test]
fn learned_grasps_reevaluate_to_exactly_what_the_learner_saw() {
    let scratch = tempfile::tempdir().unwrap();
    let gripper = mesh_finger_gripper(&scratch);
    let object =
        Arc::new(GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default()).unwrap());
    let evaluator =
        || BuiltinEvaluator::new(gripper.clone(), object.clone(), BuiltinOptions::default()).unwrap();
    let demonstrations = demonstrate(
        &evaluator(),
        &object,
        &DemonstrationOptions {
            count: 3,
            ..DemonstrationOptions::default()
        },
        &mut ChaCha8Rng::seed_from_u64(5),
    )
    .unwrap();
    let poses: Vec<Pose> = demonstrations.iter().map(|d| d.pose).collect();
    let recording = Arc::new(Recording {
        evaluator: evaluator(),
        evaluations: Mutex::new(Vec::new()),
    });
    let options = LearnerOptions {
        seed: 5,
        sketch: SketchOptions {
            bias: Bias::Weak,
            size: 200,
            seed: 5,
            ..SketchOptions::default()
        },
        ..LearnerOptions::paper()
    };
    let mut learner = Learner::new(recording.clone(), &poses, &options, None).unwrap();
    learner.run(300, |_| ControlFlow::Continue(())).unwrap();
    let grasps = learner.grasps();
    assert!(grasps.len() >= 10, "{} grasps", grasps.len());
    let evaluations = recording.evaluations.lock().unwrap();
    // A fresh evaluator, and one that evaluated every other grasp first (in reverse): neither
    // an evaluator's history nor the order of evaluation changes a result.
    let fresh = evaluator();
    let used = evaluator();
    for grasp in grasps.iter().rev() {
        used.evaluate(&grasp.pose).unwrap();
    }
    for grasp in grasps {
        let seen = evaluations
            .iter()
            .find(|(pose, _)| *pose == grasp.pose)
            .map(|(_, evaluation)| evaluation)
            .expect("the learner evaluated each grasp it learned");
        let again = fresh.evaluate(&grasp.pose).unwrap();
        assert_eq!(again.status, GraspStatus::Valid);
        assert_eq!(again.quality.to_bits(), grasp.quality.to_bits(), "{grasp:?}");
        assert_eq!(&again, seen, "{grasp:?}");
        assert_eq!(used.evaluate(&grasp.pose).unwrap(), again, "{grasp:?}");
        let bits = |evaluation: &GraspEvaluation| -> Vec<u64> {
            evaluation
                .contacts
                .iter()
                .flat_map(|c| {
                    c.point
                        .iter()
                        .chain(c.normal.iter())
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>()
                })
                .collect()
        };
        assert_eq!(bits(&again), bits(seen), "{grasp:?}");
    }
}

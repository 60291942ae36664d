//! Every gripper of ../shared/data on the YCB pitcher and bowl, with no spec file (each spec
//! inferred from its URDF): the demonstration search, then the learner with the paper's
//! parameters (weak bias, rough sketch of 1,000, burn-in 100 + 1,000 iterations, c = 0.05),
//! printed as the README's table. One core; the figures are measured, not asserted.
//!
//!     cargo run --release --example real_grippers -- [gripper ...]

use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::Instant;

use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, demonstrate_with_progress};
use graspmc::learner::{Bias, DEFAULT_ITERATIONS, Learner, LearnerOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/real_grippers.rs"]
#[allow(dead_code)] // each user takes the part it needs
mod real_grippers;
use real_grippers::{REAL_GRIPPERS, real_gripper, shared_data};

const OBJECTS: [&str; 2] = ["019_pitcher_base.obj", "024_bowl.obj"];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = shared_data().ok_or("../shared/data not found")?;
    let chosen: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "| gripper | object | fingers | demonstrations: evaluations (s) | learning: evaluations/s | learned grasps | spread (cm²) |"
    );
    println!("|---|---|---|---|---|---|---|");
    for name in REAL_GRIPPERS
        .iter()
        .filter(|name| chosen.is_empty() || chosen.iter().any(|c| c == *name))
    {
        let gripper = real_gripper(name).ok_or("../shared/data not found")?;
        for file in OBJECTS {
            let object = Arc::new(GraspObject::load(
                &data.join("objects").join(file),
                &ObjectOptions::default(),
            )?);
            let evaluator = Arc::new(BuiltinEvaluator::new(
                gripper.clone(),
                object.clone(),
                BuiltinOptions::default(),
            )?);
            let row = format!(
                "| {name} | {} | {} |",
                file.trim_end_matches(".obj"),
                gripper.fingers().len()
            );
            let started = Instant::now();
            let searched = demonstrate_with_progress(
                evaluator.as_ref(),
                &object,
                &DemonstrationOptions::default(),
                &mut ChaCha8Rng::seed_from_u64(0),
                |_| ControlFlow::Continue(()),
            );
            let outcome = match searched {
                Ok(outcome) => outcome,
                Err(error) => {
                    println!("{row} none: {error} | | | |");
                    continue;
                }
            };
            let demo_cell = format!(
                "{} ({:.1} s)",
                outcome.stats.evaluations.total(),
                started.elapsed().as_secs_f64()
            );
            let poses: Vec<_> = outcome.demonstrations.iter().map(|d| d.pose).collect();
            let mut options = LearnerOptions {
                translation_weight: 0.05,
                ..LearnerOptions::paper()
            };
            options.sketch.bias = Bias::Weak;
            let mut learner = Learner::new(evaluator.clone(), &poses, &options, None)?;
            learner.run(DEFAULT_ITERATIONS, |_| ControlFlow::Continue(()))?;
            let stats = learner.stats();
            let evaluations = stats.evaluations.total() + stats.sketch_evaluations.total();
            let seconds = stats.elapsed.as_secs_f64() + stats.sketch_elapsed.as_secs_f64();
            println!(
                "{row} {demo_cell} | {:.0} | {} | {:.1} |",
                evaluations as f64 / seconds,
                stats.distinct_grasps,
                stats.grasp_spread * 1e4
            );
        }
    }
    Ok(())
}

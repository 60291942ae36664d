//! Learns grasps of one bundled object with the bundled gripper through the Rust API and
//! prints what was found.
//!
//!     cargo run --release --example learn_bundled -- [pitcher|pan|plate] [c] [impartial|weak|strong|rw]

use std::sync::Arc;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, demonstrate,
};
use graspmc::learner::{Bias, DEFAULT_ITERATIONS, Learner, LearnerOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let name = args.get(1).map_or("pitcher", String::as_str);
    let c: f64 = args.get(2).map_or(Ok(0.05), |s| s.parse())?;
    let mode = args.get(3).map_or("weak", String::as_str);
    let mesh = graspmc::assets::object_mesh(name).ok_or("unknown object")?;
    let object = Arc::new(GraspObject::from_mesh(mesh, &ObjectOptions::default())?);
    let gripper = Arc::new(graspmc::assets::parallel_jaw_gripper()?);
    let evaluator: Arc<dyn GraspEvaluator> = Arc::new(BuiltinEvaluator::new(
        gripper,
        object.clone(),
        BuiltinOptions::default(),
    )?);
    let demos = demonstrate(
        evaluator.as_ref(),
        &object,
        &DemonstrationOptions::default(),
        &mut ChaCha8Rng::seed_from_u64(1),
    )?;
    let poses: Vec<_> = demos.iter().map(|d| d.pose).collect();
    let mut options = if mode == "rw" {
        LearnerOptions::random_walk()
    } else {
        LearnerOptions::paper()
    };
    options.translation_weight = c;
    options.sketch.bias = match mode {
        "impartial" => Bias::Impartial,
        "strong" => Bias::Strong,
        _ => Bias::Weak,
    };
    let mut learner = Learner::new(evaluator, &poses, &options, None)?;
    learner.run(DEFAULT_ITERATIONS, |_| std::ops::ControlFlow::Continue(()))?;
    let stats = learner.stats();
    let counts = stats.sampler.sampling;
    println!(
        "{name}, {mode}, c = {c}: {} distinct grasps (spread {:.1} cm²); local moves {}/{} accepted, \
         darts {}/{} ({} from outside every region); {} evaluations in {:.2} s ({:.2} s in the evaluator)",
        stats.distinct_grasps,
        stats.grasp_spread * 1e4,
        counts.local_accepted,
        counts.local_proposals,
        counts.darts_accepted,
        counts.darts_attempted,
        counts.darts_outside_regions,
        stats.evaluations.total(),
        stats.elapsed.as_secs_f64(),
        stats.evaluating_time.as_secs_f64(),
    );
    for grasp in learner.grasps().iter().take(5) {
        let [x, y, z] = grasp.pose.position_array();
        println!(
            "  grasp at ({x:.4}, {y:.4}, {z:.4}) m, quality {:.4}, {} visits",
            grasp.quality, grasp.visits
        );
    }
    Ok(())
}

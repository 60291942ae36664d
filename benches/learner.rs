//! The learner's cost beyond its evaluator: one post-burn-in iteration of a Kameleon + darting
//! learner (weak bias, the paper's parameters) with the built-in evaluator on the bundled
//! gripper and pitcher, and the share of that time the learner itself takes (everything but
//! the evaluator: Kameleon's proposal covariance, its density at the proposal, the darts'
//! region tests, the bookkeeping). Issue target: below 10 % of an iteration.

use std::ops::ControlFlow;
use std::sync::Arc;

use criterion::{Criterion, criterion_group, criterion_main};
use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, demonstrate,
};
use graspmc::learner::{Bias, Learner, LearnerOptions, SketchOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn learner_iteration(c: &mut Criterion) {
    let object = Arc::new(
        GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default())
            .expect("the pitcher builds"),
    );
    let gripper = Arc::new(graspmc::assets::parallel_jaw_gripper().expect("the bundled gripper loads"));
    let evaluator: Arc<dyn GraspEvaluator> = Arc::new(
        BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default())
            .expect("the evaluator builds"),
    );
    let demonstrations = demonstrate(
        evaluator.as_ref(),
        &object,
        &DemonstrationOptions::default(),
        &mut ChaCha8Rng::seed_from_u64(1),
    )
    .expect("five demonstrations");
    let poses: Vec<_> = demonstrations.iter().map(|d| d.pose).collect();
    let options = LearnerOptions {
        sketch: SketchOptions {
            bias: Bias::Weak,
            ..SketchOptions::default()
        },
        ..LearnerOptions::paper()
    };
    let mut learner = Learner::new(evaluator, &poses, &options, None).expect("the learner builds");
    learner.run(1, |_| ControlFlow::Continue(())).expect("burn-in");
    let before = learner.stats();
    c.bench_function("learner iteration, bundled pitcher", |b| {
        b.iter(|| {
            learner
                .run(1, |_| ControlFlow::Continue(()))
                .expect("an iteration")
        })
    });
    let after = learner.stats();
    let total = (after.sampler.elapsed - before.sampler.elapsed).as_secs_f64();
    let evaluating = (after.evaluating_time - before.evaluating_time).as_secs_f64();
    let iterations = after.sampler.sampling.iterations - before.sampler.sampling.iterations;
    println!(
        "learner overhead beyond the evaluator: {:.1} % of {:.1} µs per iteration ({iterations} iterations, \
         {:.3} s in the evaluator of {:.3} s)",
        100.0 * (total - evaluating) / total,
        1e6 * total / iterations as f64,
        evaluating,
        total,
    );
}

criterion_group!(benches, learner_iteration);
criterion_main!(benches);

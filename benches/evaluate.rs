//! Full grasp evaluations per second on one core, split by where the time goes.
//!
//! For each gripper/object pair: demonstrations are made (seeded), and 256 poses are drawn
//! around them as the learner draws its proposals (1 cm, 0.15 rad). Each pose's verdict sorts
//! it into a set, and each set is timed on its own:
//! - `mixed`: all poses, the figure that counts (evaluations per second);
//! - `collision`: poses rejected by the collision check alone;
//! - `no_contact`: poses that pass the check and close a finger on nothing (check + closing);
//! - `with_contacts`: poses whose fingers touch (check + closing + contacts + quality);
//! - `quality_only`: the wrench-space quality of those poses' contacts by itself.
//!
//! The pairs: the bundled parallel-jaw gripper on the bundled pitcher, and the real grippers of
//! ../shared/data with the specs inferred from their URDFs on the YCB pitcher (15,728
//! triangles), demonstrated with the default search (each gripper's own approach axis and
//! depths). Run with `cargo bench --bench evaluate`; `-- <name>` picks pairs, e.g.
//! `-- robotiq`.

use std::sync::Arc;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, GraspStatus, demonstrate,
};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use graspmc::quality::{self, Contact};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/real_grippers.rs"]
#[allow(dead_code)] // each user takes the part it needs
mod real_grippers;
use real_grippers::{REAL_GRIPPERS, poses_around, real_gripper, ycb_pitcher};

/// The poses of one gripper/object pair, sorted by verdict.
struct PoseSets {
    mixed: Vec<Pose>,
    collision: Vec<Pose>,
    no_contact: Vec<Pose>,
    with_contacts: Vec<Pose>,
    contacts: Vec<Vec<Contact>>,
}

/// The pose sets of a pair; `None` (said on stderr) when no demonstration is found.
fn pose_sets(evaluator: &BuiltinEvaluator, object: &GraspObject, seed: u64) -> Option<PoseSets> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let demos = match demonstrate(evaluator, object, &DemonstrationOptions::default(), &mut rng) {
        Ok(demos) => demos,
        Err(error) => {
            eprintln!("no poses: the demonstration search failed: {error}");
            return None;
        }
    };
    let mixed = poses_around(&demos, 256, &mut rng);
    let mut sets = PoseSets {
        mixed: mixed.clone(),
        collision: Vec::new(),
        no_contact: Vec::new(),
        with_contacts: Vec::new(),
        contacts: Vec::new(),
    };
    for pose in mixed {
        let result = evaluator.evaluate(&pose).expect("evaluation");
        match result.status {
            GraspStatus::Collision => sets.collision.push(pose),
            GraspStatus::NoContact if result.contacts.is_empty() => sets.no_contact.push(pose),
            _ => {
                sets.with_contacts.push(pose);
                sets.contacts.push(result.contacts);
            }
        }
    }
    eprintln!(
        "{} poses: {} collision, {} no contact, {} with contacts ({} valid)",
        sets.mixed.len(),
        sets.collision.len(),
        sets.no_contact.len(),
        sets.with_contacts.len(),
        sets.with_contacts
            .iter()
            .filter(|p| evaluator.evaluate(p).unwrap().status == GraspStatus::Valid)
            .count()
    );
    Some(sets)
}

fn bench_pair(c: &mut Criterion, name: &str, evaluator: BuiltinEvaluator, object: Arc<GraspObject>) {
    let Some(sets) = pose_sets(&evaluator, &object, 5) else {
        return;
    };
    let mut group = c.benchmark_group(format!("evaluate/{name}"));
    group.sample_size(20);
    for (set, poses) in [
        ("mixed", &sets.mixed),
        ("collision", &sets.collision),
        ("no_contact", &sets.no_contact),
        ("with_contacts", &sets.with_contacts),
    ] {
        if poses.is_empty() {
            continue;
        }
        group.throughput(Throughput::Elements(poses.len() as u64));
        group.bench_function(BenchmarkId::from_parameter(set), |b| {
            b.iter(|| {
                poses
                    .iter()
                    .map(|pose| evaluator.evaluate(pose).unwrap().quality)
                    .sum::<f64>()
            })
        });
    }
    if !sets.contacts.is_empty() {
        let params = evaluator.options().gws;
        group.throughput(Throughput::Elements(sets.contacts.len() as u64));
        group.bench_function(BenchmarkId::from_parameter("quality_only"), |b| {
            b.iter(|| {
                sets.contacts
                    .iter()
                    .map(|c| quality::evaluate(c, &params).unwrap().epsilon)
                    .sum::<f64>()
            })
        });
    }
    group.finish();
}

fn real_grippers_on_ycb_pitcher(c: &mut Criterion) {
    let Some(object) = ycb_pitcher() else {
        eprintln!("skipping the real grippers: ../shared/data not found");
        return;
    };
    for name in REAL_GRIPPERS {
        let gripper = real_gripper(name).expect("the gripper loads");
        let evaluator = BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default()).unwrap();
        bench_pair(c, &format!("{name}_ycb_pitcher"), evaluator, object.clone());
    }
}

fn bundled_gripper_on_bundled_pitcher(c: &mut Criterion) {
    let gripper = graspmc::assets::parallel_jaw_gripper().expect("the bundled gripper loads");
    let object = Arc::new(
        GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default())
            .expect("the pitcher builds"),
    );
    let evaluator =
        BuiltinEvaluator::new(Arc::new(gripper), object.clone(), BuiltinOptions::default()).unwrap();
    bench_pair(c, "bundled_pitcher", evaluator, object);
}

criterion_group!(
    benches,
    bundled_gripper_on_bundled_pitcher,
    real_grippers_on_ycb_pitcher
);
criterion_main!(benches);

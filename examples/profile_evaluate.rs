//! The benchmark's `mixed` poses of one gripper/object pair (benches/evaluate.rs: seed 5, 256
//! poses around the default demonstrations), each evaluated once in
//! [`evaluate_all`], for instruction counts under callgrind, which the machine's load does not
//! change:
//!
//!     valgrind --tool=callgrind --collect-atstart=no --toggle-collect='*evaluate_all*' \
//!         target/ci/examples/profile_evaluate <gripper | bundled> [repeats] [pose file] [result file]
//!
//! Prints the verdict counts and, outside callgrind, the evaluations per second. With a pose
//! file, the poses are read from it when it exists and written to it otherwise (one pose per
//! line: position, then orientation w x y z), which spares callgrind the demonstration search.
//! With a result file, each pose's verdict, ε and joint values are written to it, one pose per
//! line, to compare two builds' results pose by pose (`diff`).

use std::sync::Arc;
use std::time::Instant;

use graspmc::evaluate::{
    BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, GraspEvaluator, demonstrate,
};
use graspmc::object::{GraspObject, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/real_grippers.rs"]
#[allow(dead_code)] // each user takes the part it needs
mod real_grippers;
use real_grippers::{poses_around, real_gripper, ycb_pitcher};

/// Every pose evaluated once, `repeats` times over; the verdict counts (V/C/N/F).
#[inline(never)]
fn evaluate_all(evaluator: &BuiltinEvaluator, poses: &[Pose], repeats: usize) -> [usize; 4] {
    let mut counts = [0; 4];
    for _ in 0..repeats {
        for pose in poses {
            let status = evaluator.evaluate(pose).expect("evaluation").status;
            counts[real_grippers::verdict_index(status)] += 1;
        }
    }
    counts
}

fn main() {
    let mut arguments = std::env::args().skip(1);
    let name = arguments.next().unwrap_or_else(|| "bundled".into());
    let repeats: usize = arguments
        .next()
        .map(|text| text.parse().expect("the repeat count is a whole number"))
        .unwrap_or(1);
    let (gripper, object) = if name == "bundled" {
        let gripper = graspmc::assets::parallel_jaw_gripper().expect("the bundled gripper loads");
        let object = GraspObject::from_mesh(graspmc::assets::pitcher(), &ObjectOptions::default())
            .expect("the pitcher builds");
        (Arc::new(gripper), Arc::new(object))
    } else {
        (
            real_gripper(&name).expect("../shared/data not found"),
            ycb_pitcher().expect("../shared/data not found"),
        )
    };
    let evaluator = BuiltinEvaluator::new(gripper, object.clone(), BuiltinOptions::default()).unwrap();
    let pose_file = arguments.next().map(std::path::PathBuf::from);
    let poses = match pose_file.as_ref().filter(|path| path.is_file()) {
        Some(path) => std::fs::read_to_string(path)
            .expect("the pose file reads")
            .lines()
            .map(|line| {
                let v: Vec<f64> = line
                    .split_whitespace()
                    .map(|word| word.parse().expect("a number"))
                    .collect();
                let orientation = Quaternion::new(v[3], v[4], v[5], v[6]);
                Pose::new(
                    Vector3::new(v[0], v[1], v[2]),
                    UnitQuaternion::new_unchecked(orientation),
                )
            })
            .collect(),
        None => {
            let mut rng = ChaCha8Rng::seed_from_u64(5);
            let demos = demonstrate(&evaluator, &object, &DemonstrationOptions::default(), &mut rng)
                .expect("demonstrations");
            let poses = poses_around(&demos, 256, &mut rng);
            if let Some(path) = &pose_file {
                let text: String = poses
                    .iter()
                    .map(|pose| {
                        let [x, y, z] = pose.position_array();
                        let [w, i, j, k] = pose.orientation_wxyz();
                        format!("{x:?} {y:?} {z:?} {w:?} {i:?} {j:?} {k:?}\n")
                    })
                    .collect();
                std::fs::write(path, text).expect("the pose file writes");
            }
            poses
        }
    };
    let result_file = arguments.next();
    let started = Instant::now();
    let counts = evaluate_all(&evaluator, &poses, repeats);
    let seconds = started.elapsed().as_secs_f64();
    if let Some(path) = result_file {
        let text: String = poses
            .iter()
            .map(|pose| {
                let result = evaluator.evaluate(pose).expect("evaluation");
                format!(
                    "{:?} {:?} {:?}\n",
                    result.status, result.quality, result.joint_values
                )
            })
            .collect();
        std::fs::write(path, text).expect("the result file writes");
    }
    println!(
        "{name}: V/C/N/F {counts:?}, {:.0} evaluations/s",
        (repeats * poses.len()) as f64 / seconds
    );
}

//! How often the fast evaluation (link meshes as convex hulls or convex decompositions) and the
//! exact-mesh evaluation (`BuiltinOptions::exact_link_meshes`) agree, on the real grippers of
//! ../shared/data with the YCB pitcher: seeded poses around demonstrations (as the learner
//! proposes them), the verdicts of both side by side, and ε where both are valid.
//!
//! `cargo run --profile ci --example fast_vs_exact -- [poses per pair, default 10000] [gripper ...]`

use std::sync::Arc;

use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions, DemonstrationOptions, demonstrate};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

#[path = "../tests/common/real_grippers.rs"]
#[allow(dead_code)] // each user takes the part it needs
mod real_grippers;
use real_grippers::{REAL_GRIPPERS, compare, poses_around, real_gripper, ycb_pitcher};

fn main() {
    let mut arguments = std::env::args().skip(1);
    let count: usize = arguments
        .next()
        .map(|text| text.parse().expect("the pose count is a whole number"))
        .unwrap_or(10_000);
    let chosen: Vec<String> = arguments.collect();
    let Some(object) = ycb_pitcher() else {
        eprintln!("../shared/data not found");
        return;
    };
    println!(
        "| gripper × YCB pitcher | poses | same verdict | fast V/C/N/F | exact V/C/N/F | both valid | ε within 1e-6 | ε within 5 % | median Δε/ε | fast ms/eval | exact ms/eval |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for name in REAL_GRIPPERS {
        if !chosen.is_empty() && !chosen.iter().any(|c| c == name) {
            continue;
        }
        let gripper = real_gripper(name).expect("the gripper loads");
        let fast = BuiltinEvaluator::new(gripper.clone(), object.clone(), BuiltinOptions::default()).unwrap();
        let exact_options = BuiltinOptions {
            exact_link_meshes: true,
            ..BuiltinOptions::default()
        };
        let exact = BuiltinEvaluator::new(gripper.clone(), Arc::clone(&object), exact_options).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let demos =
            demonstrate(&fast, &object, &DemonstrationOptions::default(), &mut rng).expect("demonstrations");
        let poses = poses_around(&demos, count, &mut rng);
        let agreement = compare(&fast, &exact, &poses);
        let totals = |by_fast: bool| {
            (0..4)
                .map(|k| {
                    let total: usize = (0..4)
                        .map(|j| {
                            if by_fast {
                                agreement.confusion[k][j]
                            } else {
                                agreement.confusion[j][k]
                            }
                        })
                        .sum();
                    total.to_string()
                })
                .collect::<Vec<_>>()
                .join("/")
        };
        let percent = |part: usize, whole: usize| 100.0 * part as f64 / whole.max(1) as f64;
        println!(
            "| {name} | {} | {:.1} % | {} | {} | {} | {:.1} % | {:.1} % | {:.2e} | {:.3} | {:.3} |",
            agreement.poses,
            100.0 * agreement.verdict_agreement(),
            totals(true),
            totals(false),
            agreement.both_valid,
            percent(agreement.epsilon_within_1e6, agreement.both_valid),
            percent(agreement.epsilon_within_5_percent, agreement.both_valid),
            agreement.median_epsilon_difference,
            1e3 * agreement.seconds.0 / agreement.poses as f64,
            1e3 * agreement.seconds.1 / agreement.poses as f64,
        );
    }
}

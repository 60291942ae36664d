//! `graspmc learn`: one learner on one object, from demonstrations in a pose CSV or made on
//! the spot; the learned grasps as CSV and JSON, and a summary.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::Args;
use graspmc::evaluate::GraspEvaluator;
use graspmc::learner::{
    DEFAULT_ITERATIONS, FoundGrasp, LearnedGrasp, Learner, LearnerError, LearnerStats, SearchPhase,
};
use graspmc::pose::Pose;
use serde_json::{Value, json};

use crate::csv::Csv;
use crate::demos::demonstration_seed;
use crate::error::{CliError, CliResult};
use crate::method::{BiasArg, MethodArg, learner_options, make_demonstrations};
use crate::output::write_text;
use crate::pose_csv::{POSE_COLUMNS, pose_fields, read_poses};
use crate::scene::{EvaluatorArgs, GripperArgs, ObjectArgs, evaluator};
use crate::seeds::derive_seed;

/// Learn grasps of an object from demonstrations (Kameleon with darting, or the random walk)
#[derive(Args, Debug)]
pub struct LearnArgs {
    #[command(flatten)]
    gripper: GripperArgs,
    #[command(flatten)]
    evaluator: EvaluatorArgs,
    #[command(flatten)]
    object: ObjectArgs,
    /// Demonstrations as a pose CSV [default: made automatically, as `graspmc demos` does]
    #[arg(long, value_name = "CSV")]
    demos: Option<PathBuf>,
    /// How many demonstrations to make when no --demos file is given
    #[arg(long, default_value_t = 5, conflicts_with = "demos",
          value_parser = clap::value_parser!(u64).range(1..))]
    demo_count: u64,
    /// The local move
    #[arg(long, value_enum, default_value_t = MethodArg::Kameleon)]
    method: MethodArg,
    /// The bias of the rough sketch (Kameleon only)
    #[arg(long, value_enum, default_value_t = BiasArg::Impartial)]
    bias: BiasArg,
    /// c, the kernel's translation weight (the paper sweeps 0 to 0.2)
    #[arg(short = 'c', long = "c", value_name = "C", default_value_t = 0.05)]
    c: f64,
    /// Iterations after burn-in
    #[arg(long, default_value_t = DEFAULT_ITERATIONS)]
    iterations: usize,
    /// Burn-in iterations
    #[arg(long, default_value_t = 100)]
    burn_in: usize,
    /// ω, the dart regions' radius in standard deviations (the paper's 0.7)
    #[arg(long, default_value_t = graspmc::sampler::DEFAULT_DART_RADIUS)]
    dart_radius: f64,
    /// Seed of everything random (demonstrations made here, the sketch, the chain)
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Learned grasps as a pose CSV (columns x..qz, quality, visits, first_iteration)
    #[arg(long, value_name = "PATH", default_value = "grasps.csv")]
    csv: PathBuf,
    /// Every valid grasp the learner evaluated (the sketch's walk, burn-in, the chain's
    /// proposals accepted or not) as a pose CSV (columns x..qz, quality, evaluation, phase)
    /// [default: found.csv in the folder of --csv]
    #[arg(long, value_name = "PATH")]
    found_csv: Option<PathBuf>,
    /// Learned grasps, demonstrations, options and statistics as JSON
    #[arg(long, value_name = "PATH", default_value = "grasps.json")]
    json: PathBuf,
    /// Also write the measured times into the JSON (`sketch_seconds`, `chain_seconds`,
    /// `evaluating_seconds`); without them the same seed writes the same bytes run after run
    /// (on another CPU, see the README). They are printed either way.
    #[arg(long)]
    timings: bool,
}

/// The learner error as a command error: an option out of range is a usage error.
pub fn learner_error(error: LearnerError, context: &str) -> CliError {
    match error {
        LearnerError::InvalidOption(_) => CliError::Usage(error.to_string()),
        other => CliError::failure(format!("{context}: {other}")),
    }
}

/// Runs `graspmc learn`.
pub fn run(args: &LearnArgs) -> CliResult<()> {
    let gripper = args.gripper.load()?;
    let object = args.object.load()?;
    let evaluator = evaluator(&gripper, &object, &args.evaluator)?;
    let demonstrations: Vec<Pose> = match &args.demos {
        Some(path) => read_poses(path)?,
        None => {
            let bar = crate::progress::bar(0, "demonstrating");
            let made = make_demonstrations(
                evaluator.as_ref(),
                &object.object,
                &object.label,
                args.demo_count as usize,
                demonstration_seed(args.seed),
                |progress| crate::progress::show_demonstrations(&bar, progress),
            );
            bar.finish_and_clear();
            made?.iter().map(|d| d.pose).collect()
        }
    };
    let options = graspmc::learner::LearnerOptions {
        dart_radius: args.dart_radius,
        ..learner_options(
            args.method,
            args.bias.bias(),
            args.c,
            args.burn_in,
            derive_seed(args.seed, &[2]),
            derive_seed(args.seed, &[1]),
        )
    };
    let bar = crate::progress::bar(options.sketch.size as u64, "rough sketch");
    let learner = Learner::with_progress(
        Arc::clone(&evaluator) as Arc<dyn GraspEvaluator>,
        &demonstrations,
        &options,
        None,
        |progress| crate::progress::show_sketch(&bar, progress),
    );
    bar.finish_and_clear();
    let mut learner = learner.map_err(|e| learner_error(e, &object.label))?;
    let bar = crate::progress::bar((args.burn_in + args.iterations) as u64, "learning");
    let ran = learner.run(args.iterations, |progress| {
        bar.set_length(progress.burn_in + progress.samples_planned);
        bar.set_position(progress.burn_in_done + progress.samples_done);
        bar.set_message(format!("{} grasps", progress.distinct_grasps));
        ControlFlow::Continue(())
    });
    bar.finish_and_clear();
    ran.map_err(|e| learner_error(e, &object.label))?;

    let stats = learner.stats();
    write_text(&args.csv, &grasps_csv(learner.grasps()))?;
    let found_path = args
        .found_csv
        .clone()
        .unwrap_or_else(|| args.csv.with_file_name("found.csv"));
    write_text(&found_path, &found_csv(learner.found()))?;
    let document = json!({
        "gripper": gripper.label,
        "object": object.label,
        "options": {
            "method": args.method.name(),
            "bias": (args.method == MethodArg::Kameleon)
                .then(|| options.sketch.bias.name()),
            "c": args.c,
            "kernel_length_unit": options.kernel_length_unit,
            "burn_in": args.burn_in,
            "iterations": args.iterations,
            "seed": args.seed,
        },
        "demonstrations": demonstrations.iter().map(pose_json).collect::<Vec<_>>(),
        "stats": stats_json(&stats, args.timings),
        "grasps": learner.grasps().iter().map(|g| json!({
            "pose": pose_json(&g.pose),
            "quality": g.quality,
            "visits": g.visits,
            "first_iteration": g.first_iteration,
        })).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&document).expect("the document is plain JSON");
    write_text(&args.json, &(text + "\n"))?;
    print_summary(&object.label, args, &stats, &found_path);
    Ok(())
}

/// The learned grasps as a pose CSV.
pub fn grasps_csv(grasps: &[LearnedGrasp]) -> String {
    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["quality", "visits", "first_iteration"]);
    let mut csv = Csv::new(&header);
    for grasp in grasps {
        let mut fields = pose_fields(&grasp.pose);
        fields.extend([
            grasp.quality.to_string(),
            grasp.visits.to_string(),
            grasp.first_iteration.to_string(),
        ]);
        csv.row(fields);
    }
    csv.into_string()
}

/// The name of a search phase in the found grasps' CSV.
pub fn phase_name(phase: SearchPhase) -> &'static str {
    match phase {
        SearchPhase::Sketch => "sketch",
        SearchPhase::BurnIn => "burn_in",
        SearchPhase::Sampling => "sampling",
        SearchPhase::Exploration => "exploration",
    }
}

/// The found grasps as a pose CSV.
pub fn found_csv(found: &[FoundGrasp]) -> String {
    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["quality", "evaluation", "phase"]);
    let mut csv = Csv::new(&header);
    for grasp in found {
        let mut fields = pose_fields(&grasp.pose);
        fields.extend([
            grasp.quality.to_string(),
            grasp.evaluation.to_string(),
            phase_name(grasp.phase).to_owned(),
        ]);
        csv.row(fields);
    }
    csv.into_string()
}

/// `{"position": [x, y, z], "orientation": [w, x, y, z]}`.
fn pose_json(pose: &Pose) -> Value {
    json!({ "position": pose.position_array(), "orientation": pose.orientation_wxyz() })
}

/// `accepted / proposed`, NaN when nothing was proposed.
pub fn rate(accepted: u64, proposed: u64) -> f64 {
    if proposed == 0 {
        f64::NAN
    } else {
        accepted as f64 / proposed as f64
    }
}

/// A finite number, or JSON `null` (NaN has no JSON form).
fn number(value: f64) -> Value {
    if value.is_finite() {
        json!(value)
    } else {
        Value::Null
    }
}

/// The statistics as JSON, with the measured times when `timings`.
fn stats_json(stats: &LearnerStats, timings: bool) -> Value {
    let sampling = stats.sampler.sampling;
    let mut value = json!({
        "distinct_grasps": stats.distinct_grasps,
        "found_grasps": stats.found_grasps,
        "evaluations_spent": stats.evaluations_spent,
        "demonstration_evaluations": stats.demonstration_evaluations,
        "grasp_spread_m2": stats.grasp_spread,
        "valid_demonstrations": stats.valid_demonstrations,
        "local_proposals": sampling.local_proposals,
        "local_accepted": sampling.local_accepted,
        "local_acceptance": number(rate(sampling.local_accepted, sampling.local_proposals)),
        "darts_attempted": sampling.darts_attempted,
        "darts_accepted": sampling.darts_accepted,
        "darts_outside_regions": sampling.darts_outside_regions,
        "evaluations": stats.evaluations.total(),
        "valid_evaluations": stats.evaluations.valid,
        "sketch_points": stats.sketch_points,
        "sketch_valid": stats.sketch_valid,
        "sketch_evaluations": stats.sketch_evaluations.total(),
        "kernel_width": number(stats.kernel_width),
        "scale": number(stats.scale),
    });
    if timings {
        value["sketch_seconds"] = json!(stats.sketch_elapsed.as_secs_f64());
        value["chain_seconds"] = json!(stats.elapsed.as_secs_f64());
        value["evaluating_seconds"] = json!(stats.evaluating_time.as_secs_f64());
    }
    value
}

fn print_summary(object: &str, args: &LearnArgs, stats: &LearnerStats, found: &Path) {
    let sampling = stats.sampler.sampling;
    let method = match args.method {
        MethodArg::Kameleon => format!("Kameleon, {} bias", args.bias.bias().name()),
        MethodArg::RandomWalk => "random walk".to_owned(),
        MethodArg::Default => "graspmc's default learner".to_owned(),
    };
    println!(
        "{object} ({method}, c = {}): {} distinct valid grasps in {} iterations (spread {:.2} cm²)",
        args.c,
        stats.distinct_grasps,
        args.iterations,
        stats.grasp_spread * 1e4
    );
    println!(
        "  {} of the demonstrations valid; local moves {}/{} accepted, darts {}/{} accepted \
         ({} from outside every region)",
        stats.valid_demonstrations,
        sampling.local_accepted,
        sampling.local_proposals,
        sampling.darts_accepted,
        sampling.darts_attempted,
        sampling.darts_outside_regions
    );
    println!(
        "  {} evaluations in {:.2} s (sketch: {} evaluations in {:.2} s)",
        stats.evaluations.total(),
        stats.elapsed.as_secs_f64(),
        stats.sketch_evaluations.total(),
        stats.sketch_elapsed.as_secs_f64()
    );
    println!(
        "  everything counted: {} valid grasps found in {} evaluations spent (sketch, chains and exploration; \
         the demonstrations' {} apart)",
        stats.found_grasps, stats.evaluations_spent, stats.demonstration_evaluations
    );
    println!(
        "  written: {}, {} and {}",
        args.csv.display(),
        found.display(),
        args.json.display()
    );
}

//! `graspmc demos`: demonstrations made in simulation, as a pose CSV.

use std::path::PathBuf;

use clap::Args;

use crate::csv::Csv;
use crate::error::CliResult;
use crate::method::make_demonstrations;
use crate::output::write_text;
use crate::pose_csv::{POSE_COLUMNS, pose_fields};
use crate::scene::{EvaluatorArgs, GripperArgs, ObjectArgs, evaluator};
use crate::seeds::derive_seed;

/// Make demonstrations: from surface points spread over the object, the best valid grasp over a
/// grid of approach directions, rolls and depths (the paper's simulated demonstrations),
/// searching on until enough are found or the surface is exhausted
#[derive(Args, Debug)]
pub struct DemosArgs {
    #[command(flatten)]
    gripper: GripperArgs,
    #[command(flatten)]
    evaluator: EvaluatorArgs,
    #[command(flatten)]
    object: ObjectArgs,
    /// How many demonstrations
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..))]
    count: u64,
    /// Seed of the surface points drawn
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The pose CSV to write (columns x..qz, quality, surface_x, surface_y, surface_z)
    #[arg(short, long, value_name = "CSV", default_value = "demonstrations.csv")]
    output: PathBuf,
}

/// The seed [`make_demonstrations`] gets from the command's `--seed` (shared with `learn`, so
/// `learn --seed S` without `--demos` uses the demonstrations `demos --seed S` writes).
pub fn demonstration_seed(seed: u64) -> u64 {
    derive_seed(seed, &[0])
}

/// Runs `graspmc demos`.
pub fn run(args: &DemosArgs) -> CliResult<()> {
    let gripper = args.gripper.load()?;
    let object = args.object.load()?;
    let evaluator = evaluator(&gripper, &object, &args.evaluator)?;
    let bar = crate::progress::bar(0, "demonstrating");
    let demonstrations = make_demonstrations(
        evaluator.as_ref(),
        &object.object,
        &object.label,
        args.count as usize,
        demonstration_seed(args.seed),
        |progress| crate::progress::show_demonstrations(&bar, progress),
    );
    bar.finish_and_clear();
    let demonstrations = demonstrations?;
    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["quality", "surface_x", "surface_y", "surface_z"]);
    let mut csv = Csv::new(&header);
    for demonstration in &demonstrations {
        let mut fields = pose_fields(&demonstration.pose);
        fields.push(demonstration.quality.to_string());
        fields.extend(demonstration.surface_point.iter().map(f64::to_string));
        csv.row(fields);
    }
    write_text(&args.output, &csv.into_string())?;
    println!(
        "{} demonstrations of {} with the {} (qualities {}) written to {}",
        demonstrations.len(),
        object.label,
        gripper.label,
        demonstrations
            .iter()
            .map(|d| format!("{:.4}", d.quality))
            .collect::<Vec<_>>()
            .join(", "),
        args.output.display()
    );
    Ok(())
}

//! `graspmc evaluate`: the verdict and quality of every pose of a pose CSV.

use std::path::PathBuf;

use clap::Args;
use graspmc::evaluate::{GraspEvaluator, GraspStatus};

use crate::csv::Csv;
use crate::error::{CliError, CliResult};
use crate::method::status_name;
use crate::output::write_text;
use crate::parallel::{map_jobs, thread_count};
use crate::pose_csv::{POSE_COLUMNS, pose_fields, read_poses};
use crate::scene::{EvaluatorArgs, GripperArgs, ObjectArgs, evaluator};

/// Evaluate grasps: close the gripper at each pose of a pose CSV and compute the grasp
/// wrench space quality ε
#[derive(Args, Debug)]
pub struct EvaluateArgs {
    /// The pose CSV to evaluate (header x,y,z,qw,qx,qy,qz; more columns are ignored)
    #[arg(value_name = "POSES")]
    poses: PathBuf,
    #[command(flatten)]
    gripper: GripperArgs,
    #[command(flatten)]
    evaluator: EvaluatorArgs,
    #[command(flatten)]
    object: ObjectArgs,
    /// The CSV to write (columns x..qz, status, quality, contacts)
    #[arg(short, long, value_name = "CSV", default_value = "evaluations.csv")]
    output: PathBuf,
    /// Threads evaluating [default: all cores]
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
}

/// Runs `graspmc evaluate`.
pub fn run(args: &EvaluateArgs) -> CliResult<()> {
    let poses = read_poses(&args.poses)?;
    let gripper = args.gripper.load()?;
    let object = args.object.load()?;
    let evaluator = evaluator(&gripper, &object, &args.evaluator)?;
    let bar = crate::progress::bar(poses.len() as u64, "evaluating");
    let evaluations = map_jobs(
        &poses,
        thread_count(args.threads.map(|t| t as usize)),
        |pose| evaluator.evaluate(pose),
        || bar.inc(1),
    );
    bar.finish_and_clear();
    let evaluations = evaluations.map_err(|e| CliError::failure(format!("evaluating: {e}")))?;
    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["status", "quality", "contacts"]);
    let mut csv = Csv::new(&header);
    for (pose, evaluation) in poses.iter().zip(&evaluations) {
        let mut fields = pose_fields(pose);
        fields.push(status_name(evaluation.status).to_owned());
        fields.push(evaluation.quality.to_string());
        fields.push(evaluation.contacts.len().to_string());
        csv.row(fields);
    }
    write_text(&args.output, &csv.into_string())?;
    let count = |status| evaluations.iter().filter(|e| e.status == status).count();
    println!(
        "{} poses on {}: {} valid, {} collision, {} no contact, {} no force closure; written to {}",
        poses.len(),
        object.label,
        count(GraspStatus::Valid),
        count(GraspStatus::Collision),
        count(GraspStatus::NoContact),
        count(GraspStatus::NoForceClosure),
        args.output.display()
    );
    Ok(())
}

//! `graspmc`: learn grasps from demonstrations on the command line, evaluate and demonstrate
//! grasps, inspect grippers and objects, make reference grasp sets, run the experiments, and
//! make grasp datasets (through the Python package).
//!
//! A thin layer over the library: each subcommand is one module that parses its arguments,
//! calls the library and writes what it returns. Poses go in and out as the pose CSV of
//! [`pose_csv`].

mod csv;
mod dataset;
mod demos;
mod error;
mod evaluate;
mod experiment;
mod inspect;
mod learn;
mod method;
mod output;
mod parallel;
mod pose_csv;
mod progress;
mod reference;
mod scene;
mod seeds;

use clap::{Parser, Subcommand};

use crate::error::CliError;

/// Learns robot grasps from a handful of demonstrations by MCMC (Zech & Piater, "Grasp
/// Learning by Sampling from Demonstration").
///
/// Poses are CSV files with the header x,y,z,qw,qx,qy,qz (more columns may follow): the gripper
/// frame in the object frame, metres, unit quaternion w,x,y,z. Without file arguments every
/// command uses the bundled parallel-jaw gripper and the bundled objects.
#[derive(Parser, Debug)]
#[command(name = "graspmc", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    Learn(learn::LearnArgs),
    Evaluate(evaluate::EvaluateArgs),
    Demos(demos::DemosArgs),
    Experiment(experiment::ExperimentArgs),
    Inspect(inspect::InspectArgs),
    Reference(reference::ReferenceArgs),
    Dataset(dataset::DatasetArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Learn(args) => learn::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Demos(args) => demos::run(&args),
        Command::Experiment(args) => experiment::run(&args),
        Command::Inspect(args) => inspect::run(&args),
        Command::Reference(args) => reference::run(&args),
        Command::Dataset(args) => dataset::run(&args),
    };
    if let Err(error) = result {
        let kind = match error {
            CliError::Usage(_) => "usage error",
            CliError::Failure(_) => "error",
        };
        eprintln!("graspmc: {kind}: {error}");
        std::process::exit(error.exit_code());
    }
}

//! `graspmc dataset`: grasp datasets over a folder of meshes and one or more grippers, made by
//! the Python package's `graspmc.dataset` (docs/design.md, "The Python layer"), which this
//! command runs: the files are HDF5 and the cluster is Ray, both Python's.

use std::ffi::OsString;
use std::process::Command;

use clap::Args;

use crate::error::{CliError, CliResult};

/// The environment variable naming the Python interpreter to run (default `python3`).
const PYTHON_VARIABLE: &str = "GRASPMC_PYTHON";

/// Make a grasp dataset over a folder of meshes and one or more grippers: one HDF5 file per
/// (mesh, gripper) pair, locally on every core or on a Ray cluster (--ray), resumable. Runs the
/// Python package's graspmc.dataset (`pip install .` from the repository) with the Python of
/// $GRASPMC_PYTHON, else python3, and passes it every argument: `graspmc dataset --help`
/// lists them.
#[derive(Args, Debug)]
#[command(disable_help_flag = true)]
pub struct DatasetArgs {
    /// The arguments of graspmc.dataset (MESHES --gripper URDF --out DIR ...)
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, num_args = 0..)]
    arguments: Vec<OsString>,
}

/// Runs `python -m graspmc.dataset` with the arguments; its exit code 2 (a usage error) is
/// this command's too.
pub fn run(args: &DatasetArgs) -> CliResult<()> {
    let python = std::env::var_os(PYTHON_VARIABLE).unwrap_or_else(|| "python3".into());
    let shown = python.to_string_lossy().into_owned();
    let needs = format!(
        "graspmc dataset needs Python 3.9 or later with the graspmc package (`pip install .` from \
         the repository); set {PYTHON_VARIABLE} to that Python"
    );
    let check = Command::new(&python)
        .args(["-c", "import graspmc.dataset"])
        .output()
        .map_err(|error| CliError::failure(format!("could not run `{shown}`: {error}. {needs}")))?;
    if !check.status.success() {
        let said = String::from_utf8_lossy(&check.stderr);
        let last = said.lines().last().unwrap_or("no message").trim();
        return Err(CliError::failure(format!(
            "`{shown}` cannot import graspmc.dataset ({last}). {needs}"
        )));
    }
    let status = Command::new(&python)
        .args(["-m", "graspmc.dataset"])
        .args(&args.arguments)
        .status()
        .map_err(|error| CliError::failure(format!("could not run `{shown}`: {error}")))?;
    match status.code() {
        Some(0) => Ok(()),
        Some(2) => Err(CliError::Usage(
            "graspmc.dataset refused its arguments (above)".into(),
        )),
        _ => Err(CliError::failure(format!(
            "graspmc.dataset failed ({status}; its message is above)"
        ))),
    }
}

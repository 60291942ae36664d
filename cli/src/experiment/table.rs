//! The paper's Table 2: per object and method, the mean ± standard deviation of the distinct
//! valid grasps over the runs (Kameleon: one run per value of c; the random walk: one run per
//! seed).

use std::path::Path;

use super::{Arm, Study, Timing};
use crate::csv::Csv;
use crate::error::CliResult;
use crate::output::write_text;

/// One cell of the table.
pub struct Cell {
    /// Index into [`Study::objects`].
    pub object: usize,
    /// The method.
    pub arm: Arm,
    /// Runs summarised.
    pub runs: usize,
    /// Mean distinct valid grasps.
    pub mean: f64,
    /// Their sample standard deviation (0 for a single run).
    pub std: f64,
    /// The fewest grasps of a run.
    pub min: u64,
    /// The most grasps of a run.
    pub max: u64,
    /// The mean spread of the learned grasps (m²).
    pub mean_spread: f64,
}

/// The table's cells, per object and method.
pub struct Table {
    /// Per object, the random walk (when run) then each bias.
    pub cells: Vec<Cell>,
}

impl Table {
    /// The table of `study`.
    pub fn of(study: &Study) -> Table {
        let arms: Vec<Arm> = std::iter::once(Arm::RandomWalk)
            .chain(study.biases.iter().map(|&b| Arm::Kameleon(b)))
            .collect();
        let mut cells = Vec::new();
        for object in 0..study.objects.len() {
            for &arm in &arms {
                let runs: Vec<_> = study
                    .runs
                    .iter()
                    .filter(|r| r.object == object && r.arm == arm)
                    .collect();
                if runs.is_empty() {
                    continue;
                }
                let grasps: Vec<f64> = runs.iter().map(|r| r.stats.distinct_grasps as f64).collect();
                let n = grasps.len() as f64;
                let mean = grasps.iter().sum::<f64>() / n;
                let std = if grasps.len() > 1 {
                    (grasps.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
                } else {
                    0.0
                };
                cells.push(Cell {
                    object,
                    arm,
                    runs: runs.len(),
                    mean,
                    std,
                    min: runs.iter().map(|r| r.stats.distinct_grasps).min().unwrap_or(0),
                    max: runs.iter().map(|r| r.stats.distinct_grasps).max().unwrap_or(0),
                    mean_spread: runs.iter().map(|r| r.stats.grasp_spread).sum::<f64>() / n,
                });
            }
        }
        Table { cells }
    }

    /// The table in Markdown: a row per method, a column per object, "mean ± std (runs)".
    pub fn markdown(&self, study: &Study) -> String {
        let mut arms: Vec<Arm> = Vec::new();
        for cell in &self.cells {
            if !arms.contains(&cell.arm) {
                arms.push(cell.arm);
            }
        }
        let mut text = String::from("| method |");
        for object in &study.objects {
            text += &format!(" {} |", object.name);
        }
        text += "\n|---|";
        text += &"---|".repeat(study.objects.len());
        text += "\n";
        for arm in arms {
            text += &format!("| {} |", arm_label(arm));
            for object in 0..study.objects.len() {
                match self.cells.iter().find(|c| c.object == object && c.arm == arm) {
                    Some(cell) => text += &format!(" {:.1} ± {:.1} ({}) |", cell.mean, cell.std, cell.runs),
                    None => text += " – |",
                }
            }
            text += "\n";
        }
        text
    }
}

/// The method as the table names it.
fn arm_label(arm: Arm) -> String {
    match arm {
        Arm::RandomWalk => "random walk (seeds)".to_owned(),
        Arm::Kameleon(bias) => format!("Kameleon + darting, {} (c sweep)", bias.name()),
    }
}

/// Where the time went, in words.
pub fn timing_text(timing: &Timing) -> String {
    let mut text = format!(
        "wall time {:.1} s on {} thread(s):",
        timing.total(),
        timing.threads
    );
    for (phase, name) in Timing::PHASES.iter().enumerate() {
        text += &format!(" {name} {:.1} s", timing.wall[phase]);
        if let Some(work) = timing.work.get(phase) {
            text += &format!(" ({work:.1} s of work)");
        }
        text += if phase + 1 < Timing::PHASES.len() { ";" } else { "" };
    }
    text
}

/// Writes `table.csv` and `table.md` (the table, what it summarises, and the wall time when
/// `timings`).
pub fn write(out: &Path, study: &Study, table: &Table, timings: bool) -> CliResult<()> {
    let mut csv = Csv::new(&[
        "object",
        "method",
        "runs",
        "mean_grasps",
        "std_grasps",
        "min_grasps",
        "max_grasps",
        "mean_spread_m2",
    ]);
    for cell in &table.cells {
        csv.row([
            study.objects[cell.object].name.to_owned(),
            cell.arm.name().to_owned(),
            cell.runs.to_string(),
            cell.mean.to_string(),
            cell.std.to_string(),
            cell.min.to_string(),
            cell.max.to_string(),
            cell.mean_spread.to_string(),
        ]);
    }
    write_text(&out.join("table.csv"), &csv.into_string())?;
    let c_values = &study.c_values;
    let markdown = format!(
        "# Distinct valid grasps learned (Table 2)\n\n{}\nMean ± sample standard deviation of the \
         distinct valid grasps of the post-burn-in chain, with the number of runs in brackets. \
         Kameleon + darting: one run per value of c ({} values, {} to {}), all sharing the \
         (object, bias) rough sketch. Random walk: one run per seed (it has no c).\n{}",
        table.markdown(study),
        c_values.len(),
        c_values.iter().cloned().fold(f64::INFINITY, f64::min),
        c_values.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        if timings {
            format!("\n{}\n", timing_text(&study.timing))
        } else {
            String::new()
        }
    );
    write_text(&out.join("table.md"), &markdown)
}

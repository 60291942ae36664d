//! The study's CSV files: every run, every learned grasp, the demonstrations.

use std::path::Path;

use super::Study;
use crate::csv::Csv;
use crate::error::CliResult;
use crate::learn::rate;
use crate::output::write_text;
use crate::pose_csv::{POSE_COLUMNS, pose_fields};

/// `c` as written: empty for the random walk.
fn c_field(c: f64) -> String {
    if c.is_nan() { String::new() } else { c.to_string() }
}

/// Writes `runs.csv` (with each run's `seconds` when `timings`), `grasps.csv` and
/// `demonstrations.csv` into `out`.
pub fn write_all(out: &Path, study: &Study, timings: bool) -> CliResult<()> {
    let mut header = vec![
        "object",
        "method",
        "c",
        "seed",
        "grasps",
        "spread_m2",
        "local_acceptance",
        "dart_acceptance",
        "darts_attempted",
        "darts_accepted",
        "darts_outside_regions",
        "evaluations",
        "valid_demonstrations",
        "sketch_valid",
    ];
    if timings {
        header.push("seconds");
    }
    let mut runs = Csv::new(&header);
    for run in &study.runs {
        let sampling = run.stats.sampler.sampling;
        let mut fields = vec![
            study.objects[run.object].name.to_owned(),
            run.arm.name().to_owned(),
            c_field(run.c),
            run.seed.to_string(),
            run.stats.distinct_grasps.to_string(),
            run.stats.grasp_spread.to_string(),
            rate(sampling.local_accepted, sampling.local_proposals).to_string(),
            rate(sampling.darts_accepted, sampling.darts_attempted).to_string(),
            sampling.darts_attempted.to_string(),
            sampling.darts_accepted.to_string(),
            sampling.darts_outside_regions.to_string(),
            run.stats.evaluations.total().to_string(),
            run.stats.valid_demonstrations.to_string(),
            run.stats.sketch_valid.to_string(),
        ];
        if timings {
            fields.push(format!("{:.4}", run.seconds));
        }
        runs.row(fields);
    }
    write_text(&out.join("runs.csv"), &runs.into_string())?;

    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["object", "method", "c", "quality", "visits", "first_iteration"]);
    let mut grasps = Csv::new(&header);
    for run in &study.runs {
        for grasp in &run.grasps {
            let mut fields = pose_fields(&grasp.pose);
            fields.extend([
                study.objects[run.object].name.to_owned(),
                run.arm.name().to_owned(),
                c_field(run.c),
                grasp.quality.to_string(),
                grasp.visits.to_string(),
                grasp.first_iteration.to_string(),
            ]);
            grasps.row(fields);
        }
    }
    write_text(&out.join("grasps.csv"), &grasps.into_string())?;

    let mut header: Vec<&str> = POSE_COLUMNS.to_vec();
    header.extend(["object", "quality"]);
    let mut demonstrations = Csv::new(&header);
    for object in &study.objects {
        for demonstration in &object.demonstrations {
            let mut fields = pose_fields(&demonstration.pose);
            fields.extend([object.name.to_owned(), demonstration.quality.to_string()]);
            demonstrations.row(fields);
        }
    }
    write_text(&out.join("demonstrations.csv"), &demonstrations.into_string())
}

//! `graspmc experiment --budget N`: every method the same number of evaluations, everything
//! counted (docs/design.md, "The measures"), measured against a reference grasp set per object.
//!
//! Methods: random grasps near the surface (the floor), the random walk from the
//! demonstrations, Kameleon with darting at the paper's parameters, and graspmc's default
//! learner. Each runs `--seeds` times per object, every seed derived from `--seed`
//! and the run's place in the study.

use std::fmt::Write as _;
use std::ops::ControlFlow;
use std::sync::Arc;
use std::time::Instant;

use graspmc::evaluate::{DemonstrationOptions, GraspEvaluator};
use graspmc::learner::{Bias, FoundGrasp, Learner, LearnerOptions, position_hull_area};
use graspmc::measure::{
    CoverageIndex, CoverageTolerance, GraspSymmetry, ReferenceOptions, random_near_surface,
};
use graspmc::pose::Pose;
use graspmc::sampler::DEFAULT_BURN_IN;
use nalgebra::Vector3;
use plotters::coord::Shift;
use plotters::prelude::*;

use super::figures::{Figure, save, text};
use super::{ExperimentArgs, StudyObject, poses, study_objects};
use crate::csv::Csv;
use crate::error::{CliError, CliResult};
use crate::learn::learner_error;
use crate::method::{MethodArg, learner_options, make_demonstrations};
use crate::output::write_text;
use crate::parallel::{map_jobs, thread_count};
use crate::reference::{current_reference, scene_key};
use crate::scene::evaluator;
use crate::seeds::derive_seed;

/// A method of the budget study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// Random grasps near the surface: no learning
    #[value(name = "random_near_surface")]
    Random,
    /// The random walk from the demonstrations
    #[value(name = "random_walk")]
    RandomWalk,
    /// Kameleon with darting, the paper's parameters (impartial sketch of 1,000, burn-in 100,
    /// c = 0.05, ω = 0.7, P_check = 0.5)
    #[value(name = "kameleon_paper")]
    Kameleon,
    /// graspmc's default learner (`LearnerOptions::default`)
    #[value(name = "default")]
    Default,
}

impl Method {
    const ALL: [Method; 4] = [
        Method::Random,
        Method::RandomWalk,
        Method::Kameleon,
        Method::Default,
    ];

    fn name(self) -> &'static str {
        match self {
            Method::Random => "random_near_surface",
            Method::RandomWalk => "random_walk",
            Method::Kameleon => "kameleon_paper",
            Method::Default => "default",
        }
    }

    fn colour(self) -> RGBColor {
        match self {
            Method::Random => RGBColor(120, 120, 120),
            Method::RandomWalk => RGBColor(255, 127, 14),
            Method::Kameleon => RGBColor(31, 119, 180),
            Method::Default => RGBColor(44, 160, 44),
        }
    }
}

/// Points of the coverage curve, evenly spaced over the budget.
const CURVE_POINTS: usize = 20;

/// One run of the budget study.
struct BudgetRun {
    object: usize,
    method: Method,
    seed: u64,
    evaluations: u64,
    found: usize,
    paper_count: usize,
    coverage: Vec<f64>,
    darts_from_inside: u64,
    darts_accepted: u64,
    regions_visited: usize,
    spread: f64,
}

/// One object of the budget study, with what it is measured against.
struct BudgetObject {
    name: String,
    key: u64,
    object: Arc<graspmc::object::GraspObject>,
    evaluator: Arc<graspmc::evaluate::BuiltinEvaluator>,
    demonstrations: Vec<Pose>,
    reference: CoverageIndex,
}

/// Runs the budget study.
pub fn run(args: &ExperimentArgs, budget: u64) -> CliResult<()> {
    let started = Instant::now();
    let threads = thread_count(args.threads.map(|t| t as usize));
    let gripper = args.gripper.load()?;
    let symmetry = GraspSymmetry::of_gripper(&gripper.gripper);
    let names: Vec<StudyObject> = study_objects(args);
    // In the study's order whatever the order asked for; a method's seeds do not depend on
    // which others run.
    let methods: Vec<Method> = Method::ALL
        .into_iter()
        .filter(|method| args.methods.as_ref().is_none_or(|asked| asked.contains(method)))
        .collect();
    println!(
        "budget study: {} object(s) × {} methods × {} seeds, {budget} evaluations a run \
         (everything counted), references of {} surface points, on {threads} thread(s)",
        names.len(),
        methods.len(),
        args.seeds,
        args.reference_points
    );
    let objects = map_jobs(
        &names,
        threads,
        |&studied| {
            let (object, name, key) = studied.load(args)?;
            let built_in = evaluator(&gripper, &object, &args.evaluator)?;
            let demonstrations = make_demonstrations(
                built_in.as_ref(),
                &object.object,
                &name,
                args.demo_count as usize,
                derive_seed(args.seed, &[key, 0]),
                |_| ControlFlow::Continue(()),
            )?;
            let scene = scene_key(&args.gripper, &gripper, &object, &args.evaluator)?;
            // The objects' references are searched side by side, the threads shared out.
            let options = ReferenceOptions {
                surface_points: args.reference_points as usize,
                threads: (threads / names.len()).max(1),
                ..ReferenceOptions::default()
            };
            let path = args.out.join(format!("reference-{name}.csv"));
            let reference =
                current_reference(&path, built_in.as_ref(), &object.object, &options, &scene, false)?;
            let failed = |e: graspmc::measure::MeasureError| CliError::failure(format!("{name}: {e}"));
            let reference =
                CoverageIndex::new(&reference.poses(), symmetry.clone(), CoverageTolerance::default())
                    .map_err(failed)?;
            let demonstrations = poses(&demonstrations);
            Ok::<_, CliError>(BudgetObject {
                name,
                key,
                object: object.object,
                evaluator: built_in,
                demonstrations,
                reference,
            })
        },
        || {},
    )?;
    let jobs: Vec<(usize, Method, u64)> = (0..objects.len())
        .flat_map(|object| {
            methods
                .iter()
                .flat_map(move |&method| (0..args.seeds).map(move |seed| (object, method, seed)))
        })
        .collect();
    let bar = crate::progress::bar(jobs.len() as u64, "budget runs");
    let runs = map_jobs(
        &jobs,
        threads,
        |&(object, method, seed)| measure_run(args, budget, &objects[object], object, method, seed),
        || bar.inc(1),
    );
    bar.finish_and_clear();
    let runs = runs?;
    let table = table(&objects, &methods, &runs, budget);
    write_text(&args.out.join("budget.md"), &table)?;
    write_text(&args.out.join("budget-runs.csv"), &runs_csv(&objects, &runs))?;
    save(
        &CoverageCurves {
            objects: &objects,
            methods: &methods,
            runs: &runs,
            budget,
        },
        &args.out,
        "coverage",
    )?;
    print!("{table}");
    println!(
        "budget study in {:.1} s; written to {}: budget.md, budget-runs.csv, coverage.png/.svg, reference-<object>.csv",
        started.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}

/// One run of `method` on `studied`, held to `budget` evaluations, measured.
fn measure_run(
    args: &ExperimentArgs,
    budget: u64,
    studied: &BudgetObject,
    object: usize,
    method: Method,
    seed_index: u64,
) -> CliResult<BudgetRun> {
    let method_index = Method::ALL.iter().position(|m| *m == method).unwrap_or(0) as u64;
    let seed = derive_seed(args.seed, &[studied.key, 4, method_index, seed_index]);
    let context = format!("{} {} seed {seed_index}", studied.name, method.name());
    let mut run = BudgetRun {
        object,
        method,
        seed,
        evaluations: 0,
        found: 0,
        paper_count: 0,
        coverage: Vec::new(),
        darts_from_inside: 0,
        darts_accepted: 0,
        regions_visited: 0,
        spread: 0.0,
    };
    let found: Vec<FoundGrasp> = match method {
        Method::Random => {
            let found = random_near_surface(
                studied.evaluator.as_ref(),
                &studied.object,
                &DemonstrationOptions::default(),
                budget,
                seed,
            )
            .map_err(|e| CliError::failure(format!("{context}: {e}")))?;
            run.evaluations = budget;
            found
        }
        Method::RandomWalk | Method::Kameleon | Method::Default => {
            let kind = match method {
                Method::Kameleon => MethodArg::Kameleon,
                Method::Default => MethodArg::Default,
                Method::RandomWalk | Method::Random => MethodArg::RandomWalk,
            };
            // The paper's burn-in for the paper's methods, the default learner's own for it.
            let burn_in = match method {
                Method::Default => LearnerOptions::default().burn_in,
                _ => DEFAULT_BURN_IN,
            };
            let options = learner_options(
                kind,
                Bias::Impartial,
                0.05,
                burn_in,
                seed,
                derive_seed(seed, &[1]),
            );
            let mut learner = Learner::new(
                Arc::clone(&studied.evaluator) as Arc<dyn GraspEvaluator>,
                &studied.demonstrations,
                &options,
                None,
            )
            .map_err(|e| learner_error(e, &context))?;
            learner
                .run_until_spent(budget)
                .map_err(|e| learner_error(e, &context))?;
            let stats = learner.stats();
            let moves = stats.sampler.sampling;
            run.evaluations = stats.evaluations_spent.min(budget);
            run.paper_count = learner.grasps().len();
            run.darts_from_inside = moves.darts_attempted - moves.darts_outside_regions;
            run.darts_accepted = moves.darts_accepted;
            run.regions_visited = regions_visited(
                learner.chain().iter().map(|sample| sample.pose),
                &studied.demonstrations,
                studied.reference.symmetry(),
            );
            // A sketch larger than the budget is cut at it.
            learner
                .found()
                .iter()
                .filter(|g| g.evaluation <= budget)
                .copied()
                .collect()
        }
    };
    run.found = found.len();
    let positions: Vec<Vector3<f64>> = found.iter().map(|g| *g.pose.position()).collect();
    run.spread = position_hull_area(&positions);
    let coverage = studied
        .reference
        .coverage(found.iter().map(|g| (g.pose, g.evaluation)));
    run.coverage = (0..=CURVE_POINTS)
        .map(|k| coverage.fraction_at(budget * k as u64 / CURVE_POINTS as u64))
        .collect();
    Ok(run)
}

/// How many demonstrations' regions the chain `states` visited: each state is in the region of
/// the demonstration nearest to it, by position over 1 cm plus angle over 0.25 rad (the
/// coverage tolerances), the gripper's symmetries respected.
fn regions_visited(
    states: impl Iterator<Item = Pose>,
    demonstrations: &[Pose],
    symmetry: &GraspSymmetry,
) -> usize {
    let tolerance = CoverageTolerance::default();
    let mut visited = vec![false; demonstrations.len()];
    for state in states {
        let distance = |demonstration: &Pose| {
            symmetry
                .transforms()
                .iter()
                .map(|transform| {
                    let seen = state.compose(transform);
                    (seen.position() - demonstration.position()).norm() / tolerance.position
                        + seen.rotation_angle_to(demonstration) / tolerance.angle
                })
                .fold(f64::INFINITY, f64::min)
        };
        let nearest = (0..demonstrations.len())
            .min_by(|&a, &b| distance(&demonstrations[a]).total_cmp(&distance(&demonstrations[b])));
        if let Some(nearest) = nearest {
            visited[nearest] = true;
        }
    }
    visited.iter().filter(|v| **v).count()
}

/// Mean and sample standard deviation.
fn mean_sd(values: &[f64]) -> (f64, f64) {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = if values.len() > 1 {
        (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        0.0
    };
    (mean, sd)
}

/// The table: per object and method of `methods`, mean ± sd over the seeds.
fn table(objects: &[BudgetObject], methods: &[Method], runs: &[BudgetRun], budget: u64) -> String {
    let mut out = format!(
        "| object (reference grasps) | method | runs | coverage at {budget} | found grasps | paper's count | \
         darts accepted / from inside a region | regions visited (of demos) | spread of found (cm²) |\n\
         |---|---|---|---|---|---|---|---|---|\n"
    );
    for (index, object) in objects.iter().enumerate() {
        for &method in methods {
            let mine: Vec<&BudgetRun> = runs
                .iter()
                .filter(|r| r.object == index && r.method == method)
                .collect();
            let stat = |f: &dyn Fn(&BudgetRun) -> f64| {
                let (mean, sd) = mean_sd(&mine.iter().map(|r| f(r)).collect::<Vec<_>>());
                format!("{mean:.1} ± {sd:.1}")
            };
            let (coverage, coverage_sd) =
                mean_sd(&mine.iter().map(|r| r.coverage[CURVE_POINTS]).collect::<Vec<_>>());
            let learner = method != Method::Random;
            let darts: (u64, u64) = mine.iter().fold((0, 0), |(a, i), r| {
                (a + r.darts_accepted, i + r.darts_from_inside)
            });
            let _ = writeln!(
                out,
                "| {} ({}) | {} | {} | {:.1} % ± {:.1} | {} | {} | {} | {} | {} |",
                object.name,
                object.reference.reference().len(),
                method.name(),
                mine.len(),
                100.0 * coverage,
                100.0 * coverage_sd,
                stat(&|r| r.found as f64),
                if learner {
                    stat(&|r| r.paper_count as f64)
                } else {
                    "–".to_owned()
                },
                if method == Method::Kameleon {
                    format!("{} / {}", darts.0, darts.1)
                } else {
                    "–".to_owned()
                },
                if learner {
                    format!(
                        "{} (of {})",
                        stat(&|r| r.regions_visited as f64),
                        object.demonstrations.len()
                    )
                } else {
                    "–".to_owned()
                },
                stat(&|r| r.spread * 1e4),
            );
        }
    }
    out
}

/// Every run, one row.
fn runs_csv(objects: &[BudgetObject], runs: &[BudgetRun]) -> String {
    let mut csv = Csv::new(&[
        "object",
        "method",
        "seed",
        "evaluations",
        "found_grasps",
        "paper_count",
        "coverage",
        "darts_from_inside",
        "darts_accepted",
        "regions_visited",
        "spread_m2",
    ]);
    for run in runs {
        csv.row(vec![
            objects[run.object].name.clone(),
            run.method.name().to_owned(),
            run.seed.to_string(),
            run.evaluations.to_string(),
            run.found.to_string(),
            run.paper_count.to_string(),
            run.coverage[CURVE_POINTS].to_string(),
            run.darts_from_inside.to_string(),
            run.darts_accepted.to_string(),
            run.regions_visited.to_string(),
            run.spread.to_string(),
        ]);
    }
    csv.into_string()
}

/// Coverage against evaluations: a panel per object, the mean curve of each method.
struct CoverageCurves<'a> {
    objects: &'a [BudgetObject],
    methods: &'a [Method],
    runs: &'a [BudgetRun],
    budget: u64,
}

impl Figure for CoverageCurves<'_> {
    fn size(&self) -> (u32, u32) {
        (520 * self.objects.len().max(1) as u32, 440)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(text)?;
        let panels = root.split_evenly((1, self.objects.len().max(1)));
        for (index, panel) in panels.iter().enumerate() {
            let curves: Vec<(Method, Vec<(f64, f64)>)> = self
                .methods
                .iter()
                .map(|&method| {
                    let mine: Vec<&BudgetRun> = self
                        .runs
                        .iter()
                        .filter(|r| r.object == index && r.method == method)
                        .collect();
                    let points = (0..=CURVE_POINTS)
                        .map(|k| {
                            let x = (self.budget * k as u64 / CURVE_POINTS as u64) as f64;
                            let values: Vec<f64> = mine.iter().map(|r| r.coverage[k]).collect();
                            (x, 100.0 * mean_sd(&values).0)
                        })
                        .collect();
                    (method, points)
                })
                .collect();
            let top = curves
                .iter()
                .flat_map(|(_, points)| points.iter().map(|p| p.1))
                .fold(1.0, f64::max);
            let mut chart = ChartBuilder::on(panel)
                .caption(self.objects[index].name.as_str(), ("sans-serif", 22))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(52)
                .build_cartesian_2d(0.0..self.budget as f64, 0.0..top * 1.15)
                .map_err(text)?;
            chart
                .configure_mesh()
                .x_desc("evaluations (everything counted)")
                .y_desc("coverage of the reference (%)")
                .light_line_style(WHITE)
                .draw()
                .map_err(text)?;
            for (method, points) in curves {
                let hue = method.colour();
                chart
                    .draw_series(LineSeries::new(points, hue.stroke_width(2)))
                    .map_err(text)?
                    .label(method.name())
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], hue.stroke_width(2)));
            }
            chart
                .configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperLeft)
                .draw()
                .map_err(text)?;
        }
        Ok(())
    }
}

//! `graspmc experiment`: the paper's Table 2 and Fig. 2 on the bundled pitcher, pan and plate
//! (`--preset paper`, the default), or with `--budget N` the study at an equal budget of
//! evaluations ([`budget`]).
//!
//! Per object: demonstrations ([`demonstrate`](graspmc::evaluate::demonstrate) with the
//! default options, seeded per object); the random-walk baseline (`--rw-runs` runs, each its
//! own seed); and Kameleon with darting for each bias over the sweep of `c`, every learner of
//! one (object, bias) sharing one rough sketch. Every seed is derived from `--seed` and the
//! work's place in the study (object, bias, c or run), never from the order or the thread it
//! runs on, so the results do not depend on `--threads`.

mod budget;
mod figures;
mod files;
mod table;

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use graspmc::assets::OBJECT_NAMES;
use graspmc::evaluate::{BuiltinEvaluator, Demonstration, GraspEvaluator};
use graspmc::learner::{
    Bias, DEFAULT_ITERATIONS, LearnedGrasp, Learner, LearnerOptions, LearnerStats, RoughSketch, SketchOptions,
};
use graspmc::object::GraspObject;
use graspmc::pose::Pose;
use graspmc::sampler::DEFAULT_DART_RADIUS;

use crate::error::{CliError, CliResult};
use crate::learn::learner_error;
use crate::method::{BiasArg, MethodArg, learner_options, make_demonstrations};
use crate::parallel::{map_jobs, thread_count};
use crate::scene::{
    EvaluatorArgs, GripperArgs, LoadedGripper, LoadedObject, ObjectArgs, bundled_object, evaluator,
};
use crate::seeds::derive_seed;

/// The paper's sweep of `c`: 0.005 to 0.1 in steps of 0.005, then 0.11 to 0.2 in steps of 0.01.
pub fn paper_c_values() -> Vec<f64> {
    let fine = (1..=20).map(|k| k as f64 * 0.005);
    let coarse = (11..=20).map(|k| k as f64 * 0.01);
    fine.chain(coarse).collect()
}

/// Run the paper's experiment (Table 2, Fig. 2): demonstrations, the random-walk baseline and
/// Kameleon with darting at three biases over a sweep of c, on the bundled objects
#[derive(Args, Debug)]
pub struct ExperimentArgs {
    #[command(flatten)]
    gripper: GripperArgs,
    #[command(flatten)]
    evaluator: EvaluatorArgs,
    /// Bundled objects to study [default: all of them, unless --mesh is given]
    #[arg(long, value_delimiter = ',', value_parser = OBJECT_NAMES)]
    objects: Option<Vec<String>>,
    /// An object mesh file (STL, OBJ or DAE, in metres) to study as well (repeatable); it is
    /// named by its file stem
    #[arg(long = "mesh", value_name = "FILE")]
    meshes: Vec<PathBuf>,
    /// Biases of the rough sketch to study
    #[arg(long, value_enum, value_delimiter = ',',
          default_values_t = [BiasArg::Impartial, BiasArg::Weak, BiasArg::Strong])]
    biases: Vec<BiasArg>,
    /// Values of c [default: 0.005 to 0.1 in 0.005 steps, then 0.11 to 0.2 in 0.01 steps]
    #[arg(long, value_delimiter = ',', value_name = "C,...")]
    c_values: Option<Vec<f64>>,
    /// Iterations after burn-in of every learner
    #[arg(long, default_value_t = DEFAULT_ITERATIONS)]
    iterations: usize,
    /// Burn-in iterations of every learner
    #[arg(long, default_value_t = 100)]
    burn_in: usize,
    /// ω, the dart regions' radius in standard deviations, for the Kameleon learners (the
    /// paper's 0.7)
    #[arg(long, default_value_t = DEFAULT_DART_RADIUS)]
    dart_radius: f64,
    /// Runs of the random-walk baseline per object, each with its own seed (0: none)
    #[arg(long, default_value_t = 30)]
    rw_runs: usize,
    /// Demonstrations per object
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..))]
    demo_count: u64,
    /// The seed every other seed is derived from
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Threads running jobs in parallel [default: all cores]
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
    /// The folder the table, runs, grasps and figures are written to
    #[arg(long, value_name = "DIR", default_value = "results")]
    out: PathBuf,
    /// Also write the measured times (the `seconds` of every run in runs.csv, the wall time in
    /// table.md); without them the same seed writes the same bytes run after run, whatever the
    /// thread count (on another CPU, see the README). They are printed either way.
    #[arg(long)]
    timings: bool,
    /// The study: `paper`, the paper's Table 2 and Fig. 2 (the default without --budget)
    #[arg(long, value_enum, conflicts_with = "budget")]
    preset: Option<Preset>,
    /// Run the equal-budget study instead: every method N evaluations a run, everything
    /// counted, measured by coverage of a reference grasp set per object
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    budget: Option<u64>,
    /// Runs per method and object in the budget study, each its own seed
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Surface points of each object's reference grasp set in the budget study (stored as
    /// <out>/reference-<object>.csv and reused while its settings hold)
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(1..))]
    reference_points: u64,
    /// Methods of the budget study to run [default: all of them]
    #[arg(long, value_enum, value_delimiter = ',', requires = "budget")]
    methods: Option<Vec<budget::Method>>,
}

/// A study that `--preset` names.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Preset {
    /// The paper's study: Table 2 and Fig. 2 with its parameters.
    Paper,
}

/// A learning method of the study: the baseline or Kameleon at one bias.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arm {
    /// Random-walk Metropolis–Hastings without darting.
    RandomWalk,
    /// Kameleon with darting and a sketch of this bias.
    Kameleon(Bias),
}

impl Arm {
    /// `random_walk`, or the bias's name.
    pub fn name(self) -> &'static str {
        match self {
            Arm::RandomWalk => "random_walk",
            Arm::Kameleon(bias) => bias.name(),
        }
    }
}

/// One object of the study with its evaluator and demonstrations.
pub struct StudiedObject {
    /// The bundled object's name, or the mesh file's stem.
    pub name: String,
    /// Its place in the study's seeds: the bundled object's index, or the number of bundled
    /// objects plus the mesh's place among `--mesh`.
    pub key: u64,
    /// The object.
    pub object: Arc<GraspObject>,
    /// Its built-in evaluator, shared by every job on it.
    pub evaluator: Arc<BuiltinEvaluator>,
    /// Its demonstrations.
    pub demonstrations: Vec<Demonstration>,
}

/// One learner of the study and what it found.
pub struct Run {
    /// Index into [`Study::objects`].
    pub object: usize,
    /// The method.
    pub arm: Arm,
    /// `c` (NaN for the random walk, which has no kernel).
    pub c: f64,
    /// The chain's seed.
    pub seed: u64,
    /// What the learner did and found.
    pub stats: LearnerStats,
    /// The learned grasps.
    pub grasps: Vec<LearnedGrasp>,
    /// Wall time of the job: building the learner and running it (the sketch excluded).
    pub seconds: f64,
}

/// Where the study's time went.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timing {
    /// Wall time of each phase: demonstrations, sketches, learners, writing the outputs.
    pub wall: [f64; 4],
    /// Summed job time of the first three phases (CPU-seconds of work, across threads).
    pub work: [f64; 3],
    /// Threads used.
    pub threads: usize,
}

impl Timing {
    /// The names of the phases, in the order of [`Timing::wall`].
    pub const PHASES: [&str; 4] = ["demonstrations", "sketches", "learners", "outputs"];

    /// The study's whole wall time.
    pub fn total(&self) -> f64 {
        self.wall.iter().sum()
    }
}

/// Everything the study made.
pub struct Study {
    /// The objects, in the order asked for.
    pub objects: Vec<StudiedObject>,
    /// The values of `c` swept.
    pub c_values: Vec<f64>,
    /// The Kameleon biases studied.
    pub biases: Vec<Bias>,
    /// Every run: per object, the random-walk runs, then per bias the sweep of `c`.
    pub runs: Vec<Run>,
    /// Where the time went.
    pub timing: Timing,
}

/// A learner to run.
enum Job {
    RandomWalk { object: usize, run: usize },
    Kameleon { object: usize, sketch: usize, c: f64 },
}

fn object_index(name: &str) -> u64 {
    OBJECT_NAMES
        .iter()
        .position(|n| *n == name)
        .expect("clap accepts bundled names only") as u64
}

fn bias_index(bias: Bias) -> u64 {
    Bias::ALL
        .iter()
        .position(|b| *b == bias)
        .expect("every bias is in Bias::ALL") as u64
}

/// The objects `args` asks for, in order, each once: the bundled ones (all of them when
/// neither --objects nor --mesh is given), then the meshes.
fn study_objects(args: &ExperimentArgs) -> Vec<StudyObject> {
    let default_objects: Vec<String> = if args.meshes.is_empty() {
        OBJECT_NAMES.map(String::from).to_vec()
    } else {
        Vec::new()
    };
    let mut names: Vec<StudyObject> = Vec::new();
    for name in args.objects.as_ref().unwrap_or(&default_objects) {
        let object = StudyObject::Bundled(object_index(name));
        if !names.contains(&object) {
            names.push(object);
        }
    }
    names.extend((0..args.meshes.len()).map(StudyObject::Mesh));
    names
}

/// Runs `graspmc experiment`.
pub fn run(args: &ExperimentArgs) -> CliResult<()> {
    if let Some(budget) = args.budget {
        return budget::run(args, budget);
    }
    let c_values = args.c_values.clone().unwrap_or_else(paper_c_values);
    if let Some(bad) = c_values.iter().find(|c| !(c.is_finite() && **c >= 0.0)) {
        return Err(CliError::Usage(format!(
            "--c-values: {bad} is not a finite c >= 0"
        )));
    }
    let threads = thread_count(args.threads.map(|t| t as usize));
    let gripper = args.gripper.load()?;
    let names = study_objects(args);
    let mut biases: Vec<Bias> = Vec::new();
    for bias in args.biases.iter().map(|b| b.bias()) {
        if !biases.contains(&bias) {
            biases.push(bias);
        }
    }
    println!(
        "experiment: {} object(s), random walk × {} and Kameleon × {} bias(es) × {} values of c, \
         burn-in {} + {} iterations, on {threads} thread(s)",
        names.len(),
        args.rw_runs,
        biases.len(),
        c_values.len(),
        args.burn_in,
        args.iterations
    );
    let study = study(args, &gripper, &names, &biases, c_values, threads)?;
    let started = Instant::now();
    let table = table::Table::of(&study);
    files::write_all(&args.out, &study, args.timings)?;
    figures::draw_all(&args.out, &study)?;
    let mut study = study;
    study.timing.wall[3] = started.elapsed().as_secs_f64();
    table::write(&args.out, &study, &table, args.timings)?;
    print!("{}", table.markdown(&study));
    println!("{}", table::timing_text(&study.timing));
    println!(
        "written to {}: table.md, table.csv, runs.csv, grasps.csv, demonstrations.csv, \
         dispersion.png/.svg, grasps-<object>.png/.svg",
        args.out.display()
    );
    Ok(())
}

/// An object to study: a bundled one (its index in [`OBJECT_NAMES`]) or a mesh (its index in
/// `--mesh`).
#[derive(Clone, Copy, Debug, PartialEq)]
enum StudyObject {
    Bundled(u64),
    Mesh(usize),
}

impl StudyObject {
    /// Loads it, with its name and seed key.
    fn load(self, args: &ExperimentArgs) -> CliResult<(LoadedObject, String, u64)> {
        match self {
            StudyObject::Bundled(index) => {
                let name = OBJECT_NAMES[index as usize];
                Ok((bundled_object(name)?, name.to_owned(), index))
            }
            StudyObject::Mesh(index) => {
                let path = &args.meshes[index];
                let object = ObjectArgs::mesh(path.clone()).load()?;
                let name = path.file_stem().map_or_else(
                    || format!("mesh{index}"),
                    |stem| stem.to_string_lossy().into_owned(),
                );
                Ok((object, name, (OBJECT_NAMES.len() + index) as u64))
            }
        }
    }
}

/// Makes the demonstrations, the sketches and the runs.
fn study(
    args: &ExperimentArgs,
    gripper: &LoadedGripper,
    names: &[StudyObject],
    biases: &[Bias],
    c_values: Vec<f64>,
    threads: usize,
) -> CliResult<Study> {
    let mut timing = Timing {
        threads,
        ..Timing::default()
    };
    let seed = args.seed;

    let started = Instant::now();
    let bar = crate::progress::bar(names.len() as u64, "demonstrations");
    let made = map_jobs(
        names,
        threads,
        |&studied_object| {
            let job_started = Instant::now();
            let (object, name, key) = studied_object.load(args)?;
            let evaluator = evaluator(gripper, &object, &args.evaluator)?;
            let demonstrations = make_demonstrations(
                evaluator.as_ref(),
                &object.object,
                &name,
                args.demo_count as usize,
                derive_seed(seed, &[key, 0]),
                |_| ControlFlow::Continue(()),
            )?;
            let studied = StudiedObject {
                name,
                key,
                object: object.object,
                evaluator,
                demonstrations,
            };
            Ok::<_, CliError>((studied, job_started.elapsed().as_secs_f64()))
        },
        || bar.inc(1),
    );
    bar.finish_and_clear();
    let (objects, seconds): (Vec<StudiedObject>, Vec<f64>) = made?.into_iter().unzip();
    timing.wall[0] = started.elapsed().as_secs_f64();
    timing.work[0] = seconds.iter().sum();

    let started = Instant::now();
    let sketch_jobs: Vec<(usize, Bias)> = (0..objects.len())
        .flat_map(|object| biases.iter().map(move |&bias| (object, bias)))
        .collect();
    let bar = crate::progress::bar(sketch_jobs.len() as u64, "sketches");
    let sketches = map_jobs(
        &sketch_jobs,
        threads,
        |&(object, bias)| {
            let studied = &objects[object];
            let options = SketchOptions {
                bias,
                seed: derive_seed(seed, &[studied.key, 1, bias_index(bias)]),
                ..SketchOptions::default()
            };
            RoughSketch::build(
                Arc::clone(&studied.evaluator) as Arc<dyn GraspEvaluator>,
                &poses(&studied.demonstrations),
                &options,
            )
            .map_err(|e| learner_error(e, &format!("{} {} sketch", studied.name, bias.name())))
        },
        || bar.inc(1),
    );
    bar.finish_and_clear();
    let sketches = sketches?;
    timing.wall[1] = started.elapsed().as_secs_f64();
    timing.work[1] = sketches.iter().map(|s| s.elapsed().as_secs_f64()).sum();

    let started = Instant::now();
    let mut jobs = Vec::new();
    for object in 0..objects.len() {
        jobs.extend((0..args.rw_runs).map(|run| Job::RandomWalk { object, run }));
        for (sketch, _) in sketch_jobs.iter().enumerate().filter(|(_, (o, _))| *o == object) {
            jobs.extend(c_values.iter().map(|&c| Job::Kameleon { object, sketch, c }));
        }
    }
    let bar = crate::progress::bar(jobs.len() as u64, "learners");
    let runs = map_jobs(
        &jobs,
        threads,
        |job| {
            let job_started = Instant::now();
            let (object, arm, c, chain_seed, sketch) = match *job {
                Job::RandomWalk { object, run } => {
                    let key = [objects[object].key, 3, run as u64];
                    (object, Arm::RandomWalk, f64::NAN, derive_seed(seed, &key), None)
                }
                Job::Kameleon { object, sketch, c } => {
                    let bias = sketch_jobs[sketch].1;
                    let key = [objects[object].key, 2, bias_index(bias), c.to_bits()];
                    let chain_seed = derive_seed(seed, &key);
                    (
                        object,
                        Arm::Kameleon(bias),
                        c,
                        chain_seed,
                        Some(sketches[sketch].clone()),
                    )
                }
            };
            let studied = &objects[object];
            let (method, bias) = match arm {
                Arm::RandomWalk => (MethodArg::RandomWalk, Bias::Impartial),
                Arm::Kameleon(bias) => (MethodArg::Kameleon, bias),
            };
            let kernel_c = if c.is_nan() { 0.0 } else { c };
            let options = LearnerOptions {
                dart_radius: args.dart_radius,
                ..learner_options(method, bias, kernel_c, args.burn_in, chain_seed, 0)
            };
            let context = format!("{} {} c = {c}", studied.name, arm.name());
            let mut learner = Learner::new(
                Arc::clone(&studied.evaluator) as Arc<dyn GraspEvaluator>,
                &poses(&studied.demonstrations),
                &options,
                sketch,
            )
            .map_err(|e| learner_error(e, &context))?;
            learner
                .run(args.iterations, |_| ControlFlow::Continue(()))
                .map_err(|e| learner_error(e, &context))?;
            Ok::<_, CliError>(Run {
                object,
                arm,
                c,
                seed: chain_seed,
                stats: learner.stats(),
                grasps: learner.grasps().to_vec(),
                seconds: job_started.elapsed().as_secs_f64(),
            })
        },
        || bar.inc(1),
    );
    bar.finish_and_clear();
    let runs = runs?;
    timing.wall[2] = started.elapsed().as_secs_f64();
    timing.work[2] = runs.iter().map(|r| r.seconds).sum();
    Ok(Study {
        objects,
        c_values,
        biases: biases.to_vec(),
        runs,
        timing,
    })
}

/// The poses of `demonstrations`.
fn poses(demonstrations: &[Demonstration]) -> Vec<Pose> {
    demonstrations.iter().map(|d| d.pose).collect()
}

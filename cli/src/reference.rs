//! `graspmc reference`: the reference grasp set of a gripper and an object (docs/design.md,
//! "The measures"), made once and reused while the settings that made it hold.

use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use clap::Args;
use graspmc::evaluate::GraspEvaluator;
use graspmc::measure::{GraspSymmetry, ReferenceOptions, ReferenceSet};
use graspmc::object::GraspObject;

use crate::error::{CliError, CliResult};
use crate::output::write_text;
use crate::parallel::thread_count;
use crate::scene::{EvaluatorArgs, GripperArgs, LoadedGripper, LoadedObject, ObjectArgs, evaluator};

/// Make the reference grasp set of a gripper and an object: every valid grasp of a dense
/// demonstration-style search from surface points drawn uniformly by area (reused when FILE
/// holds one made with the same settings)
#[derive(Args, Debug)]
pub struct ReferenceArgs {
    #[command(flatten)]
    gripper: GripperArgs,
    #[command(flatten)]
    evaluator: EvaluatorArgs,
    #[command(flatten)]
    object: ObjectArgs,
    /// Surface points searched (each with 13 approach directions, 8 rolls and 5 depths)
    #[arg(long, default_value_t = ReferenceOptions::default().surface_points as u64,
          value_parser = clap::value_parser!(u64).range(1..))]
    surface_points: u64,
    /// Seed of the surface points' draw
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The reference file to write (or reuse)
    #[arg(long, value_name = "FILE", default_value = "reference.csv")]
    out: PathBuf,
    /// Make it again even when FILE holds a set made with the same settings
    #[arg(long)]
    force: bool,
    /// Threads evaluating the candidates [default: all cores]; the set does not depend on it
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
    threads: Option<u64>,
}

/// What names a scene in a reference set's settings: the gripper's files and the object's
/// mesh by content (a hash), and the evaluator's options.
pub fn scene_key(
    gripper_args: &GripperArgs,
    gripper: &LoadedGripper,
    object: &LoadedObject,
    evaluator_args: &EvaluatorArgs,
) -> CliResult<String> {
    let mut files = Fnv::default();
    for path in gripper_args.gripper.iter().chain(&gripper_args.spec) {
        let bytes = std::fs::read(path)
            .map_err(|e| CliError::failure(format!("cannot read {}: {e}", path.display())))?;
        files.add(&bytes);
    }
    Ok(format!(
        "gripper {} (files {:016x}); object {} (mesh {:016x}); exact_link_meshes {}",
        gripper.label,
        files.0,
        object.label,
        mesh_hash(&object.object),
        evaluator_args.exact_link_meshes
    ))
}

/// A 64-bit FNV-1a hash.
struct Fnv(u64);

impl Default for Fnv {
    fn default() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv {
    fn add(&mut self, bytes: &[u8]) {
        for byte in bytes {
            self.0 = (self.0 ^ u64::from(*byte)).wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// The hash of the object's welded mesh: its vertices' coordinates and its triangles.
fn mesh_hash(object: &GraspObject) -> u64 {
    let mesh = object.trimesh();
    let mut hash = Fnv::default();
    for vertex in mesh.vertices() {
        for coordinate in [vertex.x, vertex.y, vertex.z] {
            hash.add(&coordinate.to_bits().to_le_bytes());
        }
    }
    for triangle in mesh.indices() {
        for index in triangle {
            hash.add(&index.to_le_bytes());
        }
    }
    hash.0
}

/// The reference set at `path` for this scene and these options: read when its settings
/// hold (and `force` is off), else made and written there. Says which on standard output.
pub fn current_reference(
    path: &Path,
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    options: &ReferenceOptions,
    scene: &str,
    force: bool,
) -> CliResult<ReferenceSet> {
    let failed =
        |e: graspmc::measure::MeasureError| CliError::failure(format!("reference {}: {e}", path.display()));
    if !force
        && let Some(stored) =
            ReferenceSet::read_if_current(path, options, scene, evaluator).map_err(failed)?
    {
        println!(
            "reference {}: its settings hold, reused ({} grasps of {} evaluations)",
            path.display(),
            stored.grasps().len(),
            stored.evaluations()
        );
        return Ok(stored);
    }
    let bar = crate::progress::bar(options.surface_points as u64, "reference");
    let made = ReferenceSet::build(evaluator, object, options, scene, |progress| {
        bar.set_position(progress.surface_points_done as u64);
        bar.set_message(format!("{} grasps", progress.grasps));
        ControlFlow::Continue(())
    });
    bar.finish_and_clear();
    let made = made.map_err(failed)?;
    write_text(path, &made.to_text())?;
    println!(
        "reference {}: made, {} valid grasps of {} evaluations in {:.1} s",
        path.display(),
        made.grasps().len(),
        made.evaluations(),
        made.elapsed().as_secs_f64()
    );
    Ok(made)
}

/// Runs `graspmc reference`.
pub fn run(args: &ReferenceArgs) -> CliResult<()> {
    let gripper = args.gripper.load()?;
    let object = args.object.load()?;
    let built_in = evaluator(&gripper, &object, &args.evaluator)?;
    let scene = scene_key(&args.gripper, &gripper, &object, &args.evaluator)?;
    let options = ReferenceOptions {
        surface_points: args.surface_points as usize,
        seed: args.seed,
        threads: thread_count(args.threads.map(|t| t as usize)),
        ..ReferenceOptions::default()
    };
    let set = current_reference(
        &args.out,
        built_in.as_ref(),
        &object.object,
        &options,
        &scene,
        args.force,
    )?;
    println!(
        "{} × {}: {} reference grasps; the gripper's symmetry order {}",
        gripper.label,
        object.label,
        set.grasps().len(),
        GraspSymmetry::of_gripper(&gripper.gripper).order()
    );
    Ok(())
}

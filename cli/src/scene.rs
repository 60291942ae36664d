//! The gripper, the object and the evaluator a command works with: from files, or the bundled
//! ones when no file is given.

use std::path::PathBuf;
use std::sync::Arc;

use clap::Args;
use graspmc::assets::{OBJECT_NAMES, object_mesh, parallel_jaw_gripper};
use graspmc::evaluate::{BuiltinEvaluator, BuiltinOptions};
use graspmc::gripper::{GraspSpec, Gripper, UrdfOptions};
use graspmc::object::{GraspObject, ObjectError, ObjectOptions};

use crate::error::{CliError, CliResult};

/// Which gripper: a URDF with an optional grasp spec, or the bundled parallel-jaw gripper.
#[derive(Args, Clone, Debug)]
pub struct GripperArgs {
    /// Gripper URDF [default: the bundled parallel-jaw gripper]
    #[arg(long, value_name = "URDF")]
    pub gripper: Option<PathBuf>,
    /// Grasp spec (TOML) of the gripper [default: the spec inferred from the URDF]
    #[arg(long, value_name = "TOML", requires = "gripper")]
    pub spec: Option<PathBuf>,
    /// A folder searched for `package://` URIs of the URDF (repeatable)
    #[arg(long = "package-path", value_name = "DIR", requires = "gripper")]
    pub package_paths: Vec<PathBuf>,
}

/// Which object: a mesh file or one of the bundled objects.
#[derive(Args, Clone, Debug)]
pub struct ObjectArgs {
    /// Bundled object to grasp
    #[arg(long, value_name = "NAME", default_value = "pitcher", value_parser = OBJECT_NAMES)]
    pub object: String,
    /// Object mesh file (STL, OBJ or DAE) instead of a bundled object
    #[arg(long, value_name = "FILE", conflicts_with = "object")]
    pub mesh: Option<PathBuf>,
    /// Length of one mesh unit in metres (0.001 for a mesh in millimetres)
    #[arg(long, value_name = "METRES", default_value_t = 1.0, requires = "mesh")]
    pub unit_scale: f64,
}

/// How the built-in evaluator queries the gripper.
#[derive(Args, Clone, Debug)]
pub struct EvaluatorArgs {
    /// Query the gripper's link meshes themselves rather than their convex hulls or convex
    /// decompositions (slower; the reference the fast shapes are checked against)
    #[arg(long)]
    pub exact_link_meshes: bool,
}

/// A gripper with the text that names it in outputs.
pub struct LoadedGripper {
    /// The gripper.
    pub gripper: Arc<Gripper>,
    /// Its URDF path, or `bundled parallel-jaw gripper`.
    pub label: String,
}

/// An object with the text that names it in outputs.
pub struct LoadedObject {
    /// The object.
    pub object: Arc<GraspObject>,
    /// Its mesh path, or the bundled object's name.
    pub label: String,
}

impl GripperArgs {
    /// Loads the gripper.
    pub fn load(&self) -> CliResult<LoadedGripper> {
        let Some(urdf) = &self.gripper else {
            let gripper = parallel_jaw_gripper().map_err(|e| CliError::failure(e.to_string()))?;
            return Ok(LoadedGripper {
                gripper: Arc::new(gripper),
                label: "bundled parallel-jaw gripper".to_owned(),
            });
        };
        let spec = self
            .spec
            .as_deref()
            .map(GraspSpec::from_toml_file)
            .transpose()
            .map_err(|e| CliError::failure(e.to_string()))?;
        let options = UrdfOptions {
            search_paths: self.package_paths.clone(),
        };
        let gripper =
            Gripper::from_urdf_file(urdf, spec, &options).map_err(|e| CliError::failure(e.to_string()))?;
        Ok(LoadedGripper {
            gripper: Arc::new(gripper),
            label: urdf.display().to_string(),
        })
    }
}

impl ObjectArgs {
    /// The arguments that name the mesh file `path`, in metres.
    pub fn mesh(path: PathBuf) -> ObjectArgs {
        ObjectArgs {
            object: OBJECT_NAMES[0].to_owned(),
            mesh: Some(path),
            unit_scale: 1.0,
        }
    }

    /// Loads the object.
    pub fn load(&self) -> CliResult<LoadedObject> {
        match &self.mesh {
            Some(path) => {
                let options = ObjectOptions {
                    unit_scale: self.unit_scale,
                };
                let object = GraspObject::load(path, &options).map_err(|error| match error {
                    // A mesh error names the file itself.
                    ObjectError::Mesh(error) => CliError::failure(error.to_string()),
                    other => CliError::failure(format!("{}: {other}", path.display())),
                })?;
                Ok(LoadedObject {
                    object: Arc::new(object),
                    label: path.display().to_string(),
                })
            }
            None => bundled_object(&self.object),
        }
    }
}

/// The bundled object `name` (one of [`OBJECT_NAMES`]).
pub fn bundled_object(name: &str) -> CliResult<LoadedObject> {
    let mesh = object_mesh(name).ok_or_else(|| {
        CliError::Usage(format!(
            "unknown bundled object `{name}` (known: {})",
            OBJECT_NAMES.join(", ")
        ))
    })?;
    let object = GraspObject::from_mesh(mesh, &ObjectOptions::default())
        .map_err(|e| CliError::failure(format!("bundled {name}: {e}")))?;
    Ok(LoadedObject {
        object: Arc::new(object),
        label: name.to_owned(),
    })
}

/// The built-in evaluator of `gripper` on `object`: default options but for `args`.
pub fn evaluator(
    gripper: &LoadedGripper,
    object: &LoadedObject,
    args: &EvaluatorArgs,
) -> CliResult<Arc<BuiltinEvaluator>> {
    BuiltinEvaluator::new(
        Arc::clone(&gripper.gripper),
        Arc::clone(&object.object),
        BuiltinOptions {
            exact_link_meshes: args.exact_link_meshes,
            ..BuiltinOptions::default()
        },
    )
    .map(Arc::new)
    .map_err(|e| CliError::failure(e.to_string()))
}

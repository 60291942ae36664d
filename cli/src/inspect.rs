//! `graspmc inspect`: what a gripper URDF or an object mesh contains, as graspmc reads it.

use clap::{Args, Subcommand};
use graspmc::gripper::{CollisionGeometry, Gripper, JointKind};
use graspmc::object::GraspObject;

use std::path::{Path, PathBuf};

use crate::error::{CliError, CliResult};
use crate::scene::{GripperArgs, LoadedGripper, ObjectArgs};

/// Show what a gripper or an object contains: links, joints, fingers and grasp spec; or
/// triangles, bounds, watertightness, centre of mass and warnings
#[derive(Args, Debug)]
pub struct InspectArgs {
    #[command(subcommand)]
    what: Inspected,
}

#[derive(Subcommand, Debug)]
enum Inspected {
    /// A gripper URDF with its grasp spec, given or inferred [default: the bundled parallel-jaw
    /// gripper]
    Gripper(InspectGripperArgs),
    /// An object mesh [default: the bundled pitcher]
    Object(ObjectArgs),
}

/// `graspmc inspect gripper`: the gripper, and where to write its spec.
#[derive(Args, Debug)]
struct InspectGripperArgs {
    #[command(flatten)]
    gripper: GripperArgs,
    /// Write the grasp spec in use (inferred unless --spec gives one) as TOML to this file, to
    /// edit and pass back with --spec; `-` writes it to standard output
    #[arg(long, value_name = "TOML")]
    write_spec: Option<PathBuf>,
}

/// Runs `graspmc inspect`.
pub fn run(args: &InspectArgs) -> CliResult<()> {
    match &args.what {
        Inspected::Gripper(inspected) => {
            let loaded = inspected.gripper.load()?;
            match inspected.write_spec.as_deref() {
                Some(path) if path == Path::new("-") => print!("{}", spec_file_text(&loaded)),
                Some(path) => {
                    print!("{}", describe_gripper(&loaded.label, &loaded.gripper));
                    std::fs::write(path, spec_file_text(&loaded))
                        .map_err(|e| CliError::failure(format!("{}: cannot write: {e}", path.display())))?;
                    println!("grasp spec written to {}", path.display());
                }
                None => print!("{}", describe_gripper(&loaded.label, &loaded.gripper)),
            }
        }
        Inspected::Object(object) => {
            let loaded = object.load()?;
            print!("{}", describe_object(&loaded.label, &loaded.object));
        }
    }
    Ok(())
}

/// The spec of a loaded gripper as a TOML file: a comment naming the gripper, then the spec.
fn spec_file_text(loaded: &LoadedGripper) -> String {
    format!(
        "# Grasp spec of {} (robot `{}`), as graspmc uses it; edit and load with --spec.\n{}",
        loaded.label,
        loaded.gripper.model().name(),
        loaded.gripper.spec().to_toml_string()
    )
}

fn vector(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.4}")).collect();
    format!("({})", parts.join(", "))
}

fn geometry(geometry: &CollisionGeometry) -> String {
    match geometry {
        CollisionGeometry::Box { size } => format!("box {}", vector(size.as_slice())),
        CollisionGeometry::Cylinder { radius, length } => format!("cylinder r {radius} l {length}"),
        CollisionGeometry::Capsule { radius, length } => format!("capsule r {radius} l {length}"),
        CollisionGeometry::Sphere { radius } => format!("sphere r {radius}"),
        CollisionGeometry::Mesh { path, triangles } => {
            format!("mesh {} ({triangles} triangles)", path.display())
        }
    }
}

/// The gripper's links, joints, spec and resolved fingers, as text.
fn describe_gripper(label: &str, gripper: &Gripper) -> String {
    let model = gripper.model();
    let links = model.links();
    let mut text = format!("gripper {label}: robot `{}`\n", model.name());
    text += &format!("links ({}), root `{}`:\n", links.len(), links[model.root()].name);
    for link in links {
        let shapes: Vec<String> = link.collisions.iter().map(|c| geometry(&c.geometry)).collect();
        let shapes = if shapes.is_empty() {
            "no collision shapes".to_owned()
        } else {
            shapes.join("; ")
        };
        text += &format!("  {}: {shapes}\n", link.name);
    }
    text += &format!("joints ({}):\n", model.joints().len());
    for joint in model.joints() {
        let kind = match joint.kind {
            JointKind::Fixed => "fixed",
            JointKind::Prismatic => "prismatic",
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
        };
        text += &format!(
            "  {}: {kind}, {} -> {}",
            joint.name, links[joint.parent].name, links[joint.child].name
        );
        if joint.is_movable() {
            text += &format!(
                ", axis {}, limits [{}, {}]",
                vector(joint.axis.as_slice()),
                joint.limits.0,
                joint.limits.1
            );
        }
        if let Some(mimic) = joint.mimic {
            text += &format!(
                ", mimics {} × {} + {}",
                model.joints()[mimic.leader].name,
                mimic.multiplier,
                mimic.offset
            );
        }
        text += "\n";
    }
    let spec = gripper.spec();
    text += &format!(
        "grasp spec: frame link `{}`, frame origin xyz {} rpy {}, approach axis {}\n",
        spec.frame_link,
        vector(&spec.frame_origin.xyz),
        vector(&spec.frame_origin.rpy),
        vector(&spec.approach_axis)
    );
    text += &format!("fingers ({}):\n", gripper.fingers().len());
    for finger in gripper.fingers() {
        let joints: Vec<String> = finger
            .joints
            .iter()
            .map(|&(joint, open, closed)| format!("{} {open} -> {closed}", model.joints()[joint].name))
            .collect();
        let moved: Vec<&str> = finger.links.iter().map(|&l| links[l].name.as_str()).collect();
        text += &format!(
            "  {}: closes {}; moves {}; {}\n",
            finger.name,
            joints.join(", "),
            moved.join(", "),
            if finger.is_linear {
                "linear (prismatic)"
            } else {
                "non-linear (scanned)"
            }
        );
    }
    let palm: Vec<&str> = gripper
        .palm_links()
        .iter()
        .map(|&l| links[l].name.as_str())
        .collect();
    text += &format!("palm links: {}\n", palm.join(", "));
    text
}

/// The object's mesh and mass properties, as text.
fn describe_object(label: &str, object: &GraspObject) -> String {
    let mesh = object.mesh();
    let topology = object.topology();
    let bounds = object.bounds();
    let mut text = format!(
        "object {label}: {} vertices, {} triangles (welded)\n",
        mesh.vertices().len(),
        mesh.triangles().len()
    );
    text += &format!(
        "bounds: min {} max {} extent {} m\n",
        vector(bounds.min.as_slice()),
        vector(bounds.max.as_slice()),
        vector(bounds.extent().as_slice())
    );
    text += &format!(
        "watertight: {} ({} edges, {} boundary, {} non-manifold, {} inconsistently oriented; {} shell(s))\n",
        if topology.is_watertight() { "yes" } else { "no" },
        topology.edges,
        topology.boundary_edges,
        topology.non_manifold_edges,
        topology.inconsistent_edges,
        topology.shells
    );
    text += &format!("surface area: {:.6} m²\n", mesh.surface_area());
    text += &match object.volume() {
        Some(volume) => format!("volume: {volume:.6e} m³\n"),
        None => "volume: none (not a closed surface)\n".to_owned(),
    };
    text += &format!(
        "centre of mass: {} m; torque scale ρ {:.4} m; bounding radius {:.4} m\n",
        vector(object.center_of_mass().as_slice()),
        object.torque_scale(),
        object.bounding_radius()
    );
    if object.warnings().is_empty() {
        text += "warnings: none\n";
    } else {
        for warning in object.warnings() {
            text += &format!("warning: {warning}\n");
        }
    }
    text
}

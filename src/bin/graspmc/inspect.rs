//! `graspmc inspect`: what a gripper URDF or an object mesh contains, as graspmc reads it.

use clap::{Args, Subcommand};
use graspmc::gripper::{CollisionGeometry, Gripper, JointKind};
use graspmc::object::GraspObject;

use crate::error::CliResult;
use crate::scene::{GripperArgs, ObjectArgs};

/// Show what a gripper or an object contains: links, joints, fingers and grasp spec; or
/// triangles, bounds, watertightness, centre of mass and warnings
#[derive(Args, Debug)]
pub struct InspectArgs {
    #[command(subcommand)]
    what: Inspected,
}

#[derive(Subcommand, Debug)]
enum Inspected {
    /// A gripper URDF with its grasp spec [default: the bundled parallel-jaw gripper]
    Gripper(GripperArgs),
    /// An object mesh [default: the bundled pitcher]
    Object(ObjectArgs),
}

/// Runs `graspmc inspect`.
pub fn run(args: &InspectArgs) -> CliResult<()> {
    match &args.what {
        Inspected::Gripper(gripper) => {
            let loaded = gripper.load()?;
            print!("{}", describe_gripper(&loaded.label, &loaded.gripper));
        }
        Inspected::Object(object) => {
            let loaded = object.load()?;
            print!("{}", describe_object(&loaded.label, &loaded.object));
        }
    }
    Ok(())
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
        "grasp spec: frame link `{}`, approach axis {}\n",
        spec.frame_link,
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

//! Loading a [`GripperModel`] from URDF with urdf-rs.
//!
//! Supported: fixed, prismatic, revolute and continuous joints, `mimic` (multiplier, offset),
//! collision geometry box, cylinder, sphere and mesh (STL, OBJ, DAE, with `scale`). Mesh URIs
//! may be `package://pkg/path`, `file:///abs/path`, absolute, or relative; they are resolved
//! against the URDF's folder and the caller's search paths. `<gazebo>`, `<transmission>` and
//! visual elements are ignored. An element the URDF allows once but that a file repeats (the
//! WSG 50's joints carry two `<limit>`s) is read as urdfdom reads it: the first one counts.

use std::collections::HashMap;
use std::f64::consts::FRAC_PI_2;
use std::path::{Path, PathBuf};

use nalgebra::{Unit, UnitQuaternion, Vector3};
use parry3d_f64::math::Vector as ParryVector;
use parry3d_f64::shape::SharedShape;

use super::error::{GripperError, GripperErrorKind};
use super::model::{CollisionGeometry, CollisionShape, GripperModel, Joint, JointKind, Link, Mimic};
use crate::geometry::TriangleMesh;
use crate::pose::Pose;

/// Where to look for mesh files besides the URDF's own folder.
#[derive(Clone, Debug, Default)]
pub struct UrdfOptions {
    /// Folders searched, in order. For `package://pkg/path` each folder `S` is tried as
    /// `S/pkg/path`, and as `S/path` when `S` itself is named `pkg`; relative URIs as `S/uri`.
    pub search_paths: Vec<PathBuf>,
}

impl GripperModel {
    /// Loads a gripper from a URDF file; relative mesh URIs resolve against its folder first.
    pub fn from_urdf_file(path: &Path, options: &UrdfOptions) -> Result<GripperModel, GripperError> {
        let file = path.display().to_string();
        let bytes =
            std::fs::read(path).map_err(|error| GripperError::new(&file, "", GripperErrorKind::Io(error)))?;
        // Read but not text: malformed content, not a failure to read.
        let text = String::from_utf8(bytes).map_err(|error| {
            GripperError::new(
                &file,
                "",
                GripperErrorKind::Malformed(format!("not UTF-8 text: {}", error.utf8_error())),
            )
        })?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Self::from_urdf_str(&text, &file, &base, options)
    }

    /// Loads a gripper from URDF text. `source` names it in errors; `base_dir` is where
    /// relative mesh URIs resolve first.
    pub fn from_urdf_str(
        text: &str,
        source: &str,
        base_dir: &Path,
        options: &UrdfOptions,
    ) -> Result<GripperModel, GripperError> {
        let malformed = |reason: String| GripperError::new(source, "", GripperErrorKind::Malformed(reason));
        let robot = urdf_rs::read_from_string(&first_of_single_elements(text).map_err(malformed)?)
            .map_err(|error| malformed(error.to_string()))?;
        let resolver = MeshResolver {
            source,
            base_dir,
            options,
        };
        let links = robot
            .links
            .iter()
            .map(|link| build_link(link, &resolver))
            .collect::<Result<Vec<_>, _>>()?;
        build_tree(robot.name, links, &robot.joints, source)
    }
}

/// The children a URDF element may have only once, by parent element.
const SINGLE_CHILDREN: [(&str, &[&str]); 4] = [
    (
        "joint",
        &[
            "origin",
            "parent",
            "child",
            "axis",
            "limit",
            "dynamics",
            "mimic",
            "calibration",
            "safety_controller",
        ],
    ),
    ("link", &["inertial"]),
    ("collision", &["origin", "geometry"]),
    ("visual", &["origin", "geometry", "material"]),
];

/// The URDF text with every repeated single child after the first removed (urdfdom's reading).
fn first_of_single_elements(text: &str) -> Result<String, String> {
    fn prune(element: &mut xml::Element) {
        if let Some((_, singles)) = SINGLE_CHILDREN.iter().find(|(name, _)| *name == element.name) {
            let mut seen: Vec<String> = Vec::new();
            element.children.retain(|child| match child {
                xml::Xml::ElementNode(child) if singles.contains(&child.name.as_str()) => {
                    let first = !seen.contains(&child.name);
                    seen.push(child.name.clone());
                    first
                }
                _ => true,
            });
        }
        for child in &mut element.children {
            if let xml::Xml::ElementNode(child) = child {
                prune(child);
            }
        }
    }
    crate::geometry::check_xml_nesting(text.as_bytes())?;
    let mut root: xml::Element = text
        .parse()
        .map_err(|error: xml::BuilderError| error.to_string())?;
    prune(&mut root);
    Ok(root.to_string())
}

/// Resolves mesh URIs to files.
struct MeshResolver<'a> {
    source: &'a str,
    base_dir: &'a Path,
    options: &'a UrdfOptions,
}

impl MeshResolver<'_> {
    fn resolve(&self, uri: &str, element: &str) -> Result<PathBuf, GripperError> {
        let mut tried = Vec::new();
        if let Some(rest) = uri.strip_prefix("package://") {
            let (package, relative) = rest.split_once('/').unwrap_or((rest, ""));
            let mut roots: Vec<PathBuf> = self
                .options
                .search_paths
                .iter()
                .flat_map(|folder| {
                    let named = folder.file_name().is_some_and(|name| name == package);
                    let nested = folder.join(package);
                    [named.then(|| folder.clone()), nested.is_dir().then_some(nested)]
                })
                .flatten()
                .collect();
            roots.extend(
                self.base_dir
                    .ancestors()
                    .filter(|dir| dir.file_name().is_some_and(|name| name == package))
                    .map(Path::to_path_buf),
            );
            if roots.is_empty() {
                let mut searched = self.options.search_paths.clone();
                searched.push(self.base_dir.to_path_buf());
                return Err(self.error(
                    element,
                    GripperErrorKind::UnknownPackage {
                        package: package.to_owned(),
                        searched,
                    },
                ));
            }
            tried.extend(roots.iter().map(|root| root.join(relative)));
        } else if let Some(absolute) = uri.strip_prefix("file://") {
            tried.push(PathBuf::from(absolute));
        } else if Path::new(uri).is_absolute() {
            tried.push(PathBuf::from(uri));
        } else {
            tried.push(self.base_dir.join(uri));
            tried.extend(self.options.search_paths.iter().map(|folder| folder.join(uri)));
        }
        match tried.iter().find(|candidate| candidate.is_file()) {
            Some(found) => Ok(found.clone()),
            None => Err(self.error(
                element,
                GripperErrorKind::MissingMesh {
                    uri: uri.to_owned(),
                    tried,
                },
            )),
        }
    }

    fn error(&self, element: &str, kind: GripperErrorKind) -> GripperError {
        GripperError::new(self.source, element, kind)
    }
}

/// The pose of a URDF `<origin xyz rpy>` (rpy: fixed-axis roll, pitch, yaw).
fn origin_pose(origin: &urdf_rs::Pose) -> Option<Pose> {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    let all = [x, y, z, roll, pitch, yaw];
    all.iter().all(|v| v.is_finite()).then(|| {
        Pose::new(
            Vector3::new(x, y, z),
            UnitQuaternion::from_euler_angles(roll, pitch, yaw),
        )
    })
}

fn positive(values: &[f64]) -> bool {
    values.iter().all(|v| v.is_finite() && *v > 0.0)
}

fn build_link(link: &urdf_rs::Link, resolver: &MeshResolver) -> Result<Link, GripperError> {
    let collisions = link
        .collision
        .iter()
        .enumerate()
        .map(|(index, collision)| {
            let element = format!("link `{}` collision {}", link.name, index + 1);
            let invalid = |reason: String| resolver.error(&element, GripperErrorKind::InvalidValue(reason));
            let origin = origin_pose(&collision.origin)
                .ok_or_else(|| invalid("origin has a NaN or infinite value".into()))?;
            let (geometry, shape, shape_in_origin) = match &collision.geometry {
                urdf_rs::Geometry::Box { size } => {
                    if !positive(&size.0) {
                        return Err(invalid(format!("box size {:?} must be positive", size.0)));
                    }
                    let [x, y, z] = size.0;
                    let shape = SharedShape::cuboid(x / 2.0, y / 2.0, z / 2.0);
                    (
                        CollisionGeometry::Box {
                            size: Vector3::new(x, y, z),
                        },
                        shape,
                        Pose::identity(),
                    )
                }
                urdf_rs::Geometry::Cylinder { radius, length } => {
                    if !positive(&[*radius, *length]) {
                        return Err(invalid(format!(
                            "cylinder radius {radius} and length {length} must be positive"
                        )));
                    }
                    // parry's cylinders run along y, URDF's along z: a quarter turn about x.
                    let y_to_z = Pose::new(
                        Vector3::zeros(),
                        UnitQuaternion::from_euler_angles(FRAC_PI_2, 0.0, 0.0),
                    );
                    let shape = SharedShape::cylinder(length / 2.0, *radius);
                    (
                        CollisionGeometry::Cylinder {
                            radius: *radius,
                            length: *length,
                        },
                        shape,
                        y_to_z,
                    )
                }
                urdf_rs::Geometry::Capsule { radius, length } => {
                    if !positive(&[*radius, *length]) {
                        return Err(invalid(format!(
                            "capsule radius {radius} and length {length} must be positive"
                        )));
                    }
                    let half = length / 2.0;
                    let shape = SharedShape::capsule(
                        ParryVector::new(0.0, 0.0, -half),
                        ParryVector::new(0.0, 0.0, half),
                        *radius,
                    );
                    (
                        CollisionGeometry::Capsule {
                            radius: *radius,
                            length: *length,
                        },
                        shape,
                        Pose::identity(),
                    )
                }
                urdf_rs::Geometry::Sphere { radius } => {
                    if !positive(&[*radius]) {
                        return Err(invalid(format!("sphere radius {radius} must be positive")));
                    }
                    (
                        CollisionGeometry::Sphere { radius: *radius },
                        SharedShape::ball(*radius),
                        Pose::identity(),
                    )
                }
                urdf_rs::Geometry::Mesh { filename, scale } => {
                    let scale = scale.as_ref().map_or([1.0; 3], |s| s.0);
                    if !scale.iter().all(|v| v.is_finite() && *v != 0.0) {
                        return Err(invalid(format!(
                            "mesh scale {scale:?} must be finite and non-zero"
                        )));
                    }
                    let path = resolver.resolve(filename, &element)?;
                    let mesh = TriangleMesh::load(&path, Vector3::from(scale)).map_err(|error| {
                        resolver.error(&element, GripperErrorKind::BadMesh(error.to_string()))
                    })?;
                    let shape = mesh_shape(&mesh)
                        .map_err(|reason| resolver.error(&element, GripperErrorKind::BadMesh(reason)))?;
                    let geometry = CollisionGeometry::Mesh {
                        path,
                        triangles: mesh.triangles().len(),
                    };
                    (geometry, shape, Pose::identity())
                }
            };
            Ok(CollisionShape {
                origin: origin.compose(&shape_in_origin),
                geometry_origin: origin,
                geometry,
                shape,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Link {
        name: link.name.clone(),
        collisions,
    })
}

/// A parry triangle-mesh shape of a gripper mesh.
fn mesh_shape(mesh: &TriangleMesh) -> Result<SharedShape, String> {
    let vertices = mesh
        .vertices()
        .iter()
        .map(|v| ParryVector::new(v.x, v.y, v.z))
        .collect();
    parry3d_f64::shape::TriMesh::new(vertices, mesh.triangles().to_vec())
        .map(SharedShape::new)
        .map_err(|error| format!("cannot build a collision mesh: {error:?}"))
}

fn joint_kind(joint: &urdf_rs::Joint, source: &str, element: &str) -> Result<JointKind, GripperError> {
    match joint.joint_type {
        urdf_rs::JointType::Fixed => Ok(JointKind::Fixed),
        urdf_rs::JointType::Prismatic => Ok(JointKind::Prismatic),
        urdf_rs::JointType::Revolute => Ok(JointKind::Revolute),
        urdf_rs::JointType::Continuous => Ok(JointKind::Continuous),
        ref other => Err(GripperError::new(
            source,
            element,
            GripperErrorKind::UnsupportedJoint(format!(
                "joint type {other:?} is not supported (fixed, prismatic, revolute and continuous are)"
            )),
        )),
    }
}

/// Checks the joints, orders them parents first from the single root, resolves mimics.
fn build_tree(
    name: String,
    links: Vec<Link>,
    urdf_joints: &[urdf_rs::Joint],
    source: &str,
) -> Result<GripperModel, GripperError> {
    let tree_error = |element: String, reason: String| {
        GripperError::new(source, element, GripperErrorKind::BadTree(reason))
    };
    let mut link_by_name = HashMap::new();
    for (index, link) in links.iter().enumerate() {
        if link_by_name.insert(link.name.as_str(), index).is_some() {
            return Err(tree_error(
                format!("link `{}`", link.name),
                "two links have this name".into(),
            ));
        }
    }
    if links.is_empty() {
        return Err(tree_error(String::new(), "the URDF has no links".into()));
    }
    let mut joints = Vec::with_capacity(urdf_joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; links.len()];
    for (index, joint) in urdf_joints.iter().enumerate() {
        let element = format!("joint `{}`", joint.name);
        let find = |link_name: &str, role: &str| {
            link_by_name
                .get(link_name)
                .copied()
                .ok_or_else(|| tree_error(element.clone(), format!("unknown {role} link `{link_name}`")))
        };
        let parent = find(&joint.parent.link, "parent")?;
        let child = find(&joint.child.link, "child")?;
        if let Some(other) = parent_joint[child] {
            return Err(tree_error(
                element,
                format!(
                    "link `{}` is also the child of joint `{}`: a loop, or a link with two parents",
                    joint.child.link, urdf_joints[other].name
                ),
            ));
        }
        parent_joint[child] = Some(index);
        let kind = joint_kind(joint, source, &element)?;
        let invalid = |reason: String| {
            GripperError::new(source, element.clone(), GripperErrorKind::InvalidValue(reason))
        };
        let origin =
            origin_pose(&joint.origin).ok_or_else(|| invalid("origin has a NaN or infinite value".into()))?;
        let axis_values = Vector3::from(joint.axis.xyz.0);
        let axis = match Unit::try_new(axis_values, 1e-12) {
            Some(axis) if axis_values.iter().all(|v| v.is_finite()) => axis,
            _ if kind == JointKind::Fixed => Vector3::x_axis(),
            _ => {
                return Err(invalid(format!(
                    "axis {:?} must be a finite non-zero vector",
                    joint.axis.xyz.0
                )));
            }
        };
        let limits = match kind {
            JointKind::Continuous | JointKind::Fixed => (f64::NEG_INFINITY, f64::INFINITY),
            JointKind::Prismatic | JointKind::Revolute => {
                let (lower, upper) = (joint.limit.lower, joint.limit.upper);
                if lower.is_nan() || upper.is_nan() || lower > upper {
                    return Err(invalid(format!("limits lower {lower} > upper {upper}")));
                }
                (lower, upper)
            }
        };
        joints.push(Joint {
            name: joint.name.clone(),
            kind,
            parent,
            child,
            origin,
            axis,
            limits,
            mimic: None,
        });
    }
    let roots: Vec<usize> = (0..links.len())
        .filter(|link| parent_joint[*link].is_none())
        .collect();
    let root = match roots.as_slice() {
        [root] => *root,
        [] => {
            return Err(tree_error(
                String::new(),
                "no root link: the joints form a loop".into(),
            ));
        }
        [first, second, ..] => {
            return Err(tree_error(
                String::new(),
                format!(
                    "{} root links (`{}`, `{}`, ...): the links must form one tree",
                    roots.len(),
                    links[*first].name,
                    links[*second].name
                ),
            ));
        }
    };
    let order = parents_first(&joints, root);
    if order.len() != joints.len() {
        let stranded = (0..joints.len()).find(|j| !order.contains(j)).unwrap_or(0);
        return Err(tree_error(
            format!("joint `{}`", joints[stranded].name),
            "the joints form a loop that does not reach the root link".into(),
        ));
    }
    let mut joints: Vec<Joint> = order.iter().map(|&index| joints[index].clone()).collect();
    let joint_by_name: HashMap<String, usize> = joints
        .iter()
        .enumerate()
        .map(|(index, joint)| (joint.name.clone(), index))
        .collect();
    for joint in joints.iter_mut() {
        let Some(urdf_mimic) = urdf_joints
            .iter()
            .find(|j| j.name == joint.name)
            .and_then(|j| j.mimic.as_ref())
        else {
            continue;
        };
        let element = format!("joint `{}` mimic", joint.name);
        let leader = *joint_by_name.get(&urdf_mimic.joint).ok_or_else(|| {
            tree_error(
                element.clone(),
                format!("follows unknown joint `{}`", urdf_mimic.joint),
            )
        })?;
        let multiplier = urdf_mimic.multiplier.unwrap_or(1.0);
        let offset = urdf_mimic.offset.unwrap_or(0.0);
        if !multiplier.is_finite() || !offset.is_finite() {
            return Err(GripperError::new(
                source,
                element,
                GripperErrorKind::InvalidValue("multiplier and offset must be finite".into()),
            ));
        }
        joint.mimic = Some(Mimic {
            leader,
            multiplier,
            offset,
        });
    }
    let mimic_order = leaders_first(&joints).map_err(|index| {
        tree_error(
            format!("joint `{}` mimic", joints[index].name),
            "mimic joints follow each other in a cycle".into(),
        )
    })?;
    Ok(GripperModel {
        name,
        links,
        joints,
        root,
        mimic_order,
    })
}

/// Joint indices in breadth-first order from the root link.
fn parents_first(joints: &[Joint], root: usize) -> Vec<usize> {
    let mut order = Vec::with_capacity(joints.len());
    let mut frontier = vec![root];
    while let Some(link) = frontier.pop() {
        for (index, joint) in joints.iter().enumerate() {
            if joint.parent == link && !order.contains(&index) {
                order.push(index);
                frontier.push(joint.child);
            }
        }
    }
    order
}

/// Mimic joints ordered so that each comes after the joint it follows; `Err(joint)` on a cycle.
fn leaders_first(joints: &[Joint]) -> Result<Vec<usize>, usize> {
    let mut order = Vec::new();
    for start in 0..joints.len() {
        let mut chain = Vec::new();
        let mut current = start;
        while let Some(mimic) = joints[current].mimic {
            if order.contains(&current) {
                break;
            }
            if chain.contains(&current) {
                return Err(start);
            }
            chain.push(current);
            current = mimic.leader;
        }
        for joint in chain.into_iter().rev() {
            if !order.contains(&joint) {
                order.push(joint);
            }
        }
    }
    Ok(order)
}

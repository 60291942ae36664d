//! The kinematic model of a gripper: links with collision shapes, joints, forward kinematics.

use nalgebra::{Unit, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use crate::pose::Pose;

/// One collision shape of a link, placed in the link frame.
#[derive(Clone)]
pub struct CollisionShape {
    /// The pose of the parry `shape` in its link's frame.
    pub origin: Pose,
    /// The pose of the geometry's own frame in its link's frame, as the URDF's `<origin>`
    /// gives it: a box centred and aligned with it, a cylinder or capsule centred on its z
    /// axis, a mesh in its file's (scaled) coordinates. It differs from `origin` where parry's
    /// shape has another axis (cylinders run along parry's y).
    pub geometry_origin: Pose,
    /// What the URDF said it is, for queries and messages.
    pub geometry: CollisionGeometry,
    /// The parry shape, in the shape's own frame.
    pub shape: SharedShape,
}

impl std::fmt::Debug for CollisionShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CollisionShape")
            .field("origin", &self.origin)
            .field("geometry_origin", &self.geometry_origin)
            .field("geometry", &self.geometry)
            .finish_non_exhaustive()
    }
}

/// The kind and size of a collision shape, as the URDF gave it (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum CollisionGeometry {
    /// A box with these full side lengths.
    Box {
        /// Side lengths along x, y, z.
        size: Vector3<f64>,
    },
    /// A cylinder along the shape frame's z axis.
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length along z.
        length: f64,
    },
    /// A capsule along the shape frame's z axis: a cylinder with hemispherical caps.
    Capsule {
        /// Radius.
        radius: f64,
        /// Length of the cylindrical part along z.
        length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A triangle mesh read from a file, scaled.
    Mesh {
        /// The resolved file the mesh was read from.
        path: std::path::PathBuf,
        /// Its triangle count after welding.
        triangles: usize,
    },
}

/// A rigid body of the gripper.
#[derive(Clone, Debug)]
pub struct Link {
    /// The URDF name.
    pub name: String,
    /// Its collision shapes; empty for frames such as a TCP.
    pub collisions: Vec<CollisionShape>,
}

/// How a joint moves its child link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointKind {
    /// Rigidly attached.
    Fixed,
    /// Translation along the unit axis by the joint value (metres).
    Prismatic,
    /// Rotation about the unit axis by the joint value (radians), within limits.
    Revolute,
    /// Rotation about the unit axis without limits.
    Continuous,
}

/// A joint that follows another: `value = multiplier · leader + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mimic {
    /// Index of the joint followed.
    pub leader: usize,
    /// Multiplier (URDF default 1).
    pub multiplier: f64,
    /// Offset (URDF default 0).
    pub offset: f64,
}

/// A joint between a parent and a child link.
#[derive(Clone, Debug)]
pub struct Joint {
    /// The URDF name.
    pub name: String,
    /// How it moves.
    pub kind: JointKind,
    /// Index of the parent link.
    pub parent: usize,
    /// Index of the child link.
    pub child: usize,
    /// The child frame at joint value 0, in the parent frame.
    pub origin: Pose,
    /// Unit axis in the joint frame (ignored for fixed joints).
    pub axis: Unit<Vector3<f64>>,
    /// Lower and upper limits; infinite for continuous joints.
    pub limits: (f64, f64),
    /// Set when the joint follows another.
    pub mimic: Option<Mimic>,
}

impl Joint {
    /// The child frame in the parent frame at joint value `value`.
    pub fn child_in_parent(&self, value: f64) -> Pose {
        match self.kind {
            JointKind::Fixed => self.origin,
            JointKind::Prismatic => self
                .origin
                .compose(&Pose::from_translation(self.axis.into_inner() * value)),
            JointKind::Revolute | JointKind::Continuous => self.origin.compose(&Pose::new(
                Vector3::zeros(),
                UnitQuaternion::from_axis_angle(&self.axis, value),
            )),
        }
    }

    /// Whether the joint has a degree of freedom.
    pub fn is_movable(&self) -> bool {
        self.kind != JointKind::Fixed
    }
}

/// A gripper: a tree of links connected by joints, with a single root link.
///
/// Joints are stored parents first, so forward kinematics is one pass. Immutable once built
/// and `Send + Sync`; share it in an `Arc`.
#[derive(Clone, Debug)]
pub struct GripperModel {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<Joint>,
    pub(crate) root: usize,
    /// The mimic joints, each after the joint it follows.
    pub(crate) mimic_order: Vec<usize>,
}

impl GripperModel {
    /// The robot name of the URDF.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The links, in URDF order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// The joints, parents before children.
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }

    /// Index of the root link, the one that is no joint's child.
    pub fn root(&self) -> usize {
        self.root
    }

    /// Index of the link with this name.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|link| link.name == name)
    }

    /// Index of the joint with this name.
    pub fn joint_index(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|joint| joint.name == name)
    }

    /// Sets every mimic joint for which `follows(joint)` holds from the joint it follows
    /// (chains resolved in order); other values in `values` (one per joint, in
    /// [`GripperModel::joints`] order) stay as given.
    pub fn apply_mimic(&self, values: &mut [f64], follows: impl Fn(usize) -> bool) {
        for &index in &self.mimic_order {
            if let Some(mimic) = self.joints[index].mimic.filter(|_| follows(index)) {
                values[index] = mimic.multiplier * values[mimic.leader] + mimic.offset;
            }
        }
    }

    /// The pose of every link in the root frame, for one value per joint (fixed joints ignore
    /// theirs). Mimic relations are not applied here: see [`GripperModel::apply_mimic`].
    pub fn link_poses(&self, joint_values: &[f64]) -> Vec<Pose> {
        let mut poses = vec![Pose::identity(); self.links.len()];
        for (joint, value) in self.joints.iter().zip(joint_values) {
            poses[joint.child] = poses[joint.parent].compose(&joint.child_in_parent(*value));
        }
        poses
    }

    /// The joint whose child is `link`, `None` for the root.
    pub(crate) fn parent_joint(&self, link: usize) -> Option<usize> {
        self.joints.iter().position(|joint| joint.child == link)
    }

    /// How many joints lie between the root and `link`.
    pub(crate) fn depth(&self, link: usize) -> usize {
        std::iter::successors(self.parent_joint(link), |&joint| {
            self.parent_joint(self.joints[joint].parent)
        })
        .count()
    }

    /// The joint a mimic chain from `joint` ends at: `joint` itself when it follows none.
    pub(crate) fn ultimate_leader(&self, joint: usize) -> usize {
        let mut current = joint;
        // The chains are acyclic (checked at load); the bound only guards the loop.
        for _ in 0..self.joints.len() {
            match self.joints[current].mimic {
                Some(mimic) => current = mimic.leader,
                None => break,
            }
        }
        current
    }

    /// The centre of a link's collision geometry placed at `link_pose`: the mean of the
    /// centres of its shapes' bounding boxes; `None` for a link without shapes.
    pub(crate) fn geometry_centre(&self, link: usize, link_pose: &Pose) -> Option<Vector3<f64>> {
        let shapes = &self.links[link].collisions;
        if shapes.is_empty() {
            return None;
        }
        let sum = shapes
            .iter()
            .map(|shape| {
                let centre = crate::geometry::from_parry_vector(shape.shape.compute_local_aabb().center());
                link_pose.compose(&shape.origin).transform_point(&centre)
            })
            .sum::<Vector3<f64>>();
        Some(sum / shapes.len() as f64)
    }

    /// Whether link `link` moves when joint `joint` moves: the joint's child or below it.
    pub fn is_moved_by(&self, link: usize, joint: usize) -> bool {
        let mut current = link;
        loop {
            match self.joints.iter().position(|j| j.child == current) {
                Some(parent_joint) if parent_joint == joint => return true,
                Some(parent_joint) => current = self.joints[parent_joint].parent,
                None => return false,
            }
        }
    }
}

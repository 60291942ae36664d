//! A gripper ready to grasp: its model with a checked grasp spec, and the link poses of any
//! finger closure.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use nalgebra::{Unit, Vector3};

use super::collision::QueryShapes;
use super::error::{GripperError, GripperErrorKind};
use super::model::{GripperModel, JointKind};
use super::spec::GraspSpec;
use super::urdf::UrdfOptions;
use crate::pose::Pose;

/// One finger, resolved against the model.
#[derive(Clone, Debug)]
pub struct Finger {
    /// The spec's name for it.
    pub name: String,
    /// `(joint index, open value, closed value)` of each joint it drives.
    pub joints: Vec<(usize, f64, f64)>,
    /// The links it moves that have collision shapes.
    pub links: Vec<usize>,
    /// Whether every joint it moves is prismatic, so that its links translate linearly.
    pub is_linear: bool,
}

/// A gripper model with a validated grasp spec. Immutable and `Send + Sync`.
#[derive(Clone, Debug)]
pub struct Gripper {
    model: GripperModel,
    spec: GraspSpec,
    frame_link: usize,
    approach_axis: Unit<Vector3<f64>>,
    fingers: Vec<Finger>,
    /// Joint values of the open gripper before mimic resolution.
    rest_values: Vec<f64>,
    /// Whether each joint is driven by a finger directly.
    finger_driven: Vec<bool>,
    /// The root link's frame in the gripper frame.
    root_in_frame: Pose,
    /// Links with collision shapes that no finger moves (the palm).
    palm_links: Vec<usize>,
    /// The convex stand-ins of the collision shapes, made on first use.
    convex_shapes: OnceLock<Arc<QueryShapes>>,
}

impl Gripper {
    /// Loads a URDF and pairs it with `spec`, or with [`GraspSpec::parallel_jaw_default`]
    /// when `spec` is `None`.
    pub fn from_urdf_file(
        path: &Path,
        spec: Option<GraspSpec>,
        options: &UrdfOptions,
    ) -> Result<Gripper, GripperError> {
        let model = GripperModel::from_urdf_file(path, options)?;
        Self::new(model, spec, &path.display().to_string())
    }

    /// Pairs a model with `spec` (or the parallel-jaw default), checking it: known movable
    /// joints, each in one finger only, open and closed values finite, distinct and within the
    /// joint limits (those of URDF mimic joints are not enforced), a frame link that no finger
    /// moves, a non-zero approach axis.
    pub fn new(model: GripperModel, spec: Option<GraspSpec>, source: &str) -> Result<Gripper, GripperError> {
        let spec = match spec {
            Some(spec) => spec,
            None => GraspSpec::parallel_jaw_default(&model, source)?,
        };
        let bad = |reason: String| GripperError::new(source, "grasp spec", GripperErrorKind::BadSpec(reason));
        let frame_link = model
            .link_index(&spec.frame_link)
            .ok_or_else(|| bad(format!("unknown frame link `{}`", spec.frame_link)))?;
        let axis = Vector3::from(spec.approach_axis);
        let approach_axis = Unit::try_new(axis, 1e-9)
            .filter(|_| axis.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                bad(format!(
                    "approach axis {:?} must be finite and non-zero",
                    spec.approach_axis
                ))
            })?;
        if spec.fingers.is_empty() {
            return Err(bad("no fingers".into()));
        }
        let joint_count = model.joints().len();
        let mut finger_driven = vec![false; joint_count];
        let mut fingers = Vec::with_capacity(spec.fingers.len());
        for finger in &spec.fingers {
            if finger.joints.is_empty() {
                return Err(bad(format!("finger `{}` drives no joint", finger.name)));
            }
            let mut joints = Vec::with_capacity(finger.joints.len());
            for closing in &finger.joints {
                let index = model.joint_index(&closing.joint).ok_or_else(|| {
                    bad(format!(
                        "finger `{}`: unknown joint `{}`",
                        finger.name, closing.joint
                    ))
                })?;
                let joint = &model.joints()[index];
                if !joint.is_movable() {
                    return Err(bad(format!(
                        "finger `{}`: joint `{}` is fixed",
                        finger.name, joint.name
                    )));
                }
                if std::mem::replace(&mut finger_driven[index], true) {
                    return Err(bad(format!("joint `{}` is in two fingers", joint.name)));
                }
                // A URDF mimic joint's limits are not enforced (mimic followers of the Robotiq
                // linkage run outside theirs): only its values must be finite.
                let (lower, upper) = if joint.mimic.is_some() {
                    (f64::NEG_INFINITY, f64::INFINITY)
                } else {
                    joint.limits
                };
                let within = |v: f64| v.is_finite() && v >= lower - 1e-9 && v <= upper + 1e-9;
                if !within(closing.open) || !within(closing.closed) || closing.open == closing.closed {
                    return Err(bad(format!(
                        "finger `{}`: joint `{}` open {} and closed {} must differ and lie within [{lower}, {upper}]",
                        finger.name, joint.name, closing.open, closing.closed
                    )));
                }
                joints.push((index, closing.open, closing.closed));
            }
            fingers.push(Finger {
                name: finger.name.clone(),
                joints,
                links: Vec::new(),
                is_linear: true,
            });
        }
        // Which joints each finger moves: its own and the mimic joints that follow them.
        let moved_joints = |finger: &Finger| -> Vec<usize> {
            let mut moved: Vec<usize> = finger.joints.iter().map(|(index, ..)| *index).collect();
            let mut grew = true;
            while grew {
                grew = false;
                for (index, joint) in model.joints().iter().enumerate() {
                    let follows = joint.mimic.is_some_and(|m| moved.contains(&m.leader));
                    if follows && !finger_driven[index] && !moved.contains(&index) {
                        moved.push(index);
                        grew = true;
                    }
                }
            }
            moved
        };
        for finger in &mut fingers {
            let moved = moved_joints(finger);
            finger.is_linear = moved
                .iter()
                .all(|j| model.joints()[*j].kind == JointKind::Prismatic);
            finger.links = (0..model.links().len())
                .filter(|link| !model.links()[*link].collisions.is_empty())
                .filter(|link| moved.iter().any(|joint| model.is_moved_by(*link, *joint)))
                .collect();
            if moved.iter().any(|joint| model.is_moved_by(frame_link, *joint)) {
                return Err(bad(format!(
                    "finger `{}` moves the frame link `{}`",
                    finger.name, spec.frame_link
                )));
            }
        }
        let palm_links = (0..model.links().len())
            .filter(|link| !model.links()[*link].collisions.is_empty())
            .filter(|link| fingers.iter().all(|finger| !finger.links.contains(link)))
            .collect();
        let mut rest_values: Vec<f64> = model
            .joints()
            .iter()
            .map(|joint| 0.0f64.clamp(joint.limits.0, joint.limits.1))
            .collect();
        for finger in &fingers {
            for &(index, open, _) in &finger.joints {
                rest_values[index] = open;
            }
        }
        let mut gripper = Gripper {
            model,
            spec,
            frame_link,
            approach_axis,
            fingers,
            rest_values,
            finger_driven,
            root_in_frame: Pose::identity(),
            palm_links,
            convex_shapes: OnceLock::new(),
        };
        let open = gripper.joint_values(&vec![0.0; gripper.fingers.len()]);
        gripper.root_in_frame = gripper.model.link_poses(&open)[frame_link].inverse();
        Ok(gripper)
    }

    /// The kinematic model.
    pub fn model(&self) -> &GripperModel {
        &self.model
    }

    /// The grasp spec in use.
    pub fn spec(&self) -> &GraspSpec {
        &self.spec
    }

    /// Index of the gripper-frame link.
    pub fn frame_link(&self) -> usize {
        self.frame_link
    }

    /// The approach direction in the gripper frame.
    pub fn approach_axis(&self) -> &Unit<Vector3<f64>> {
        &self.approach_axis
    }

    /// The fingers.
    pub fn fingers(&self) -> &[Finger] {
        &self.fingers
    }

    /// Links with collision shapes that no finger moves.
    pub fn palm_links(&self) -> &[usize] {
        &self.palm_links
    }

    /// The collision shapes as the evaluator queries them: the link meshes themselves when
    /// `exact_meshes` holds, else their convex hulls or decompositions (see [`QueryShapes`]),
    /// made once per gripper (V-HACD takes up to a second a link) and then shared.
    pub fn query_shapes(&self, exact_meshes: bool) -> Arc<QueryShapes> {
        if exact_meshes {
            return Arc::new(QueryShapes::new(&self.model, true));
        }
        self.convex_shapes
            .get_or_init(|| Arc::new(QueryShapes::new(&self.model, false)))
            .clone()
    }

    /// Every joint value for finger closures `closure` (one per finger, 0 = open, 1 = closed):
    /// finger joints interpolated, mimic joints that no finger drives following their leaders.
    pub fn joint_values(&self, closure: &[f64]) -> Vec<f64> {
        let mut values = self.rest_values.clone();
        for (finger, t) in self.fingers.iter().zip(closure) {
            for &(index, open, closed) in &finger.joints {
                values[index] = open + t * (closed - open);
            }
        }
        self.model
            .apply_mimic(&mut values, |joint| !self.finger_driven[joint]);
        values
    }

    /// The pose of every link in the gripper frame for these joint values.
    pub fn link_poses_in_frame(&self, joint_values: &[f64]) -> Vec<Pose> {
        let mut poses = self.model.link_poses(joint_values);
        for pose in &mut poses {
            *pose = self.root_in_frame.compose(pose);
        }
        poses
    }
}

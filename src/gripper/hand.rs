//! A gripper ready to grasp: its model with a checked grasp spec, and the link poses of any
//! finger closure.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use nalgebra::{Unit, Vector3};
use parry3d_f64::shape::SharedShape;

use super::collision::QueryShapes;
use super::error::GripperError;
use super::model::{GripperModel, JointKind};
use super::spec::{GraspSpec, SpecPart};
use super::urdf::UrdfOptions;
use crate::geometry::{from_parry_pose, from_parry_vector, to_parry_vector};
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

/// How far into its closing a finger is probed for its direction (a fraction of the way).
const CLOSING_PROBE: f64 = 0.02;

/// How far the open gripper's collision geometry reaches along its approach axis, measured
/// from the gripper frame (metres, positive ahead of the frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproachReach {
    /// The farthest point of the open fingers' geometry: their tips.
    pub fingertips: f64,
    /// The farthest point of the palm's geometry (the links no finger moves), its face towards
    /// the fingers; the nearest point of the fingers' geometry when the palm has none.
    pub palm: f64,
}

/// The smallest interval that holds each of `spans`; (∞, −∞) when there are none.
fn span_of(spans: impl Iterator<Item = (f64, f64)>) -> (f64, f64) {
    spans.fold((f64::INFINITY, f64::NEG_INFINITY), |(low, high), (a, b)| {
        (low.min(a), high.max(b))
    })
}

/// The least and the greatest coordinate along `axis` of `shape` placed at `pose`: exact for
/// meshes, convex polyhedra, primitives and compounds of them, the bounding box's otherwise.
fn extent_along(shape: &SharedShape, pose: &Pose, axis: &Vector3<f64>) -> (f64, f64) {
    let along = |point: Vector3<f64>| {
        let x = pose.transform_point(&point).dot(axis);
        (x, x)
    };
    if let Some(mesh) = shape.as_trimesh() {
        return span_of(mesh.vertices().iter().map(|v| along(from_parry_vector(*v))));
    }
    if let Some(compound) = shape.as_compound() {
        return span_of(
            compound.shapes().iter().map(|(part_pose, part)| {
                extent_along(part, &pose.compose(&from_parry_pose(part_pose)), axis)
            }),
        );
    }
    if let Some(support) = shape.as_support_map() {
        let local = to_parry_vector(&(pose.orientation().inverse() * axis));
        return span_of(
            [local, -local]
                .into_iter()
                .map(|direction| along(from_parry_vector(support.local_support_point(direction)))),
        );
    }
    let bounds = shape.compute_local_aabb();
    span_of((0..8).map(|corner| {
        let pick = |bit: usize, k: usize| {
            if corner & bit == 0 {
                bounds.mins[k]
            } else {
                bounds.maxs[k]
            }
        };
        along(Vector3::new(pick(1, 0), pick(2, 1), pick(4, 2)))
    }))
}

/// Fails when a link is moved by two fingers, naming them and the mimic joint that couples
/// them.
fn check_links_moved_once(
    model: &GripperModel,
    spec: &GraspSpec,
    source: &str,
    fingers: &[Finger],
    moved: &[Vec<usize>],
) -> Result<(), GripperError> {
    for (a, first) in fingers.iter().enumerate() {
        for (b, second) in fingers.iter().enumerate().skip(a + 1) {
            let Some(&link) = first.links.iter().find(|link| second.links.contains(link)) else {
                continue;
            };
            // The joints that move the link for each finger; the one that is a mimic follower
            // not listed in its finger is the coupling to name.
            let through = |finger: usize| {
                moved[finger]
                    .iter()
                    .copied()
                    .filter(|&joint| model.is_moved_by(link, joint))
                    .find(|&joint| !fingers[finger].joints.iter().any(|(j, ..)| *j == joint))
            };
            let (follower_finger, other) = if through(b).is_some() { (b, a) } else { (a, b) };
            let coupling = through(follower_finger)
                .map(|joint| {
                    format!(
                        " through joint `{}`, which follows `{}` by mimic: list it in finger `{}`",
                        model.joints()[joint].name,
                        model.joints()[model.ultimate_leader(joint)].name,
                        fingers[other].name
                    )
                })
                .unwrap_or_default();
            return Err(spec.error(
                source,
                SpecPart::Finger(if coupling.is_empty() {
                    follower_finger
                } else {
                    other
                }),
                format!(
                    "link `{}` is moved by finger `{}` and by finger `{}`{coupling}",
                    model.links()[link].name,
                    first.name,
                    second.name
                ),
            ));
        }
    }
    Ok(())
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
    /// Loads a URDF and pairs it with `spec`, or with the spec inferred from the URDF
    /// ([`GraspSpec::infer`]) when `spec` is `None`.
    pub fn from_urdf_file(
        path: &Path,
        spec: Option<GraspSpec>,
        options: &UrdfOptions,
    ) -> Result<Gripper, GripperError> {
        let model = GripperModel::from_urdf_file(path, options)?;
        Self::new(model, spec, &path.display().to_string())
    }

    /// Pairs a model with `spec` (or the inferred one), checking it: known movable joints, each
    /// in one finger only, open and closed values finite, distinct and within the joint limits
    /// (those of URDF mimic joints are not enforced), a frame link that no finger moves, a
    /// finite frame origin, a non-zero approach axis, no link moved by two fingers (a mimic
    /// joint that follows another finger's joint must be listed in its own finger), and no
    /// finger whose closing takes its tip away from the grasp axis. Errors about a spec read
    /// from a file name that file, the line and the finger; `source` names the model.
    pub fn new(model: GripperModel, spec: Option<GraspSpec>, source: &str) -> Result<Gripper, GripperError> {
        let spec = match spec {
            Some(spec) => spec,
            None => GraspSpec::infer(&model, source)?,
        };
        let bad = |part: SpecPart, reason: String| spec.error(source, part, reason);
        let frame_link = model.link_index(&spec.frame_link).ok_or_else(|| {
            bad(
                SpecPart::Whole,
                format!("unknown frame link `{}`", spec.frame_link),
            )
        })?;
        let frame_origin = spec.frame_origin.pose().ok_or_else(|| {
            bad(
                SpecPart::Whole,
                format!("frame origin {:?} must be finite", spec.frame_origin),
            )
        })?;
        let axis = Vector3::from(spec.approach_axis);
        let approach_axis = Unit::try_new(axis, 1e-9)
            .filter(|_| axis.iter().all(|v| v.is_finite()))
            .ok_or_else(|| {
                bad(
                    SpecPart::Whole,
                    format!(
                        "approach axis {:?} must be finite and non-zero",
                        spec.approach_axis
                    ),
                )
            })?;
        if spec.fingers.is_empty() {
            return Err(bad(SpecPart::Whole, "no fingers".into()));
        }
        let joint_count = model.joints().len();
        let mut finger_driven = vec![false; joint_count];
        let mut fingers = Vec::with_capacity(spec.fingers.len());
        for (finger_index, finger) in spec.fingers.iter().enumerate() {
            if finger.joints.is_empty() {
                return Err(bad(SpecPart::Finger(finger_index), "drives no joint".into()));
            }
            let mut joints = Vec::with_capacity(finger.joints.len());
            for (joint_index, closing) in finger.joints.iter().enumerate() {
                let part = SpecPart::Joint(finger_index, joint_index);
                let index = model
                    .joint_index(&closing.joint)
                    .ok_or_else(|| bad(part, format!("unknown joint `{}`", closing.joint)))?;
                let joint = &model.joints()[index];
                if !joint.is_movable() {
                    return Err(bad(part, format!("joint `{}` is fixed", joint.name)));
                }
                if std::mem::replace(&mut finger_driven[index], true) {
                    return Err(bad(part, format!("joint `{}` is in two fingers", joint.name)));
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
                    return Err(bad(
                        part,
                        format!(
                            "joint `{}` open {} and closed {} must differ and lie within [{lower}, {upper}]",
                            joint.name, closing.open, closing.closed
                        ),
                    ));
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
        let moved: Vec<Vec<usize>> = fingers.iter().map(moved_joints).collect();
        for (index, finger) in fingers.iter_mut().enumerate() {
            let moved = &moved[index];
            finger.is_linear = moved
                .iter()
                .all(|j| model.joints()[*j].kind == JointKind::Prismatic);
            finger.links = (0..model.links().len())
                .filter(|link| !model.links()[*link].collisions.is_empty())
                .filter(|link| moved.iter().any(|joint| model.is_moved_by(*link, *joint)))
                .collect();
            if moved.iter().any(|joint| model.is_moved_by(frame_link, *joint)) {
                return Err(bad(
                    SpecPart::Finger(index),
                    format!("moves the frame link `{}`", spec.frame_link),
                ));
            }
        }
        check_links_moved_once(&model, &spec, source, &fingers, &moved)?;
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
        gripper.root_in_frame = gripper.model.link_poses(&open)[frame_link]
            .compose(&frame_origin)
            .inverse();
        gripper.check_closing_directions(source)?;
        Ok(gripper)
    }

    /// Fails when a finger's closing takes its tip away from the other fingers' tips (the mean
    /// of them, the gripper open), naming the finger and the joint whose closing does it.
    /// Grippers with one finger pass.
    fn check_closing_directions(&self, source: &str) -> Result<(), GripperError> {
        let count = self.fingers.len();
        if count < 2 {
            return Ok(());
        }
        let tips: Vec<usize> = self.fingers.iter().map(|finger| self.tip(finger)).collect();
        let tip_centre = |finger: usize, values: &[f64]| {
            let poses = self.link_poses_in_frame(values);
            let tip = tips[finger];
            self.model
                .geometry_centre(tip, &poses[tip])
                .unwrap_or(*poses[tip].position())
        };
        let open = self.joint_values(&vec![0.0; count]);
        let open_tips: Vec<Vector3<f64>> = (0..count).map(|f| tip_centre(f, &open)).collect();
        for (index, finger) in self.fingers.iter().enumerate() {
            let others = open_tips
                .iter()
                .enumerate()
                .filter(|(f, _)| *f != index)
                .map(|(_, p)| *p)
                .sum::<Vector3<f64>>()
                / (count - 1) as f64;
            let distance = |values: &[f64]| (tip_centre(index, values) - others).norm();
            let mut closure = vec![0.0; count];
            closure[index] = CLOSING_PROBE;
            let (start, probed) = (distance(&open), distance(&self.joint_values(&closure)));
            if probed <= start + 1e-9 {
                continue;
            }
            // Name the joint whose closing alone takes the tip away most.
            let away = |&(joint, open_value, closed): &(usize, f64, f64)| {
                let mut values = open.clone();
                values[joint] = open_value + CLOSING_PROBE * (closed - open_value);
                self.model.apply_mimic(&mut values, |j| !self.finger_driven[j]);
                distance(&values)
            };
            let worst = (0..finger.joints.len())
                .max_by(|&a, &b| away(&finger.joints[a]).total_cmp(&away(&finger.joints[b])))
                .unwrap_or(0);
            let (joint, open_value, closed) = finger.joints[worst];
            return Err(self.spec.error(
                source,
                SpecPart::Joint(index, worst),
                format!(
                    "closes away from the other fingers: joint `{}` from open {open_value} towards closed {closed} \
                     takes the finger's tip from {:.1} to {:.1} mm from theirs; swap open and closed",
                    self.model.joints()[joint].name,
                    start * 1e3,
                    probed * 1e3
                ),
            ));
        }
        Ok(())
    }

    /// A finger's tip: its most distal link with collision geometry.
    fn tip(&self, finger: &Finger) -> usize {
        self.model
            .distal_link(finger.links.iter().copied())
            .unwrap_or(self.frame_link)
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

    /// How far the open gripper reaches along its approach axis from the gripper frame: its
    /// fingertips and its palm's face.
    pub fn approach_reach(&self) -> ApproachReach {
        let axis = self.approach_axis.into_inner();
        let open = self.link_poses_in_frame(&self.joint_values(&vec![0.0; self.fingers.len()]));
        let extent = |links: &[usize]| {
            span_of(links.iter().flat_map(|&link| {
                let pose = open[link];
                self.model.links()[link].collisions.iter().map(move |collision| {
                    extent_along(&collision.shape, &pose.compose(&collision.origin), &axis)
                })
            }))
        };
        let finger_links: Vec<usize> = self
            .fingers
            .iter()
            .flat_map(|finger| finger.links.clone())
            .collect();
        let fingers = extent(&finger_links);
        ApproachReach {
            fingertips: fingers.1,
            palm: if self.palm_links.is_empty() {
                fingers.0
            } else {
                extent(&self.palm_links).1
            },
        }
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

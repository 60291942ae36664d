//! A grasp spec inferred from the URDF alone, for grippers with prismatic or revolute fingers
//! and mimic couplings.
//!
//! The reading, in the root frame with every joint at rest (0 clamped into its limits, mimic
//! joints following their leaders):
//! - **The palm** is the root link and every link fixed to it.
//! - **Branches** are the kinematic chains that leave the palm: a movable joint whose parent is
//!   a palm link, with everything below it. Branches without collision geometry (a motor
//!   slider, a virtual actuator) are no part of any finger.
//! - **The approach axis** runs from the centre of the palm's geometry towards the middle of the
//!   fingertips with every finger halfway closed (middles are bounding-box centres, which two
//!   fingers against one do not pull aside): from the palm into the space between the fingers.
//!   A first reading, from the middle of the branches' geometry, finds the fingers.
//! - **Spread joints**, revolute joints turning about (or prismatic joints sliding along) a
//!   direction within 30° of the approach axis, neither open nor close a finger: they stay at
//!   rest. So do continuous joints and joints without finite limits.
//! - **Fingers** are branches, except that branches driven by the same joints (through mimic)
//!   on the same side of the approach axis (their geometry within 30° of azimuth about it) are
//!   one finger: the two knuckles of one side of a four-bar linkage.
//! - **Closing direction**: each joint that closes is moved on its own from rest, and the limit
//!   towards which the finger's tip (the geometry of its most distal link) comes nearer to the
//!   other fingers' tips (the middle of them) is its closed value. A prismatic joint opens to its other limit; a revolute joint opens to its
//!   rest value, or to its other limit when it rests closed.
//! - A joint that follows (by mimic) a joint of another finger is listed in its own finger with
//!   the values the mimic gives at the leader's open and closed values, so that every finger
//!   closes on its own; one that follows a joint of its own finger keeps following it.
//! - **The gripper frame** is a link fixed to the palm named like a tool centre point (`tcp`,
//!   `grasp`, `tool`, `endpoint`, `end_effector`, `gripper_frame`, in its name or in the name
//!   of the joint above it), else the root link moved to the centre of the fingertips of the
//!   open gripper. The approach axis, in that frame, is snapped to a frame axis when within 20°
//!   of it.

use nalgebra::{Unit, Vector3};

use super::error::{GripperError, GripperErrorKind};
use super::model::{GripperModel, JointKind};
use super::spec::{ClosingJoint, FingerSpec, FrameOrigin, GraspSpec};

/// Joints whose axis lies within this angle of the approach axis spread or turn the fingers
/// rather than close them (radians, 30°).
const SPREAD_ANGLE: f64 = std::f64::consts::FRAC_PI_6;

/// Branches driven by the same joints whose geometry lies within this azimuth of each other
/// about the approach axis are one finger (radians, 30°).
const SAME_SIDE: f64 = std::f64::consts::FRAC_PI_6;

/// An approach axis within this angle of an axis of the gripper frame is taken to be that axis
/// (radians, 20°).
const SNAP_ANGLE: f64 = 20.0 * std::f64::consts::PI / 180.0;

/// Geometry nearer than this to the approach axis has no azimuth (metres).
const ON_AXIS: f64 = 1e-3;

/// Name fragments of a tool-centre-point link, in order of preference.
const FRAME_HINTS: [&str; 6] = [
    "tcp",
    "grasp",
    "tool",
    "endpoint",
    "end_effector",
    "gripper_frame",
];

/// A kinematic chain leaving the palm.
struct Branch {
    /// Its links: the child of the joint that leaves the palm and everything below it.
    links: Vec<usize>,
    /// Its movable joints.
    joints: Vec<usize>,
    /// The centre of its geometry at rest (root frame).
    centre: Vector3<f64>,
}

/// The model at rest, and what the inference derives from it.
struct Reading<'a> {
    model: &'a GripperModel,
    /// Every joint at 0 clamped into its limits (before mimic).
    rest: Vec<f64>,
    /// The middle of the space between the fingers and the approach direction (root frame).
    centre: Vector3<f64>,
    approach: Unit<Vector3<f64>>,
}

/// The fingers a reading finds.
struct Fingers {
    /// Per finger, its tip link.
    tips: Vec<usize>,
    /// Per finger, its spec.
    specs: Vec<FingerSpec>,
}

impl GraspSpec {
    /// The spec of a gripper read from its model alone (see the module documentation of
    /// `gripper::infer` for the rules): its fingers, the closing direction of each of their
    /// joints, the gripper frame and the approach axis.
    ///
    /// Fails, saying why and naming the joints concerned, when the model has fewer than two
    /// fingers that close, or when its geometry shows no approach direction; a spec written
    /// by hand is then needed.
    pub fn infer(model: &GripperModel, source: &str) -> Result<GraspSpec, GripperError> {
        let cannot = |reason: String| {
            GripperError::new(
                source,
                "grasp spec",
                GripperErrorKind::BadSpec(format!(
                    "cannot infer a grasp spec: {reason}; give one (a TOML file or inline)"
                )),
            )
        };
        let rest: Vec<f64> = model
            .joints()
            .iter()
            .map(|joint| 0.0f64.clamp(joint.limits.0, joint.limits.1))
            .collect();
        let poses = with_mimic_poses(model, &rest);
        let palm = palm_links(model);
        let branches: Vec<Branch> = (0..model.joints().len())
            .filter(|&j| model.joints()[j].is_movable() && palm.contains(&model.joints()[j].parent))
            .filter_map(|j| {
                let links = model.subtree(model.joints()[j].child);
                let centre = mean(links.iter().filter_map(|&l| model.geometry_centre(l, &poses[l])))?;
                let joints = (0..model.joints().len())
                    .filter(|&k| model.joints()[k].is_movable() && links.contains(&model.joints()[k].child))
                    .collect();
                Some(Branch {
                    links,
                    joints,
                    centre,
                })
            })
            .collect();
        if branches.len() < 2 {
            return Err(cannot(format!(
                "{} movable chain(s) with collision geometry leave the palm `{}`, a gripper needs two",
                branches.len(),
                model.links()[model.root()].name
            )));
        }
        let palm_centre = box_centre(palm.iter().filter_map(|&l| model.geometry_centre(l, &poses[l])))
            .unwrap_or_else(|| *poses[model.root()].position());
        let centre = box_centre(branches.iter().map(|b| b.centre)).unwrap_or(palm_centre);
        let no_direction = || {
            cannot("the fingers' geometry is centred on the palm's, so it shows no approach direction".into())
        };
        let first = Reading {
            model,
            rest,
            centre,
            approach: Unit::try_new(centre - palm_centre, 1e-9).ok_or_else(no_direction)?,
        };
        // The branches' centres lean towards the side with more fingers (two against a thumb):
        // the approach is read again from the fingertips halfway closed, which meet in front of
        // the palm.
        let fingers = first.fingers(&branches).map_err(&cannot)?;
        let halfway = first.fingertip_centre(&fingers, 0.5);
        let reading = Reading {
            approach: Unit::try_new(halfway - palm_centre, 1e-9).ok_or_else(no_direction)?,
            ..first
        };
        let fingers = reading.fingers(&branches).map_err(&cannot)?;
        let (frame_link, frame_origin, frame_pose) = reading.frame(&fingers);
        let local = frame_pose.orientation().inverse() * reading.approach.into_inner();
        let mut spec = GraspSpec::new(
            model.links()[frame_link].name.clone(),
            snapped(local).into(),
            fingers.specs,
        );
        spec.frame_origin = frame_origin;
        Ok(spec)
    }
}

impl Reading<'_> {
    /// The fingers, their tips and specs; fails (saying why) with fewer than two that close.
    fn fingers(&self, branches: &[Branch]) -> Result<Fingers, String> {
        let model = self.model;
        let rest_poses = with_mimic_poses(model, &self.rest);
        let closing: Vec<bool> = (0..model.joints().len())
            .map(|j| self.may_close(j, &rest_poses))
            .collect();
        let groups = self.group(branches, &closing);
        let tips: Vec<usize> = groups.iter().map(|g| self.tip(branches, g)).collect();
        let specs = self.finger_specs(branches, &groups, &tips, &closing);
        let mut fingers = Fingers {
            tips: Vec::new(),
            specs: Vec::new(),
        };
        for (tip, spec) in tips.into_iter().zip(specs) {
            if !spec.joints.is_empty() {
                fingers.tips.push(tip);
                fingers.specs.push(spec);
            }
        }
        if fingers.specs.len() < 2 {
            let may_close: Vec<&str> = (0..model.joints().len())
                .filter(|&j| closing[j])
                .map(|j| model.joints()[j].name.as_str())
                .collect();
            return Err(format!(
                "{} finger(s) close (joints that may close: {})",
                fingers.specs.len(),
                if may_close.is_empty() {
                    "none".to_owned()
                } else {
                    may_close.join(", ")
                }
            ));
        }
        Ok(fingers)
    }

    /// The joint values with every finger closed by `closure` (0 open, 1 closed) as its spec
    /// says, mimic joints of no finger following their leaders.
    fn closed_by(&self, specs: &[FingerSpec], closure: f64) -> Vec<f64> {
        let mut values = self.rest.clone();
        let mut listed = vec![false; values.len()];
        for joint in specs.iter().flat_map(|finger| &finger.joints) {
            if let Some(j) = self.model.joint_index(&joint.joint) {
                values[j] = joint.open + closure * (joint.closed - joint.open);
                listed[j] = true;
            }
        }
        self.model.apply_mimic(&mut values, |j| !listed[j]);
        values
    }

    /// The middle of the fingertips with every finger closed by `closure`.
    fn fingertip_centre(&self, fingers: &Fingers, closure: f64) -> Vector3<f64> {
        let poses = self.model.link_poses(&self.closed_by(&fingers.specs, closure));
        box_centre(fingers.tips.iter().map(|&tip| self.tip_centre(tip, &poses))).unwrap_or(self.centre)
    }

    fn tip_centre(&self, tip: usize, poses: &[crate::pose::Pose]) -> Vector3<f64> {
        self.model
            .geometry_centre(tip, &poses[tip])
            .unwrap_or(*poses[tip].position())
    }

    /// Whether joint `j` may open or close a finger: movable with finite limits, not continuous,
    /// and not a spread joint.
    fn may_close(&self, j: usize, poses: &[crate::pose::Pose]) -> bool {
        let joint = &self.model.joints()[j];
        let (lower, upper) = joint.limits;
        let bounded = lower.is_finite() && upper.is_finite() && lower < upper;
        if !bounded || !matches!(joint.kind, JointKind::Prismatic | JointKind::Revolute) {
            return false;
        }
        let axis = poses[joint.parent].orientation() * joint.origin.orientation() * joint.axis.into_inner();
        let cos = axis.dot(&self.approach).abs().min(1.0);
        cos.acos() > SPREAD_ANGLE
    }

    /// The fingers: indices of branches, grouped as the module documentation says.
    fn group(&self, branches: &[Branch], closing: &[bool]) -> Vec<Vec<usize>> {
        let drivers: Vec<Vec<usize>> = branches
            .iter()
            .map(|branch| {
                let mut leaders: Vec<usize> = branch
                    .joints
                    .iter()
                    .filter(|&&j| closing[j])
                    .map(|&j| self.model.ultimate_leader(j))
                    .collect();
                leaders.sort_unstable();
                leaders.dedup();
                leaders
            })
            .collect();
        let (t1, t2) = tangent_basis(&self.approach);
        let azimuth = |branch: &Branch| {
            let radial = branch.centre - self.centre;
            let radial = radial - self.approach.into_inner() * radial.dot(&self.approach);
            (radial.norm() > ON_AXIS).then(|| radial.dot(&t2).atan2(radial.dot(&t1)))
        };
        let mut fingers: Vec<Vec<usize>> = Vec::new();
        for (index, branch) in branches.iter().enumerate() {
            let joins = |finger: &&mut Vec<usize>| {
                let first = finger[0];
                let side = match (azimuth(branch), azimuth(&branches[first])) {
                    (Some(a), Some(b)) => angle_between(a, b) < SAME_SIDE,
                    _ => false,
                };
                side && !drivers[index].is_empty() && drivers[index] == drivers[first]
            };
            match fingers.iter_mut().find(joins) {
                Some(finger) => finger.push(index),
                None => fingers.push(vec![index]),
            }
        }
        fingers
    }

    /// The finger's tip: its most distal link with geometry.
    fn tip(&self, branches: &[Branch], finger: &[usize]) -> usize {
        let links = finger.iter().flat_map(|&b| branches[b].links.iter().copied());
        self.model
            .distal_link(links)
            .unwrap_or(branches[finger[0]].links[0])
    }

    /// The open and closed values of joint `j`, measured on the tip `tip` against `target`
    /// (the middle of the other fingers' tips); `None` when moving it does not bring the tip
    /// nearer to the target in either direction.
    fn open_closed(&self, j: usize, tip: usize, target: &Vector3<f64>) -> Option<(f64, f64)> {
        let joint = &self.model.joints()[j];
        let (lower, upper) = joint.limits;
        let rest = self.rest[j];
        let step = 1e-3 * (upper - lower);
        let at = |value: f64| {
            let mut values = self.rest.clone();
            values[j] = value;
            (self.tip_centre(tip, &with_mimic_poses(self.model, &values)) - target).norm()
        };
        let still = at(rest);
        let nearer = |value: f64| still - at(value) > 1e-9 * (1.0 + still);
        let prismatic = joint.kind == JointKind::Prismatic;
        if rest - lower > step && upper - rest > step {
            let closed = if nearer(rest + step) {
                upper
            } else if nearer(rest - step) {
                lower
            } else {
                return None;
            };
            let other = if closed == upper { lower } else { upper };
            return Some((if prismatic { other } else { rest }, closed));
        }
        let (end, other) = if rest - lower <= upper - rest {
            (lower, upper)
        } else {
            (upper, lower)
        };
        let toward_other = end + step * (other - end).signum();
        if nearer(toward_other) {
            Some((end, other))
        } else if at(toward_other) - still > 1e-9 * (1.0 + still) {
            Some((other, end))
        } else {
            None
        }
    }

    /// The spec of each finger: its joints that close on their own, and the joints it moves
    /// that follow another finger's.
    fn finger_specs(
        &self,
        branches: &[Branch],
        fingers: &[Vec<usize>],
        tips: &[usize],
        closing: &[bool],
    ) -> Vec<FingerSpec> {
        let joints_of = |finger: &[usize]| -> Vec<usize> {
            let mut joints: Vec<usize> = finger.iter().flat_map(|&b| branches[b].joints.clone()).collect();
            joints.sort_unstable();
            joints
        };
        // Each finger closes towards the middle of the other fingers' tips at rest.
        let rest_poses = with_mimic_poses(self.model, &self.rest);
        let tip_points: Vec<Vector3<f64>> = tips
            .iter()
            .map(|&tip| self.tip_centre(tip, &rest_poses))
            .collect();
        let targets: Vec<Vector3<f64>> = (0..tips.len())
            .map(|f| {
                let others = tip_points
                    .iter()
                    .enumerate()
                    .filter(|(g, _)| *g != f)
                    .map(|(_, p)| *p);
                mean(others).unwrap_or(self.centre)
            })
            .collect();
        // The joints that close on their own, with their values, measured on their finger.
        let mut leaders: Vec<Option<(f64, f64)>> = vec![None; self.model.joints().len()];
        for ((finger, &tip), target) in fingers.iter().zip(tips).zip(&targets) {
            for j in joints_of(finger) {
                if closing[j] && self.model.joints()[j].mimic.is_none() {
                    leaders[j] = self.open_closed(j, tip, target);
                }
            }
        }
        fingers
            .iter()
            .zip(tips)
            .zip(&targets)
            .map(|((finger, &tip), target)| {
                let own = joints_of(finger);
                let mut joints = Vec::new();
                for &j in own.iter().filter(|&&j| closing[j]) {
                    let leader = self.model.ultimate_leader(j);
                    let values = if leader == j {
                        leaders[j]
                    } else if own.contains(&leader) && leaders[leader].is_some() {
                        // It follows a joint of its own finger, and keeps following it.
                        continue;
                    } else {
                        // It follows a joint of another finger (or of none): listed here with
                        // the values its mimic gives, so that each finger closes on its own.
                        leaders[leader]
                            .or_else(|| self.open_closed(leader, tip, target))
                            .map(|(open, closed)| {
                                (
                                    self.follower_value(j, leader, open),
                                    self.follower_value(j, leader, closed),
                                )
                            })
                    };
                    if let Some((open, closed)) = values.filter(|(open, closed)| open != closed) {
                        joints.push(ClosingJoint {
                            joint: self.model.joints()[j].name.clone(),
                            open,
                            closed,
                        });
                    }
                }
                let first_link = branches[finger[0]].links[0];
                FingerSpec {
                    name: self.model.links()[first_link].name.clone(),
                    joints,
                }
            })
            .collect()
    }

    /// The value of mimic joint `j` when its ultimate leader `leader` is at `value`.
    fn follower_value(&self, j: usize, leader: usize, value: f64) -> f64 {
        let mut values = self.rest.clone();
        values[leader] = value;
        self.model.apply_mimic(&mut values, |_| true);
        values[j]
    }

    /// The frame link, the gripper frame relative to it, and the gripper frame in the root
    /// frame.
    fn frame(&self, fingers: &Fingers) -> (usize, FrameOrigin, crate::pose::Pose) {
        let model = self.model;
        let poses = model.link_poses(&self.closed_by(&fingers.specs, 0.0));
        let named_like = |link: usize, hint: &str| {
            let joint_name = model
                .parent_joint(link)
                .map_or("", |j| model.joints()[j].name.as_str());
            [model.links()[link].name.as_str(), joint_name]
                .iter()
                .any(|name| name.to_lowercase().contains(hint))
        };
        let palm = palm_links(model);
        if let Some(link) = FRAME_HINTS
            .iter()
            .find_map(|hint| palm.iter().copied().find(|&l| named_like(l, hint)))
        {
            return (link, FrameOrigin::default(), poses[link]);
        }
        let root = model.root();
        let between = self.fingertip_centre(fingers, 0.0);
        // To the nanometre, so that a symmetric gripper's frame reads as such.
        let in_root = poses[root]
            .inverse()
            .transform_point(&between)
            .map(|v| (v * 1e9).round() / 1e9 + 0.0);
        let origin = FrameOrigin {
            xyz: in_root.into(),
            rpy: [0.0; 3],
        };
        let pose = poses[root].compose(&crate::pose::Pose::from_translation(in_root));
        (root, origin, pose)
    }
}

impl GripperModel {
    /// The most distal of `links` with collision geometry (the first of equal depth).
    pub(crate) fn distal_link(&self, links: impl Iterator<Item = usize>) -> Option<usize> {
        links
            .filter(|&link| !self.links[link].collisions.is_empty())
            .fold(None, |best: Option<usize>, link| match best {
                Some(b) if self.depth(b) >= self.depth(link) => Some(b),
                _ => Some(link),
            })
    }

    /// `link` and every link below it.
    pub(crate) fn subtree(&self, link: usize) -> Vec<usize> {
        let mut links = vec![link];
        let mut next = 0;
        while next < links.len() {
            let parent = links[next];
            links.extend(
                self.joints()
                    .iter()
                    .filter(|j| j.parent == parent)
                    .map(|j| j.child),
            );
            next += 1;
        }
        links
    }
}

/// The palm: the root link and every link fixed to it.
pub(crate) fn palm_links(model: &GripperModel) -> Vec<usize> {
    let mut links = vec![model.root()];
    let mut next = 0;
    while next < links.len() {
        let parent = links[next];
        links.extend(
            model
                .joints()
                .iter()
                .filter(|j| j.parent == parent && !j.is_movable())
                .map(|j| j.child),
        );
        next += 1;
    }
    links
}

/// Link poses in the root frame with every mimic joint following its leader.
fn with_mimic_poses(model: &GripperModel, values: &[f64]) -> Vec<crate::pose::Pose> {
    let mut values = values.to_vec();
    model.apply_mimic(&mut values, |_| true);
    model.link_poses(&values)
}

fn mean(points: impl Iterator<Item = Vector3<f64>>) -> Option<Vector3<f64>> {
    let (sum, count) = points.fold((Vector3::zeros(), 0usize), |(sum, n), p| (sum + p, n + 1));
    (count > 0).then(|| sum / count as f64)
}

/// The centre of the bounding box of `points`: the middle of the space between the fingers,
/// where two fingers on one side and one on the other pull a mean off centre.
pub(crate) fn box_centre(points: impl Iterator<Item = Vector3<f64>>) -> Option<Vector3<f64>> {
    let mut bounds: Option<(Vector3<f64>, Vector3<f64>)> = None;
    for p in points {
        bounds = Some(match bounds {
            None => (p, p),
            Some((low, high)) => (low.inf(&p), high.sup(&p)),
        });
    }
    bounds.map(|(low, high)| 0.5 * (low + high))
}

/// Two unit vectors completing `axis` to a right-handed basis.
fn tangent_basis(axis: &Unit<Vector3<f64>>) -> (Vector3<f64>, Vector3<f64>) {
    let helper = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = axis.cross(&helper).normalize();
    (t1, axis.cross(&t1))
}

/// The difference of two angles, in [0, π].
fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::TAU);
    d.min(std::f64::consts::TAU - d)
}

/// `axis` normalised, or the nearest frame axis (±x, ±y, ±z) when within [`SNAP_ANGLE`].
fn snapped(axis: Vector3<f64>) -> Vector3<f64> {
    let axis = axis.normalize();
    let largest = axis.iamax();
    if axis[largest].abs() >= SNAP_ANGLE.cos() {
        let mut snapped = Vector3::zeros();
        snapped[largest] = axis[largest].signum();
        snapped
    } else {
        axis
    }
}

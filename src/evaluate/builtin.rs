//! The built-in evaluator: a URDF gripper closed onto a mesh object with parry, then the Grasp
//! Wrench Space quality.
//!
//! For a grasp pose: the opened gripper is placed at the pose; any of its shapes touching or
//! intersecting the object or inside it is a [`GraspStatus::Collision`]. Each finger then
//! closes on its own to its exact time of impact (the object stays put, as in GraspIt!'s
//! autoGrasp and Dex-Net's jaws). A finger that closes fully without touching, or fewer than two
//! contacts in all, gives [`GraspStatus::NoContact`].
//!
//! The contacts are the points of parry contact manifolds within the contact prediction, each
//! with the normal of the feature that touches (the object's face normal where an object face
//! touches, the finger face's own where it rests on an object edge or vertex; see the
//! `contacts` module). Each finger's are reduced to a few representative points. The palm (the
//! links no finger moves) adds its contacts as one more such group when it lies within the
//! contact prediction of the object after the fingers closed: a power grasp holds the object
//! against the palm. It only adds to the fingers' contacts: every finger must still touch. All
//! go to [`quality::evaluate`](crate::quality::evaluate) with the object's centre of mass as
//! torque reference and its ρ as torque scale; ε = 0 gives [`GraspStatus::NoForceClosure`].

use std::sync::Arc;

use super::closing::{
    ClosingResolution, MovingShape, inside_object, linear_time_of_impact, scanned_time_of_impact,
};
use super::contacts::{SurfaceNormals, TouchingPoint, representative_contacts, touching_points};
use super::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};
use crate::geometry::{to_parry_pose, to_parry_vector};
use crate::gripper::{CollisionShape, Gripper};
use crate::object::GraspObject;
use crate::pose::Pose;
use crate::quality::{self, GwsParams};

/// Settings of the built-in evaluator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuiltinOptions {
    /// Friction, cone edges, soft-finger model and method of the quality; its torque
    /// reference and scale are replaced by the object's centre of mass and ρ.
    pub gws: GwsParams,
    /// Contact points within this distance of the object count (metres).
    pub contact_prediction: f64,
    /// At most this many representative contacts per finger (at least 1).
    pub contacts_per_finger: usize,
    /// Scan step of non-prismatic fingers: the largest motion of a shape point between two
    /// intersection tests (metres).
    pub closing_step: f64,
    /// Where the bisection of a non-prismatic finger's impact stops (metres of motion).
    pub closing_tolerance: f64,
}

impl Default for BuiltinOptions {
    /// μ = 0.5 with 8 cone edges, 0.5 mm contact prediction, 4 contacts per finger, 1 mm scan
    /// steps refined to 1 µm.
    fn default() -> Self {
        Self {
            gws: GwsParams::default(),
            contact_prediction: 5e-4,
            contacts_per_finger: 4,
            closing_step: 1e-3,
            closing_tolerance: 1e-6,
        }
    }
}

/// The built-in evaluator of a gripper on an object. `Send + Sync`; cheap to clone.
#[derive(Clone)]
pub struct BuiltinEvaluator {
    gripper: Arc<Gripper>,
    object: Arc<GraspObject>,
    surface: Arc<SurfaceNormals>,
    options: BuiltinOptions,
}

impl BuiltinEvaluator {
    /// An evaluator of `gripper` on `object`; fails when the options are out of range.
    pub fn new(
        gripper: Arc<Gripper>,
        object: Arc<GraspObject>,
        options: BuiltinOptions,
    ) -> Result<BuiltinEvaluator, EvaluateError> {
        let mut options = options;
        options.gws.torque_reference = object.center_of_mass();
        options.gws.torque_scale = object.torque_scale();
        options.gws.validate()?;
        let positive = |value: f64| value.is_finite() && value > 0.0;
        let non_negative = |value: f64| value.is_finite() && value >= 0.0;
        let checks = [
            (
                "contact_prediction",
                options.contact_prediction,
                ">= 0",
                non_negative(options.contact_prediction),
            ),
            (
                "closing_step",
                options.closing_step,
                "> 0",
                positive(options.closing_step),
            ),
            (
                "closing_tolerance",
                options.closing_tolerance,
                "> 0",
                positive(options.closing_tolerance),
            ),
        ];
        if let Some((name, value, domain, _)) = checks.iter().find(|check| !check.3) {
            return Err(EvaluateError::InvalidOptions(format!(
                "{name} is {value}; it must be finite and {domain}"
            )));
        }
        if options.contacts_per_finger == 0 {
            return Err(EvaluateError::InvalidOptions(
                "contacts_per_finger is 0; it must be at least 1".into(),
            ));
        }
        Ok(BuiltinEvaluator {
            gripper,
            surface: Arc::new(SurfaceNormals::new(&object)),
            object,
            options,
        })
    }

    /// The gripper.
    pub fn gripper(&self) -> &Arc<Gripper> {
        &self.gripper
    }

    /// The object.
    pub fn object(&self) -> &Arc<GraspObject> {
        &self.object
    }

    /// The options in force (torque reference and scale set from the object).
    pub fn options(&self) -> &BuiltinOptions {
        &self.options
    }

    /// Every collision shape of `links` with its pose in the object frame.
    fn placed_shapes<'a>(
        &'a self,
        grasp: &Pose,
        links: &[usize],
        link_poses: &[Pose],
    ) -> impl Iterator<Item = (&'a CollisionShape, Pose)> + 'a {
        let model = self.gripper.model();
        let placed: Vec<(usize, Pose)> = links
            .iter()
            .map(|&link| (link, grasp.compose(&link_poses[link])))
            .collect();
        placed.into_iter().flat_map(move |(link, link_pose)| {
            model.links()[link]
                .collisions
                .iter()
                .map(move |collision| (collision, link_pose.compose(&collision.origin)))
        })
    }

    /// Whether the opened gripper at `grasp` touches or encloses the object, or is inside it.
    fn collides(&self, grasp: &Pose, link_poses: &[Pose]) -> Result<bool, EvaluateError> {
        let all_links: Vec<usize> = (0..self.gripper.model().links().len()).collect();
        let object_pose = parry3d_f64::math::Pose::IDENTITY;
        let com = to_parry_vector(&self.object.center_of_mass());
        for (collision, pose) in self.placed_shapes(grasp, &all_links, link_poses) {
            // The cheap tests first: a shape whose origin is inside the object (a deep
            // penetration, where the surface-pair search of the intersection test is costly),
            // then the object inside a shape's bounding box.
            if inside_object(&self.object, pose.position()) {
                return Ok(true);
            }
            let parry_pose = to_parry_pose(&pose);
            let encloses_object = collision
                .shape
                .compute_aabb(&parry_pose)
                .contains_local_point(com)
                && collision.shape.contains_point(&parry_pose, com);
            let hit = encloses_object
                || parry3d_f64::query::intersection_test(
                    &parry_pose,
                    collision.shape.as_ref(),
                    &object_pose,
                    self.object.trimesh(),
                )
                .map_err(|unsupported| EvaluateError::Geometry(format!("{unsupported:?}")))?
                .intersecting;
            if hit {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The contacts of every shape of `links` (at `link_poses`, gripper frame) with the object.
    fn touching(
        &self,
        grasp: &Pose,
        links: &[usize],
        link_poses: &[Pose],
    ) -> Result<Vec<TouchingPoint>, EvaluateError> {
        let mut patch = Vec::new();
        for (collision, pose) in self.placed_shapes(grasp, links, link_poses) {
            touching_points(
                collision.shape.as_ref(),
                &pose,
                &self.object,
                &self.surface,
                self.options.contact_prediction,
                &mut patch,
            )?;
        }
        Ok(patch)
    }
}

impl GraspEvaluator for BuiltinEvaluator {
    fn evaluate(&self, grasp: &Pose) -> Result<GraspEvaluation, EvaluateError> {
        if !grasp
            .position()
            .iter()
            .chain(grasp.orientation().coords.iter())
            .all(|v| v.is_finite())
        {
            return Err(EvaluateError::InvalidPose("NaN or infinite component".into()));
        }
        let fingers = self.gripper.fingers();
        let mut closure = vec![0.0; fingers.len()];
        let open_poses = self
            .gripper
            .link_poses_in_frame(&self.gripper.joint_values(&closure));
        if self.collides(grasp, &open_poses)? {
            return Ok(GraspEvaluation::rejected(
                GraspStatus::Collision,
                self.gripper.joint_values(&closure),
            ));
        }
        let resolution = ClosingResolution {
            step: self.options.closing_step,
            tolerance: self.options.closing_tolerance,
        };
        let mut all_touch = true;
        for (index, finger) in fingers.iter().enumerate() {
            // The pose of each of this finger's shapes at closure t, the other fingers open.
            let shapes: Vec<(&CollisionShape, usize)> = finger
                .links
                .iter()
                .flat_map(|&link| {
                    self.gripper.model().links()[link]
                        .collisions
                        .iter()
                        .map(move |c| (c, link))
                })
                .collect();
            let pose_functions: Vec<Box<dyn Fn(f64) -> Pose + '_>> = shapes
                .iter()
                .map(|&(collision, link)| {
                    let gripper = &self.gripper;
                    let finger_count = fingers.len();
                    Box::new(move |t: f64| {
                        let mut closure = vec![0.0; finger_count];
                        closure[index] = t;
                        let poses = gripper.link_poses_in_frame(&gripper.joint_values(&closure));
                        grasp.compose(&poses[link]).compose(&collision.origin)
                    }) as Box<dyn Fn(f64) -> Pose + '_>
                })
                .collect();
            let moving: Vec<MovingShape> = shapes
                .iter()
                .zip(&pose_functions)
                .map(|(&(collision, _), pose_at)| MovingShape {
                    shape: collision.shape.as_ref(),
                    pose_at: pose_at.as_ref(),
                    radius: collision.shape.compute_local_bounding_sphere().radius(),
                })
                .collect();
            let impact = if finger.is_linear {
                linear_time_of_impact(&moving, &self.object)?
            } else {
                scanned_time_of_impact(&moving, &self.object, resolution)?
            };
            match impact {
                Some(t) => closure[index] = t,
                None => {
                    closure[index] = 1.0;
                    all_touch = false;
                }
            }
        }
        let joint_values = self.gripper.joint_values(&closure);
        if !all_touch {
            return Ok(GraspEvaluation::rejected(GraspStatus::NoContact, joint_values));
        }
        let final_poses = self.gripper.link_poses_in_frame(&joint_values);
        let mut contacts = Vec::new();
        for finger in fingers {
            let patch = self.touching(grasp, &finger.links, &final_poses)?;
            if patch.is_empty() {
                return Ok(GraspEvaluation::rejected(GraspStatus::NoContact, joint_values));
            }
            contacts.extend(representative_contacts(&patch, self.options.contacts_per_finger));
        }
        // The palm (every link no finger moves) as one more patch, when it touches.
        let palm = self.touching(grasp, self.gripper.palm_links(), &final_poses)?;
        contacts.extend(representative_contacts(&palm, self.options.contacts_per_finger));
        if contacts.len() < 2 {
            return Ok(GraspEvaluation::rejected(GraspStatus::NoContact, joint_values));
        }
        let result = quality::evaluate(&contacts, &self.options.gws)?;
        Ok(GraspEvaluation::scored(result.epsilon, contacts, joint_values))
    }
}

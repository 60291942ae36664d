//! The built-in evaluator: a URDF gripper closed onto a mesh object with parry, then the Grasp
//! Wrench Space quality.
//!
//! For a grasp pose: the opened gripper is placed at the pose; any of its shapes touching or
//! intersecting the object or inside it is a [`GraspStatus::Collision`]. Each finger then closes
//! on its own, in the spec's order, to its first contact with the object, the palm or another
//! finger (at that finger's current closure); the object stays put, as in GraspIt!'s autoGrasp
//! and Dex-Net's jaws. A finger that closes fully without touching anything, or that stops on
//! the palm or another finger before it reaches the object (it cannot press on the object),
//! gives [`GraspStatus::NoContact`], as do fewer than two contacts in all.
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
//!
//! The gripper's link meshes are queried as their convex hulls or convex decompositions
//! ([`QueryShapes`]) unless [`BuiltinOptions::exact_link_meshes`] is set; the object is always
//! its exact triangle mesh.

use std::sync::Arc;

use super::closing::{
    ClosingPlan, ClosingResolution, Impact, Obstacle, Stop, advancing_time_of_impact, inside_object,
    linear_time_of_impact, mover_poses, near_object,
};
use super::contacts::{SurfaceNormals, TouchingPoint, representative_contacts, touching_points};
use super::proximity::intersects_object;
use super::{EvaluateError, GraspEvaluation, GraspEvaluator, GraspStatus};
use crate::geometry::{to_parry_pose, to_parry_vector};
use crate::gripper::{Gripper, QueryShape, QueryShapes};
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
    /// Reach of a non-prismatic finger's closing steps: gaps up to this size between a finger
    /// shape and what it may hit are measured exactly, and a farther shape advances by this
    /// much per step (metres).
    pub closing_step: f64,
    /// A non-prismatic finger stops when it comes this close to what it hits (metres).
    pub closing_tolerance: f64,
    /// Query the link meshes themselves rather than their convex hulls or decompositions
    /// (slower; contacts then lie on the meshes' own faces).
    pub exact_link_meshes: bool,
}

impl Default for BuiltinOptions {
    /// μ = 0.5 with 8 cone edges, 0.5 mm contact prediction, 4 contacts per finger, closing
    /// steps reaching 5 mm that stop within 1 µm, convex stand-ins of the link meshes.
    fn default() -> Self {
        Self {
            gws: GwsParams::default(),
            contact_prediction: 5e-4,
            contacts_per_finger: 4,
            closing_step: 5e-3,
            closing_tolerance: 1e-6,
            exact_link_meshes: false,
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
    shapes: Arc<QueryShapes>,
    plan: Arc<ClosingPlan>,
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
        let shapes = gripper.query_shapes(options.exact_link_meshes);
        let plan = Arc::new(ClosingPlan::new(&gripper, &shapes)?);
        Ok(BuiltinEvaluator {
            gripper,
            surface: Arc::new(SurfaceNormals::new(&object)),
            object,
            options,
            shapes,
            plan,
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

    /// The gripper's collision shapes as this evaluator queries them.
    pub fn query_shapes(&self) -> &Arc<QueryShapes> {
        &self.shapes
    }

    /// Every collision shape of `links` with its pose in the object frame.
    fn placed_shapes<'a>(
        &'a self,
        grasp: &Pose,
        links: &[usize],
        link_poses: &[Pose],
    ) -> impl Iterator<Item = (&'a QueryShape, Pose)> + 'a {
        let placed: Vec<(usize, Pose)> = links
            .iter()
            .map(|&link| (link, grasp.compose(&link_poses[link])))
            .collect();
        placed.into_iter().flat_map(move |(link, link_pose)| {
            self.shapes.shapes()[self.shapes.of_link(link)]
                .iter()
                .map(move |shape| (shape, link_pose.compose(&shape.origin)))
        })
    }

    /// Whether the opened gripper at `grasp` touches or encloses the object, or is inside it.
    fn collides(&self, grasp: &Pose, link_poses: &[Pose]) -> Result<bool, EvaluateError> {
        let all_links: Vec<usize> = (0..self.gripper.model().links().len()).collect();
        let com = to_parry_vector(&self.object.center_of_mass());
        for (collision, pose) in self.placed_shapes(grasp, &all_links, link_poses) {
            // The cheap tests first: a bounding sphere clear of the object's box, then the
            // object inside a shape's bounding box, then the shape crossing the object's
            // surface. A shape that does not cross it is wholly inside or outside the object:
            // one point of it tells which.
            if !near_object(collision, &pose, &self.object) {
                continue;
            }
            let parry_pose = to_parry_pose(&pose);
            let encloses_object = collision
                .shape
                .compute_aabb(&parry_pose)
                .contains_local_point(com)
                && collision.shape.contains_point(&parry_pose, com);
            if encloses_object
                || intersects_object(collision, &pose, &self.object)?
                || inside_object(&self.object, &pose.transform_point(&collision.surface_point))
            {
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Closes finger `index` from the current closures `closure` (whose link poses are
    /// `link_poses`) to where it stops, if it does.
    fn close_finger(
        &self,
        grasp: &Pose,
        index: usize,
        closure: &[f64],
        link_poses: &[Pose],
    ) -> Result<Option<Impact>, EvaluateError> {
        let finger = &self.gripper.fingers()[index];
        let movers = &self.plan.movers[index];
        let shapes = self.shapes.shapes();
        let obstacles: Vec<Obstacle> = (0..shapes.len())
            .filter(|&shape| movers.iter().any(|mover| self.plan.is_tested(mover.shape, shape)))
            .map(|shape| Obstacle {
                index: shape,
                shape: &shapes[shape],
                pose: grasp
                    .compose(&link_poses[shapes[shape].link])
                    .compose(&shapes[shape].origin),
            })
            .collect();
        let mut closure = closure.to_vec();
        // The pose of every link (object frame) at closure t.
        let mut link_poses_at = |t: f64| {
            closure[index] = t;
            let mut poses = self
                .gripper
                .link_poses_in_frame(&self.gripper.joint_values(&closure));
            for pose in &mut poses {
                *pose = grasp.compose(pose);
            }
            poses
        };
        if finger.is_linear {
            let (mut start, mut end) = (Vec::new(), Vec::new());
            mover_poses(&self.shapes, movers, &link_poses_at(0.0), &mut start);
            mover_poses(&self.shapes, movers, &link_poses_at(1.0), &mut end);
            linear_time_of_impact(
                &self.shapes,
                movers,
                &start,
                &end,
                &obstacles,
                &self.plan,
                &self.object,
            )
        } else {
            let resolution = ClosingResolution {
                reach: self.options.closing_step,
                tolerance: self.options.closing_tolerance,
            };
            advancing_time_of_impact(
                &self.shapes,
                movers,
                &mut link_poses_at,
                &obstacles,
                &self.plan,
                &self.object,
                resolution,
            )
        }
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
                collision,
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
    fn approach_axis(&self) -> Option<nalgebra::Unit<nalgebra::Vector3<f64>>> {
        Some(*self.gripper.approach_axis())
    }

    fn approach_reach(&self) -> Option<crate::gripper::ApproachReach> {
        Some(self.gripper.approach_reach())
    }

    fn gripper(&self) -> Option<&Gripper> {
        Some(&self.gripper)
    }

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
        let mut all_touch = true;
        let mut link_poses = open_poses;
        for index in 0..fingers.len() {
            match self.close_finger(grasp, index, &closure, &link_poses)? {
                Some(Impact { t, stop }) => {
                    closure[index] = t;
                    // A finger stopped by the palm or another finger cannot press on the object.
                    all_touch &= stop == Stop::Object;
                }
                None => {
                    closure[index] = 1.0;
                    all_touch = false;
                }
            }
            link_poses = self
                .gripper
                .link_poses_in_frame(&self.gripper.joint_values(&closure));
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

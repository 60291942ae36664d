//! Demonstrations made in simulation, as the paper makes them: from a point on the object's
//! surface, search the approach direction and the roll about it for the valid grasp of
//! highest quality.
//!
//! A surface point `s` (area-weighted uniform over the mesh) has the inward normal `n`. The
//! approach direction `d` runs over `n` and rings of directions tilted from it; the gripper is
//! turned so that its approach axis points along `d`, rolled about `d` by each roll angle, and
//! placed with its frame at `s + depth · d` for each depth (negative: the frame stays outside
//! the surface). The best valid candidate of a point is a demonstration; points are drawn until
//! enough demonstrations, each at least `min_separation` from the others, are found.

use nalgebra::{Unit, UnitQuaternion, Vector3};
use rand::RngExt;

use super::{EvaluateError, GraspEvaluator, GraspStatus};
use crate::object::GraspObject;
use crate::pose::Pose;

/// A demonstrated grasp.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Demonstration {
    /// The grasp, `T_object_gripper`.
    pub pose: Pose,
    /// Its quality ε.
    pub quality: f64,
    /// The surface point it was searched from (object frame).
    pub surface_point: Vector3<f64>,
}

/// The search grid of [`demonstrate`].
#[derive(Clone, Debug, PartialEq)]
pub struct DemonstrationOptions {
    /// How many demonstrations to find.
    pub count: usize,
    /// The gripper's approach axis in its own frame; `None` (the default) takes the
    /// evaluator's ([`GraspEvaluator::approach_axis`]: the built-in evaluator's gripper spec),
    /// else +z.
    pub approach_axis: Option<Unit<Vector3<f64>>>,
    /// The largest tilt of the approach direction from the inward normal (radians).
    pub max_tilt: f64,
    /// Rings of tilted directions between the normal and `max_tilt` (0 = the normal only).
    pub tilt_rings: usize,
    /// Directions per tilted ring.
    pub ring_directions: usize,
    /// Roll angles about the approach direction, spread over a full turn.
    pub rolls: usize,
    /// The range of positions of the gripper frame along the approach direction relative to
    /// the surface point (metres; negative = outside the surface).
    pub depth_range: (f64, f64),
    /// Positions tried in `depth_range`, ends included (1 = its start only).
    pub depth_steps: usize,
    /// Smallest distance between the positions of two demonstrations (metres).
    pub min_separation: f64,
    /// Surface points tried before giving up.
    pub max_surface_points: usize,
}

impl Default for DemonstrationOptions {
    /// Five demonstrations 2 cm apart; approach along the gripper's approach axis, tilts of 0, 20° and
    /// 40° (6 directions a ring), 8 rolls, depths −2 to +1 cm in 4 steps; up to 400 surface
    /// points.
    fn default() -> Self {
        Self {
            count: 5,
            approach_axis: None,
            max_tilt: 40f64.to_radians(),
            tilt_rings: 2,
            ring_directions: 6,
            rolls: 8,
            depth_range: (-0.02, 0.01),
            depth_steps: 4,
            min_separation: 0.02,
            max_surface_points: 400,
        }
    }
}

/// Why no demonstrations could be made.
#[derive(Debug)]
pub enum DemonstrationError {
    /// An evaluation failed.
    Evaluate(EvaluateError),
    /// Fewer than the requested demonstrations were found in the surface points allowed.
    TooFew {
        /// How many were found.
        found: Vec<Demonstration>,
        /// How many surface points were tried.
        tried: usize,
    },
    /// The options are out of range.
    InvalidOptions(String),
}

impl std::fmt::Display for DemonstrationError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DemonstrationError::Evaluate(error) => write!(f, "{error}"),
            DemonstrationError::TooFew { found, tried } => write!(
                f,
                "found {} valid demonstration(s) from {tried} surface points; try more points or another grid",
                found.len()
            ),
            DemonstrationError::InvalidOptions(reason) => {
                write!(f, "invalid demonstration options: {reason}")
            }
        }
    }
}

impl std::error::Error for DemonstrationError {}

/// A uniformly random point of the surface, by area, with the inward unit normal there.
fn surface_point(
    object: &GraspObject,
    cumulative_area: &[f64],
    rng: &mut (impl RngExt + ?Sized),
) -> (Vector3<f64>, Vector3<f64>) {
    let mesh = object.trimesh();
    let total = cumulative_area[cumulative_area.len() - 1];
    let pick = rng.random::<f64>() * total;
    let index = cumulative_area
        .partition_point(|area| *area < pick)
        .min(cumulative_area.len() - 1);
    let [a, b, c] = mesh.indices()[index].map(|i| {
        let v = mesh.vertices()[i as usize];
        Vector3::new(v.x, v.y, v.z)
    });
    let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
    if u + v > 1.0 {
        (u, v) = (1.0 - u, 1.0 - v);
    }
    let point = a + (b - a) * u + (c - a) * v;
    let outward = (b - a).cross(&(c - a)).normalize();
    (point, -outward)
}

/// The approach directions around the inward normal `normal`.
fn approach_directions(normal: &Vector3<f64>, options: &DemonstrationOptions) -> Vec<Unit<Vector3<f64>>> {
    let helper = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let side = Unit::new_normalize(normal.cross(&helper));
    let mut directions = vec![Unit::new_normalize(*normal)];
    for ring_index in 1..=options.tilt_rings {
        let tilt = options.max_tilt * ring_index as f64 / options.tilt_rings as f64;
        let ring = options.ring_directions;
        for k in 0..ring {
            let azimuth = std::f64::consts::TAU * k as f64 / ring as f64;
            let axis = UnitQuaternion::from_axis_angle(&Unit::new_normalize(*normal), azimuth) * side;
            directions.push(UnitQuaternion::from_axis_angle(&axis, tilt) * Unit::new_normalize(*normal));
        }
    }
    directions
}

/// The most grasp poses [`demonstrate`] tries per surface point: directions × rolls × depths.
pub const MAX_POSES_PER_SURFACE_POINT: u64 = 1 << 20;

impl DemonstrationOptions {
    /// Why these options cannot be searched, naming the first field out of its domain.
    fn check(&self) -> Result<(), String> {
        let (near, far) = self.depth_range;
        let finite = [
            ("depth_range (min_depth)", near),
            ("depth_range (max_depth)", far),
            ("max_tilt", self.max_tilt),
            ("min_separation", self.min_separation),
        ];
        if let Some((name, value)) = finite.iter().find(|(_, value)| !value.is_finite()) {
            return Err(format!("{name} is {value}; it must be finite"));
        }
        if self.min_separation < 0.0 {
            return Err(format!(
                "min_separation is {}; it must be >= 0",
                self.min_separation
            ));
        }
        let positive = [
            ("count", self.count),
            ("rolls", self.rolls),
            ("depth_steps", self.depth_steps),
            (
                "ring_directions (with tilt rings)",
                if self.tilt_rings > 0 {
                    self.ring_directions
                } else {
                    1
                },
            ),
        ];
        if let Some((name, _)) = positive.iter().find(|(_, value)| *value == 0) {
            return Err(format!("{name} is 0; it must be at least 1"));
        }
        let directions = (self.tilt_rings as u64)
            .saturating_mul(self.ring_directions as u64)
            .saturating_add(1);
        let poses = directions
            .saturating_mul(self.rolls as u64)
            .saturating_mul(self.depth_steps as u64);
        if poses > MAX_POSES_PER_SURFACE_POINT {
            return Err(format!(
                "(1 + tilt_rings {} × ring_directions {}) × rolls {} × depth_steps {} = {poses} poses per surface \
                 point, more than the {MAX_POSES_PER_SURFACE_POINT} graspmc tries",
                self.tilt_rings, self.ring_directions, self.rolls, self.depth_steps
            ));
        }
        Ok(())
    }
}

/// Finds `options.count` demonstrations of `object` with `evaluator` (see the module docs).
///
/// Deterministic for a given `rng` state. Fails with [`DemonstrationError::TooFew`], carrying
/// those found, when the surface points run out.
pub fn demonstrate(
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    options: &DemonstrationOptions,
    rng: &mut (impl RngExt + ?Sized),
) -> Result<Vec<Demonstration>, DemonstrationError> {
    options.check().map_err(DemonstrationError::InvalidOptions)?;
    let (near, far) = options.depth_range;
    let depths: Vec<f64> = (0..options.depth_steps)
        .map(|k| {
            if options.depth_steps == 1 {
                near
            } else {
                near + (far - near) * k as f64 / (options.depth_steps - 1) as f64
            }
        })
        .collect();
    let mesh = object.trimesh();
    let mut running = 0.0;
    let cumulative_area: Vec<f64> = mesh
        .indices()
        .iter()
        .map(|triangle| {
            let [a, b, c] = triangle.map(|i| mesh.vertices()[i as usize]);
            running += 0.5 * (b - a).cross(c - a).length();
            running
        })
        .collect();
    let approach_axis = options
        .approach_axis
        .or_else(|| evaluator.approach_axis())
        .unwrap_or_else(Vector3::z_axis);
    // Not reserved by `count`: a caller may ask for more than the surface points can give.
    let mut found: Vec<Demonstration> = Vec::new();
    for _ in 0..options.max_surface_points {
        let (point, normal) = surface_point(object, &cumulative_area, rng);
        if found
            .iter()
            .any(|demo| (demo.surface_point - point).norm() < options.min_separation)
        {
            continue;
        }
        let mut best: Option<Demonstration> = None;
        for direction in approach_directions(&normal, options) {
            let align =
                UnitQuaternion::rotation_between_axis(&approach_axis, &direction).unwrap_or_else(|| {
                    UnitQuaternion::from_axis_angle(&perpendicular(&direction), std::f64::consts::PI)
                });
            for roll in 0..options.rolls {
                let angle = std::f64::consts::TAU * roll as f64 / options.rolls as f64;
                let orientation = UnitQuaternion::from_axis_angle(&direction, angle) * align;
                for &depth in &depths {
                    let pose = Pose::new(point + direction.into_inner() * depth, orientation);
                    let evaluation = evaluator.evaluate(&pose).map_err(DemonstrationError::Evaluate)?;
                    let better = best.is_none_or(|b| evaluation.quality > b.quality);
                    if evaluation.status == GraspStatus::Valid && better {
                        best = Some(Demonstration {
                            pose,
                            quality: evaluation.quality,
                            surface_point: point,
                        });
                    }
                }
            }
        }
        if let Some(demo) = best.filter(|demo| {
            found
                .iter()
                .all(|other| (other.pose.position() - demo.pose.position()).norm() >= options.min_separation)
        }) {
            found.push(demo);
            if found.len() == options.count {
                return Ok(found);
            }
        }
    }
    Err(DemonstrationError::TooFew {
        found,
        tried: options.max_surface_points,
    })
}

/// Some unit vector perpendicular to `v`.
fn perpendicular(v: &Vector3<f64>) -> Unit<Vector3<f64>> {
    let helper = if v.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    Unit::new_normalize(v.cross(&helper))
}

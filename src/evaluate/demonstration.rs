//! Demonstrations made in simulation, as the paper makes them: from a point on the object's
//! surface, search the approach direction and the roll about it for the valid grasp of
//! highest quality.
//!
//! A surface point `s` has the inward normal `n`. The approach direction `d` runs over `n` and
//! rings of directions tilted from it; the gripper is turned so that its approach axis points
//! along `d`, rolled about `d` by each roll angle, and placed with its frame at `s + depth · d`
//! for each depth (negative: the frame stays outside the surface). The depths run by default
//! over the gripper's own range ([`gripper_depth_range`]): from its fingertips a little short
//! of the point to its palm at the point, wherever its frame sits. The best valid candidate of
//! a point is a demonstration when it is at least `min_separation` from the others.
//!
//! The surface points come from a seeded, area-uniform draw thinned coarse to fine: first
//! points at least `min_separation` apart (the spacing halved down from it until it reaches
//! `surface_spacing`), each level adding points at least its spacing from every point before,
//! so the search spreads over the whole surface before it grows dense, and never tries a point
//! twice. Two points on opposite sides of a thin wall (normals more than 90° apart) do not
//! crowd each other out. When the finest level is done the surface is exhausted: every part of
//! it is within about `surface_spacing` of a point tried.

use std::collections::HashMap;
use std::fmt;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

use nalgebra::{Unit, UnitQuaternion, Vector3};
use rand::RngExt;

use super::{EvaluateError, EvaluationCounts, EvaluationTally, GraspEvaluator, GraspStatus};
use crate::gripper::ApproachReach;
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
    /// the surface point (metres; negative = outside the surface), or `None` (the default):
    /// the gripper's own ([`gripper_depth_range`] of the evaluator's
    /// [`GraspEvaluator::approach_reach`]), else [`FALLBACK_DEPTH_RANGE`] for an evaluator that
    /// knows no gripper (or a gripper whose fingers have no geometry).
    pub depth_range: Option<(f64, f64)>,
    /// Positions tried in the depth range, ends included (1 = its start only).
    pub depth_steps: usize,
    /// Smallest distance between the positions of two demonstrations (metres).
    pub min_separation: f64,
    /// The spacing of the surface points at the finest level (metres, > 0): the search is
    /// exhausted when points this far apart cover the surface. A surface so large that this
    /// would take more than [`MAX_SURFACE_POINTS`] points is covered at the spacing that
    /// takes that many ([`DemonstrationStats::spacing`]).
    pub surface_spacing: f64,
    /// Surface points searched (their grid evaluated) before giving up, or `None`: on until
    /// the surface is exhausted.
    pub max_surface_points: Option<usize>,
}

impl Default for DemonstrationOptions {
    /// Five demonstrations 2 cm apart; approach along the gripper's approach axis, tilts of 0,
    /// 20° and 40° (6 directions a ring), 8 rolls, the gripper's depth range in 5 steps; surface
    /// points down to 5 mm apart, searched until the surface is exhausted.
    fn default() -> Self {
        Self {
            count: 5,
            approach_axis: None,
            max_tilt: 40f64.to_radians(),
            tilt_rings: 2,
            ring_directions: 6,
            rolls: 8,
            depth_range: None,
            depth_steps: 5,
            min_separation: 0.02,
            surface_spacing: 0.005,
            max_surface_points: None,
        }
    }
}

/// What a demonstration search did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DemonstrationStats {
    /// Surface points the search goes through, all levels together.
    pub surface_points: usize,
    /// Their spacing at the finest level (metres): `surface_spacing`, or coarser on a surface
    /// that would need more than [`MAX_SURFACE_POINTS`].
    pub spacing: f64,
    /// Surface points whose grid was evaluated.
    pub searched: usize,
    /// Surface points passed over, within `min_separation` of a demonstration's surface point.
    pub skipped: usize,
    /// Searched points with no valid grasp in their grid.
    pub without_valid_grasp: usize,
    /// Searched points whose best valid grasp was within `min_separation` of a demonstration.
    pub too_close: usize,
    /// The verdicts of every evaluation made.
    pub evaluations: EvaluationCounts,
    /// Whether every surface point was gone through.
    pub exhausted: bool,
    /// The time the search took.
    pub elapsed: Duration,
    /// Of that, the time inside the evaluator.
    pub evaluating_time: Duration,
}

/// Where a demonstration search is, given to the progress callback after every evaluation and
/// every surface point passed over.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct DemonstrationProgress {
    /// Demonstrations found so far.
    pub found: usize,
    /// Demonstrations asked for.
    pub count: usize,
    /// Surface points searched or passed over so far, of [`DemonstrationProgress::surface_points`].
    pub surface_points_done: usize,
    /// Surface points the search goes through when it finds too few.
    pub surface_points: usize,
    /// Evaluations made so far.
    pub evaluations: u64,
}

/// The demonstrations a search found, with what it took.
#[derive(Clone, Debug, PartialEq)]
pub struct DemonstrationOutcome {
    /// The demonstrations, as many as asked for.
    pub demonstrations: Vec<Demonstration>,
    /// What the search did.
    pub stats: DemonstrationStats,
}

/// Why no demonstrations could be made.
#[derive(Debug)]
pub enum DemonstrationError {
    /// An evaluation failed.
    Evaluate(EvaluateError),
    /// Fewer than the requested demonstrations were found: the surface was exhausted, or
    /// `max_surface_points` were searched ([`DemonstrationStats::exhausted`] tells which).
    TooFew {
        /// The demonstrations found.
        found: Vec<Demonstration>,
        /// How many were asked for.
        wanted: usize,
        /// What the search did: how many points were tried, the verdicts of the evaluations.
        stats: Box<DemonstrationStats>,
    },
    /// The progress callback asked to stop.
    Cancelled {
        /// The demonstrations found until then.
        found: Vec<Demonstration>,
        /// What the search did until then.
        stats: Box<DemonstrationStats>,
    },
    /// The options are out of range.
    InvalidOptions(String),
}

impl DemonstrationStats {
    /// How the surface points went: searched, without a valid grasp, too close, passed over.
    fn describe_points(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} surface point(s) searched ({} without a valid grasp, {} whose best valid grasp was \
             too close to a demonstration), {} passed over near a demonstration; {}",
            self.searched, self.without_valid_grasp, self.too_close, self.skipped, self.evaluations
        )
    }
}

impl fmt::Display for DemonstrationError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            DemonstrationError::Evaluate(error) => write!(f, "{error}"),
            DemonstrationError::TooFew { found, wanted, stats } => {
                write!(f, "found {} of {wanted} demonstration(s): ", found.len())?;
                if stats.exhausted {
                    write!(
                        f,
                        "the surface is exhausted (all {} surface points, down to {} m apart)",
                        stats.surface_points, stats.spacing
                    )?;
                } else {
                    write!(
                        f,
                        "max_surface_points reached ({} of {} surface points)",
                        stats.searched, stats.surface_points
                    )?;
                }
                write!(f, "; ")?;
                stats.describe_points(f)?;
                write!(
                    f,
                    "; try a grid that fits the gripper (approach axis, depths, tilts), a smaller \
                     min_separation or a finer surface_spacing"
                )
            }
            DemonstrationError::Cancelled { found, stats } => {
                write!(f, "cancelled after {} demonstration(s): ", found.len())?;
                stats.describe_points(f)
            }
            DemonstrationError::InvalidOptions(reason) => {
                write!(f, "invalid demonstration options: {reason}")
            }
        }
    }
}

impl std::error::Error for DemonstrationError {}

/// The most grasp poses [`demonstrate`] tries per surface point: directions × rolls × depths.
pub const MAX_POSES_PER_SURFACE_POINT: u64 = 1 << 20;

/// The most surface points a search goes through at its finest level; the spacing of a larger
/// surface grows to keep within it.
pub const MAX_SURFACE_POINTS: usize = 1 << 16;

/// Points of the area-uniform draw per `spacing²` of surface: enough that the thinned levels
/// leave no gap much wider than their spacing.
const DRAWS_PER_SPACING_SQUARED: f64 = 8.0;

impl DemonstrationOptions {
    /// Why these options cannot be searched, naming the first field out of its domain.
    pub(crate) fn check(&self) -> Result<(), String> {
        let (near, far) = self.depth_range.unwrap_or(FALLBACK_DEPTH_RANGE);
        let finite = [
            ("depth_range (min_depth)", near),
            ("depth_range (max_depth)", far),
            ("max_tilt", self.max_tilt),
            ("min_separation", self.min_separation),
            ("surface_spacing", self.surface_spacing),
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
        if self.surface_spacing <= 0.0 {
            return Err(format!(
                "surface_spacing is {}; it must be > 0",
                self.surface_spacing
            ));
        }
        let positive = [
            ("count", self.count),
            ("rolls", self.rolls),
            ("depth_steps", self.depth_steps),
            ("max_surface_points", self.max_surface_points.unwrap_or(1)),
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

    /// The depths of the grid for `evaluator`, nearest first.
    pub(crate) fn depths(&self, evaluator: &dyn GraspEvaluator) -> Vec<f64> {
        let (near, far) = self.depth_range.unwrap_or_else(|| {
            evaluator
                .approach_reach()
                .map(|reach| gripper_depth_range(&reach))
                .filter(|(near, far)| near.is_finite() && far.is_finite())
                .unwrap_or(FALLBACK_DEPTH_RANGE)
        });
        (0..self.depth_steps)
            .map(|k| {
                if self.depth_steps == 1 {
                    near
                } else {
                    near + (far - near) * k as f64 / (self.depth_steps - 1) as f64
                }
            })
            .collect()
    }
}

/// The depth range of the default search for an evaluator that knows no gripper: the gripper
/// frame from 2 cm outside the surface point to 1 cm inside it.
pub const FALLBACK_DEPTH_RANGE: (f64, f64) = (-0.02, 0.01);

/// The depth range of the default search for a gripper that reaches `reach` along its
/// approach axis: from its fingertips a quarter of the fingers' length short of the surface
/// point (a rim or a handle beside the point is grasped at the tips) to its palm's face at the
/// point (the object between the whole fingers). The fingers' length is the distance from the
/// palm's face to the fingertips, at least 1 cm.
pub fn gripper_depth_range(reach: &ApproachReach) -> (f64, f64) {
    let length = (reach.fingertips - reach.palm).max(MIN_FINGER_LENGTH);
    (-reach.fingertips - length / 4.0, -reach.fingertips + length)
}

/// The shortest finger length [`gripper_depth_range`] spans (metres): a gripper whose palm
/// reaches as far as its fingertips still has its frame moved into the surface.
const MIN_FINGER_LENGTH: f64 = 0.01;

/// A point of the object's surface with the inward unit normal there.
#[derive(Clone, Copy, Debug)]
pub(crate) struct SurfacePoint {
    /// The point, object frame.
    pub(crate) point: Vector3<f64>,
    /// The inward unit normal there.
    pub(crate) normal: Vector3<f64>,
}

/// Draws points of an object's surface uniformly by area.
pub(crate) struct SurfaceSampler<'a> {
    object: &'a GraspObject,
    cumulative_area: Vec<f64>,
}

impl<'a> SurfaceSampler<'a> {
    /// The sampler of `object`'s surface.
    pub(crate) fn new(object: &'a GraspObject) -> Self {
        let mesh = object.trimesh();
        let mut running = 0.0;
        let cumulative_area = mesh
            .indices()
            .iter()
            .map(|triangle| {
                let [a, b, c] = triangle.map(|i| mesh.vertices()[i as usize]);
                running += 0.5 * (b - a).cross(c - a).length();
                running
            })
            .collect();
        Self {
            object,
            cumulative_area,
        }
    }

    /// The surface's area (m²).
    pub(crate) fn area(&self) -> f64 {
        self.cumulative_area.last().copied().unwrap_or(0.0)
    }

    /// A uniformly random point of the surface, by area, with its normal; `None` on a
    /// degenerate triangle (no normal). The area must be positive and finite.
    pub(crate) fn draw(&self, rng: &mut (impl RngExt + ?Sized)) -> Option<SurfacePoint> {
        let point = random_surface_point(self.object, &self.cumulative_area, rng);
        point.normal.iter().all(|v| v.is_finite()).then_some(point)
    }
}

/// A uniformly random point of the surface, by area, with the inward unit normal there.
fn random_surface_point(
    object: &GraspObject,
    cumulative_area: &[f64],
    rng: &mut (impl RngExt + ?Sized),
) -> SurfacePoint {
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
    SurfacePoint {
        point: a + (b - a) * u + (c - a) * v,
        normal: -(b - a).cross(&(c - a)).normalize(),
    }
}

/// Points kept at one spacing, found by the cell of a grid of that spacing.
struct SpacedPoints {
    spacing: f64,
    cells: HashMap<[i64; 3], Vec<SurfacePoint>>,
}

impl SpacedPoints {
    fn new(spacing: f64) -> Self {
        Self {
            spacing,
            cells: HashMap::new(),
        }
    }

    fn cell(&self, point: &Vector3<f64>) -> [i64; 3] {
        [0, 1, 2].map(|axis| (point[axis] / self.spacing).floor() as i64)
    }

    fn insert(&mut self, candidate: SurfacePoint) {
        self.cells
            .entry(self.cell(&candidate.point))
            .or_default()
            .push(candidate);
    }

    /// Whether a kept point on the same side of the surface (normals at most 90° apart) is
    /// nearer to `candidate` than the spacing.
    fn crowds(&self, candidate: &SurfacePoint) -> bool {
        let [x, y, z] = self.cell(&candidate.point);
        (-1..=1).any(|dx| {
            (-1..=1).any(|dy| {
                (-1..=1).any(|dz| {
                    self.cells.get(&[x + dx, y + dy, z + dz]).is_some_and(|kept| {
                        kept.iter().any(|other| {
                            other.normal.dot(&candidate.normal) > 0.0
                                && (other.point - candidate.point).norm() < self.spacing
                        })
                    })
                })
            })
        })
    }
}

/// The surface points of the search in the order they are tried (see the module docs), with
/// their finest spacing.
fn surface_points(
    object: &GraspObject,
    options: &DemonstrationOptions,
    rng: &mut (impl RngExt + ?Sized),
) -> (Vec<SurfacePoint>, f64) {
    let sampler = SurfaceSampler::new(object);
    let area = sampler.area();
    let spacing = options
        .surface_spacing
        .max((area / MAX_SURFACE_POINTS as f64).sqrt());
    if !(area > 0.0 && area.is_finite()) {
        return (Vec::new(), spacing);
    }
    let draws = (DRAWS_PER_SPACING_SQUARED * area / (spacing * spacing)).ceil() as usize;
    // A draw on a degenerate triangle has no normal and stays out.
    let mut pool: Vec<Option<SurfacePoint>> = (0..draws)
        .map(|_| sampler.draw(rng))
        .filter(Option::is_some)
        .collect();
    let mut spacings = vec![spacing];
    while let Some(&last) = spacings.last()
        && 2.0 * last <= options.min_separation
    {
        spacings.push(2.0 * last);
    }
    let mut ordered: Vec<SurfacePoint> = Vec::new();
    for &level in spacings.iter().rev() {
        let mut kept = SpacedPoints::new(level);
        ordered.iter().for_each(|point| kept.insert(*point));
        for slot in &mut pool {
            if let Some(candidate) = *slot
                && !kept.crowds(&candidate)
            {
                kept.insert(candidate);
                ordered.push(candidate);
                *slot = None;
            }
        }
    }
    (ordered, spacing)
}

/// The approach directions around the inward normal `normal`.
fn approach_directions(normal: &Vector3<f64>, options: &DemonstrationOptions) -> Vec<Unit<Vector3<f64>>> {
    let side = perpendicular(normal);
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

/// The grid of candidate grasps at `surface` (see the module docs): per approach direction, per
/// roll, per depth (`depths`), with the gripper's `approach_axis` along the direction.
pub(crate) fn candidate_grasps(
    surface: &SurfacePoint,
    approach_axis: &Unit<Vector3<f64>>,
    depths: &[f64],
    options: &DemonstrationOptions,
) -> Vec<Pose> {
    let mut grasps = Vec::new();
    for direction in approach_directions(&surface.normal, options) {
        let align = UnitQuaternion::rotation_between_axis(approach_axis, &direction).unwrap_or_else(|| {
            UnitQuaternion::from_axis_angle(&perpendicular(&direction), std::f64::consts::PI)
        });
        for roll in 0..options.rolls {
            let angle = std::f64::consts::TAU * roll as f64 / options.rolls as f64;
            let orientation = UnitQuaternion::from_axis_angle(&direction, angle) * align;
            grasps.extend(
                depths
                    .iter()
                    .map(|&depth| Pose::new(surface.point + direction.into_inner() * depth, orientation)),
            );
        }
    }
    grasps
}

/// The approach axis the search aligns with its directions: the options', else the
/// evaluator's, else +z.
pub(crate) fn search_approach_axis(
    options: &DemonstrationOptions,
    evaluator: &dyn GraspEvaluator,
) -> Unit<Vector3<f64>> {
    options
        .approach_axis
        .or_else(|| evaluator.approach_axis())
        .unwrap_or_else(Vector3::z_axis)
}

/// Finds `options.count` demonstrations of `object` with `evaluator` (see the module docs).
///
/// Deterministic for a given `rng` state. Fails with [`DemonstrationError::TooFew`], carrying
/// those found and what the search did, when the surface is exhausted first.
pub fn demonstrate(
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    options: &DemonstrationOptions,
    rng: &mut (impl RngExt + ?Sized),
) -> Result<Vec<Demonstration>, DemonstrationError> {
    demonstrate_with_progress(evaluator, object, options, rng, |_| ControlFlow::Continue(()))
        .map(|outcome| outcome.demonstrations)
}

/// [`demonstrate`], calling `progress` after every evaluation and every surface point passed
/// over; `ControlFlow::Break` stops the search with [`DemonstrationError::Cancelled`]. Gives
/// what the search did with the demonstrations.
///
/// A grasp whose contacts Qhull cannot score is taken as invalid
/// ([`EvaluationCounts::unscored`]); any other evaluator error stops the search.
pub fn demonstrate_with_progress(
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    options: &DemonstrationOptions,
    rng: &mut (impl RngExt + ?Sized),
    mut progress: impl FnMut(&DemonstrationProgress) -> ControlFlow<()>,
) -> Result<DemonstrationOutcome, DemonstrationError> {
    let started = Instant::now();
    options.check().map_err(DemonstrationError::InvalidOptions)?;
    let depths = options.depths(evaluator);
    let (points, spacing) = surface_points(object, options, rng);
    let mut stats = DemonstrationStats {
        surface_points: points.len(),
        spacing,
        ..DemonstrationStats::default()
    };
    let mut tally = EvaluationTally::default();
    let approach_axis = search_approach_axis(options, evaluator);
    // Not reserved by `count`: a caller may ask for more than the surface can give.
    let mut found: Vec<Demonstration> = Vec::new();
    let finish = |mut stats: DemonstrationStats, tally: &EvaluationTally| {
        stats.evaluations = tally.counts;
        stats.evaluating_time = tally.evaluating;
        stats.elapsed = started.elapsed();
        Box::new(stats)
    };
    let mut report = |stats: &DemonstrationStats, tally: &EvaluationTally, found: usize| {
        progress(&DemonstrationProgress {
            found,
            count: options.count,
            surface_points_done: stats.searched + stats.skipped,
            surface_points: stats.surface_points,
            evaluations: tally.counts.total(),
        })
    };
    for surface in &points {
        if options.max_surface_points == Some(stats.searched) {
            return Err(DemonstrationError::TooFew {
                found,
                wanted: options.count,
                stats: finish(stats, &tally),
            });
        }
        let near_a_demonstration = found
            .iter()
            .any(|demo| (demo.surface_point - surface.point).norm() < options.min_separation);
        if near_a_demonstration {
            stats.skipped += 1;
            if report(&stats, &tally, found.len()).is_break() {
                return Err(DemonstrationError::Cancelled {
                    found,
                    stats: finish(stats, &tally),
                });
            }
            continue;
        }
        let mut best: Option<Demonstration> = None;
        for pose in candidate_grasps(surface, &approach_axis, &depths, options) {
            let evaluation = tally
                .evaluate(evaluator, &pose)
                .map_err(DemonstrationError::Evaluate)?;
            if let Some(evaluation) = evaluation
                && evaluation.status == GraspStatus::Valid
                && best.is_none_or(|b| evaluation.quality > b.quality)
            {
                best = Some(Demonstration {
                    pose,
                    quality: evaluation.quality,
                    surface_point: surface.point,
                });
            }
            if report(&stats, &tally, found.len()).is_break() {
                stats.searched += 1;
                return Err(DemonstrationError::Cancelled {
                    found,
                    stats: finish(stats, &tally),
                });
            }
        }
        stats.searched += 1;
        match best {
            None => stats.without_valid_grasp += 1,
            Some(demo)
                if found.iter().all(|other| {
                    (other.pose.position() - demo.pose.position()).norm() >= options.min_separation
                }) =>
            {
                found.push(demo);
                if found.len() == options.count {
                    return Ok(DemonstrationOutcome {
                        demonstrations: found,
                        stats: *finish(stats, &tally),
                    });
                }
            }
            Some(_) => stats.too_close += 1,
        }
    }
    stats.exhausted = true;
    Err(DemonstrationError::TooFew {
        found,
        wanted: options.count,
        stats: finish(stats, &tally),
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

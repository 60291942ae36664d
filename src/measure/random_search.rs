//! The floor every learner is measured against: grasps drawn at random near the object's
//! surface, no learning (docs/design.md, "The measures").

use nalgebra::{Unit, UnitQuaternion, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::MeasureError;
use crate::evaluate::{
    DemonstrationOptions, EvaluationTally, GraspEvaluator, GraspStatus, SurfaceSampler, search_approach_axis,
};
use crate::learner::{FoundGrasp, SearchPhase};
use crate::object::GraspObject;
use crate::pose::Pose;

/// Evaluates `evaluations` grasps drawn at random near `object`'s surface and returns the valid
/// ones, each with the evaluation (from 1) that found it (phase [`SearchPhase::Sampling`]).
///
/// Each grasp: a surface point drawn uniformly by area; the gripper's approach axis along the
/// inward normal tilted by an angle uniform in `[0, grid.max_tilt]` towards a uniform azimuth;
/// a uniform roll about it; the frame at a depth uniform over the grid's depth range (the
/// gripper's reach by default). Reproducible from `seed`.
///
/// # Errors
/// [`MeasureError::InvalidOption`] and [`MeasureError::NoSurface`] before any evaluation,
/// [`MeasureError::Evaluate`] when the evaluator fails.
pub fn random_near_surface(
    evaluator: &dyn GraspEvaluator,
    object: &GraspObject,
    grid: &DemonstrationOptions,
    evaluations: u64,
    seed: u64,
) -> Result<Vec<FoundGrasp>, MeasureError> {
    grid.check().map_err(|reason| MeasureError::InvalidOption {
        parameter: "grid",
        reason,
    })?;
    let sampler = SurfaceSampler::new(object);
    if !(sampler.area() > 0.0 && sampler.area().is_finite()) {
        return Err(MeasureError::NoSurface);
    }
    let axis = search_approach_axis(grid, evaluator);
    let depths = grid.depths(evaluator);
    let (near, far) = (depths[0], depths[depths.len() - 1]);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut tally = EvaluationTally::default();
    let mut found = Vec::new();
    while tally.counts.total() < evaluations {
        let Some(surface) = sampler.draw(&mut rng) else {
            continue;
        };
        let normal = Unit::new_normalize(surface.normal);
        let side = Unit::new_normalize(normal.cross(&if normal.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        }));
        let azimuth = UnitQuaternion::from_axis_angle(&normal, std::f64::consts::TAU * rng.random::<f64>());
        let tilt_axis = azimuth * side;
        let direction =
            UnitQuaternion::from_axis_angle(&tilt_axis, grid.max_tilt * rng.random::<f64>()) * normal;
        let align = UnitQuaternion::rotation_between_axis(&axis, &direction)
            .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&tilt_axis, std::f64::consts::PI));
        let roll = UnitQuaternion::from_axis_angle(&direction, std::f64::consts::TAU * rng.random::<f64>());
        let depth = near + (far - near) * rng.random::<f64>();
        let pose = Pose::new(surface.point + direction.into_inner() * depth, roll * align);
        let evaluation = tally.evaluate(evaluator, &pose).map_err(MeasureError::Evaluate)?;
        if let Some(evaluation) = evaluation
            && evaluation.status == GraspStatus::Valid
        {
            found.push(FoundGrasp {
                pose,
                quality: evaluation.quality,
                evaluation: tally.counts.total(),
                phase: SearchPhase::Sampling,
            });
        }
    }
    Ok(found)
}

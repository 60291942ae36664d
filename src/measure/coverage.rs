//! Coverage: the fraction of a reference grasp set within a position and an angle of the
//! grasps a run found, the gripper's symmetries respected (docs/design.md, "The measures").

use std::collections::HashMap;

use nalgebra::Vector3;

use super::{GraspSymmetry, MeasureError};
use crate::pose::Pose;

/// When a found grasp covers a reference grasp: positions at most `position` apart and
/// orientations at most `angle` apart, for some symmetry of the gripper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CoverageTolerance {
    /// Metres (default 1 cm).
    pub position: f64,
    /// Radians (default 0.25).
    pub angle: f64,
}

impl Default for CoverageTolerance {
    /// 1 cm and 0.25 rad.
    fn default() -> Self {
        Self {
            position: 0.01,
            angle: 0.25,
        }
    }
}

/// A reference grasp set indexed for coverage: a grid of cells as wide as the position
/// tolerance, so a found grasp is compared only with the reference grasps of the 27 cells
/// around it.
#[derive(Clone, Debug)]
pub struct CoverageIndex {
    reference: Vec<Pose>,
    symmetry: GraspSymmetry,
    tolerance: CoverageTolerance,
    cells: HashMap<[i64; 3], Vec<usize>>,
}

/// Which reference grasps a run covered, and after how many evaluations.
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Per reference grasp, the evaluations the run had spent when a found grasp first covered
    /// it; `None` when none did.
    pub covered_at: Vec<Option<u64>>,
}

impl CoverageIndex {
    /// The index of `reference` for a gripper with `symmetry`.
    ///
    /// # Errors
    /// [`MeasureError::EmptyReference`] for no reference grasps, and
    /// [`MeasureError::InvalidOption`] for a tolerance that is not finite and positive.
    pub fn new(
        reference: &[Pose],
        symmetry: GraspSymmetry,
        tolerance: CoverageTolerance,
    ) -> Result<Self, MeasureError> {
        if reference.is_empty() {
            return Err(MeasureError::EmptyReference);
        }
        for (parameter, value) in [
            ("position tolerance", tolerance.position),
            ("angle tolerance", tolerance.angle),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(MeasureError::InvalidOption {
                    parameter,
                    reason: format!("must be finite and positive, not {value}"),
                });
            }
        }
        let mut index = Self {
            reference: reference.to_vec(),
            symmetry,
            tolerance,
            cells: HashMap::new(),
        };
        for (slot, grasp) in reference.iter().enumerate() {
            let cell = index.cell(grasp.position());
            index.cells.entry(cell).or_default().push(slot);
        }
        Ok(index)
    }

    /// The reference grasps.
    pub fn reference(&self) -> &[Pose] {
        &self.reference
    }

    /// The gripper's symmetry in use.
    pub fn symmetry(&self) -> &GraspSymmetry {
        &self.symmetry
    }

    fn cell(&self, position: &Vector3<f64>) -> [i64; 3] {
        [0, 1, 2].map(|axis| (position[axis] / self.tolerance.position).floor() as i64)
    }

    /// The coverage of the grasps `found`, each with the evaluations spent when it was found
    /// (any order).
    pub fn coverage(&self, found: impl IntoIterator<Item = (Pose, u64)>) -> Coverage {
        let mut covered_at: Vec<Option<u64>> = vec![None; self.reference.len()];
        for (grasp, evaluation) in found {
            for transform in self.symmetry.transforms() {
                let seen = grasp.compose(transform);
                let [x, y, z] = self.cell(seen.position());
                for dx in -1..=1 {
                    for dy in -1..=1 {
                        for dz in -1..=1 {
                            let Some(slots) = self.cells.get(&[x + dx, y + dy, z + dz]) else {
                                continue;
                            };
                            for &slot in slots {
                                let reference = &self.reference[slot];
                                if covered_at[slot].is_some_and(|at| at <= evaluation) {
                                    continue;
                                }
                                if (reference.position() - seen.position()).norm() <= self.tolerance.position
                                    && reference.rotation_angle_to(&seen) <= self.tolerance.angle
                                {
                                    covered_at[slot] = Some(evaluation);
                                }
                            }
                        }
                    }
                }
            }
        }
        Coverage { covered_at }
    }
}

impl Coverage {
    /// The fraction of reference grasps covered.
    pub fn fraction(&self) -> f64 {
        self.fraction_at(u64::MAX)
    }

    /// The fraction of reference grasps covered by the grasps found within the first
    /// `evaluations` evaluations.
    pub fn fraction_at(&self, evaluations: u64) -> f64 {
        let covered = self
            .covered_at
            .iter()
            .filter(|at| at.is_some_and(|at| at <= evaluations))
            .count();
        covered as f64 / self.covered_at.len() as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;

    #[test]
    fn a_grasp_covers_what_is_within_both_tolerances_and_its_turned_twin_too() {
        let at = |x: f64, yaw: f64| {
            Pose::new(
                Vector3::new(x, 0.0, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
            )
        };
        // Reference: near (covered), too far, turned too much, and turned by a half turn.
        let reference = [
            at(0.009, 0.2),
            at(0.0101, 0.0),
            at(0.0, 0.26),
            at(0.0, std::f64::consts::PI),
        ];
        let plain =
            CoverageIndex::new(&reference, GraspSymmetry::none(), CoverageTolerance::default()).unwrap();
        let coverage = plain.coverage([(at(0.0, 0.0), 7)]);
        assert_eq!(coverage.covered_at, vec![Some(7), None, None, None]);
        assert_eq!(coverage.fraction(), 0.25);
        assert_eq!(coverage.fraction_at(6), 0.0);
        let half_turn = GraspSymmetry::about_axis(&Vector3::z_axis(), &Vector3::zeros(), 2);
        let symmetric = CoverageIndex::new(&reference, half_turn, CoverageTolerance::default()).unwrap();
        // The earliest covering grasp counts, whatever the order they come in.
        let coverage = symmetric.coverage([(at(0.0, 0.0), 9), (at(0.0, 0.0), 3)]);
        assert_eq!(coverage.covered_at, vec![Some(3), None, None, Some(3)]);
        assert!(matches!(
            CoverageIndex::new(&[], GraspSymmetry::none(), CoverageTolerance::default()),
            Err(MeasureError::EmptyReference)
        ));
        let bad = CoverageTolerance {
            angle: f64::NAN,
            ..CoverageTolerance::default()
        };
        let error = CoverageIndex::new(&reference, GraspSymmetry::none(), bad).unwrap_err();
        assert!(error.to_string().contains("angle tolerance"), "{error}");
    }
}

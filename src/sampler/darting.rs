//! Generalized Darting Monte Carlo between regions around known modes, done as docs/design.md
//! ("Samplers") says
//! (not as the seed's text prints it).

use nalgebra::DMatrix;
use rand::{Rng, RngExt};

use super::centred_gaussian::CentredGaussian;
use super::chain_state::metropolis_accept;
use super::target::{AuxOf, ErrorOf};
use super::{ChainState, LogDensity, ParamError, StepError};
use crate::space::{StateSpace, Tangent};

/// A jump region `E_i = {x : ξᵀ Σ_i⁻¹ ξ ≤ ω²}` around a mode `μ_i`, `ξ` the chart coordinates
/// of `x` at `μ_i`, with a fixed factor `A_i A_iᵀ = Σ_i` (the Cholesky factor).
#[derive(Clone, Debug)]
pub struct DartRegion<P> {
    mode: P,
    shape: CentredGaussian,
}

impl<P> DartRegion<P> {
    /// The region around `mode` with covariance `Σ` (symmetric positive definite, in the chart
    /// at the mode).
    pub fn new(mode: P, covariance: DMatrix<f64>) -> Result<Self, ParamError> {
        Ok(Self {
            mode,
            shape: CentredGaussian::checked(covariance, "dart_covariances")?,
        })
    }

    /// The region around `mode` with the shape of `shape`, a covariance known to be positive
    /// definite (an estimate).
    pub(crate) fn with_shape(mode: P, shape: CentredGaussian) -> Self {
        Self { mode, shape }
    }

    /// The mode `μ_i`.
    pub fn mode(&self) -> &P {
        &self.mode
    }

    /// `Σ_i = A_i A_iᵀ`.
    pub fn covariance(&self) -> DMatrix<f64> {
        self.shape.factor() * self.shape.factor().transpose()
    }

    /// `log Π_k √λ_ik = log det A_i`, the region's log volume up to the factor
    /// `ω^d π^{d/2} / Γ(d/2 + 1)` that all regions share.
    pub fn log_volume(&self) -> f64 {
        self.shape.log_sqrt_determinant()
    }
}

/// Where a point lies in one region: `ξ` at the mode and `η = A⁻¹ ξ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Membership {
    /// The region's index.
    pub region: usize,
    /// `ξ`, the chart coordinates at the region's mode.
    pub coordinates: Tangent,
    /// `η = A⁻¹ ξ`, `|η| ≤ ω`.
    pub standardised: Tangent,
}

/// What one dart did.
#[derive(Clone, Debug, PartialEq)]
pub struct DartInfo<P, A = ()> {
    /// `n(x)`, the number of regions containing the current state; 0 makes the dart a
    /// rejected move.
    pub regions_containing: usize,
    /// The source region `i` and the target region `j`, when a dart was thrown.
    pub regions: Option<(usize, usize)>,
    /// `x' = μ_j ⊕ A_j A_i⁻¹ ξ` with its log density, when it was evaluated.
    pub proposal: Option<ChainState<P, A>>,
    /// `min{1, n(x) π(x') J(x') / (n(x') π(x) J(x))}`, 0 when no dart was thrown.
    pub acceptance_probability: f64,
    /// Whether the chain moved to `x'`.
    pub accepted: bool,
}

/// The outcome of a dart with target `T`: the state after it and what it did, or the error.
pub type DartStep<P, T> =
    Result<(ChainState<P, AuxOf<P, T>>, DartInfo<P, AuxOf<P, T>>), StepError<ErrorOf<P, T>>>;

/// The darting move over a fixed set of regions with radius `ω`.
///
/// Immutable: the regions are fixed while it samples, which makes it a valid MH move.
#[derive(Clone, Debug)]
pub struct Darting<S: StateSpace> {
    space: S,
    regions: Vec<DartRegion<S::Point>>,
    radius: f64,
    /// `V_j / Σ_k V_k`, cumulated.
    cumulative_volume: Vec<f64>,
}

impl<S: StateSpace> Darting<S> {
    /// Darting between `regions` of radius `ω` (finite, positive). Every region's covariance
    /// must be `d × d` for the space's dimension `d`.
    pub fn new(space: S, regions: Vec<DartRegion<S::Point>>, radius: f64) -> Result<Self, ParamError> {
        if regions.is_empty() {
            return Err(ParamError::new("dart_modes", "darting needs at least one mode"));
        }
        if !(radius.is_finite() && radius > 0.0) {
            return Err(ParamError::new(
                "dart_radius",
                format!("must be finite and positive, not {radius}"),
            ));
        }
        let dimension = space.dimension();
        if let Some(bad) = regions.iter().find(|r| r.shape.factor().nrows() != dimension) {
            return Err(ParamError::new(
                "dart_covariances",
                format!(
                    "a covariance is {0}x{0} in a {dimension}-dimensional space",
                    bad.shape.factor().nrows()
                ),
            ));
        }
        Ok(Self::with_regions(space, regions, radius))
    }

    /// Darting between `regions` known to be nonempty, of the space's dimension, with a finite
    /// positive radius.
    pub(crate) fn with_regions(space: S, regions: Vec<DartRegion<S::Point>>, radius: f64) -> Self {
        let largest = regions
            .iter()
            .map(DartRegion::log_volume)
            .fold(f64::NEG_INFINITY, f64::max);
        let weights: Vec<f64> = regions.iter().map(|r| (r.log_volume() - largest).exp()).collect();
        let total: f64 = weights.iter().sum();
        let cumulative_volume = weights
            .iter()
            .scan(0.0, |sum, w| {
                *sum += w / total;
                Some(*sum)
            })
            .collect();
        Self {
            space,
            regions,
            radius,
            cumulative_volume,
        }
    }

    /// The regions.
    pub fn regions(&self) -> &[DartRegion<S::Point>] {
        &self.regions
    }

    /// `ω`.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The regions that contain `x`, in index order; their count is `n(x)`.
    pub fn containing(&self, x: &S::Point) -> Vec<Membership> {
        self.regions
            .iter()
            .enumerate()
            .filter_map(|(region, r)| {
                let coordinates = self.space.local_coordinates(&r.mode, x)?;
                let standardised = r.shape.standardise(&coordinates);
                (standardised.norm() <= self.radius).then_some(Membership {
                    region,
                    coordinates,
                    standardised,
                })
            })
            .collect()
    }

    /// One dart from `state` (docs/design.md, "Samplers", steps 2–5). On a target error the
    /// chain stays at `state`.
    pub fn step<R, T>(
        &self,
        rng: &mut R,
        state: &ChainState<S::Point, T::Aux>,
        target: &T,
    ) -> DartStep<S::Point, T>
    where
        R: Rng + ?Sized,
        T: LogDensity<S::Point> + ?Sized,
    {
        let members = self.containing(&state.point);
        let mut info = DartInfo {
            regions_containing: members.len(),
            regions: None,
            proposal: None,
            acceptance_probability: 0.0,
            accepted: false,
        };
        if members.is_empty() {
            return Ok((state.clone(), info));
        }
        let source = &members[rng.random_range(0..members.len())];
        let u: f64 = rng.random();
        let target_region = self
            .cumulative_volume
            .iter()
            .position(|c| u < *c)
            .unwrap_or(self.regions.len() - 1);
        info.regions = Some((source.region, target_region));
        let destination = &self.regions[target_region];
        let coordinates = destination.shape.factor() * &source.standardised;
        if !self.space.in_chart_domain(&coordinates) {
            return Ok((state.clone(), info));
        }
        let point = self.space.retract(&destination.mode, &coordinates);
        let reverse_count = self.containing(&point).len();
        if reverse_count == 0 {
            // Only at the rim, by rounding: the reverse dart could not be thrown.
            return Ok((state.clone(), info));
        }
        let candidate = ChainState::at(point, target)?;
        let log_ratio = (members.len() as f64).ln() - (reverse_count as f64).ln() + candidate.log_density
            - state.log_density
            + self.space.chart_density(&coordinates).ln()
            - self.space.chart_density(&source.coordinates).ln();
        let (accepted, acceptance_probability) = if candidate.log_density == f64::NEG_INFINITY {
            (false, 0.0)
        } else {
            metropolis_accept(log_ratio, rng)
        };
        info.acceptance_probability = acceptance_probability;
        info.accepted = accepted;
        let next = if accepted {
            candidate.clone()
        } else {
            state.clone()
        };
        info.proposal = Some(candidate);
        Ok((next, info))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::space::EuclideanSpace;
    use nalgebra::DVector;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn point(values: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(values)
    }

    fn two_regions() -> Darting<EuclideanSpace> {
        let regions = vec![
            DartRegion::new(point(&[0.0, 0.0]), DMatrix::identity(2, 2)).unwrap(),
            DartRegion::new(point(&[10.0, 0.0]), DMatrix::identity(2, 2) * 4.0).unwrap(),
        ];
        Darting::new(EuclideanSpace::new(2), regions, 1.0).unwrap()
    }

    #[test]
    fn a_state_outside_every_region_is_a_rejected_dart() {
        let darting = two_regions();
        let state = ChainState {
            point: point(&[5.0, 5.0]),
            log_density: 0.0,
            aux: (),
        };
        let mut rng = ChaCha8Rng::seed_from_u64(701);
        let target = |_: &DVector<f64>| -> f64 { panic!("no target evaluation for n(x) = 0") };
        let (next, info) = darting.step(&mut rng, &state, &target).unwrap();
        assert_eq!(next, state);
        assert_eq!(info.regions_containing, 0);
        assert_eq!(info.regions, None);
        assert!(!info.accepted);
    }

    #[test]
    fn a_dart_maps_standardised_coordinates_and_uses_the_corrected_ratio() {
        let darting = two_regions();
        // det A₁ = 1 and det A₂ = det(2 I₂) = 4: the second region is the target with
        // probability 4/5.
        assert!((darting.cumulative_volume[0] - 0.2).abs() < 1e-15);
        // Mode 2 twice as dense as mode 1 at corresponding points.
        let target = |x: &DVector<f64>| {
            if x[0] > 5.0 {
                2f64.ln() - 0.5 * ((x[0] - 10.0).powi(2) + x[1] * x[1]) / 4.0
            } else {
                -0.5 * (x[0] * x[0] + x[1] * x[1])
            }
        };
        let state = ChainState::at(point(&[0.3, -0.4]), &target).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(702);
        let mut jumps = 0;
        for _ in 0..200 {
            let (_, info) = darting.step(&mut rng, &state, &target).unwrap();
            match info.regions {
                Some((0, 1)) => {
                    jumps += 1;
                    let proposal = info.proposal.unwrap();
                    // ξ' = A₂ A₁⁻¹ ξ = 2 ξ.
                    assert!((proposal.point - point(&[10.6, -0.8])).norm() < 1e-12);
                    // n(x) = n(x') = 1, J = 1: α = π(x')/π(x) = 2 → always accepted.
                    assert_eq!(info.acceptance_probability, 1.0);
                    assert!(info.accepted);
                }
                Some((0, 0)) => assert!(info.accepted, "a dart onto its own region maps x to x"),
                other => panic!("unexpected regions {other:?}"),
            }
        }
        // 160 expected, standard deviation 5.7.
        assert!(
            (140..=180).contains(&jumps),
            "{jumps} of 200 darts went to the larger region"
        );
    }

    #[test]
    fn bad_regions_are_refused_by_name() {
        let space = EuclideanSpace::new(2);
        assert_eq!(
            Darting::new(space, vec![], 1.0).unwrap_err().parameter,
            "dart_modes"
        );
        let region = DartRegion::new(point(&[0.0, 0.0]), DMatrix::identity(2, 2)).unwrap();
        assert_eq!(
            Darting::new(space, vec![region.clone()], 0.0)
                .unwrap_err()
                .parameter,
            "dart_radius"
        );
        let wrong = DartRegion::new(point(&[0.0]), DMatrix::identity(1, 1)).unwrap();
        assert_eq!(
            Darting::new(space, vec![region, wrong], 1.0)
                .unwrap_err()
                .parameter,
            "dart_covariances"
        );
        let indefinite = DMatrix::from_row_slice(2, 2, &[1.0, 0.0, 0.0, -1.0]);
        assert_eq!(
            DartRegion::new(point(&[0.0, 0.0]), indefinite)
                .unwrap_err()
                .parameter,
            "dart_covariances"
        );
    }
}

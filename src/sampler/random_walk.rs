//! Random-walk Metropolis–Hastings (the baseline) as `init` and `step`, and its proposals on
//! R^d and on poses.

use nalgebra::{DMatrix, DVector, Matrix3, UnitQuaternion, Vector3};
use rand::Rng;
use rand::distr::Distribution;

use super::centred_gaussian::CentredGaussian;
use super::chain_state::metropolis_accept;
use super::target::{AuxOf, ErrorOf};
use super::{ChainState, LocalStepInfo, LogDensity, ParamError, StepError, VonMisesFisher};
use crate::pose::Pose;

/// A proposal `x* ~ Q(x, ·)` with `Q(x, x*) = Q(x*, x)`, so that the MH ratio is `π(x*)/π(x)`.
/// Immutable; the generator is passed in.
pub trait SymmetricProposal<P> {
    /// A draw of `x*` given `x`.
    fn propose<R: Rng + ?Sized>(&self, x: &P, rng: &mut R) -> P;
}

/// `x* ~ N(x, Σ)` on R^d.
#[derive(Clone, Debug)]
pub struct GaussianRandomWalk {
    step: CentredGaussian,
}

impl GaussianRandomWalk {
    /// Steps `N(0, covariance)`; the covariance must be symmetric positive definite.
    pub fn new(covariance: DMatrix<f64>) -> Result<Self, ParamError> {
        let step = CentredGaussian::checked(covariance, "proposal_covariance")?;
        Ok(Self { step })
    }

    /// Steps `N(0, scale² I)` in R^d.
    pub fn isotropic(dimension: usize, scale: f64) -> Result<Self, ParamError> {
        if !(scale.is_finite() && scale > 0.0) {
            return Err(ParamError::new(
                "proposal_scale",
                format!("must be finite and positive, not {scale}"),
            ));
        }
        Self::new(DMatrix::from_diagonal_element(
            dimension,
            dimension,
            scale * scale,
        ))
    }
}

impl SymmetricProposal<DVector<f64>> for GaussianRandomWalk {
    fn propose<R: Rng + ?Sized>(&self, x: &DVector<f64>, rng: &mut R) -> DVector<f64> {
        x + self.step.sample(rng)
    }
}

/// The pose random walk of docs/design.md ("Samplers"): `p* ~ N(p, Σ_p)` and `q* = q ⊗ X` with
/// `X ~ vMF((1,0,0,0), κ)`.
#[derive(Clone, Debug)]
pub struct PoseRandomWalk {
    position: CentredGaussian,
    orientation: VonMisesFisher,
}

impl PoseRandomWalk {
    /// Position steps `N(0, position_covariance)` (m²), orientation steps `vMF` of
    /// concentration κ about the identity.
    pub fn new(position_covariance: Matrix3<f64>, concentration: f64) -> Result<Self, ParamError> {
        let position = CentredGaussian::checked(
            DMatrix::from_column_slice(3, 3, position_covariance.as_slice()),
            "position_covariance",
        )?;
        Ok(Self {
            position,
            orientation: VonMisesFisher::about_identity(concentration)?,
        })
    }
}

impl SymmetricProposal<Pose> for PoseRandomWalk {
    fn propose<R: Rng + ?Sized>(&self, x: &Pose, rng: &mut R) -> Pose {
        let step = self.position.sample(rng);
        let increment: UnitQuaternion<f64> = self.orientation.sample(rng);
        Pose::new(
            x.position() + Vector3::new(step[0], step[1], step[2]),
            x.orientation() * increment,
        )
    }
}

/// The state of a chain at `point`: evaluates the target there.
pub fn init<P, T: LogDensity<P> + ?Sized>(
    point: P,
    target: &T,
) -> Result<ChainState<P, T::Aux>, StepError<T::Error>> {
    ChainState::at(point, target)
}

/// The outcome of a random-walk step with target `T`: the state after it and what it did, or
/// the error.
pub type RandomWalkStep<P, T> =
    Result<(ChainState<P, AuxOf<P, T>>, LocalStepInfo<P, AuxOf<P, T>>), StepError<ErrorOf<P, T>>>;

/// One random-walk MH step with `proposal`: propose, evaluate, accept with probability
/// `min(1, π(x*)/π(x))`.
///
/// On a target error the chain stays at `state` (the caller keeps it).
pub fn step<P, Q, T, R>(
    proposal: &Q,
    rng: &mut R,
    state: &ChainState<P, T::Aux>,
    target: &T,
) -> RandomWalkStep<P, T>
where
    P: Clone,
    Q: SymmetricProposal<P> + ?Sized,
    T: LogDensity<P> + ?Sized,
    R: Rng + ?Sized,
{
    let candidate = init(proposal.propose(&state.point, rng), target)?;
    let (accepted, acceptance_probability) =
        metropolis_accept(candidate.log_density - state.log_density, rng);
    let next = if accepted {
        candidate.clone()
    } else {
        state.clone()
    };
    let info = LocalStepInfo {
        proposal: Some(candidate),
        acceptance_probability,
        accepted,
    };
    Ok((next, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_target_error_is_returned_and_the_state_is_the_callers() {
        let mut rng = ChaCha8Rng::seed_from_u64(502);
        let target = |x: &DVector<f64>| if x[0] > 3.0 { f64::NAN } else { 0.0 };
        let walk = GaussianRandomWalk::isotropic(1, 1.0).unwrap();
        let mut state = init(DVector::from_vec(vec![0.0]), &target).unwrap();
        let error = loop {
            match step(&walk, &mut rng, &state, &target) {
                Ok((next, _)) => state = next,
                Err(error) => break error,
            }
        };
        assert!(matches!(error, StepError::InvalidValue(v) if v.is_nan()));
        assert!(state.point[0] <= 3.0);
    }

    #[test]
    fn bad_covariances_are_refused_by_name() {
        let asymmetric = DMatrix::from_row_slice(2, 2, &[1.0, 0.1, 0.0, 1.0]);
        assert_eq!(
            GaussianRandomWalk::new(asymmetric).unwrap_err().parameter,
            "proposal_covariance"
        );
        assert_eq!(
            PoseRandomWalk::new(-Matrix3::identity(), 1.0)
                .unwrap_err()
                .parameter,
            "position_covariance"
        );
        assert_eq!(
            GaussianRandomWalk::isotropic(2, f64::NAN).unwrap_err().parameter,
            "proposal_scale"
        );
    }
}

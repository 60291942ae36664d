//! The combined kernel as `init` and `step`: with probability `P_check` a dart, else a local
//! random-walk or Kameleon step.

use rand::{Rng, RngExt};

use super::target::{AuxOf, ErrorOf};
use super::{
    ChainState, DartInfo, Darting, Kameleon, KameleonState, LocalStepInfo, LogDensity, ParamError, StepError,
    SymmetricProposal, random_walk,
};
use crate::kernel::Kernel;
use crate::space::StateSpace;

/// The local move of a [`Mixture`], with its parameters.
#[derive(Clone, Debug)]
pub enum LocalKernel<S: StateSpace, K, Q> {
    /// Random-walk Metropolis–Hastings with a symmetric proposal.
    RandomWalk(Q),
    /// MCMC Kameleon.
    Kameleon(Kameleon<S, K>),
}

/// Darts between fixed regions, thrown with probability `probability` (`P_check`) per step.
#[derive(Clone, Debug)]
pub struct DartKernel<S: StateSpace> {
    /// The regions and their radius.
    pub darting: Darting<S>,
    /// `P_check`, in `(0, 1]`.
    pub probability: f64,
}

/// The combined kernel's parameters: a local move and, optionally, darts. While they stay
/// fixed, [`Mixture::step`] is a Metropolis–Hastings kernel that leaves the target invariant.
#[derive(Clone, Debug)]
pub struct Mixture<S: StateSpace, K, Q> {
    local: LocalKernel<S, K, Q>,
    darts: Option<DartKernel<S>>,
}

/// A chain's state under a [`Mixture`]: the local move's state.
#[derive(Clone, Debug)]
pub enum MixtureState<P, A = ()> {
    /// The state of a random-walk chain.
    RandomWalk(ChainState<P, A>),
    /// The state of a Kameleon chain (with its cached proposal).
    Kameleon(KameleonState<P, A>),
}

impl<P, A> MixtureState<P, A> {
    /// The point, its log density and auxiliary value.
    pub fn chain(&self) -> &ChainState<P, A> {
        match self {
            MixtureState::RandomWalk(chain) => chain,
            MixtureState::Kameleon(state) => &state.chain,
        }
    }

    /// [`MixtureState::chain`], by value.
    pub fn into_chain(self) -> ChainState<P, A> {
        match self {
            MixtureState::RandomWalk(chain) => chain,
            MixtureState::Kameleon(state) => state.chain,
        }
    }
}

/// The outcome of a [`Mixture`] step with target `T`: the state after it and what it did, or
/// the error.
pub type MixtureStep<P, T> =
    Result<(MixtureState<P, AuxOf<P, T>>, MixtureInfo<P, AuxOf<P, T>>), StepError<ErrorOf<P, T>>>;

/// What one step of a [`Mixture`] did.
#[derive(Clone, Debug, PartialEq)]
pub enum MixtureInfo<P, A = ()> {
    /// A local step.
    Local(LocalStepInfo<P, A>),
    /// A dart.
    Dart(DartInfo<P, A>),
}

impl<P, A> MixtureInfo<P, A> {
    /// The evaluated proposal, if the step evaluated the target.
    pub fn proposal(&self) -> Option<&ChainState<P, A>> {
        match self {
            MixtureInfo::Local(info) => info.proposal.as_ref(),
            MixtureInfo::Dart(info) => info.proposal.as_ref(),
        }
    }

    /// Whether the chain moved to the proposal.
    pub fn accepted(&self) -> bool {
        match self {
            MixtureInfo::Local(info) => info.accepted,
            MixtureInfo::Dart(info) => info.accepted,
        }
    }
}

impl<S, K, Q> Mixture<S, K, Q>
where
    S: StateSpace,
    K: Kernel<S::Point>,
    Q: SymmetricProposal<S::Point>,
{
    /// The kernel of `local` steps and, if given, darts; a dart probability outside `(0, 1]`
    /// is refused.
    pub fn new(local: LocalKernel<S, K, Q>, darts: Option<DartKernel<S>>) -> Result<Self, ParamError> {
        if let Some(darts) = &darts
            && !(darts.probability > 0.0 && darts.probability <= 1.0)
        {
            return Err(ParamError::new(
                "dart_probability",
                format!("must be in (0, 1] when darting, not {}", darts.probability),
            ));
        }
        Ok(Self { local, darts })
    }

    /// The local move.
    pub fn local(&self) -> &LocalKernel<S, K, Q> {
        &self.local
    }

    /// The Kameleon proposal, for a Kameleon local move.
    pub fn kameleon(&self) -> Option<&Kameleon<S, K>> {
        match &self.local {
            LocalKernel::RandomWalk(_) => None,
            LocalKernel::Kameleon(kameleon) => Some(kameleon),
        }
    }

    /// The darts, if any.
    pub fn darts(&self) -> Option<&DartKernel<S>> {
        self.darts.as_ref()
    }

    pub(crate) fn kameleon_mut(&mut self) -> Option<&mut Kameleon<S, K>> {
        match &mut self.local {
            LocalKernel::RandomWalk(_) => None,
            LocalKernel::Kameleon(kameleon) => Some(kameleon),
        }
    }

    pub(crate) fn set_darts(&mut self, darts: Option<DartKernel<S>>) {
        self.darts = darts;
    }

    /// The state at `chain`, an evaluated point, for these parameters.
    pub fn init<A>(&self, chain: ChainState<S::Point, A>) -> MixtureState<S::Point, A> {
        match &self.local {
            LocalKernel::RandomWalk(_) => MixtureState::RandomWalk(chain),
            LocalKernel::Kameleon(kameleon) => MixtureState::Kameleon(kameleon.init(chain)),
        }
    }

    /// One step from `state`, which these parameters made: a dart with probability `P_check`,
    /// else a local step. On an error the chain stays at `state`.
    pub fn step<R, T>(
        &self,
        rng: &mut R,
        state: &MixtureState<S::Point, T::Aux>,
        target: &T,
    ) -> MixtureStep<S::Point, T>
    where
        R: Rng + ?Sized,
        T: LogDensity<S::Point> + ?Sized,
    {
        if let Some(darts) = &self.darts
            && rng.random::<f64>() < darts.probability
        {
            let (next, info) = darts.darting.step(rng, state.chain(), target)?;
            let next = if info.accepted {
                self.init(next)
            } else {
                state.clone()
            };
            return Ok((next, MixtureInfo::Dart(info)));
        }
        match (&self.local, state) {
            (LocalKernel::RandomWalk(proposal), state) => {
                let (next, info) = random_walk::step(proposal, rng, state.chain(), target)?;
                Ok((MixtureState::RandomWalk(next), MixtureInfo::Local(info)))
            }
            (LocalKernel::Kameleon(kameleon), MixtureState::Kameleon(state)) => {
                let (next, info) = kameleon.step(rng, state, target)?;
                Ok((MixtureState::Kameleon(next), MixtureInfo::Local(info)))
            }
            (LocalKernel::Kameleon(kameleon), MixtureState::RandomWalk(chain)) => {
                let (next, info) = kameleon.step(rng, &kameleon.init(chain.clone()), target)?;
                Ok((MixtureState::Kameleon(next), MixtureInfo::Local(info)))
            }
        }
    }
}

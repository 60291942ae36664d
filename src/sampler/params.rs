//! What a [`Sampler`](super::Sampler) is built from, and the defaults every API shares.

use nalgebra::DMatrix;

use super::KameleonParams;

/// The burn-in length of every API's defaults ([`SamplerParams::new`], the learner's options
/// and the C options): the paper's 100 iterations.
pub const DEFAULT_BURN_IN: usize = 100;
/// The dart radius ω of the paper.
pub const DEFAULT_DART_RADIUS: f64 = 0.7;
/// The dart probability `P_check` of the paper.
pub const DEFAULT_DART_PROBABILITY: f64 = 0.5;

/// The local move of the combined kernel, before adaptation.
#[derive(Clone, Debug)]
pub enum LocalAlgorithm<K, Q> {
    /// Random-walk Metropolis–Hastings with a symmetric proposal.
    RandomWalk(Q),
    /// MCMC Kameleon with a kernel (whose width is kept unless `params.median_heuristic`).
    Kameleon {
        /// The kernel `k`.
        kernel: K,
        /// Noise, scale, subsample size and adaptation.
        params: KameleonParams,
    },
}

/// Generalized Darting between regions around known modes.
#[derive(Clone, Debug, PartialEq)]
pub struct DartingParams<P> {
    /// The modes `μ_i` (for the learner, the demonstrations).
    pub modes: Vec<P>,
    /// One covariance per mode (`d × d`, in the chart at the mode), or `None`: estimated during
    /// burn-in and fixed after it (see [`Adaptation`](super::Adaptation)).
    pub covariances: Option<Vec<DMatrix<f64>>>,
    /// ω, the radius of the regions in standard deviations.
    pub radius: f64,
    /// `P_check`, the probability of a dart in each iteration.
    pub probability: f64,
}

impl<P> DartingParams<P> {
    /// Darting between `modes` with covariances estimated during burn-in and the paper's
    /// ω = 0.7 and `P_check` = 0.5.
    pub fn new(modes: Vec<P>) -> Self {
        Self {
            modes,
            covariances: None,
            radius: DEFAULT_DART_RADIUS,
            probability: DEFAULT_DART_PROBABILITY,
        }
    }
}

/// Everything a [`Sampler`](super::Sampler) is built from besides its space, target and start.
#[derive(Clone, Debug)]
pub struct SamplerParams<P, K, Q> {
    /// The local move.
    pub local: LocalAlgorithm<K, Q>,
    /// Darting, or `None`.
    pub darting: Option<DartingParams<P>>,
    /// Iterations of burn-in, run by the first [`Sampler::run`](super::Sampler::run) before any
    /// sample is given out.
    pub burn_in: usize,
    /// Seed of the chain's ChaCha8 generator: the same seed, parameters and target give the
    /// same chain (on any platform, for a given graspmc version).
    pub seed: u64,
    /// Points the Kameleon subsample is drawn from besides the chain's history (the rough
    /// sketch); unused by the random walk.
    pub sketch: Vec<P>,
}

impl<P, K, Q> SamplerParams<P, K, Q> {
    /// `local` alone: no darting, [`DEFAULT_BURN_IN`], seed 0, no sketch.
    pub fn new(local: LocalAlgorithm<K, Q>) -> Self {
        Self {
            local,
            darting: None,
            burn_in: DEFAULT_BURN_IN,
            seed: 0,
            sketch: Vec::new(),
        }
    }
}

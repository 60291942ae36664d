mod adaptation;
mod centred_gaussian;
mod chain_state;
mod darting;
mod driver;
mod error;
mod kameleon;
mod mixture;
mod params;
pub mod random_walk;
mod region_estimate;
mod target;
mod vmf;

pub use adaptation::Adaptation;
pub use chain_state::{ChainState, LocalStepInfo};
pub use darting::{DartInfo, DartRegion, DartStep, Darting, Membership};
pub use driver::{Advance, EuclideanSampler, Iteration, MoveCounts, PoseSampler, Sampler, SamplerStats};
pub use error::{ParamError, Phase, SamplerError, StepError};
pub use kameleon::{
    DEFAULT_SUBSAMPLE_SIZE, Kameleon, KameleonParams, KameleonState, KameleonStep, TARGET_ACCEPTANCE,
    default_scale,
};
pub use mixture::{DartKernel, LocalKernel, Mixture, MixtureInfo, MixtureState, MixtureStep};
pub use params::{
    DEFAULT_BURN_IN, DEFAULT_DART_PROBABILITY, DEFAULT_DART_RADIUS, DartingParams, LocalAlgorithm,
    SamplerParams,
};
pub use random_walk::{GaussianRandomWalk, PoseRandomWalk, RandomWalkStep, SymmetricProposal};
pub use region_estimate::{MIN_SAMPLES_PER_DIMENSION, RegionEstimate, estimate_region_covariances};
pub use target::{AuxOf, ErrorOf, LogDensity};
pub use vmf::{VonMisesFisher, log_bessel_i1, log_normaliser};

mod centred_gaussian;
mod chain_state;
mod darting;
mod driver;
mod error;
mod kameleon;
pub mod random_walk;
mod region_estimate;
mod target;
mod vmf;

pub use chain_state::{ChainState, LocalStepInfo};
pub use darting::{DartInfo, DartRegion, DartStep, Darting, Membership};
pub use driver::{
    DEFAULT_BURN_IN, DEFAULT_DART_PROBABILITY, DEFAULT_DART_RADIUS, DartingParams, EuclideanSampler,
    Iteration, LocalAlgorithm, MoveCounts, PoseSampler, Sampler, SamplerParams, SamplerStats,
};
pub use error::{ParamError, Phase, SamplerError, StepError};
pub use kameleon::{
    DEFAULT_SUBSAMPLE_SIZE, Kameleon, KameleonParams, KameleonState, KameleonStep, TARGET_ACCEPTANCE,
    default_scale,
};
pub use random_walk::{GaussianRandomWalk, PoseRandomWalk, SymmetricProposal};
pub use region_estimate::{MIN_SAMPLES_PER_DIMENSION, RegionEstimate, estimate_region_covariances};
pub use target::{LogDensity, TargetError};
pub use vmf::{VonMisesFisher, log_bessel_i1, log_normaliser};

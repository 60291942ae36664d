//! What a learner is built from: the algorithm, the bias of the rough sketch, the paper's
//! parameters.

use nalgebra::{DMatrix, Matrix3};

use super::LearnerError;
use super::explore::{DEFAULT_EXPLORATION, ExplorationOptions};
use crate::kernel::DualQuaternionKernel;
use crate::pose::TranslationWeight;
use crate::sampler::{
    DEFAULT_BURN_IN, DEFAULT_DART_PROBABILITY, DEFAULT_DART_RADIUS, DEFAULT_SUBSAMPLE_SIZE, ParamError,
    PoseRandomWalk, default_scale,
};

/// The post-burn-in iterations of the paper.
pub const DEFAULT_ITERATIONS: usize = 1000;

/// How much the rough sketch knows of valid grasps (docs/design.md, "The learner").
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Bias {
    /// Random-walk proposals only, none of them a valid grasp.
    #[default]
    Impartial,
    /// The impartial sketch plus the demonstrations, its only valid grasps.
    Weak,
    /// A sketch holding [`SketchOptions::strong_valid`] valid grasps (random-walk proposals).
    Strong,
}

impl Bias {
    /// Every level, from the least to the most informed.
    pub const ALL: [Bias; 3] = [Bias::Impartial, Bias::Weak, Bias::Strong];

    /// `impartial`, `weak` or `strong`.
    pub fn name(self) -> &'static str {
        match self {
            Bias::Impartial => "impartial",
            Bias::Weak => "weak",
            Bias::Strong => "strong",
        }
    }
}

/// The step sizes of the random walk (the baseline, and the walk the rough sketch is drawn
/// from): position steps `N(0, σ_p² I)` and orientation steps vMF of concentration
/// `κ = 4 / σ_r²`, whose rotation vectors have a standard deviation close to `σ_r` per axis.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkSteps {
    /// `σ_p`, metres.
    pub position: f64,
    /// `σ_r`, radians.
    pub rotation: f64,
}

impl Default for WalkSteps {
    /// 1 cm and 0.1 rad.
    fn default() -> Self {
        Self {
            position: 0.01,
            rotation: 0.1,
        }
    }
}

impl WalkSteps {
    /// The pose random walk with these steps.
    pub fn walk(&self) -> Result<PoseRandomWalk, LearnerError> {
        self.check()?;
        PoseRandomWalk::new(
            Matrix3::identity() * self.position.powi(2),
            4.0 / self.rotation.powi(2),
        )
        .map_err(LearnerError::InvalidOption)
    }

    /// `diag(σ_p² I₃, σ_r² I₃)`, the walk's step covariance in the pose chart.
    pub fn chart_covariance(&self) -> DMatrix<f64> {
        DMatrix::from_fn(6, 6, |i, j| match (i == j, i < 3) {
            (false, _) => 0.0,
            (true, true) => self.position.powi(2),
            (true, false) => self.rotation.powi(2),
        })
    }

    pub(crate) fn check(&self) -> Result<(), LearnerError> {
        positive("walk_position_step", self.position)?;
        positive("walk_rotation_step", self.rotation)
    }
}

/// How the rough sketch is drawn (docs/design.md, "The learner"): random-walk
/// Metropolis–Hastings chains from the demonstrations, in turn, whose proposals (accepted or
/// not) make the sketch.
#[derive(Clone, Debug, PartialEq)]
pub struct SketchOptions {
    /// How much of valid grasps the sketch holds.
    pub bias: Bias,
    /// Random-walk proposals in the sketch (the paper's 1000), the demonstrations of
    /// [`Bias::Weak`] not counted.
    pub size: usize,
    /// How many of them are distinct valid grasps with [`Bias::Strong`] (the paper's 500).
    pub strong_valid: usize,
    /// The walk's steps.
    pub steps: WalkSteps,
    /// Evaluations after which drawing stops even if the sketch is not full (a strong sketch
    /// on an object where valid grasps are rare). What was found is kept and counted in
    /// [`RoughSketch::valid_count`].
    pub max_evaluations: usize,
    /// Seed of the walk's generator.
    pub seed: u64,
}

impl Default for SketchOptions {
    /// Impartial, 1000 proposals, 500 valid for the strong bias, [`WalkSteps::default`], at
    /// most 50,000 evaluations, seed 0.
    fn default() -> Self {
        Self {
            bias: Bias::Impartial,
            size: 1000,
            strong_valid: 500,
            steps: WalkSteps::default(),
            max_evaluations: 50_000,
            seed: 0,
        }
    }
}

impl SketchOptions {
    pub(crate) fn check(&self) -> Result<(), LearnerError> {
        self.steps.check()?;
        if self.size == 0 {
            return Err(invalid("sketch_size", "must be at least 1"));
        }
        if self.bias == Bias::Strong && self.strong_valid > self.size {
            return Err(invalid(
                "strong_valid",
                format!("is {} but the sketch holds only {}", self.strong_valid, self.size),
            ));
        }
        Ok(())
    }
}

/// The local move of the learner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LearnerAlgorithm {
    /// MCMC Kameleon with the dual-quaternion kernel.
    #[default]
    Kameleon,
    /// Random-walk Metropolis–Hastings with [`LearnerOptions::walk`] steps (the baseline).
    RandomWalk,
}

/// Where the dart regions' covariances come from.
#[derive(Clone, Debug, Default, PartialEq)]
pub enum RegionCovariances {
    /// Second moments of the valid grasps the sketch's walk proposed
    /// ([`RoughSketch::found`](super::RoughSketch::found), whatever the bias) about
    /// the demonstration nearest to each: a region of its own with at least 60 of them, else
    /// the pooled moment, else (no sketch, or too few valid grasps in it) the walk's step
    /// covariance ([`WalkSteps::chart_covariance`]).
    #[default]
    FromSketch,
    /// One `6 × 6` covariance per demonstration, in the chart at it (metres, radians).
    Given(Vec<DMatrix<f64>>),
}

/// Where the learner's chains start.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ChainStarts {
    /// One chain, at the demonstration of highest quality (the paper's).
    #[default]
    Best,
    /// One chain at each valid demonstration (the best first, then in the demonstrations'
    /// order), advanced in turn, one iteration each; every chain has its own burn-in and
    /// generator and the grasp density as its stationary density.
    EachValidDemonstration,
}

/// Everything a [`Learner`](super::Learner) is built from besides the evaluator and the
/// demonstrations. [`LearnerOptions::default`] gives graspmc's default learner,
/// [`LearnerOptions::paper`] the paper's (docs/design.md, "The learner").
#[derive(Clone, Debug, PartialEq)]
pub struct LearnerOptions {
    /// The local move.
    pub algorithm: LearnerAlgorithm,
    /// How the rough sketch is drawn when the learner draws it (no sketch given); only
    /// Kameleon uses a sketch.
    pub sketch: SketchOptions,
    /// `c`, the kernel's translation weight (the paper sweeps 0 to 0.2).
    pub translation_weight: f64,
    /// `u`, the kernel's length unit in metres (docs/design.md, "The dual-quaternion kernel").
    pub kernel_length_unit: f64,
    /// The kernel width `ℓ`, or `None`: the median heuristic over the subsample.
    pub kernel_width: Option<f64>,
    /// Burn-in iterations ([`DEFAULT_BURN_IN`], the paper's 100).
    pub burn_in: usize,
    /// `n`, the Kameleon subsample size (the paper's 100).
    pub subsample_size: usize,
    /// `ν`, the scale of the kernel term: its start value when learnt.
    pub scale: f64,
    /// Whether `ν` is learnt during burn-in towards an acceptance rate of 0.234.
    pub learn_scale: bool,
    /// `γ_p`, the Kameleon position noise (metres).
    pub position_noise: f64,
    /// `γ_r`, the Kameleon rotation noise (radians).
    pub rotation_noise: f64,
    /// The random walk's steps (with [`LearnerAlgorithm::RandomWalk`]).
    pub walk: WalkSteps,
    /// `P_check`, the probability of a dart in each iteration (0: no darting).
    pub dart_probability: f64,
    /// ω, the radius of the dart regions in standard deviations.
    pub dart_radius: f64,
    /// The dart regions' covariances.
    pub region_covariances: RegionCovariances,
    /// Where the chains start: how many chains there are.
    pub chains: ChainStarts,
    /// The frontier search beside the chains (none in the paper's learner).
    pub exploration: ExplorationOptions,
    /// Seed of the chains' generators (the first chain's, from which the others' are drawn).
    pub seed: u64,
}

impl Default for LearnerOptions {
    /// graspmc's default learner (docs/design.md, "The learner"): one random-walk chain at
    /// each valid demonstration with [`DEFAULT_WALK_STEPS`], burn-in
    /// [`DEFAULT_CHAIN_BURN_IN`] per chain, no sketch, no darts, and the exploration
    /// [`DEFAULT_EXPLORATION`] beside the chains; the Kameleon values (unused) as
    /// [`LearnerOptions::paper`]; seed 0.
    fn default() -> Self {
        Self {
            algorithm: LearnerAlgorithm::RandomWalk,
            walk: DEFAULT_WALK_STEPS,
            dart_probability: 0.0,
            chains: ChainStarts::EachValidDemonstration,
            exploration: DEFAULT_EXPLORATION,
            burn_in: DEFAULT_CHAIN_BURN_IN,
            ..Self::paper()
        }
    }
}

/// The burn-in of each of the default learner's chains: a random walk adapts nothing, so
/// burn-in only drops the states nearest the start.
pub const DEFAULT_CHAIN_BURN_IN: usize = 20;

/// The default learner's random-walk steps: 5 mm and 0.1 rad.
pub const DEFAULT_WALK_STEPS: WalkSteps = WalkSteps {
    position: 0.005,
    rotation: 0.1,
};

impl LearnerOptions {
    /// Kameleon with darting, the paper's parameters: one chain at the best demonstration,
    /// burn-in 100, `n = 100`, `ν = 2.38/√6` learnt, `P_check = 0.5`, ω = 0.7, `c = 0.05` with
    /// `u = 1 cm`, the median heuristic; `γ_p = 1 mm`, `γ_r = 0.01 rad`; an impartial sketch;
    /// seed 0.
    pub fn paper() -> Self {
        Self {
            algorithm: LearnerAlgorithm::Kameleon,
            sketch: SketchOptions::default(),
            translation_weight: TranslationWeight::default().weight,
            kernel_length_unit: TranslationWeight::default().length_unit,
            kernel_width: None,
            burn_in: DEFAULT_BURN_IN,
            subsample_size: DEFAULT_SUBSAMPLE_SIZE,
            scale: default_scale(6),
            learn_scale: true,
            position_noise: 0.001,
            rotation_noise: 0.01,
            walk: WalkSteps::default(),
            dart_probability: DEFAULT_DART_PROBABILITY,
            dart_radius: DEFAULT_DART_RADIUS,
            region_covariances: RegionCovariances::FromSketch,
            chains: ChainStarts::Best,
            exploration: ExplorationOptions::default(),
            seed: 0,
        }
    }

    /// The random-walk baseline: [`LearnerAlgorithm::RandomWalk`] without darting, the other
    /// values as [`LearnerOptions::paper`] (one chain, at the best demonstration).
    pub fn random_walk() -> Self {
        Self {
            algorithm: LearnerAlgorithm::RandomWalk,
            dart_probability: 0.0,
            ..Self::paper()
        }
    }

    /// Checks every option (for `demonstrations` demonstrations) before anything is evaluated.
    pub(crate) fn check(&self, demonstrations: usize) -> Result<(), LearnerError> {
        self.kernel()?;
        self.walk.check()?;
        self.sketch.check()?;
        self.exploration.check()?;
        positive("position_noise", self.position_noise)?;
        positive("rotation_noise", self.rotation_noise)?;
        positive("scale", self.scale)?;
        positive("dart_radius", self.dart_radius)?;
        if self.subsample_size == 0 {
            return Err(invalid("subsample", "must be at least 1"));
        }
        if !(0.0..=1.0).contains(&self.dart_probability) {
            return Err(invalid(
                "dart_probability",
                format!("must be in [0, 1], not {}", self.dart_probability),
            ));
        }
        if let RegionCovariances::Given(covariances) = &self.region_covariances {
            if covariances.len() != demonstrations {
                return Err(invalid(
                    "dart_covariances",
                    format!(
                        "{} covariances for {demonstrations} demonstrations",
                        covariances.len()
                    ),
                ));
            }
            if let Some(bad) = covariances.iter().position(|c| c.shape() != (6, 6)) {
                return Err(invalid(
                    "dart_covariances",
                    format!("covariance {bad} is not 6 × 6"),
                ));
            }
        }
        Ok(())
    }

    /// The kernel of these options, with width `ℓ` (1 until the median heuristic sets it).
    pub(crate) fn kernel(&self) -> Result<DualQuaternionKernel, LearnerError> {
        if !(self.translation_weight.is_finite() && self.translation_weight >= 0.0) {
            return Err(invalid(
                "translation_weight",
                format!("must be finite and at least 0, not {}", self.translation_weight),
            ));
        }
        positive("kernel_length_unit", self.kernel_length_unit)?;
        if let Some(width) = self.kernel_width {
            positive("kernel_width", width)?;
        }
        let weight = TranslationWeight {
            weight: self.translation_weight,
            length_unit: self.kernel_length_unit,
        };
        Ok(DualQuaternionKernel::new(
            weight,
            self.kernel_width.unwrap_or(1.0),
        ))
    }
}

pub(crate) fn invalid(parameter: &'static str, reason: impl Into<String>) -> LearnerError {
    LearnerError::InvalidOption(ParamError {
        parameter,
        reason: reason.into(),
    })
}

pub(crate) fn positive(parameter: &'static str, value: f64) -> Result<(), LearnerError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(
            parameter,
            format!("must be finite and positive, not {value}"),
        ))
    }
}

//! Burn-in adaptation: the Kameleon subsample redrawn, `ν` learnt, the kernel width set and the
//! dart covariances estimated, until the kernel's parameters are frozen.

use nalgebra::DMatrix;
use rand::Rng;
use rand::seq::index;

use super::centred_gaussian::CentredGaussian;
use super::region_estimate::estimate_region_covariances;
use super::{
    ChainState, DartKernel, DartRegion, Darting, DartingParams, Kameleon, LocalAlgorithm, LocalKernel,
    LogDensity, Mixture, MixtureInfo, MixtureState, MixtureStep, ParamError, SamplerParams, StepError,
    SymmetricProposal, TARGET_ACCEPTANCE,
};
use crate::kernel::{Kernel, median_heuristic_width};
use crate::space::StateSpace;

/// The burn-in of a chain: runs the combined kernel while adapting its parameters, and yields
/// them frozen at the end ([`Adaptation::finish`]).
///
/// Before every burn-in iteration
/// - a Kameleon chain redraws its subsample `z` of `n` points from the sketch plus the chain's
///   history so far (uniformly, without replacement; with `median_heuristic` it resets the
///   kernel width), and after it learns `ν` if asked (Robbins–Monro on `log ν`,
///   `log ν += t^(−0.6) (a_t − 0.234)` with `a_t` the acceptance probability of local step
///   `t`);
/// - dart covariances that were not given are estimated: the first half of burn-in takes local
///   steps only; then a shared covariance (the second moment of the chart coordinates of those
///   states about their nearest mode, nearest in the plain chart norm) makes provisional
///   regions for the second half, with darting on; at the end each mode gets the second moment
///   of the second half's states assigned to it (nearest in the provisional Mahalanobis norm)
///   when it has at least [`MIN_SAMPLES_PER_DIMENSION`](super::MIN_SAMPLES_PER_DIMENSION)` · d`
///   of them, else the pooled estimate of all of them.
///
/// At the end the Kameleon subsample is drawn one last time and everything is frozen: from
/// then on the chain is a true MH chain.
#[derive(Clone, Debug)]
pub struct Adaptation<S: StateSpace> {
    space: S,
    burn_in: usize,
    done: usize,
    kameleon: Option<KameleonAdaptation>,
    darting: DartingStage<S>,
    sketch: Vec<S::Point>,
    /// The chain's states so far, the start's included.
    history: Vec<S::Point>,
}

#[derive(Clone, Debug)]
struct KameleonAdaptation {
    subsample_size: usize,
    median_heuristic: bool,
    /// `log ν` and the number of its updates, when `ν` is learnt.
    scale: Option<(f64, u64)>,
}

#[derive(Clone, Debug)]
enum DartingStage<S: StateSpace> {
    /// Off, or with covariances given: nothing to adapt.
    Settled,
    /// Covariances to be estimated: local steps only until the middle of burn-in.
    Waiting {
        modes: Vec<S::Point>,
        radius: f64,
        probability: f64,
    },
    /// Regions with the shared estimate, in the second half of burn-in; `from` is the index of
    /// the first history entry of that half.
    Provisional { shared: CentredGaussian, from: usize },
}

impl<S: StateSpace> Adaptation<S> {
    /// The adaptation of `params` (its seed aside) for a chain starting at `start`, with the
    /// kernel it starts from. Checks every parameter.
    pub fn new<K, Q>(
        space: S,
        start: &S::Point,
        params: SamplerParams<S::Point, K, Q>,
    ) -> Result<(Self, Mixture<S, K, Q>), ParamError>
    where
        K: Kernel<S::Point>,
        Q: SymmetricProposal<S::Point>,
    {
        if !space.contains(start) {
            return Err(ParamError::new(
                "start",
                "is not a finite point of the space's dimension",
            ));
        }
        if !params.sketch.iter().all(|x| space.contains(x)) {
            return Err(ParamError::new(
                "sketch",
                "holds a point that is not a finite point of the space",
            ));
        }
        let (darts, darting) = darting_stage(&space, params.darting, params.burn_in)?;
        let (local, kameleon) = match params.local {
            LocalAlgorithm::RandomWalk(proposal) => (LocalKernel::RandomWalk(proposal), None),
            LocalAlgorithm::Kameleon { kernel, params } => {
                if params.subsample_size == 0 {
                    return Err(ParamError::new("subsample", "must be at least 1"));
                }
                let kameleon = Kameleon::new(space.clone(), kernel, &params.noise, params.scale)?;
                let adaptation = KameleonAdaptation {
                    subsample_size: params.subsample_size,
                    median_heuristic: params.median_heuristic,
                    scale: params.learn_scale.then(|| (params.scale.ln(), 0)),
                };
                (LocalKernel::Kameleon(kameleon), Some(adaptation))
            }
        };
        let adaptation = Self {
            space,
            burn_in: params.burn_in,
            done: 0,
            kameleon,
            darting,
            sketch: params.sketch,
            history: vec![start.clone()],
        };
        Ok((adaptation, Mixture::new(local, darts)?))
    }

    /// The burn-in length.
    pub fn burn_in(&self) -> usize {
        self.burn_in
    }

    /// Burn-in iterations done.
    pub fn iterations(&self) -> usize {
        self.done
    }

    /// Whether every burn-in iteration ran (then [`Adaptation::finish`] is next).
    pub fn is_finished(&self) -> bool {
        self.done >= self.burn_in
    }

    /// One burn-in iteration from `state` with `kernel` (the one [`Adaptation::new`] gave):
    /// adapts the kernel's parameters, makes the state again for them and steps. On an error
    /// the chain stays at `state`, and the iteration can be tried again.
    pub fn step<K, Q, R, T>(
        &mut self,
        kernel: &mut Mixture<S, K, Q>,
        rng: &mut R,
        state: &MixtureState<S::Point, T::Aux>,
        target: &T,
    ) -> MixtureStep<S::Point, T>
    where
        K: Kernel<S::Point>,
        Q: SymmetricProposal<S::Point>,
        R: Rng + ?Sized,
        T: LogDensity<S::Point> + ?Sized,
    {
        if self.done == self.burn_in / 2 {
            self.start_provisional_darts(kernel)?;
        }
        self.draw_subsample(kernel, rng);
        let adapted = kernel.init(state.chain().clone());
        let (next, info) = kernel.step(rng, &adapted, target)?;
        if let (MixtureInfo::Local(local), Some(kameleon)) = (&info, kernel.kameleon_mut())
            && let Some(KameleonAdaptation {
                scale: Some((log_scale, updates)),
                ..
            }) = &mut self.kameleon
        {
            *updates += 1;
            let rate = (*updates as f64).powf(-0.6);
            *log_scale =
                (*log_scale + rate * (local.acceptance_probability - TARGET_ACCEPTANCE)).clamp(-30.0, 30.0);
            kameleon.set_scale(log_scale.exp());
        }
        self.history.push(next.chain().point.clone());
        self.done += 1;
        Ok((next, info))
    }

    /// Ends burn-in: fixes the dart regions, draws the Kameleon subsample a last time, and
    /// returns the state at `chain` for the frozen `kernel`. On an error nothing changed.
    pub fn finish<K, Q, R, A, E>(
        &self,
        kernel: &mut Mixture<S, K, Q>,
        rng: &mut R,
        chain: ChainState<S::Point, A>,
    ) -> Result<MixtureState<S::Point, A>, StepError<E>>
    where
        K: Kernel<S::Point>,
        Q: SymmetricProposal<S::Point>,
        R: Rng + ?Sized,
    {
        if let DartingStage::Provisional { shared, from } = &self.darting
            && let Some(darts) = kernel.darts()
        {
            let provisional = &darts.darting;
            let modes: Vec<S::Point> = provisional.regions().iter().map(|r| r.mode().clone()).collect();
            let estimate = estimate_region_covariances(&self.space, &modes, &self.history[*from..], |xi| {
                shared.standardise(xi).norm_squared()
            });
            let fallback = estimate
                .pooled
                .unwrap_or_else(|| provisional.regions()[0].covariance());
            let fixed = estimated_regions(
                &self.space,
                &modes,
                |i| estimate.per_mode[i].clone().unwrap_or_else(|| fallback.clone()),
                provisional.radius(),
            )?;
            let probability = darts.probability;
            kernel.set_darts(Some(DartKernel {
                darting: fixed,
                probability,
            }));
        }
        self.draw_subsample(kernel, rng);
        Ok(kernel.init(chain))
    }

    /// At the middle of burn-in, regions with the shared estimate of the first half.
    fn start_provisional_darts<K, Q, E>(&mut self, kernel: &mut Mixture<S, K, Q>) -> Result<(), StepError<E>>
    where
        K: Kernel<S::Point>,
        Q: SymmetricProposal<S::Point>,
    {
        let DartingStage::Waiting {
            modes,
            radius,
            probability,
        } = &self.darting
        else {
            return Ok(());
        };
        let estimate = estimate_region_covariances(&self.space, modes, &self.history, |xi| xi.norm_squared());
        let pooled = estimate.pooled.ok_or(StepError::DartCovariances)?;
        let darting = estimated_regions(&self.space, modes, |_| pooled.clone(), *radius)?;
        let shared = CentredGaussian::new(pooled).ok_or(StepError::DartCovariances)?;
        kernel.set_darts(Some(DartKernel {
            darting,
            probability: *probability,
        }));
        self.darting = DartingStage::Provisional {
            shared,
            from: self.history.len(),
        };
        Ok(())
    }

    /// Draws the Kameleon subsample from the sketch and the history (uniformly, without
    /// replacement) and applies the median heuristic.
    fn draw_subsample<K, Q, R>(&self, kernel: &mut Mixture<S, K, Q>, rng: &mut R)
    where
        K: Kernel<S::Point>,
        Q: SymmetricProposal<S::Point>,
        R: Rng + ?Sized,
    {
        let (Some(adaptation), Some(kameleon)) = (&self.kameleon, kernel.kameleon_mut()) else {
            return;
        };
        let pool = self.sketch.len() + self.history.len();
        let chosen = index::sample(rng, pool, adaptation.subsample_size.min(pool));
        let subsample: Vec<S::Point> = chosen
            .iter()
            .map(|i| match i.checked_sub(self.sketch.len()) {
                None => self.sketch[i].clone(),
                Some(h) => self.history[h].clone(),
            })
            .collect();
        if adaptation.median_heuristic
            && let Some(width) = median_heuristic_width(kameleon.kernel(), &subsample)
        {
            kameleon.set_kernel_width(width);
        }
        kameleon.set_subsample(subsample);
    }
}

/// Checks the darting parameters: the darts to start with (given covariances) and what is
/// left to adapt.
fn darting_stage<S: StateSpace>(
    space: &S,
    params: Option<DartingParams<S::Point>>,
    burn_in: usize,
) -> Result<(Option<DartKernel<S>>, DartingStage<S>), ParamError> {
    let Some(params) = params else {
        return Ok((None, DartingStage::Settled));
    };
    if !(0.0..=1.0).contains(&params.probability) {
        return Err(ParamError::new(
            "dart_probability",
            format!("must be in [0, 1], not {}", params.probability),
        ));
    }
    if params.probability == 0.0 {
        return Ok((None, DartingStage::Settled));
    }
    if params.modes.is_empty() {
        return Err(ParamError::new("dart_modes", "darting needs at least one mode"));
    }
    if !params.modes.iter().all(|m| space.contains(m)) {
        return Err(ParamError::new(
            "dart_modes",
            "holds a point that is not a finite point of the space",
        ));
    }
    if !(params.radius.is_finite() && params.radius > 0.0) {
        return Err(ParamError::new(
            "dart_radius",
            format!("must be finite and positive, not {}", params.radius),
        ));
    }
    match params.covariances {
        Some(covariances) => {
            if covariances.len() != params.modes.len() {
                return Err(ParamError::new(
                    "dart_covariances",
                    format!(
                        "{} covariances for {} modes",
                        covariances.len(),
                        params.modes.len()
                    ),
                ));
            }
            let regions = params
                .modes
                .into_iter()
                .zip(covariances)
                .map(|(mode, covariance)| DartRegion::new(mode, covariance))
                .collect::<Result<Vec<_>, _>>()?;
            let darts = DartKernel {
                darting: Darting::new(space.clone(), regions, params.radius)?,
                probability: params.probability,
            };
            Ok((Some(darts), DartingStage::Settled))
        }
        None if burn_in < 2 => Err(ParamError::new(
            "burn_in",
            format!("must be at least 2 to estimate the dart covariances, not {burn_in}"),
        )),
        None => Ok((
            None,
            DartingStage::Waiting {
                modes: params.modes,
                radius: params.radius,
                probability: params.probability,
            },
        )),
    }
}

/// Regions from estimated covariances (positive definite by construction, so a failure is one
/// of the estimate) around `modes`, of the radius checked when the darting was set up.
fn estimated_regions<S: StateSpace, E>(
    space: &S,
    modes: &[S::Point],
    covariance: impl Fn(usize) -> DMatrix<f64>,
    radius: f64,
) -> Result<Darting<S>, StepError<E>> {
    let regions = modes
        .iter()
        .enumerate()
        .map(|(i, mode)| {
            let shape = CentredGaussian::new(covariance(i)).ok_or(StepError::DartCovariances)?;
            Ok(DartRegion::with_shape(mode.clone(), shape))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Darting::with_regions(space.clone(), regions, radius))
}

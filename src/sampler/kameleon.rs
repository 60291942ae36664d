//! MCMC Kameleon (kernel adaptive Metropolis–Hastings, Sejdinovic et al. 2014) on the chart of
//! a state space, with the exact proposal ratio of docs/design.md ("Samplers").

use std::cell::Cell;

use nalgebra::{DMatrix, DVector};
use rand::Rng;

use super::centred_gaussian::CentredGaussian;
use super::chain_state::metropolis_accept;
use super::target::{AuxOf, ErrorOf};
use super::{ChainState, LocalStepInfo, LogDensity, ParamError, StepError};
use crate::kernel::{Kernel, with_wide_vectors};
use crate::space::StateSpace;

/// The subsample size `n` of the paper.
pub const DEFAULT_SUBSAMPLE_SIZE: usize = 100;

/// The acceptance rate the scale `ν` is learnt towards during burn-in.
pub const TARGET_ACCEPTANCE: f64 = 0.234;

/// `ν = 2.38/√d`, the default scale of the kernel term.
pub fn default_scale(dimension: usize) -> f64 {
    2.38 / (dimension.max(1) as f64).sqrt()
}

/// How MCMC Kameleon is set up and adapted; the burn-in [`Adaptation`](super::Adaptation)
/// applies it.
#[derive(Clone, Debug, PartialEq)]
pub struct KameleonParams {
    /// `γ`, one standard deviation per chart coordinate: `R(x)` has `diag(γ²)` added, which
    /// keeps it positive definite and the chain exploring. On poses `(γ_p, γ_p, γ_p, γ_r, γ_r,
    /// γ_r)`, metres then radians.
    pub noise: DVector<f64>,
    /// `ν`, the scale of the kernel term `ν² MᵀHM`.
    pub scale: f64,
    /// `n`, the number of points in the subsample `z`.
    pub subsample_size: usize,
    /// Whether the kernel's width is set by the median heuristic
    /// ([`median_heuristic_width`](crate::kernel::median_heuristic_width)) whenever the
    /// subsample is drawn; `false` keeps the width the kernel was built with.
    pub median_heuristic: bool,
    /// Whether `ν` is learnt during burn-in (Robbins–Monro on `log ν` towards an acceptance
    /// rate of [`TARGET_ACCEPTANCE`]).
    pub learn_scale: bool,
}

impl KameleonParams {
    /// On R^d: the same `γ` for every coordinate, `ν = 2.38/√d`, `n = 100`, the median
    /// heuristic, `ν` fixed.
    pub fn euclidean(dimension: usize, noise: f64) -> Self {
        Self::with_noise(DVector::from_element(dimension, noise))
    }

    /// On poses: `γ_p` metres for the position, `γ_r` radians for the rotation, the other
    /// values as [`KameleonParams::euclidean`].
    pub fn pose(position_noise: f64, rotation_noise: f64) -> Self {
        Self::with_noise(DVector::from_fn(6, |i, _| {
            if i < 3 { position_noise } else { rotation_noise }
        }))
    }

    fn with_noise(noise: DVector<f64>) -> Self {
        Self {
            scale: default_scale(noise.len()),
            noise,
            subsample_size: DEFAULT_SUBSAMPLE_SIZE,
            median_heuristic: true,
            learn_scale: false,
        }
    }
}

/// The MCMC Kameleon proposal on a state space: `δ ~ N(0, R(x))`, `x* = x ⊕ δ`, with
/// `R(x) = diag(γ²) + ν² S² MᵀHM S²`, row `i` of `M` being `2 ∇_δ k(x ⊕ δ, z_i)|₀`,
/// `H = I − 11ᵀ/n` and `S` the units in which the kernel measures the chart coordinates
/// ([`Kernel::chart_unit`]; `S = I` on R^d).
///
/// A draw with `δ` outside the chart (`|δ_r| ≥ π`) is a rejection. The reverse move from `x*`
/// is exactly `−δ` and the chart's reference-measure densities cancel, so
/// `log α = log π(x*) − log π(x) + log N(−δ; 0, R(x*)) − log N(δ; 0, R(x))`.
///
/// These are the kernel's parameters; [`Kameleon::step`] takes them by reference and is a true
/// MH kernel while they stay fixed. A [`KameleonState`] caches `R(x)` at its point for the
/// parameters that made it ([`Kameleon::init`] or [`Kameleon::step`]): after changing the
/// subsample, `ν` or the kernel width (the burn-in adaptation does), make the state again with
/// [`Kameleon::init`].
#[derive(Clone, Debug)]
pub struct Kameleon<S: StateSpace, K> {
    space: S,
    kernel: K,
    /// `S²`, the squared units of the kernel's chart coordinates (which its width leaves alone).
    unit_squares: Vec<f64>,
    noise_variances: DVector<f64>,
    scale: f64,
    subsample: Vec<S::Point>,
    /// The kernel's [`Kernel::subsample_layout`] of `subsample`.
    layout: Vec<f64>,
}

/// The outcome of a Kameleon step with target `T`: the state after it and what it did, or the
/// error.
pub type KameleonStep<P, T> =
    Result<(KameleonState<P, AuxOf<P, T>>, LocalStepInfo<P, AuxOf<P, T>>), StepError<ErrorOf<P, T>>>;

/// A Kameleon chain's state: the chain and, once a step computed it, the proposal
/// `N(0, R(x))` at its point.
#[derive(Clone, Debug)]
pub struct KameleonState<P, A = ()> {
    /// The point, its log density and auxiliary value.
    pub chain: ChainState<P, A>,
    proposal: Option<CentredGaussian>,
}

impl<S: StateSpace, K: Kernel<S::Point>> Kameleon<S, K> {
    /// The proposal with noise `γ` (one standard deviation per chart coordinate, each finite
    /// and positive), scale `ν` (finite, positive) and an empty subsample (which makes it a
    /// Gaussian random walk `N(0, diag(γ²))` until [`Kameleon::set_subsample`]).
    pub fn new(space: S, kernel: K, noise: &DVector<f64>, scale: f64) -> Result<Self, ParamError> {
        if noise.len() != space.dimension() {
            return Err(ParamError::new(
                "noise",
                format!(
                    "has {} entries for a {}-dimensional space",
                    noise.len(),
                    space.dimension()
                ),
            ));
        }
        if let Some(bad) = noise.iter().find(|g| !(g.is_finite() && **g > 0.0)) {
            return Err(ParamError::new(
                "noise",
                format!("must be finite and positive, not {bad}"),
            ));
        }
        check_scale(scale)?;
        let unit_squares: Vec<f64> = (0..space.dimension())
            .map(|j| kernel.chart_unit(j).powi(2))
            .collect();
        Ok(Self {
            space,
            kernel,
            unit_squares,
            noise_variances: noise.map(|g| g * g),
            scale,
            subsample: Vec::new(),
            layout: Vec::new(),
        })
    }

    /// The state space.
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The kernel, with its current width.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// `ν`.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The subsample `z`.
    pub fn subsample(&self) -> &[S::Point] {
        &self.subsample
    }

    /// Replaces the subsample `z`.
    pub fn set_subsample(&mut self, subsample: Vec<S::Point>) {
        self.layout = self.kernel.subsample_layout(&subsample);
        self.subsample = subsample;
    }

    /// Sets `ν`.
    ///
    /// # Panics
    /// If `scale` is not finite and positive.
    pub fn set_scale(&mut self, scale: f64) {
        if let Err(error) = check_scale(scale) {
            panic!("{error}");
        }
        self.scale = scale;
    }

    /// Sets the kernel's width.
    ///
    /// # Panics
    /// If `width` is not finite and positive.
    pub fn set_kernel_width(&mut self, width: f64) {
        self.kernel.set_width(width);
    }

    /// `R(x) = diag(γ²) + ν² S² MᵀHM S²`, with `MᵀHM` the Gram matrix of the column-centred `M`
    /// (`O(n d²)`) and `S` the kernel's [`chart_unit`](Kernel::chart_unit)s (the identity for
    /// the Gaussian kernel: then this is `diag(γ²) + ν² MᵀHM` exactly).
    pub fn proposal_covariance(&self, x: &S::Point) -> DMatrix<f64> {
        let dimension = self.space.dimension();
        let count = self.subsample.len();
        let mut covariance = DMatrix::from_diagonal(&self.noise_variances);
        if count == 0 {
            return covariance;
        }
        // The columns g_j of ∇k over the subsample, each less its first entry c_j: with
        // s_j = Σ_i (g_ij − c_j), the centred Gram matrix is Σ (g_i − ḡ)(g_i − ḡ)ᵀ =
        // Σ (g_i − c)(g_i − c)ᵀ − s sᵀ/n, exactly, and the shift keeps the subtraction as well
        // conditioned as the centring itself.
        let mut columns = GRADIENT_COLUMNS.take();
        columns.resize(count * dimension, 0.0);
        self.kernel
            .subsample_gradients(x, &self.subsample, &self.layout, &mut columns);
        let (gram, sums) = with_wide_vectors(
            #[inline(always)]
            || shifted_gram(&mut columns, count),
        );
        GRADIENT_COLUMNS.set(columns);
        // M = 2 ∇k, so ν² S²MᵀHMS² has entries 4ν² s_a² s_b² (g_aᵀg_b − s_a s_b/n).
        let kernel_scale = 4.0 * self.scale * self.scale;
        for a in 0..dimension {
            for b in a..dimension {
                let centred = gram[a * dimension + b] - sums[a] * sums[b] / count as f64;
                let entry = kernel_scale * self.unit_squares[a] * self.unit_squares[b] * centred;
                covariance[(a, b)] += entry;
                covariance[(b, a)] = covariance[(a, b)];
            }
        }
        covariance
    }

    /// The state at `chain` (an evaluated point); its `R(x)` is computed by the first step.
    pub fn init<A>(&self, chain: ChainState<S::Point, A>) -> KameleonState<S::Point, A> {
        KameleonState {
            chain,
            proposal: None,
        }
    }

    /// One Kameleon MH step from `state`, which these parameters made.
    ///
    /// Fails with [`StepError::ProposalCovariance`] when `R(x)` at the current point cannot be
    /// factored (only possible for extreme `γ` against `ν`), and with the target's error; the
    /// chain then stays at `state`. A proposal `x*`
    /// outside the support, or whose `R(x*)` cannot be factored, is rejected: the chain then
    /// targets π restricted to where `R` is positive definite numerically, which is everywhere
    /// for sane parameters.
    pub fn step<R, T>(
        &self,
        rng: &mut R,
        state: &KameleonState<S::Point, T::Aux>,
        target: &T,
    ) -> KameleonStep<S::Point, T>
    where
        R: Rng + ?Sized,
        T: LogDensity<S::Point> + ?Sized,
    {
        let computed;
        let forward = match &state.proposal {
            Some(cached) => cached,
            None => {
                computed = self
                    .gaussian_at(&state.chain.point)
                    .ok_or(StepError::ProposalCovariance)?;
                &computed
            }
        };
        let delta = forward.sample(rng);
        let stay = |info| {
            let kept = KameleonState {
                chain: state.chain.clone(),
                proposal: Some(forward.clone()),
            };
            (kept, info)
        };
        if !self.space.in_chart_domain(&delta) {
            return Ok(stay(LocalStepInfo::outside_chart()));
        }
        let candidate = ChainState::at(self.space.retract(&state.chain.point, &delta), target)?;
        let rejected = |candidate| LocalStepInfo {
            proposal: Some(candidate),
            acceptance_probability: 0.0,
            accepted: false,
        };
        if candidate.log_density == f64::NEG_INFINITY {
            return Ok(stay(rejected(candidate)));
        }
        let Some(reverse) = self.gaussian_at(&candidate.point) else {
            return Ok(stay(rejected(candidate)));
        };
        let log_ratio = candidate.log_density - state.chain.log_density + reverse.log_density(&-&delta)
            - forward.log_density(&delta);
        let (accepted, acceptance_probability) = metropolis_accept(log_ratio, rng);
        let info = LocalStepInfo {
            proposal: Some(candidate.clone()),
            acceptance_probability,
            accepted,
        };
        if accepted {
            let moved = KameleonState {
                chain: candidate,
                proposal: Some(reverse),
            };
            Ok((moved, info))
        } else {
            Ok(stay(info))
        }
    }

    fn gaussian_at(&self, x: &S::Point) -> Option<CentredGaussian> {
        CentredGaussian::new(self.proposal_covariance(x))
    }
}

thread_local! {
    /// The gradient columns of [`Kameleon::proposal_covariance`], kept between the calls on a
    /// thread so that a step neither allocates nor zeroes them.
    static GRADIENT_COLUMNS: Cell<Vec<f64>> = const { Cell::new(Vec::new()) };
}

/// The partial sums of the sums in [`shifted_gram`]: independent lanes, enough for the
/// compiler to keep several vector registers of them busy at once, added in a fixed order at
/// the end, so that a result is the same on every CPU whatever its vector width.
const LANES: usize = 16;

/// For `columns` (`d` of `count` entries, one after the other): subtracts from each column its
/// first entry, and returns the upper triangle of the shifted columns' Gram matrix (entry
/// `(a, b)`, `a ≤ b`, at `a * d + b`) and their sums.
#[inline(always)]
fn shifted_gram(columns: &mut [f64], count: usize) -> (Vec<f64>, Vec<f64>) {
    let dimension = columns.len() / count;
    let mut sums = vec![0.0; dimension];
    for (column, sum) in columns.chunks_exact_mut(count).zip(sums.iter_mut()) {
        *sum = shift_to_first(column);
    }
    let mut gram = vec![0.0; dimension * dimension];
    for (a, one) in columns.chunks_exact(count).enumerate() {
        for (b, other) in columns.chunks_exact(count).enumerate().skip(a) {
            gram[a * dimension + b] = lane_dot(one, other);
        }
    }
    (gram, sums)
}

/// Subtracts from `column` its first entry and returns the sum of the result, in [`LANES`]
/// partial sums.
#[inline(always)]
fn shift_to_first(column: &mut [f64]) -> f64 {
    let shift = column[0];
    let (chunks, rest) = column.as_chunks_mut::<LANES>();
    let mut partial = [0.0; LANES];
    for chunk in chunks {
        for (value, sum) in chunk.iter_mut().zip(partial.iter_mut()) {
            *value -= shift;
            *sum += *value;
        }
    }
    rest.iter_mut().for_each(|value| *value -= shift);
    partial.iter().sum::<f64>() + rest.iter().sum::<f64>()
}

/// `Σ a_i b_i` over equally long slices, in [`LANES`] partial sums.
#[inline(always)]
fn lane_dot(a: &[f64], b: &[f64]) -> f64 {
    let (a_chunks, a_rest) = a.as_chunks::<LANES>();
    let (b_chunks, b_rest) = b.as_chunks::<LANES>();
    let mut partial = [0.0; LANES];
    for (x, y) in a_chunks.iter().zip(b_chunks) {
        for lane in 0..LANES {
            partial[lane] += x[lane] * y[lane];
        }
    }
    let rest: f64 = a_rest.iter().zip(b_rest).map(|(x, y)| x * y).sum();
    partial.iter().sum::<f64>() + rest
}

fn check_scale(scale: f64) -> Result<(), ParamError> {
    if scale.is_finite() && scale > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new(
            "proposal_scale",
            format!("must be finite and positive, not {scale}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::GaussianKernel;
    use crate::space::EuclideanSpace;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn point(values: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(values)
    }

    fn kameleon() -> Kameleon<EuclideanSpace, GaussianKernel> {
        let mut kameleon = Kameleon::new(
            EuclideanSpace::new(2),
            GaussianKernel::new(1.5),
            &point(&[0.3, 0.2]),
            0.9,
        )
        .unwrap();
        kameleon.set_subsample(vec![point(&[0.0, 0.0]), point(&[1.0, 0.5]), point(&[-0.5, 2.0])]);
        kameleon
    }

    #[test]
    fn proposal_covariance_matches_a_direct_computation() {
        let kameleon = kameleon();
        let x = point(&[0.2, 0.4]);
        // Direct: M rows 2∇k, H = I − 11ᵀ/n, R = diag(γ²) + ν² MᵀHM.
        let kernel = GaussianKernel::new(1.5);
        let mut m = DMatrix::zeros(3, 2);
        for (i, z) in kameleon.subsample().iter().enumerate() {
            let mut g = [0.0; 2];
            kernel.gradient(&x, z, &mut g);
            m[(i, 0)] = 2.0 * g[0];
            m[(i, 1)] = 2.0 * g[1];
        }
        let h = DMatrix::identity(3, 3) - DMatrix::from_element(3, 3, 1.0 / 3.0);
        let expected = DMatrix::from_diagonal(&point(&[0.09, 0.04])) + m.transpose() * h * m * 0.81;
        assert!((kameleon.proposal_covariance(&x) - expected).amax() < 1e-14);
    }

    #[test]
    fn proposal_covariance_matches_a_direct_computation_over_many_lanes() {
        // 37 points: two whole chunks of the lane sums and a rest, away from the origin.
        let mut rng = ChaCha8Rng::seed_from_u64(603);
        let dimension = 5;
        let random =
            |rng: &mut ChaCha8Rng| DVector::from_fn(dimension, |_, _| 10.0 + rng.random_range(-2.0..2.0));
        let subsample: Vec<_> = (0..37).map(|_| random(&mut rng)).collect();
        let kernel = GaussianKernel::new(1.3);
        let noise = DVector::from_element(dimension, 0.1);
        let mut kameleon = Kameleon::new(EuclideanSpace::new(dimension), kernel, &noise, 0.7).unwrap();
        kameleon.set_subsample(subsample.clone());
        for _ in 0..5 {
            let x = random(&mut rng);
            let mut m = DMatrix::zeros(subsample.len(), dimension);
            for (i, z) in subsample.iter().enumerate() {
                let mut g = vec![0.0; dimension];
                kernel.gradient(&x, z, &mut g);
                m.row_mut(i).iter_mut().zip(&g).for_each(|(m, g)| *m = 2.0 * g);
            }
            let n = subsample.len() as f64;
            let h = DMatrix::identity(37, 37) - DMatrix::from_element(37, 37, 1.0 / n);
            let expected = DMatrix::from_diagonal(&noise.map(|g| g * g)) + m.transpose() * h * m * 0.49;
            let actual = kameleon.proposal_covariance(&x);
            assert!(
                (&actual - &expected).amax() < 1e-13 * expected.amax(),
                "{actual} vs {expected}"
            );
            assert_eq!(actual, actual.transpose());
        }
    }

    #[test]
    fn on_poses_the_covariance_is_taken_in_the_kernels_length_unit() {
        use crate::kernel::DualQuaternionKernel;
        use crate::pose::{Pose, TranslationWeight};
        use crate::space::PoseSpace;
        use nalgebra::{UnitQuaternion, Vector3};
        let translation = TranslationWeight {
            weight: 0.1,
            length_unit: 0.01,
        };
        let kernel = DualQuaternionKernel::new(translation, 0.7);
        let noise = DVector::from_vec(vec![0.002, 0.002, 0.002, 0.05, 0.05, 0.05]);
        let mut kameleon = Kameleon::new(PoseSpace, kernel, &noise, 0.5).unwrap();
        let pose = |x: f64, angle: f64| {
            Pose::new(
                Vector3::new(x, 0.5 * x, -x),
                UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle),
            )
        };
        kameleon.set_subsample(vec![
            pose(0.0, 0.0),
            pose(0.01, 0.3),
            pose(-0.02, -0.2),
            pose(0.005, 1.0),
        ]);
        let x = pose(0.003, 0.1);
        // Direct: R = diag(γ²) + ν² S² MᵀHM S², S = diag(u, u, u, 1, 1, 1).
        let mut m = DMatrix::zeros(4, 6);
        for (i, z) in kameleon.subsample().iter().enumerate() {
            let mut g = [0.0; 6];
            kernel.gradient(&x, z, &mut g);
            for j in 0..6 {
                m[(i, j)] = 2.0 * g[j];
            }
        }
        let h = DMatrix::identity(4, 4) - DMatrix::from_element(4, 4, 0.25);
        let s2 = DMatrix::from_diagonal(&DVector::from_vec(vec![1e-4, 1e-4, 1e-4, 1.0, 1.0, 1.0]));
        let noise_variances = DMatrix::from_diagonal(&noise.map(|g| g * g));
        let expected = noise_variances + &s2 * m.transpose() * h * m * &s2 * 0.25;
        let actual = kameleon.proposal_covariance(&x);
        assert!(
            (&actual - &expected).amax() < 1e-12 * expected.amax(),
            "{actual} vs {expected}"
        );
        // Translation steps of millimetres to centimetres, not metres.
        assert!((0..3).all(|j| actual[(j, j)].sqrt() < 0.05), "{actual}");
    }

    #[test]
    fn the_acceptance_probability_is_the_exact_kameleon_ratio() {
        let kameleon = kameleon();
        let target = |x: &DVector<f64>| -0.5 * (x[0] * x[0] + 4.0 * x[1] * x[1]);
        let state = kameleon.init(ChainState::at(point(&[0.2, 0.4]), &target).unwrap());
        let mut rng = ChaCha8Rng::seed_from_u64(601);
        let mut replay = rng.clone();
        let (_, info) = kameleon.step(&mut rng, &state, &target).unwrap();
        // Replay the draw of δ and recompute log α from its definition.
        let forward = CentredGaussian::new(kameleon.proposal_covariance(&state.chain.point)).unwrap();
        let delta = forward.sample(&mut replay);
        let candidate = &state.chain.point + &delta;
        let reverse = CentredGaussian::new(kameleon.proposal_covariance(&candidate)).unwrap();
        let log_alpha = target(&candidate) - target(&state.chain.point) + reverse.log_density(&-&delta)
            - forward.log_density(&delta);
        let proposal = info.proposal.unwrap();
        assert!((proposal.point - candidate).norm() < 1e-15);
        assert!((info.acceptance_probability - log_alpha.min(0.0).exp()).abs() < 1e-14);
        // The proposal ratio is not 1 here: the kernel term makes R depend on the point.
        assert!((reverse.log_density(&-&delta) - forward.log_density(&delta)).abs() > 1e-3);
    }

    #[test]
    fn a_step_caches_the_proposal_of_the_parameters_that_made_the_state() {
        let mut kameleon = kameleon();
        let target = |x: &DVector<f64>| -0.5 * x.norm_squared();
        let mut rng = ChaCha8Rng::seed_from_u64(602);
        let start = kameleon.init(ChainState::at(point(&[0.0, 0.0]), &target).unwrap());
        let (state, _) = kameleon.step(&mut rng, &start, &target).unwrap();
        let expected = CentredGaussian::new(kameleon.proposal_covariance(&state.chain.point)).unwrap();
        assert_eq!(state.proposal.as_ref(), Some(&expected));
        // New parameters: the state made again computes R(x) afresh, which differs.
        kameleon.set_subsample(vec![point(&[0.0, 0.0]), point(&[3.0, 0.0])]);
        let made_again = kameleon.init(state.chain.clone());
        assert!(made_again.proposal.is_none());
        let current = CentredGaussian::new(kameleon.proposal_covariance(&state.chain.point)).unwrap();
        assert!((current.factor() - expected.factor()).amax() > 1e-6);
    }

    #[test]
    fn bad_parameters_are_refused_by_name() {
        let space = EuclideanSpace::new(2);
        let kernel = GaussianKernel::new(1.0);
        let error = Kameleon::new(space, kernel, &point(&[0.1]), 1.0).unwrap_err();
        assert_eq!(error.parameter, "noise");
        let error = Kameleon::new(space, kernel, &point(&[0.1, 0.0]), 1.0).unwrap_err();
        assert_eq!(error.parameter, "noise");
        let error = Kameleon::new(space, kernel, &point(&[0.1, 0.1]), f64::NAN).unwrap_err();
        assert_eq!(error.parameter, "proposal_scale");
    }
}

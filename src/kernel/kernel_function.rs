//! The kernel interface MCMC Kameleon needs.

/// A kernel `k(x, z) = exp(−D(x, z) / (2w²))` built on a squared distance `D`, with width `w`,
/// and its gradient in the chart of a state space.
///
/// Implementations are immutable during sampling; only [`Kernel::set_width`] changes them, and
/// MCMC Kameleon calls it only during burn-in.
pub trait Kernel<P> {
    /// The squared distance `D(x, z)` the kernel is built on.
    fn distance_squared(&self, x: &P, z: &P) -> f64;

    /// The width `w > 0`.
    fn width(&self) -> f64;

    /// Sets the width.
    ///
    /// # Panics
    /// If `width` is not finite and positive.
    fn set_width(&mut self, width: f64);

    /// `k(x, z) = exp(−D(x, z) / (2w²))`.
    fn value(&self, x: &P, z: &P) -> f64 {
        let width = self.width();
        (-self.distance_squared(x, z) / (2.0 * width * width)).exp()
    }

    /// Writes `∇_δ k(x ⊕ δ, z)` at `δ = 0` into `gradient` (one entry per chart coordinate).
    fn gradient(&self, x: &P, z: &P, gradient: &mut [f64]);

    /// What [`Kernel::subsample_gradients`] reads of a subsample besides its points, laid out
    /// for its loops: computed from the points alone (never from the width, which may change
    /// while the subsample stays), once per subsample. The default keeps nothing.
    fn subsample_layout(&self, subsample: &[P]) -> Vec<f64> {
        let _ = subsample;
        Vec::new()
    }

    /// Writes `∇_δ k(x ⊕ δ, z_i)|₀` for every point `z_i` of `subsample` into `columns`,
    /// coordinate by coordinate: entry `j` of point `i` at `columns[j * n + i]`, `n` points, so
    /// `columns` holds `n` times the chart dimension. `layout` is
    /// [`Kernel::subsample_layout`] of `subsample`. The default calls [`Kernel::gradient`] for
    /// each point.
    fn subsample_gradients(&self, x: &P, subsample: &[P], layout: &[f64], columns: &mut [f64]) {
        let _ = layout;
        let count = subsample.len();
        if count == 0 {
            return;
        }
        let mut gradient = vec![0.0; columns.len() / count];
        for (i, z) in subsample.iter().enumerate() {
            self.gradient(x, z, &mut gradient);
            for (j, value) in gradient.iter().enumerate() {
                columns[j * count + i] = *value;
            }
        }
    }

    /// The unit, in chart units, in which the kernel measures chart coordinate `coordinate`:
    /// 1 (the default) unless its distance takes that coordinate in other units, as the
    /// dual-quaternion kernel takes translations in its length unit `u`.
    ///
    /// MCMC Kameleon computes its proposal covariance in these units and converts it back to
    /// the chart's: `R(x) = diag(γ²) + ν² S² MᵀHM S²` with `S = diag(units)`. Without this, a
    /// kernel with `u = 1 cm` would make the translation block of `R` `u⁻⁴ = 10⁸` times larger
    /// than in the kernel's own units, and the translation proposals metres long.
    fn chart_unit(&self, coordinate: usize) -> f64 {
        let _ = coordinate;
        1.0
    }
}

/// Checks a kernel width; shared by the kernels' constructors and setters.
pub(super) fn checked_width(width: f64) -> f64 {
    assert!(
        width.is_finite() && width > 0.0,
        "a kernel width must be finite and positive, not {width}"
    );
    width
}

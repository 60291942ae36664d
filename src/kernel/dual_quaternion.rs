//! The dual-quaternion kernel on poses (docs/design.md, "The dual-quaternion kernel").

use super::Kernel;
use super::kernel_function::checked_width;
use crate::pose::{Pose, TranslationWeight};

/// `k(x, z) = exp(−D / (2ℓ²))` with the seed's linearised distance
/// `D = 2 − 2|⟨q, q_z⟩| + c |p − p_z|² / u²` ([`Pose::transformation_distance_squared`]).
///
/// Near `x` it is Gaussian with length scales `ℓ u / √c` in position and `2ℓ` in rotation.
/// Its gradient in the pose chart is
/// `∇_δ k(x ⊕ δ, z)|₀ = (k/ℓ²) [c (p_z − p) / u² ; ½ sgn(r_w) r_v]` with `r = conj(q) ⊗ q_z`
/// and `sgn(0) = 0`. Translations are measured in units of `u` ([`Kernel::chart_unit`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuaternionKernel {
    translation: TranslationWeight,
    width: f64,
}

impl DualQuaternionKernel {
    /// The kernel with translation weight `c`, length unit `u` and width `ℓ`.
    ///
    /// # Panics
    /// If `width` is not finite and positive.
    pub fn new(translation: TranslationWeight, width: f64) -> Self {
        Self {
            translation,
            width: checked_width(width),
        }
    }

    /// The translation weight `c` and length unit `u`.
    pub fn translation(&self) -> TranslationWeight {
        self.translation
    }
}

impl Kernel<Pose> for DualQuaternionKernel {
    #[inline]
    fn distance_squared(&self, x: &Pose, z: &Pose) -> f64 {
        x.transformation_distance_squared(z, &self.translation)
    }

    fn width(&self) -> f64 {
        self.width
    }

    fn set_width(&mut self, width: f64) {
        self.width = checked_width(width);
    }

    #[inline]
    fn gradient(&self, x: &Pose, z: &Pose, gradient: &mut [f64]) {
        let inverse_variance = 1.0 / (self.width * self.width);
        let factor = self.value(x, z) * inverse_variance;
        let TranslationWeight { weight, length_unit } = self.translation;
        let offset = (z.position() - x.position()) * (factor * weight / (length_unit * length_unit));
        let relative = x.orientation().inverse() * z.orientation();
        let w = relative.quaternion().w;
        let sign = if w > 0.0 {
            1.0
        } else if w < 0.0 {
            -1.0
        } else {
            0.0
        };
        let rotation = relative.quaternion().imag() * (0.5 * sign * factor);
        gradient[..3].copy_from_slice(offset.as_slice());
        gradient[3..6].copy_from_slice(rotation.as_slice());
    }

    /// `u` for the translation coordinates, 1 for the rotation ones.
    fn chart_unit(&self, coordinate: usize) -> f64 {
        if coordinate < 3 {
            self.translation.length_unit
        } else {
            1.0
        }
    }
}

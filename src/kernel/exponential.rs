//! `exp` in plain IEEE arithmetic that the compiler vectorises, for the kernels' batched
//! gradients: the C library's `exp` is a call per value, which no loop around it can vectorise.
//!
//! `exp(x) = 2^k exp(r)` with `k` the integer nearest to `x/ln 2` and `r = x − k ln 2` (in two
//! parts, Cody and Waite's reduction, so that `r` is exact to about 2⁻⁶⁰), `|r| ≤ ln 2/2`, and
//! `exp(r)` by its Taylor polynomial to degree 13 (truncation below 2⁻⁵⁶ relative). The result
//! is within a few units in the last place of the correctly rounded one, and the same on every
//! CPU: no fused multiply–add, no table, no branch.

/// `1.5 · 2⁵²`: adding it to a double of magnitude below 2⁵¹ rounds that to an integer, held in
/// the low bits of the sum.
const SHIFTER: f64 = 6_755_399_441_055_744.0;

/// `ln 2` to 32 significant bits, so that `k · LN2_HIGH` is exact for `|k| < 2²¹`.
const LN2_HIGH: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);

/// `ln 2 − LN2_HIGH`.
const LN2_LOW: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

/// Arguments below this have `exp` 0 and above it infinity; clamping to them keeps `k` in
/// the range where `2^k` splits into two normal powers of two.
const ARGUMENT_RANGE: (f64, f64) = (-746.0, 710.0);

/// `1/j!` for `j = 13, 12, …, 0`: the Taylor coefficients of `exp`, for Horner's scheme.
const TAYLOR: [f64; 14] = [
    1.0 / 6_227_020_800.0,
    1.0 / 479_001_600.0,
    1.0 / 39_916_800.0,
    1.0 / 3_628_800.0,
    1.0 / 362_880.0,
    1.0 / 40_320.0,
    1.0 / 5_040.0,
    1.0 / 720.0,
    1.0 / 120.0,
    1.0 / 24.0,
    1.0 / 6.0,
    0.5,
    1.0,
    1.0,
];

/// `e^x` of each of the `N` values, in place: 0 below about −745.13, infinity above about
/// 709.78, NaN for NaN, and subnormal results rounded once. Each step is taken for all values
/// at once, so that `N` independent chains of the long polynomial interleave (a loop of one
/// value at a time waits on each step's latency); a value's result does not depend on `N`.
#[inline(always)]
pub(crate) fn exp_in_place<const N: usize>(values: &mut [f64; N]) {
    let mut k = [0.0; N];
    let mut r = [0.0; N];
    for ((value, k), r) in values.iter().zip(&mut k).zip(&mut r) {
        let x = value.clamp(ARGUMENT_RANGE.0, ARGUMENT_RANGE.1);
        let shifted = x * std::f64::consts::LOG2_E + SHIFTER;
        *k = shifted - SHIFTER;
        *r = (x - *k * LN2_HIGH) - *k * LN2_LOW;
    }
    let mut polynomial = [TAYLOR[0]; N];
    for c in &TAYLOR[1..] {
        for (sum, r) in polynomial.iter_mut().zip(&r) {
            *sum = *sum * r + c;
        }
    }
    // 2^k as 2^(k − j) · 2^j with j = round(k/2): both factors are normal for |k| ≤ 1077, and
    // the product rounds once, into the subnormals if it must.
    for ((value, k), polynomial) in values.iter_mut().zip(&k).zip(&polynomial) {
        let half_shifted = k * 0.5 + SHIFTER;
        let half = half_shifted - SHIFTER;
        let rest_shifted = (k - half) + SHIFTER;
        *value = polynomial * power_of_two(rest_shifted) * power_of_two(half_shifted);
    }
}

/// `2^j` for the integer `j` (`|j| ≤ 1022`) that `shifted = j + SHIFTER` holds.
#[inline(always)]
fn power_of_two(shifted: f64) -> f64 {
    let exponent = shifted
        .to_bits()
        .wrapping_sub(SHIFTER.to_bits())
        .wrapping_add(1023);
    f64::from_bits(exponent << 52)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn exp(x: f64) -> f64 {
        let mut value = [x];
        exp_in_place(&mut value);
        value[0]
    }

    /// The distance from `a` to `b` in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let spacing = if b == 0.0 || b.is_subnormal() {
            f64::from_bits(1)
        } else {
            f64::from_bits(b.to_bits() + 1) - b
        };
        (a - b).abs() / spacing
    }

    #[test]
    fn within_two_units_in_the_last_place_of_the_c_library_over_the_whole_range() {
        let mut worst = (0.0, 0.0);
        // A dense sweep near 0 (where the kernels' arguments mostly are) and a sparse one over
        // the whole finite range, including the subnormal results below −708.4.
        let near = (-200_000..=200_000).map(|i| i as f64 * 1.7e-5);
        let far = (-1_000_000..=1_000_000).map(|i| i as f64 * 7.46e-4 - 0.3);
        for x in near.chain(far) {
            let error = ulps(exp(x), x.exp());
            if error > worst.0 {
                worst = (error, x);
            }
        }
        // The C library's result is itself within about half a unit of the exact one.
        assert!(
            worst.0 <= 2.0,
            "{} units in the last place at {}",
            worst.0,
            worst.1
        );
    }

    #[test]
    fn a_value_in_a_group_has_its_own_result() {
        let mut values: [f64; 16] = std::array::from_fn(|i| i as f64 * 47.3 - 380.0);
        let expected = values.map(exp);
        exp_in_place(&mut values);
        assert_eq!(values.map(f64::to_bits), expected.map(f64::to_bits));
    }

    #[test]
    fn the_ends_of_the_range() {
        assert_eq!(exp(0.0), 1.0);
        assert_eq!(exp(f64::NEG_INFINITY), 0.0);
        assert_eq!(exp(-746.0), 0.0);
        assert_eq!(exp(-745.0), (-745.0f64).exp());
        assert_eq!(exp(f64::INFINITY), f64::INFINITY);
        assert_eq!(exp(709.9), f64::INFINITY);
        assert!(exp(709.7).is_finite());
        assert!(exp(f64::NAN).is_nan());
    }
}

//! Running a hot loop with the widest vector instructions the CPU has, chosen at run time: the
//! library is built for the baseline of its architecture (SSE2 on x86-64), whose vectors hold
//! two `f64`; AVX2's hold four.

/// Runs `work`, compiled for AVX2 when the CPU has it (checked once and cached by the standard
/// library), for the baseline otherwise. The results are the same bit for bit either way: the
/// compiler neither fuses multiplications and additions nor reorders floating-point sums, so
/// only the number of lanes per instruction differs. Worth it only for loops the compiler
/// vectorises and can inline into `work`.
#[inline(always)]
pub(crate) fn with_wide_vectors<R>(work: impl FnOnce() -> R) -> R {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, checked just now.
        return unsafe { with_avx2(work) };
    }
    work()
}

/// `work()` compiled with AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn with_avx2<R>(work: impl FnOnce() -> R) -> R {
    work()
}

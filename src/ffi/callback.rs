//! C callbacks behind Rust traits: the caller's `user_data` with its finalizer, and the
//! log-density callback as a [`LogDensity`] target.

use std::ffi::c_void;
use std::fmt;

use nalgebra::DVector;

use crate::sampler::LogDensity;

/// `destroy(user_data)`, run exactly once, when this value is dropped.
///
/// Build it only once the object that owns the callback exists, so a failed `_new` never
/// calls `destroy` (the caller still owns `user_data` then).
pub(crate) struct Finalizer {
    destroy: Option<unsafe extern "C" fn(user_data: *mut c_void)>,
    user_data: *mut c_void,
}

impl Finalizer {
    /// Takes charge of `user_data` and its `destroy`.
    pub(crate) fn new(destroy: Option<unsafe extern "C" fn(*mut c_void)>, user_data: *mut c_void) -> Self {
        Self { destroy, user_data }
    }

    /// The caller's pointer (a method, so that a closure using it captures the whole
    /// finalizer and runs `destroy` when it goes).
    pub(crate) fn user_data(&self) -> *mut c_void {
        self.user_data
    }
}

// SAFETY: the C contract makes `user_data` usable from whichever thread drives the handle
// that owns it; the callback evaluators serialise every call (see `evaluate::callback`), and a
// sampler is used by one thread at a time.
unsafe impl Send for Finalizer {}

impl Drop for Finalizer {
    fn drop(&mut self) {
        if let Some(destroy) = self.destroy {
            // SAFETY: the caller's contract for `destroy`: callable once with its user_data.
            unsafe { destroy(self.user_data) }
        }
    }
}

/// The C signature of a log-density callback.
pub(crate) type LogDensityFn =
    unsafe extern "C" fn(user_data: *mut c_void, x: *const f64, dim: usize, log_density: *mut f64) -> i32;

/// A log density computed by a C callback; a nonzero return is a [`CallbackFailed`].
pub(crate) struct CallbackLogDensity {
    evaluate: LogDensityFn,
    user_data: *mut c_void,
}

impl CallbackLogDensity {
    pub(crate) fn new(evaluate: LogDensityFn, user_data: *mut c_void) -> Self {
        Self { evaluate, user_data }
    }
}

/// A log-density callback returned this nonzero code.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct CallbackFailed(pub(crate) i32);

impl fmt::Display for CallbackFailed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the log-density callback returned {}", self.0)
    }
}

impl LogDensity<DVector<f64>> for CallbackLogDensity {
    type Aux = ();
    type Error = CallbackFailed;

    fn log_density(&self, x: &DVector<f64>) -> Result<(f64, ()), CallbackFailed> {
        let mut value = f64::NAN;
        // SAFETY: the caller's contract: `evaluate` reads `dim` doubles at `x` and writes one
        // double, during the call only.
        let code = unsafe { (self.evaluate)(self.user_data, x.as_ptr(), x.len(), &mut value) };
        if code != 0 {
            return Err(CallbackFailed(code));
        }
        Ok((value, ()))
    }
}

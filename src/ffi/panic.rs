//! The panic boundary: no panic unwinds into C.
//!
//! `ffi_guard!` wraps the body of every exported function. For a function
//! that returns `gmc_status`, the body returns `Result<(), FfiError>`: `Ok` gives
//! `GMC_STATUS_OK` and empties the last-error message, `Err` gives its status and keeps its
//! message. Any panic gives `GMC_STATUS_PANIC` and its message. For a function that returns a
//! value, the first argument is the value returned on panic.

use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

use super::error::{FfiError, clear_last_error, set_last_error};
use super::gmc_status;

/// Runs the body of an exported function behind the panic boundary; see the module docs.
macro_rules! ffi_guard {
    ($body:block) => {
        $crate::ffi::panic::guard_status(|| $body)
    };
    ($on_panic:expr, $body:block) => {
        $crate::ffi::panic::guard_value($on_panic, || $body)
    };
}

/// The status-returning half of `ffi_guard!`.
pub(crate) fn guard_status(body: impl FnOnce() -> Result<(), FfiError>) -> gmc_status {
    match catch_unwind(AssertUnwindSafe(body)) {
        Ok(Ok(())) => {
            clear_last_error();
            gmc_status::Ok
        }
        Ok(Err(error)) => {
            set_last_error(error.message);
            error.status
        }
        Err(payload) => {
            set_last_error(panic_message(payload.as_ref()));
            gmc_status::Panic
        }
    }
}

/// The value-returning half of `ffi_guard!`: the last-error message is only touched by a panic.
pub(crate) fn guard_value<T>(on_panic: T, body: impl FnOnce() -> T) -> T {
    catch_unwind(AssertUnwindSafe(body)).unwrap_or_else(|payload| {
        set_last_error(panic_message(payload.as_ref()));
        on_panic
    })
}

/// The text of a panic, as best it can be recovered from its payload.
fn panic_message(payload: &(dyn Any + Send)) -> String {
    let detail = payload
        .downcast_ref::<&str>()
        .copied()
        .or_else(|| payload.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("no message");
    format!("graspmc panicked (please report this bug): {detail}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::gmc_last_error_length;

    fn last_error() -> String {
        let mut buffer = vec![0 as std::ffi::c_char; gmc_last_error_length() + 1];
        let mut length = 0;
        let status =
            unsafe { crate::ffi::gmc_last_error_message(buffer.as_mut_ptr(), buffer.len(), &mut length) };
        assert_eq!(status, gmc_status::Ok);
        unsafe { std::ffi::CStr::from_ptr(buffer.as_ptr()) }
            .to_string_lossy()
            .into_owned()
    }

    #[test]
    fn an_induced_panic_comes_back_as_the_panic_status() {
        let index = 7usize;
        let status = ffi_guard!({
            let values = [1.0f64; 3];
            assert!(values[index % 4] > 0.0, "unreachable");
            Ok(())
        });
        assert_eq!(status, gmc_status::Panic);
        assert!(last_error().contains("index out of bounds"), "{}", last_error());
        let value = ffi_guard!(-1i32, { panic!("induced with a {}", "String") });
        assert_eq!(value, -1);
        assert_eq!(
            last_error(),
            "graspmc panicked (please report this bug): induced with a String"
        );
    }

    #[test]
    fn errors_keep_their_message_and_success_clears_it() {
        let status = ffi_guard!({ Err(FfiError::null_pointer("out")) });
        assert_eq!(status, gmc_status::NullPointer);
        assert_eq!(last_error(), "argument `out` is NULL");
        assert_eq!(ffi_guard!({ Ok(()) }), gmc_status::Ok);
        assert_eq!(gmc_last_error_length(), 0);
    }
}

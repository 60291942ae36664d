//! The error value of the ffi layer and the thread-local last-error message.

use std::cell::RefCell;
use std::ffi::c_char;

use super::gmc_status;

thread_local! {
    /// The message of the last failed call on this thread; empty after a successful one.
    static LAST_ERROR: RefCell<String> = const { RefCell::new(String::new()) };
}

/// A failure inside an exported function: the status to return and the message to keep.
#[derive(Debug)]
pub(crate) struct FfiError {
    pub(crate) status: gmc_status,
    pub(crate) message: String,
}

impl FfiError {
    /// `GMC_STATUS_INVALID_ARGUMENT`, with the argument's name leading the message.
    pub(crate) fn invalid_argument(argument: &str, reason: impl std::fmt::Display) -> Self {
        Self {
            status: gmc_status::InvalidArgument,
            message: format!("argument `{argument}`: {reason}"),
        }
    }

    /// `GMC_STATUS_BUFFER_TOO_SMALL`: the caller's `argument` holds `capacity` `units`, `needed`
    /// are needed.
    pub(crate) fn buffer_too_small(argument: &str, capacity: usize, needed: usize, units: &str) -> Self {
        Self {
            status: gmc_status::BufferTooSmall,
            message: format!("argument `{argument}` holds {capacity} {units}; {needed} are needed"),
        }
    }

    /// `GMC_STATUS_NULL_POINTER` for the named argument.
    pub(crate) fn null_pointer(argument: &str) -> Self {
        Self {
            status: gmc_status::NullPointer,
            message: format!("argument `{argument}` is NULL"),
        }
    }
}

/// Records the message of a failed call.
pub(crate) fn set_last_error(message: String) {
    LAST_ERROR.with(|last| *last.borrow_mut() = message);
}

/// Forgets the message after a successful call.
pub(crate) fn clear_last_error() {
    LAST_ERROR.with(|last| last.borrow_mut().clear());
}

/// The last-error message of this thread, for the tests of the ffi layer.
#[cfg(test)]
pub(crate) fn last_error_message() -> String {
    LAST_ERROR.with(|last| last.borrow().clone())
}

/// The length in bytes, without the terminating NUL, of the last-error message of this thread.
///
/// The message describes the most recent graspmc call on this thread that returned a status
/// other than `GMC_STATUS_OK`; a call that returns `GMC_STATUS_OK` empties it (length 0). This
/// function and `gmc_last_error_message` leave it as it is.
#[unsafe(no_mangle)]
pub extern "C" fn gmc_last_error_length() -> usize {
    ffi_guard!(0, { LAST_ERROR.with(|last| last.borrow().len()) })
}

/// Copies the last-error message of this thread (UTF-8, NUL-terminated) into `buffer`.
///
/// `buffer` has room for `capacity` bytes, terminating NUL included; `out_length` (not NULL)
/// receives the message length without the NUL. If the message does not fit, nothing is
/// copied, `*out_length` is still written and the result is `GMC_STATUS_BUFFER_TOO_SMALL`:
/// call again with `capacity >= *out_length + 1`. `buffer` may be NULL when `capacity` is 0.
/// The last-error message itself is never changed by this call.
///
/// # Safety
/// `buffer` must be valid for `capacity` bytes of writing; `out_length` for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_last_error_message(
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!(gmc_status::Panic, {
        if out_length.is_null() || (buffer.is_null() && capacity > 0) {
            return gmc_status::NullPointer;
        }
        LAST_ERROR.with(|last| {
            let message = last.borrow();
            // SAFETY: out_length is non-null and valid for writing per the contract.
            unsafe { out_length.write(message.len()) };
            if capacity <= message.len() {
                return gmc_status::BufferTooSmall;
            }
            // SAFETY: buffer holds capacity > message.len() bytes per the contract.
            unsafe {
                std::ptr::copy_nonoverlapping(message.as_ptr(), buffer.cast::<u8>(), message.len());
                buffer.add(message.len()).write(0);
            }
            gmc_status::Ok
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message() -> (gmc_status, String) {
        let mut buffer = [0 as c_char; 64];
        let mut length = usize::MAX;
        let status = unsafe { gmc_last_error_message(buffer.as_mut_ptr(), buffer.len(), &mut length) };
        let text = unsafe { std::ffi::CStr::from_ptr(buffer.as_ptr()) };
        (status, text.to_string_lossy().into_owned())
    }

    #[test]
    fn a_short_buffer_reports_the_length_and_keeps_the_message() {
        set_last_error("argument `x` is NULL".to_owned());
        let mut length = 0usize;
        let mut small = [0 as c_char; 4];
        let status = unsafe { gmc_last_error_message(small.as_mut_ptr(), small.len(), &mut length) };
        assert_eq!(status, gmc_status::BufferTooSmall);
        assert_eq!(length, 20);
        assert_eq!(gmc_last_error_length(), 20);
        assert_eq!(message(), (gmc_status::Ok, "argument `x` is NULL".to_owned()));
        let status = unsafe { gmc_last_error_message(std::ptr::null_mut(), 0, &mut length) };
        assert_eq!((status, length), (gmc_status::BufferTooSmall, 20));
        clear_last_error();
        assert_eq!(message(), (gmc_status::Ok, String::new()));
    }

    #[test]
    fn null_pointers_are_refused() {
        let mut length = 0usize;
        assert_eq!(
            unsafe { gmc_last_error_message(std::ptr::null_mut(), 8, &mut length) },
            gmc_status::NullPointer
        );
        let mut buffer = [0 as c_char; 8];
        assert_eq!(
            unsafe { gmc_last_error_message(buffer.as_mut_ptr(), 8, std::ptr::null_mut()) },
            gmc_status::NullPointer
        );
    }
}

//! `gmc_status`, the return code of every fallible C function, and its text.

use std::ffi::c_char;

/// The result of a graspmc C function: `GMC_STATUS_OK` (0) or the kind of failure; the
/// thread-local last-error message (`gmc_last_error_message`) says what exactly went wrong.
///
/// The values are part of the ABI and are never renumbered; new ones are only appended.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum gmc_status {
    /// Success; the out-parameters were written.
    Ok = 0,
    /// An argument was out of its domain: NaN or infinite, not a unit quaternion, not a rigid
    /// transform, an unknown enum value, a count out of range, ...
    InvalidArgument = 1,
    /// A pointer argument that must not be NULL was NULL.
    NullPointer = 2,
    /// A caller buffer was too small; the size needed was reported where the function says.
    BufferTooSmall = 3,
    /// graspmc panicked (a bug in graspmc); the call had no effect on the caller's data. A
    /// handle that was in use is poisoned: every later call on it returns this status too.
    Panic = 4,
    /// A file could not be read or written; the message names it and the system's reason.
    IoError = 5,
    /// A file or buffer was read but its content is malformed (URDF, mesh, ...); the message
    /// names the file and the element.
    ParseError = 6,
    /// A numerical computation failed (for example a Qhull precision error); the message
    /// carries the library's own text.
    NumericalError = 7,
    /// A caller's callback returned a nonzero code or an invalid value (NaN, a negative
    /// quality); the message gives the code or the value.
    CallbackFailed = 8,
    /// The caller's progress callback asked to stop; the work done so far is kept.
    Cancelled = 9,
    /// The work ran to its end without finding all that was asked (`gmc_demonstrate`: fewer
    /// demonstrations than `count`); what was found was written, and the message says why
    /// the rest was not.
    Incomplete = 10,
}

impl gmc_status {
    /// The static, NUL-terminated description of this status.
    fn description(self) -> &'static [u8] {
        match self {
            gmc_status::Ok => b"ok\0",
            gmc_status::InvalidArgument => b"invalid argument\0",
            gmc_status::NullPointer => b"null pointer argument\0",
            gmc_status::BufferTooSmall => b"buffer too small\0",
            gmc_status::Panic => b"internal panic in graspmc\0",
            gmc_status::IoError => b"i/o error\0",
            gmc_status::ParseError => b"malformed input\0",
            gmc_status::NumericalError => b"numerical failure\0",
            gmc_status::CallbackFailed => b"callback failed\0",
            gmc_status::Cancelled => b"cancelled\0",
            gmc_status::Incomplete => b"incomplete\0",
        }
    }

    /// The status with this numeric value, if there is one.
    fn from_code(code: i32) -> Option<gmc_status> {
        [
            gmc_status::Ok,
            gmc_status::InvalidArgument,
            gmc_status::NullPointer,
            gmc_status::BufferTooSmall,
            gmc_status::Panic,
            gmc_status::IoError,
            gmc_status::ParseError,
            gmc_status::NumericalError,
            gmc_status::CallbackFailed,
            gmc_status::Cancelled,
            gmc_status::Incomplete,
        ]
        .into_iter()
        .find(|status| *status as i32 == code)
    }
}

/// A short, static, NUL-terminated English description of a status code, for logs.
///
/// Never NULL; an unknown code gives "unknown status". The string must not be freed.
#[unsafe(no_mangle)]
pub extern "C" fn gmc_status_str(code: i32) -> *const c_char {
    ffi_guard!(c"unknown status".as_ptr(), {
        match gmc_status::from_code(code) {
            Some(status) => status.description().as_ptr().cast(),
            None => c"unknown status".as_ptr(),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::CStr;

    #[test]
    fn every_status_has_its_own_text_and_unknown_codes_have_one() {
        let text = |code| unsafe { CStr::from_ptr(gmc_status_str(code)) }.to_str().unwrap();
        assert_eq!(text(0), "ok");
        assert_eq!(text(gmc_status::Panic as i32), "internal panic in graspmc");
        assert_eq!(text(-7), "unknown status");
        let texts: std::collections::HashSet<_> = (0..11).map(text).collect();
        assert_eq!(texts.len(), 11);
        assert_eq!(text(11), "unknown status");
    }
}

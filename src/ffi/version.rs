//! Library and ABI versions, as macros in the header and as values at run time.

use std::ffi::c_char;

/// Major version of the library the header belongs to.
pub const GMC_VERSION_MAJOR: u32 = 0;
/// Minor version of the library the header belongs to; before 1.0 a new minor breaks the ABI.
pub const GMC_VERSION_MINOR: u32 = 2;
/// Patch version of the library the header belongs to.
pub const GMC_VERSION_PATCH: u32 = 0;
/// The ABI revision of the header; it changes on every incompatible change of the C ABI.
pub const GMC_ABI_VERSION: u32 = 2;

/// The version of the loaded library, `"MAJOR.MINOR.PATCH"`, a static string (do not free).
///
/// Compare with the header's `GMC_VERSION_*` macros to detect a header/library mismatch.
#[unsafe(no_mangle)]
pub extern "C" fn gmc_version() -> *const c_char {
    ffi_guard!(c"unknown".as_ptr(), {
        concat!(env!("CARGO_PKG_VERSION"), "\0").as_ptr().cast()
    })
}

/// The ABI revision of the loaded library; a program built against a header whose
/// `GMC_ABI_VERSION` differs must not use it.
#[unsafe(no_mangle)]
pub extern "C" fn gmc_abi_version() -> u32 {
    ffi_guard!(0, { GMC_ABI_VERSION })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_macros_follow_the_crate_version() {
        let expected = format!("{GMC_VERSION_MAJOR}.{GMC_VERSION_MINOR}.{GMC_VERSION_PATCH}");
        assert_eq!(expected, env!("CARGO_PKG_VERSION"));
        let runtime = unsafe { std::ffi::CStr::from_ptr(gmc_version()) };
        assert_eq!(runtime.to_str().unwrap(), expected);
        assert_eq!(gmc_abi_version(), GMC_ABI_VERSION);
    }
}

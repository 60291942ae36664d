//! Checked reads and writes through the raw pointers C hands in.
//!
//! # Unsafety
//! Each function checks for NULL and then trusts the C contract: a non-NULL pointer is aligned
//! and valid for the number of elements its function documents. Inputs are copied out before
//! any output is written, so an output may alias an input.

use super::error::FfiError;

/// Copies `N` values out of a caller array.
///
/// # Safety
/// `pointer` is NULL or valid for reading `N` values of `T`.
pub(crate) unsafe fn read_array<T: Copy, const N: usize>(
    pointer: *const T,
    argument: &str,
) -> Result<[T; N], FfiError> {
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    // SAFETY: non-null, and valid for N reads per the caller's contract.
    Ok(unsafe { pointer.cast::<[T; N]>().read() })
}

/// Copies one value out of a caller struct.
///
/// # Safety
/// `pointer` is NULL or valid for reading one `T`.
pub(crate) unsafe fn read_value<T: Copy>(pointer: *const T, argument: &str) -> Result<T, FfiError> {
    // SAFETY: forwarded contract, with N = 1.
    unsafe { read_array::<T, 1>(pointer, argument) }.map(|[value]| value)
}

/// A checked output location: NULL is refused before any work is done.
pub(crate) struct Output<T>(std::ptr::NonNull<T>);

impl<T> Output<T> {
    /// Checks an output pointer.
    pub(crate) fn new(pointer: *mut T, argument: &str) -> Result<Self, FfiError> {
        std::ptr::NonNull::new(pointer)
            .map(Output)
            .ok_or_else(|| FfiError::null_pointer(argument))
    }

    /// Writes the result, consuming the location.
    ///
    /// # Safety
    /// The pointer given to [`Output::new`] is valid for writing one `T`.
    pub(crate) unsafe fn write(self, value: T) {
        // SAFETY: per the caller's contract.
        unsafe { self.0.as_ptr().write(value) }
    }
}

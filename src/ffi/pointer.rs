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

/// Borrows a caller array of `count` values; NULL is fine when `count` is 0. A count whose
/// arrays no memory can hold (more than `isize::MAX` bytes) is refused, before any read.
///
/// # Safety
/// `pointer` is NULL or valid for reading `count` values of `T` during the call.
pub(crate) unsafe fn read_slice<'a, T>(
    pointer: *const T,
    count: usize,
    argument: &str,
) -> Result<&'a [T], FfiError> {
    if count == 0 {
        return Ok(&[]);
    }
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    let fits = count
        .checked_mul(std::mem::size_of::<T>())
        .is_some_and(|bytes| isize::try_from(bytes).is_ok());
    if !fits {
        return Err(FfiError::invalid_argument(
            argument,
            format!(
                "a count of {count} items of {} bytes is more than any array can hold",
                std::mem::size_of::<T>()
            ),
        ));
    }
    // SAFETY: non-null and valid for `count` reads per the caller's contract.
    Ok(unsafe { std::slice::from_raw_parts(pointer, count) })
}

/// Borrows a caller's NUL-terminated UTF-8 string.
///
/// # Safety
/// `pointer` is NULL or a NUL-terminated string valid during the call.
pub(crate) unsafe fn read_str<'a>(
    pointer: *const std::ffi::c_char,
    argument: &str,
) -> Result<&'a str, FfiError> {
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    unsafe { std::ffi::CStr::from_ptr(pointer) }
        .to_str()
        .map_err(|_| FfiError::invalid_argument(argument, "is not valid UTF-8"))
}

/// A caller's NUL-terminated file path (any bytes but NUL, as the platform allows).
///
/// # Safety
/// As [`read_str`].
pub(crate) unsafe fn read_path(
    pointer: *const std::ffi::c_char,
    argument: &str,
) -> Result<std::path::PathBuf, FfiError> {
    use std::os::unix::ffi::OsStrExt;
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    // SAFETY: non-null and NUL-terminated per the caller's contract.
    let bytes = unsafe { std::ffi::CStr::from_ptr(pointer) }.to_bytes();
    if bytes.is_empty() {
        return Err(FfiError::invalid_argument(argument, "is an empty path"));
    }
    Ok(std::ffi::OsStr::from_bytes(bytes).into())
}

/// Copies `text` and a NUL into `buffer` of `capacity` bytes, writing its length (without the
/// NUL) to `out_length` in any case; `Err(BufferTooSmall)` with nothing copied when it does not
/// fit. `buffer` may be NULL when `capacity` is 0.
///
/// # Safety
/// `buffer` is valid for `capacity` bytes; `out_length` is NULL or valid for one `size_t`.
pub(crate) unsafe fn write_str(
    text: &str,
    buffer: *mut std::ffi::c_char,
    capacity: usize,
    out_length: *mut usize,
) -> Result<(), FfiError> {
    let out_length = Output::new(out_length, "out_length")?;
    if buffer.is_null() && capacity > 0 {
        return Err(FfiError::null_pointer("buffer"));
    }
    // SAFETY: per the caller's contract.
    unsafe { out_length.write(text.len()) };
    if capacity <= text.len() {
        return Err(FfiError::buffer_too_small(
            "buffer",
            capacity,
            text.len() + 1,
            "bytes",
        ));
    }
    // SAFETY: buffer holds capacity > text.len() bytes per the caller's contract.
    unsafe {
        std::ptr::copy_nonoverlapping(text.as_ptr(), buffer.cast::<u8>(), text.len());
        buffer.add(text.len()).write(0);
    }
    Ok(())
}

/// A caller's output array of `capacity` items, checked: NULL only with a capacity of 0.
///
/// The array rule of the module documentation: the function writes the number of items it
/// has in any case, and when they do not all fit it copies nothing and returns
/// `GMC_STATUS_BUFFER_TOO_SMALL` (as [`write_str`] does for text), so a caller learns the count
/// with a NULL array and a capacity of 0 (`GMC_STATUS_OK` only when there are no items).
pub(crate) struct OutputArray<T> {
    pointer: *mut T,
    capacity: usize,
    argument: &'static str,
}

impl<T> OutputArray<T> {
    /// Checks the array `argument` of `capacity` items.
    pub(crate) fn new(pointer: *mut T, capacity: usize, argument: &'static str) -> Result<Self, FfiError> {
        if pointer.is_null() && capacity > 0 {
            return Err(FfiError::null_pointer(argument));
        }
        Ok(Self {
            pointer,
            capacity,
            argument,
        })
    }

    /// `Err(BufferTooSmall)` unless `count` items fit; `units` names them in the message.
    pub(crate) fn check_room(&self, count: usize, units: &str) -> Result<(), FfiError> {
        if count > self.capacity {
            return Err(FfiError::buffer_too_small(
                self.argument,
                self.capacity,
                count,
                units,
            ));
        }
        Ok(())
    }

    /// Writes `items` from the start of the array, at most `capacity` of them.
    ///
    /// # Safety
    /// The pointer given to [`OutputArray::new`] is valid for writing `capacity` items.
    pub(crate) unsafe fn write(&self, items: impl IntoIterator<Item = T>) {
        for (index, item) in items.into_iter().take(self.capacity).enumerate() {
            // SAFETY: index < capacity, valid per the caller's contract.
            unsafe { self.pointer.add(index).write(item) };
        }
    }
}

/// Copies `items` into the caller's array `buffer` of `capacity` items and their number into
/// `*out_count`, following the [`OutputArray`] convention.
///
/// # Safety
/// `buffer` is NULL or valid for writing `capacity` items; `out_count` NULL or valid for one
/// `size_t`.
pub(crate) unsafe fn write_items<T>(
    items: impl ExactSizeIterator<Item = T>,
    buffer: *mut T,
    capacity: usize,
    out_count: *mut usize,
    argument: &'static str,
    units: &str,
) -> Result<(), FfiError> {
    let out_count = Output::new(out_count, "out_count")?;
    let buffer = OutputArray::new(buffer, capacity, argument)?;
    // SAFETY: per the caller's contract.
    unsafe { out_count.write(items.len()) };
    buffer.check_room(items.len(), units)?;
    // SAFETY: per the caller's contract.
    unsafe { buffer.write(items) };
    Ok(())
}

/// The minimum `struct_size` of a caller-filled struct: the end of `$last`, the last field of
/// its first published layout. A caller built against that header declares at least this; a
/// later field comes after it. The one way every minimum is spelled.
macro_rules! first_layout_size {
    ($struct:ty, $last:ident) => {{
        const fn size_of_pointee<F>(_: *const F) -> usize {
            ::std::mem::size_of::<F>()
        }
        let layout = ::std::mem::MaybeUninit::<$struct>::uninit();
        // SAFETY: only the field's address is taken, nothing is read.
        ::std::mem::offset_of!($struct, $last)
            + size_of_pointee(unsafe { &raw const (*layout.as_ptr()).$last })
    }};
}
pub(crate) use first_layout_size;

/// The `struct_size` a caller declared at the start of a struct, refused when below `minimum`
/// (the first published layout).
///
/// # Safety
/// `pointer` is non-NULL and valid for reading a `uint32_t`.
pub(crate) unsafe fn declared_size<T>(
    pointer: *const T,
    minimum: usize,
    argument: &str,
) -> Result<usize, FfiError> {
    // SAFETY: every such struct starts with a uint32_t struct_size.
    let declared = unsafe { pointer.cast::<u32>().read() } as usize;
    if declared < minimum {
        return Err(FfiError::invalid_argument(
            argument,
            format!(
                "struct_size {declared} is smaller than the smallest known layout ({minimum} bytes); set it to the \
                 sizeof of the struct, or fill it with its _default() function"
            ),
        ));
    }
    Ok(declared)
}

/// A caller's options struct, argument `options`, read as [`read_sized`] reads it over the
/// defaults; the defaults for NULL.
///
/// # Safety
/// `options` is NULL or valid for reading `struct_size` bytes.
pub(crate) unsafe fn read_options<T: Copy + Default>(
    options: *const T,
    minimum: usize,
) -> Result<T, FfiError> {
    if options.is_null() {
        return Ok(T::default());
    }
    // SAFETY: per the caller's contract.
    unsafe { read_sized(options, T::default(), minimum, "options") }
}

/// A caller-filled struct that starts with `uint32_t struct_size`: the prefix the caller's
/// header declared, over `defaults` for the fields it did not know. Sizes below `minimum`
/// (the first published layout) are refused.
///
/// # Safety
/// `pointer` is NULL or valid for reading `struct_size` bytes.
pub(crate) unsafe fn read_sized<T: Copy>(
    pointer: *const T,
    defaults: T,
    minimum: usize,
    argument: &str,
) -> Result<T, FfiError> {
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    // SAFETY: forwarded contract.
    let declared = unsafe { declared_size(pointer, minimum, argument) }?;
    let mut value = defaults;
    let copied = declared.min(std::mem::size_of::<T>());
    // SAFETY: the caller's struct has `declared` readable bytes; ours has size_of::<T>().
    unsafe {
        std::ptr::copy_nonoverlapping(pointer.cast::<u8>(), (&mut value as *mut T).cast::<u8>(), copied);
    }
    Ok(value)
}

/// Writes the prefix of `value` that fits a caller's struct of `size` bytes (its header's
/// `sizeof`, which the header's `_default` wrappers pass), with `struct_size` set to what was
/// written: the body of every `*_default_sized` function. Nothing beyond `size` is touched, so a
/// program built against an older, smaller header keeps its stack; sizes below `minimum` (the
/// first published layout) are refused.
///
/// # Safety
/// `pointer` is NULL or valid for writing `size` bytes; `T` starts with a `u32` struct_size.
pub(crate) unsafe fn write_sized<T: Copy>(
    pointer: *mut T,
    value: T,
    size: usize,
    minimum: usize,
    argument: &str,
) -> Result<(), FfiError> {
    if pointer.is_null() {
        return Err(FfiError::null_pointer(argument));
    }
    if size < minimum {
        return Err(FfiError::invalid_argument(
            "size",
            format!(
                "{size} is smaller than the smallest known layout of `{argument}` ({minimum} bytes); pass the \
                 sizeof of the struct (the header's _default() function does)"
            ),
        ));
    }
    let written = size.min(std::mem::size_of::<T>());
    // SAFETY: the caller's struct has `size >= written` writable bytes and `value` holds
    // `written`; every such struct starts with its uint32_t struct_size, and `written` is a
    // struct's size, which fits one.
    unsafe {
        std::ptr::copy_nonoverlapping(
            std::ptr::from_ref(&value).cast::<u8>(),
            pointer.cast::<u8>(),
            written,
        );
        pointer.cast::<u32>().write_unaligned(written as u32);
    }
    Ok(())
}

/// Item `index` of a list the caller indexes, or `GMC_STATUS_INVALID_ARGUMENT` naming the
/// list's length.
pub(crate) fn item_at<'a, T>(items: &'a [T], index: usize, what: &str) -> Result<&'a T, FfiError> {
    items.get(index).ok_or_else(|| {
        FfiError::invalid_argument(
            "index",
            format!("{index} is not below the {what} count {}", items.len()),
        )
    })
}

#[cfg(test)]
mod tests {
    /// A struct whose first layout ended at `b`, with a wider field appended later; only its
    /// layout is measured.
    #[repr(C)]
    #[allow(dead_code)]
    struct Grown {
        struct_size: u32,
        a: u32,
        b: u32,
        later: f64,
    }

    #[test]
    fn the_first_layout_ends_at_its_last_field_not_where_the_next_one_starts() {
        const FIRST: usize = first_layout_size!(Grown, b);
        assert_eq!(FIRST, 12);
        assert_eq!(std::mem::offset_of!(Grown, later), 16);
        assert_eq!(first_layout_size!(Grown, later), std::mem::size_of::<Grown>());
    }
}

//! Library-filled structs that begin with `uint32_t struct_size` (the output side of
//! `pointer::read_sized`): the library writes only the fields the caller's header declared.
//!
//! # Unsafety
//! As in `pointer.rs`: a non-NULL pointer is aligned and valid for `struct_size` bytes, which
//! the caller sets to the `sizeof` of the struct in its header.

use std::mem::size_of;

use super::error::FfiError;
use super::pointer::declared_size;

/// An output struct the caller passed in, its `struct_size` checked before any work is done.
pub(crate) struct SizedOutput<T> {
    pointer: *mut T,
    declared: usize,
}

impl<T: Copy> SizedOutput<T> {
    /// Checks the `struct_size` the caller declared, refusing sizes below `minimum` (the first
    /// published layout); `None` for a NULL pointer.
    ///
    /// # Safety
    /// `pointer` is NULL or valid for reading and writing `struct_size` bytes.
    pub(crate) unsafe fn new(
        pointer: *mut T,
        minimum: usize,
        argument: &str,
    ) -> Result<Option<Self>, FfiError> {
        if pointer.is_null() {
            return Ok(None);
        }
        // SAFETY: non-null, and valid per the contract.
        let declared = unsafe { declared_size(pointer, minimum, argument) }?;
        Ok(Some(Self {
            pointer,
            declared: declared.min(size_of::<T>()),
        }))
    }

    /// Writes the fields the caller's header has, leaving its `struct_size` as it was.
    pub(crate) fn write(&self, value: &T) {
        let skip = size_of::<u32>();
        // SAFETY: `declared` bytes are writable at `pointer` (checked in `new`) and `value`
        // holds at least as many; the first four, the struct_size, stay the caller's.
        unsafe {
            std::ptr::copy_nonoverlapping(
                std::ptr::from_ref(value).cast::<u8>().add(skip),
                self.pointer.cast::<u8>().add(skip),
                self.declared - skip,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::gmc_status;

    #[repr(C)]
    #[derive(Clone, Copy)]
    struct Grown {
        struct_size: u32,
        old: f64,
        new: f64,
    }

    /// The first version of `Grown`, as an older header declares it.
    #[repr(C)]
    #[derive(Clone, Copy)]
    struct Original {
        struct_size: u32,
        old: f64,
    }

    #[test]
    fn an_older_caller_gets_its_fields_only_and_keeps_its_size() {
        let mut old = [
            Original {
                struct_size: size_of::<Original>() as u32,
                old: 0.0,
            },
            Original {
                struct_size: 77,
                old: 77.0,
            },
        ];
        let pointer = std::ptr::from_mut(&mut old[0]).cast::<Grown>();
        let output = unsafe { SizedOutput::new(pointer, size_of::<Original>(), "out") }
            .unwrap()
            .unwrap();
        output.write(&Grown {
            struct_size: 99,
            old: 5.0,
            new: 6.0,
        });
        assert_eq!((old[0].struct_size, old[0].old), (16, 5.0));
        // Nothing was written past the caller's struct.
        assert_eq!((old[1].struct_size, old[1].old), (77, 77.0));
    }

    #[test]
    fn too_small_a_size_is_refused_and_null_is_no_output() {
        let mut tiny = Grown {
            struct_size: 4,
            old: 0.0,
            new: 0.0,
        };
        let error = unsafe { SizedOutput::new(&mut tiny, size_of::<Original>(), "stats") }
            .err()
            .unwrap();
        assert_eq!(error.status, gmc_status::InvalidArgument);
        assert!(
            error.message.contains("`stats`: struct_size 4 is smaller"),
            "{}",
            error.message
        );
        assert!(
            unsafe { SizedOutput::<Grown>::new(std::ptr::null_mut(), 16, "out") }
                .unwrap()
                .is_none()
        );
    }
}

//! Opaque handles: a Rust value boxed for C, used by one thread at a time, poisoned by a panic.
//!
//! A C object type is a newtype around [`Exclusive`] (plus whatever must outlive its value, such
//! as a callback's finalizer): `pub struct gmc_thing { inner: Exclusive<Thing> }`, which cbindgen
//! declares as an opaque `typedef struct gmc_thing gmc_thing;`. [`into_raw`] hands it to C,
//! [`borrow_mut`] takes it back for one call that changes it, [`borrow`] for one that only
//! reads it (a `const gmc_thing *` in the header), [`free`] releases it.
//!
//! # Unsafety
//! The functions taking raw pointers trust the C contract: a non-NULL pointer came from
//! [`into_raw`] for the same type, has not been freed, and is not in use on another thread.

use super::error::FfiError;
use super::gmc_status;

/// The value behind a mutable C handle, with its poison flag (docs/design.md, "The C ABI").
pub(crate) struct Exclusive<T> {
    value: T,
    poisoned: bool,
}

impl<T> Exclusive<T> {
    pub(crate) fn new(value: T) -> Self {
        Self {
            value,
            poisoned: false,
        }
    }

    /// Runs `body` on the value. The poison flag is set before and cleared after a normal
    /// return, so a panic inside `body` (caught by `ffi_guard!`) leaves the handle poisoned;
    /// from then on every call fails with `GMC_STATUS_PANIC`, naming `argument`.
    pub(crate) fn with_mut<R>(
        &mut self,
        argument: &str,
        body: impl FnOnce(&mut T) -> Result<R, FfiError>,
    ) -> Result<R, FfiError> {
        self.check_poison(argument)?;
        self.poisoned = true;
        let result = body(&mut self.value);
        self.poisoned = false;
        result
    }

    /// Runs `body` on the value without changing it: a poisoned handle is refused as by
    /// [`Exclusive::with_mut`], and a panic inside `body` leaves the value as it was, so it
    /// poisons nothing.
    pub(crate) fn with<R>(
        &self,
        argument: &str,
        body: impl FnOnce(&T) -> Result<R, FfiError>,
    ) -> Result<R, FfiError> {
        self.check_poison(argument)?;
        body(&self.value)
    }

    /// `GMC_STATUS_PANIC`, naming `argument`, once a panic poisoned the handle.
    fn check_poison(&self, argument: &str) -> Result<(), FfiError> {
        if self.poisoned {
            return Err(FfiError {
                status: gmc_status::Panic,
                message: format!(
                    "argument `{argument}`: the handle is poisoned: an earlier call on it panicked, so its \
                     state is unknown; free it"
                ),
            });
        }
        Ok(())
    }
}

/// Boxes a handle for C.
pub(crate) fn into_raw<H>(handle: H) -> *mut H {
    Box::into_raw(Box::new(handle))
}

/// The handle behind a pointer C passed in, for the duration of one call.
///
/// # Safety
/// `pointer` is NULL or came from [`into_raw`], is live, and is used by this thread alone.
pub(crate) unsafe fn borrow_mut<'a, H>(pointer: *mut H, argument: &str) -> Result<&'a mut H, FfiError> {
    // SAFETY: per the function's contract.
    unsafe { pointer.as_mut() }.ok_or_else(|| FfiError::null_pointer(argument))
}

/// The handle behind a `const` pointer C passed in, for one call that only reads it.
///
/// # Safety
/// `pointer` is NULL or came from [`into_raw`], is live, and is not changed by another thread
/// during the call.
pub(crate) unsafe fn borrow<'a, H>(pointer: *const H, argument: &str) -> Result<&'a H, FfiError> {
    // SAFETY: per the function's contract.
    unsafe { pointer.as_ref() }.ok_or_else(|| FfiError::null_pointer(argument))
}

/// Drops a handle; NULL is fine. A poisoned handle is freed like any other.
///
/// # Safety
/// `pointer` is NULL or came from [`into_raw`] and is not used again.
pub(crate) unsafe fn free<H>(pointer: *mut H) {
    if !pointer.is_null() {
        // SAFETY: per the function's contract, the pointer owns a Box<H>.
        drop(unsafe { Box::from_raw(pointer) });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::rc::Rc;

    struct Thing {
        inner: Exclusive<Rc<()>>,
    }

    fn touch(handle: *mut Thing, fail: bool) -> gmc_status {
        ffi_guard!({
            let thing = unsafe { borrow_mut(handle, "thing") }?;
            thing.inner.with_mut("thing", |_| {
                assert!(!fail, "induced panic");
                Ok(())
            })
        })
    }

    fn read(handle: *const Thing, fail: bool) -> gmc_status {
        ffi_guard!({
            let thing = unsafe { borrow(handle, "thing") }?;
            thing.inner.with("thing", |_| {
                assert!(!fail, "induced panic");
                Ok(())
            })
        })
    }

    #[test]
    fn a_panic_in_a_read_leaves_the_handle_usable() {
        let handle = into_raw(Thing {
            inner: Exclusive::new(Rc::new(())),
        });
        assert_eq!(read(handle, true), gmc_status::Panic);
        assert_eq!(read(handle, false), gmc_status::Ok);
        assert_eq!(touch(handle, false), gmc_status::Ok);
        assert_eq!(read(std::ptr::null(), false), gmc_status::NullPointer);
        unsafe { free(handle) };
    }

    #[test]
    fn a_panic_poisons_the_handle_and_free_still_frees() {
        let alive = Rc::new(());
        let handle = into_raw(Thing {
            inner: Exclusive::new(Rc::clone(&alive)),
        });
        assert_eq!(touch(handle, false), gmc_status::Ok);
        assert_eq!(touch(handle, true), gmc_status::Panic);
        assert_eq!(touch(handle, false), gmc_status::Panic);
        assert_eq!(read(handle, false), gmc_status::Panic);
        let message = crate::ffi::error::last_error_message();
        assert!(message.contains("`thing`: the handle is poisoned"), "{message}");
        assert_eq!(Rc::strong_count(&alive), 2);
        unsafe { free(handle) };
        assert_eq!(Rc::strong_count(&alive), 1);
        unsafe { free(std::ptr::null_mut::<Thing>()) };
        assert_eq!(touch(std::ptr::null_mut(), false), gmc_status::NullPointer);
    }
}

//! Handles to immutable, shareable objects (grippers, objects, evaluators): an `Arc` handed to
//! C as an opaque `const` pointer, after rustls-ffi's `Arc` casts.
//!
//! `_new` leaks one strong count into the pointer; `_free` takes it back; every object that
//! keeps a reference (an evaluator keeps its gripper and object) holds its own count, so the
//! caller may free its handles in any order.

use std::sync::Arc;

use super::error::FfiError;

/// A C handle type whose pointer is an `Arc<Target>` turned into a raw pointer.
pub(crate) trait SharedHandle: Sized {
    /// The Rust value behind the handle. The header lets callers use these handles from several
    /// threads at once, so the value must be `Send + Sync`.
    type Target: Send + Sync;

    /// Hands `value` to C.
    fn into_handle(value: Arc<Self::Target>) -> *const Self {
        Arc::into_raw(value).cast()
    }

    /// Borrows the value behind a handle, for the duration of the call.
    ///
    /// # Safety
    /// `handle` is NULL or a live pointer from [`SharedHandle::into_handle`] of this type.
    unsafe fn borrow<'a>(handle: *const Self, argument: &str) -> Result<&'a Self::Target, FfiError> {
        if handle.is_null() {
            return Err(FfiError::null_pointer(argument));
        }
        // SAFETY: per the contract the pointer came from Arc::into_raw of a live Arc<Target>.
        Ok(unsafe { &*handle.cast::<Self::Target>() })
    }

    /// A new strong reference to the value behind a handle, for an object that keeps it.
    ///
    /// # Safety
    /// As [`SharedHandle::borrow`].
    unsafe fn clone_arc(handle: *const Self, argument: &str) -> Result<Arc<Self::Target>, FfiError> {
        if handle.is_null() {
            return Err(FfiError::null_pointer(argument));
        }
        let pointer = handle.cast::<Self::Target>();
        // SAFETY: per the contract the pointer holds a strong count; we add one and rebuild.
        unsafe {
            Arc::increment_strong_count(pointer);
            Ok(Arc::from_raw(pointer))
        }
    }

    /// Gives back the strong reference of a handle; NULL is ignored.
    ///
    /// # Safety
    /// `handle` is NULL or a live pointer from [`SharedHandle::into_handle`], not freed before.
    unsafe fn free(handle: *const Self) {
        if !handle.is_null() {
            // SAFETY: per the contract; this consumes the count leaked by into_handle.
            drop(unsafe { Arc::from_raw(handle.cast::<Self::Target>()) });
        }
    }
}

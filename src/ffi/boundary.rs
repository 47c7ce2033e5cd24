//! The one boundary every `extern "C"` body goes through.

use crate::status::{Result, Status};

/// Runs `f`, turning its result into a status; with `std`, a panic becomes
/// [`Status::Panic`] instead of unwinding into C.
pub(crate) fn guard<F: FnOnce() -> Result<()>>(f: F) -> Status {
    #[cfg(feature = "std")]
    #[allow(clippy::std_instead_of_core)]
    {
        match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
            Ok(Ok(())) => Status::Ok,
            Ok(Err(e)) => e,
            Err(_) => Status::Panic,
        }
    }
    #[cfg(not(feature = "std"))]
    {
        match f() {
            Ok(()) => Status::Ok,
            Err(e) => e,
        }
    }
}

/// A writable out-pointer, or [`Status::NullPointer`].
///
/// # Safety
/// A non-null `p` must be valid for writes of `T` for the call.
pub(crate) unsafe fn out<'a, T>(p: *mut T) -> Result<&'a mut T> {
    // SAFETY: per the contract above.
    unsafe { p.as_mut().ok_or(Status::NullPointer) }
}

/// A readable input, or [`Status::NullPointer`].
///
/// # Safety
/// A non-null `p` must be valid for reads of `T` for the call.
#[cfg_attr(not(feature = "alloc"), allow(dead_code))]
pub(crate) unsafe fn input<'a, T>(p: *const T) -> Result<&'a T> {
    // SAFETY: per the contract above.
    unsafe { p.as_ref().ok_or(Status::NullPointer) }
}

/// A caller slice `(ptr, len)`: `(NULL, 0)` is the empty slice, `(NULL, n > 0)`
/// is [`Status::NullPointer`].
///
/// # Safety
/// A non-null `p` must be valid for writes of `len` values of `T`.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, len: usize) -> Result<&'a mut [T]> {
    if p.is_null() {
        return if len == 0 {
            Ok(&mut [])
        } else {
            Err(Status::NullPointer)
        };
    }
    // SAFETY: per the contract above.
    Ok(unsafe { core::slice::from_raw_parts_mut(p, len) })
}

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
/// is [`Status::NullPointer`], a pointer not aligned for `T` is
/// [`Status::MisalignedBuffer`].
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
    if (p as usize) % core::mem::align_of::<T>() != 0 {
        return Err(Status::MisalignedBuffer);
    }
    // SAFETY: per the contract above.
    Ok(unsafe { core::slice::from_raw_parts_mut(p, len) })
}

/// A read-only caller slice `(ptr, len)`: `(NULL, 0)` is the empty slice,
/// `(NULL, n > 0)` is [`Status::NullPointer`], a pointer not aligned for
/// `T` is [`Status::MisalignedBuffer`].
///
/// # Safety
/// A non-null `p` must be valid for reads of `len` values of `T` for the
/// call, and not written through another pointer meanwhile.
pub(crate) unsafe fn slice<'a, T>(p: *const T, len: usize) -> Result<&'a [T]> {
    if p.is_null() {
        return if len == 0 {
            Ok(&[])
        } else {
            Err(Status::NullPointer)
        };
    }
    if (p as usize) % core::mem::align_of::<T>() != 0 {
        return Err(Status::MisalignedBuffer);
    }
    // SAFETY: per the contract above.
    Ok(unsafe { core::slice::from_raw_parts(p, len) })
}

/// `Ok` when no two of the byte ranges `(start, bytes)` overlap, with at
/// least one of each overlapping couple written: the caller's arrays may
/// not alias an output. [`Status::InvalidArgument`] otherwise. Empty ranges
/// never overlap.
pub(crate) fn disjoint(outputs: &[(usize, usize)], inputs: &[(usize, usize)]) -> Result<()> {
    let hit = |a: &(usize, usize), b: &(usize, usize)| {
        a.1 > 0 && b.1 > 0 && a.0 < b.0.saturating_add(b.1) && b.0 < a.0.saturating_add(a.1)
    };
    for (k, o) in outputs.iter().enumerate() {
        if outputs[k + 1..].iter().any(|p| hit(o, p)) || inputs.iter().any(|p| hit(o, p)) {
            return Err(Status::InvalidArgument);
        }
    }
    Ok(())
}

/// The byte range of a slice, for [`disjoint`].
pub(crate) fn range<T>(s: &[T]) -> (usize, usize) {
    (s.as_ptr() as usize, core::mem::size_of_val(s))
}

/// `Ok` when every value is finite, [`Status::NonFiniteInput`] otherwise.
pub(crate) fn finite(v: &[f64]) -> Result<()> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(Status::NonFiniteInput)
    }
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    /// A panic inside a guarded body (here an out-of-range index, the kind
    /// of bug validation exists to prevent) is returned as `Panic`.
    #[test]
    fn a_panic_is_caught_at_the_boundary() {
        let v: [u32; 2] = [1, 2];
        let k = core::hint::black_box(5usize);
        let s = guard(|| {
            let _ = v[k];
            Ok(())
        });
        assert_eq!(s, Status::Panic);
        assert_eq!(
            guard(|| Err(Status::IndexOutOfRange)),
            Status::IndexOutOfRange
        );
        assert_eq!(guard(|| Ok(())), Status::Ok);
    }

    #[test]
    fn slices_and_overlaps() {
        let a = [1.0f64; 4];
        // SAFETY: NULL paths and a live array.
        unsafe {
            assert!(slice::<f64>(core::ptr::null(), 0).unwrap().is_empty());
            assert_eq!(slice::<f64>(core::ptr::null(), 3), Err(Status::NullPointer));
            assert_eq!(slice(a.as_ptr(), 4).unwrap().len(), 4);
            let odd = (a.as_ptr() as *const u8).add(1) as *const f64;
            assert_eq!(slice(odd, 1), Err(Status::MisalignedBuffer));
        }
        let r = range(&a[..]);
        assert_eq!(
            disjoint(&[r], &[range(&a[2..])]),
            Err(Status::InvalidArgument)
        );
        assert!(disjoint(&[range(&a[..2])], &[range(&a[2..])]).is_ok());
        assert!(disjoint(&[r], &[(r.0, 0)]).is_ok());
        assert_eq!(finite(&[1.0, f64::NAN]), Err(Status::NonFiniteInput));
    }
}

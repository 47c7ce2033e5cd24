//! Carving typed slices out of one caller-provided byte buffer: the storage
//! of the allocation-free handles and workspaces.
//!
//! A layout is computed twice with the same code: once with a counting
//! arena (to report the size a caller must provide) and once with a real
//! buffer, so the two can never disagree.
//!
//! [`Arena::take`] zeroes what it hands out; [`Arena::take_unzeroed`] hands
//! out the bytes as the buffer held them, for arrays that are written in
//! full before they are read (it saves a pass over memory). Both are sound
//! because every [`Plain`] type is valid for every bit pattern. A region can
//! be taken as bytes and carved again by a second arena, so that scratch
//! arrays of phases that never overlap in time share memory.

use crate::status::{Result, Status};
use core::marker::PhantomData;
use core::mem::{align_of, size_of};

/// Types that are valid for every bit pattern, with all-zero bytes meaning
/// zero (plain numbers and arrays of them). Sealed: only the kernel's own
/// types implement it.
///
/// # Safety
/// Implementors must be `Copy`, contain no padding and no references or
/// pointers, and accept **every** bit pattern of their size as a valid value
/// (no `bool`, `char`, enum, `NonZero*` or reference fields, at any depth):
/// [`Arena::take_unzeroed`] hands out slices holding whatever bytes the
/// buffer held, and checkpoints read them back from bytes. All-zero bytes
/// must mean zero. The implementations: the integer and floating-point
/// primitives (any bits are a value; a float may read as a NaN), arrays of
/// them, `Vec2` and `Mat2` (nalgebra's `ArrayStorage`, a `repr(C)` array of
/// `f64`), `Wall` (three `Vec2`), and the void-cell `Cluster` (`repr(C)`
/// `u32`, `i32`, three `f64`).
pub unsafe trait Plain: Copy + 'static {}

unsafe impl Plain for f64 {}
unsafe impl Plain for f32 {}
unsafe impl Plain for u8 {}
unsafe impl Plain for u32 {}
unsafe impl Plain for i32 {}
unsafe impl Plain for u64 {}
unsafe impl Plain for usize {}
unsafe impl Plain for [i32; 2] {}
unsafe impl Plain for [u32; 2] {}
unsafe impl Plain for [f64; 2] {}
unsafe impl Plain for crate::wall::Wall {}
unsafe impl Plain for crate::geom::Vec2 {}
unsafe impl Plain for crate::geom::Mat2 {}

/// Alignment every arena guarantees for its buffer and its slices.
pub const ARENA_ALIGN: usize = 8;

/// A bump allocator over a borrowed byte buffer, or a counter when built
/// with [`Arena::counting`].
pub struct Arena<'a> {
    base: *mut u8,
    len: usize,
    used: usize,
    counting: bool,
    _buf: PhantomData<&'a mut [u8]>,
}

impl<'a> Arena<'a> {
    /// An arena over `buf`, which must be 8-byte aligned.
    pub fn new(buf: &'a mut [u8]) -> Result<Self> {
        if (buf.as_ptr() as usize) % ARENA_ALIGN != 0 {
            return Err(Status::MisalignedBuffer);
        }
        Ok(Arena {
            base: buf.as_mut_ptr(),
            len: buf.len(),
            used: 0,
            counting: false,
            _buf: PhantomData,
        })
    }

    /// An arena that only counts: every `take` returns an empty slice and
    /// [`Arena::used`] reports the bytes a real buffer needs.
    pub fn counting() -> Arena<'static> {
        Arena {
            base: core::ptr::NonNull::<u64>::dangling().as_ptr() as *mut u8,
            len: usize::MAX,
            used: 0,
            counting: true,
            _buf: PhantomData,
        }
    }

    /// Bytes the layout `carve` takes, measured on a counting arena (the
    /// size of a region that the same `carve` will later be run on).
    pub fn measure<T>(carve: impl FnOnce(&mut Arena<'static>) -> Result<T>) -> Result<usize> {
        let mut a = Arena::counting();
        carve(&mut a)?;
        Ok(a.used())
    }

    /// Bytes used so far (including alignment padding).
    pub fn used(&self) -> usize {
        self.used
    }

    /// True for a counting arena.
    pub fn is_counting(&self) -> bool {
        self.counting
    }

    /// Takes a zeroed slice of `n` values of `T`. On a counting arena the
    /// slice is empty and only the size is recorded.
    pub fn take<T: Plain>(&mut self, n: usize) -> Result<&'a mut [T]> {
        let s = self.take_unzeroed::<T>(n)?;
        // SAFETY: the slice is `n` values of `T` inside the buffer, and `T`
        // accepts the zero bit pattern (Plain).
        unsafe { core::ptr::write_bytes(s.as_mut_ptr(), 0, s.len()) };
        Ok(s)
    }

    /// Takes a slice of `n` values of `T` **without zeroing it**: its values
    /// are whatever bytes the buffer held (left by the caller or by an
    /// earlier use of the same memory), each a valid but arbitrary `T`. Only
    /// for arrays whose every element is written before it is read; code
    /// that relies on zeros must use [`Arena::take`] or fill explicitly. On
    /// a counting arena the slice is empty and only the size is recorded.
    pub fn take_unzeroed<T: Plain>(&mut self, n: usize) -> Result<&'a mut [T]> {
        let align = align_of::<T>().max(ARENA_ALIGN);
        let start = self
            .used
            .checked_add(align - 1)
            .ok_or(Status::CapacityExceeded)?
            & !(align - 1);
        let bytes = n
            .checked_mul(size_of::<T>())
            .ok_or(Status::CapacityExceeded)?;
        let end = start.checked_add(bytes).ok_or(Status::CapacityExceeded)?;
        if self.counting {
            self.used = end;
            return Ok(&mut []);
        }
        if end > self.len {
            return Err(Status::BufferTooSmall);
        }
        self.used = end;
        // SAFETY: [start, end) lies inside the borrowed buffer (initialised
        // bytes, since it was handed in as `&mut [u8]`), is aligned for T
        // (the buffer is 8-aligned and `start` is a multiple of `align`),
        // does not overlap any earlier slice (bump allocation), and T is
        // valid for whatever bits those bytes hold (Plain).
        unsafe {
            let p = self.base.add(start);
            Ok(core::slice::from_raw_parts_mut(p as *mut T, n))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counting_matches_real() {
        let mut c = Arena::counting();
        let _ = c.take::<u8>(3).unwrap();
        let _ = c.take::<f64>(5).unwrap();
        let need = c.used();
        let mut buf = [0u64; 16];
        let bytes = unsafe { core::slice::from_raw_parts_mut(buf.as_mut_ptr() as *mut u8, 128) };
        let mut a = Arena::new(&mut bytes[..need]).unwrap();
        let s1 = a.take::<u8>(3).unwrap();
        let s2 = a.take::<f64>(5).unwrap();
        assert_eq!((s1.len(), s2.len()), (3, 5));
        assert!(a.take::<u8>(1).is_err());
    }

    #[test]
    fn take_zeroes_and_take_unzeroed_keeps_bytes() {
        let mut buf = [0xA5A5_A5A5_A5A5_A5A5u64; 4];
        let bytes = unsafe { core::slice::from_raw_parts_mut(buf.as_mut_ptr() as *mut u8, 32) };
        let mut a = Arena::new(bytes).unwrap();
        let z = a.take::<u32>(2).unwrap();
        assert_eq!(z, &[0, 0]);
        let u = a.take_unzeroed::<u32>(2).unwrap();
        assert_eq!(u, &[0xA5A5_A5A5, 0xA5A5_A5A5]);
        let mut c = Arena::counting();
        let _ = c.take_unzeroed::<f64>(3).unwrap();
        let _ = c.take::<u8>(1).unwrap();
        assert_eq!(c.used(), 25);
    }
}

//! Plain values shared by the C functions: caller slices and the contact
//! law.

use crate::contact::{Frictionless, LinearCoulomb};
use crate::geom::{Mat2, Shift, Vec2};
use crate::scene::ContactModel;
use crate::status::{Result, Status};

use super::boundary::{slice, slice_mut};

/// A read-only array lent by the caller: `len` doubles at `data`.
/// `{NULL, 0}` is the empty array; `{NULL, n > 0}` is refused with
/// `DEM2D_STATUS_NULL_POINTER`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_slice_f64 {
    /// First element (8-byte aligned), or NULL when `len` is 0.
    pub data: *const f64,
    /// Number of doubles.
    pub len: usize,
}

/// A writable array lent by the caller: `len` doubles at `data`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_slice_mut_f64 {
    /// First element (8-byte aligned), or NULL when `len` is 0.
    pub data: *mut f64,
    /// Number of doubles.
    pub len: usize,
}

/// A read-only array of `len` unsigned 32-bit integers.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_slice_u32 {
    /// First element, or NULL when `len` is 0.
    pub data: *const u32,
    /// Number of integers.
    pub len: usize,
}

/// A writable array of `len` unsigned 32-bit integers.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_slice_mut_u32 {
    /// First element, or NULL when `len` is 0.
    pub data: *mut u32,
    /// Number of integers.
    pub len: usize,
}

/// A read-only array of `len` signed 32-bit integers.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_slice_i32 {
    /// First element, or NULL when `len` is 0.
    pub data: *const i32,
    /// Number of integers.
    pub len: usize,
}

/// `dem2d_contact_law.kind`: linear normal spring-dashpot, no friction, no
/// history (`kt` and `mu` ignored).
pub const DEM2D_LAW_FRICTIONLESS: i32 = 0;
/// `dem2d_contact_law.kind`: linear normal spring-dashpot, linear
/// tangential spring, Coulomb limit; one history value per contact (the
/// tangential force).
pub const DEM2D_LAW_LINEAR_COULOMB: i32 = 1;

/// A contact law and its parameters.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_contact_law {
    /// `DEM2D_LAW_FRICTIONLESS` or `DEM2D_LAW_LINEAR_COULOMB`.
    pub kind: i32,
    /// Normal stiffness (force / length, > 0).
    pub kn: f64,
    /// Tangential stiffness (force / length, >= 0).
    pub kt: f64,
    /// Friction coefficient (>= 0).
    pub mu: f64,
    /// Normal damping ratio in `[0, 1)`.
    pub damping_ratio: f64,
}

impl dem2d_contact_law {
    /// The Rust model, validated (every field finite, even unused ones).
    pub(crate) fn to_model(self) -> Result<ContactModel> {
        if ![self.kn, self.kt, self.mu, self.damping_ratio]
            .iter()
            .all(|v| v.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        // Unused fields too: a negative friction or stiffness is a mistake
        // whichever law is chosen.
        if self.kt < 0.0 || self.mu < 0.0 {
            return Err(Status::InvalidArgument);
        }
        let m = match self.kind {
            DEM2D_LAW_FRICTIONLESS => ContactModel::Frictionless(Frictionless {
                kn: self.kn,
                damping_ratio: self.damping_ratio,
            }),
            DEM2D_LAW_LINEAR_COULOMB => ContactModel::LinearCoulomb(LinearCoulomb {
                kn: self.kn,
                kt: self.kt,
                mu: self.mu,
                damping_ratio: self.damping_ratio,
            }),
            _ => return Err(Status::InvalidArgument),
        };
        m.validate()?;
        Ok(m)
    }
}

const _: () = assert!(
    core::mem::size_of::<Vec2>() == 16
        && core::mem::align_of::<Vec2>() == 8
        && core::mem::size_of::<Shift>() == 8
);

/// `2 n` doubles as `n` vectors (`Vec2` is two `f64` in a `repr(C)`
/// struct), or `LengthMismatch` when the length is not `2 n`.
pub(crate) fn vec2s(v: &[f64], n: usize) -> Result<&[Vec2]> {
    if Some(v.len()) != n.checked_mul(2) {
        return Err(Status::LengthMismatch);
    }
    // SAFETY: same bytes, Vec2 is repr(C) [f64; 2] with f64 alignment
    // (asserted above); the lifetime is the input's.
    Ok(unsafe { core::slice::from_raw_parts(v.as_ptr() as *const Vec2, n) })
}

/// Mutable form of [`vec2s`].
pub(crate) fn vec2s_mut(v: &mut [f64], n: usize) -> Result<&mut [Vec2]> {
    if Some(v.len()) != n.checked_mul(2) {
        return Err(Status::LengthMismatch);
    }
    // SAFETY: as in `vec2s`, with unique access inherited from `v`.
    Ok(unsafe { core::slice::from_raw_parts_mut(v.as_mut_ptr() as *mut Vec2, n) })
}

/// `2 n` integers as `n` pairs.
pub(crate) fn pairs_of<T>(v: &[T]) -> Result<&[[T; 2]]> {
    if v.len() % 2 != 0 {
        return Err(Status::LengthMismatch);
    }
    // SAFETY: `[T; 2]` has the layout of two consecutive `T`.
    Ok(unsafe { core::slice::from_raw_parts(v.as_ptr() as *const [T; 2], v.len() / 2) })
}

impl dem2d_slice_f64 {
    /// The slice (see [`slice`]).
    ///
    /// # Safety
    /// As [`slice`].
    pub(crate) unsafe fn get<'a>(self) -> Result<&'a [f64]> {
        // SAFETY: forwarded contract.
        unsafe { slice(self.data, self.len) }
    }
}

impl dem2d_slice_mut_f64 {
    /// The slice (see [`slice_mut`]).
    ///
    /// # Safety
    /// As [`slice_mut`].
    pub(crate) unsafe fn get<'a>(self) -> Result<&'a mut [f64]> {
        // SAFETY: forwarded contract.
        unsafe { slice_mut(self.data, self.len) }
    }
}

impl dem2d_slice_u32 {
    /// The slice (see [`slice`]).
    ///
    /// # Safety
    /// As [`slice`].
    pub(crate) unsafe fn get<'a>(self) -> Result<&'a [u32]> {
        // SAFETY: forwarded contract.
        unsafe { slice(self.data, self.len) }
    }
}

impl dem2d_slice_mut_u32 {
    /// The slice (see [`slice_mut`]).
    ///
    /// # Safety
    /// As [`slice_mut`].
    pub(crate) unsafe fn get<'a>(self) -> Result<&'a mut [u32]> {
        // SAFETY: forwarded contract.
        unsafe { slice_mut(self.data, self.len) }
    }
}

impl dem2d_slice_i32 {
    /// The slice (see [`slice`]).
    ///
    /// # Safety
    /// As [`slice`].
    pub(crate) unsafe fn get<'a>(self) -> Result<&'a [i32]> {
        // SAFETY: forwarded contract.
        unsafe { slice(self.data, self.len) }
    }
}

/// A row-major `{m11, m12, m21, m22}` as a matrix.
pub(crate) fn mat2(m: &[f64; 4]) -> Mat2 {
    Mat2::new(m[0], m[1], m[2], m[3])
}

/// A matrix as row-major `{m11, m12, m21, m22}`.
pub(crate) fn rows(m: &Mat2) -> [f64; 4] {
    [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
}

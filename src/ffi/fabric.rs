//! The contact-normal fabric of the caller's contacts.

use super::boundary::{guard, input, out};
use super::kernels::dem2d_pair_list;
use super::types::{dem2d_slice_f64, mat2, pairs_of, rows, vec2s};
use crate::fabric::{contact_fabric, Contacts};
use crate::graph::Domain;
use crate::status::{Result, Status};

/// The contact-normal fabric of a set of contacts (Li et al., eqs. 3-5;
/// Kanatani 1984), with unit normals `n_c = b_c / |b_c|` along the branch
/// vectors `b_c = x_j + h n - x_i`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct dem2d_fabric {
    /// Contacts counted, `N_c` (each pair once).
    pub contacts: usize,
    /// Moment tensor (fabric tensor of the first kind)
    /// `N = (1 / N_c) sum n n`, row-major: symmetric, trace 1
    /// (dimensionless).
    pub moment: [f64; 4],
    /// Fabric tensor of the third kind `D = 4 (N - I / 2)`, row-major:
    /// symmetric, traceless; the second kind is `F = I + D`.
    pub anisotropy: [f64; 4],
    /// Magnitude `d >= 0` of `D`, its major eigenvalue (the
    /// Rothenburg-Bathurst `a`).
    pub magnitude: f64,
    /// Major principal direction of `D` (radians counter-clockwise from the
    /// x axis, in `(-pi/2, pi/2]`; 0 when `d = 0`).
    pub direction: f64,
}

/// The contact-normal fabric of the contacts `pairs` between the particles
/// at `x`, into `*fabric`.
///
/// Arrays: `x` (`2 n`, length), `pairs` (index pairs `i, j < n` and image
/// shifts as in `dem2d_contact_forces`; shifts empty for all zero),
/// `pair_force` (`2 np` values `fn, ft` as `dem2d_contact_forces` writes
/// them, or empty): with forces, pairs whose two components are both zero
/// are not contacts and are skipped; without, every pair counts. `cell`
/// (4 values, row-major `h` with `det h > 0`) makes the domain periodic;
/// NULL is an open plane, where every shift must be zero.
///
/// Errors (nothing written): NULL `pairs` or `fabric`; wrong lengths or no
/// pair that counts (`DEM2D_STATUS_LENGTH_MISMATCH`); indices out of range;
/// NaN or infinity; a degenerate cell; a shift in an open plane or a pair
/// of coincident centres (`DEM2D_STATUS_INVALID_ARGUMENT`); a particle in
/// contact with itself.
///
/// Ownership: everything is borrowed for the call only. Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_contact_fabric(
    x: dem2d_slice_f64,
    pairs: *const dem2d_pair_list,
    pair_force: dem2d_slice_f64,
    cell: *const f64,
    fabric: *mut dem2d_fabric,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let (x, pl, pf) = unsafe { (x.get()?, *input(pairs)?, pair_force.get()?) };
        // SAFETY: per the contract.
        let (p_raw, s_raw) = unsafe { (pl.pairs.get()?, pl.shifts.get()?) };
        let fab = fabric_of(x, p_raw, s_raw, pf, cell)?;
        // SAFETY: checked non-null by `out`; borrowed for the call.
        unsafe { *out(fabric)? = fab };
        Ok(())
    })
}

fn fabric_of(
    x: &[f64],
    pairs: &[u32],
    shifts: &[i32],
    forces: &[f64],
    cell: *const f64,
) -> Result<dem2d_fabric> {
    if x.len() % 2 != 0 {
        return Err(Status::LengthMismatch);
    }
    let domain = if cell.is_null() {
        Domain::Open
    } else {
        // SAFETY: non-null, 4 doubles per the contract.
        Domain::Periodic(mat2(unsafe { &*(cell as *const [f64; 4]) }))
    };
    let c = Contacts {
        positions: vec2s(x, x.len() / 2)?,
        pairs: pairs_of(pairs)?,
        shifts: pairs_of(shifts)?,
        forces: pairs_of(forces)?,
        domain,
    };
    let f = contact_fabric(&c)?;
    Ok(dem2d_fabric {
        contacts: f.contacts,
        moment: rows(&f.moment),
        anisotropy: rows(&f.anisotropy.tensor),
        magnitude: f.anisotropy.magnitude,
        direction: f.anisotropy.direction,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ffi::{dem2d_slice_i32, dem2d_slice_u32};

    fn slice(v: &[f64]) -> dem2d_slice_f64 {
        dem2d_slice_f64 {
            data: if v.is_empty() {
                core::ptr::null()
            } else {
                v.as_ptr()
            },
            len: v.len(),
        }
    }

    #[test]
    fn fabric_through_c_is_the_rust_fabric() {
        // A square of four disks in a periodic cell of side 2, with the
        // four sides and one diagonal as contacts (one across the cell).
        let x = [0.5, 0.5, 1.5, 0.5, 1.5, 1.5, 0.5, 1.5];
        let p: [u32; 10] = [0, 1, 1, 2, 2, 3, 3, 0, 0, 2];
        let s: [i32; 10] = [0, 0, 0, 0, 0, 0, 0, 0, 0, 0];
        let h = [2.0, 0.0, 0.0, 2.0];
        let pl = dem2d_pair_list {
            pairs: dem2d_slice_u32 {
                data: p.as_ptr(),
                len: 10,
            },
            shifts: dem2d_slice_i32 {
                data: s.as_ptr(),
                len: 10,
            },
        };
        let mut f = dem2d_fabric::default();
        // SAFETY: valid slices and out-pointer.
        let st = unsafe { dem2d_contact_fabric(slice(&x), &pl, slice(&[]), h.as_ptr(), &mut f) };
        assert_eq!(st, Status::Ok);
        assert_eq!(f.contacts, 5);
        let c = Contacts {
            positions: vec2s(&x, 4).unwrap(),
            pairs: pairs_of(&p).unwrap(),
            shifts: pairs_of(&s).unwrap(),
            forces: &[],
            domain: Domain::Periodic(mat2(&h)),
        };
        let r = contact_fabric(&c).unwrap();
        assert_eq!(f.moment, rows(&r.moment));
        assert_eq!(f.anisotropy, rows(&r.anisotropy.tensor));
        assert_eq!(f.magnitude.to_bits(), r.anisotropy.magnitude.to_bits());
        // Only the diagonal loaded: one contact, along (1, 1).
        let forces = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        // SAFETY: as above.
        let st =
            unsafe { dem2d_contact_fabric(slice(&x), &pl, slice(&forces), h.as_ptr(), &mut f) };
        assert_eq!(st, Status::Ok);
        assert_eq!(f.contacts, 1);
        assert!((f.direction - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        // Refusals write nothing.
        let mut g = dem2d_fabric { contacts: 99, ..f };
        // SAFETY: as above.
        let st =
            unsafe { dem2d_contact_fabric(slice(&x[..7]), &pl, slice(&[]), h.as_ptr(), &mut g) };
        assert_eq!(st, Status::LengthMismatch);
        assert_eq!(g.contacts, 99);
        // SAFETY: NULL pairs.
        let st = unsafe {
            dem2d_contact_fabric(slice(&x), core::ptr::null(), slice(&[]), h.as_ptr(), &mut g)
        };
        assert_eq!(st, Status::NullPointer);
        // Open plane: a shift is refused.
        let s2: [i32; 10] = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0];
        let pl2 = dem2d_pair_list {
            shifts: dem2d_slice_i32 {
                data: s2.as_ptr(),
                len: 10,
            },
            ..pl
        };
        // SAFETY: as above.
        let st =
            unsafe { dem2d_contact_fabric(slice(&x), &pl2, slice(&[]), core::ptr::null(), &mut g) };
        assert_eq!(st, Status::InvalidArgument);
    }
}

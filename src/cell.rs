//! The simulation domain: a periodic deformable cell or an open box, and the
//! bin grid used for contact detection in it.
//!
//! The cell is the matrix `h` whose columns are the cell vectors, placed at
//! `origin`. Its velocity gradient `L` moves it as `dh/dt = L h`; over a step
//! of length `dt` the kernel applies `h' = (I + dt L) h` and maps every
//! particle with the same matrix, so scaled coordinates `s = h^-1 (x - origin)`
//! are unchanged by the affine part of the motion.
//!
//! In an open domain `h` is only the box used for binning (particles may
//! leave it; they are then binned in the edge bins, which stays correct but
//! slows detection) and `L` must be zero.

use crate::geom::{floor, inverse, Mat2, Real, Shift, Vec2};
use crate::status::{Result, Status};

/// A periodic cell or an open box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Cell vectors as columns (length).
    pub h: Mat2,
    /// Lower-left corner (length).
    pub origin: Vec2,
    /// Velocity gradient of the cell, `L[(p, q)] = dv_p / dx_q` (1 / time).
    pub l: Mat2,
    /// Periodic in both directions (true) or an open box (false).
    pub periodic: bool,
}

impl Cell {
    /// A periodic rectangle `[0, lx) x [0, ly)` at rest.
    pub fn periodic_rect(lx: Real, ly: Real) -> Cell {
        Cell {
            h: Mat2::new(lx, 0.0, 0.0, ly),
            origin: Vec2::zeros(),
            l: Mat2::zeros(),
            periodic: true,
        }
    }

    /// An open box `[x0, x1] x [y0, y1]`, used for binning only.
    pub fn open_box(x0: Real, y0: Real, x1: Real, y1: Real) -> Cell {
        Cell {
            h: Mat2::new(x1 - x0, 0.0, 0.0, y1 - y0),
            origin: Vec2::new(x0, y0),
            l: Mat2::zeros(),
            periodic: false,
        }
    }

    /// Checks that `h` is finite with positive determinant and that an open
    /// box does not deform.
    pub fn validate(&self) -> Result<()> {
        if !(self.h.iter().all(|v| v.is_finite())
            && self.l.iter().all(|v| v.is_finite())
            && self.origin.iter().all(|v| v.is_finite()))
        {
            return Err(Status::NonFiniteInput);
        }
        if self.h.determinant() <= 0.0 {
            return Err(Status::DegenerateCell);
        }
        if !self.periodic && self.l != Mat2::zeros() {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }

    /// Area `det h` (length^2).
    pub fn area(&self) -> Real {
        self.h.determinant()
    }

    /// Perpendicular widths of the cell: the distances between opposite
    /// faces, `(det h / |a2|, det h / |a1|)` for columns `a1`, `a2`.
    pub fn widths(&self) -> (Real, Real) {
        let det = self.h.determinant();
        let a1 = crate::geom::norm(Vec2::new(self.h[(0, 0)], self.h[(1, 0)]));
        let a2 = crate::geom::norm(Vec2::new(self.h[(0, 1)], self.h[(1, 1)]));
        (det / a2, det / a1)
    }

    /// Wraps `x` into the cell: returns the wrapped position and the integer
    /// shift `m` with `x = wrapped + h m`. An open box returns `x` unchanged.
    #[inline]
    pub fn wrap(&self, h_inv: &Mat2, x: Vec2) -> (Vec2, Shift) {
        if !self.periodic {
            return (x, [0, 0]);
        }
        let s = h_inv * (x - self.origin);
        let m0 = floor(s.x);
        let m1 = floor(s.y);
        let wrapped = x - self.h * Vec2::new(m0, m1);
        (wrapped, [m0 as i32, m1 as i32])
    }
}

/// A bin grid over a cell, in scaled coordinates, with bins at least one
/// cutoff wide in real space (so every pair within the cutoff is in the same
/// or an adjacent bin).
#[derive(Clone, Copy, Debug)]
pub struct BinGrid {
    /// Bins along the first cell vector.
    pub nx: u32,
    /// Bins along the second cell vector.
    pub ny: u32,
    h_inv: Mat2,
    origin: Vec2,
    periodic: bool,
}

impl BinGrid {
    /// The grid for `cell` and interaction range `cutoff`, coarsened so that
    /// it has at most `max_bins` bins. A periodic cell narrower than three
    /// cutoffs is refused with [`Status::CellTooSmall`].
    pub fn new(cell: &Cell, cutoff: Real, max_bins: usize) -> Result<BinGrid> {
        let h_inv = inverse(&cell.h).ok_or(Status::DegenerateCell)?;
        let (w1, w2) = cell.widths();
        if !(w1.is_finite() && w2.is_finite() && w1 > 0.0 && w2 > 0.0) {
            return Err(Status::DegenerateCell);
        }
        let count = |w: Real| -> Result<u32> {
            let n = floor(w / cutoff);
            if cell.periodic && n < 3.0 {
                return Err(Status::CellTooSmall);
            }
            Ok(n.clamp(1.0, 65_536.0) as u32)
        };
        let mut nx = count(w1)?;
        let mut ny = count(w2)?;
        let max_bins = max_bins.max(9) as u64;
        while (nx as u64) * (ny as u64) > max_bins {
            // Coarser bins stay correct (still at least one cutoff wide).
            let min = if cell.periodic { 3 } else { 1 };
            if nx >= ny && nx > min {
                nx = (nx / 2).max(min);
            } else if ny > min {
                ny = (ny / 2).max(min);
            } else {
                break;
            }
        }
        Ok(BinGrid {
            nx,
            ny,
            h_inv,
            origin: cell.origin,
            periodic: cell.periodic,
        })
    }

    /// Number of bins.
    pub fn len(&self) -> usize {
        self.nx as usize * self.ny as usize
    }

    /// True when the grid has no bins (never for a valid grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The bin of a (wrapped) position; positions outside an open box go to
    /// the nearest edge bin.
    #[inline]
    pub fn bin_of(&self, x: Vec2) -> (u32, u32) {
        let s = self.h_inv * (x - self.origin);
        let clamp = |v: Real, n: u32| -> u32 {
            let k = floor(v * n as Real);
            if k < 0.0 {
                0
            } else if k >= n as Real {
                n - 1
            } else {
                k as u32
            }
        };
        (clamp(s.x, self.nx), clamp(s.y, self.ny))
    }

    /// True for a periodic grid.
    pub fn periodic(&self) -> bool {
        self.periodic
    }
}

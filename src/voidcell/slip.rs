//! Slip-pattern filter (Kuhn (slip structures), eqs. 2-3, with the sign of eq. 3
//! corrected, as explained at `slip_pattern`) and the deformation-rate ratio
//! `|D_i| / |D|` (Kuhn (particle rotations), eq. 2).

use super::VoidCells;
use crate::geom::{cos, frobenius, sin, Mat2, Real};
use crate::status::{Result, Status};

/// The two mirror-image slip senses of Kuhn (slip structures), eq. (3).
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlipSense {
    /// `beta+`, "left" slip: slip direction `s = (cos b, sin b)`, normal
    /// `n = (sin b, -cos b)`.
    Plus = 1,
    /// `beta-`, "right" slip: the mirror image, `s = (cos b, -sin b)`,
    /// `n = (sin b, cos b)`.
    Minus = -1,
}

/// The slip pattern `Phi(beta, +-) = [[cos b sin b, -+cos^2 b], [+-sin^2 b,
/// -cos b sin b]]` (Kuhn (slip structures), eq. 3 with the (2,2) sign corrected): the
/// outer product `s n^T` of a slip direction and its normal, so it is
/// traceless (isochoric) with unit Frobenius norm. `beta` in radians.
pub fn slip_pattern(beta: Real, sense: SlipSense) -> Mat2 {
    let (c, s) = (cos(beta), sin(beta));
    let pm = match sense {
        SlipSense::Plus => 1.0,
        SlipSense::Minus => -1.0,
    };
    Mat2::new(c * s, -pm * c * c, pm * s * s, -c * s)
}

/// Writes the slip filter of every cell (Kuhn (slip structures), eq. 2):
/// `(L_i - L) : Phi / (|L| |Phi|)`, with `L` the assembly mean and `:` the
/// double contraction `A_pq Phi_pq`, into `out` (one value per cell).
///
/// Errors: `BufferTooSmall` when `out` is shorter than the cell count,
/// `NonFiniteInput` for a non-finite `beta`, `InvalidArgument` when the
/// mean gradient is zero (the filter is then undefined), `NonFiniteState`
/// when a value would not be finite; `out` is written only on success.
pub fn slip_filter(
    cells: &VoidCells,
    beta: Real,
    sense: SlipSense,
    out: &mut [Real],
) -> Result<()> {
    let n = cells.gradient.len();
    if out.len() < n {
        return Err(Status::BufferTooSmall);
    }
    if !beta.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    let mean = cells.means.gradient;
    let norm = frobenius(&mean);
    if norm == 0.0 {
        return Err(Status::InvalidArgument);
    }
    let phi = slip_pattern(beta, sense);
    let scale = norm * frobenius(&phi);
    let value = |l: &Mat2| (l - mean).component_mul(&phi).sum() / scale;
    // A first pass only sums, so that a non-finite value (of gradients
    // near the largest floats) writes nothing.
    if !cells.gradient.iter().map(value).sum::<Real>().is_finite() {
        return Err(Status::NonFiniteState);
    }
    for (o, l) in out.iter_mut().zip(cells.gradient) {
        *o = value(l);
    }
    Ok(())
}

/// Writes `|D_i| / |D|` for every cell (Kuhn (particle rotations), eq. 2), `|.|` the
/// Frobenius norm of the symmetric part, into `out`.
///
/// Errors: `BufferTooSmall`; `InvalidArgument` when the mean `D` is zero
/// (a rigid motion).
pub fn deformation_ratio(cells: &VoidCells, out: &mut [Real]) -> Result<()> {
    let n = cells.d_norm.len();
    if out.len() < n {
        return Err(Status::BufferTooSmall);
    }
    let d = cells.means.d_norm;
    if d == 0.0 {
        return Err(Status::InvalidArgument);
    }
    for (o, v) in out.iter_mut().zip(cells.d_norm) {
        *o = v / d;
    }
    Ok(())
}

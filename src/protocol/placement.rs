//! Placing disks without overlap in a periodic square cell.
//!
//! The disks go onto a square grid whose pitch is at least the largest
//! diameter, in a seeded random order, each jittered at random inside its
//! own grid square; no two disks can touch. The cell is sized for a chosen
//! initial packing fraction (at most `pi / 4` of the largest disk's square,
//! so a polydisperse sample starts loose, typically 0.3-0.5) and compaction
//! does the rest.

use super::rng::SplitMix64;
use crate::geom::{Real, Vec2};
use crate::status::{Result, Status};

/// The highest packing fraction [`loose_square`] accepts for `diameters`:
/// the solid area over `m^2` grid squares of the largest diameter.
pub fn grid_fraction_limit(diameters: &[Real]) -> Real {
    let solid: Real = diameters
        .iter()
        .map(|d| core::f64::consts::FRAC_PI_4 * d * d)
        .sum();
    let d_max = diameters.iter().cloned().fold(0.0, Real::max);
    let m = libm::ceil(libm::sqrt(diameters.len() as Real));
    solid / (m * m * d_max * d_max)
}

/// The side of the square cell that holds `diameters` at packing fraction
/// `phi`, and the grid (`m x m` squares) they are placed on.
pub fn loose_square(diameters: &[Real], phi: Real) -> Result<(Real, usize)> {
    if diameters.is_empty() {
        return Err(Status::InvalidArgument);
    }
    if !phi.is_finite() || !diameters.iter().all(|d| d.is_finite()) {
        return Err(Status::NonFiniteInput);
    }
    if phi <= 0.0 || diameters.iter().any(|d| *d <= 0.0) {
        return Err(Status::NonPositiveValue);
    }
    let solid: Real = diameters
        .iter()
        .map(|d| core::f64::consts::FRAC_PI_4 * d * d)
        .sum();
    let d_max = diameters.iter().cloned().fold(0.0, Real::max);
    let m = libm::ceil(libm::sqrt(diameters.len() as Real)) as usize;
    let side = libm::sqrt(solid / phi);
    if side / (m as Real) < d_max {
        // The grid would not hold the largest disk: the fraction is too high.
        return Err(Status::InvalidArgument);
    }
    Ok((side, m))
}

/// Positions for `diameters` in the square `[0, side)^2` on an `m x m` grid,
/// written to `out` (same length); `slots` (length `m * m`) is scratch.
pub fn place_on_grid(
    diameters: &[Real],
    side: Real,
    m: usize,
    seed: u64,
    slots: &mut [u32],
    out: &mut [Vec2],
) -> Result<()> {
    if out.len() != diameters.len() || slots.len() != m * m {
        return Err(Status::LengthMismatch);
    }
    if diameters.len() > m * m {
        return Err(Status::CapacityExceeded);
    }
    let pitch = side / m as Real;
    for (k, s) in slots.iter_mut().enumerate() {
        *s = k as u32;
    }
    let mut rng = SplitMix64::new(seed);
    rng.shuffle(slots);
    for ((d, x), &s) in diameters.iter().zip(out.iter_mut()).zip(slots.iter()) {
        let room = (pitch - d).max(0.0);
        let (col, row) = (s as usize % m, s as usize / m);
        *x = Vec2::new(
            (col as Real + 0.5) * pitch + (rng.uniform() - 0.5) * room,
            (row as Real + 0.5) * pitch + (rng.uniform() - 0.5) * room,
        );
    }
    Ok(())
}

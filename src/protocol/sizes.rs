//! Polydisperse disk sizes with a prescribed range and weighted median.
//!
//! Kuhn's assembly has diameters from 0.45 to 1.40 D50, where D50 is the
//! median by solid area (the 2D "weighted median", half of the solid area is
//! in disks smaller than D50). The papers do not give the shape of the
//! distribution, so dem2d uses the simplest one with these three numbers: a
//! power-law number density `n(d) ~ d^(c - 3)` on `[d_min, d_max]`, with the
//! exponent `c` solved so that the area-weighted median is exactly D50. The
//! area carried by sizes below `d` is then `~ d^c`, i.e. `(d^c - d_min^c) /
//! (d_max^c - d_min^c)`; for the papers' range `c = 1.627`.
//!
//! Diameters are drawn by stratified quantiles (the `k`-th of `n` disks gets
//! the number quantile `(k + 1/2) / n`) and then shuffled by a seeded
//! generator, so a sample of any size follows the distribution as closely
//! as `n` allows and is the same on every run.

use super::rng::SplitMix64;
use crate::geom::Real;
use crate::status::{Result, Status};

/// A size distribution by diameter, relative to D50.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SizeDistribution {
    /// Smallest diameter / D50 (the papers: 0.45).
    pub d_min: Real,
    /// Largest diameter / D50 (the papers: 1.40).
    pub d_max: Real,
}

impl Default for SizeDistribution {
    fn default() -> Self {
        SizeDistribution {
            d_min: 0.45,
            d_max: 1.40,
        }
    }
}

impl SizeDistribution {
    /// Checks `0 < d_min <= 1 <= d_max` (D50 must lie in the range) and
    /// finiteness.
    pub fn validate(&self) -> Result<()> {
        if !self.d_min.is_finite() || !self.d_max.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if self.d_min <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        if self.d_min > 1.0 || self.d_max < 1.0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }

    /// The exponent `c` of the area-weighted cumulative `~ d^c` that puts the
    /// weighted median at 1: the non-zero root of `d_min^c + d_max^c = 2`
    /// (found by bisection; 0 for a single size).
    pub fn exponent(&self) -> Real {
        let (a, b) = (self.d_min, self.d_max);
        if b - a < 1e-12 {
            return 0.0;
        }
        let f = |c: Real| libm::pow(a, c) + libm::pow(b, c) - 2.0;
        // f(0) = 0 and f'(0) = ln(a b); the other root is on the side where
        // f eventually becomes positive again.
        let lab = libm::log(a * b);
        if lab.abs() < 1e-14 {
            // d_min d_max = 1: the log-uniform-by-area case, c -> 0.
            return 0.0;
        }
        let dir = if lab < 0.0 { 1.0 } else { -1.0 };
        let mut lo = 1e-9 * dir;
        let mut hi = dir;
        while f(hi) < 0.0 {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// The diameter at number quantile `q` in `[0, 1]` (relative to D50).
    pub fn quantile(&self, q: Real) -> Real {
        let (a, b) = (self.d_min, self.d_max);
        if b - a < 1e-12 {
            return a;
        }
        // Number density ~ d^(c - 3); its cumulative ~ d^(c - 2) (or ln d).
        let e = self.exponent() - 2.0;
        if e.abs() < 1e-12 {
            return a * libm::pow(b / a, q);
        }
        let (pa, pb) = (libm::pow(a, e), libm::pow(b, e));
        libm::pow(pa + q * (pb - pa), 1.0 / e)
    }

    /// Fills `out` with diameters (in units of `d50`), stratified and then
    /// shuffled with `seed`.
    pub fn fill(&self, d50: Real, seed: u64, out: &mut [Real]) -> Result<()> {
        self.validate()?;
        if !d50.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if d50 <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        let n = out.len() as Real;
        for (k, d) in out.iter_mut().enumerate() {
            *d = d50 * self.quantile((k as Real + 0.5) / n);
        }
        SplitMix64::new(seed).shuffle(out);
        Ok(())
    }
}

/// The area-weighted median of `diameters`: the diameter below which half
/// the solid area lies. `scratch` (same length) receives the sorted sizes.
pub fn weighted_median(diameters: &[Real], scratch: &mut [Real]) -> Result<Real> {
    if diameters.is_empty() {
        return Err(Status::EmptyGraph);
    }
    if scratch.len() != diameters.len() {
        return Err(Status::LengthMismatch);
    }
    if !diameters.iter().all(|d| d.is_finite()) {
        return Err(Status::NonFiniteInput);
    }
    scratch.copy_from_slice(diameters);
    scratch.sort_unstable_by(|a, b| a.total_cmp(b));
    let total: Real = scratch.iter().map(|d| d * d).sum();
    let mut acc = 0.0;
    for &d in scratch.iter() {
        let w = d * d;
        if acc + w >= 0.5 * total {
            return Ok(d);
        }
        acc += w;
    }
    Ok(scratch[scratch.len() - 1])
}

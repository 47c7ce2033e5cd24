//! The roots and normals of the pair loop's touching pairs, several lanes
//! at a time.
//!
//! The geometry pass of the pair loop is bound by the processor's divider:
//! per touching pair one root `d = sqrt(d2)` and two quotients
//! `n = (bx / d, by / d)`. On x86-64 the divider takes a 256-bit AVX
//! division or root in about the time of a 128-bit SSE2 one, so four lanes
//! cost what two do. AVX is not part of the x86-64 baseline, so it is
//! detected at run time ([`Lanes::detect`]); SSE2 (two lanes) is.
//!
//! Every lane is a correctly rounded IEEE root or quotient, as the scalar
//! `sqrt` and `/` are, so each width gives the same bits.

use crate::geom::Real;

/// How many roots and quotients the geometry pass takes at once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Lanes {
    /// One at a time (targets other than x86-64).
    One,
    /// Two (SSE2, every x86-64 processor).
    Two,
    /// Four (AVX, detected at run time).
    Four,
}

impl Lanes {
    /// The widest the processor running this supports. Asks the processor
    /// (`cpuid`, which a virtual machine may trap: call it once, not per
    /// step).
    pub fn detect() -> Lanes {
        #[cfg(target_arch = "x86_64")]
        {
            if avx_usable() {
                Lanes::Four
            } else {
                Lanes::Two
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Lanes::One
        }
    }

    /// The widest this build can use without asking the processor.
    pub const fn baseline() -> Lanes {
        if cfg!(target_arch = "x86_64") {
            Lanes::Two
        } else {
            Lanes::One
        }
    }
}

/// True when the processor has AVX and the operating system saves its
/// registers (`cpuid` leaf 1: AVX and OSXSAVE; `xgetbv`: XMM and YMM state
/// enabled).
#[cfg(target_arch = "x86_64")]
fn avx_usable() -> bool {
    if cfg!(target_feature = "avx") {
        return true;
    }
    use core::arch::x86_64::__cpuid;
    let ecx = __cpuid(1).ecx;
    let (osxsave, avx) = (ecx & (1 << 27) != 0, ecx & (1 << 28) != 0);
    // SAFETY: `xgetbv` exists where the processor reports OSXSAVE.
    osxsave && avx && unsafe { xcr0() } & 0b110 == 0b110
}

/// The extended control register 0 (which register states the operating
/// system saves).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "xsave")]
unsafe fn xcr0() -> u64 {
    // SAFETY: XSAVE is enabled for this function, whose callers check
    // that the processor has it.
    unsafe { core::arch::x86_64::_xgetbv(0) }
}

/// Lanes per chunk of the pair loop's candidates (a multiple of four).
pub(crate) const CHUNK: usize = 32;
const _: () = assert!(CHUNK.is_power_of_two() && CHUNK % 4 == 0);

/// The touching pairs of one chunk of the pair loop, as columns: the
/// branch vectors and squared distances in, the distances and normals out.
pub(crate) struct Columns {
    pub bx: [Real; CHUNK],
    pub by: [Real; CHUNK],
    pub d2: [Real; CHUNK],
    pub d: [Real; CHUNK],
    pub nx: [Real; CHUNK],
    pub ny: [Real; CHUNK],
}

impl Columns {
    /// All zeros.
    pub const fn new() -> Columns {
        Columns {
            bx: [0.0; CHUNK],
            by: [0.0; CHUNK],
            d2: [0.0; CHUNK],
            d: [0.0; CHUNK],
            nx: [0.0; CHUNK],
            ny: [0.0; CHUNK],
        }
    }

    /// `d = sqrt(d2)`, `nx = bx / d`, `ny = by / d` for the first `len`
    /// entries (`len <= CHUNK`); entries up to the next multiple of the
    /// lane count are computed too, from whatever they hold.
    #[inline(always)]
    pub fn roots_and_normals(&mut self, len: usize, lanes: Lanes) {
        let len = len.min(CHUNK);
        match lanes {
            // SAFETY: `Four` comes from `Lanes::detect` only, which found
            // AVX.
            #[cfg(target_arch = "x86_64")]
            Lanes::Four => unsafe { self.four(len) },
            #[cfg(target_arch = "x86_64")]
            Lanes::Two => self.two(len),
            _ => self.one(len),
        }
    }

    /// One lane at a time.
    #[inline(always)]
    fn one(&mut self, len: usize) {
        for k in 0..len {
            let d = crate::geom::sqrt(self.d2[k]);
            self.d[k] = d;
            self.nx[k] = self.bx[k] / d;
            self.ny[k] = self.by[k] / d;
        }
    }

    /// Two lanes (SSE2).
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn two(&mut self, len: usize) {
        use core::arch::x86_64::{_mm_div_pd, _mm_loadu_pd, _mm_sqrt_pd, _mm_storeu_pd};
        let mut k = 0;
        while k < len {
            let r = k..k + 2;
            // SAFETY: SSE2 is part of the x86-64 baseline; every pointer is
            // to two values of a slice of length two.
            unsafe {
                let d = _mm_sqrt_pd(_mm_loadu_pd(self.d2[r.clone()].as_ptr()));
                _mm_storeu_pd(self.d[r.clone()].as_mut_ptr(), d);
                let nx = _mm_div_pd(_mm_loadu_pd(self.bx[r.clone()].as_ptr()), d);
                _mm_storeu_pd(self.nx[r.clone()].as_mut_ptr(), nx);
                let ny = _mm_div_pd(_mm_loadu_pd(self.by[r.clone()].as_ptr()), d);
                _mm_storeu_pd(self.ny[r].as_mut_ptr(), ny);
            }
            k += 2;
        }
    }

    /// Four lanes (AVX). The caller makes sure the processor has AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn four(&mut self, len: usize) {
        use core::arch::x86_64::{
            _mm256_div_pd, _mm256_loadu_pd, _mm256_sqrt_pd, _mm256_storeu_pd,
        };
        let mut k = 0;
        while k < len {
            let r = k..k + 4;
            // SAFETY: every pointer is to four values of a slice of length
            // four; AVX is enabled for this function.
            unsafe {
                let d = _mm256_sqrt_pd(_mm256_loadu_pd(self.d2[r.clone()].as_ptr()));
                _mm256_storeu_pd(self.d[r.clone()].as_mut_ptr(), d);
                let nx = _mm256_div_pd(_mm256_loadu_pd(self.bx[r.clone()].as_ptr()), d);
                _mm256_storeu_pd(self.nx[r.clone()].as_mut_ptr(), nx);
                let ny = _mm256_div_pd(_mm256_loadu_pd(self.by[r.clone()].as_ptr()), d);
                _mm256_storeu_pd(self.ny[r].as_mut_ptr(), ny);
            }
            k += 4;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::SplitMix64;

    /// Every width gives the bits of the scalar root and quotients, for
    /// every length of a chunk.
    #[test]
    fn every_width_gives_the_scalar_bits() {
        let mut rng = SplitMix64::new(5);
        let mut widths = [Lanes::One, Lanes::baseline(), Lanes::detect()].to_vec();
        widths.dedup();
        for len in 0..=CHUNK {
            let mut c = Columns::new();
            for k in 0..CHUNK {
                c.bx[k] = rng.uniform() - 0.5;
                c.by[k] = rng.uniform() - 0.5;
                c.d2[k] = c.bx[k] * c.bx[k] + c.by[k] * c.by[k];
            }
            for &w in &widths {
                let mut cw = Columns { ..c };
                cw.roots_and_normals(len, w);
                for k in 0..len {
                    let d = crate::geom::sqrt(c.d2[k]);
                    assert_eq!(cw.d[k].to_bits(), d.to_bits(), "{w:?} {len} {k}");
                    assert_eq!(cw.nx[k].to_bits(), (c.bx[k] / d).to_bits());
                    assert_eq!(cw.ny[k].to_bits(), (c.by[k] / d).to_bits());
                }
            }
        }
    }
}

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

/// How many roots and quotients the pair loop takes at once (and, at
/// [`Lanes::Four`], whether the step's per-disk sweeps use AVX).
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

/// The touching pairs of one chunk of the pair loop: the branch vectors
/// and squared distances in, the distances and normals out. Vectors stay
/// pairs of neighbouring values, as the loops around read and write them
/// (one 16-byte access each).
pub(crate) struct Columns {
    pub b: [[Real; 2]; CHUNK],
    pub d2: [Real; CHUNK],
    pub d: [Real; CHUNK],
    pub n: [[Real; 2]; CHUNK],
}

impl Columns {
    /// All zeros.
    pub const fn new() -> Columns {
        Columns {
            b: [[0.0; 2]; CHUNK],
            d2: [0.0; CHUNK],
            d: [0.0; CHUNK],
            n: [[0.0; 2]; CHUNK],
        }
    }

    /// `d = sqrt(d2)` and `n = b / d` for the first `len` entries
    /// (`len <= CHUNK`); entries up to the next multiple of the lane count
    /// are computed too, from whatever they hold.
    #[inline(always)]
    pub fn roots_and_normals(&mut self, len: usize, lanes: Lanes) {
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
        for k in 0..len.min(CHUNK) {
            let d = crate::geom::sqrt(self.d2[k]);
            self.d[k] = d;
            self.n[k] = [self.b[k][0] / d, self.b[k][1] / d];
        }
    }

    /// Two lanes (SSE2): two roots, then each normal in one division.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn two(&mut self, len: usize) {
        use core::arch::x86_64::{
            _mm_div_pd, _mm_loadu_pd, _mm_sqrt_pd, _mm_storeu_pd, _mm_unpackhi_pd, _mm_unpacklo_pd,
        };
        let mut k = 0;
        while k < len {
            // SAFETY: SSE2 is part of the x86-64 baseline; every pointer is
            // to two values of an array of two or a slice of length two.
            unsafe {
                let d = _mm_sqrt_pd(_mm_loadu_pd(self.d2[k..k + 2].as_ptr()));
                _mm_storeu_pd(self.d[k..k + 2].as_mut_ptr(), d);
                for (m, dd) in [(k, _mm_unpacklo_pd(d, d)), (k + 1, _mm_unpackhi_pd(d, d))] {
                    let n = _mm_div_pd(_mm_loadu_pd(self.b[m].as_ptr()), dd);
                    _mm_storeu_pd(self.n[m].as_mut_ptr(), n);
                }
            }
            k += 2;
        }
    }

    /// Four lanes (AVX): four roots, then two normals per division. The
    /// caller makes sure the processor has AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[inline]
    pub(crate) unsafe fn four(&mut self, len: usize) {
        use core::arch::x86_64::{
            _mm256_div_pd, _mm256_loadu_pd, _mm256_permute2f128_pd, _mm256_sqrt_pd,
            _mm256_storeu_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd,
        };
        let mut k = 0;
        while k < len {
            // SAFETY: every pointer is to four values of a slice of length
            // four (two pairs of neighbouring vectors); AVX is enabled for
            // this function.
            unsafe {
                let d = _mm256_sqrt_pd(_mm256_loadu_pd(self.d2[k..k + 4].as_ptr()));
                _mm256_storeu_pd(self.d[k..k + 4].as_mut_ptr(), d);
                // [d0 d0 d2 d2] and [d1 d1 d3 d3], then [d0 d0 d1 d1] and
                // [d2 d2 d3 d3].
                let (lo, hi) = (_mm256_unpacklo_pd(d, d), _mm256_unpackhi_pd(d, d));
                let d01 = _mm256_permute2f128_pd::<0x20>(lo, hi);
                let d23 = _mm256_permute2f128_pd::<0x31>(lo, hi);
                for (m, dd) in [(k, d01), (k + 2, d23)] {
                    let b = _mm256_loadu_pd(self.b[m..m + 2].as_flattened().as_ptr());
                    let n = _mm256_div_pd(b, dd);
                    _mm256_storeu_pd(self.n[m..m + 2].as_flattened_mut().as_mut_ptr(), n);
                }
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
                c.b[k] = [rng.uniform() - 0.5, rng.uniform() - 0.5];
                c.d2[k] = c.b[k][0] * c.b[k][0] + c.b[k][1] * c.b[k][1];
            }
            for &w in &widths {
                let mut cw = Columns { ..c };
                cw.roots_and_normals(len, w);
                for k in 0..len {
                    let d = crate::geom::sqrt(c.d2[k]);
                    assert_eq!(cw.d[k].to_bits(), d.to_bits(), "{w:?} {len} {k}");
                    assert_eq!(cw.n[k][0].to_bits(), (c.b[k][0] / d).to_bits());
                    assert_eq!(cw.n[k][1].to_bits(), (c.b[k][1] / d).to_bits());
                }
            }
        }
    }
}

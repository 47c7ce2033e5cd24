//! The sums over the listed pairs that the stress servos take every step:
//! `-sum b (x) f_j` over the pairs with a force, and the affine moduli over
//! those with a normal force ([`super::Scene::stress_and_moduli`]). With
//! AVX, four pairs at a time: their roots, divisions and products lane by
//! lane, then added to the sums pair by pair in list order, so the results
//! are the bits of the one-pair loop.

use crate::geom::{outer, shift_vec, sqrt, Mat2, Real, Shift, Vec2};
use crate::lanes::Lanes;

/// What the sums read: positions, the listed pairs with their shifts and
/// `[normal, tangential]` forces, the cell matrix, and the stiffnesses
/// `(kn, kt)` of the moduli.
#[derive(Clone, Copy)]
pub(crate) struct PairSums<'a> {
    pub x: &'a [Vec2],
    pub pairs: &'a [[u32; 2]],
    pub shifts: &'a [Shift],
    pub forces: &'a [[Real; 2]],
    pub h: Mat2,
    pub k: (Real, Real),
}

impl PairSums<'_> {
    /// The stress sum (when `STRESS`) and the two moduli sums (when
    /// `MODULI`), four pairs at a time with [`Lanes::Four`] (which
    /// [`Lanes::detect`] and `Scene::set_lanes` give only with AVX), one at
    /// a time otherwise.
    pub(crate) fn sums<const STRESS: bool, const MODULI: bool>(
        &self,
        lanes: Lanes,
    ) -> (Mat2, Real, Real) {
        let np = self
            .pairs
            .len()
            .min(self.shifts.len())
            .min(self.forces.len());
        #[cfg(target_arch = "x86_64")]
        if lanes == Lanes::Four {
            // SAFETY: the scene's `Lanes::Four` comes from `Lanes::detect`
            // (or `Scene::set_lanes`, which checks it), which found AVX.
            return unsafe { self.sums_avx::<STRESS, MODULI>(np) };
        }
        let _ = lanes;
        self.tail::<STRESS, MODULI>((Mat2::zeros(), 0.0, 0.0), 0..np)
    }

    /// The one-pair loop over `range`, continuing the sums it is given.
    #[inline(always)]
    fn tail<const STRESS: bool, const MODULI: bool>(
        &self,
        (mut s, mut c1, mut c2): (Mat2, Real, Real),
        range: core::ops::Range<usize>,
    ) -> (Mat2, Real, Real) {
        let (kn, kt) = self.k;
        for p in range {
            let f = self.forces[p];
            if f[0] == 0.0 && f[1] == 0.0 {
                continue;
            }
            let [i, j] = self.pairs[p];
            let b = self.x[j as usize] + shift_vec(&self.h, self.shifts[p]) - self.x[i as usize];
            if STRESS {
                let d = sqrt(b.norm_squared());
                let nrm = b / d;
                let fj = nrm * f[0] + Vec2::new(-nrm.y, nrm.x) * f[1];
                s -= outer(b, fj);
            }
            if MODULI && f[0] > 0.0 {
                let l2 = b.norm_squared();
                if l2 > 0.0 {
                    let cross = kt * b.x * b.x * b.y * b.y / l2;
                    c1 += kn * b.x * b.x * b.x * b.x / l2 + cross;
                    c2 += kn * b.y * b.y * b.y * b.y / l2 + cross;
                }
            }
        }
        (s, c1, c2)
    }

    /// [`PairSums::sums`] four pairs at a time. Each group's values sit in
    /// the lanes in the order of pairs 0, 2, 1, 3 (what the in-lane unpacks
    /// give), from which one more unpack and a swap of halves give each
    /// pair's terms, added in list order. A pair without a force, or a
    /// modulus term without a normal force or length, adds a zero instead
    /// of being skipped, which changes no sum: the sums start at +0 and a
    /// zero added or subtracted leaves any other value as it is.
    ///
    /// # Safety
    /// The processor has AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn sums_avx<const STRESS: bool, const MODULI: bool>(
        &self,
        np: usize,
    ) -> (Mat2, Real, Real) {
        use core::arch::x86_64::*;
        let n = self.x.len();
        let (pairs, shifts, forces) = (&self.pairs[..np], &self.shifts[..np], &self.forces[..np]);
        let h = self.h;
        let (kn, kt) = self.k;
        let groups = np / 4 * 4;
        // SAFETY: AVX is enabled here; every load below reads inside a
        // slice checked above (`p + 3 < np`, indices checked against `n`).
        unsafe {
            let (h00, h01) = (_mm256_set1_pd(h[(0, 0)]), _mm256_set1_pd(h[(0, 1)]));
            let (h10, h11) = (_mm256_set1_pd(h[(1, 0)]), _mm256_set1_pd(h[(1, 1)]));
            let (knv, ktv) = (_mm256_set1_pd(kn), _mm256_set1_pd(kt));
            let zero = _mm256_setzero_pd();
            let sign = _mm256_set1_pd(-0.0);
            // [s00 s01 s10 s11] and [c1 c2].
            let mut s4 = _mm256_setzero_pd();
            let mut c = _mm_setzero_pd();
            let xp = self.x.as_ptr() as *const Real;
            let mut p = 0;
            while p < groups {
                let q = &pairs[p..p + 4];
                assert!(
                    q.iter().all(|&[i, j]| (i as usize) < n && (j as usize) < n),
                    "a pair index beyond the disks"
                );
                let at = |k: u32| _mm_loadu_pd(xp.add(2 * k as usize));
                // [xi0 | xi1] and [xi2 | xi3], then each coordinate in the
                // lane order 0, 2, 1, 3.
                let xi01 = _mm256_set_m128d(at(q[1][0]), at(q[0][0]));
                let xi23 = _mm256_set_m128d(at(q[3][0]), at(q[2][0]));
                let xj01 = _mm256_set_m128d(at(q[1][1]), at(q[0][1]));
                let xj23 = _mm256_set_m128d(at(q[3][1]), at(q[2][1]));
                let (xix, xiy) = (
                    _mm256_unpacklo_pd(xi01, xi23),
                    _mm256_unpackhi_pd(xi01, xi23),
                );
                let (xjx, xjy) = (
                    _mm256_unpacklo_pd(xj01, xj23),
                    _mm256_unpackhi_pd(xj01, xj23),
                );
                // Shifts [n0 n1] of the four pairs, as n0 and n1 in the
                // lane order 0, 2, 1, 3.
                let sh = shifts.as_ptr().add(p) as *const __m128;
                let (sa, sb) = (
                    _mm_loadu_ps(sh as *const f32),
                    _mm_loadu_ps(sh.add(1) as *const f32),
                );
                let (lo, hi) = (_mm_unpacklo_ps(sa, sb), _mm_unpackhi_ps(sa, sb));
                let n0 = _mm256_cvtepi32_pd(_mm_castps_si128(_mm_shuffle_ps::<0x44>(lo, hi)));
                let n1 = _mm256_cvtepi32_pd(_mm_castps_si128(_mm_shuffle_ps::<0xee>(lo, hi)));
                // b = (x_j + h n) - x_i, as `shift_vec` and the loop.
                let svx = _mm256_add_pd(_mm256_mul_pd(h00, n0), _mm256_mul_pd(h01, n1));
                let svy = _mm256_add_pd(_mm256_mul_pd(h10, n0), _mm256_mul_pd(h11, n1));
                let bx = _mm256_sub_pd(_mm256_add_pd(xjx, svx), xix);
                let by = _mm256_sub_pd(_mm256_add_pd(xjy, svy), xiy);
                let fp = forces.as_ptr().add(p) as *const Real;
                let (f01, f23) = (_mm256_loadu_pd(fp), _mm256_loadu_pd(fp.add(4)));
                let (fnv, ftv) = (_mm256_unpacklo_pd(f01, f23), _mm256_unpackhi_pd(f01, f23));
                let l2 = _mm256_add_pd(_mm256_mul_pd(bx, bx), _mm256_mul_pd(by, by));
                if STRESS {
                    let any = _mm256_or_pd(
                        _mm256_cmp_pd::<_CMP_NEQ_UQ>(fnv, zero),
                        _mm256_cmp_pd::<_CMP_NEQ_UQ>(ftv, zero),
                    );
                    let d = _mm256_sqrt_pd(l2);
                    let (nx, ny) = (_mm256_div_pd(bx, d), _mm256_div_pd(by, d));
                    let fx = _mm256_add_pd(
                        _mm256_mul_pd(nx, fnv),
                        _mm256_mul_pd(_mm256_xor_pd(ny, sign), ftv),
                    );
                    let fy = _mm256_add_pd(_mm256_mul_pd(ny, fnv), _mm256_mul_pd(nx, ftv));
                    let t00 = _mm256_and_pd(any, _mm256_mul_pd(bx, fx));
                    let t01 = _mm256_and_pd(any, _mm256_mul_pd(bx, fy));
                    let t10 = _mm256_and_pd(any, _mm256_mul_pd(by, fx));
                    let t11 = _mm256_and_pd(any, _mm256_mul_pd(by, fy));
                    // [t00 t01 t00 t01] of pairs (0, 1) and (2, 3).
                    let (ra, rb) = (_mm256_unpacklo_pd(t00, t01), _mm256_unpackhi_pd(t00, t01));
                    let (rc, rd) = (_mm256_unpacklo_pd(t10, t11), _mm256_unpackhi_pd(t10, t11));
                    s4 = _mm256_sub_pd(s4, _mm256_permute2f128_pd::<0x20>(ra, rc));
                    s4 = _mm256_sub_pd(s4, _mm256_permute2f128_pd::<0x31>(ra, rc));
                    s4 = _mm256_sub_pd(s4, _mm256_permute2f128_pd::<0x20>(rb, rd));
                    s4 = _mm256_sub_pd(s4, _mm256_permute2f128_pd::<0x31>(rb, rd));
                }
                if MODULI {
                    let keep = _mm256_and_pd(
                        _mm256_cmp_pd::<_CMP_GT_OQ>(fnv, zero),
                        _mm256_cmp_pd::<_CMP_GT_OQ>(l2, zero),
                    );
                    // kt bx bx by by / l2, kn bx bx bx bx / l2 + cross, ...
                    // in the loop's order of operations.
                    let m = |a: __m256d, b: __m256d, k: __m256d| {
                        let t = _mm256_mul_pd(_mm256_mul_pd(k, a), a);
                        _mm256_mul_pd(_mm256_mul_pd(t, b), b)
                    };
                    let cross = _mm256_div_pd(m(bx, by, ktv), l2);
                    let m1 = _mm256_add_pd(_mm256_div_pd(m(bx, bx, knv), l2), cross);
                    let m2 = _mm256_add_pd(_mm256_div_pd(m(by, by, knv), l2), cross);
                    let (m1, m2) = (_mm256_and_pd(keep, m1), _mm256_and_pd(keep, m2));
                    // [m1 m2] of pairs 0, 1 and of 2, 3.
                    let (ma, mb) = (_mm256_unpacklo_pd(m1, m2), _mm256_unpackhi_pd(m1, m2));
                    c = _mm_add_pd(c, _mm256_castpd256_pd128(ma));
                    c = _mm_add_pd(c, _mm256_extractf128_pd::<1>(ma));
                    c = _mm_add_pd(c, _mm256_castpd256_pd128(mb));
                    c = _mm_add_pd(c, _mm256_extractf128_pd::<1>(mb));
                }
                p += 4;
            }
            let mut sl = [0.0; 4];
            _mm256_storeu_pd(sl.as_mut_ptr(), s4);
            let mut cl = [0.0; 2];
            _mm_storeu_pd(cl.as_mut_ptr(), c);
            let s = Mat2::new(sl[0], sl[1], sl[2], sl[3]);
            self.tail::<STRESS, MODULI>((s, cl[0], cl[1]), groups..np)
        }
    }
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use crate::protocol::SplitMix64;
    use alloc::vec::Vec;

    /// Disks and a pair list with their forces.
    struct Lists {
        x: Vec<Vec2>,
        pairs: Vec<[u32; 2]>,
        shifts: Vec<Shift>,
        forces: Vec<[Real; 2]>,
    }

    impl Lists {
        fn sums(&self, h: Mat2, k: (Real, Real)) -> PairSums<'_> {
            PairSums {
                x: &self.x,
                pairs: &self.pairs,
                shifts: &self.shifts,
                forces: &self.forces,
                h,
                k,
            }
        }
    }

    /// Random disks in a 13 x 9 cell and `np` random pairs with shifts in
    /// -1..=1; the forces are zero for a quarter of the pairs, and only
    /// normal, only tangential, negative normal or `-0` (with a `+0` or `-0`
    /// tangential force) for others. `twin`
    /// puts one pair's disks on the same point with that force.
    fn lists(np: usize, twin: Option<[Real; 2]>) -> Lists {
        let mut r = SplitMix64::new(np as u64 + 11);
        let mut u = move || r.uniform();
        let n = 60i32;
        let mut x: Vec<Vec2> = (0..n).map(|_| Vec2::new(13.0 * u(), 9.0 * u())).collect();
        let (mut pairs, mut shifts, mut forces) = (Vec::new(), Vec::new(), Vec::new());
        let pick = |v: Real, k: i32| ((v * k as Real) as i32).min(k - 1);
        for _ in 0..np {
            let i = pick(u(), n - 1);
            let j = i + 1 + pick(u(), n - 1 - i);
            pairs.push([i as u32, j as u32]);
            shifts.push([pick(u(), 3) - 1, pick(u(), 3) - 1]);
            forces.push(match pick(u(), 8) {
                0 | 1 => [0.0, 0.0],
                2 => [0.0, u() - 0.5],
                3 => [u(), 0.0],
                4 => [-u(), u() - 0.5],
                5 => [-0.0, if u() < 0.5 { 0.0 } else { -0.0 }],
                _ => [u() * 3.0, u() - 0.5],
            });
        }
        if let Some(f) = twin {
            (pairs[5], shifts[5], forces[5]) = ([3, 4], [0, 0], f);
            x[4] = x[3];
        }
        Lists {
            x,
            pairs,
            shifts,
            forces,
        }
    }

    fn bits((s, c1, c2): (Mat2, Real, Real)) -> [u64; 6] {
        [s[(0, 0)], s[(0, 1)], s[(1, 0)], s[(1, 1)], c1, c2].map(Real::to_bits)
    }

    #[test]
    fn four_pairs_at_a_time_give_the_one_pair_loop_bits() {
        if crate::lanes::Lanes::detect() != crate::lanes::Lanes::Four {
            return;
        }
        for np in [0, 1, 3, 4, 7, 64, 101, 402] {
            let l = lists(np, None);
            // A sheared cell, so that the shifts' terms are not zero.
            let sums = l.sums(Mat2::new(13.0, 2.5, 0.0, 9.0), (1e5, 5e4));
            let one = sums.sums::<true, true>(Lanes::Two);
            assert_eq!(
                bits(sums.sums::<true, true>(Lanes::Four)),
                bits(one),
                "{np} pairs"
            );
            assert_eq!(
                bits(sums.sums::<true, false>(Lanes::Four)),
                bits(sums.sums::<true, false>(Lanes::Two))
            );
            assert_eq!(
                bits(sums.sums::<false, true>(Lanes::Four)),
                bits(sums.sums::<false, true>(Lanes::Two))
            );
            // The sums are not trivially zero: a pair of each kind counts.
            if np >= 64 {
                assert!(one.0.norm() > 0.0 && one.1 > 0.0 && one.2 > 0.0);
            }
        }
    }

    /// Both results NaN in the same components, and the other bits equal.
    fn same_or_both_nan(a: (Mat2, Real, Real), b: (Mat2, Real, Real)) -> bool {
        let (x, y) = (bits(a), bits(b));
        let nan = |v: u64| Real::from_bits(v).is_nan();
        x.iter()
            .zip(&y)
            .all(|(p, q)| p == q || (nan(*p) && nan(*q)))
    }

    #[test]
    fn non_finite_forces_and_positions_give_what_the_one_pair_loop_gives() {
        if crate::lanes::Lanes::detect() != crate::lanes::Lanes::Four {
            return;
        }
        // A NaN or an infinite force counts as a force in both (its pair is
        // not skipped); a disk at a NaN position whose pairs carry no force
        // is skipped in both, inside a group of four and in the tail.
        let cases: [(usize, [Real; 2]); 5] = [
            (2, [Real::NAN, 0.0]),
            (9, [0.0, Real::NAN]),
            (17, [Real::INFINITY, 0.0]),
            (22, [0.0, Real::NEG_INFINITY]),
            (40, [Real::NAN, Real::NAN]),
        ];
        for (k, f) in cases {
            let mut l = lists(42, None);
            l.forces[k] = f;
            let sums = l.sums(Mat2::new(13.0, 2.5, 0.0, 9.0), (1e5, 5e4));
            let (one, four) = (
                sums.sums::<true, true>(Lanes::Two),
                sums.sums::<true, true>(Lanes::Four),
            );
            assert!(same_or_both_nan(one, four), "force {f:?} at {k}");
            assert!(one.0.iter().any(|v| !v.is_finite()), "force {f:?} counted");
        }
        let mut l = lists(42, None);
        let far = 10u32;
        l.x[far as usize] = Vec2::new(Real::NAN, 1.0);
        for (p, pair) in l.pairs.iter().enumerate() {
            if pair.contains(&far) {
                l.forces[p] = [0.0, 0.0];
            }
        }
        // The disk is in at least one pair of a group and, with the last
        // pairs pointed at it, in the tail too.
        (l.pairs[1], l.forces[1]) = ([far, 30], [0.0, 0.0]);
        (l.pairs[41], l.forces[41]) = ([far, 31], [0.0, 0.0]);
        let sums = l.sums(Mat2::new(13.0, 2.5, 0.0, 9.0), (1e5, 5e4));
        let one = sums.sums::<true, true>(Lanes::Two);
        assert_eq!(bits(sums.sums::<true, true>(Lanes::Four)), bits(one));
        assert!(one.0.iter().all(|v| v.is_finite()) && one.1.is_finite());
    }

    #[test]
    fn a_pair_on_one_point_gives_nan_with_a_force_and_nothing_without() {
        if crate::lanes::Lanes::detect() != crate::lanes::Lanes::Four {
            return;
        }
        for f in [[1.0, 0.2], [0.0, 0.0]] {
            let l = lists(41, Some(f));
            let sums = l.sums(Mat2::new(13.0, 0.0, 0.0, 9.0), (1e5, 1e5));
            let one = sums.sums::<true, true>(Lanes::Two);
            let four = sums.sums::<true, true>(Lanes::Four);
            // The moduli skip a pair without length, and every sum skips a
            // pair without force.
            assert_eq!(bits(four)[4..], bits(one)[4..]);
            if f[0] == 0.0 {
                assert_eq!(bits(four), bits(one));
                assert!(four.0.iter().all(|v| v.is_finite()));
            } else {
                // The stress divides by the zero length.
                assert!(one.0.iter().chain(four.0.iter()).all(|v| v.is_nan()));
            }
        }
    }
}

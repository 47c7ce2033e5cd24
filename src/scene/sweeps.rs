//! The per-disk loops of most steps, two disks at a time: the drift in a
//! still cell without a rebuild, and the kick without damping, gravity, old
//! accelerations or statistics; with AVX also the kick with statistics and
//! the kick with local damping (and gravity). With AVX (where
//! [`crate::lanes::Lanes::detect`] found it) they are written in its
//! intrinsics, two disks per 256-bit operation (a disk's velocity, position
//! or force is two neighbouring reals); elsewhere as two-disk loops of
//! plain Rust, which the compiler packs into SSE2 operations. Every lane is
//! the same IEEE operation as the one-disk loop's, so the results are the
//! same bits. The plain-Rust bodies are macros or `#[inline(always)]`
//! functions, not closures: a closure would not be compiled for AVX (the
//! AVX loops' two closures only compute pointers).

use super::Dynamic;
use crate::geom::{Real, Vec2};

/// What a kick returns: the largest `|v|^2` and `|f / m|^2` over the disks
/// (NaNs skipped), and a probe that is 0 when every new velocity and spin
/// is finite and NaN otherwise.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct KickBounds {
    pub v2_max: Real,
    pub a2_max: Real,
    pub probe: Real,
}

/// `x` where it is above `m`, otherwise `m`: a running maximum as a
/// select (one instruction; a NaN `x` never wins, and fails the probe).
#[inline(always)]
pub(crate) fn select_max(m: Real, x: Real) -> Real {
    if x > m {
        x
    } else {
        m
    }
}

/// The largest of a lane's running maxima (which start at 0).
#[inline(always)]
pub(crate) fn top<const L: usize>(m: [Real; L]) -> Real {
    m.iter().fold(0.0, |a, &b| select_max(a, b))
}

/// `x - x`: 0 for a finite `x`, NaN for an infinite or NaN one. Summed over
/// values it stays exactly 0 in any order unless one is not finite.
#[inline(always)]
#[allow(clippy::eq_op)]
pub(crate) fn finite_probe(x: Real) -> Real {
    x - x
}

/// The plain kick of disks `0..v.len()`: `v += f (c im)`, `w += t (c ii)`.
/// Every slice is at least as long as `v`.
pub(crate) fn plain_kick(
    f: &[Vec2],
    t: &[Real],
    v: &mut [Vec2],
    w: &mut [Real],
    (im, ii): (&[Real], &[Real]),
    c: Real,
    wide: bool,
) -> KickBounds {
    #[cfg(target_arch = "x86_64")]
    if wide {
        // SAFETY: `wide` is set only for `Lanes::Four`, which comes from
        // `Lanes::detect` finding AVX (directly, or through
        // `Scene::set_lanes`, which checks it).
        return unsafe {
            kick_avx::<false>(
                f,
                t,
                v,
                w,
                (im, ii),
                (&[], &[]),
                &mut [],
                c,
                &mut KineticSums::default(),
            )
        };
    }
    let _ = wide;
    plain_kick_body(f, t, v, w, (im, ii), c)
}

/// `[a0, a0, a1, a1]` of `[a0, a1]`: one value per disk spread over its
/// two vector components.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub(crate) unsafe fn spread(a: core::arch::x86_64::__m128d) -> core::arch::x86_64::__m256d {
    use core::arch::x86_64::{_mm256_set_m128d, _mm_unpackhi_pd, _mm_unpacklo_pd};
    // SAFETY: AVX is enabled here (before Rust 1.87 these calls need the block;
    // after, it is redundant).
    #[allow(unused_unsafe)]
    unsafe {
        _mm256_set_m128d(_mm_unpackhi_pd(a, a), _mm_unpacklo_pd(a, a))
    }
}

/// The four lanes of `a`.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn lanes4(a: core::arch::x86_64::__m256d) -> [Real; 4] {
    let mut l = [0.0; 4];
    // SAFETY: a store to a local array of four reals; AVX is enabled.
    unsafe { core::arch::x86_64::_mm256_storeu_pd(l.as_mut_ptr(), a) };
    l
}

/// A finiteness probe kept in a four-lane and a two-lane accumulator (the
/// disks' vectors and their scalars), summed.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
pub(crate) unsafe fn probe_sum(
    p4: core::arch::x86_64::__m256d,
    p2: core::arch::x86_64::__m128d,
) -> Real {
    use core::arch::x86_64::{_mm256_add_pd, _mm256_set_m128d, _mm_setzero_pd};
    // SAFETY: AVX is enabled here, as in the caller.
    unsafe { lanes4(_mm256_add_pd(p4, _mm256_set_m128d(_mm_setzero_pd(), p2))) }
        .iter()
        .sum()
}

/// Two sets of kick bounds as one (maxima as selects, probes summed).
pub(crate) fn merge(a: KickBounds, b: KickBounds) -> KickBounds {
    KickBounds {
        v2_max: select_max(a.v2_max, b.v2_max),
        a2_max: select_max(a.a2_max, b.a2_max),
        probe: a.probe + b.probe,
    }
}

/// `[x0, x1]` of `[x0, x0, x1, x1]`: one value per disk of a value spread
/// over the disk's two vector components.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn one_each(a: core::arch::x86_64::__m256d) -> core::arch::x86_64::__m128d {
    use core::arch::x86_64::{_mm256_castpd256_pd128, _mm256_extractf128_pd, _mm_unpacklo_pd};
    // SAFETY: as in `spread`.
    #[allow(unused_unsafe)]
    unsafe {
        _mm_unpacklo_pd(_mm256_castpd256_pd128(a), _mm256_extractf128_pd::<1>(a))
    }
}

/// The kick of two disks at a time in AVX, shared by every AVX kick: the
/// lanes' running maxima of `|v|^2` and `|f / m|^2` and their finiteness
/// probes, taken in as the disks are kicked.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(crate) struct KickLanes {
    v2m: core::arch::x86_64::__m256d,
    a2m: core::arch::x86_64::__m256d,
    pv: core::arch::x86_64::__m256d,
    pw: core::arch::x86_64::__m128d,
}

#[cfg(target_arch = "x86_64")]
impl KickLanes {
    /// Maxima and probes at 0.
    ///
    /// # Safety
    /// The processor has AVX.
    #[target_feature(enable = "avx")]
    #[inline]
    pub(crate) unsafe fn new() -> KickLanes {
        use core::arch::x86_64::{_mm256_setzero_pd, _mm_setzero_pd};
        // SAFETY: as in `spread`.
        #[allow(unused_unsafe)]
        unsafe {
            KickLanes {
                v2m: _mm256_setzero_pd(),
                a2m: _mm256_setzero_pd(),
                pv: _mm256_setzero_pd(),
                pw: _mm_setzero_pd(),
            }
        }
    }

    /// Two disks kicked: `v = vd + f (c im)`, `w = wd + t (c ii)` (`c` in
    /// both lanes of `c2`), their `|v|^2` and `|f / m|^2` taken into the
    /// maxima and `v`, `w` into the probes. Returns `v`, `w` and
    /// `[|v0|^2 |v0|^2 |v1|^2 |v1|^2]`.
    ///
    /// # Safety
    /// The processor has AVX.
    #[target_feature(enable = "avx")]
    #[inline]
    #[allow(clippy::too_many_arguments)]
    pub(crate) unsafe fn kick(
        &mut self,
        (vd, wd): (core::arch::x86_64::__m256d, core::arch::x86_64::__m128d),
        (f, t): (core::arch::x86_64::__m256d, core::arch::x86_64::__m128d),
        (imv, iiv): (core::arch::x86_64::__m128d, core::arch::x86_64::__m128d),
        c2: core::arch::x86_64::__m128d,
    ) -> (
        core::arch::x86_64::__m256d,
        core::arch::x86_64::__m128d,
        core::arch::x86_64::__m256d,
    ) {
        use core::arch::x86_64::*;
        // SAFETY: as in `spread`.
        #[allow(unused_unsafe)]
        unsafe {
            let vn = _mm256_add_pd(vd, _mm256_mul_pd(f, spread(_mm_mul_pd(c2, imv))));
            let wn = _mm_add_pd(wd, _mm_mul_pd(t, _mm_mul_pd(c2, iiv)));
            // [|v0|^2 |v0|^2 |v1|^2 |v1|^2], each x^2 + y^2.
            let v2 = _mm256_hadd_pd(_mm256_mul_pd(vn, vn), _mm256_mul_pd(vn, vn));
            let im2 = spread(imv);
            let f2 = _mm256_hadd_pd(_mm256_mul_pd(f, f), _mm256_mul_pd(f, f));
            let a2 = _mm256_mul_pd(_mm256_mul_pd(f2, im2), im2);
            // `max(x, m)` is `x > m ? x : m`, the scalar select.
            self.v2m = _mm256_max_pd(v2, self.v2m);
            self.a2m = _mm256_max_pd(a2, self.a2m);
            self.pv = _mm256_add_pd(self.pv, _mm256_sub_pd(vn, vn));
            self.pw = _mm_add_pd(self.pw, _mm_sub_pd(wn, wn));
            (vn, wn, v2)
        }
    }

    /// The kick's bounds over the lanes.
    ///
    /// # Safety
    /// The processor has AVX.
    #[target_feature(enable = "avx")]
    #[inline]
    pub(crate) unsafe fn bounds(self) -> KickBounds {
        // SAFETY: AVX is enabled here, as in the caller.
        unsafe {
            KickBounds {
                v2_max: top(lanes4(self.v2m)),
                a2_max: top(lanes4(self.a2m)),
                probe: probe_sum(self.pv, self.pw),
            }
        }
    }
}

/// Two disks' squared forces `f.x^2 + f.y^2 + 0`, as the one-disk loop
/// writes them for the unbalanced force.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn squared_forces(f: core::arch::x86_64::__m256d) -> core::arch::x86_64::__m128d {
    use core::arch::x86_64::*;
    // SAFETY: as in `spread`.
    #[allow(unused_unsafe)]
    unsafe {
        let f2 = _mm256_hadd_pd(_mm256_mul_pd(f, f), _mm256_mul_pd(f, f));
        _mm_add_pd(one_each(f2), _mm_setzero_pd())
    }
}

/// The sums of a kick with statistics: the kinetic energies, added disk by
/// disk in disk order (as the one-disk loop adds them, so the same bits).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct KineticSums {
    pub translational: Real,
    pub rotational: Real,
}

impl KineticSums {
    /// Adds two disks' energies `(m / 2) |v|^2` and `((I / 2) w) w`, the
    /// first disk's before the second's (`v2` as [`KickLanes::kick`]
    /// returns it).
    ///
    /// # Safety
    /// The processor has AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[inline]
    unsafe fn add_two(
        &mut self,
        (mass, inertia): (core::arch::x86_64::__m128d, core::arch::x86_64::__m128d),
        v2: core::arch::x86_64::__m256d,
        w: core::arch::x86_64::__m128d,
    ) {
        use core::arch::x86_64::*;
        // SAFETY: as in `spread`.
        #[allow(unused_unsafe)]
        unsafe {
            let half = _mm_set1_pd(0.5);
            let et = _mm_mul_pd(_mm_mul_pd(half, mass), one_each(v2));
            let er = _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(half, inertia), w), w);
            self.translational += _mm_cvtsd_f64(et);
            self.translational += _mm_cvtsd_f64(_mm_unpackhi_pd(et, et));
            self.rotational += _mm_cvtsd_f64(er);
            self.rotational += _mm_cvtsd_f64(_mm_unpackhi_pd(er, er));
        }
    }
}

/// [`plain_kick`] with AVX, two disks per 256-bit operation (a disk's
/// velocity is two neighbouring reals), the spins two per 128-bit one, the
/// operations of [`plain_kick_body`] lane by lane; with `STATS` it also
/// writes each disk's squared force into `mag2` and adds its kinetic
/// energies to `ke` in disk order (`mass`, `inertia` and `mag2` are read
/// only then). Every slice used is at least as long as `v`.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn kick_avx<const STATS: bool>(
    f: &[Vec2],
    t: &[Real],
    v: &mut [Vec2],
    w: &mut [Real],
    (im, ii): (&[Real], &[Real]),
    (mass, inertia): (&[Real], &[Real]),
    mag2: &mut [Real],
    c: Real,
    ke: &mut KineticSums,
) -> KickBounds {
    use core::arch::x86_64::*;
    let n = v.len();
    let (f, t, w, im, ii) = (&f[..n], &t[..n], &mut w[..n], &im[..n], &ii[..n]);
    let (mass, inertia, mag2) = if STATS {
        (&mass[..n], &inertia[..n], &mut mag2[..n])
    } else {
        (mass, inertia, mag2)
    };
    let even = n & !1;
    // SAFETY: AVX is enabled here.
    let mut lanes = unsafe { KickLanes::new() };
    let cv = _mm_set1_pd(c);
    let mut k = 0;
    while k < even {
        // SAFETY: `k + 1 < n` and every slice used has `n` entries (a
        // `Vec2` is two reals); AVX is enabled for this function.
        unsafe {
            let vp = v.as_mut_ptr().add(k) as *mut Real;
            let wp = w.as_mut_ptr().add(k);
            let fv = _mm256_loadu_pd(f.as_ptr().add(k) as *const Real);
            let (vn, wn, v2) = lanes.kick(
                (_mm256_loadu_pd(vp), _mm_loadu_pd(wp)),
                (fv, _mm_loadu_pd(t.as_ptr().add(k))),
                (
                    _mm_loadu_pd(im.as_ptr().add(k)),
                    _mm_loadu_pd(ii.as_ptr().add(k)),
                ),
                cv,
            );
            _mm256_storeu_pd(vp, vn);
            _mm_storeu_pd(wp, wn);
            if STATS {
                _mm_storeu_pd(mag2.as_mut_ptr().add(k), squared_forces(fv));
                let m = (
                    _mm_loadu_pd(mass.as_ptr().add(k)),
                    _mm_loadu_pd(inertia.as_ptr().add(k)),
                );
                ke.add_two(m, v2, wn);
            }
        }
        k += 2;
    }
    // SAFETY: AVX is enabled here.
    let mut b = unsafe { lanes.bounds() };
    // The last disk of an odd count, as the one-disk loop takes it.
    for k in even..n {
        let fk = f[k];
        if STATS {
            mag2[k] = fk.x * fk.x + fk.y * fk.y + 0.0;
        }
        let vk = v[k] + fk * (c * im[k]);
        let wk = w[k] + t[k] * (c * ii[k]);
        v[k] = vk;
        w[k] = wk;
        let v2 = vk.x * vk.x + vk.y * vk.y;
        if STATS {
            ke.translational += 0.5 * mass[k] * v2;
            ke.rotational += 0.5 * inertia[k] * wk * wk;
        }
        let a2 = (fk.x * fk.x + fk.y * fk.y) * im[k] * im[k];
        b.v2_max = select_max(b.v2_max, v2);
        b.a2_max = select_max(b.a2_max, a2);
        b.probe += finite_probe(vk.x) + finite_probe(vk.y) + finite_probe(wk);
    }
    b
}

/// The arrays and weights of a kick with local damping (see
/// [`local_kick_avx`]).
pub(crate) struct LocalKick<'a> {
    /// Forces and torques, damped in place.
    pub f: &'a mut [Vec2],
    pub t: &'a mut [Real],
    /// Drift velocities and spins, kicked in place.
    pub v: &'a mut [Vec2],
    pub w: &'a mut [Real],
    pub im: &'a [Real],
    pub ii: &'a [Real],
    pub mass: &'a [Real],
    pub inertia: &'a [Real],
    /// The drift's kept accelerations (times dt), read with `ACC`.
    pub acc: &'a [Vec2],
    pub acc_w: &'a [Real],
    /// Squared undamped forces, written with `STATS`.
    pub mag2: &'a mut [Real],
    /// Gravity (length / time^2), added to every force as `g m`.
    pub g: Vec2,
    /// Local damping coefficient (above 0).
    pub local: Real,
    /// The integrator's weights of the old acceleration in the evaluation
    /// velocity and in the kick, and its new-force weight times dt.
    pub eval: Real,
    pub kick_old: Real,
    pub kick: Real,
}

/// `f` damped locally against the motion `v`, lane by lane as
/// [`crate::integrate::Damping::apply`] without viscous damping: `f -
/// (local |f|)` where `v > 0`, `f - (-(local |f|))` where `v < 0` or NaN,
/// `f` where `v == 0`.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn local_damped(
    f: core::arch::x86_64::__m256d,
    v: core::arch::x86_64::__m256d,
    local: core::arch::x86_64::__m256d,
) -> core::arch::x86_64::__m256d {
    use core::arch::x86_64::*;
    // SAFETY: as in `spread`.
    #[allow(unused_unsafe)]
    unsafe {
        let zero = _mm256_setzero_pd();
        let sign = _mm256_set1_pd(-0.0);
        let d = _mm256_mul_pd(local, _mm256_andnot_pd(sign, f));
        let signed = _mm256_blendv_pd(
            _mm256_xor_pd(d, sign),
            d,
            _mm256_cmp_pd::<_CMP_GT_OQ>(v, zero),
        );
        _mm256_blendv_pd(
            f,
            _mm256_sub_pd(f, signed),
            _mm256_cmp_pd::<_CMP_NEQ_UQ>(v, zero),
        )
    }
}

/// [`local_damped`] for two lanes (the spins of two disks), in the low
/// half of a 256-bit operation whose high half is zero (a zero motion,
/// which leaves its zero force as it is).
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
unsafe fn local_damped2(
    f: core::arch::x86_64::__m128d,
    v: core::arch::x86_64::__m128d,
    local: core::arch::x86_64::__m256d,
) -> core::arch::x86_64::__m128d {
    use core::arch::x86_64::{_mm256_castpd256_pd128, _mm256_zextpd128_pd256};
    // SAFETY: as in `spread`.
    #[allow(unused_unsafe)]
    unsafe {
        _mm256_castpd256_pd128(local_damped(
            _mm256_zextpd128_pd256(f),
            _mm256_zextpd128_pd256(v),
            local,
        ))
    }
}

/// The kick with local (PFC) damping, gravity and no viscous damping or
/// other forces, two disks at a time, with the operations of the one-disk
/// loop of the step lane by lane: the evaluation velocity `v + a eval`
/// (with `ACC`), each force and torque component damped against it and
/// written back, `v += a kick_old + f (kick im)`, bounds and, with
/// `STATS`, the squared undamped forces and the kinetic energies summed in
/// disk order. Every slice is at least as long as `v`.
///
/// `(acc, stats)` pick the compiled variant (`ACC`, `STATS`).
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
pub(crate) unsafe fn local_kick_avx(
    k: LocalKick,
    ke: &mut KineticSums,
    (acc, stats): (bool, bool),
) -> KickBounds {
    // SAFETY: AVX is enabled here, as in the caller.
    unsafe {
        match (acc, stats) {
            (true, true) => local_kick_four::<true, true>(k, ke),
            (true, false) => local_kick_four::<true, false>(k, ke),
            (false, true) => local_kick_four::<false, true>(k, ke),
            (false, false) => local_kick_four::<false, false>(k, ke),
        }
    }
}

/// [`local_kick_avx`] for one pair of flags.
///
/// # Safety
/// The processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn local_kick_four<const ACC: bool, const STATS: bool>(
    k: LocalKick,
    ke: &mut KineticSums,
) -> KickBounds {
    use core::arch::x86_64::*;
    let n = k.v.len();
    let (f, t, v, w) = (&mut k.f[..n], &mut k.t[..n], k.v, &mut k.w[..n]);
    let (im, ii, mass, inertia) = (&k.im[..n], &k.ii[..n], &k.mass[..n], &k.inertia[..n]);
    let (acc, acc_w) = if ACC {
        (&k.acc[..n], &k.acc_w[..n])
    } else {
        (k.acc, k.acc_w)
    };
    let mag2 = if STATS { &mut k.mag2[..n] } else { k.mag2 };
    let even = n & !1;
    // SAFETY: AVX is enabled here.
    let mut lanes = unsafe { KickLanes::new() };
    let cv = _mm_set1_pd(k.kick);
    let (eval4, old4) = (_mm256_set1_pd(k.eval), _mm256_set1_pd(k.kick_old));
    let local4 = _mm256_set1_pd(k.local);
    // [gx gy gx gy], times each disk's mass.
    let g4 = _mm256_set_pd(k.g.y, k.g.x, k.g.y, k.g.x);
    let mut q = 0;
    while q < even {
        // SAFETY: `q + 1 < n` and every slice used has `n` entries (a
        // `Vec2` is two reals); AVX is enabled for this function.
        unsafe {
            let fp = f.as_mut_ptr().add(q) as *mut Real;
            let vp = v.as_mut_ptr().add(q) as *mut Real;
            let tp = t.as_mut_ptr().add(q);
            let wp = w.as_mut_ptr().add(q);
            let mv = _mm_loadu_pd(mass.as_ptr().add(q));
            let f0 = _mm256_add_pd(_mm256_loadu_pd(fp), _mm256_mul_pd(g4, spread(mv)));
            let t0 = _mm_loadu_pd(tp);
            if STATS {
                _mm_storeu_pd(mag2.as_mut_ptr().add(q), squared_forces(f0));
            }
            let (mut vd, mut wd) = (_mm256_loadu_pd(vp), _mm_loadu_pd(wp));
            let (mut ve, mut we) = (vd, wd);
            if ACC {
                let a = _mm256_loadu_pd(acc.as_ptr().add(q) as *const Real);
                let aw = _mm_loadu_pd(acc_w.as_ptr().add(q));
                ve = _mm256_add_pd(ve, _mm256_mul_pd(a, eval4));
                we = _mm_add_pd(we, _mm_mul_pd(aw, _mm256_castpd256_pd128(eval4)));
                vd = _mm256_add_pd(vd, _mm256_mul_pd(a, old4));
                wd = _mm_add_pd(wd, _mm_mul_pd(aw, _mm256_castpd256_pd128(old4)));
            }
            let fd = local_damped(f0, ve, local4);
            let td = local_damped2(t0, we, local4);
            _mm256_storeu_pd(fp, fd);
            _mm_storeu_pd(tp, td);
            let (vn, wn, v2) = lanes.kick(
                (vd, wd),
                (fd, td),
                (
                    _mm_loadu_pd(im.as_ptr().add(q)),
                    _mm_loadu_pd(ii.as_ptr().add(q)),
                ),
                cv,
            );
            _mm256_storeu_pd(vp, vn);
            _mm_storeu_pd(wp, wn);
            if STATS {
                ke.add_two((mv, _mm_loadu_pd(inertia.as_ptr().add(q))), v2, wn);
            }
        }
        q += 2;
    }
    // SAFETY: AVX is enabled here.
    let mut b = unsafe { lanes.bounds() };
    // The last disk of an odd count, as the one-disk loop takes it.
    let damp = crate::integrate::Damping {
        local: k.local,
        viscous: 0.0,
    };
    for q in even..n {
        let fq = f[q] + k.g * mass[q];
        if STATS {
            mag2[q] = fq.x * fq.x + fq.y * fq.y + 0.0;
        }
        let (mut vd, mut wd) = (v[q], w[q]);
        let (mut ve, mut we) = (vd, wd);
        if ACC {
            ve += acc[q] * k.eval;
            we += acc_w[q] * k.eval;
            vd += acc[q] * k.kick_old;
            wd += acc_w[q] * k.kick_old;
        }
        let fd = Vec2::new(
            damp.apply(fq.x, ve.x, mass[q]),
            damp.apply(fq.y, ve.y, mass[q]),
        );
        let td = damp.apply(t[q], we, inertia[q]);
        f[q] = fd;
        t[q] = td;
        let vq = vd + fd * (k.kick * im[q]);
        let wq = wd + td * (k.kick * ii[q]);
        v[q] = vq;
        w[q] = wq;
        let v2 = vq.x * vq.x + vq.y * vq.y;
        if STATS {
            ke.translational += 0.5 * mass[q] * v2;
            ke.rotational += 0.5 * inertia[q] * wq * wq;
        }
        let a2 = (fd.x * fd.x + fd.y * fd.y) * im[q] * im[q];
        b.v2_max = select_max(b.v2_max, v2);
        b.a2_max = select_max(b.a2_max, a2);
        b.probe += finite_probe(vq.x) + finite_probe(vq.y) + finite_probe(wq);
    }
    b
}

#[inline(always)]
fn plain_kick_body(
    f: &[Vec2],
    t: &[Real],
    v: &mut [Vec2],
    w: &mut [Real],
    (im, ii): (&[Real], &[Real]),
    c: Real,
) -> KickBounds {
    let n = v.len();
    let (f, t, w, im, ii) = (&f[..n], &t[..n], &mut w[..n], &im[..n], &ii[..n]);
    // One accumulator per lane; the maxima and the probe do not depend on
    // the order they are taken in.
    let mut v2m = [0.0; 2];
    let mut a2m = [0.0; 2];
    let mut probe = [0.0; 2];
    macro_rules! one {
        ($k:expr, $l:expr) => {{
            let (k, l) = ($k, $l);
            let (imk, iik) = (im[k], ii[k]);
            let fk = f[k];
            let vk = v[k] + fk * (c * imk);
            let wk = w[k] + t[k] * (c * iik);
            v[k] = vk;
            w[k] = wk;
            let v2 = vk.x * vk.x + vk.y * vk.y;
            let a2 = (fk.x * fk.x + fk.y * fk.y) * imk * imk;
            v2m[l] = select_max(v2m[l], v2);
            a2m[l] = select_max(a2m[l], a2);
            probe[l] += finite_probe(vk.x) + finite_probe(vk.y) + finite_probe(wk);
        }};
    }
    let mut k = 0;
    while k + 1 < n {
        one!(k, 0);
        one!(k + 1, 1);
        k += 2;
    }
    if k < n {
        one!(k, 0);
    }
    KickBounds {
        v2_max: top(v2m),
        a2_max: top(a2m),
        probe: probe[0] + probe[1],
    }
}

/// The old accelerations a drift keeps for later in the step: translational
/// (`acc`, times dt) and angular (`acc_w`), each only when `Some`.
pub(crate) struct Kept<'a> {
    pub acc: Option<&'a mut [Vec2]>,
    pub acc_w: Option<&'a mut [Real]>,
}

/// The drift of disks `0..n` in a still cell (the identity map about the
/// origin) without a rebuild: `a = f im`, `vd = v + a pre`, `x += vd dt`,
/// likewise for the spins and angles; forces and torques of `dst` zeroed;
/// the old accelerations kept where asked. Returns the finiteness probe of
/// the new positions and angles (see [`KickBounds::probe`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn still_drift(
    src: &Dynamic,
    dst: &mut Dynamic,
    (im, ii): (&[Real], &[Real]),
    kept: Kept,
    (pre, dt): (Real, Real),
    n: usize,
    wide: bool,
) -> Real {
    #[cfg(target_arch = "x86_64")]
    if wide {
        // SAFETY: `wide` is set only for `Lanes::Four`, which comes from
        // `Lanes::detect` finding AVX (directly, or through
        // `Scene::set_lanes`, which checks it).
        return unsafe { still_drift_avx(src, dst, (im, ii), kept, (pre, dt), n) };
    }
    let _ = wide;
    still_drift_kept(src, dst, (im, ii), kept, (pre, dt), n)
}

/// [`still_drift`] with AVX: two disks per 256-bit operation, their
/// angles and spins two per 128-bit one; the operations of
/// [`still_drift_body`] lane by lane.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn still_drift_avx(
    src: &Dynamic,
    dst: &mut Dynamic,
    m: (&[Real], &[Real]),
    kept: Kept,
    step: (Real, Real),
    n: usize,
) -> Real {
    // SAFETY: AVX is enabled here, as in the caller.
    unsafe {
        match (kept.acc, kept.acc_w) {
            (Some(a), Some(aw)) => still_drift_four::<true, true>(src, dst, m, (a, aw), step, n),
            (Some(a), None) => still_drift_four::<true, false>(src, dst, m, (a, &mut []), step, n),
            _ => still_drift_four::<false, false>(src, dst, m, (&mut [], &mut []), step, n),
        }
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn still_drift_four<const KEEP: bool, const KEEP_W: bool>(
    src: &Dynamic,
    dst: &mut Dynamic,
    m: (&[Real], &[Real]),
    kept: (&mut [Vec2], &mut [Real]),
    (pre, dt): (Real, Real),
    n: usize,
) -> Real {
    use core::arch::x86_64::*;
    let mut d = DriftArrays::cut::<KEEP, KEEP_W>(src, dst, m, kept, n);
    let DriftArrays {
        sx,
        sv,
        sth,
        sw,
        sf,
        st,
        im,
        ii,
        ..
    } = d;
    let even = n & !1;
    let (pre2, dt2) = (_mm_set1_pd(pre), _mm_set1_pd(dt));
    let (pre4, dt4) = (_mm256_set1_pd(pre), _mm256_set1_pd(dt));
    let (mut px, mut pt) = (_mm256_setzero_pd(), _mm_setzero_pd());
    let mut k = 0;
    while k < even {
        // SAFETY: `k + 1 < n`, every slice used has `n` entries (a `Vec2`
        // is two reals; `acc` and `acc_w` where kept); AVX is enabled.
        unsafe {
            let v2 = |s: &[Vec2]| s.as_ptr().add(k) as *const Real;
            let v2m = |s: &mut [Vec2]| s.as_mut_ptr().add(k) as *mut Real;
            let a = _mm256_mul_pd(
                _mm256_loadu_pd(v2(sf)),
                spread(_mm_loadu_pd(im.as_ptr().add(k))),
            );
            let vd = _mm256_add_pd(_mm256_loadu_pd(v2(sv)), _mm256_mul_pd(a, pre4));
            let x = _mm256_add_pd(_mm256_loadu_pd(v2(sx)), _mm256_mul_pd(vd, dt4));
            _mm256_storeu_pd(v2m(d.dx), x);
            _mm256_storeu_pd(v2m(d.dv), vd);
            let alpha = _mm_mul_pd(
                _mm_loadu_pd(st.as_ptr().add(k)),
                _mm_loadu_pd(ii.as_ptr().add(k)),
            );
            let wd = _mm_add_pd(_mm_loadu_pd(sw.as_ptr().add(k)), _mm_mul_pd(alpha, pre2));
            let th = _mm_add_pd(_mm_loadu_pd(sth.as_ptr().add(k)), _mm_mul_pd(wd, dt2));
            _mm_storeu_pd(d.dth.as_mut_ptr().add(k), th);
            _mm_storeu_pd(d.dw.as_mut_ptr().add(k), wd);
            if KEEP {
                _mm256_storeu_pd(v2m(d.acc), _mm256_mul_pd(a, dt4));
            }
            if KEEP_W {
                _mm_storeu_pd(d.acc_w.as_mut_ptr().add(k), _mm_mul_pd(alpha, dt2));
            }
            _mm256_storeu_pd(v2m(d.df), _mm256_setzero_pd());
            _mm_storeu_pd(d.dtq.as_mut_ptr().add(k), _mm_setzero_pd());
            px = _mm256_add_pd(px, _mm256_sub_pd(x, x));
            pt = _mm_add_pd(pt, _mm_sub_pd(th, th));
        }
        k += 2;
    }
    // SAFETY: AVX is enabled here.
    let mut probe = unsafe { probe_sum(px, pt) };
    // The last disk of an odd count, as the one-disk loop takes it.
    for k in even..n {
        probe += d.one::<KEEP, KEEP_W>(k, pre, dt);
    }
    probe
}

/// One loop for each set of kept accelerations.
#[inline(always)]
fn still_drift_kept(
    src: &Dynamic,
    dst: &mut Dynamic,
    m: (&[Real], &[Real]),
    kept: Kept,
    step: (Real, Real),
    n: usize,
) -> Real {
    match (kept.acc, kept.acc_w) {
        (Some(a), Some(aw)) => still_drift_body::<true, true>(src, dst, m, (a, aw), step, n),
        (Some(a), None) => still_drift_body::<true, false>(src, dst, m, (a, &mut []), step, n),
        _ => still_drift_body::<false, false>(src, dst, m, (&mut [], &mut []), step, n),
    }
}

/// The arrays of a drift, each cut to the disk count (the kept
/// accelerations only where kept).
pub(crate) struct DriftArrays<'a, 'b> {
    sx: &'a [Vec2],
    sv: &'a [Vec2],
    sth: &'a [Real],
    sw: &'a [Real],
    sf: &'a [Vec2],
    st: &'a [Real],
    im: &'a [Real],
    ii: &'a [Real],
    dx: &'b mut [Vec2],
    dv: &'b mut [Vec2],
    dth: &'b mut [Real],
    dw: &'b mut [Real],
    df: &'b mut [Vec2],
    dtq: &'b mut [Real],
    acc: &'b mut [Vec2],
    acc_w: &'b mut [Real],
}

impl<'a, 'b> DriftArrays<'a, 'b> {
    /// The arrays of `src` and `dst` cut to `n` disks; the kept
    /// accelerations cut only where `KEEP` and `KEEP_W` say they are kept.
    #[inline(always)]
    pub(crate) fn cut<const KEEP: bool, const KEEP_W: bool>(
        src: &'a Dynamic,
        dst: &'b mut Dynamic,
        (im, ii): (&'a [Real], &'a [Real]),
        (acc, acc_w): (&'b mut [Vec2], &'b mut [Real]),
        n: usize,
    ) -> Self {
        DriftArrays {
            sx: &src.x[..n],
            sv: &src.v[..n],
            sth: &src.theta[..n],
            sw: &src.omega[..n],
            sf: &src.f[..n],
            st: &src.torque[..n],
            im: &im[..n],
            ii: &ii[..n],
            dx: &mut dst.x[..n],
            dv: &mut dst.v[..n],
            dth: &mut dst.theta[..n],
            dw: &mut dst.omega[..n],
            df: &mut dst.f[..n],
            dtq: &mut dst.torque[..n],
            acc: if KEEP { &mut acc[..n] } else { acc },
            acc_w: if KEEP_W { &mut acc_w[..n] } else { acc_w },
        }
    }

    /// The drift of disk `k` in a still cell; returns its finiteness probe.
    #[inline(always)]
    fn one<const KEEP: bool, const KEEP_W: bool>(&mut self, k: usize, pre: Real, dt: Real) -> Real {
        self.disk::<KEEP, KEEP_W>(k, k, self.sx[k], pre, dt)
    }

    /// The drift of disk `k` from the state of source disk `o` (the same
    /// disk before a re-ordering), its position carried to `x0` by the
    /// cell's map: `x = x0 + vd dt`. Returns its finiteness probe (a
    /// non-finite `vd` or `wd` makes `x` or `th` non-finite too, also at
    /// dt = 0, where `inf * 0` is NaN).
    #[inline(always)]
    pub(crate) fn disk<const KEEP: bool, const KEEP_W: bool>(
        &mut self,
        k: usize,
        o: usize,
        x0: Vec2,
        pre: Real,
        dt: Real,
    ) -> Real {
        let a = self.sf[o] * self.im[k];
        let alpha = self.st[o] * self.ii[k];
        let vd = self.sv[o] + a * pre;
        let wd = self.sw[o] + alpha * pre;
        let x = x0 + vd * dt;
        self.dx[k] = x;
        self.dv[k] = vd;
        let th = self.sth[o] + wd * dt;
        self.dth[k] = th;
        self.dw[k] = wd;
        if KEEP {
            self.acc[k] = a * dt;
        }
        if KEEP_W {
            self.acc_w[k] = alpha * dt;
        }
        self.df[k] = Vec2::zeros();
        self.dtq[k] = 0.0;
        finite_probe(x.x) + finite_probe(x.y) + finite_probe(th)
    }
}

#[inline(always)]
fn still_drift_body<const KEEP: bool, const KEEP_W: bool>(
    src: &Dynamic,
    dst: &mut Dynamic,
    m: (&[Real], &[Real]),
    kept: (&mut [Vec2], &mut [Real]),
    (pre, dt): (Real, Real),
    n: usize,
) -> Real {
    let mut d = DriftArrays::cut::<KEEP, KEEP_W>(src, dst, m, kept, n);
    let mut probe = [0.0; 2];
    let mut k = 0;
    while k + 1 < n {
        probe[0] += d.one::<KEEP, KEEP_W>(k, pre, dt);
        probe[1] += d.one::<KEEP, KEEP_W>(k + 1, pre, dt);
        k += 2;
    }
    if k < n {
        probe[0] += d.one::<KEEP, KEEP_W>(k, pre, dt);
    }
    probe[0] + probe[1]
}

#[cfg(all(test, feature = "alloc"))]
pub(crate) mod tests {
    use super::*;
    use crate::lanes::Lanes;
    use alloc::format;
    use alloc::vec::Vec;

    /// Deterministic values in [-1, 1).
    pub(crate) fn values(n: usize, seed: u64) -> Vec<Real> {
        let mut s = seed;
        (0..n)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as Real / (1u64 << 52) as Real - 1.0
            })
            .collect()
    }

    /// Deterministic vectors with components in [-1, 1).
    pub(crate) fn vecs(n: usize, seed: u64) -> Vec<Vec2> {
        let v = values(2 * n, seed);
        (0..n).map(|k| Vec2::new(v[2 * k], v[2 * k + 1])).collect()
    }

    /// Inverse masses in 1.5-2.5 and inverse inertias in 2.5-3.5 of `n`
    /// disks.
    fn inverse_masses(n: usize) -> (Vec<Real>, Vec<Real>) {
        (
            values(n, 3).iter().map(|x| 1.5 + x).collect(),
            values(n, 4).iter().map(|x| 2.5 + x).collect(),
        )
    }

    /// `1 / x` of each.
    fn reciprocals(v: &[Real]) -> Vec<Real> {
        v.iter().map(|x| 1.0 / x).collect()
    }

    fn widths() -> Vec<bool> {
        let mut w = alloc::vec![false];
        if Lanes::detect() == Lanes::Four {
            w.push(true);
        }
        w
    }

    #[test]
    fn the_kick_gives_the_one_disk_loop_bits() {
        for n in [0, 1, 2, 7, 64] {
            let (f, t) = (vecs(n, 1), values(n, 2));
            let (im, ii) = inverse_masses(n);
            let c = 0.37;
            // The reference: one disk at a time, maxima as selects.
            let (mut v0, mut w0) = (vecs(n, 5), values(n, 6));
            let (mut v2m, mut a2m) = (0.0, 0.0);
            for k in 0..n {
                v0[k] += f[k] * (c * im[k]);
                w0[k] += t[k] * (c * ii[k]);
                let v2 = v0[k].x * v0[k].x + v0[k].y * v0[k].y;
                let a2 = (f[k].x * f[k].x + f[k].y * f[k].y) * im[k] * im[k];
                v2m = if v2 > v2m { v2 } else { v2m };
                a2m = if a2 > a2m { a2 } else { a2m };
            }
            for wide in widths() {
                let (mut v, mut w) = (vecs(n, 5), values(n, 6));
                let b = plain_kick(&f, &t, &mut v, &mut w, (&im, &ii), c, wide);
                assert_eq!(v, v0, "n {n} wide {wide}");
                assert_eq!(w, w0);
                assert_eq!((b.v2_max, b.a2_max, b.probe), (v2m, a2m, 0.0));
            }
        }
    }

    /// The kick with statistics gives the one-disk loop's bits: velocities,
    /// spins, squared forces, bounds and the energies summed in disk order.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_stats_kick_gives_the_one_disk_loop_bits() {
        if Lanes::detect() != Lanes::Four {
            return;
        }
        for n in [0, 1, 2, 7, 64] {
            let (f, t) = (vecs(n, 1), values(n, 2));
            let (im, ii) = inverse_masses(n);
            let (mass, inertia) = (reciprocals(&im), reciprocals(&ii));
            let c = 0.37;
            let (mut v0, mut w0) = (vecs(n, 5), values(n, 6));
            let mut mag0 = alloc::vec![0.0; n];
            let (mut v2m, mut a2m, mut ket, mut ker) = (0.0, 0.0, 0.0, 0.0);
            for k in 0..n {
                mag0[k] = f[k].x * f[k].x + f[k].y * f[k].y + 0.0;
                v0[k] += f[k] * (c * im[k]);
                w0[k] += t[k] * (c * ii[k]);
                let v2 = v0[k].x * v0[k].x + v0[k].y * v0[k].y;
                ket += 0.5 * mass[k] * v2;
                ker += 0.5 * inertia[k] * w0[k] * w0[k];
                let a2 = (f[k].x * f[k].x + f[k].y * f[k].y) * im[k] * im[k];
                v2m = if v2 > v2m { v2 } else { v2m };
                a2m = if a2 > a2m { a2 } else { a2m };
            }
            let (mut v, mut w) = (vecs(n, 5), values(n, 6));
            let mut mag = alloc::vec![1.0; n];
            let mut ke = KineticSums::default();
            // SAFETY: AVX was found above.
            let b = unsafe {
                kick_avx::<true>(
                    &f,
                    &t,
                    &mut v,
                    &mut w,
                    (&im, &ii),
                    (&mass, &inertia),
                    &mut mag,
                    c,
                    &mut ke,
                )
            };
            assert_eq!((v, w), (v0, w0), "n {n}");
            assert_eq!(mag, mag0);
            assert_eq!((b.v2_max, b.a2_max, b.probe), (v2m, a2m, 0.0));
            assert_eq!((ke.translational, ke.rotational), (ket, ker));
        }
    }

    /// The kick with local damping gives the one-disk loop's bits, with and
    /// without old accelerations and statistics, with gravity, and with
    /// velocities that are zero, negative or NaN in some components.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_local_kick_gives_the_one_disk_loop_bits() {
        use crate::integrate::Damping;
        if Lanes::detect() != Lanes::Four {
            return;
        }
        for n in [0, 1, 2, 7, 64] {
            let (f0, t0) = (vecs(n, 1), values(n, 2));
            let (im, ii) = inverse_masses(n);
            let (mass, inertia) = (reciprocals(&im), reciprocals(&ii));
            let (acc, acc_w) = (vecs(n, 7), values(n, 8));
            let (mut v0, mut w0) = (vecs(n, 5), values(n, 6));
            for k in (0..n).step_by(3) {
                v0[k].x = 0.0;
                w0[k] = -0.0;
            }
            // A NaN velocity in the longest case only, so that the others
            // compare finite energies (and their order of summation).
            if n == 64 {
                v0[5].y = Real::NAN;
            }
            let (c, eval, old, local) = (0.37, 0.5, 0.25, 0.7);
            let g = Vec2::new(0.1, -0.3);
            let damp = Damping {
                local,
                viscous: 0.0,
            };
            for (with_acc, stats) in [(false, false), (false, true), (true, false), (true, true)] {
                // The reference, as the step's one-disk loop.
                let (mut f, mut t, mut v, mut w) = (f0.clone(), t0.clone(), v0.clone(), w0.clone());
                let mut mag = alloc::vec![0.0; n];
                let (mut v2m, mut a2m, mut ket, mut ker, mut probe) = (0.0, 0.0, 0.0, 0.0, 0.0);
                for k in 0..n {
                    let fk = f[k] + g * mass[k];
                    if stats {
                        mag[k] = fk.x * fk.x + fk.y * fk.y + 0.0;
                    }
                    let (mut vd, mut wd) = (v[k], w[k]);
                    let (mut ve, mut we) = (vd, wd);
                    if with_acc {
                        ve += acc[k] * eval;
                        we += acc_w[k] * eval;
                        vd += acc[k] * old;
                        wd += acc_w[k] * old;
                    }
                    let fd = Vec2::new(
                        damp.apply(fk.x, ve.x, mass[k]),
                        damp.apply(fk.y, ve.y, mass[k]),
                    );
                    let td = damp.apply(t[k], we, inertia[k]);
                    f[k] = fd;
                    t[k] = td;
                    v[k] = vd + fd * (c * im[k]);
                    w[k] = wd + td * (c * ii[k]);
                    let v2 = v[k].x * v[k].x + v[k].y * v[k].y;
                    if stats {
                        ket += 0.5 * mass[k] * v2;
                        ker += 0.5 * inertia[k] * w[k] * w[k];
                    }
                    let a2 = (fd.x * fd.x + fd.y * fd.y) * im[k] * im[k];
                    v2m = select_max(v2m, v2);
                    a2m = select_max(a2m, a2);
                    probe += finite_probe(v[k].x) + finite_probe(v[k].y) + finite_probe(w[k]);
                }
                let (mut f1, mut t1, mut v1, mut w1) =
                    (f0.clone(), t0.clone(), v0.clone(), w0.clone());
                let mut mag1 = alloc::vec![0.0; n];
                let mut ke = KineticSums::default();
                let lk = LocalKick {
                    f: &mut f1,
                    t: &mut t1,
                    v: &mut v1,
                    w: &mut w1,
                    im: &im,
                    ii: &ii,
                    mass: &mass,
                    inertia: &inertia,
                    acc: &acc,
                    acc_w: &acc_w,
                    mag2: &mut mag1,
                    g,
                    local,
                    eval,
                    kick_old: old,
                    kick: c,
                };
                // SAFETY: AVX was found above.
                let b = unsafe { local_kick_avx(lk, &mut ke, (with_acc, stats)) };
                let bits = |x: &[Vec2]| -> Vec<u64> {
                    x.iter()
                        .flat_map(|a| [a.x.to_bits(), a.y.to_bits()])
                        .collect()
                };
                let rbits = |x: &[Real]| -> Vec<u64> { x.iter().map(|a| a.to_bits()).collect() };
                let tag = format!("n {n} acc {with_acc} stats {stats}");
                assert_eq!(bits(&f1), bits(&f), "{tag}");
                assert_eq!(rbits(&t1), rbits(&t), "{tag}");
                assert_eq!(bits(&v1), bits(&v), "{tag}");
                assert_eq!(rbits(&w1), rbits(&w), "{tag}");
                assert_eq!(rbits(&mag1), rbits(&mag), "{tag}");
                assert_eq!((b.v2_max, b.a2_max), (v2m, a2m), "{tag}");
                assert_eq!(b.probe.is_nan(), probe.is_nan(), "{tag}");
                if stats {
                    assert_eq!(ke.translational.to_bits(), ket.to_bits(), "{tag}");
                    assert_eq!(ke.rotational.to_bits(), ker.to_bits(), "{tag}");
                }
            }
        }
    }

    #[test]
    fn a_non_finite_force_fails_the_kick_probe_at_any_disk() {
        let n = 9;
        let (t, im, ii) = (values(n, 2), [1.0; 9], [2.0; 9]);
        for bad in 0..n {
            for x in [Real::INFINITY, Real::NAN] {
                let mut f = vecs(n, 1);
                f[bad].y = x;
                for wide in widths() {
                    let (mut v, mut w) = (vecs(n, 5), values(n, 6));
                    let b = plain_kick(&f, &t, &mut v, &mut w, (&im, &ii), 0.5, wide);
                    assert!(b.probe.is_nan(), "disk {bad}, {x}");
                }
            }
        }
    }

    #[test]
    fn the_still_drift_gives_the_one_disk_loop_bits() {
        let n = 11;
        let (pre, dt) = (0.5 * 0.01, 0.01);
        let (im, ii) = inverse_masses(n);
        let (mut x, mut v, mut f) = (vecs(n, 7), vecs(n, 8), vecs(n, 9));
        let (mut th, mut w, mut t) = (values(n, 10), values(n, 11), values(n, 12));
        let src = Dynamic {
            x: &mut x,
            v: &mut v,
            theta: &mut th,
            omega: &mut w,
            f: &mut f,
            torque: &mut t,
        };
        // The reference.
        let mut want_x = Vec::new();
        let mut want_th = Vec::new();
        let mut want_acc = Vec::new();
        let mut want_acc_w = Vec::new();
        let (mut want_v, mut want_w) = (Vec::new(), Vec::new());
        for k in 0..n {
            let a = src.f[k] * im[k];
            let alpha = src.torque[k] * ii[k];
            let vd = src.v[k] + a * pre;
            let wd = src.omega[k] + alpha * pre;
            want_x.push(src.x[k] + vd * dt);
            want_th.push(src.theta[k] + wd * dt);
            want_acc.push(a * dt);
            want_acc_w.push(alpha * dt);
            want_v.push(vd);
            want_w.push(wd);
        }
        for (wide, keep) in widths().into_iter().flat_map(|w| [(w, 0), (w, 1), (w, 2)]) {
            let (mut x1, mut v1, mut f1) = (vecs(n, 0), vecs(n, 0), vecs(n, 1));
            let (mut th1, mut w1, mut t1) = (values(n, 0), values(n, 0), values(n, 1));
            let mut dst = Dynamic {
                x: &mut x1,
                v: &mut v1,
                theta: &mut th1,
                omega: &mut w1,
                f: &mut f1,
                torque: &mut t1,
            };
            let (mut acc, mut acc_w) = (vecs(n, 0), values(n, 0));
            let kept = Kept {
                acc: (keep > 0).then_some(&mut acc[..]),
                acc_w: (keep > 1).then_some(&mut acc_w[..]),
            };
            let probe = still_drift(&src, &mut dst, (&im, &ii), kept, (pre, dt), n, wide);
            assert_eq!(probe, 0.0);
            assert_eq!(dst.x, &want_x[..], "wide {wide} keep {keep}");
            assert_eq!(dst.theta, &want_th[..]);
            assert_eq!(dst.v, &want_v[..]);
            assert_eq!(dst.omega, &want_w[..]);
            if keep > 0 {
                assert_eq!(acc, want_acc);
            }
            if keep > 1 {
                assert_eq!(acc_w, want_acc_w);
            }
            assert!(dst.f.iter().all(|f| *f == Vec2::zeros()));
            assert!(dst.torque.iter().all(|t| *t == 0.0));
        }
    }
}

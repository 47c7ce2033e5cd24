//! The plain kick of one step and the still-cell drift of the next in one
//! sweep, for the steps of [`super::Scene::run`] before its last: the
//! arrays both read (velocities, spins, forces, torques, inverse masses)
//! are streamed once instead of twice. The drift goes into a buffer of its
//! own, so the committed state and the one before it stay intact; the next
//! step takes it only where its drift would be the same sweep (no rebuild,
//! a still cell), and otherwise drifts as usual. Every operation is the
//! one [`super::sweeps::plain_kick`] and [`super::sweeps::still_drift`]
//! make, in the same order per disk, so the results are the same bits.

use super::sweeps::{finite_probe, select_max, top, KickBounds};

/// Scenes of at most this many disks (capacity) keep the buffer and write
/// drifts ahead. In larger ones the third buffer, last touched two steps
/// before, has left the cache by the time the sweep writes it, and the
/// sweep is slower than a kick and a drift apart: measured 3-6 % faster at
/// 4 000 and 16 000 disks, 2-4 % slower at 32 000 and 64 000
/// (docs/PERFORMANCE.md, eighth round).
pub(crate) const MAX_DISKS: usize = 24_000;
use super::Dynamic;
use crate::geom::{Real, Vec2};

/// The step constants of the sweep: `kick` multiplies `f im` in the kick
/// (the integrator's new-force weight times dt), `pre` and `dt` are the
/// next step's drift weight of the old force (times dt) and its length.
#[derive(Clone, Copy)]
pub(crate) struct KickDriftStep {
    pub kick: Real,
    pub pre: Real,
    pub dt: Real,
}

/// Kicks disks `0..n` of `now` in place (`v += f (kick im)`, `w += t (kick
/// ii)`) and writes their next drift into `next`: `a = f im`, `vd = v + a
/// pre`, `x += vd dt` (likewise spins and angles), forces and torques
/// zeroed, `acc = a dt` where `acc` is given. Returns the kick's bounds and
/// the drift's finiteness probe (see [`KickBounds::probe`]).
pub(crate) fn kick_drift(
    now: &mut Dynamic,
    next: &mut Dynamic,
    (im, ii): (&[Real], &[Real]),
    acc: Option<&mut [Vec2]>,
    s: KickDriftStep,
    n: usize,
    wide: bool,
) -> (KickBounds, Real) {
    #[cfg(target_arch = "x86_64")]
    if wide {
        // SAFETY: `wide` is set only for `Lanes::Four`, which comes from
        // `Lanes::detect` finding AVX (directly, or through
        // `Scene::set_lanes`, which checks it).
        return unsafe {
            match acc {
                Some(a) => kick_drift_avx::<true>(now, next, (im, ii), a, s, n),
                None => kick_drift_avx::<false>(now, next, (im, ii), &mut [], s, n),
            }
        };
    }
    let _ = wide;
    match acc {
        Some(a) => {
            kick_drift_body::<true>(&mut Arrays::cut::<true>(now, next, (im, ii), a, n), s, 0..n)
        }
        None => kick_drift_body::<false>(
            &mut Arrays::cut::<false>(now, next, (im, ii), &mut [], n),
            s,
            0..n,
        ),
    }
}

/// The arrays of the sweep, each cut to the disk count (`acc` only where
/// kept).
struct Arrays<'a> {
    x: &'a [Vec2],
    v: &'a mut [Vec2],
    th: &'a [Real],
    w: &'a mut [Real],
    f: &'a [Vec2],
    t: &'a [Real],
    im: &'a [Real],
    ii: &'a [Real],
    nx: &'a mut [Vec2],
    nv: &'a mut [Vec2],
    nth: &'a mut [Real],
    nw: &'a mut [Real],
    nf: &'a mut [Vec2],
    nt: &'a mut [Real],
    acc: &'a mut [Vec2],
}

impl<'a> Arrays<'a> {
    #[inline(always)]
    fn cut<const KEEP: bool>(
        now: &'a mut Dynamic,
        next: &'a mut Dynamic,
        (im, ii): (&'a [Real], &'a [Real]),
        acc: &'a mut [Vec2],
        n: usize,
    ) -> Self {
        Arrays {
            x: &now.x[..n],
            v: &mut now.v[..n],
            th: &now.theta[..n],
            w: &mut now.omega[..n],
            f: &now.f[..n],
            t: &now.torque[..n],
            im: &im[..n],
            ii: &ii[..n],
            nx: &mut next.x[..n],
            nv: &mut next.v[..n],
            nth: &mut next.theta[..n],
            nw: &mut next.omega[..n],
            nf: &mut next.f[..n],
            nt: &mut next.torque[..n],
            acc: if KEEP { &mut acc[..n] } else { acc },
        }
    }
}

/// The sweep over disks `range`, two at a time, in plain Rust. `acc` is
/// read only with `KEEP`.
#[inline(always)]
fn kick_drift_body<const KEEP: bool>(
    a: &mut Arrays,
    s: KickDriftStep,
    range: core::ops::Range<usize>,
) -> (KickBounds, Real) {
    let n = range.end;
    let Arrays {
        x,
        v,
        th,
        w,
        f,
        t,
        im,
        ii,
        nx,
        nv,
        nth,
        nw,
        nf,
        nt,
        acc,
    } = a;
    let (mut v2m, mut a2m) = ([0.0; 2], [0.0; 2]);
    let (mut probe, mut drift) = ([0.0; 2], [0.0; 2]);
    macro_rules! one {
        ($k:expr, $l:expr) => {{
            let (k, l) = ($k, $l);
            let (imk, iik) = (im[k], ii[k]);
            let (fk, tk) = (f[k], t[k]);
            // The kick, as `plain_kick`.
            let vk = v[k] + fk * (s.kick * imk);
            let wk = w[k] + tk * (s.kick * iik);
            v[k] = vk;
            w[k] = wk;
            let v2 = vk.x * vk.x + vk.y * vk.y;
            let a2 = (fk.x * fk.x + fk.y * fk.y) * imk * imk;
            v2m[l] = select_max(v2m[l], v2);
            a2m[l] = select_max(a2m[l], a2);
            probe[l] += finite_probe(vk.x) + finite_probe(vk.y) + finite_probe(wk);
            // The drift, as `still_drift` from the kicked state.
            let a = fk * imk;
            let alpha = tk * iik;
            let vd = vk + a * s.pre;
            let wd = wk + alpha * s.pre;
            let xn = x[k] + vd * s.dt;
            let thn = th[k] + wd * s.dt;
            nx[k] = xn;
            nv[k] = vd;
            nth[k] = thn;
            nw[k] = wd;
            if KEEP {
                acc[k] = a * s.dt;
            }
            nf[k] = Vec2::zeros();
            nt[k] = 0.0;
            drift[l] += finite_probe(xn.x) + finite_probe(xn.y) + finite_probe(thn);
        }};
    }
    let mut k = range.start;
    while k + 1 < n {
        one!(k, 0);
        one!(k + 1, 1);
        k += 2;
    }
    if k < n {
        one!(k, 0);
    }
    let b = KickBounds {
        v2_max: top(v2m),
        a2_max: top(a2m),
        probe: probe[0] + probe[1],
    };
    (b, drift[0] + drift[1])
}

/// [`kick_drift`] with AVX: two disks per 256-bit operation, their spins
/// and angles two per 128-bit one; the operations of [`kick_drift_body`]
/// lane by lane.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn kick_drift_avx<const KEEP: bool>(
    now: &mut Dynamic,
    next: &mut Dynamic,
    (im, ii): (&[Real], &[Real]),
    acc: &mut [Vec2],
    s: KickDriftStep,
    n: usize,
) -> (KickBounds, Real) {
    use super::sweeps::{merge, probe_sum, spread, KickLanes};
    use core::arch::x86_64::*;
    let mut arrays = Arrays::cut::<KEEP>(now, next, (im, ii), acc, n);
    let d = &mut arrays;
    let even = n & !1;
    let (kick2, pre2, dt2) = (_mm_set1_pd(s.kick), _mm_set1_pd(s.pre), _mm_set1_pd(s.dt));
    let (pre4, dt4) = (_mm256_set1_pd(s.pre), _mm256_set1_pd(s.dt));
    // SAFETY: AVX is enabled here.
    let mut lanes = unsafe { KickLanes::new() };
    let (mut px, mut pt) = (_mm256_setzero_pd(), _mm_setzero_pd());
    let mut k = 0;
    while k < even {
        // SAFETY: `k + 1 < n` and every slice used has `n` entries (a
        // `Vec2` is two reals; `acc` where kept); AVX is enabled here.
        unsafe {
            let p2 = |s: &[Vec2]| s.as_ptr().add(k) as *const Real;
            let fv = _mm256_loadu_pd(p2(d.f));
            let imv = _mm_loadu_pd(d.im.as_ptr().add(k));
            let iiv = _mm_loadu_pd(d.ii.as_ptr().add(k));
            let tv = _mm_loadu_pd(d.t.as_ptr().add(k));
            // The kick.
            let vp = d.v.as_mut_ptr().add(k) as *mut Real;
            let wp = d.w.as_mut_ptr().add(k);
            let (vn, wn, _) = lanes.kick(
                (_mm256_loadu_pd(vp), _mm_loadu_pd(wp)),
                (fv, tv),
                (imv, iiv),
                kick2,
            );
            _mm256_storeu_pd(vp, vn);
            _mm_storeu_pd(wp, wn);
            let im2 = spread(imv);
            // The drift.
            let a = _mm256_mul_pd(fv, im2);
            let vd = _mm256_add_pd(vn, _mm256_mul_pd(a, pre4));
            let xn = _mm256_add_pd(_mm256_loadu_pd(p2(d.x)), _mm256_mul_pd(vd, dt4));
            _mm256_storeu_pd(d.nx.as_mut_ptr().add(k) as *mut Real, xn);
            _mm256_storeu_pd(d.nv.as_mut_ptr().add(k) as *mut Real, vd);
            let alpha = _mm_mul_pd(tv, iiv);
            let wd = _mm_add_pd(wn, _mm_mul_pd(alpha, pre2));
            let thn = _mm_add_pd(_mm_loadu_pd(d.th.as_ptr().add(k)), _mm_mul_pd(wd, dt2));
            _mm_storeu_pd(d.nth.as_mut_ptr().add(k), thn);
            _mm_storeu_pd(d.nw.as_mut_ptr().add(k), wd);
            if KEEP {
                _mm256_storeu_pd(
                    d.acc.as_mut_ptr().add(k) as *mut Real,
                    _mm256_mul_pd(a, dt4),
                );
            }
            _mm256_storeu_pd(d.nf.as_mut_ptr().add(k) as *mut Real, _mm256_setzero_pd());
            _mm_storeu_pd(d.nt.as_mut_ptr().add(k), _mm_setzero_pd());
            px = _mm256_add_pd(px, _mm256_sub_pd(xn, xn));
            pt = _mm_add_pd(pt, _mm_sub_pd(thn, thn));
        }
        k += 2;
    }
    // SAFETY: AVX is enabled here.
    let (head, head_drift) = unsafe { (lanes.bounds(), probe_sum(px, pt)) };
    // The last disk of an odd count, as the plain loop takes it.
    let (tail, tail_drift) = kick_drift_body::<KEEP>(&mut arrays, s, even..n);
    (merge(head, tail), head_drift + tail_drift)
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use crate::lanes::Lanes;
    use crate::scene::sweeps::tests::{values, vecs};
    use crate::scene::sweeps::{plain_kick, still_drift, Kept};
    use alloc::format;
    use alloc::vec::Vec;

    /// The arrays of one `Dynamic`, owned.
    #[derive(Clone, PartialEq, Debug)]
    struct Owned {
        x: Vec<Vec2>,
        v: Vec<Vec2>,
        th: Vec<Real>,
        w: Vec<Real>,
        f: Vec<Vec2>,
        t: Vec<Real>,
    }

    impl Owned {
        fn new(n: usize, seed: u64) -> Owned {
            Owned {
                x: vecs(n, seed),
                v: vecs(n, seed + 1),
                th: values(n, seed + 2),
                w: values(n, seed + 3),
                f: vecs(n, seed + 4),
                t: values(n, seed + 5),
            }
        }

        fn view(&mut self) -> Dynamic<'_> {
            Dynamic {
                x: &mut self.x,
                v: &mut self.v,
                theta: &mut self.th,
                omega: &mut self.w,
                f: &mut self.f,
                torque: &mut self.t,
            }
        }
    }

    #[test]
    fn the_sweep_gives_the_bits_of_a_kick_then_a_drift() {
        let wides = if Lanes::detect() == Lanes::Four {
            alloc::vec![false, true]
        } else {
            alloc::vec![false]
        };
        let s = KickDriftStep {
            kick: 0.37,
            pre: 0.005,
            dt: 0.01,
        };
        for n in [0, 1, 2, 7, 64] {
            let im: Vec<Real> = values(n, 30).iter().map(|x| 1.5 + x).collect();
            let ii: Vec<Real> = values(n, 40).iter().map(|x| 2.5 + x).collect();
            for keep in [false, true] {
                // The reference: the kick, then the drift from its result.
                let mut want = Owned::new(n, 1);
                let mut want_next = Owned::new(n, 20);
                let mut want_acc = vecs(n, 50);
                let b0 = {
                    let d = want.view();
                    plain_kick(d.f, d.torque, d.v, d.omega, (&im, &ii), s.kick, false)
                };
                let kept = Kept {
                    acc: keep.then_some(&mut want_acc[..]),
                    acc_w: None,
                };
                let p0 = still_drift(
                    &want.view(),
                    &mut want_next.view(),
                    (&im, &ii),
                    kept,
                    (s.pre, s.dt),
                    n,
                    false,
                );
                for &wide in &wides {
                    let mut now = Owned::new(n, 1);
                    let mut next = Owned::new(n, 20);
                    let mut acc = vecs(n, 50);
                    let (b, p) = kick_drift(
                        &mut now.view(),
                        &mut next.view(),
                        (&im, &ii),
                        keep.then_some(&mut acc[..]),
                        s,
                        n,
                        wide,
                    );
                    let tag = format!("n {n} keep {keep} wide {wide}");
                    assert_eq!(now, want, "{tag}");
                    assert_eq!(next, want_next, "{tag}");
                    assert_eq!(acc, want_acc, "{tag}");
                    assert_eq!(
                        (b.v2_max, b.a2_max, b.probe, p),
                        (b0.v2_max, b0.a2_max, 0.0, 0.0)
                    );
                    assert_eq!(p0, 0.0);
                }
            }
        }
    }

    #[test]
    fn a_non_finite_force_fails_both_probes() {
        let n = 9;
        let s = KickDriftStep {
            kick: 0.5,
            pre: 0.005,
            dt: 0.01,
        };
        let (im, ii) = ([1.0; 9], [2.0; 9]);
        for bad in 0..n {
            for wide in [false, Lanes::detect() == Lanes::Four] {
                let mut now = Owned::new(n, 1);
                now.f[bad].x = Real::NAN;
                let mut next = Owned::new(n, 20);
                let (b, p) = kick_drift(
                    &mut now.view(),
                    &mut next.view(),
                    (&im, &ii),
                    None,
                    s,
                    n,
                    wide,
                );
                assert!(b.probe.is_nan() && p.is_nan(), "disk {bad} wide {wide}");
            }
        }
    }
}

//! The contact force loop: stateless kernels over the caller's arrays.
//!
//! Both kernels *add* contact forces and torques into `force` and `torque`
//! (the caller zeroes them first) and write the new contact histories.
//! They are generic over the contact law, so each law is its own loop.
//!
//! Geometry of a contact between `i` and the image of `j` with shift `n`:
//! branch `b = x_j + h n - x_i`, distance `d = |b|`, normal `n = b / d`,
//! overlap `delta = r_i + r_j - d`. The contact point lies in the middle of
//! the overlap, at lever arms `rho_i = r_i - delta/2` and
//! `rho_j = r_j - delta/2` (so `rho_i + rho_j = d` and angular momentum is
//! conserved exactly). Relative velocity of `j`'s contact point with respect
//! to `i`'s: `dv = v_j - v_i + L b` (fluctuating velocities plus the affine
//! part of the cell), normal part `dv . n`, tangential part
//! `dv . t - rho_i w_i - rho_j w_j`.

use crate::contact::{ContactKinematics, ContactLaw};
use crate::geom::{sqrt, Mat2, Real, Shift, Vec2};
use crate::lanes::{Columns, Lanes, CHUNK};
use crate::status::{Result, Status};
use crate::wall::Wall;

/// Read-only views of the particle state a force loop needs.
#[derive(Clone, Copy)]
pub struct Bodies<'a> {
    /// Positions (length).
    pub x: &'a [Vec2],
    /// Fluctuating velocities over the step (length / time): the motion that
    /// increments tangential springs.
    pub v: &'a [Vec2],
    /// Added to `v` for the velocity seen by dashpots, times
    /// [`Frame::eval_weight`]; empty when that weight is zero.
    pub v_eval: &'a [Vec2],
    /// Spins, counter-clockwise positive (1 / time).
    pub omega: &'a [Real],
    /// Radii (length).
    pub radius: &'a [Real],
    /// Inverse masses (1 / mass).
    pub inv_mass: &'a [Real],
}

/// The frame of one force evaluation.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    /// Cell matrix at the evaluation (length).
    pub h: Mat2,
    /// Cell velocity gradient (1 / time).
    pub l: Mat2,
    /// Step length: tangential increments are velocity times `dt` (time).
    pub dt: Real,
    /// Largest allowed overlap as a fraction of the smaller radius.
    pub max_overlap_fraction: Real,
    /// Weight of [`Bodies::v_eval`] (0 when unused).
    pub eval_weight: Real,
}

/// Sums over the contacts of one evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ForceStats {
    /// Number of touching contacts.
    pub contacts: usize,
    /// Sum of contact force magnitudes (force).
    pub force_sum: Real,
    /// Largest overlap relative to the smaller radius.
    pub max_overlap_ratio: Real,
}

impl ForceStats {
    /// Adds another set of sums.
    pub fn merge(&mut self, o: &ForceStats) {
        self.contacts += o.contacts;
        self.force_sum += o.force_sum;
        self.max_overlap_ratio = self.max_overlap_ratio.max(o.max_overlap_ratio);
    }
}

/// True when `delta / rmin`, rounded, cannot exceed `max` (a ratio already
/// seen, so at most the overlap limit): then neither the largest ratio nor
/// the limit test changes and the division is skipped. The test is
/// conservative: `t = (max rmin)(1 - 2^-50)` with both roundings is below
/// the exact `max rmin` whenever `t` is a normal number, so `delta < t`
/// gives an exact quotient below `max`, which rounds to at most `max`.
#[inline(always)]
fn below_ratio(delta: Real, rmin: Real, max: Real) -> bool {
    const SHRINK: Real = 1.0 - 1.0 / (1u64 << 50) as Real;
    let t = max * rmin * SHRINK;
    t >= Real::MIN_POSITIVE && delta < t
}

/// True when every index in `pairs` is below `n`: one pass the compiler
/// vectorizes (a running maximum), so that the pair loop's accesses need no
/// bounds checks.
#[inline(always)]
fn indices_below(pairs: &[[u32; 2]], n: usize) -> bool {
    let top = pairs.iter().fold(0u32, |m, p| m.max(p[0]).max(p[1]));
    // Compared as `u32`: cutting `top` to a narrower `usize` could pass an
    // index the loops then read beyond `n`. A count above `u32::MAX` is
    // above every index.
    pairs.is_empty() || u32::try_from(n).map_or(true, |n| top < n)
}

/// Largest history length ([`ContactLaw::HISTORY`]) the force loops
/// support (checked when a law's loop is compiled).
pub(crate) const MAX_HISTORY: usize = 4;

/// The pair loop compiled for the run-time flags `(split, affine,
/// weighted)`, with `SCENE` and `WIDE` given.
macro_rules! pair_loop_for {
    ($scene:literal, $wide:literal, $flags:expr, $args:tt) => {
        match $flags {
            (false, false, false) => pair_loop::<L, false, $scene, false, false, $wide> $args,
            (false, false, true) => pair_loop::<L, false, $scene, false, true, $wide> $args,
            (false, true, false) => pair_loop::<L, false, $scene, true, false, $wide> $args,
            (false, true, true) => pair_loop::<L, false, $scene, true, true, $wide> $args,
            (true, false, false) => pair_loop::<L, true, $scene, false, false, $wide> $args,
            (true, false, true) => pair_loop::<L, true, $scene, false, true, $wide> $args,
            (true, true, false) => pair_loop::<L, true, $scene, true, false, $wide> $args,
            (true, true, true) => pair_loop::<L, true, $scene, true, true, $wide> $args,
        }
    };
}

/// Contact forces for a half pair list (each pair once).
///
/// `pairs[p] = [i, j]` with image shift `shifts[p]`; histories are
/// `L::HISTORY` values per pair in `hist`, updated in place (zeroed when a
/// contact is open); `pair_force[p]` receives `[fn, ft]` (zero when open).
/// Returns [`Status::LengthMismatch`] when an array is shorter than the
/// pair list or the bodies need, [`Status::IndexOutOfRange`] for a pair
/// index beyond the bodies, and [`Status::OverlapTooLarge`] when an
/// overlap exceeds the frame's limit; what was written is then garbage to
/// the caller.
#[allow(clippy::too_many_arguments)]
pub fn pair_forces<L: ContactLaw>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    pairs: &[[u32; 2]],
    shifts: &[Shift],
    hist: &mut [Real],
    pair_force: &mut [[Real; 2]],
    force: &mut [Vec2],
    torque: &mut [Real],
) -> Result<ForceStats> {
    let io = PairIo {
        pairs,
        shifts,
        consts: &[],
        hist_old: &[],
        hist,
        pair_force,
        force,
        torque,
    };
    let flags = (false, fr.l != Mat2::zeros(), fr.eval_weight != 0.0);
    pair_loop_for!(false, false, flags, (law, b, fr, io))
}

/// The pair loop of a scene step: pair constants
/// ([`ContactLaw::pair_constant`]) come from `consts`, computed at the
/// list rebuild, and the histories of the previous step from `hist_old`
/// when given (no copy between the buffers of a transactional step),
/// otherwise from `hist` itself. With `stats` the force magnitudes are
/// summed from `pair_force` after the loop, off its critical path
/// ([`crate::geom::sum_of_norms`]); otherwise `force_sum` is 0. The roots
/// and normals are taken `lanes` at a time (from [`Lanes::detect`]).
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_forces_listed<L: ContactLaw>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    pairs: &[[u32; 2]],
    shifts: &[Shift],
    consts: &[Real],
    hist_old: Option<&[Real]>,
    hist: &mut [Real],
    pair_force: &mut [[Real; 2]],
    force: &mut [Vec2],
    torque: &mut [Real],
    stats: bool,
    lanes: Lanes,
) -> Result<ForceStats> {
    if consts.len() < pairs.len() || pair_force.len() < pairs.len() {
        return Err(Status::LengthMismatch);
    }
    let io = PairIo {
        pairs,
        shifts,
        consts,
        hist_old: hist_old.unwrap_or(&[]),
        hist,
        pair_force,
        force,
        torque,
    };
    // The old histories' length is checked in the loop.
    let flags = (
        hist_old.is_some(),
        fr.l != Mat2::zeros(),
        fr.eval_weight != 0.0,
    );
    // Elsewhere only one width exists.
    #[cfg(not(target_arch = "x86_64"))]
    let _ = lanes;
    let mut st = match lanes {
        // SAFETY: `Four` comes from `Lanes::detect`, which found AVX
        // (directly, or through `Scene::set_lanes`, which checks it).
        #[cfg(target_arch = "x86_64")]
        Lanes::Four => unsafe { listed_avx(law, b, fr, io, flags)? },
        _ => pair_loop_for!(true, false, flags, (law, b, fr, io))?,
    };
    if stats {
        // Pairs apart hold zeros, which add nothing.
        st.force_sum = crate::geom::sum_of_norms(&pair_force[..pairs.len()]);
    }
    Ok(st)
}

/// The scene's pair loops compiled for AVX, so that the four-lane roots
/// and normals are inlined: a call inside the loop would make it keep its
/// values where the call cannot clobber them (the stack, for the floating
/// point ones). The other instructions are the same operations in another
/// encoding, so the results are the same bits. The caller makes sure the
/// processor has AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn listed_avx<L: ContactLaw>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    io: PairIo,
    flags: (bool, bool, bool),
) -> Result<ForceStats> {
    pair_loop_for!(true, true, flags, (law, b, fr, io))
}

/// The arrays of one pair loop.
struct PairIo<'a, 'b> {
    pairs: &'a [[u32; 2]],
    shifts: &'a [Shift],
    consts: &'a [Real],
    hist_old: &'a [Real],
    hist: &'b mut [Real],
    pair_force: &'b mut [[Real; 2]],
    force: &'b mut [Vec2],
    torque: &'b mut [Real],
}

/// The pair loop. With `SPLIT` the old histories come from `hist_old`,
/// otherwise from `hist` itself. With `SCENE` the pair constants come from
/// `consts` and the caller sums the force magnitudes; otherwise the law
/// computes the constants and the loop sums the force magnitudes itself.
/// Without `AFFINE` the cell's velocity gradient is zero and its term of
/// the relative velocity, `L b`, is left out (it would add zeros). With
/// `WEIGHTED` the dashpots see `v + eval_weight v_eval` (the frame's weight
/// is not 0), otherwise `v`. With `WIDE` (only inside [`listed_avx`]) the
/// roots and normals are taken four at a time, otherwise
/// [`Lanes::baseline`] at a time.
///
/// Every array is cut to the length the loop indexes and every pair index
/// is checked against the body count before the passes. Each contact
/// updates the force and torque arrays of both disks in place, with no
/// branch: holding `i`'s sums in registers over a run of pairs sharing `i`
/// needs a test for the end of the run, which is as unpredictable as the
/// run lengths and mispredicted about once per disk and step
/// (docs/PERFORMANCE.md, fifth round).
#[inline(always)]
fn pair_loop<
    L: ContactLaw,
    const SPLIT: bool,
    const SCENE: bool,
    const AFFINE: bool,
    const WEIGHTED: bool,
    const WIDE: bool,
>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    io: PairIo,
) -> Result<ForceStats> {
    const { assert!(L::HISTORY <= MAX_HISTORY) };
    let hl = L::HISTORY;
    let n = b.x.len();
    let np = io.pairs.len();
    if io.shifts.len() < np
        || io.hist.len() < np * hl
        || io.pair_force.len() < np
        || b.v.len() < n
        || (WEIGHTED && b.v_eval.len() < n)
        || (SPLIT && io.hist_old.len() < np * hl)
        || b.omega.len() < n
        || b.radius.len() < n
        || b.inv_mass.len() < n
        || io.force.len() < n
        || io.torque.len() < n
    {
        return Err(Status::LengthMismatch);
    }
    let (x, v, omega, radius, inv_mass) = (
        &b.x[..n],
        &b.v[..n],
        &b.omega[..n],
        &b.radius[..n],
        &b.inv_mass[..n],
    );
    // Of length `n` either way (unread unless weighted), so that one test
    // of an index against `n` covers it with the other arrays.
    let v_eval = if WEIGHTED { &b.v_eval[..n] } else { v };
    let (force, torque) = (&mut io.force[..n], &mut io.torque[..n]);
    let pairs = io.pairs;
    let (shifts, pair_force) = (&io.shifts[..np], &mut io.pair_force[..np]);
    // Cut to `np` histories, so that one test of a pair index against `np`
    // covers them with the other pair arrays.
    let hist = &mut io.hist[..np * hl];
    let hist_old = if SPLIT { &io.hist_old[..np * hl] } else { &[] };
    let consts = if SCENE { &io.consts[..np] } else { &[] };
    let (h00, h01, h10, h11) = (fr.h[(0, 0)], fr.h[(0, 1)], fr.h[(1, 0)], fr.h[(1, 1)]);
    let (l00, l01, l10, l11) = (fr.l[(0, 0)], fr.l[(0, 1)], fr.l[(1, 0)], fr.l[(1, 1)]);
    if !indices_below(pairs, n) {
        return Err(Status::IndexOutOfRange);
    }
    let mut st = ForceStats::default();
    // Pairs go in chunks through three passes: distances (which pairs
    // touch), the roots and divisions of the touching ones, then their
    // overlaps, the law and the forces, which so never wait on those long
    // latencies.
    // A candidate is its pair index and a column entry (branch vector and
    // squared distance; only what pass 1 computed: the indices and radii
    // are read again in pass 3, from lines pass 1 has just brought in).
    let mut cand = [0usize; CHUNK];
    let mut cols = Columns::new();
    let mut p0 = 0;
    while p0 < np {
        let p1 = (p0 + CHUNK).min(np);
        // Pass 1, distances: a candidate is written for every pair and
        // counted only when the disks touch, so that the unpredictable
        // touching test is not a branch. Every pair's recorded force is
        // zeroed here (a touching pair's is written again in pass 3), and so
        // is the history of each pair that does not touch.
        let mut nc = 0;
        for p in p0..p1 {
            let [i, j] = pairs[p];
            let (i, j) = (i as usize, j as usize);
            // SAFETY: every index of `pairs` was found below `n` above.
            if i >= n || j >= n {
                unsafe { core::hint::unreachable_unchecked() }
            }
            let ri = radius[i];
            let rj = radius[j];
            let sh = shifts[p];
            let (xi, xj) = (x[i], x[j]);
            // b = (x_j + h n) - x_i; an interior pair (n = 0) adds nothing.
            let (bx, by) = if sh == [0, 0] {
                (xj.x - xi.x, xj.y - xi.y)
            } else {
                let (n0, n1) = (sh[0] as Real, sh[1] as Real);
                (
                    (xj.x + (h00 * n0 + h01 * n1)) - xi.x,
                    (xj.y + (h10 * n0 + h11 * n1)) - xi.y,
                )
            };
            let d2 = bx * bx + by * by;
            let rs = ri + rj;
            // Not `d2 < rs * rs`: a NaN goes on as touching, to be caught
            // as a non-finite state after the step.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let touching = !(d2 >= rs * rs);
            // `nc < CHUNK` always; the mask only spares the bounds check.
            let c = nc & (CHUNK - 1);
            cand[c] = p;
            (cols.b[c], cols.d2[c]) = ([bx, by], d2);
            nc += touching as usize;
            pair_force[p] = [0.0, 0.0];
            // The scene's histories go to a buffer of their own, so every
            // one may be zeroed; the caller's are read back in pass 3.
            if SPLIT || !touching {
                for v in &mut hist[p * hl..(p + 1) * hl] {
                    *v = 0.0;
                }
            }
        }
        // Pass 2, the roots and the normals of the touching pairs, several
        // lanes at a time (the divider is the limit here).
        #[cfg(target_arch = "x86_64")]
        if WIDE {
            // SAFETY: a `WIDE` loop runs inside `listed_avx` only, whose
            // callers found AVX.
            unsafe { cols.four(nc) }
        } else {
            cols.roots_and_normals(nc, Lanes::baseline());
        }
        #[cfg(not(target_arch = "x86_64"))]
        cols.roots_and_normals(nc, Lanes::baseline());
        // Pass 3: the overlaps and lever arms, the law and the forces.
        let (cand, b, nrm, dist) = (&cand[..nc], &cols.b[..nc], &cols.n[..nc], &cols.d[..nc]);
        for k in 0..nc {
            let p = cand[k];
            let [bx, by] = b[k];
            let [nx, ny] = nrm[k];
            let d = dist[k];
            let [i, j] = pairs[p];
            let (i, j) = (i as usize, j as usize);
            // SAFETY: pass 1 wrote the first `nc` candidates, each a pair
            // index of this chunk, below `np`; every index of `pairs` was
            // found below `n` above. So the accesses below, all to arrays
            // of length `n` or `np`, need no bounds checks.
            if p >= np || i >= n || j >= n {
                unsafe { core::hint::unreachable_unchecked() }
            }
            let (ri, rj) = (radius[i], radius[j]);
            let delta = (ri + rj) - d;
            let rmin = if ri < rj { ri } else { rj };
            if d == 0.0 {
                return Err(Status::OverlapTooLarge);
            }
            if !below_ratio(delta, rmin, st.max_overlap_ratio) {
                let ratio = delta / rmin;
                if ratio > fr.max_overlap_fraction {
                    return Err(Status::OverlapTooLarge);
                }
                if ratio > st.max_overlap_ratio {
                    st.max_overlap_ratio = ratio;
                }
            }
            let (rho_i, rho_j) = (ri - 0.5 * delta, rj - 0.5 * delta);
            // t = perp(n) = (-ny, nx).
            let (vi, vj) = (v[i], v[j]);
            let (mut dvx, mut dvy) = (vj.x - vi.x, vj.y - vi.y);
            if AFFINE {
                dvx += l00 * bx + l01 * by;
                dvy += l10 * bx + l11 * by;
            }
            let (mut dvex, mut dvey) = (dvx, dvy);
            if WEIGHTED {
                let (ei, ej) = (v_eval[i], v_eval[j]);
                dvex += (ej.x - ei.x) * fr.eval_weight;
                dvey += (ej.y - ei.y) * fr.eval_weight;
            }
            let inv_m = inv_mass[i] + inv_mass[j];
            // Dropped by the compiler when the law does not read it.
            let effective_mass = if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 };
            let k = ContactKinematics {
                overlap: delta,
                normal_velocity: dvex * nx + dvey * ny,
                tangential_velocity: (dvx * -ny + dvy * nx) - rho_i * omega[i] - rho_j * omega[j],
                effective_mass,
                pair_constant: if SCENE {
                    consts[p]
                } else {
                    law.pair_constant(effective_mass)
                },
                dt: fr.dt,
            };
            let mut hbuf = [0.0; MAX_HISTORY];
            let hb = &mut hbuf[..hl];
            if SPLIT {
                hb.copy_from_slice(&hist_old[p * hl..(p + 1) * hl]);
            } else {
                hb.copy_from_slice(&hist[p * hl..(p + 1) * hl]);
            }
            let c = law.force(&k, hb);
            hist[p * hl..(p + 1) * hl].copy_from_slice(hb);
            pair_force[p] = [c.normal, c.tangential];
            // f_j = fn n + ft t.
            let fx = nx * c.normal + -ny * c.tangential;
            let fy = ny * c.normal + nx * c.tangential;
            // Without a tangential force the torques are skipped: every
            // term would be a zero, and the sums never hold a negative zero
            // (they start at +0 and `x - x = +0`), so adding it changes no
            // bit.
            force[i].x -= fx;
            force[i].y -= fy;
            force[j].x += fx;
            force[j].y += fy;
            if L::TANGENTIAL {
                torque[i] -= rho_i * c.tangential;
                torque[j] -= rho_j * c.tangential;
            }
            if !SCENE {
                st.force_sum += sqrt(c.normal * c.normal + c.tangential * c.tangential);
            }
            st.contacts += 1;
        }
        p0 = p1;
    }
    Ok(st)
}

/// Contact forces between disks and walls (lines or segments with their end
/// points, [`Wall::contact`]). `pairs[p] = [i, w]` (particle, wall); the
/// wall plays the part of `i` in the sign conventions (the normal points
/// from the wall into the disk, the disk is `j`), and its velocity is the
/// wall's at the contact. The force each wall receives is added into
/// `wall_force`.
#[allow(clippy::too_many_arguments)]
pub fn wall_forces<L: ContactLaw>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    walls: &[Wall],
    pairs: &[[u32; 2]],
    hist: &mut [Real],
    pair_force: &mut [[Real; 2]],
    force: &mut [Vec2],
    torque: &mut [Real],
    wall_force: &mut [Vec2],
) -> Result<ForceStats> {
    let hl = L::HISTORY;
    let mut st = ForceStats::default();
    for (p, pair) in pairs.iter().enumerate() {
        let i = pair[0] as usize;
        let w = &walls[pair[1] as usize];
        let r = b.radius[i];
        let wc = w.contact(b.x[i]);
        let d = wc.distance;
        let hp = &mut hist[p * hl..(p + 1) * hl];
        if d >= r {
            hp.fill(0.0);
            pair_force[p] = [0.0, 0.0];
            continue;
        }
        let delta = r - d;
        let ratio = delta / r;
        if ratio > fr.max_overlap_fraction {
            return Err(Status::OverlapTooLarge);
        }
        if ratio > st.max_overlap_ratio {
            st.max_overlap_ratio = ratio;
        }
        let nrm = wc.normal;
        let tan = Vec2::new(-nrm.y, nrm.x);
        let rho = r - 0.5 * delta;
        // The disk is `j`; its contact point is at -rho n from its centre.
        let dv = b.v[i] - w.velocity_at(&wc);
        let mut dve = dv;
        if fr.eval_weight != 0.0 {
            dve += b.v_eval[i] * fr.eval_weight;
        }
        let effective_mass = if b.inv_mass[i] > 0.0 {
            1.0 / b.inv_mass[i]
        } else {
            0.0
        };
        let k = ContactKinematics {
            overlap: delta,
            normal_velocity: dve.dot(&nrm),
            tangential_velocity: dv.dot(&tan) - rho * b.omega[i],
            effective_mass,
            pair_constant: law.pair_constant(effective_mass),
            dt: fr.dt,
        };
        let c = law.force(&k, hp);
        pair_force[p] = [c.normal, c.tangential];
        let fj = nrm * c.normal + tan * c.tangential;
        force[i] += fj;
        torque[i] -= rho * c.tangential;
        wall_force[pair[1] as usize] -= fj;
        st.contacts += 1;
        st.force_sum += sqrt(c.normal * c.normal + c.tangential * c.tangential);
    }
    Ok(st)
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::*;
    use crate::contact::LinearCoulomb;
    use alloc::vec;
    use alloc::vec::Vec;

    /// A chain of touching disks along x, `n` of them, listed as the pairs
    /// `(k, k + 1)`; the index of the last pair's `j` replaced by `last_j`.
    fn chain_forces(n: usize, last_j: u32) -> Result<ForceStats> {
        let x: Vec<Vec2> = (0..n).map(|k| Vec2::new(0.9 * k as Real, 0.0)).collect();
        let v = vec![Vec2::zeros(); n];
        let (omega, radius, inv_mass) = (vec![0.0; n], vec![0.5; n], vec![1.0; n]);
        let b = Bodies {
            x: &x,
            v: &v,
            v_eval: &[],
            omega: &omega,
            radius: &radius,
            inv_mass: &inv_mass,
        };
        let fr = Frame {
            h: Mat2::identity() * 1e3,
            l: Mat2::zeros(),
            dt: 1e-3,
            max_overlap_fraction: 0.5,
            eval_weight: 0.0,
        };
        let mut pairs: Vec<[u32; 2]> = (0..n as u32 - 1).map(|k| [k, k + 1]).collect();
        pairs.last_mut().unwrap()[1] = last_j;
        let np = pairs.len();
        let shifts = vec![[0, 0]; np];
        let (mut hist, mut pf) = (vec![0.0; np], vec![[0.0; 2]; np]);
        let (mut f, mut t) = (vec![Vec2::zeros(); n], vec![0.0; n]);
        let law = LinearCoulomb {
            kn: 1e3,
            kt: 1e3,
            mu: 0.5,
            damping_ratio: 0.0,
        };
        pair_forces(
            &law, &b, &fr, &pairs, &shifts, &mut hist, &mut pf, &mut f, &mut t,
        )
    }

    #[test]
    fn an_index_beyond_the_bodies_is_refused_in_any_chunk() {
        // Several chunks of pairs; the bad index in the last one.
        let n = 3 * CHUNK + 5;
        let good = chain_forces(n, n as u32 - 1).unwrap();
        assert_eq!(good.contacts, n - 1);
        assert_eq!(chain_forces(n, n as u32), Err(Status::IndexOutOfRange));
        assert_eq!(chain_forces(n, u32::MAX), Err(Status::IndexOutOfRange));
    }
}

//! Stateless kernels on the caller's arrays: what a host code that owns
//! its particles and neighbour lists (LAMMPS, LIGGGHTS) calls.
//!
//! Every kernel validates all of its inputs before it writes anything: on
//! any error code the caller's arrays are exactly as they were.

use super::boundary::{disjoint, finite, guard, input, out, range};
use super::types::{
    dem2d_contact_law, dem2d_slice_f64, dem2d_slice_i32, dem2d_slice_mut_f64, dem2d_slice_u32,
    mat2, pairs_of, rows, vec2s, vec2s_mut,
};
use crate::contact::ContactLaw;
use crate::forces::{pair_forces, Bodies, ForceStats, Frame};
use crate::geom::{outer, shift_vec, sqrt, Mat2, Real, Shift, Vec2};
use crate::integrate::{Damping, Integrator};
use crate::scene::ContactModel;
use crate::status::{Result, Status};
use crate::timestep::pair_critical_step;

/// The frame of one contact-force evaluation.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_frame {
    /// Cell matrix, row-major `{h11, h12, h21, h22}`; its columns are the
    /// cell vectors (length). The image of `j` under shift `n` sits at
    /// `x_j + h n`; unused (any finite value) when every shift is zero.
    pub h: [f64; 4],
    /// Cell velocity gradient `L[p][q] = dv_p / dx_q`, row-major (1 / time);
    /// the relative velocity at a contact is `v_j - v_i + L b`. Zero for an
    /// open domain or when `v` holds full velocities.
    pub l: [f64; 4],
    /// Step length (time, >= 0): tangential springs are incremented by the
    /// relative tangential velocity times `dt`; 0 evaluates without
    /// incrementing.
    pub dt: f64,
    /// Largest allowed overlap as a fraction of the smaller radius (> 0;
    /// 0.5 is the scene's default). A larger overlap is refused with
    /// `DEM2D_STATUS_OVERLAP_TOO_LARGE`.
    pub max_overlap_fraction: f64,
}

/// The particles a contact-force evaluation reads; `n = radius.len`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_bodies {
    /// Positions `x0, y0, x1, y1, ...` (`2 n`, length).
    pub x: dem2d_slice_f64,
    /// Velocities `vx0, vy0, ...` (`2 n`, length / time): the motion that
    /// increments the tangential springs and is seen by the dashpots.
    pub v: dem2d_slice_f64,
    /// Spins, counter-clockwise positive (`n`, 1 / time).
    pub omega: dem2d_slice_f64,
    /// Radii (`n`, length, > 0).
    pub radius: dem2d_slice_f64,
    /// Inverse masses (`n`, 1 / mass, > 0).
    pub inv_mass: dem2d_slice_f64,
}

/// A half pair list (each pair once): `np = pairs.len / 2`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_pair_list {
    /// Particle indices `i0, j0, i1, j1, ...` (`2 np`, each `< n`).
    pub pairs: dem2d_slice_u32,
    /// Image shifts `n0x, n0y, n1x, n1y, ...` (`2 np`), or empty when every
    /// shift is zero (an open domain, or ghost particles as in LAMMPS).
    pub shifts: dem2d_slice_i32,
}

/// Sums over the contacts of one evaluation.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct dem2d_force_stats {
    /// Touching contacts.
    pub contacts: usize,
    /// Sum of the contact force magnitudes (force).
    pub force_sum: f64,
    /// Largest overlap over the smaller radius.
    pub max_overlap_ratio: f64,
}

/// Parameters of the stateless integration kernels.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_integrate_params {
    /// `DEM2D_INTEGRATOR_VELOCITY_VERLET` (0), `_SYMPLECTIC_EULER` (1) or
    /// `_FORWARD_EULER` (2).
    pub integrator: i32,
    /// Time step (time, > 0).
    pub dt: f64,
    /// Gravity, added in `dem2d_integrate_kick` (length / time^2).
    pub gravity: [f64; 2],
    /// Cell velocity gradient, row-major (1 / time): the drift maps
    /// `x' = o + (I + dt L)(x - o) + dt v` with `v` the fluctuating
    /// velocity. Zero for plain `x' = x + dt v`.
    pub l: [f64; 4],
    /// The point `o` the cell deforms about (length).
    pub origin: [f64; 2],
    /// Local (PFC) damping coefficient in `[0, 1)`.
    pub local_damping: f64,
    /// Global viscous damping rate (1 / time, >= 0).
    pub viscous_damping: f64,
}

/// Zero shifts for pair lists given without shifts, fed in chunks.
const ZERO_CHUNK: usize = 64;
static ZERO_SHIFTS: [Shift; ZERO_CHUNK] = [[0, 0]; ZERO_CHUNK];

/// The validated particle view.
struct BodiesIn<'a> {
    x: &'a [Vec2],
    v: &'a [Vec2],
    omega: &'a [Real],
    radius: &'a [Real],
    inv_mass: &'a [Real],
}

/// Caller's obligations:
/// The slices of `b` must be valid as their documentation says.
unsafe fn bodies_in<'a>(b: &dem2d_bodies) -> Result<BodiesIn<'a>> {
    // SAFETY: forwarded contract.
    let (x, v, omega, radius, inv_mass) = unsafe {
        (
            b.x.get()?,
            b.v.get()?,
            b.omega.get()?,
            b.radius.get()?,
            b.inv_mass.get()?,
        )
    };
    let n = radius.len();
    if omega.len() != n || inv_mass.len() != n {
        return Err(Status::LengthMismatch);
    }
    let (x2, v2) = (vec2s(x, n)?, vec2s(v, n)?);
    for s in [x, v, omega, radius, inv_mass] {
        finite(s)?;
    }
    if radius.iter().chain(inv_mass).any(|r| *r <= 0.0) {
        return Err(Status::NonPositiveValue);
    }
    Ok(BodiesIn {
        x: x2,
        v: v2,
        omega,
        radius,
        inv_mass,
    })
}

/// Pairs and shifts, validated against `n` particles.
fn pairs_in<'a>(
    pairs: &'a [u32],
    shifts: &'a [i32],
    n: usize,
) -> Result<(&'a [[u32; 2]], &'a [Shift])> {
    let p = pairs_of(pairs)?;
    let s = pairs_of(shifts)?;
    if !s.is_empty() && s.len() != p.len() {
        return Err(Status::LengthMismatch);
    }
    for (k, &[i, j]) in p.iter().enumerate() {
        if i as usize >= n || j as usize >= n {
            return Err(Status::IndexOutOfRange);
        }
        if i == j && (s.is_empty() || s[k] == [0, 0]) {
            return Err(Status::SelfContact);
        }
    }
    Ok((p, s))
}

/// The overlap test of the force loop, run before it so that a refused
/// evaluation writes nothing (the same arithmetic, so the same verdict).
fn check_overlaps(
    b: &BodiesIn,
    h: &Mat2,
    pairs: &[[u32; 2]],
    shifts: &[Shift],
    max_fraction: Real,
) -> Result<()> {
    for (p, &[i, j]) in pairs.iter().enumerate() {
        let (i, j) = (i as usize, j as usize);
        let n = crate::geom::shift_at(shifts, p);
        let (ri, rj) = (b.radius[i], b.radius[j]);
        let branch = b.x[j] + shift_vec(h, n) - b.x[i];
        let d2 = branch.x * branch.x + branch.y * branch.y;
        let rs = ri + rj;
        if d2 >= rs * rs {
            continue;
        }
        let d = sqrt(d2);
        let rmin = if ri < rj { ri } else { rj };
        if (rs - d) / rmin > max_fraction || d == 0.0 {
            return Err(Status::OverlapTooLarge);
        }
    }
    Ok(())
}

/// Magnitudes up to which no force, torque or history of a linear law can
/// overflow: each is a product of at most five inputs (or of a mass and a
/// stiffness under a root), shifts add at most `2^32` cell vectors, and a
/// sum over `2^64` pairs of values below `1e180` is still finite.
const MODERATE: Real = 1.0e30;

/// The larger of `m` and `|x|`, NaN when either is (`f64::max` would drop
/// a NaN).
fn top(m: Real, x: Real) -> Real {
    if x.abs() > m || x.is_nan() {
        x.abs()
    } else {
        m
    }
}

fn max_abs(v: &[Real]) -> Real {
    v.iter().fold(0.0, |m, x| top(m, *x))
}

fn max_abs2(v: &[Vec2]) -> Real {
    v.iter().fold(0.0, |m, x| top(top(m, x.x), x.y))
}

/// True when every input of a force evaluation is within [`MODERATE`]
/// (and every mass too): then every result is finite, with no need to
/// compute it twice.
fn moderate(
    m: &ContactModel,
    b: &BodiesIn,
    fr: &dem2d_frame,
    hist: &[Real],
    f: &[Vec2],
    t: &[Real],
) -> bool {
    let law = match m {
        ContactModel::Frictionless(l) => l.kn,
        ContactModel::LinearCoulomb(l) => l.kn.max(l.kt).max(l.mu),
    };
    let largest = [
        law,
        max_abs(&fr.h),
        max_abs(&fr.l),
        fr.dt,
        max_abs2(b.x),
        max_abs2(b.v),
        max_abs(b.omega),
        max_abs(b.radius),
        max_abs(b.inv_mass),
        max_abs(hist),
        max_abs2(f),
        max_abs(t),
    ]
    .iter()
    .fold(0.0, |a, x| top(a, *x));
    let smallest = b.inv_mass.iter().fold(Real::INFINITY, |a, x| a.min(*x));
    largest <= MODERATE && smallest >= 1.0 / MODERATE
}

/// Evaluates every pair alone into temporaries and refuses with
/// `NON_FINITE_STATE` when a result, or a bound on the sums of forces and
/// torques the real evaluation adds up, is not finite: the slow path of an
/// evaluation whose inputs are not [`moderate`]; the caller's arrays are
/// not touched.
#[allow(clippy::too_many_arguments)]
fn probe_forces<L: ContactLaw>(
    law: &L,
    b: &BodiesIn,
    fr: &Frame,
    pairs: &[[u32; 2]],
    shifts: &[Shift],
    hist: &[Real],
    f: &[Vec2],
    t: &[Real],
) -> Result<()> {
    let hl = L::HISTORY;
    let (mut sum_f, mut sum_t): (Real, Real) = (0.0, 0.0);
    for (p, &[i, j]) in pairs.iter().enumerate() {
        let n = crate::geom::shift_at(shifts, p);
        let (i, j) = (i as usize, j as usize);
        let m = if i == j { 1 } else { 2 };
        let x = [b.x[i], b.x[j]];
        let v = [b.v[i], b.v[j]];
        let w = [b.omega[i], b.omega[j]];
        let r = [b.radius[i], b.radius[j]];
        let im = [b.inv_mass[i], b.inv_mass[j]];
        let mut h = [0.0; crate::forces::MAX_HISTORY];
        h[..hl].copy_from_slice(&hist[p * hl..(p + 1) * hl]);
        let (mut pf, mut lf, mut lt) = ([[0.0; 2]; 1], [Vec2::zeros(); 2], [0.0; 2]);
        let one = Bodies {
            x: &x[..m],
            v: &v[..m],
            v_eval: &[],
            omega: &w[..m],
            radius: &r[..m],
            inv_mass: &im[..m],
        };
        let pair = [[0, (m - 1) as u32]];
        pair_forces(
            law,
            &one,
            fr,
            &pair,
            &[n],
            &mut h[..hl],
            &mut pf,
            &mut lf[..m],
            &mut lt[..m],
        )?;
        let (a, c, d) = (max_abs(&h[..hl]), max_abs(&pf[0]), max_abs2(&lf[..m]));
        if !(a.is_finite() && c.is_finite() && d.is_finite()) {
            return Err(Status::NonFiniteState);
        }
        sum_f += 2.0 * d;
        sum_t += max_abs(&lt[..m]) * 2.0;
    }
    let bound = (max_abs2(f) + sum_f).max(max_abs(t) + sum_t);
    if bound.is_nan() || bound > Real::MAX / 4.0 {
        return Err(Status::NonFiniteState);
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn run_forces<L: ContactLaw>(
    law: &L,
    b: &Bodies,
    fr: &Frame,
    pairs: &[[u32; 2]],
    shifts: &[Shift],
    hist: &mut [Real],
    pf: &mut [[Real; 2]],
    force: &mut [Vec2],
    torque: &mut [Real],
) -> Result<ForceStats> {
    if !shifts.is_empty() {
        return pair_forces(law, b, fr, pairs, shifts, hist, pf, force, torque);
    }
    let hl = L::HISTORY;
    let mut st = ForceStats::default();
    for (c, (p, f)) in pairs
        .chunks(ZERO_CHUNK)
        .zip(pf.chunks_mut(ZERO_CHUNK))
        .enumerate()
    {
        let start = c * ZERO_CHUNK * hl;
        let h = &mut hist[start..start + p.len() * hl];
        let s = pair_forces(law, b, fr, p, &ZERO_SHIFTS[..p.len()], h, f, force, torque)?;
        st.merge(&s);
    }
    Ok(st)
}

/// Number of history values per contact the law stores, into `*len` (0
/// frictionless, 1 linear Coulomb): the history array of
/// `dem2d_contact_forces` holds `len` values per pair.
///
/// Ownership: both pointers are borrowed for the call; NULL gives
/// `DEM2D_STATUS_NULL_POINTER`. Invalid parameters give their codes.
/// Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_contact_law_history_len(
    law: *const dem2d_contact_law,
    len: *mut usize,
) -> Status {
    guard(|| {
        // SAFETY: checked non-null, borrowed for the call.
        let m = unsafe { *input(law)? }.to_model()?;
        // SAFETY: checked non-null.
        unsafe { *out(len)? = m.history_len() };
        Ok(())
    })
}

/// Contact forces of a caller pair list, added into the caller's force and
/// torque arrays (zero them first for a fresh evaluation).
///
/// For pair `p = (i, j)` with shift `n`: branch `b = x_j + h n - x_i`,
/// normal `b / |b|` from `i` to `j`, tangent its +90 degree rotation. The
/// force on `j` is `fn * normal + ft * tangent`, on `i` its opposite;
/// torques use the lever arms `r - overlap / 2`. Dashpots see the given
/// velocities `v` (for velocity Verlet in a host code, its half-step
/// velocity, as LAMMPS does).
///
/// Arrays (`n = bodies.radius.len`, `np = pairs.pairs.len / 2`,
/// `hl` from `dem2d_contact_law_history_len`):
/// - `history` (`np * hl`, in and out): the law's history of each pair,
///   zeros for a new contact; updated in place, zeroed for open pairs. The
///   caller keeps it with its pair list (and must carry values over when
///   it rebuilds the list).
/// - `pair_force` (`2 np`, out): `fn, ft` of each pair (zeros when open).
/// - `force` (`2 n`, in and out), `torque` (`n`, in and out): accumulated.
/// - `stats` (may be NULL): the evaluation's sums.
///
/// Errors (nothing written): NULL pointers, wrong lengths
/// (`DEM2D_STATUS_LENGTH_MISMATCH`), indices `>= n`
/// (`INDEX_OUT_OF_RANGE`), `i == j` with a zero shift (`SELF_CONTACT`),
/// NaN or infinity in any input (`NON_FINITE_INPUT`), radii or inverse
/// masses `<= 0` (`NON_POSITIVE_VALUE`), `dt < 0` or a bad law
/// (`INVALID_ARGUMENT`), an output overlapping another array
/// (`INVALID_ARGUMENT`), an overlap beyond the limit
/// (`OVERLAP_TOO_LARGE`), a force, torque or history that would not be
/// finite (`NON_FINITE_STATE`). Inputs up to `1e30` in magnitude (masses
/// included) always give finite results; beyond, every pair is first
/// evaluated alone into temporaries (twice the cost) to decide this.
///
/// Ownership: every pointer, including those inside the structs, is
/// borrowed for the call only; the caller allocates and frees everything.
/// Thread-safe (no global state) as long as two calls do not write the
/// same arrays.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_contact_forces(
    law: *const dem2d_contact_law,
    frame: *const dem2d_frame,
    bodies: *const dem2d_bodies,
    pairs: *const dem2d_pair_list,
    history: dem2d_slice_mut_f64,
    pair_force: dem2d_slice_mut_f64,
    force: dem2d_slice_mut_f64,
    torque: dem2d_slice_mut_f64,
    stats: *mut dem2d_force_stats,
) -> Status {
    guard(|| {
        // SAFETY: every pointer per the contract above.
        let (model, fr, bd, pl) = unsafe {
            (
                *input(law)?,
                *input(frame)?,
                *input(bodies)?,
                *input(pairs)?,
            )
        };
        let model = model.to_model()?;
        finite(&fr.h)?;
        finite(&fr.l)?;
        finite(&[fr.dt, fr.max_overlap_fraction])?;
        if fr.dt < 0.0 || fr.max_overlap_fraction <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        // SAFETY: per the contract.
        let b = unsafe { bodies_in(&bd)? };
        let n = b.radius.len();
        // SAFETY: per the contract.
        let (p_raw, s_raw) = unsafe { (pl.pairs.get()?, pl.shifts.get()?) };
        let (prs, shf) = pairs_in(p_raw, s_raw, n)?;
        let np = prs.len();
        // SAFETY: per the contract; aliasing is checked below before use.
        let (hist, pf, f, t) = unsafe {
            (
                history.get()?,
                pair_force.get()?,
                force.get()?,
                torque.get()?,
            )
        };
        let hl = model.history_len();
        if hist.len() != np * hl || pf.len() != 2 * np || t.len() != n {
            return Err(Status::LengthMismatch);
        }
        let ins = [
            range(b.x),
            range(b.v),
            range(b.omega),
            range(b.radius),
            range(b.inv_mass),
            range(p_raw),
            range(s_raw),
        ];
        disjoint(&[range(hist), range(pf), range(f), range(t)], &ins)?;
        let f = vec2s_mut(f, n)?;
        finite(hist)?;
        finite(t)?;
        if !f.iter().all(|v| v.x.is_finite() && v.y.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        let h = mat2(&fr.h);
        check_overlaps(&b, &h, prs, shf, fr.max_overlap_fraction)?;
        let frame = Frame {
            h,
            l: mat2(&fr.l),
            dt: fr.dt,
            max_overlap_fraction: fr.max_overlap_fraction,
            eval_weight: 0.0,
        };
        let bodies = Bodies {
            x: b.x,
            v: b.v,
            v_eval: &[],
            omega: b.omega,
            radius: b.radius,
            inv_mass: b.inv_mass,
        };
        if !moderate(&model, &b, &fr, hist, f, t) {
            match model {
                ContactModel::Frictionless(l) => {
                    probe_forces(&l, &b, &frame, prs, shf, hist, f, t)?
                }
                ContactModel::LinearCoulomb(l) => {
                    probe_forces(&l, &b, &frame, prs, shf, hist, f, t)?
                }
            }
        }
        // SAFETY: `[f64; 2]` has the layout of two consecutive doubles.
        let pf2 = unsafe { core::slice::from_raw_parts_mut(pf.as_mut_ptr() as *mut [Real; 2], np) };
        let st = match model {
            ContactModel::Frictionless(l) => {
                run_forces(&l, &bodies, &frame, prs, shf, hist, pf2, f, t)?
            }
            ContactModel::LinearCoulomb(l) => {
                run_forces(&l, &bodies, &frame, prs, shf, hist, pf2, f, t)?
            }
        };
        if !stats.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe {
                *stats = dem2d_force_stats {
                    contacts: st.contacts,
                    force_sum: st.force_sum,
                    max_overlap_ratio: st.max_overlap_ratio,
                }
            };
        }
        Ok(())
    })
}

/// Validated integration parameters.
struct IntegrateIn {
    integrator: Integrator,
    dt: Real,
    gravity: Vec2,
    m: Mat2,
    origin: Vec2,
    damping: Damping,
}

fn integrate_in(p: &dem2d_integrate_params) -> Result<IntegrateIn> {
    let integrator = Integrator::from_raw(p.integrator)?;
    finite(&p.gravity)?;
    finite(&p.l)?;
    finite(&p.origin)?;
    finite(&[p.dt])?;
    if p.dt <= 0.0 {
        return Err(Status::InvalidArgument);
    }
    let damping = Damping {
        local: p.local_damping,
        viscous: p.viscous_damping,
    };
    damping.validate()?;
    Ok(IntegrateIn {
        integrator,
        dt: p.dt,
        gravity: Vec2::new(p.gravity[0], p.gravity[1]),
        m: Mat2::identity() + mat2(&p.l) * p.dt,
        origin: Vec2::new(p.origin[0], p.origin[1]),
        damping,
    })
}

/// Evaluates `one` for every index twice over the arrays in `state`: first
/// only to sum `check` of the results, then, when that sum is finite, to
/// `write` each result; a non-finite result (`NON_FINITE_STATE`) so
/// leaves every array as it was.
fn all_or_nothing<S, T>(
    state: &mut S,
    n: usize,
    one: impl Fn(&S, usize) -> T,
    check: impl Fn(&T) -> Real,
    write: impl Fn(&mut S, usize, T),
) -> Result<()> {
    let mut sum: Real = 0.0;
    for k in 0..n {
        sum += check(&one(state, k));
    }
    if !sum.is_finite() {
        return Err(Status::NonFiniteState);
    }
    for k in 0..n {
        let r = one(state, k);
        write(state, k, r);
    }
    Ok(())
}

fn positive(v: &[f64]) -> Result<()> {
    finite(v)?;
    if v.iter().any(|x| *x <= 0.0) {
        return Err(Status::NonPositiveValue);
    }
    Ok(())
}

/// First half of a step over the caller's arrays (`n = inv_mass.len`):
/// with `a = force * inv_mass` and `alpha = torque * inv_inertia` from the
/// forces of the previous `dem2d_integrate_kick`,
/// `v_d = v + c dt a`, `x' = o + (I + dt L)(x - o) + dt v_d`,
/// `theta' = theta + dt w_d` (the same for the spin), where `c` is 1/2 for
/// velocity Verlet and 0 for symplectic Euler; forward Euler then also adds
/// `dt a` to the velocities. Then compute the forces at `x'` (for example
/// with `dem2d_contact_forces`) and call `dem2d_integrate_kick`: one step is
/// drift, forces, kick, with the arithmetic of `dem2d_scene_step` (bit for
/// bit when the forces are the same).
///
/// Arrays: `x`, `v` (`2 n`, in and out), `theta` (`n` or empty, in and
/// out), `omega` (`n`, in and out), `force` (`2 n`), `torque`, `inv_mass`,
/// `inv_inertia` (`n`; inverses `> 0`).
///
/// Errors (nothing written): NULL pointers, wrong lengths, NaN or infinity
/// in any array or parameter, inverse masses or inertias `<= 0`,
/// `dt <= 0` or an unknown integrator (`INVALID_ARGUMENT`), arrays that
/// overlap (`INVALID_ARGUMENT`), a result that is not finite
/// (`NON_FINITE_STATE`).
///
/// Ownership: everything is borrowed for the call only. Thread-safe as long
/// as two calls do not write the same arrays.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dem2d_integrate_drift(
    params: *const dem2d_integrate_params,
    x: dem2d_slice_mut_f64,
    v: dem2d_slice_mut_f64,
    theta: dem2d_slice_mut_f64,
    omega: dem2d_slice_mut_f64,
    force: dem2d_slice_f64,
    torque: dem2d_slice_f64,
    inv_mass: dem2d_slice_f64,
    inv_inertia: dem2d_slice_f64,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let p = integrate_in(unsafe { input(params)? })?;
        // SAFETY: per the contract; aliasing is checked below before use.
        let (x, v, th, w, f, t, im, ii) = unsafe {
            (
                x.get()?,
                v.get()?,
                theta.get()?,
                omega.get()?,
                force.get()?,
                torque.get()?,
                inv_mass.get()?,
                inv_inertia.get()?,
            )
        };
        let n = im.len();
        if w.len() != n || t.len() != n || ii.len() != n || !(th.is_empty() || th.len() == n) {
            return Err(Status::LengthMismatch);
        }
        disjoint(
            &[range(x), range(v), range(th), range(w)],
            &[range(f), range(t), range(im), range(ii)],
        )?;
        let x = vec2s_mut(x, n)?;
        let v = vec2s_mut(v, n)?;
        let f = vec2s(f, n)?;
        for s in [&*th, &*w, t] {
            finite(s)?;
        }
        if !x
            .iter()
            .chain(&*v)
            .chain(f)
            .all(|q| q.x.is_finite() && q.y.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        positive(im)?;
        positive(ii)?;
        let co = p.integrator.coefficients();
        let dt = p.dt;
        let one = |k: usize, xk: Vec2, vk: Vec2, thk: Real, wk: Real| {
            let a = f[k] * im[k];
            let alpha = t[k] * ii[k];
            let mut vd = vk + a * (co.pre * dt);
            let mut wd = wk + alpha * (co.pre * dt);
            let xn = p.origin + p.m * (xk - p.origin) + vd * dt;
            let thn = thk + wd * dt;
            if co.kick != 0.0 {
                vd += (a * dt) * co.kick;
                wd += (alpha * dt) * co.kick;
            }
            (xn, vd, thn, wd)
        };
        let theta_of = |th: &[Real], k: usize| if th.is_empty() { 0.0 } else { th[k] };
        all_or_nothing(
            &mut (x, v, th, w),
            n,
            |(x, v, th, w), k| one(k, x[k], v[k], theta_of(th, k), w[k]),
            |&(xn, vd, thn, wd)| xn.x + xn.y + vd.x + vd.y + thn + wd,
            |(x, v, th, w), k, (xn, vd, thn, wd)| {
                x[k] = xn;
                v[k] = vd;
                if !th.is_empty() {
                    th[k] = thn;
                }
                w[k] = wd;
            },
        )
    })
}

/// Second half of a step (see `dem2d_integrate_drift`): with the forces at
/// the drifted positions in `force` and `torque`, adds gravity, applies the
/// particle damping (with the current velocities' signs), stores the
/// resulting total force and torque back into `force` and `torque` (the
/// next drift uses them), and kicks `v += c dt force * inv_mass`,
/// `omega += c dt torque * inv_inertia`, `c` being 1/2 for velocity Verlet,
/// 1 for symplectic Euler and 0 for forward Euler.
///
/// Arrays (`n = inv_mass.len`): `v` (`2 n`), `omega` (`n`), `force`
/// (`2 n`), `torque` (`n`), all in and out; `inv_mass`, `inv_inertia`
/// (`n`, `> 0`).
///
/// Errors (nothing written): as `dem2d_integrate_drift`.
///
/// Ownership: everything is borrowed for the call only. Thread-safe as long
/// as two calls do not write the same arrays.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_integrate_kick(
    params: *const dem2d_integrate_params,
    v: dem2d_slice_mut_f64,
    omega: dem2d_slice_mut_f64,
    force: dem2d_slice_mut_f64,
    torque: dem2d_slice_mut_f64,
    inv_mass: dem2d_slice_f64,
    inv_inertia: dem2d_slice_f64,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let p = integrate_in(unsafe { input(params)? })?;
        // SAFETY: per the contract; aliasing is checked below before use.
        let (v, w, f, t, im, ii) = unsafe {
            (
                v.get()?,
                omega.get()?,
                force.get()?,
                torque.get()?,
                inv_mass.get()?,
                inv_inertia.get()?,
            )
        };
        let n = im.len();
        if w.len() != n || t.len() != n || ii.len() != n {
            return Err(Status::LengthMismatch);
        }
        disjoint(
            &[range(v), range(w), range(f), range(t)],
            &[range(im), range(ii)],
        )?;
        let v = vec2s_mut(v, n)?;
        let f = vec2s_mut(f, n)?;
        finite(w)?;
        finite(t)?;
        if !v
            .iter()
            .chain(&*f)
            .all(|q| q.x.is_finite() && q.y.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        positive(im)?;
        positive(ii)?;
        let c_new = p.integrator.coefficients().new;
        let (dt, g, damp) = (p.dt, p.gravity, p.damping);
        let one = |k: usize, vk: Vec2, wk: Real, fk: Vec2, tk: Real| {
            let mass = 1.0 / im[k];
            let inertia = 1.0 / ii[k];
            let fk = fk + g * mass;
            let fd = Vec2::new(damp.apply(fk.x, vk.x, mass), damp.apply(fk.y, vk.y, mass));
            let td = damp.apply(tk, wk, inertia);
            let vn = vk + fd * (c_new * dt * im[k]);
            let wn = wk + td * (c_new * dt * ii[k]);
            (vn, wn, fd, td)
        };
        all_or_nothing(
            &mut (v, w, f, t),
            n,
            |(v, w, f, t), k| one(k, v[k], w[k], f[k], t[k]),
            |&(vn, wn, fd, td)| vn.x + vn.y + wn + fd.x + fd.y + td,
            |(v, w, f, t), k, (vn, wn, fd, td)| {
                v[k] = vn;
                w[k] = wn;
                f[k] = fd;
                t[k] = td;
            },
        )
    })
}

/// The pair (two-disk) critical time step for the law and the two smallest
/// masses of `inv_mass` (one mass against a wall when there is one
/// particle), into `*dt`: `min(2 / w_n (sqrt(1 + zeta^2) - zeta), 2 / w_t)`
/// with `w_n^2 = kn (1/m_i + 1/m_j)`, `w_t^2 = 3 kt (1/m_i + 1/m_j)` (time).
/// Use a fraction of it (the scene's default is 0.1). It is the bound of one
/// isolated contact: a dense packing is faster (its limit is 0.5 of this on
/// the hexagonal lattice with kt = kn, 0.50-0.71 on the packings measured),
/// so fractions above about 0.5 are unstable there; a scene gives the
/// packing's own bound (`dem2d_scene_packing_critical_time_step`).
///
/// Errors (nothing written): NULL pointers, an empty array
/// (`LENGTH_MISMATCH`), NaN or infinity, inverse masses `<= 0`, a bad law,
/// masses and stiffnesses so extreme that the step is infinite or
/// rounds to zero (`NON_FINITE_STATE`).
///
/// Ownership: everything is borrowed for the call only. Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_critical_time_step(
    law: *const dem2d_contact_law,
    inv_mass: dem2d_slice_f64,
    dt: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let (m, im, dst) = unsafe { ((*input(law)?).to_model()?, inv_mass.get()?, out(dt)?) };
        if im.is_empty() {
            return Err(Status::LengthMismatch);
        }
        positive(im)?;
        let (kn, kt) = m.stiffness();
        let (m1, m2) = crate::timestep::two_smallest_masses(im);
        let step = pair_critical_step(kn, kt, m.damping_ratio(), m1, m2);
        if !(step.is_finite() && step > 0.0) {
            return Err(Status::NonFiniteState);
        }
        *dst = step;
        Ok(())
    })
}

/// The average stress of the contacts, tension positive, row-major into
/// `sigma[4]` (force / length^2 for a volume in length^3):
/// `sigma = -(1 / volume) sum_p b_p (x) f_p`, with `b_p` the branch vector
/// from `i` to the image of `j` and `f_p` the force on `j` from its
/// `pair_force` entry (`fn, ft` as `dem2d_contact_forces` writes them;
/// pairs with zero force are skipped). With `v` and `inv_mass` non-empty
/// the kinetic term `-(1 / volume) sum m v (x) v` is added. For a periodic
/// cell the volume is `det h` times the disk thickness.
///
/// Arrays: `x` (`2 n`), `pairs` (as in `dem2d_contact_forces`),
/// `pair_force` (`2 np`), `cell` (4 values, row-major `h`; may be NULL when
/// `pairs->shifts` is empty), `v` (`2 n` or empty), `inv_mass` (`n` or
/// empty, `> 0`).
///
/// Errors (nothing written): NULL pointers, wrong lengths, indices out of
/// range, NaN or infinity, `volume <= 0` or inverse masses `<= 0`
/// (`NON_POSITIVE_VALUE`), a loaded pair whose centres coincide
/// (`INVALID_ARGUMENT`), a stress that is not finite (`NON_FINITE_STATE`).
///
/// Ownership: everything is borrowed for the call only. Thread-safe.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn dem2d_contact_stress(
    x: dem2d_slice_f64,
    pairs: *const dem2d_pair_list,
    pair_force: dem2d_slice_f64,
    cell: *const f64,
    volume: f64,
    v: dem2d_slice_f64,
    inv_mass: dem2d_slice_f64,
    sigma: *mut f64,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let (x, pl, pf, v, im) = unsafe {
            (
                x.get()?,
                *input(pairs)?,
                pair_force.get()?,
                v.get()?,
                inv_mass.get()?,
            )
        };
        if x.len() % 2 != 0 {
            return Err(Status::LengthMismatch);
        }
        let n = x.len() / 2;
        // SAFETY: per the contract.
        let (p_raw, s_raw) = unsafe { (pl.pairs.get()?, pl.shifts.get()?) };
        let (prs, shf) = pairs_in(p_raw, s_raw, n)?;
        if pf.len() != 2 * prs.len() {
            return Err(Status::LengthMismatch);
        }
        let h = if cell.is_null() {
            if !shf.is_empty() {
                return Err(Status::NullPointer);
            }
            Mat2::zeros()
        } else {
            // SAFETY: non-null, 4 doubles per the contract.
            let c = unsafe { &*(cell as *const [f64; 4]) };
            finite(c)?;
            mat2(c)
        };
        let kinetic = !(v.is_empty() && im.is_empty());
        let xs = vec2s(x, n)?;
        let vs = if kinetic {
            if im.len() != n {
                return Err(Status::LengthMismatch);
            }
            positive(im)?;
            vec2s(v, n)?
        } else {
            &[]
        };
        for s in [x, pf, v] {
            finite(s)?;
        }
        positive(&[volume])?;
        // SAFETY: checked non-null; 4 doubles lent for the call.
        let dst = unsafe { super::boundary::slice_mut(out(sigma)? as *mut f64, 4)? };
        let mut s = Mat2::zeros();
        for (p, &[i, j]) in prs.iter().enumerate() {
            let f = [pf[2 * p], pf[2 * p + 1]];
            if f[0] == 0.0 && f[1] == 0.0 {
                continue;
            }
            let n = crate::geom::shift_at(shf, p);
            let b = xs[j as usize] + shift_vec(&h, n) - xs[i as usize];
            let d = sqrt(b.norm_squared());
            if d == 0.0 {
                return Err(Status::InvalidArgument);
            }
            let nrm = b / d;
            let fj = nrm * f[0] + Vec2::new(-nrm.y, nrm.x) * f[1];
            s -= outer(b, fj);
        }
        for (k, vk) in vs.iter().enumerate() {
            s -= outer(*vk, *vk) / im[k];
        }
        let sigma = rows(&(s / volume));
        if !sigma.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteState);
        }
        dst.copy_from_slice(&sigma);
        Ok(())
    })
}

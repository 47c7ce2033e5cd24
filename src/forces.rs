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
use crate::geom::{shift_vec, sqrt, Mat2, Real, Shift, Vec2};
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

/// Contact forces for a half pair list (each pair once).
///
/// `pairs[p] = [i, j]` with image shift `shifts[p]`; histories are
/// `L::HISTORY` values per pair in `hist`, updated in place (zeroed when a
/// contact is open); `pair_force[p]` receives `[fn, ft]` (zero when open). Indices must be
/// valid (the C layer checks them). Returns [`Status::OverlapTooLarge`]
/// when an overlap exceeds the frame's limit; what was written is then
/// garbage to the caller.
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
    let hl = L::HISTORY;
    let mut st = ForceStats::default();
    for (p, (pair, n)) in pairs.iter().zip(shifts).enumerate() {
        let i = pair[0] as usize;
        let j = pair[1] as usize;
        let ri = b.radius[i];
        let rj = b.radius[j];
        let branch = b.x[j] + shift_vec(&fr.h, *n) - b.x[i];
        let d2 = branch.x * branch.x + branch.y * branch.y;
        let rs = ri + rj;
        let hp = &mut hist[p * hl..(p + 1) * hl];
        if d2 >= rs * rs {
            hp.fill(0.0);
            pair_force[p] = [0.0, 0.0];
            continue;
        }
        let d = sqrt(d2);
        let delta = rs - d;
        let rmin = if ri < rj { ri } else { rj };
        let ratio = delta / rmin;
        if ratio > fr.max_overlap_fraction || d == 0.0 {
            return Err(Status::OverlapTooLarge);
        }
        if ratio > st.max_overlap_ratio {
            st.max_overlap_ratio = ratio;
        }
        let nrm = branch / d;
        let tan = Vec2::new(-nrm.y, nrm.x);
        let rho_i = ri - 0.5 * delta;
        let rho_j = rj - 0.5 * delta;
        let dv = b.v[j] - b.v[i] + fr.l * branch;
        let mut dve = dv;
        if fr.eval_weight != 0.0 {
            dve += (b.v_eval[j] - b.v_eval[i]) * fr.eval_weight;
        }
        let inv_m = b.inv_mass[i] + b.inv_mass[j];
        let k = ContactKinematics {
            overlap: delta,
            normal_velocity: dve.dot(&nrm),
            tangential_velocity: dv.dot(&tan) - rho_i * b.omega[i] - rho_j * b.omega[j],
            effective_mass: if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 },
            dt: fr.dt,
        };
        let c = law.force(&k, hp);
        pair_force[p] = [c.normal, c.tangential];
        let fj = nrm * c.normal + tan * c.tangential;
        force[i] -= fj;
        force[j] += fj;
        torque[i] -= rho_i * c.tangential;
        torque[j] -= rho_j * c.tangential;
        st.contacts += 1;
        st.force_sum += sqrt(c.normal * c.normal + c.tangential * c.tangential);
    }
    Ok(st)
}

/// Contact forces between disks and planar walls. `pairs[p] = [i, w]`
/// (particle, wall); the wall plays the part of `i` in the sign conventions
/// (the normal points from the wall into the disk, the disk is `j`). The
/// force each wall receives is added into `wall_force`.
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
        let d = w.distance(b.x[i]);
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
        let nrm = w.normal;
        let tan = Vec2::new(-nrm.y, nrm.x);
        let rho = r - 0.5 * delta;
        // The disk is `j`; its contact point is at -rho n from its centre.
        let dv = b.v[i] - w.velocity;
        let mut dve = dv;
        if fr.eval_weight != 0.0 {
            dve += b.v_eval[i] * fr.eval_weight;
        }
        let k = ContactKinematics {
            overlap: delta,
            normal_velocity: dve.dot(&nrm),
            tangential_velocity: dv.dot(&tan) - rho * b.omega[i],
            effective_mass: if b.inv_mass[i] > 0.0 {
                1.0 / b.inv_mass[i]
            } else {
                0.0
            },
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

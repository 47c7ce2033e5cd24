//! The transactional step: rebuild test, rebuild, drift, forces, kick,
//! commit.

use super::sweeps::{finite_probe, select_max};
use super::{Dynamic, Scene};
use crate::cell::BinGrid;
use crate::contact::{ContactLaw, Elastic};
use crate::forces::{pair_forces_listed, wall_forces, Bodies, ForceStats, Frame};
use crate::geom::{inverse, singular_values, Mat2, Real, Vec2};
use crate::integrate::Damping;
use crate::neighbor::{
    build_pairs, build_wall_pairs, list_still_valid, skin_for_step, sort_by_bin,
};
use crate::scene::ContactModel;
use crate::status::{Result, Status};

/// What one committed step measured. In the steps of [`Scene::run`] before
/// its last, the means and energies are not computed and read NaN (a run
/// that stops early leaves such a step's in [`Scene::last_stats`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepStats {
    /// Touching disk-disk contacts.
    pub contacts: usize,
    /// Touching disk-wall contacts.
    pub wall_contacts: usize,
    /// Mean contact force magnitude over touching contacts (force).
    pub mean_contact_force: Real,
    /// Mean magnitude of the undamped resultant force (contacts and gravity)
    /// over particles (force).
    pub mean_unbalanced_force: Real,
    /// `mean_unbalanced_force / mean_contact_force`, the usual equilibrium
    /// criterion (0 when there is no force at all).
    pub unbalanced_ratio: Real,
    /// Translational kinetic energy of the fluctuating velocities (energy).
    pub kinetic_translational: Real,
    /// Rotational kinetic energy (energy).
    pub kinetic_rotational: Real,
    /// Largest overlap relative to the smaller radius.
    pub max_overlap_ratio: Real,
    /// True when the pair list was rebuilt in this step.
    pub rebuilt: bool,
}

/// The state of the step's stability check: what was last checked and the
/// last Lanczos estimate, reused while the contact network's Gershgorin
/// bound stays within 5 % of the value it had then, for up to
/// [`StabilityCheck::REUSE_STEPS`] steps.
#[derive(Clone, Copy, Debug)]
pub(super) struct StabilityCheck {
    enabled: bool,
    /// The step checked on the current network (NaN: none).
    dt_ok: Real,
    /// The last Lanczos estimate of `w_max^2` (NaN: none), the Gershgorin
    /// bound and the step count when it was made.
    w2_lanczos: Real,
    w2_gershgorin: Real,
    at_step: u64,
}

impl StabilityCheck {
    /// Steps for which a Lanczos estimate is reused.
    const REUSE_STEPS: u64 = 1000;

    pub(super) const fn new() -> StabilityCheck {
        StabilityCheck {
            enabled: true,
            dt_ok: Real::NAN,
            w2_lanczos: Real::NAN,
            w2_gershgorin: Real::NAN,
            at_step: 0,
        }
    }

    /// The contact network may have changed (a rebuild): check again.
    pub(super) fn network_changed(&mut self) {
        self.dt_ok = Real::NAN;
    }

    /// Particles, parameters or the cell changed: forget everything.
    pub(super) fn reset(&mut self) {
        *self = StabilityCheck {
            enabled: self.enabled,
            ..StabilityCheck::new()
        };
    }
}

/// What [`Scene::run`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RunStats {
    /// Steps taken (all that were asked for).
    pub steps: usize,
    /// Steps that rebuilt the pair list.
    pub rebuilds: usize,
    /// The last step's statistics (all zero when no step was taken and
    /// none before).
    pub last: StepStats,
}

/// Why [`Scene::run`] stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RunError {
    /// Steps that succeeded before the failing one.
    pub done: usize,
    /// Why the next step failed (the scene is as after step `done`).
    pub status: Status,
}

impl<'a> Scene<'a> {
    /// Advances the scene by `dt` (time). On any error the committed state is
    /// unchanged. Errors: `NonFiniteInput` or `InvalidArgument` for a bad
    /// `dt`; `DegenerateCell`; `CapacityExceeded` when a pair list outgrows
    /// its capacity; `StepTooLarge` when the step would move a particle
    /// further than the skin covers (half the skin, less what a compression
    /// of the cell takes), or with skin 0 in an open box further than the
    /// box's longer side; `OverlapTooLarge` and `NonFiniteState` for an
    /// unstable step, and `NonFiniteState` also for a step whose energies
    /// or mean forces, or the square of a velocity or acceleration,
    /// overflow.
    ///
    /// The first step after a change of particles, walls, motion or
    /// parameters first evaluates the forces of the current state
    /// ([`Scene::compute_forces`]); that evaluation is a transaction of its
    /// own (it moves nothing, but may re-order particles) and stays
    /// committed if the step itself then fails. It keeps every particle's
    /// position, velocity, angle and spin bit for bit (positions are
    /// wrapped into a periodic cell when they are added), so a refused
    /// step changes no particle's motion.
    pub fn step(&mut self, dt: Real) -> Result<StepStats> {
        if !dt.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if dt <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        if !self.forces_valid {
            self.transact(0.0, true, false, None)?;
        }
        Ok(self.transact(dt, true, false, None)?.0)
    }

    /// Advances the scene by up to `steps` steps of `dt`, each a transaction
    /// of its own as in [`Scene::step`], and stops at the first step that
    /// fails: the scene is then at the end of the last step that succeeded.
    ///
    /// Only the last step computes the statistics that cost a pass of their
    /// own (kinetic energies, the unbalanced and the mean contact force:
    /// [`Scene::last_stats`] is that step's); the steps before it compute
    /// what stepping needs (the pair list's bounds, the overlap limit, the
    /// finite-state check). A run gives the same state, bit for bit, as the
    /// same steps taken one by one.
    ///
    /// Errors: as [`Scene::step`], with the number of steps that succeeded;
    /// [`Scene::last_stats`] is then the last good step's, whose means and
    /// energies read NaN unless it was the first.
    pub fn run(&mut self, dt: Real, steps: usize) -> core::result::Result<RunStats, RunError> {
        let fail = |done, status| RunError { done, status };
        if !dt.is_finite() {
            return Err(fail(0, Status::NonFiniteInput));
        }
        if dt <= 0.0 {
            return Err(fail(0, Status::InvalidArgument));
        }
        if steps > 0 && !self.forces_valid {
            self.transact(0.0, true, false, None)
                .map_err(|e| fail(0, e))?;
        }
        let mut rebuilds = 0;
        // Each step but the last may write the next one's drift ahead.
        let mut ahead = None;
        for k in 0..steps {
            let last = k + 1 == steps;
            let (st, next) = self
                .transact(dt, last, !last, ahead)
                .map_err(|e| fail(k, e))?;
            ahead = next;
            rebuilds += st.rebuilt as usize;
        }
        Ok(RunStats {
            steps,
            rebuilds,
            last: self.last,
        })
    }

    /// Turns the step's stability check on (the default) or off.
    ///
    /// With the check on, a step of velocity Verlet or symplectic Euler
    /// whose `dt` is above the linear stability limit of the contact network
    /// of the last evaluation fails with [`Status::UnstableStep`] and
    /// changes nothing. The network is checked at the first step after a
    /// change of particles, parameters or cell, after each pair-list
    /// rebuild, and whenever `dt` changes: first against the Gershgorin
    /// bound ([`Scene::packing_critical_time_step`], one pass over the
    /// contacts), and only a step above that bound against the Lanczos
    /// estimate of the limit ([`Scene::packing_stability_limit`], reused
    /// while the Gershgorin bound moves by less than 5 % for up to 1000
    /// steps). Contacts that form between two rebuilds are seen at the
    /// next one. Forward Euler, unstable at every step, is not checked.
    pub fn set_stability_check(&mut self, on: bool) {
        self.stability.enabled = on;
        self.stability.reset();
    }

    /// Whether the step's stability check is on
    /// ([`Scene::set_stability_check`]).
    pub fn stability_check(&self) -> bool {
        self.stability.enabled
    }

    /// Refuses a step `dt` above the network's stability limit (see
    /// [`Scene::set_stability_check`]).
    fn check_stability(&mut self, dt: Real) -> Result<()> {
        let c = self.stability;
        if !c.enabled
            || dt == c.dt_ok
            || self.params.integrator == crate::integrate::Integrator::ForwardEuler
        {
            return Ok(());
        }
        let zeta = self.params.model.damping_ratio();
        let g2 = self.gershgorin_w2();
        if dt <= crate::timestep::gershgorin_critical_step(g2, zeta) {
            self.stability.dt_ok = dt;
            return Ok(());
        }
        let fresh = c.w2_lanczos.is_finite()
            && (g2 - c.w2_gershgorin).abs() <= 0.05 * c.w2_gershgorin
            && self.steps - c.at_step < StabilityCheck::REUSE_STEPS;
        let w2 = if fresh {
            c.w2_lanczos
        } else {
            let w2 = self.lanczos_w2();
            self.stability.w2_lanczos = w2;
            self.stability.w2_gershgorin = g2;
            self.stability.at_step = self.steps;
            w2
        };
        if dt > crate::timestep::gershgorin_critical_step(w2, zeta) {
            return Err(Status::UnstableStep);
        }
        self.stability.dt_ok = dt;
        Ok(())
    }

    /// Evaluates the forces of the current state without moving anything
    /// (a step of zero length).
    pub fn compute_forces(&mut self) -> Result<StepStats> {
        Ok(self.transact(0.0, true, false, None)?.0)
    }

    /// One step; without `stats` the statistics of [`Scene::run`]'s
    /// intermediate steps are skipped (they read NaN).
    ///
    /// With `write_ahead` (another step of the same `dt` and parameters
    /// follows, with nothing changed in between) a plain kick in a still
    /// cell also writes the next step's drift into `ahead`
    /// ([`super::kick_drift`]) and returns that drift's finiteness probe.
    /// Given such a probe as `ahead`, the step takes that drift where its
    /// own would be the same sweep (no rebuild, a still cell) instead of
    /// drifting; either way the results are the same bits. The caller hands
    /// a probe only to the very next call, with the same `dt` and nothing
    /// changed in between (as [`Scene::run`] does).
    ///
    /// The scratch accelerations (`acc`) are then the next step's already:
    /// a run that fails before its drift leaves them so, where the same
    /// steps one by one leave the last good step's. Every step writes them
    /// before it reads them.
    fn transact(
        &mut self,
        dt: Real,
        stats: bool,
        write_ahead: bool,
        ahead: Option<Real>,
    ) -> Result<(StepStats, Option<Real>)> {
        if dt > 0.0 {
            self.check_stability(dt)?;
        }
        let p = self.params;
        let co = p.integrator.coefficients();
        let c_pre = co.pre;
        let c_new = co.new;
        let m = Mat2::identity() + self.cell.l * dt;
        let h_new = m * self.cell.h;
        if !h_new.iter().all(|v| v.is_finite()) || h_new.determinant() <= 0.0 {
            return Err(Status::DegenerateCell);
        }
        let nw = self.n_walls;
        let mut vw_max: Real = 0.0;
        for w in 0..nw {
            let wall = self.s.walls[w];
            vw_max = vw_max.max(wall.speed_bound());
            self.s.walls_nxt[w] = wall.advanced(dt)?;
        }
        // This step's own bounds on the particles' displacement beyond the
        // affine map and on the walls'.
        let step_delta = dt * (self.v_max + c_pre * dt * self.a_max);
        let step_wall = dt * vw_max;
        // Rebuild test on predicted bounds (see `list_still_valid`). The
        // displacement since the last rebuild is known by a bound kept from
        // step to step; only when that bound fails the test is the
        // displacement itself measured, so the test decides as if it were
        // measured every step.
        let (m_norm, _) = singular_values(&m);
        let mut delta_base = self.delta_bound;
        let rebuild = if !self.list_valid {
            true
        } else {
            let h_ref_inv = inverse(&self.h_ref).ok_or(Status::DegenerateCell)?;
            let f = h_new * h_ref_inv;
            let valid = |delta: Real| {
                list_still_valid(
                    &f,
                    self.r_max,
                    p.skin,
                    m_norm * delta + step_delta,
                    self.wall_shift + step_wall,
                )
            };
            if valid(delta_base) {
                false
            } else {
                delta_base = self.displacement_since_rebuild()?;
                !valid(delta_base)
            }
        };
        // A list built now must hold every contact this step can make. A
        // step whose own displacement bound needs more than the set skin is
        // refused; with skin 0 (a list for every step) the list is built
        // with the skin the step needs.
        let mut list_skin = p.skin;
        if rebuild {
            let need = skin_for_step(&m, self.r_max, step_delta, step_wall);
            if need > list_skin {
                if list_skin > 0.0 {
                    return Err(Status::StepTooLarge);
                }
                // An open box has no cell for the widened list to outgrow:
                // a step that needs a skin wider than the box itself moves
                // disks further than the box in one step.
                let h = &self.cell.h;
                let side = h.column(0).norm().max(h.column(1).norm());
                if !self.cell.periodic && (need.is_nan() || need > side) {
                    return Err(Status::StepTooLarge);
                }
                list_skin = need;
            }
        }
        let hl = p.model.history_len();
        if rebuild {
            // A skin-0 list widened past what the periodic cell holds: the
            // step is what is too large.
            self.rebuild_into_next(list_skin).map_err(|e| {
                if list_skin > p.skin && e == Status::CellTooSmall {
                    Status::StepTooLarge
                } else {
                    e
                }
            })?;
        } else {
            // Pair histories are read from the committed buffer by the force
            // loop itself; only the few wall histories are copied.
            let nwp = self.s.wpairs.len * hl;
            self.s.vals_nxt.wall_hist[..nwp].copy_from_slice(&self.s.vals.wall_hist[..nwp]);
        }
        let h_ref = if rebuild { self.cell.h } else { self.h_ref };

        // Drift: x' = o + M (x - o) + dt v_d, velocities to the force-evaluation value.
        let n = self.n;
        let origin = self.cell.origin;
        let s = &mut self.s;
        let (stat, x_src): (&super::Static, &[Vec2]) = if rebuild {
            (&s.stat_nxt, &s.stat_nxt.x_ref[..n])
        } else {
            (&s.stat, &s.cur.x[..n])
        };
        let perm: Option<&[u32]> = if rebuild {
            Some(&s.scratch.perm[..n])
        } else {
            None
        };
        let mut check: Real = 0.0;
        // A still cell about the origin maps every position onto itself
        // (`1 x + 0 y` is `x`), so its map is left out there (in the
        // two-disk sweep of a step without a rebuild).
        let still = m == Mat2::identity() && origin == Vec2::zeros();
        // The old accelerations are kept when an integrator needs them later.
        let eval_weight = if p.model.damping_ratio() > 0.0 || p.damping != Damping::NONE {
            co.eval
        } else {
            0.0
        };
        let keep_acc = eval_weight != 0.0 || co.kick != 0.0;
        // The angular ones only by the kick: contact dashpots see the
        // translational velocities alone.
        let keep_acc_w = keep_acc && (p.damping != Damping::NONE || co.kick != 0.0);
        {
            let src: &Dynamic = &s.cur;
            let dst: &mut Dynamic = &mut s.nxt;
            let (im, ii) = (&stat.inv_mass[..n], &stat.inv_inertia[..n]);
            let acc = &mut s.scratch.acc[..n];
            let acc_w = &mut s.scratch.acc_w[..n];
            let x_src = &x_src[..n];
            let pre = c_pre * dt;
            // `$keep`, `$keep_w`: the old accelerations are kept (literals,
            // so that the loops do not test them per particle). Every array
            // is cut to `n`, so the compiler drops the bounds checks of the
            // loop without a rebuild (source index `k`).
            macro_rules! drift_all {
                ($keep:expr, $keep_w:expr) => {{
                    let mut d = super::sweeps::DriftArrays::cut::<$keep, $keep_w>(
                        src,
                        dst,
                        (im, ii),
                        (acc, acc_w),
                        n,
                    );
                    match perm {
                        Some(pm) => {
                            for k in 0..n {
                                let x0 = origin + m * (x_src[k] - origin);
                                check += d.disk::<$keep, $keep_w>(k, pm[k] as usize, x0, pre, dt);
                            }
                        }
                        None => {
                            for k in 0..n {
                                let x0 = origin + m * (x_src[k] - origin);
                                check += d.disk::<$keep, $keep_w>(k, k, x0, pre, dt);
                            }
                        }
                    }
                }};
            }
            if let Some(probe) = ahead.filter(|_| perm.is_none() && still) {
                // The previous step wrote this drift ahead, with these
                // accelerations kept.
                core::mem::swap(&mut s.nxt, &mut s.ahead);
                check = probe;
            } else if perm.is_none() && still {
                let kept = super::sweeps::Kept {
                    acc: keep_acc.then_some(acc),
                    acc_w: keep_acc_w.then_some(acc_w),
                };
                check = super::sweeps::still_drift(
                    src,
                    dst,
                    (im, ii),
                    kept,
                    (pre, dt),
                    n,
                    self.lanes == crate::lanes::Lanes::Four,
                );
            } else {
                match (keep_acc, keep_acc_w) {
                    (false, _) => drift_all!(false, false),
                    (true, false) => drift_all!(true, false),
                    (true, true) => drift_all!(true, true),
                }
            }
        }
        if !check.is_finite() {
            return Err(Status::NonFiniteState);
        }

        // Forces at the new positions.
        let frame = Frame {
            h: h_new,
            l: self.cell.l,
            dt,
            max_overlap_fraction: p.max_overlap_fraction,
            eval_weight,
        };
        let (pairs, shifts, consts, np) = if rebuild {
            let l = &s.list_nxt;
            (&l.pairs, &l.shifts, &l.consts, l.len)
        } else {
            let l = &s.list;
            (&l.pairs, &l.shifts, &l.consts, l.len)
        };
        let wpairs = if rebuild {
            &s.wpairs_nxt.pairs[..s.wpairs_nxt.len]
        } else {
            &s.wpairs.pairs[..s.wpairs.len]
        };
        let dst = &mut s.nxt;
        let bodies = Bodies {
            x: &dst.x[..n],
            v: &dst.v[..n],
            v_eval: if eval_weight != 0.0 {
                &s.scratch.acc[..n]
            } else {
                &[]
            },
            omega: &dst.omega[..n],
            radius: &stat.radius[..n],
            inv_mass: &stat.inv_mass[..n],
        };
        // Without a rebuild the histories of the committed step are read in
        // place; a rebuild has transferred them into `vals_nxt` already.
        let hist_old: Option<&[Real]> = if rebuild {
            None
        } else {
            Some(&s.vals.hist[..np * hl])
        };
        let vals = &mut s.vals_nxt;
        vals.wall_total[..nw].fill(Vec2::zeros());
        let f_tmp = (&mut dst.f[..n], &mut dst.torque[..n]);
        // One generic call, instantiated once per contact law.
        macro_rules! with_law {
            ($law:expr) => {
                run_laws(
                    $law,
                    &bodies,
                    &frame,
                    (&pairs[..np], &shifts[..np], &consts[..np]),
                    hist_old,
                    wpairs,
                    &s.walls_nxt[..nw],
                    vals,
                    hl,
                    f_tmp.0,
                    f_tmp.1,
                    (stats, self.lanes),
                )?
            };
        }
        // An undamped law steps with its dashpot compiled out (the same
        // forces, bit for bit).
        let (fs, ws) = match p.model {
            ContactModel::Frictionless(law) if law.damping_ratio == 0.0 => {
                with_law!(&Elastic(law))
            }
            ContactModel::LinearCoulomb(law) if law.damping_ratio == 0.0 => {
                with_law!(&Elastic(law))
            }
            ContactModel::Frictionless(law) => with_law!(&law),
            ContactModel::LinearCoulomb(law) => with_law!(&law),
        };
        // The bodies view borrowed dst immutably for positions; the force
        // arrays are disjoint fields, so the borrow checker sees them apart.

        // Kick, gravity, damping, statistics.
        let mut st = StepStats {
            contacts: fs.contacts,
            wall_contacts: ws.contacts,
            rebuilt: rebuild,
            max_overlap_ratio: fs.max_overlap_ratio.max(ws.max_overlap_ratio),
            ..StepStats::default()
        };
        let dst = &mut s.nxt;
        let g = p.gravity;
        let damp = p.damping;
        let unbalanced;
        let (mut v_max, mut a_max): (Real, Real) = (0.0, 0.0);
        let mut ke_t = 0.0;
        let mut ke_r = 0.0;
        let mut check: Real = 0.0;
        let mut wrote_ahead = None;
        {
            let (df, dtq, dv, dw) = (
                &mut dst.f[..n],
                &mut dst.torque[..n],
                &mut dst.v[..n],
                &mut dst.omega[..n],
            );
            let (ims, iis) = (&stat.inv_mass[..n], &stat.inv_inertia[..n]);
            let (masses, inertias) = (&stat.mass[..n], &stat.inertia[..n]);
            let (acc, acc_w) = (&s.scratch.acc[..n], &s.scratch.acc_w[..n]);
            let c_new_dt = c_new * dt;
            let mag2 = &mut s.scratch.mag2[..n];
            // `$acc`: the old accelerations are read (by damping, or by an
            // integrator that kicks with them); `$grav`: gravity is added.
            // Without either, or damping, the force arrays are only read:
            // adding a zero changes no bit of a contact-force sum (such sums
            // start at +0 and never become -0), and so is skipped.
            macro_rules! kick {
                ($damped:expr, $acc:expr, $grav:expr, $stats:expr) => {
                    for k in 0..n {
                        let im = ims[k];
                        let ii = iis[k];
                        let mass = masses[k];
                        let inertia = inertias[k];
                        let f = if $grav { df[k] + g * mass } else { df[k] };
                        if $stats {
                            // Its root is summed after the loop.
                            mag2[k] = f.x * f.x + f.y * f.y + 0.0;
                        }
                        let mut vd = dv[k];
                        let mut wd = dw[k];
                        let (mut ve, mut we) = (vd, wd);
                        if $acc {
                            let (a, aw) = (acc[k], acc_w[k]);
                            ve += a * co.eval;
                            we += aw * co.eval;
                            vd += a * co.kick;
                            wd += aw * co.kick;
                        }
                        // Without damping `apply` returns its force unchanged.
                        let (fd, td) = if $damped {
                            (
                                Vec2::new(damp.apply(f.x, ve.x, mass), damp.apply(f.y, ve.y, mass)),
                                damp.apply(dtq[k], we, inertia),
                            )
                        } else {
                            (f, dtq[k])
                        };
                        if $damped || $grav {
                            df[k] = fd;
                        }
                        if $damped {
                            dtq[k] = td;
                        }
                        let v = vd + fd * (c_new_dt * im);
                        let w = wd + td * (c_new_dt * ii);
                        dv[k] = v;
                        dw[k] = w;
                        let v2 = v.x * v.x + v.y * v.y;
                        if $stats {
                            ke_t += 0.5 * mass * v2;
                            ke_r += 0.5 * inertia * w * w;
                        }
                        // Selects, not `f64::max`: a NaN is skipped either
                        // way (and fails the step below), and a select is
                        // one instruction.
                        let a2 = (fd.x * fd.x + fd.y * fd.y) * im * im;
                        v_max = select_max(v_max, v2);
                        a_max = select_max(a_max, a2);
                        // A non-finite force or torque makes `v` or `w`
                        // non-finite too (`inf * 0` is NaN where the inverse
                        // mass or the step is 0).
                        check += finite_probe(v.x) + finite_probe(v.y) + finite_probe(w);
                    }
                };
            }
            // Without damping only the kick weight reads the old
            // accelerations; at weight 0 (velocity Verlet, symplectic Euler)
            // they are not streamed in again. The skipped `vd += a * 0`
            // leaves every bit of `vd` as it was except the sign of a drift
            // velocity of exactly -0 (it stays -0 instead of becoming +0),
            // which arises only from a velocity set to -0 or an acceleration
            // that underflows to -0.
            let kick_acc = keep_acc && co.kick != 0.0;
            let grav = g != Vec2::zeros();
            match (damp != Damping::NONE, kick_acc || grav, stats) {
                // Local damping alone, with AVX two disks at a time (the
                // same bits; the energies still summed disk by disk).
                #[cfg(target_arch = "x86_64")]
                (true, _, _)
                    if damp.local > 0.0
                        && damp.viscous == 0.0
                        && self.lanes == crate::lanes::Lanes::Four =>
                {
                    let lk = super::sweeps::LocalKick {
                        f: &mut *df,
                        t: &mut *dtq,
                        v: &mut *dv,
                        w: &mut *dw,
                        im: ims,
                        ii: iis,
                        mass: masses,
                        inertia: inertias,
                        acc,
                        acc_w,
                        mag2: &mut *mag2,
                        g,
                        local: damp.local,
                        eval: co.eval,
                        kick_old: co.kick,
                        kick: c_new_dt,
                    };
                    let mut ke = super::sweeps::KineticSums::default();
                    // SAFETY: `Four` comes from `Lanes::detect` finding AVX
                    // (directly, or through `Scene::set_lanes`, which
                    // checks it).
                    let b =
                        unsafe { super::sweeps::local_kick_avx(lk, &mut ke, (keep_acc, stats)) };
                    (v_max, a_max, check) = (b.v2_max, b.a2_max, b.probe);
                    (ke_t, ke_r) = (ke.translational, ke.rotational);
                }
                (true, _, true) => kick!(true, keep_acc, true, true),
                (true, _, false) => kick!(true, keep_acc, true, false),
                (false, true, true) => kick!(false, kick_acc, grav, true),
                (false, true, false) => kick!(false, kick_acc, grav, false),
                // With AVX two disks at a time, the energies still summed
                // disk by disk (the same bits).
                #[cfg(target_arch = "x86_64")]
                (false, false, true) if self.lanes == crate::lanes::Lanes::Four => {
                    let mut ke = super::sweeps::KineticSums::default();
                    // SAFETY: `Four` comes from `Lanes::detect` finding AVX
                    // (directly, or through `Scene::set_lanes`, which
                    // checks it).
                    let b = unsafe {
                        super::sweeps::kick_avx::<true>(
                            df,
                            dtq,
                            dv,
                            dw,
                            (ims, iis),
                            (masses, inertias),
                            mag2,
                            c_new_dt,
                            &mut ke,
                        )
                    };
                    (v_max, a_max, check) = (b.v2_max, b.a2_max, b.probe);
                    (ke_t, ke_r) = (ke.translational, ke.rotational);
                }
                (false, false, true) => kick!(false, false, false, true),
                // The next step's drift too, where it is the still sweep
                // and keeps no angular accelerations (which a kick without
                // damping or old accelerations never needs), in a scene
                // that keeps the buffer.
                (false, false, false)
                    if write_ahead && still && !keep_acc_w && s.ahead.x.len() >= n =>
                {
                    let (b, probe) = super::kick_drift::kick_drift(
                        dst,
                        &mut s.ahead,
                        (ims, iis),
                        keep_acc.then_some(&mut s.scratch.acc[..n]),
                        super::kick_drift::KickDriftStep {
                            kick: c_new_dt,
                            pre: c_pre * dt,
                            dt,
                        },
                        n,
                        self.lanes == crate::lanes::Lanes::Four,
                    );
                    (v_max, a_max, check) = (b.v2_max, b.a2_max, b.probe);
                    wrote_ahead = Some(probe);
                }
                (false, false, false) => {
                    let b = super::sweeps::plain_kick(
                        df,
                        dtq,
                        dv,
                        dw,
                        (ims, iis),
                        c_new_dt,
                        self.lanes == crate::lanes::Lanes::Four,
                    );
                    (v_max, a_max, check) = (b.v2_max, b.a2_max, b.probe);
                }
            }
            unbalanced = if stats {
                crate::geom::sum_of_roots(mag2)
            } else {
                0.0
            };
        }
        if !check.is_finite() {
            return Err(Status::NonFiniteState);
        }
        let nc = fs.contacts + ws.contacts;
        st.mean_contact_force = if nc > 0 {
            (fs.force_sum + ws.force_sum) / nc as Real
        } else {
            0.0
        };
        st.mean_unbalanced_force = if n > 0 { unbalanced / n as Real } else { 0.0 };
        st.unbalanced_ratio = if st.mean_contact_force > 0.0 {
            st.mean_unbalanced_force / st.mean_contact_force
        } else if st.mean_unbalanced_force > 0.0 {
            Real::INFINITY
        } else {
            0.0
        };
        st.kinetic_translational = ke_t;
        st.kinetic_rotational = ke_r;
        if !stats {
            // Not computed.
            st.mean_contact_force = Real::NAN;
            st.mean_unbalanced_force = Real::NAN;
            st.unbalanced_ratio = Real::NAN;
            st.kinetic_translational = Real::NAN;
            st.kinetic_rotational = Real::NAN;
        }

        // A step (not an evaluation, which moves nothing) whose velocity
        // or acceleration squared overflows, or (when they are computed)
        // whose energies or mean forces exceed the largest float, would be
        // reported as a good step that no later step can follow.
        let measured = st.kinetic_translational
            + st.kinetic_rotational
            + st.mean_contact_force
            + st.mean_unbalanced_force;
        if dt > 0.0
            && (!(v_max.is_finite() && a_max.is_finite()) || (stats && !measured.is_finite()))
        {
            return Err(Status::NonFiniteState);
        }

        // An evaluation (dt = 0) moves nothing: it keeps the committed
        // motion bit for bit, where the drift's `o + (x - o)` would round
        // and `v + 0 a` turn -0 into +0 (beyond the wrap of a rebuild).
        if dt == 0.0 {
            let s = &mut self.s;
            let (src, dst) = (&s.cur, &mut s.nxt);
            for k in 0..n {
                let o = if rebuild {
                    s.scratch.perm[k] as usize
                } else {
                    k
                };
                dst.x[k] = if rebuild {
                    s.stat_nxt.x_ref[k]
                } else {
                    src.x[k]
                };
                dst.v[k] = src.v[o];
                dst.theta[k] = src.theta[o];
                dst.omega[k] = src.omega[o];
            }
        }

        // Commit.
        let mut wall_shift: Real = 0.0;
        if rebuild {
            for w in 0..nw {
                self.s.wall_ref[w] = self.s.walls[w];
            }
        }
        for w in 0..nw {
            wall_shift = wall_shift.max(self.s.walls_nxt[w].shift_from(&self.s.wall_ref[w]));
        }
        let s = &mut self.s;
        core::mem::swap(&mut s.cur, &mut s.nxt);
        core::mem::swap(&mut s.vals, &mut s.vals_nxt);
        core::mem::swap(&mut s.walls, &mut s.walls_nxt);
        if rebuild {
            core::mem::swap(&mut s.stat, &mut s.stat_nxt);
            core::mem::swap(&mut s.list, &mut s.list_nxt);
            core::mem::swap(&mut s.wpairs, &mut s.wpairs_nxt);
            self.h_ref = h_ref;
            self.stability.network_changed();
        }
        self.cell.h = h_new;
        self.time += dt;
        if dt > 0.0 {
            self.steps += 1;
        }
        // The displacement beyond the affine map grows by at most
        // `m_norm |d| + step_delta` (see `list_still_valid`); the margin
        // covers the rounding of the measured value, which maps the
        // reference positions with `h h_ref^-1` rather than the product of
        // the steps' `M` (a few units of the last place of the cell's size
        // per step).
        let base = if rebuild { 0.0 } else { m_norm * delta_base };
        let h = &self.cell.h;
        let margin =
            1e-12 * (h[(0, 0)].abs() + h[(0, 1)].abs() + h[(1, 0)].abs() + h[(1, 1)].abs());
        self.delta_bound = (base + step_delta) * (1.0 + 1e-12) + margin;
        self.v_max = crate::geom::sqrt(v_max);
        self.a_max = crate::geom::sqrt(a_max);
        self.wall_shift = wall_shift;
        self.forces_valid = true;
        // A list of skin 0 widened for this step is rebuilt at the next.
        self.list_valid = list_skin == p.skin;
        self.last = st;
        Ok((st, wrote_ahead))
    }

    /// The largest displacement of a disk since the last rebuild beyond the
    /// affine map of the cell, `|x - (o + h h_ref^-1 (x_ref - o))|`, of the
    /// committed state.
    fn displacement_since_rebuild(&self) -> Result<Real> {
        let n = self.n;
        let origin = self.cell.origin;
        let f_ref = self.cell.h * inverse(&self.h_ref).ok_or(Status::DegenerateCell)?;
        let mut d2_max: Real = 0.0;
        for (x, x_ref) in self.s.cur.x[..n].iter().zip(&self.s.stat.x_ref[..n]) {
            let d = x - (origin + f_ref * (x_ref - origin));
            let d2 = d.x * d.x + d.y * d.y;
            if d2 > d2_max {
                d2_max = d2;
            }
        }
        Ok(crate::geom::sqrt(d2_max))
    }

    /// Wraps, re-orders and lists the committed state into the next
    /// buffers, with listing distance `r_i + r_j + skin`: `stat_nxt` (with
    /// `x_ref` = wrapped positions in the new order), `list_nxt`, `wpairs_nxt` and the transferred histories in
    /// `vals_nxt`. `scratch.perm[new] = old`.
    fn rebuild_into_next(&mut self, skin: Real) -> Result<()> {
        let n = self.n;
        let cell = self.cell;
        let hl = self.params.model.history_len();
        let model = self.params.model;
        let h_inv = inverse(&cell.h).ok_or(Status::DegenerateCell)?;
        let grid = BinGrid::new(&cell, 2.0 * self.r_max + skin, self.caps.bins)?;
        let s = &mut self.s;
        // Wrapped positions in the old order, in nxt.x as scratch.
        for k in 0..n {
            s.nxt.x[k] = cell.wrap(&h_inv, s.cur.x[k]).0;
        }
        sort_by_bin(
            &grid,
            &s.nxt.x[..n],
            &mut s.scratch.bin[..n],
            &mut s.scratch.counts[..grid.len() + 1],
            &mut s.scratch.perm[..n],
        );
        let perm = &s.scratch.perm[..n];
        let inv = &mut s.scratch.bin[..n];
        for (k, &o) in perm.iter().enumerate() {
            let o = o as usize;
            inv[o] = k as u32;
            s.stat_nxt.x_ref[k] = s.nxt.x[o];
            s.stat_nxt.radius[k] = s.stat.radius[o];
            s.stat_nxt.inv_mass[k] = s.stat.inv_mass[o];
            s.stat_nxt.inv_inertia[k] = s.stat.inv_inertia[o];
            s.stat_nxt.mass[k] = s.stat.mass[o];
            s.stat_nxt.inertia[k] = s.stat.inertia[o];
            s.stat_nxt.id[k] = s.stat.id[o];
        }
        let np = build_pairs(
            &grid,
            &cell.h,
            &s.stat_nxt.x_ref[..n],
            &s.stat_nxt.radius[..n],
            skin,
            &s.scratch.counts[..grid.len() + 1],
            s.list_nxt.pairs,
            s.list_nxt.shifts,
        )?;
        let nwp = build_wall_pairs(
            &s.walls[..self.n_walls],
            &s.stat_nxt.x_ref[..n],
            &s.stat_nxt.radius[..n],
            skin,
            s.wpairs_nxt.pairs,
        )?;
        s.list_nxt.len = np;
        s.wpairs_nxt.len = nwp;
        // Pair constants of the contact law, as the force loop would derive
        // them from the effective mass.
        {
            let im = &s.stat_nxt.inv_mass[..n];
            for (c, pair) in s.list_nxt.consts[..np]
                .iter_mut()
                .zip(&s.list_nxt.pairs[..np])
            {
                let inv_m = im[pair[0] as usize] + im[pair[1] as usize];
                let m_eff = if inv_m > 0.0 { 1.0 / inv_m } else { 0.0 };
                *c = model.pair_constant(m_eff);
            }
        }
        if hl > 0 {
            let new_pairs = &s.list_nxt.pairs[..np];
            // The new list is sorted by `i`: `rows[a]..rows[a + 1]` are the
            // pairs of `a`, so a history finds its new pair among the two or
            // three of its particle instead of by a search of the whole list.
            let rows = &mut s.scratch.rows[..n + 1];
            let mut t = 0;
            for (a, r) in rows[..n].iter_mut().enumerate() {
                *r = t as u32;
                while t < np && new_pairs[t][0] as usize == a {
                    t += 1;
                }
            }
            rows[n] = t as u32;
            let rows = &s.scratch.rows[..n + 1];
            s.vals_nxt.hist[..np * hl].fill(0.0);
            for (q, pair) in s.list.pairs[..s.list.len].iter().enumerate() {
                let old = &s.vals.hist[q * hl..(q + 1) * hl];
                if old.iter().all(|v| *v == 0.0) {
                    continue;
                }
                let (mut a, mut b) = (inv[pair[0] as usize], inv[pair[1] as usize]);
                let flip = a > b;
                if flip {
                    core::mem::swap(&mut a, &mut b);
                }
                let (r0, r1) = (rows[a as usize] as usize, rows[a as usize + 1] as usize);
                if let Some(t) = new_pairs[r0..r1].iter().position(|p| p[1] == b) {
                    let t = r0 + t;
                    let dst = &mut s.vals_nxt.hist[t * hl..(t + 1) * hl];
                    dst.copy_from_slice(old);
                    if flip {
                        model.flip_history(dst);
                    }
                }
            }
            let new_w = &s.wpairs_nxt.pairs[..nwp];
            s.vals_nxt.wall_hist[..nwp * hl].fill(0.0);
            for (q, pair) in s.wpairs.pairs[..s.wpairs.len].iter().enumerate() {
                let old = &s.vals.wall_hist[q * hl..(q + 1) * hl];
                if old.iter().all(|v| *v == 0.0) {
                    continue;
                }
                let key = [inv[pair[0] as usize], pair[1]];
                if let Ok(t) = new_w.binary_search(&key) {
                    s.vals_nxt.wall_hist[t * hl..(t + 1) * hl].copy_from_slice(old);
                }
            }
        }
        Ok(())
    }
}

#[allow(clippy::too_many_arguments)]
fn run_laws<L: ContactLaw>(
    law: &L,
    bodies: &Bodies,
    frame: &Frame,
    list: (&[[u32; 2]], &[crate::geom::Shift], &[Real]),
    hist_old: Option<&[Real]>,
    wpairs: &[[u32; 2]],
    walls: &[crate::wall::Wall],
    vals: &mut super::PairValues,
    hl: usize,
    force: &mut [Vec2],
    torque: &mut [Real],
    (stats, lanes): (bool, crate::lanes::Lanes),
) -> Result<(ForceStats, ForceStats)> {
    let np = list.0.len();
    let fs = pair_forces_listed(
        law,
        bodies,
        frame,
        list.0,
        list.1,
        list.2,
        hist_old,
        &mut vals.hist[..np * hl],
        &mut vals.force[..np],
        force,
        torque,
        stats,
        lanes,
    )?;
    let nwp = wpairs.len();
    let ws = wall_forces(
        law,
        bodies,
        frame,
        walls,
        wpairs,
        &mut vals.wall_hist[..nwp * hl],
        &mut vals.wall_force[..nwp],
        force,
        torque,
        &mut vals.wall_total[..walls.len()],
    )?;
    Ok((fs, ws))
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use crate::cell::Cell;
    use crate::contact::LinearCoulomb;
    use crate::geom::{Mat2, Real, Vec2};
    use crate::protocol::SplitMix64;
    use crate::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

    /// A frictional gas on a jittered grid with random motion, in a cell
    /// deformed by `l`.
    fn gas(l: Mat2) -> Scene<'static> {
        let law = LinearCoulomb {
            kn: 1e4,
            kt: 1e4,
            mu: 0.5,
            damping_ratio: 0.1,
        };
        let (n, m, pitch) = (144, 12, 1.6);
        let side = m as Real * pitch;
        let caps = Capacities::for_particles(n);
        let mut sc = Scene::new(
            caps,
            StepParams::new(ContactModel::LinearCoulomb(law)),
            Cell::periodic_rect(side, side),
        )
        .unwrap();
        let mut rng = SplitMix64::new(7);
        let mut uniform = move || rng.uniform();
        for k in 0..n {
            let x = Vec2::new(
                ((k % m) as Real + 0.5 + 0.2 * (uniform() - 0.5)) * pitch,
                ((k / m) as Real + 0.5 + 0.2 * (uniform() - 0.5)) * pitch,
            );
            sc.add_disk(&Disk::at_rest(x, 0.5 + 0.2 * uniform(), 1.0))
                .unwrap();
        }
        for k in 0..n {
            let v = Vec2::new(uniform() - 0.5, uniform() - 0.5) * 4.0;
            sc.set_motion(k, v, uniform() - 0.5).unwrap();
        }
        sc.set_velocity_gradient(l).unwrap();
        sc
    }

    /// The displacement bound kept from step to step is never below the
    /// displacement itself, in a still, a shearing and a compressing cell,
    /// over many rebuilds; so the rebuild test, which measures only when
    /// the bound fails it, decides as if it measured every step.
    #[test]
    fn the_displacement_bound_holds() {
        for l in [
            Mat2::zeros(),
            Mat2::new(0.0, 0.4, 0.0, 0.0),
            Mat2::new(-0.2, 0.05, 0.0, -0.1),
        ] {
            let mut sc = gas(l);
            let dt = 0.2 * sc.critical_time_step();
            let mut rebuilds = 0;
            for _ in 0..1500 {
                rebuilds += sc.step(dt).unwrap().rebuilt as usize;
                let d = sc.displacement_since_rebuild().unwrap();
                assert!(d <= sc.delta_bound, "{d} > {}", sc.delta_bound);
                assert!(d > 0.0);
            }
            assert!(rebuilds > 5, "{rebuilds} rebuilds");
        }
    }

    /// Every width of the pair loop's roots and normals (and of the
    /// sweeps, which go two disks at a time with AVX) steps a scene to the
    /// same bits, in a still and in a compressing cell, without damping,
    /// with local damping and gravity, and with local and viscous damping.
    #[test]
    fn every_lane_width_gives_the_same_bits() {
        use crate::integrate::Damping;
        use crate::lanes::Lanes;
        use alloc::vec::Vec;
        let dampings = [
            (Damping::NONE, Vec2::zeros()),
            (
                Damping {
                    local: 0.3,
                    viscous: 0.0,
                },
                Vec2::new(0.0, -0.5),
            ),
            (
                Damping {
                    local: 0.3,
                    viscous: 0.5,
                },
                Vec2::zeros(),
            ),
        ];
        let cells = [Mat2::zeros(), Mat2::new(-0.2, 0.05, 0.0, -0.1)];
        for (l, (damping, gravity)) in cells.into_iter().flat_map(|l| dampings.map(|d| (l, d))) {
            let mut states = Vec::new();
            for lanes in [Lanes::One, Lanes::baseline(), Lanes::detect()] {
                let mut sc = gas(l);
                let mut p = *sc.params();
                p.damping = damping;
                p.gravity = gravity;
                sc.set_params(p).unwrap();
                sc.set_lanes(lanes).unwrap();
                assert_eq!(sc.lanes(), lanes);
                let dt = 0.2 * sc.critical_time_step();
                let mut contacts = 0;
                for _ in 0..1500 {
                    contacts += sc.step(dt).unwrap().contacts;
                }
                assert!(contacts > 1000, "{contacts} contacts");
                let bits = |v: &[Vec2]| -> Vec<u64> {
                    v.iter()
                        .flat_map(|a| [a.x.to_bits(), a.y.to_bits()])
                        .collect()
                };
                let st = sc.last_stats();
                states.push((
                    bits(sc.positions()),
                    bits(sc.velocities()),
                    bits(sc.forces()),
                    sc.spins().iter().map(|w| w.to_bits()).collect::<Vec<_>>(),
                    // The statistics too (the widths' kicks sum the energies
                    // alike).
                    [
                        st.kinetic_translational,
                        st.kinetic_rotational,
                        st.mean_unbalanced_force,
                        st.mean_contact_force,
                    ]
                    .map(Real::to_bits),
                ));
            }
            assert!(states.windows(2).all(|w| w[0] == w[1]));
        }
    }

    /// In a still cell the steps of a run write the next drift ahead, the
    /// next step takes it unless it rebuilds, and the state is the same, bit
    /// for bit, as that of steps taken one by one; for every lane width,
    /// with the dashpot (old accelerations kept) and without.
    #[test]
    fn drifts_written_ahead_are_taken_and_give_the_same_bits() {
        use crate::lanes::Lanes;
        for (lanes, zeta) in [Lanes::baseline(), Lanes::detect()]
            .into_iter()
            .flat_map(|l| [(l, 0.1), (l, 0.0)])
        {
            let make = || {
                let mut sc = gas(Mat2::zeros());
                sc.set_lanes(lanes).unwrap();
                let mut p = *sc.params();
                if let ContactModel::LinearCoulomb(law) = &mut p.model {
                    law.damping_ratio = zeta;
                }
                p.skin = 0.2;
                sc.set_params(p).unwrap();
                sc.compute_forces().unwrap();
                sc
            };
            let (mut a, mut b) = (make(), make());
            let dt = 0.2 * a.critical_time_step();
            let (mut taken, mut rebuilt) = (0, 0);
            let mut ahead = None;
            for _ in 0..600 {
                let had = ahead.is_some();
                let (st, next) = a.transact(dt, false, true, ahead).unwrap();
                assert!(next.is_some(), "a plain kick in a still cell writes ahead");
                taken += (had && !st.rebuilt) as usize;
                rebuilt += st.rebuilt as usize;
                ahead = next;
                b.step(dt).unwrap();
            }
            assert!(
                rebuilt > 2 && taken > 500,
                "{taken} taken, {rebuilt} rebuilds"
            );
            assert_eq!(a.positions(), b.positions(), "{lanes:?} {zeta}");
            assert_eq!(a.velocities(), b.velocities());
            assert_eq!(a.spins(), b.spins());
            assert_eq!(a.angles(), b.angles());
            assert_eq!(a.forces(), b.forces());
        }
    }

    /// A run in a still cell that fails in the force loop of a step handed
    /// a drift written ahead stops with the state of the last good step,
    /// as the same steps one by one do, for overlap limits a little above
    /// the largest overlap at the start (so it fails at different steps:
    /// 73, 89 and 108, each of which takes the drift written ahead).
    #[test]
    fn a_run_that_fails_after_a_drift_written_ahead_keeps_the_last_good_state() {
        use crate::lanes::Lanes;
        for lanes in [Lanes::baseline(), Lanes::detect()] {
            for extra in [0.01, 0.02, 0.03] {
                let make = || {
                    let mut sc = gas(Mat2::zeros());
                    sc.set_lanes(lanes).unwrap();
                    let mut p = *sc.params();
                    p.skin = 0.2;
                    sc.set_params(p).unwrap();
                    let r = sc.compute_forces().unwrap().max_overlap_ratio;
                    p.max_overlap_fraction = r + extra;
                    sc.set_params(p).unwrap();
                    sc.compute_forces().unwrap();
                    sc
                };
                let (mut a, mut b) = (make(), make());
                let dt = 0.2 * a.critical_time_step();
                let mut ahead = None;
                let mut failed = None;
                for k in 0..2000 {
                    match a.transact(dt, false, true, ahead) {
                        Ok((_, next)) => ahead = next,
                        Err(e) => {
                            failed = Some((k, e, ahead.is_some()));
                            break;
                        }
                    }
                }
                let (k, e, had_ahead) = failed.expect("the run fails");
                assert!(had_ahead, "the failing step was handed a drift");
                for _ in 0..k {
                    b.step(dt).unwrap();
                }
                assert_eq!(b.step(dt), Err(e));
                assert_eq!(a.positions(), b.positions(), "{lanes:?} {extra}");
                assert_eq!(a.velocities(), b.velocities());
                assert_eq!(a.spins(), b.spins());
                assert_eq!(a.angles(), b.angles());
                assert_eq!(a.forces(), b.forces());
                assert_eq!(a.time(), b.time());
            }
        }
    }
}

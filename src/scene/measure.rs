//! Measurements of a scene's state: energies, momenta, stress.

use super::Scene;
use crate::geom::{cross, shift_vec, sqrt, Mat2, Real, Vec2};
use crate::status::Result;
use crate::timestep::{
    gershgorin_critical_step, gershgorin_omega_squared, gershgorin_omega_squared_split,
    lanczos_omega_squared, pair_critical_step, NetworkContact, DEFAULT_DT_FRACTION,
};

/// Linear and angular momentum of the fluctuating motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Momentum {
    /// Total linear momentum `sum m v` (mass length / time).
    pub linear: Vec2,
    /// Total angular momentum about the origin, `sum m x cross v + I w`
    /// (mass length^2 / time); meaningful in an open domain.
    pub angular: Real,
}

impl<'a> Scene<'a> {
    /// Kinetic energy `(translational, rotational)` of the committed state
    /// (energy).
    pub fn kinetic_energy(&self) -> (Real, Real) {
        let mut t = 0.0;
        let mut r = 0.0;
        for k in 0..self.n {
            let m = 1.0 / self.s.stat.inv_mass[k];
            let i = 1.0 / self.s.stat.inv_inertia[k];
            t += 0.5 * m * self.s.cur.v[k].norm_squared();
            r += 0.5 * i * self.s.cur.omega[k] * self.s.cur.omega[k];
        }
        (t, r)
    }

    /// Elastic energy stored in the touching contacts (energy).
    pub fn elastic_energy(&self) -> Real {
        let hl = self.params.model.history_len();
        let h = self.cell.h;
        let mut e = 0.0;
        let (pairs, shifts) = self.pairs();
        for (p, (pair, n)) in pairs.iter().zip(shifts).enumerate() {
            let (i, j) = (pair[0] as usize, pair[1] as usize);
            let b = self.s.cur.x[j] + shift_vec(&h, *n) - self.s.cur.x[i];
            let d = sqrt(b.norm_squared());
            let delta = self.s.stat.radius[i] + self.s.stat.radius[j] - d;
            if delta > 0.0 {
                e += self
                    .params
                    .model
                    .elastic_energy(delta, &self.s.vals.hist[p * hl..(p + 1) * hl]);
            }
        }
        for (p, pair) in self.s.wpairs.pairs[..self.s.wpairs.len].iter().enumerate() {
            let i = pair[0] as usize;
            let w = &self.s.walls[pair[1] as usize];
            let delta = self.s.stat.radius[i] - w.contact(self.s.cur.x[i]).distance;
            if delta > 0.0 {
                e += self
                    .params
                    .model
                    .elastic_energy(delta, &self.s.vals.wall_hist[p * hl..(p + 1) * hl]);
            }
        }
        e
    }

    /// Total momentum of the committed state.
    pub fn momentum(&self) -> Momentum {
        let mut m = Momentum::default();
        for k in 0..self.n {
            let mass = 1.0 / self.s.stat.inv_mass[k];
            let inertia = 1.0 / self.s.stat.inv_inertia[k];
            let v = self.s.cur.v[k];
            m.linear += v * mass;
            m.angular += mass * cross(self.s.cur.x[k], v) + inertia * self.s.cur.omega[k];
        }
        m
    }

    /// Average stress from the disk-disk contacts of the last evaluation,
    /// `sigma = -(1 / V) sum_c b_c (x) f_c` with `b_c` the branch vector from
    /// `i` to the image of `j` and `f_c` the force on `j`, `V = det h *
    /// thickness`; tension positive (force / length^2). With `kinetic`, the
    /// term `-(1 / V) sum m v (x) v` of the fluctuating velocities is added.
    pub fn stress(&self, kinetic: bool) -> Mat2 {
        let vol = self.cell.h.determinant() * self.params.thickness;
        let (mut s, _, _) = self.contact_pass(true, false);
        if kinetic {
            for k in 0..self.n {
                let v = self.s.cur.v[k];
                s -= crate::geom::outer(v, v) / self.s.stat.inv_mass[k];
            }
        }
        s / vol
    }
}

impl<'a> Scene<'a> {
    /// The pair (two-disk) critical time step of the scene:
    /// [`pair_critical_step`] for the two smallest masses (one smallest mass
    /// against a wall when the scene has a single disk), with the model's
    /// stiffnesses and damping (time). Infinite for an empty scene.
    ///
    /// The bound of one isolated contact: a dense packing's limit is lower
    /// (half of it on the hexagonal lattice with `kt = kn`); see
    /// [`Scene::packing_critical_time_step`] and
    /// [`Scene::packing_stability_limit`].
    pub fn critical_time_step(&self) -> Real {
        let (kn, kt) = self.params.model.stiffness();
        let zeta = self.params.model.damping_ratio();
        let (m1, m2) = crate::timestep::two_smallest_masses(&self.s.stat.inv_mass[..self.n]);
        if m1.is_infinite() {
            return Real::INFINITY;
        }
        pair_critical_step(kn, kt, zeta, m1, m2)
    }

    /// The step a scene uses by default: [`DEFAULT_DT_FRACTION`] of
    /// [`Scene::critical_time_step`] (time).
    pub fn default_time_step(&self) -> Real {
        DEFAULT_DT_FRACTION * self.critical_time_step()
    }

    /// The Gershgorin critical step over the touching contacts of the last
    /// evaluation, a rigorous lower bound on the stability limit of the
    /// current packing (see [`crate::timestep`]). `rows` is scratch of at
    /// least `3 * len()` values. [`Scene::packing_critical_time_step`] is
    /// the same bound with the scene's own scratch.
    pub fn packing_critical_step(&self, rows: &mut [Real]) -> Real {
        let s = &self.s;
        let net = Network::of(s, self.cell.h, self.n_walls);
        let w2 = gershgorin_omega_squared(
            net.kn_kt(&self.params).0,
            net.kn_kt(&self.params).1,
            net.contacts(),
            &s.stat.inv_mass[..self.n],
            &s.stat.inv_inertia[..self.n],
            &mut rows[..3 * self.n],
        );
        gershgorin_critical_step(w2, self.params.model.damping_ratio())
    }

    /// The packing critical time step: the Gershgorin bound
    /// `2 / w_max (sqrt(1 + zeta^2) - zeta)` with `w_max^2` bounded by the
    /// row sums of the mass-scaled stiffness matrix of the touching
    /// disk-disk and disk-wall contacts of the last evaluation, every
    /// tangential spring sticking (time). It is a rigorous lower bound on
    /// the linear stability limit of velocity Verlet and symplectic Euler
    /// for this contact network: 0.73 of it on the hexagonal lattice with
    /// `kt = kn`, 0.65-0.99 on the packings of `docs/ARCHITECTURE.md` ("The
    /// critical step of a packing"). Infinite without contacts; use
    /// [`Scene::critical_time_step`] (the pair bound) for a scene before its
    /// contacts form.
    ///
    /// The contacts are those of the last force evaluation; when the forces
    /// are stale (after a change of particles, motion, parameters or cell)
    /// they are evaluated first, as the next step would
    /// ([`Scene::compute_forces`], whose errors this returns). Otherwise the
    /// state is not changed: `&mut self` is for scratch (the buffers the
    /// next step overwrites anyway).
    pub fn packing_critical_time_step(&mut self) -> Result<Real> {
        if !self.forces_valid {
            self.compute_forces()?;
        }
        let w2 = self.gershgorin_w2();
        Ok(gershgorin_critical_step(
            w2,
            self.params.model.damping_ratio(),
        ))
    }

    /// The linear stability limit of the contact network of the last
    /// evaluation, `2 / w_max (sqrt(1 + zeta^2) - zeta)` with `w_max^2` the
    /// Lanczos estimate of the largest eigenvalue of the mass-scaled
    /// stiffness matrix (every tangential spring sticking; see
    /// [`crate::timestep::lanczos_omega_squared`]) (time). An estimate from
    /// above of the limit (the estimate of `w_max` is from below), within
    /// 0.1 % of it on the lattices and packings measured: steps above it are
    /// unstable while the network holds, steps below it may be stable. Costs
    /// about [`crate::timestep::LANCZOS_STEPS`] passes over the contacts.
    /// Infinite without contacts. Scratch, evaluation and errors as for
    /// [`Scene::packing_critical_time_step`].
    pub fn packing_stability_limit(&mut self) -> Result<Real> {
        if !self.forces_valid {
            self.compute_forces()?;
        }
        let w2 = self.lanczos_w2();
        Ok(gershgorin_critical_step(
            w2,
            self.params.model.damping_ratio(),
        ))
    }

    /// The Lanczos estimate of `w_max^2` of the last evaluation's network.
    pub(super) fn lanczos_w2(&mut self) -> Real {
        let n = self.n;
        let s = &mut self.s;
        let net = Network::of_parts(
            &s.cur.x[..n],
            &s.stat.radius[..n],
            &s.list,
            &s.vals,
            &s.wpairs,
            &s.walls[..self.n_walls],
            self.cell.h,
        );
        if net.contacts().next().is_none() {
            return 0.0;
        }
        let nx = &mut s.nxt;
        lanczos_omega_squared(
            net.kn_kt(&self.params),
            || net.contacts(),
            (&s.stat.inv_mass[..n], &s.stat.inv_inertia[..n]),
            (&mut nx.v[..n], &mut nx.omega[..n]),
            (&mut nx.f[..n], &mut nx.torque[..n]),
        )
    }

    /// The Gershgorin bound on `w_max^2` of the last evaluation's network.
    pub(super) fn gershgorin_w2(&mut self) -> Real {
        let n = self.n;
        let s = &mut self.s;
        let net = Network::of_parts(
            &s.cur.x[..n],
            &s.stat.radius[..n],
            &s.list,
            &s.vals,
            &s.wpairs,
            &s.walls[..self.n_walls],
            self.cell.h,
        );
        gershgorin_omega_squared_split(
            net.kn_kt(&self.params),
            net.contacts(),
            (&s.stat.inv_mass[..n], &s.stat.inv_inertia[..n]),
            (&mut s.nxt.f[..n], &mut s.nxt.torque[..n]),
        )
    }
}

/// The touching contacts of a scene's last evaluation, as the critical-step
/// bounds read them.
struct Network<'s> {
    x: &'s [Vec2],
    radius: &'s [Real],
    pairs: &'s [[u32; 2]],
    shifts: &'s [crate::geom::Shift],
    forces: &'s [[Real; 2]],
    wpairs: &'s [[u32; 2]],
    walls: &'s [crate::wall::Wall],
    h: Mat2,
}

impl<'s> Network<'s> {
    fn of(s: &'s super::Storage<'_>, h: Mat2, n_walls: usize) -> Network<'s> {
        let n = s.cur.x.len().min(s.stat.radius.len());
        Network::of_parts(
            &s.cur.x[..n],
            &s.stat.radius[..n],
            &s.list,
            &s.vals,
            &s.wpairs,
            &s.walls[..n_walls],
            h,
        )
    }

    fn of_parts(
        x: &'s [Vec2],
        radius: &'s [Real],
        list: &'s super::PairList<'_>,
        vals: &'s super::PairValues<'_>,
        wpairs: &'s super::WallPairs<'_>,
        walls: &'s [crate::wall::Wall],
        h: Mat2,
    ) -> Network<'s> {
        Network {
            x,
            radius,
            pairs: &list.pairs[..list.len],
            shifts: &list.shifts[..list.len],
            forces: &vals.force[..list.len],
            wpairs: &wpairs.pairs[..wpairs.len],
            walls,
            h,
        }
    }

    /// `(kn, kt)` of the model (`kt = 0` without friction).
    fn kn_kt(&self, p: &super::StepParams) -> (Real, Real) {
        p.model.stiffness()
    }

    /// Disk-disk contacts that touch (or carried a force in the last
    /// evaluation), then disk-wall contacts that touch.
    fn contacts(&self) -> impl Iterator<Item = NetworkContact> + '_ {
        let (x, r, h) = (self.x, self.radius, self.h);
        let disk = self
            .pairs
            .iter()
            .zip(self.shifts)
            .zip(self.forces)
            .filter_map(move |((p, s), f)| {
                let (i, j) = (p[0] as usize, p[1] as usize);
                let b = x[j] + shift_vec(&h, *s) - x[i];
                let d = sqrt(b.norm_squared());
                let delta = r[i] + r[j] - d;
                (delta > 0.0 || f[0] != 0.0)
                    .then(|| (i, Some(j), b / d, r[i] - 0.5 * delta, r[j] - 0.5 * delta))
            });
        let walls = self.walls;
        let wall = self.wpairs.iter().filter_map(move |p| {
            let i = p[0] as usize;
            let w = &walls[p[1] as usize];
            let c = w.contact(x[i]);
            let delta = r[i] - c.distance;
            (delta > 0.0).then(|| (i, None, -c.normal, r[i] - 0.5 * delta, 0.0))
        });
        disk.chain(wall)
    }
}

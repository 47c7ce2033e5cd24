//! Measurements of a scene's state: energies, momenta, stress.

use super::Scene;
use crate::geom::{cross, shift_vec, sqrt, Mat2, Real, Vec2};
use crate::timestep::{
    gershgorin_critical_step, gershgorin_omega_squared, pair_critical_step, DEFAULT_DT_FRACTION,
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
    /// The pair critical time step of the scene: [`pair_critical_step`] for
    /// the two smallest masses (one smallest mass against a wall when the
    /// scene has a single disk), with the model's stiffnesses and damping
    /// (time). Infinite for an empty scene.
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
    /// least `3 * len()` values.
    pub fn packing_critical_step(&self, rows: &mut [Real]) -> Real {
        let (kn, kt) = self.params.model.stiffness();
        let h = self.cell.h;
        let x = &self.s.cur.x;
        let r = &self.s.stat.radius;
        let (pairs, shifts) = self.pairs();
        let forces = self.pair_forces();
        let disk = pairs
            .iter()
            .zip(shifts)
            .zip(forces)
            .filter_map(|((p, s), f)| {
                let (i, j) = (p[0] as usize, p[1] as usize);
                let b = x[j] + shift_vec(&h, *s) - x[i];
                let d = sqrt(b.norm_squared());
                let delta = r[i] + r[j] - d;
                (delta > 0.0 || f[0] != 0.0)
                    .then(|| (i, Some(j), b / d, r[i] - 0.5 * delta, r[j] - 0.5 * delta))
            });
        let walls = &self.s.walls[..self.n_walls];
        let wall = self.s.wpairs.pairs[..self.s.wpairs.len]
            .iter()
            .filter_map(|p| {
                let i = p[0] as usize;
                let w = &walls[p[1] as usize];
                let c = w.contact(x[i]);
                let delta = r[i] - c.distance;
                (delta > 0.0).then(|| (i, None, -c.normal, r[i] - 0.5 * delta, 0.0))
            });
        let w2 = gershgorin_omega_squared(
            kn,
            kt,
            disk.chain(wall),
            &self.s.stat.inv_mass[..self.n],
            &self.s.stat.inv_inertia[..self.n],
            &mut rows[..3 * self.n],
        );
        gershgorin_critical_step(w2, self.params.model.damping_ratio())
    }
}

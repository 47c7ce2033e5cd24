//! Critical time steps.
//!
//! For an undamped linear oscillator of frequency `w`, velocity Verlet and
//! symplectic Euler are stable for `dt < 2 / w`; with a dashpot of damping
//! ratio `zeta` the bound is `dt < (2 / w) (sqrt(1 + zeta^2) - zeta)`.
//!
//! Two contact modes matter for disks (`I = m r^2 / 2`):
//! * normal: `w_n^2 = kn (1/m_i + 1/m_j)`;
//! * tangential with rotation: `w_t^2 = kt (1/m_i + 1/m_j + r_i^2/I_i +
//!   r_j^2/I_j) = 3 kt (1/m_i + 1/m_j)`, which is the faster one when
//!   `kt > kn / 3` (the seeds use `kt = kn`).
//!
//! [`pair_critical_step`] is the two-body bound with the two smallest masses,
//! the usual figure of LAMMPS, PFC and YADE users. A particle with `z`
//! contacts vibrates faster (roughly `sqrt(z / 2)` times); the
//! [`gershgorin_critical_step`] bound over a packing's actual contacts is a
//! rigorous lower bound on its stability limit (Gershgorin's theorem on the
//! mass-scaled stiffness matrix), valid while contacts neither open nor slide
//! faster than linearly.

use crate::geom::{sqrt, Real};

/// The damping factor `sqrt(1 + zeta^2) - zeta` of the stability bound.
pub fn damping_factor(zeta: Real) -> Real {
    sqrt(1.0 + zeta * zeta) - zeta
}

/// Critical step of one contact between masses `m_i` and `m_j` (use
/// `Real::INFINITY` for a wall) with stiffnesses `kn`, `kt` and normal damping
/// ratio `zeta`: `min(2 / w_n (sqrt(1 + zeta^2) - zeta), 2 / w_t)`.
pub fn pair_critical_step(kn: Real, kt: Real, zeta: Real, m_i: Real, m_j: Real) -> Real {
    let inv = 1.0 / m_i + 1.0 / m_j;
    let wn = sqrt(kn * inv);
    let mut dt = 2.0 / wn * damping_factor(zeta);
    if kt > 0.0 {
        let wt = sqrt(3.0 * kt * inv);
        dt = dt.min(2.0 / wt);
    }
    dt
}

/// The two smallest masses of a set given by its inverse masses, smallest
/// first (`Real::INFINITY` for each one missing): the pair that sets the
/// pair critical step ([`pair_critical_step`]).
pub fn two_smallest_masses(inv_mass: &[Real]) -> (Real, Real) {
    let (mut m1, mut m2) = (Real::INFINITY, Real::INFINITY);
    for &im in inv_mass {
        let m = 1.0 / im;
        if m < m1 {
            m2 = m1;
            m1 = m;
        } else if m < m2 {
            m2 = m;
        }
    }
    (m1, m2)
}

/// Upper bound on the squared highest frequency of a packing (Gershgorin
/// row sums of `M^-1/2 K M^-1/2`). `contacts` yields, per touching contact,
/// `(i, j, n, rho_i, rho_j)`: particle indices (`j = None` for a wall), the
/// unit normal from `i` to `j` and the two lever arms. `inv_mass` and
/// `inv_inertia` are per particle; `rows` is scratch of `3 * n` values.
pub fn gershgorin_omega_squared<I>(
    kn: Real,
    kt: Real,
    contacts: I,
    inv_mass: &[Real],
    inv_inertia: &[Real],
    rows: &mut [Real],
) -> Real
where
    I: Iterator<Item = (usize, Option<usize>, crate::geom::Vec2, Real, Real)>,
{
    rows.fill(0.0);
    for (i, j, n, rho_i, rho_j) in contacts {
        let t = crate::geom::perp(n);
        let si = sqrt(inv_mass[i]);
        let ri = sqrt(inv_inertia[i]);
        // Mass-scaled gradients of the normal and tangential relative
        // displacement: dofs (x_i, y_i, th_i, x_j, y_j, th_j).
        let (sj, rj) = match j {
            Some(j) => (sqrt(inv_mass[j]), sqrt(inv_inertia[j])),
            None => (0.0, 0.0),
        };
        let gn = [-n.x * si, -n.y * si, 0.0, n.x * sj, n.y * sj, 0.0];
        let gt = [
            -t.x * si,
            -t.y * si,
            -rho_i * ri,
            t.x * sj,
            t.y * sj,
            -rho_j * rj,
        ];
        for (k, g) in [(kn, gn), (kt, gt)] {
            if k <= 0.0 {
                continue;
            }
            let l1: Real = g.iter().map(|v| v.abs()).sum();
            for d in 0..3 {
                rows[3 * i + d] += k * g[d].abs() * l1;
                if let Some(j) = j {
                    rows[3 * j + d] += k * g[3 + d].abs() * l1;
                }
            }
        }
    }
    rows.iter().copied().fold(0.0, Real::max)
}

/// The Gershgorin critical step `2 / sqrt(w2_max) (sqrt(1 + zeta^2) - zeta)`
/// from [`gershgorin_omega_squared`]'s bound (infinite without contacts).
pub fn gershgorin_critical_step(omega_squared: Real, zeta: Real) -> Real {
    if omega_squared <= 0.0 {
        return Real::INFINITY;
    }
    2.0 / sqrt(omega_squared) * damping_factor(zeta)
}

/// The fraction of the pair critical step a scene uses by default.
///
/// 0.1 leaves room for coordination (a dense packing's own bound is about
/// `sqrt(2 / z)` of the pair bound, i.e. 0.5-0.7) and for the accuracy of
/// the dashpot and the tangential spring; the speed-accuracy charts in
/// `docs/PERFORMANCE.md` show what larger fractions cost in accuracy.
pub const DEFAULT_DT_FRACTION: Real = 0.1;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pair_modes() {
        // kt = kn: the tangential mode is sqrt(3) faster.
        let dt = pair_critical_step(1.0, 1.0, 0.0, 1.0, 1.0);
        assert!((dt - 2.0 / (6.0f64).sqrt()).abs() < 1e-15);
        let dt = pair_critical_step(1.0, 0.0, 0.0, 1.0, Real::INFINITY);
        assert!((dt - 2.0).abs() < 1e-15);
        assert!(
            pair_critical_step(1.0, 0.0, 0.5, 1.0, 1.0)
                < pair_critical_step(1.0, 0.0, 0.0, 1.0, 1.0)
        );
    }
}

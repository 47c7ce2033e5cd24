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
//!   `kt > kn / 3` (the papers use `kt = kn`).
//!
//! [`pair_critical_step`] is the two-body bound with the two smallest masses,
//! the usual figure of LAMMPS, PFC and YADE users. It is not the limit of a
//! packing: a disk with `z` contacts vibrates faster. On the hexagonal
//! lattice with `kt = kn` the highest mode is every disk spinning the same
//! way, each tangential spring stretched by `2 r theta`, `w^2 = 24 kt / m`
//! against the pair's `6 kt / m`: the limit is half the pair bound.
//!
//! For the packing in hand, over its actual contacts (the mass-scaled
//! stiffness matrix `M^-1/2 K M^-1/2`, every tangential spring sticking):
//! * [`gershgorin_omega_squared`] bounds `w_max^2` from above (Gershgorin's
//!   theorem), so [`gershgorin_critical_step`] is a rigorous lower bound on
//!   the linear stability limit: measured at 0.65-0.99 of it on lattices
//!   and packings (`docs/ARCHITECTURE.md`, "The critical step of a
//!   packing");
//! * [`lanczos_omega_squared`] estimates `w_max^2` from below (Ritz values
//!   never exceed the largest eigenvalue), within 0.1 % on the same cases:
//!   the limit itself, from above.
//!
//! Both are linear: a contact that opens or slides softens the network (the
//! limit rises); one that forms stiffens it.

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
    I: Iterator<Item = NetworkContact>,
{
    rows.fill(0.0);
    gershgorin_rows(kn, kt, contacts, (inv_mass, inv_inertia), |k, d, v| {
        rows[3 * k + d] += v
    });
    rows.iter().copied().fold(0.0, Real::max)
}

/// [`gershgorin_omega_squared`] with its scratch split into translational
/// and rotational rows (one `Vec2` and one value per particle).
pub fn gershgorin_omega_squared_split<I>(
    (kn, kt): (Real, Real),
    contacts: I,
    (inv_mass, inv_inertia): (&[Real], &[Real]),
    (rt, rr): (&mut [crate::geom::Vec2], &mut [Real]),
) -> Real
where
    I: Iterator<Item = NetworkContact>,
{
    rt.fill(crate::geom::Vec2::zeros());
    rr.fill(0.0);
    gershgorin_rows(
        kn,
        kt,
        contacts,
        (inv_mass, inv_inertia),
        |k, d, v| match d {
            0 => rt[k].x += v,
            1 => rt[k].y += v,
            _ => rr[k] += v,
        },
    );
    let mut w2: Real = 0.0;
    for (t, r) in rt.iter().zip(rr.iter()) {
        w2 = w2.max(t.x).max(t.y).max(*r);
    }
    w2
}

/// Adds each contact's share of the Gershgorin row sums through `add(k, d,
/// value)` (particle `k`, dof `d`: 0, 1 translation, 2 rotation).
fn gershgorin_rows<I>(
    kn: Real,
    kt: Real,
    contacts: I,
    (inv_mass, inv_inertia): (&[Real], &[Real]),
    mut add: impl FnMut(usize, usize, Real),
) where
    I: Iterator<Item = NetworkContact>,
{
    for c in contacts {
        let (i, j) = (c.0, c.1);
        let g = gradients(&c, inv_mass, inv_inertia);
        for (k, g) in [(kn, g[0]), (kt, g[1])] {
            if k <= 0.0 {
                continue;
            }
            let l1: Real = g.iter().map(|v| v.abs()).sum();
            for d in 0..3 {
                add(i, d, k * g[d].abs() * l1);
                if let Some(j) = j {
                    add(j, d, k * g[3 + d].abs() * l1);
                }
            }
        }
    }
}

/// The Gershgorin critical step `2 / sqrt(w2_max) (sqrt(1 + zeta^2) - zeta)`
/// from [`gershgorin_omega_squared`]'s bound (infinite without contacts).
pub fn gershgorin_critical_step(omega_squared: Real, zeta: Real) -> Real {
    if omega_squared <= 0.0 {
        return Real::INFINITY;
    }
    2.0 / sqrt(omega_squared) * damping_factor(zeta)
}

/// One contact of a packing for the bounds below: `(i, j, n, rho_i,
/// rho_j)`, the particle indices (`j = None` for a wall), the unit normal
/// from `i` to `j` and the two lever arms (centre to contact point).
pub type NetworkContact = (usize, Option<usize>, crate::geom::Vec2, Real, Real);

/// Most Lanczos iterations of [`lanczos_omega_squared`].
pub const LANCZOS_STEPS: usize = 32;

/// Mass-scaled gradients of one contact's normal and tangential relative
/// displacement over the dofs `(x_i, y_i, th_i, x_j, y_j, th_j)`.
fn gradients(c: &NetworkContact, inv_mass: &[Real], inv_inertia: &[Real]) -> [[Real; 6]; 2] {
    let (i, j, n, rho_i, rho_j) = *c;
    let t = crate::geom::perp(n);
    let si = sqrt(inv_mass[i]);
    let ri = sqrt(inv_inertia[i]);
    let (sj, rj) = match j {
        Some(j) => (sqrt(inv_mass[j]), sqrt(inv_inertia[j])),
        None => (0.0, 0.0),
    };
    [
        [-n.x * si, -n.y * si, 0.0, n.x * sj, n.y * sj, 0.0],
        [
            -t.x * si,
            -t.y * si,
            -rho_i * ri,
            t.x * sj,
            t.y * sj,
            -rho_j * rj,
        ],
    ]
}

/// `y += A x` with `A = M^-1/2 K M^-1/2` the mass-scaled stiffness matrix of
/// the contacts (normal springs `kn`, tangential springs `kt`, all sticking),
/// vectors split into translational (`Vec2`) and rotational parts.
fn stiffness_product<I>(
    (kn, kt): (Real, Real),
    contacts: I,
    (inv_mass, inv_inertia): (&[Real], &[Real]),
    (xt, xr): (&[crate::geom::Vec2], &[Real]),
    (yt, yr): (&mut [crate::geom::Vec2], &mut [Real]),
) where
    I: Iterator<Item = NetworkContact>,
{
    for c in contacts {
        let (i, j) = (c.0, c.1);
        let g = gradients(&c, inv_mass, inv_inertia);
        for (k, g) in [(kn, g[0]), (kt, g[1])] {
            if k <= 0.0 {
                continue;
            }
            let mut d = g[0] * xt[i].x + g[1] * xt[i].y + g[2] * xr[i];
            if let Some(j) = j {
                d += g[3] * xt[j].x + g[4] * xt[j].y + g[5] * xr[j];
            }
            let d = k * d;
            yt[i].x += g[0] * d;
            yt[i].y += g[1] * d;
            yr[i] += g[2] * d;
            if let Some(j) = j {
                yt[j].x += g[3] * d;
                yt[j].y += g[4] * d;
                yr[j] += g[5] * d;
            }
        }
    }
}

fn dot(
    (at, ar): (&[crate::geom::Vec2], &[Real]),
    (bt, br): (&[crate::geom::Vec2], &[Real]),
) -> Real {
    let mut s = 0.0;
    for (a, b) in at.iter().zip(bt) {
        s += a.x * b.x + a.y * b.y;
    }
    for (a, b) in ar.iter().zip(br) {
        s += a * b;
    }
    s
}

/// The largest eigenvalue of the symmetric tridiagonal matrix of diagonal
/// `a` and off-diagonal `b` (`b.len() + 1 == a.len()`), by bisection on the
/// Sturm sequence to the last bits.
fn tridiagonal_max_eigenvalue(a: &[Real], b: &[Real]) -> Real {
    // Gershgorin interval of the tridiagonal matrix.
    let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
    for k in 0..a.len() {
        let r = if k > 0 { b[k - 1].abs() } else { 0.0 } + b.get(k).map_or(0.0, |v| v.abs());
        lo = lo.min(a[k] - r);
        hi = hi.max(a[k] + r);
    }
    let tiny = Real::EPSILON * (hi.abs() + lo.abs()) + Real::MIN_POSITIVE;
    // Number of eigenvalues below x.
    let below = |x: Real| {
        let mut count = 0;
        let mut q = 1.0;
        for k in 0..a.len() {
            let b2 = if k > 0 { b[k - 1] * b[k - 1] } else { 0.0 };
            q = a[k] - x - if k > 0 { b2 / q } else { 0.0 };
            if q == 0.0 {
                q = tiny;
            }
            if q < 0.0 {
                count += 1;
            }
        }
        count
    };
    let n = a.len();
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if below(mid) < n {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

/// An estimate from below of the squared highest frequency of a packing,
/// the largest eigenvalue of `M^-1/2 K M^-1/2` (normal springs `kn`,
/// tangential springs `kt` sticking), by [`LANCZOS_STEPS`] Lanczos steps
/// from a fixed start vector.
///
/// Every Ritz value lies in the spectrum's range, so the estimate never
/// exceeds the true value (up to rounding), and it converges to it fast:
/// on the lattices and packings of `docs/ARCHITECTURE.md` ("The critical
/// step of a packing") it is within 0.1 % of it. `contacts()` yields the
/// contacts as for [`gershgorin_omega_squared`] and is called once per
/// iteration; `q` and `p` are scratch of one value per dof (translational
/// and rotational parts, `inv_mass.len()` particles).
pub fn lanczos_omega_squared<F, I>(
    (kn, kt): (Real, Real),
    contacts: F,
    (inv_mass, inv_inertia): (&[Real], &[Real]),
    q: (&mut [crate::geom::Vec2], &mut [Real]),
    p: (&mut [crate::geom::Vec2], &mut [Real]),
) -> Real
where
    F: Fn() -> I,
    I: Iterator<Item = NetworkContact>,
{
    let n = inv_mass.len();
    let (mut qt, mut qr) = (&mut q.0[..n], &mut q.1[..n]);
    let (mut pt, mut pr) = (&mut p.0[..n], &mut p.1[..n]);
    // A fixed start with a component along every mode in practice
    // (xorshift values in [-1, 1)).
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as Real / (1u64 << 52) as Real - 1.0
    };
    for k in 0..n {
        qt[k] = crate::geom::Vec2::new(next(), next());
        qr[k] = next();
        pt[k] = crate::geom::Vec2::zeros();
        pr[k] = 0.0;
    }
    let norm = sqrt(dot((qt, qr), (qt, qr)));
    if norm.is_nan() || norm <= 0.0 {
        return 0.0;
    }
    for k in 0..n {
        qt[k] /= norm;
        qr[k] /= norm;
    }
    let mut alpha = [0.0; LANCZOS_STEPS];
    let mut beta = [0.0; LANCZOS_STEPS];
    let mut beta_prev = 0.0;
    let mut len = 0;
    for step in 0..LANCZOS_STEPS {
        // p = A q - beta_prev p_old
        for k in 0..n {
            pt[k] *= -beta_prev;
            pr[k] *= -beta_prev;
        }
        stiffness_product(
            (kn, kt),
            contacts(),
            (inv_mass, inv_inertia),
            (qt, qr),
            (pt, pr),
        );
        let a = dot((pt, pr), (qt, qr));
        for k in 0..n {
            pt[k] -= qt[k] * a;
            pr[k] -= qr[k] * a;
        }
        let b = sqrt(dot((pt, pr), (pt, pr)));
        alpha[step] = a;
        beta[step] = b;
        len = step + 1;
        if b.is_nan() || b <= 1e-12 * a.abs() {
            break;
        }
        core::mem::swap(&mut pt, &mut qt);
        core::mem::swap(&mut pr, &mut qr);
        for k in 0..n {
            qt[k] /= b;
            qr[k] /= b;
        }
        beta_prev = b;
    }
    tridiagonal_max_eigenvalue(&alpha[..len], &beta[..len - 1]).max(0.0)
}

/// The linear stability limit of the leapfrog family (velocity Verlet,
/// symplectic Euler) for a squared highest frequency `omega_squared`:
/// `2 / omega (sqrt(1 + zeta^2) - zeta)`, infinite without stiffness. With
/// the Gershgorin bound it is a safe step; with the Lanczos estimate it is
/// the limit itself.
pub fn stability_limit(omega_squared: Real, zeta: Real) -> Real {
    gershgorin_critical_step(omega_squared, zeta)
}

/// The fraction of the pair critical step a scene uses by default.
///
/// 0.1 leaves room for coordination (a dense packing's own limit is 0.50-0.71
/// of the pair bound, 0.5 on the hexagonal lattice with `kt = kn`) and for
/// the accuracy of the dashpot and the tangential spring; the speed-accuracy
/// charts in `docs/PERFORMANCE.md` show what larger fractions cost in
/// accuracy. It is also below the packing's Gershgorin bound (0.36-0.71 of
/// the pair bound on the packings measured), so the default step was safe
/// on every packing measured.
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

    #[test]
    fn one_contact_bounds_are_the_pair_bound() {
        use crate::geom::Vec2;
        // Two unit disks (m = 1, I = 1/2, r = 1) touching along a slanted
        // normal: w^2 = 2 kn / m (normal) and 6 kt / m (tangential).
        let n = Vec2::new(0.6, 0.8);
        let contact = || core::iter::once((0usize, Some(1usize), n, 1.0, 1.0));
        let (im, ii) = ([1.0, 1.0], [2.0, 2.0]);
        for (kn, kt) in [(1.0, 1.0), (1.0, 0.0), (1.0, 0.2)] {
            let exact = Real::max(2.0 * kn, 6.0 * kt);
            let (mut qt, mut qr) = ([Vec2::zeros(); 2], [0.0; 2]);
            let (mut pt, mut pr) = ([Vec2::zeros(); 2], [0.0; 2]);
            let l = lanczos_omega_squared(
                (kn, kt),
                contact,
                (&im, &ii),
                (&mut qt, &mut qr),
                (&mut pt, &mut pr),
            );
            assert!(
                (l - exact).abs() < 1e-12 * exact,
                "{kn} {kt}: {l} vs {exact}"
            );
            let mut rows = [0.0; 6];
            let g = gershgorin_omega_squared(kn, kt, contact(), &im, &ii, &mut rows);
            let gs =
                gershgorin_omega_squared_split((kn, kt), contact(), (&im, &ii), (&mut pt, &mut pr));
            assert_eq!(g.to_bits(), gs.to_bits());
            assert!(g >= exact * (1.0 - 1e-12), "{kn} {kt}: {g} < {exact}");
            let dt = pair_critical_step(kn, kt, 0.0, 1.0, 1.0);
            assert!((stability_limit(l, 0.0) / dt - 1.0).abs() < 1e-12);
        }
    }

    #[test]
    fn tridiagonal_largest_eigenvalue() {
        // [[2, 1], [1, 2]]: 3 and 1; the 1x1 case; a path graph of 5
        // (eigenvalues 2 - 2 cos(k pi / 6)), largest 2 + sqrt(3).
        assert!((tridiagonal_max_eigenvalue(&[2.0, 2.0], &[1.0]) - 3.0).abs() < 1e-14);
        assert_eq!(tridiagonal_max_eigenvalue(&[4.0], &[]), 4.0);
        let l = tridiagonal_max_eigenvalue(&[2.0; 5], &[-1.0; 4]);
        assert!((l - (2.0 + (3.0 as Real).sqrt())).abs() < 1e-13, "{l}");
    }
}

//! Contact-normal fabric and the stress-force-fabric relation (Li et al.,
//! eqs. 1-7) on lattices, synthetic directional data and under rotation
//! and relabelling.
//!
//! Tolerances: a unit normal `b / |b|` carries about one ulp, so means of
//! `n n` agree with their exact values to 1e-15 and `D = 4 (N - I/2)` to
//! 1e-14; reordered sums (relabelling) and rotated coordinates of size ~10
//! agree to 1e-13 relative. The synthetic star data test the order of the
//! approximations, with bounds stated beside each check.

mod voidcell_common;

use dem2d::fabric::{
    contact_fabric, contact_stress, stress_force_fabric, Contacts, StressForceFabric,
};
use dem2d::geom::{cos, sin, Mat2, Real, Shift, Vec2};
use dem2d::graph::Domain;
use dem2d::Status;
use std::f64::consts::PI;
use voidcell_common::*;

/// Forces `[normal, tangential]` of a test scene: its normal forces and
/// tangential ones drawn in `(-0.3, 0.3)` times the normal force.
fn forces(s: &Scene, seed: u64) -> Vec<[Real; 2]> {
    let mut rng = Rng(seed);
    s.forces.iter().map(|f| [*f, 0.3 * f * rng.sym()]).collect()
}

fn contacts<'a>(s: &'a Scene, f: &'a [[Real; 2]]) -> Contacts<'a> {
    Contacts {
        positions: &s.x,
        pairs: &s.pairs,
        shifts: &s.shifts,
        forces: f,
        domain: s.domain,
    }
}

fn rot(t: Real) -> Mat2 {
    Mat2::new(cos(t), -sin(t), sin(t), cos(t))
}

#[test]
fn hexagonal_lattice_is_isotropic() {
    let s = triangular(6, 4, 1.0);
    let f = forces(&s, 1);
    let c = contact_fabric(&contacts(&s, &f)).unwrap();
    assert_eq!(c.contacts, s.pairs.len());
    // Directions at 0, 60 and 120 degrees: N = I/2 up to the rounding of
    // the normals (a few ulps of 1 per entry).
    assert!((c.moment - Mat2::identity() * 0.5).norm() < 1e-15, "{c:?}");
    // D = 4 (N - I/2) carries that rounding times 4.
    assert!(c.anisotropy.magnitude < 1e-14, "{c:?}");
    assert!((c.second_kind() - Mat2::identity()).norm() < 1e-14);
    // The rank-two density is uniform: 1 / (2 pi) per radian.
    let e = c.density(Vec2::new(0.6, 0.8));
    assert!((e - 0.5 / PI).abs() < 1e-15);
}

#[test]
fn square_lattice_is_isotropic_exactly() {
    let s = square(5);
    let c = contact_fabric(&contacts(&s, &[])).unwrap();
    // Unit branch vectors along the axes: every operation is exact.
    assert_eq!(c.moment, Mat2::identity() * 0.5);
    assert_eq!(c.anisotropy.magnitude, 0.0);
    assert_eq!(c.contacts, 50);
}

#[test]
fn stretched_lattice_has_the_anisotropy_of_its_mapped_directions() {
    // x -> diag(s, 1) x: the three lattice directions become (s, 0) and
    // (+-s/2, sqrt(3)/2), so N_xx = (1 + 2 s^2 / (s^2 + 3)) / 3, N_xy = 0
    // and d = 2 (N_xx - N_yy) along x.
    let st = 1.3;
    let mut s = triangular(6, 4, 1.0);
    s.map(&Mat2::new(st, 0.0, 0.0, 1.0));
    let c = contact_fabric(&contacts(&s, &[])).unwrap();
    let nxx = (1.0 + 2.0 * st * st / (st * st + 3.0)) / 3.0;
    let want = Mat2::new(nxx, 0.0, 0.0, 1.0 - nxx);
    // Rounding of the normals only: a few ulps.
    assert!((c.moment - want).norm() < 1e-15, "{:?}", c.moment);
    assert!((c.anisotropy.magnitude - 2.0 * (2.0 * nxx - 1.0)).abs() < 1e-14);
    assert!(c.anisotropy.direction.abs() < 1e-12);
    // A general map F: N is the mean of the three mapped unit directions.
    let fm = Mat2::new(1.1, 0.35, -0.2, 0.8);
    let mut s = triangular(6, 4, 1.0);
    s.map(&fm);
    let c = contact_fabric(&contacts(&s, &[])).unwrap();
    let mut want = Mat2::zeros();
    for t in [0.0, PI / 3.0, 2.0 * PI / 3.0] {
        let e = fm * Vec2::new(cos(t), sin(t));
        let e = e / e.norm();
        want += e * e.transpose() / 3.0;
    }
    assert!(
        (c.moment - want).norm() < 1e-15,
        "{:?} vs {want:?}",
        c.moment
    );
    let (l1, l2) = {
        let m = 0.5 * want.trace();
        let r = ((0.5 * (want[(0, 0)] - want[(1, 1)])).powi(2) + want[(0, 1)].powi(2)).sqrt();
        (m + r, m - r)
    };
    assert!((c.anisotropy.magnitude - 2.0 * (l1 - l2)).abs() < 1e-14);
}

#[test]
fn one_contact_direction_gives_n_n() {
    let t = 0.3;
    let n = Vec2::new(cos(t), sin(t));
    let x: Vec<Vec2> = (0..4)
        .map(|k| n * (k as Real * 1.7) + Vec2::new(2.0, -1.0))
        .collect();
    let pairs = [[0u32, 1], [2, 1], [2, 3]];
    let c = Contacts {
        positions: &x,
        pairs: &pairs,
        shifts: &[],
        forces: &[],
        domain: Domain::Open,
    };
    let fab = contact_fabric(&c).unwrap();
    // n n whatever the orientation of the pair; rounding of the normals.
    assert!((fab.moment - n * n.transpose()).norm() < 1e-15, "{fab:?}");
    // D = 4 (n n - I/2) has eigenvalues +-2 with the major one along n.
    assert!((fab.anisotropy.magnitude - 2.0).abs() < 1e-14);
    assert!((fab.anisotropy.direction - t).abs() < 1e-14);
    // No fit of a force direction tensor exists in two dimensions then.
    let f = [[1.0, 0.0]; 3];
    let c = Contacts { forces: &f, ..c };
    assert_eq!(
        stress_force_fabric(&c, 1.0).unwrap_err(),
        Status::InvalidArgument
    );
}

#[test]
fn trace_is_one_and_zero_force_pairs_are_skipped() {
    let s = perturbed(10, 8, 0.15, 0.25, 4);
    let f = forces(&s, 5);
    let c = contact_fabric(&contacts(&s, &f)).unwrap();
    // A mean of unit n n: trace 1 to the rounding of the mean.
    assert!((c.moment.trace() - 1.0).abs() < 1e-15);
    let bearing = s.forces.iter().filter(|f| **f != 0.0).count();
    assert_eq!(c.contacts, bearing);
    assert!(bearing < s.pairs.len());
}

/// A permutation `perm` of `0..n` (new index of old `i`).
fn permutation(n: usize, seed: u64) -> Vec<u32> {
    let mut rng = Rng(seed);
    let mut p: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        p.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    p
}

fn close(a: &Mat2, b: &Mat2, tol: Real) -> bool {
    (a - b).norm() <= tol * b.norm().max(1e-300)
}

/// The SFF tensors of `b` are those of `a` rotated by `r` (relative `tol`).
fn rotated(a: &StressForceFabric, b: &StressForceFabric, r: &Mat2, tol: Real) {
    let rt = |m: &Mat2| r * m * r.transpose();
    assert!(close(&b.normal.moment, &rt(&a.normal.moment), tol));
    assert!(close(&b.stress, &rt(&a.stress), tol));
    assert!(close(&b.vector.a, &rt(&a.vector.a), tol));
    assert!(close(&b.force.a, &rt(&a.force.a), tol));
    assert!(close(&b.stress_eq2(), &rt(&a.stress_eq2()), tol));
    assert!(close(&b.stress_eq7(), &rt(&a.stress_eq7()), tol));
    assert!((b.zeta - a.zeta).abs() <= tol);
    assert!((b.normal.anisotropy.magnitude - a.normal.anisotropy.magnitude).abs() <= tol);
}

#[test]
fn relabelling_changes_nothing() {
    let s = perturbed(10, 8, 0.15, 0.2, 6);
    let f = forces(&s, 7);
    let n = s.x.len();
    let perm = permutation(n, 8);
    let mut t = s.clone();
    for (x, &p) in s.x.iter().zip(&perm) {
        t.x[p as usize] = *x;
    }
    // Contacts listed in reverse, half of them the other way round: the
    // normal flips and the force on the new j is minus the old one, so the
    // components [normal, tangential] stay the same.
    let mut rng = Rng(9);
    t.pairs.clear();
    t.shifts.clear();
    let mut f2 = Vec::new();
    for c in (0..s.pairs.len()).rev() {
        let [i, j] = s.pairs[c];
        let nn: Shift = s.shifts[c];
        let (i, j) = (perm[i as usize], perm[j as usize]);
        if rng.unit() < 0.5 {
            t.pairs.push([i, j]);
            t.shifts.push(nn);
        } else {
            t.pairs.push([j, i]);
            t.shifts.push([-nn[0], -nn[1]]);
        }
        f2.push(f[c]);
    }
    let a = stress_force_fabric(&contacts(&s, &f), 80.0).unwrap();
    let b = stress_force_fabric(&contacts(&t, &f2), 80.0).unwrap();
    // Only the order of the sums changed: rounding.
    rotated(&a, &b, &Mat2::identity(), 1e-13);
    assert_eq!(a.entries, b.entries);
}

#[test]
fn rotation_rotates_the_tensors() {
    let s = perturbed(10, 8, 0.15, 0.2, 10);
    let f = forces(&s, 11);
    let a = stress_force_fabric(&contacts(&s, &f), 80.0).unwrap();
    // 90 degrees on the torus: x -> R x, h -> R h, shifts unchanged.
    let r = rot(0.5 * PI);
    let r = r.map(|v| v.round());
    let mut t = s.clone();
    t.map(&r);
    let b = stress_force_fabric(&contacts(&t, &f), 80.0).unwrap();
    rotated(&a, &b, &r, 1e-13);
    // An arbitrary angle on an open patch (the contacts inside the cell).
    let mut o = s.clone();
    let keep: Vec<usize> = (0..o.pairs.len())
        .filter(|c| o.shifts[*c] == [0, 0])
        .collect();
    o.pairs = keep.iter().map(|c| s.pairs[*c]).collect();
    let fo: Vec<[Real; 2]> = keep.iter().map(|c| f[*c]).collect();
    o.shifts.clear();
    o.domain = Domain::Open;
    let a = stress_force_fabric(&contacts(&o, &fo), 80.0).unwrap();
    let r = rot(0.77);
    let mut ot = o.clone();
    ot.map(&r);
    let b = stress_force_fabric(&contacts(&ot, &fo), 80.0).unwrap();
    // The rotated positions carry a rounding of about 1e-16 of their size
    // (~10) into branch vectors of length ~1: 1e-14 relative.
    rotated(&a, &b, &r, 1e-13);
    assert!(
        (a.normal.anisotropy.direction + 0.77 - b.normal.anisotropy.direction).abs() < 1e-12
            || (a.normal.anisotropy.direction + 0.77 - PI - b.normal.anisotropy.direction).abs()
                < 1e-12
    );
}

#[test]
fn decomposition_is_an_identity() {
    let s = perturbed(12, 10, 0.15, 0.2, 12);
    let f = forces(&s, 13);
    let vol = s.h().determinant() * 0.7;
    let c = contacts(&s, &f);
    let d = stress_force_fabric(&c, vol).unwrap();
    // Eq. 1 summed over both sides is the branch-vector form, bit for bit.
    let sigma = contact_stress(&c, vol).unwrap();
    assert_eq!(d.stress, sigma);
    assert_eq!(d.entries, 2 * d.normal.contacts);
    // The fitted products plus the residual correlation: rounding of sums
    // of O(100) terms of size |sigma|.
    assert!(close(&d.stress_exact(), &sigma, 1e-13), "{d:?}");
    // Eq. 6 holds exactly for the least-squares fit:
    // L^c = v0 [(I + G^c)/2 + (D + G^c D)/4].
    let (g, dd) = (d.vector.g, d.normal.anisotropy.tensor);
    let l = ((Mat2::identity() + g) * 0.5 + (dd + g * dd) * 0.25) * d.vector.scale;
    assert!(close(&l, &d.vector_moment, 1e-14));
    // The trace of eq. 2 is exact by the choice of zeta.
    assert!((d.stress_eq2().trace() - sigma.trace()).abs() < 1e-13 * sigma.norm());
    // The two sides' contact vectors add up to the branch vector: the mean
    // contact vector length is half the mean branch length.
    let h = s.h();
    let mut sum = 0.0;
    for (k, p) in s.pairs.iter().enumerate() {
        if f[k] != [0.0, 0.0] {
            let n = s.shifts[k];
            let b =
                s.x[p[1] as usize] + h * Vec2::new(n[0] as Real, n[1] as Real) - s.x[p[0] as usize];
            sum += b.norm();
        }
    }
    let mean = 0.5 * sum / c.count() as Real;
    assert!((d.vector_moment.trace() - mean).abs() < 1e-14 * mean);
}

/// `k` contacts of particle 0 in an open plane with directions at the
/// quantiles `(m + 1/2) / k` of the density
/// `(1 + a cos 2 (theta - t_a)) / (2 pi)`, branch lengths
/// `1 + a_l cos 2 (theta - t_l)`, normal forces `1 + a_n cos 2 (theta - t_n)`
/// and tangential forces `-a_t sin 2 (theta - t_t)` (Rothenburg and
/// Bathurst's harmonic forms). Returns positions, pairs and forces.
fn star(k: usize, amp: [Real; 4], ang: [Real; 4]) -> (Vec<Vec2>, Vec<[u32; 2]>, Vec<[Real; 2]>) {
    let [a, al, an, at] = amp;
    let [ta, tl, tn, tt] = ang;
    let cdf = |t: Real| (t + 0.5 * a * (sin(2.0 * (t - ta)) + sin(2.0 * ta))) / (2.0 * PI);
    let mut x = vec![Vec2::new(0.3, -0.2)];
    let mut pairs = Vec::new();
    let mut f = Vec::new();
    for m in 0..k {
        let u = (m as Real + 0.5) / k as Real;
        let mut t = 2.0 * PI * u;
        for _ in 0..50 {
            let step = (cdf(t) - u) * 2.0 * PI / (1.0 + a * cos(2.0 * (t - ta)));
            t -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        let n = Vec2::new(cos(t), sin(t));
        x.push(x[0] + n * (1.0 + al * cos(2.0 * (t - tl))));
        pairs.push([0, m as u32 + 1]);
        f.push([1.0 + an * cos(2.0 * (t - tn)), -at * sin(2.0 * (t - tt))]);
    }
    (x, pairs, f)
}

fn star_sff(eps: Real, ang: [Real; 4]) -> StressForceFabric {
    let (x, pairs, f) = star(720, [0.8 * eps, 0.6 * eps, 1.0 * eps, 0.7 * eps], ang);
    let c = Contacts {
        positions: &x,
        pairs: &pairs,
        shifts: &[],
        forces: &f,
        domain: Domain::Open,
    };
    stress_force_fabric(&c, 1.0).unwrap()
}

#[test]
fn eqs_2_and_7_are_exact_to_first_order() {
    // Non-coaxial harmonics: the neglected terms are products of two
    // anisotropies, so halving them all divides the error by 4 (up to a
    // third-order correction of relative size ~eps).
    let ang = [0.3, 0.5, 0.2, 0.4];
    let err = |eps: Real| {
        let d = star_sff(eps, ang);
        let s = d.stress;
        let p = -0.5 * s.trace();
        (
            (d.stress_eq2() - s).norm() / p,
            (d.stress_eq7() - s).norm() / p,
            d,
        )
    };
    let (e2a, e7a, da) = err(0.2);
    let (e2b, e7b, db) = err(0.1);
    let (e2c, e7c, _) = err(0.05);
    for (big, small) in [(e2a, e2b), (e2b, e2c), (e7a, e7b), (e7b, e7c)] {
        let ratio = big / small;
        assert!((3.3..4.7).contains(&ratio), "{big} / {small} = {ratio}");
    }
    // The errors are second order, with coefficients below 1 for these
    // amplitudes (at most 0.2 each), while the deviator is first order.
    assert!(e2a < 0.2 * 0.2 && e7a < 0.2 * 0.2, "{e2a} {e7a}");
    let dev = |m: Mat2| (m - Mat2::identity() * (0.5 * m.trace())).norm();
    assert!(dev(da.stress) / (-0.5 * da.stress.trace()) > 0.1);
    // h (the joint products) and zeta - 1 (residual correlation) are of
    // second order too.
    assert!(da.h.abs() < 0.04 && (da.zeta - 1.0).abs() < 0.04, "{da:?}");
    assert!(db.h.abs() < 0.25 * 0.04 && (db.zeta - 1.0).abs() < 0.25 * 0.04);
}

#[test]
fn coaxial_harmonics_give_the_rothenburg_bathurst_magnitudes() {
    // Quantile sampling integrates the rank-two density exactly (a
    // midpoint rule on a smooth periodic integrand), so d^c = a_c to
    // rounding; B^c = a_l / 2 and B^f = (a_n + a_t) / 2 hold to second
    // order in the amplitudes (below 0.01 here: errors below 1e-4).
    let eps = 0.01;
    let d = star_sff(eps, [0.4; 4]);
    assert!(
        (d.normal.anisotropy.magnitude - 0.8 * eps).abs() < 1e-12,
        "{d:?}"
    );
    assert!((d.normal.anisotropy.direction - 0.4).abs() < 1e-9);
    assert!((d.vector.anisotropy.magnitude - 0.3 * eps).abs() < 1e-4);
    assert!((d.force.anisotropy.magnitude - 0.85 * eps).abs() < 1e-4);
    assert!((d.force.anisotropy.direction - 0.4).abs() < 1e-2);
    // q / p = (sigma_1 - sigma_2) / (sigma_1 + sigma_2) =
    // (a_c + a_l + a_n + a_t) / 2 to second order.
    let s = d.stress;
    let dev = ((0.5 * (s[(0, 0)] - s[(1, 1)])).powi(2) + s[(0, 1)].powi(2)).sqrt();
    let ratio = dev / (-0.5 * s.trace());
    assert!((ratio - 3.1 * eps / 2.0).abs() < 1e-4, "{ratio}");
}

#[test]
fn bad_input_is_refused() {
    let s = perturbed(6, 4, 0.1, 0.0, 14);
    let f = forces(&s, 15);
    let c = contacts(&s, &f);
    assert!(stress_force_fabric(&c, 10.0).is_ok());
    assert_eq!(
        stress_force_fabric(&c, 0.0).unwrap_err(),
        Status::NonPositiveValue
    );
    assert_eq!(
        contact_stress(&c, -1.0).unwrap_err(),
        Status::NonPositiveValue
    );
    assert_eq!(
        stress_force_fabric(&c, Real::NAN).unwrap_err(),
        Status::NonPositiveValue
    );
    assert_eq!(
        contact_fabric(&Contacts {
            forces: &f[1..],
            ..c
        })
        .unwrap_err(),
        Status::LengthMismatch
    );
    assert_eq!(
        contact_fabric(&Contacts {
            shifts: &s.shifts[1..],
            ..c
        })
        .unwrap_err(),
        Status::LengthMismatch
    );
    // Geometry only: no stress, no decomposition.
    let g = Contacts { forces: &[], ..c };
    assert!(contact_fabric(&g).is_ok());
    assert_eq!(contact_stress(&g, 1.0).unwrap_err(), Status::LengthMismatch);
    assert_eq!(
        stress_force_fabric(&g, 1.0).unwrap_err(),
        Status::LengthMismatch
    );
    // Nothing counts: all forces zero.
    let zero = vec![[0.0, 0.0]; f.len()];
    assert_eq!(
        contact_fabric(&Contacts { forces: &zero, ..c }).unwrap_err(),
        Status::LengthMismatch
    );
    let mut bad = f.clone();
    bad[3][1] = Real::INFINITY;
    assert_eq!(
        contact_fabric(&Contacts { forces: &bad, ..c }).unwrap_err(),
        Status::NonFiniteInput
    );
    let mut x = s.x.clone();
    x[2].y = Real::NAN;
    assert_eq!(
        contact_fabric(&Contacts { positions: &x, ..c }).unwrap_err(),
        Status::NonFiniteInput
    );
    let mut p = s.pairs.clone();
    p[0][1] = s.x.len() as u32;
    assert_eq!(
        contact_fabric(&Contacts { pairs: &p, ..c }).unwrap_err(),
        Status::IndexOutOfRange
    );
    // Shifts in an open plane, and a zero-length branch.
    assert_eq!(
        contact_fabric(&Contacts {
            domain: Domain::Open,
            ..c
        })
        .unwrap_err(),
        Status::InvalidArgument
    );
    let mut p = s.pairs.clone();
    let mut sh = s.shifts.clone();
    p[0] = [1, 1];
    sh[0] = [0, 0];
    assert_eq!(
        contact_fabric(&Contacts {
            pairs: &p,
            shifts: &sh,
            ..c
        })
        .unwrap_err(),
        Status::InvalidArgument
    );
    assert_eq!(
        contact_fabric(&Contacts {
            domain: Domain::Periodic(Mat2::new(1.0, 0.0, 0.0, -1.0)),
            ..c
        })
        .unwrap_err(),
        Status::DegenerateCell
    );
}

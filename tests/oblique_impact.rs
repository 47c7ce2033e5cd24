//! A disk hitting a flat wall obliquely, with friction.
//!
//! Floor wall `y = 0` with normal `+y`; the disk arrives with velocity
//! `(vx, -vy)` and no spin. Normal motion is an undamped linear spring
//! (`kn`), so the normal impulse is `J_n = 2 m vy` and the contact lasts
//! `T = pi sqrt(m / kn)`. Let `u = vx + w r` be the slip velocity of the
//! contact point; a tangential impulse `J` changes it by `3 J / m` (since
//! `1/m + r^2 / I = 3 / m` for a disk with `I = m r^2 / 2`), `vx` by `J / m`
//! and `w` by `2 J / (m r)`.
//!
//! * Gross sliding (large `vx / vy`): the slider is active throughout,
//!   `J = -mu J_n`, so `vx' = vx - 2 mu vy` and `w' = -4 mu vy / r`: the
//!   rigid-body impulse solution (e.g. Brach, *Mechanical Impact Dynamics*,
//!   1991). It holds while `u` keeps its sign: `vx > 6 mu vy`.
//! * Sticking (large `mu`, small `vx / vy`): the tangential spring and the
//!   effective tangential mass `m / 3` form an oscillator of frequency
//!   `w_t = sqrt(3 kt / m)` running during the contact, so
//!   `u' = u cos(w_t T) = u cos(pi sqrt(3 kt / kn))` (the linear-spring
//!   analogue of Maw, Barber and Fawcett 1976; see also Schaefer, Dippel and
//!   Wolf 1996, J. Phys. I France 6, 5), and `vx' = vx + (u' - u) / 3`,
//!   `w' = 2 (u' - u) / (3 r)`.
//!
//! The lever arm in the kernel is `r - delta/2`, not `r`; `kn` is chosen so
//! that `delta / r < 1e-3`, which bounds that difference.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::scene::Disk;
use dem2d::wall::Wall;

const R: Real = 0.5;

fn impact(vx: Real, vy: Real, kn: Real, kt: Real, mu: Real) -> (Real, Real, Real) {
    let mut sc = scene(
        1,
        coulomb(kn, kt, mu, 0.0),
        Cell::open_box(-5.0, -5.0, 5.0, 5.0),
    );
    let mut p = *sc.params();
    p.skin = 0.05;
    sc.set_params(p).unwrap();
    sc.add_wall(Wall::new(Vec2::zeros(), Vec2::new(0.0, 1.0)).unwrap())
        .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(vx, -vy),
        ..Disk::at_rest(Vec2::new(0.0, R + 0.01), R, 1.0)
    })
    .unwrap();
    let m = disk_mass(R, 1.0);
    let t_c = core::f64::consts::PI * (m / kn).sqrt();
    let dt = t_c / 200.0;
    let mut touched = false;
    let mut max_ratio: Real = 0.0;
    for _ in 0..1_000_000 {
        let st = sc.step(dt).unwrap();
        max_ratio = max_ratio.max(st.max_overlap_ratio);
        if st.wall_contacts > 0 {
            touched = true;
        } else if touched {
            break;
        }
    }
    assert!(touched && max_ratio < 1e-3, "overlap ratio {max_ratio}");
    let v = sc.velocities()[0];
    (v.x, v.y, sc.spins()[0])
}

#[test]
fn gross_sliding_matches_rigid_impulse_solution() {
    let (vy, mu) = (1.0, 0.2);
    for &angle_deg in &[60.0_f64, 70.0, 80.0] {
        let vx = vy * angle_deg.to_radians().tan(); // incidence from the normal
        assert!(vx > 6.0 * mu * vy);
        let (vx2, vy2, w2) = impact(vx, vy, 1.0e7, 1.0e7, mu);
        let vx_expect = vx - 2.0 * mu * vy;
        let w_expect = -4.0 * mu * vy / R;
        // Tolerances: the lever-arm difference (delta / r < 1e-3) and the
        // time discretisation at T / 200 each contribute < 1e-3.
        assert!((vy2 - vy).abs() < 2e-3 * vy, "normal rebound {vy2}");
        assert!(
            (vx2 - vx_expect).abs() < 2e-3 * vx,
            "angle {angle_deg}: vx' {vx2} vs {vx_expect}"
        );
        assert!(
            (w2 - w_expect).abs() < 2e-3 * w_expect.abs(),
            "angle {angle_deg}: w' {w2} vs {w_expect}"
        );
    }
}

#[test]
fn sticking_follows_linear_spring_theory() {
    let vy = 1.0;
    let kn = 1.0e7;
    for &(ratio, vx) in &[(1.0, 0.05), (2.0 / 7.0, 0.05), (0.5, 0.1)] {
        let kt = ratio * kn;
        let (vx2, _, w2) = impact(vx, vy, kn, kt, 100.0);
        let u = vx;
        let u2 = u * (core::f64::consts::PI * (3.0 * ratio).sqrt()).cos();
        let vx_expect = vx + (u2 - u) / 3.0;
        let w_expect = 2.0 * (u2 - u) / (3.0 * R);
        // The slider still acts in the last instants, where fn -> 0 (a
        // fraction ~ (kt / kn) (u / vy) / (mu w_t T) of the contact, < 1e-3
        // here), plus the lever-arm and time-step terms: 1 % of the change.
        let scale = (u2 - u).abs();
        assert!(
            (vx2 - vx_expect).abs() < 1e-2 * scale,
            "kt/kn {ratio}: vx' {vx2} vs {vx_expect}"
        );
        assert!(
            (w2 - w_expect).abs() * R < 1e-2 * scale,
            "kt/kn {ratio}: w' {w2} vs {w_expect}"
        );
    }
}

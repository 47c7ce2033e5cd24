//! Two equal disks colliding head-on on a linear spring(-dashpot).
//!
//! Undamped, the overlap obeys `m_eff delta'' = -kn delta`, so the contact
//! lasts half a period, `T = pi sqrt(m_eff / kn)`, and `e = 1`.
//!
//! With a dashpot `cn = 2 zeta sqrt(m_eff kn)` and no clip the overlap is
//! `delta = (v0 / wd) exp(-zeta w t) sin(wd t)` (`w = sqrt(kn / m_eff)`,
//! `wd = w sqrt(1 - zeta^2)`) and the textbook `e = exp(-zeta pi /
//! sqrt(1 - zeta^2))` is the velocity when the *overlap* returns to zero.
//! The law here clips the force at zero (no tension): the contact ends when
//! `kn delta + cn delta' = 0`, i.e. `w (1 - 2 zeta^2) sin(wd t) +
//! 2 zeta wd cos(wd t) = 0`, at `wd t_f = pi - atan2(2 zeta sqrt(1 - zeta^2),
//! 1 - 2 zeta^2)`; the disks then fly apart with the relative velocity of that
//! instant, `e = exp(-zeta w t_f) |cos(wd t_f) - zeta / sqrt(1 - zeta^2)
//! sin(wd t_f)|`, which is higher than the textbook value.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::scene::{Disk, Scene};
use std::f64::consts::PI;

const R: Real = 0.5;
const KN: Real = 1.0e5;
const V0: Real = 0.1; // each disk: relative approach speed 2 V0

fn pair(zeta: Real) -> (Scene<'static>, Real, Real) {
    let mut sc = scene(2, frictionless(KN, zeta), Cell::periodic_rect(20.0, 20.0));
    let mut p = *sc.params();
    p.skin = 0.05;
    sc.set_params(p).unwrap();
    // Gap of 0.05 between the surfaces.
    sc.add_disk(&Disk {
        v: Vec2::new(V0, 0.0),
        ..Disk::at_rest(Vec2::new(9.475, 10.0), R, 1.0)
    })
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(-V0, 0.0),
        ..Disk::at_rest(Vec2::new(10.525, 10.0), R, 1.0)
    })
    .unwrap();
    let m = disk_mass(R, 1.0);
    let m_eff = m / 2.0;
    let t_c = PI * (m_eff / KN).sqrt();
    (sc, m_eff, t_c)
}

/// Signed surface gap of the two disks (by id).
fn gap(sc: &Scene) -> Real {
    let x = sc.positions();
    let d = (x[1] - x[0]).norm();
    d - 2.0 * R
}

fn relative_velocity(sc: &Scene) -> Real {
    let (ids, v) = (sc.ids(), sc.velocities());
    let (a, b) = if ids[0] == 0 { (0, 1) } else { (1, 0) };
    v[b].x - v[a].x
}

/// Runs until the disks separate; returns (contact start, contact end,
/// separation velocity) with start and end interpolated linearly in the gap.
fn collide(sc: &mut Scene, dt: Real) -> (Real, Real, Real) {
    let mut g_prev = gap(sc);
    let mut t_prev = sc.time();
    let (mut start, mut end) = (None, None);
    for _ in 0..100_000 {
        sc.step(dt).unwrap();
        let g = gap(sc);
        let t = sc.time();
        if start.is_none() && g < 0.0 && g_prev >= 0.0 {
            start = Some(t_prev + (t - t_prev) * g_prev / (g_prev - g));
        }
        if start.is_some() && g >= 0.0 && g_prev < 0.0 {
            end = Some(t_prev + (t - t_prev) * (-g_prev) / (g - g_prev));
        }
        if end.is_some() && sc.time() > end.unwrap() + 10.0 * dt {
            break;
        }
        g_prev = g;
        t_prev = t;
    }
    (start.unwrap(), end.unwrap(), relative_velocity(sc))
}

#[test]
fn undamped_contact_duration_and_elastic_rebound() {
    let (mut sc, _, t_c) = pair(0.0);
    let dt = t_c / 50.0;
    let (t0, t1, v_sep) = collide(&mut sc, dt);
    let err = ((t1 - t0) - t_c).abs() / t_c;
    // The bound is 0.5 %; velocity Verlet's phase error at
    // w dt = pi / 50 is (w dt)^2 / 24 ~ 1.6e-4, far inside it.
    assert!(err < 5e-3, "duration error {err}");
    let e = v_sep / (2.0 * V0);
    assert!((e - 1.0).abs() < 5e-3, "e = {e}");
}

/// The dashpot force jumps from 0 to `cn v0` when the disks touch. A fixed
/// step meets that jump at a random phase within the step: velocity Verlet
/// applies the force of a step over `[t_n - dt/2, t_n + dt/2]`, so the
/// impulse of the jump is off by up to `cn v0 dt / 2`, which changes the
/// relative velocity by up to `cn v0 dt / (2 m_eff) = zeta w dt v0`: an error
/// in `e` of at most `zeta w dt` (0.019 for zeta = 0.3 at T/50), with zero
/// mean over the phase. The test therefore runs the collision at ten phases
/// (initial gaps offset by a tenth of a step's travel) and requires the
/// phase-averaged `e` within 0.5 % of the clipped solution and every single
/// one within `zeta w dt` plus 0.5 %.
#[test]
fn damped_restitution_matches_clipped_solution() {
    for &zeta in &[0.0, 0.1, 0.3] {
        let expect = clipped_restitution(zeta);
        let mut sum = 0.0;
        let phases = 10;
        for k in 0..phases {
            let (mut sc, m_eff, t_c) = pair(zeta);
            let dt = t_c / 50.0;
            let w = (KN / m_eff).sqrt();
            // Shift the first disk back by a fraction of one step's travel.
            let shift = 2.0 * V0 * dt * k as Real / phases as Real;
            let mut p0 = sc.positions()[0];
            p0.x -= shift;
            sc = rebuild_with(&sc, p0, zeta);
            let (_, _, v_sep) = collide(&mut sc, dt);
            let e = v_sep / (2.0 * V0);
            let bound = zeta * w * dt + 5e-3 * expect;
            assert!(
                (e - expect).abs() < bound,
                "zeta {zeta} phase {k}: e {e} vs {expect}"
            );
            sum += e;
        }
        let mean = sum / phases as Real;
        let textbook = dem2d::contact::restitution_from_damping_ratio(zeta);
        assert!(
            ((mean - expect) / expect).abs() < 5e-3,
            "zeta {zeta}: mean e {mean} vs clipped {expect} (textbook {textbook})"
        );
        if zeta > 0.0 {
            assert!(expect > textbook, "the clip must raise e");
        }
    }
}

fn rebuild_with(sc: &Scene, p0: Vec2, zeta: Real) -> Scene<'static> {
    let mut out = scene(2, frictionless(KN, zeta), *sc.cell());
    out.set_params(*sc.params()).unwrap();
    out.add_disk(&Disk {
        v: Vec2::new(V0, 0.0),
        ..Disk::at_rest(p0, R, 1.0)
    })
    .unwrap();
    out.add_disk(&Disk {
        v: Vec2::new(-V0, 0.0),
        ..Disk::at_rest(sc.positions()[1], R, 1.0)
    })
    .unwrap();
    out
}

#[test]
#[ignore]
fn restitution_convergence_table() {
    for &zeta in &[0.1, 0.3] {
        for &div in &[25.0, 50.0, 100.0, 200.0, 400.0] {
            let (mut sc, _, t_c) = pair(zeta);
            let (_, _, v) = collide(&mut sc, t_c / div);
            println!(
                "zeta {zeta} T/{div}: e {:.6} clipped {:.6}",
                v / (2.0 * V0),
                clipped_restitution(zeta)
            );
        }
    }
}

#[test]
fn collision_across_the_periodic_boundary_gives_the_same_result() {
    // The same head-on collision, placed so that it happens across x = 0.
    let (mut a, _, t_c) = pair(0.1);
    let mut b = scene(2, frictionless(KN, 0.1), Cell::periodic_rect(20.0, 20.0));
    b.set_params(*a.params()).unwrap();
    b.add_disk(&Disk {
        v: Vec2::new(V0, 0.0),
        ..Disk::at_rest(Vec2::new(19.475, 3.0), R, 1.0)
    })
    .unwrap();
    b.add_disk(&Disk {
        v: Vec2::new(-V0, 0.0),
        ..Disk::at_rest(Vec2::new(0.525, 3.0), R, 1.0)
    })
    .unwrap();
    let dt = t_c / 50.0;
    for _ in 0..3000 {
        a.step(dt).unwrap();
        b.step(dt).unwrap();
        let fa: Vec<_> = ids_sorted(&a, a.forces());
        let fb: Vec<_> = ids_sorted(&b, b.forces());
        for (x, y) in fa.iter().zip(&fb) {
            // Forces differ only by round-off: positions near 20 instead of
            // 10 carry ulps of 3.6e-15, accumulated over <= 3000 steps to
            // <= 1e-11, against overlaps of ~1e-4: a relative 1e-7.
            assert!((x - y).norm() <= 1e-7 * (1.0 + x.norm()), "{x} vs {y}");
        }
    }
    assert!(a.last_stats().contacts == 0 && relative_velocity(&a) > 0.0);
}

fn ids_sorted(sc: &Scene, f: &[Vec2]) -> Vec<Vec2> {
    let mut v: Vec<(u32, Vec2)> = sc.ids().iter().copied().zip(f.iter().copied()).collect();
    v.sort_by_key(|p| p.0);
    v.into_iter().map(|p| p.1).collect()
}

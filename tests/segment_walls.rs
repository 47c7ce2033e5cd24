//! Disks against wall segments: the interior of a segment acts as a line,
//! an end point as a fixed point obstacle, and a polygon of segments whose
//! vertices follow a homogeneous deformation gives a stress from its
//! contacts that matches the stress from the walls.
//!
//! A disk against a fixed wall is a one-body linear oscillator of mass `m`
//! (the wall is rigid), so a head-on impact lasts `pi sqrt(m / kn)` and
//! rebounds with the clipped spring-dashpot's restitution of the disk-disk
//! test (`common::clipped_restitution`) with `m_eff = m`. Against an end
//! point the normal is the line from the point to the centre; an impact
//! along that line stays on it and has the same restitution.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::scene::{Disk, Scene};
use dem2d::wall::Wall;
use std::f64::consts::PI;

const R: Real = 0.5;
const KN: Real = 1.0e5;

/// A scene with one disk of radius `R` (density 1) at `x` moving at `v`,
/// and one segment from `a` to `b`; frictional law, no gravity.
fn one_disk(x: Vec2, v: Vec2, a: Vec2, b: Vec2, zeta: Real) -> Scene<'static> {
    let mut sc = scene(
        1,
        coulomb(KN, KN, 0.5, zeta),
        Cell::open_box(-5.0, -5.0, 5.0, 5.0),
    );
    let mut p = *sc.params();
    p.skin = 0.05;
    sc.set_params(p).unwrap();
    sc.add_wall(Wall::segment(a, b).unwrap()).unwrap();
    sc.add_disk(&Disk {
        v,
        ..Disk::at_rest(x, R, 1.0)
    })
    .unwrap();
    sc
}

#[test]
fn a_pressed_disk_feels_kn_delta_from_the_interior_and_from_an_end() {
    let delta = 1e-3;
    let (a, b) = (Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0));
    let m = disk_mass(R, 1.0);
    // A step so short that the disk does not move measurably.
    let dt = 1e-9 * (m / KN).sqrt();
    let cases = [
        // Above the interior: the segment's normal.
        (Vec2::new(0.3, R - delta), Vec2::new(0.0, 1.0)),
        // Beyond the end b, at 40 degrees: radial from b.
        (
            b + Vec2::new(40f64.to_radians().cos(), 40f64.to_radians().sin()) * (R - delta),
            Vec2::new(40f64.to_radians().cos(), 40f64.to_radians().sin()),
        ),
        // Before the end a, below the line: radial from a.
        (
            a + Vec2::new(-0.6, -0.8) * (R - delta),
            Vec2::new(-0.6, -0.8),
        ),
    ];
    for (x, n) in cases {
        let mut sc = one_disk(x, Vec2::zeros(), a, b, 0.0);
        let st = sc.step(dt).unwrap();
        assert_eq!(st.wall_contacts, 1);
        let f = sc.forces()[0];
        let expect = n * (KN * delta);
        assert!(
            (f - expect).norm() < 1e-9 * KN * delta,
            "at {x:?}: force {f:?}, expected {expect:?}"
        );
        // The wall receives the opposite force, at the middle of the overlap.
        assert!((sc.wall_forces()[0] + f).norm() < 1e-12 * KN * delta);
        let t: Vec<_> = sc.wall_touches().collect();
        assert_eq!(t.len(), 1);
        let point = sc.positions()[0] - t[0].normal * (R - 0.5 * delta);
        assert!((t[0].point - point).norm() < 1e-15);
        assert!((t[0].normal - n).norm() < 1e-9);
    }
    // Out of reach of the end point, though on the segment's line: no contact.
    let mut sc = one_disk(b + Vec2::new(R + 1e-3, 0.0), Vec2::zeros(), a, b, 0.0);
    assert_eq!(sc.step(dt).unwrap().wall_contacts, 0);
}

/// Runs one impact of the disk on the wall to its end; returns the
/// velocity after it and the contact duration.
fn impact(sc: &mut Scene, dt: Real) -> (Vec2, Real) {
    let (mut t_on, mut t_off) = (None, None);
    for _ in 0..200_000 {
        let st = sc.step(dt).unwrap();
        if st.wall_contacts > 0 && t_on.is_none() {
            t_on = Some(sc.time());
        }
        if st.wall_contacts == 0 && t_on.is_some() {
            t_off = Some(sc.time());
            break;
        }
    }
    let (on, off) = (t_on.expect("no contact"), t_off.expect("no separation"));
    (sc.velocities()[0], off - on)
}

/// Head-on impacts on the interior and on an end point, with and without a
/// dashpot: the rebound speed against the clipped solution and the
/// direction against the incoming line. The step is a 400th of the contact
/// duration, so the dashpot's jump at the touch (see `tests/two_disk.rs`)
/// moves `e` by at most `zeta w dt` (0.24 % at zeta = 0.3); the tolerance is
/// that plus 0.5 %. The duration is the contact's steps, known to a step.
#[test]
fn restitution_on_the_interior_and_on_an_end_point_matches_the_oscillator() {
    let (a, b) = (Vec2::new(-1.0, 0.0), Vec2::new(1.0, 0.0));
    let m = disk_mass(R, 1.0);
    let w = (KN / m).sqrt();
    let t_c = PI / w;
    let dt = t_c / 400.0;
    let v0 = 0.1;
    let dir_end = Vec2::new(0.6, 0.8);
    let lines = [
        // Onto the interior, straight down.
        (Vec2::new(0.2, R + 0.01), Vec2::new(0.0, 1.0)),
        // Onto the end b, along the line at 53 degrees from the segment.
        (b + dir_end * (R + 0.01), dir_end),
    ];
    for zeta in [0.0, 0.3] {
        let expect = clipped_restitution(zeta);
        for (x0, n) in lines {
            let mut sc = one_disk(x0, -n * v0, a, b, zeta);
            let (v, duration) = impact(&mut sc, dt);
            let e = v.dot(&n) / v0;
            let bound = zeta * w * dt + 5e-3 * expect;
            assert!(
                (e - expect).abs() < bound,
                "zeta {zeta}, normal {n:?}: e = {e}, expected {expect}"
            );
            // Head-on: nothing across the line of impact, no spin.
            let across = v - n * v.dot(&n);
            assert!(across.norm() < 1e-9 * v0, "sideways {across:?}");
            assert!(sc.spins()[0].abs() < 1e-9 * v0 / R);
            if zeta == 0.0 {
                assert!(
                    (duration - t_c).abs() <= 2.0 * dt,
                    "duration {duration} vs {t_c}"
                );
            }
        }
    }
}

/// A counter-clockwise regular polygon of `k` segments of circumradius
/// `rad` about `c`.
fn polygon(k: usize, rad: Real, c: Vec2) -> Vec<Vec2> {
    (0..k)
        .map(|i| {
            let t = 2.0 * PI * (i as Real + 0.5) / k as Real;
            c + Vec2::new(t.cos(), t.sin()) * rad
        })
        .collect()
}

/// A hexagon of segments squeezed onto a loose packing, then held still
/// until the packing is static: the stress from the wall contacts and the
/// stress from every contact (disk-disk branch vectors and wall contact
/// vectors) over the polygon's area agree, as they must for a body in
/// equilibrium without gravity. The difference is bounded by the residual
/// unbalanced force: it is at most `sum |x_i| |F_i| / V`, which the test
/// computes and uses as the tolerance (plus round-off).
#[test]
fn wall_stress_and_contact_stress_agree_in_a_static_hexagon() {
    let c = Vec2::new(0.0, 0.0);
    let rad = 6.0;
    let verts = polygon(6, rad, c);
    let n = 120;
    let mut sc = scene(
        n,
        coulomb(KN, KN, 0.3, 0.3),
        Cell::open_box(-7.0, -7.0, 7.0, 7.0),
    );
    let mut p = *sc.params();
    p.skin = 0.05;
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    for i in 0..6 {
        sc.add_wall(Wall::segment(verts[i], verts[(i + 1) % 6]).unwrap())
            .unwrap();
    }
    let mut rng = Rng(7);
    let pitch = 1.05;
    let mut added = 0;
    'rows: for row in -6..=6 {
        for col in -6..=6 {
            let x = Vec2::new(col as Real * pitch, row as Real * pitch);
            let r = 0.4 + 0.1 * rng.uniform();
            // Inside the inscribed circle, clear of the walls.
            if x.norm() + r < rad * (PI / 6.0).cos() - 0.05 {
                sc.add_disk(&Disk::at_rest(x, r, 1.0)).unwrap();
                added += 1;
                if added == n {
                    break 'rows;
                }
            }
        }
    }
    let m = disk_mass(0.4, 1.0);
    let dt = 0.05 * (m / KN).sqrt();
    // Squeeze: every vertex moves towards the centre at a slow strain rate
    // until the disks fill 85 % of the hexagon (past jamming).
    let rate = -1e-5 / dt;
    let set = |sc: &mut Scene, rate: Real| {
        let walls: Vec<Wall> = sc.walls().to_vec();
        for (k, w) in walls.iter().enumerate() {
            sc.set_wall_end_velocities(k, (w.point - c) * rate, (w.end - c) * rate)
                .unwrap();
        }
    };
    let area_of = |sc: &Scene| {
        let mut s = 0.0;
        for w in sc.walls() {
            s += w.point.x * w.end.y - w.end.x * w.point.y;
        }
        0.5 * s
    };
    let solid: Real = sc.radii().iter().map(|r| PI * r * r).sum();
    while solid / area_of(&sc) < 0.85 {
        set(&mut sc, rate);
        sc.step(dt).unwrap();
    }
    set(&mut sc, 0.0);
    let mut st = *sc.last_stats();
    for _ in 0..100_000 {
        st = sc.step(dt).unwrap();
        if st.unbalanced_ratio < 1e-6 {
            break;
        }
    }
    assert!(
        st.unbalanced_ratio < 1e-6,
        "not static: {}",
        st.unbalanced_ratio
    );
    assert!(st.wall_contacts > 6, "the walls must carry the packing");
    // One more evaluation without local damping, so that `forces()` holds
    // the contact forces alone.
    p.damping.local = 0.0;
    sc.set_params(p).unwrap();
    sc.step(1e-9 * dt).unwrap();
    let area = area_of(&sc);
    let from_walls = sc.wall_stress(c, area);
    let from_contacts = sc.stress_in_area(area);
    let p_mean = -0.5 * (from_walls[(0, 0)] + from_walls[(1, 1)]);
    assert!(p_mean > 0.0, "compressed: p = {p_mean}");
    // Residual: sum over disks of |x_i - c| |F_i|.
    let resid: Real = sc
        .positions()
        .iter()
        .zip(sc.forces())
        .map(|(x, f)| (x - c).norm() * f.norm())
        .sum::<Real>()
        / (area * p.thickness);
    let diff = (from_walls - from_contacts).abs().max();
    assert!(
        diff <= resid + 1e-12 * p_mean,
        "walls {from_walls} vs contacts {from_contacts}: difference {diff}, residual bound {resid}"
    );
    assert!(
        diff < 1e-3 * p_mean,
        "difference {diff} against p = {p_mean}"
    );
}

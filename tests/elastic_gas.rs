//! A frictionless elastic gas in a periodic box: energy and momentum.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::scene::Disk;

fn energy(sc: &dem2d::scene::Scene) -> Real {
    let (t, r) = sc.kinetic_energy();
    t + r + sc.elastic_energy()
}

#[test]
fn energy_drift_is_bounded_and_momentum_conserved() {
    let n = 256;
    let mut sc = gas(n, 0.35, 0.5, 0.5, frictionless(1.0e4, 0.0), 7);
    let mut p = *sc.params();
    p.skin = 0.1;
    sc.set_params(p).unwrap();
    // Random velocities with zero total momentum.
    let mut rng = Rng(11);
    let mut vs: Vec<Vec2> = (0..n)
        .map(|_| Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5))
        .collect();
    let mean = vs.iter().fold(Vec2::zeros(), |a, v| a + v) / n as Real;
    for v in vs.iter_mut() {
        *v -= mean;
    }
    for (k, v) in vs.iter().enumerate() {
        sc.set_motion(k, *v, 0.0).unwrap();
    }
    let dt = 0.1 * sc.critical_time_step();
    sc.compute_forces().unwrap();
    let e0 = energy(&sc);
    let p0 = sc.momentum().linear;
    let mut e_min = e0;
    let mut e_max = e0;
    let mut collisions = 0usize;
    for step in 0..100_000 {
        let st = sc.step(dt).unwrap();
        collisions += st.contacts;
        if step % 100 == 0 {
            let e = energy(&sc);
            e_min = e_min.min(e);
            e_max = e_max.max(e);
        }
    }
    let e1 = energy(&sc);
    let p1 = sc.momentum().linear;
    let m_total: Real = sc.inverse_masses().iter().map(|im| 1.0 / im).sum();
    let v_rms = (2.0 * e0 / m_total).sqrt();
    // Velocity Verlet is symplectic: at w dt = 0.2 its energy error per
    // collision is a bounded oscillation of relative size ~ (w dt)^2 / 8
    // = 5e-3 while in contact, plus a small non-symplectic kick where the
    // force law has a kink (contact start/end); over 1e5 steps and the
    // measured number of collisions the spread stays below 1 %.
    assert!(collisions > 10_000, "too few contact-steps: {collisions}");
    assert!(
        (e_max - e_min) / e0 < 1e-2,
        "energy spread {}",
        (e_max - e_min) / e0
    );
    assert!(
        (e1 - e0).abs() / e0 < 5e-3,
        "energy drift {}",
        (e1 - e0) / e0
    );
    // Momentum: every contact force acts on two disks with opposite signs;
    // what remains is summation round-off, ~ n eps v_rms m per step.
    assert!(
        (p1 - p0).norm() < 1e-9 * m_total * v_rms,
        "momentum {p0} -> {p1}"
    );
}

#[test]
fn angular_momentum_conserved_with_friction_in_open_space() {
    // Two rough disks with spin hitting off-centre in open space: the
    // lever arms r - delta/2 sum to the branch length, so torques balance
    // the moment of the tangential force exactly.
    let mut sc = scene(
        2,
        coulomb(1.0e5, 1.0e5, 0.5, 0.2),
        Cell::open_box(-5.0, -5.0, 5.0, 5.0),
    );
    let mut p = *sc.params();
    p.skin = 0.05;
    sc.set_params(p).unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(1.0, 0.1),
        omega: 3.0,
        ..Disk::at_rest(Vec2::new(-1.2, 0.3), 0.5, 1.0)
    })
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(-1.0, 0.0),
        omega: -1.0,
        ..Disk::at_rest(Vec2::new(1.2, 0.0), 0.4, 2.0)
    })
    .unwrap();
    let dt = 0.05 * sc.critical_time_step();
    sc.compute_forces().unwrap();
    let l0 = sc.momentum();
    let mut touched = 0;
    for _ in 0..200_000 {
        touched += sc.step(dt).unwrap().contacts;
        if touched > 0 && sc.last_stats().contacts == 0 {
            break;
        }
    }
    assert!(touched > 10);
    let l1 = sc.momentum();
    // Round-off only: a few ulps of |L| ~ 1 per step, over ~1e3 steps.
    assert!(
        (l1.angular - l0.angular).abs() < 1e-11,
        "{} -> {}",
        l0.angular,
        l1.angular
    );
    assert!((l1.linear - l0.linear).norm() < 1e-11);
}

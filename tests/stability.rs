//! Stability where methods fail: time-step sweeps across the critical step.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Integrator;
use dem2d::scene::{Disk, Scene};
use dem2d::wall::Wall;
use dem2d::Status;

const R: Real = 0.5;
const KN: Real = 1.0e4;

/// A disk squeezed between two walls: a linear oscillator of frequency
/// `w = sqrt(2 kn / m)` while both contacts stay closed. The preload overlap
/// (0.2) is larger than what the overlap limit (0.7 r = 0.35) lets the
/// other contact reach, so a growing oscillation is caught before a contact
/// can open (an opened contact would soften the oscillator and stabilise
/// it, hiding the instability): by the overlap limit, or, first in practice,
/// by the step's displacement bound outgrowing the skin (`StepTooLarge`).
fn oscillator(integrator: Integrator) -> (Scene<'static>, Real) {
    let mut sc = scene(
        1,
        frictionless(KN, 0.0),
        Cell::open_box(-2.0, -2.0, 2.0, 2.0),
    );
    let mut p = *sc.params();
    // Near the critical step the position alternates in sign from step to
    // step, so one step moves the disk by about twice the amplitude, and the
    // step's bound (speed and acceleration terms) by more: the skin covers
    // the stable runs (a bound of 0.05-0.13 at 0.98 of the critical step).
    p.skin = 0.3;
    p.integrator = integrator;
    p.max_overlap_fraction = 0.7;
    sc.set_params(p).unwrap();
    let pre = PRELOAD; // preload overlap at each wall
    sc.add_wall(Wall::new(Vec2::new(-(R - pre), 0.0), Vec2::new(1.0, 0.0)).unwrap())
        .unwrap();
    sc.add_wall(Wall::new(Vec2::new(R - pre, 0.0), Vec2::new(-1.0, 0.0)).unwrap())
        .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(0.0, 0.0),
        ..Disk::at_rest(Vec2::new(0.005, 0.0), R, 1.0)
    })
    .unwrap();
    let m = disk_mass(R, 1.0);
    (sc, (2.0 * KN / m).sqrt())
}

const PRELOAD: Real = 0.2;

/// Energy of the oscillation: the elastic energy of the two walls is
/// `kn (p + x)^2 / 2 + kn (p - x)^2 / 2 = kn p^2 + kn x^2`; the constant
/// `kn p^2` is the preload's and is taken off.
fn energy(sc: &Scene) -> Real {
    let base = if sc.walls().len() == 2 {
        KN * PRELOAD * PRELOAD
    } else {
        0.0
    };
    sc.kinetic_energy().0 + sc.kinetic_energy().1 + sc.elastic_energy() - base
}

/// Runs `steps` steps; returns the largest energy ratio seen, or the error
/// with a check that the state was left as before the failing step.
fn run(sc: &mut Scene, dt: Real, steps: usize) -> Result<Real, Status> {
    sc.compute_forces().unwrap();
    let e0 = energy(sc);
    let mut worst: Real = 1.0;
    for _ in 0..steps {
        let before: Vec<Vec2> = sc.positions().to_vec();
        let v_before: Vec<Vec2> = sc.velocities().to_vec();
        let t_before = sc.time();
        match sc.step(dt) {
            Ok(_) => worst = worst.max(energy(sc) / e0),
            Err(e) => {
                assert_eq!(
                    sc.positions(),
                    &before[..],
                    "positions changed by a failed step"
                );
                assert_eq!(
                    sc.velocities(),
                    &v_before[..],
                    "velocities changed by a failed step"
                );
                assert_eq!(sc.time(), t_before);
                return Err(e);
            }
        }
    }
    Ok(worst)
}

#[test]
fn oscillator_stable_below_two_over_omega_and_caught_above() {
    for integ in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        for &frac in &[0.1, 0.5, 0.9, 0.98] {
            let (mut sc, w) = oscillator(integ);
            let dt = frac * 2.0 / w;
            // Both schemes conserve a shadow energy, and the true energy
            // oscillates about it: velocity Verlet by a factor up to
            // 1 / (1 - (w dt / 2)^2); symplectic Euler, whose velocities
            // lag half a step, by up to 1 / (1 - w dt / 2).
            let bound = match integ {
                Integrator::VelocityVerlet => 1.0 / (1.0 - frac * frac),
                _ => 1.0 / (1.0 - frac),
            } + 1e-6;
            let worst =
                run(&mut sc, dt, 20_000).unwrap_or_else(|e| panic!("{integ:?} {frac}: {e}"));
            assert!(
                worst <= bound,
                "{integ:?} at {frac}: energy ratio {worst} > {bound}"
            );
        }
        for &frac in &[1.02, 1.1, 1.5] {
            // The step's stability check refuses the first step.
            let (mut sc, w) = oscillator(integ);
            let r = run(&mut sc, frac * 2.0 / w, 20_000);
            assert_eq!(r, Err(Status::UnstableStep), "{integ:?} at {frac}");
            // Without it the growing oscillation is caught as it grows.
            let (mut sc, w) = oscillator(integ);
            sc.set_stability_check(false);
            let r = run(&mut sc, frac * 2.0 / w, 20_000);
            assert!(
                matches!(
                    r,
                    Err(Status::OverlapTooLarge)
                        | Err(Status::NonFiniteState)
                        | Err(Status::StepTooLarge)
                ),
                "{integ:?} at {frac} x critical: {r:?}"
            );
        }
    }
}

#[test]
fn forward_euler_gains_energy_at_every_step_size() {
    for &frac in &[0.001, 0.01, 0.1, 0.5] {
        let (mut sc, w) = oscillator(Integrator::ForwardEuler);
        let dt = frac * 2.0 / w;
        sc.compute_forces().unwrap();
        let e0 = energy(&sc);
        // One full period: the energy grows by (1 + (w dt)^2) per step.
        let steps = (2.0 * core::f64::consts::PI / (w * dt)).ceil() as usize;
        for _ in 0..steps {
            sc.step(dt).unwrap();
        }
        let growth = energy(&sc) / e0;
        let expect = (1.0 + (w * dt) * (w * dt)).powi(steps as i32);
        assert!(
            growth > 1.0,
            "forward Euler at {frac}: energy ratio {growth}"
        );
        // Within 10 % of the analytic amplification (phase of the sampling).
        assert!(
            (growth / expect - 1.0).abs() < 0.1,
            "growth {growth} vs {expect}"
        );
    }
}

#[test]
fn dense_packing_stable_below_gershgorin_bound_and_caught_far_above() {
    // A compressed periodic packing: the gas of `common`, squeezed.
    for integ in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        let (mut sc, dt_g) = packed(integ);
        let worst = run(&mut sc, 0.95 * dt_g, 5_000).expect("stable below the Gershgorin bound");
        assert!(worst < 50.0, "{integ:?}: energy ratio {worst}");
        let (mut sc, _) = packed(integ);
        let dt_pair = sc.critical_time_step();
        let r = run(&mut sc, 2.0 * dt_pair, 5_000);
        assert!(r.is_err(), "{integ:?} at twice the pair bound: {r:?}");
    }
}

/// A jammed frictionless periodic packing, compressed with local damping
/// and relaxed to equilibrium, then released undamped with a tiny random
/// velocity (amplitudes ~1e-6 of the overlaps, so no contact opens or
/// forms and the linearised analysis behind the Gershgorin bound holds).
fn packed(integ: Integrator) -> (Scene<'static>, Real) {
    let mut sc = gas(100, 0.45, 0.5, 0.60, frictionless(1.0e4, 0.3), 5);
    let mut p = *sc.params();
    p.skin = 0.1;
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    let dt = 0.1 * sc.critical_time_step();
    sc.set_velocity_gradient(dem2d::geom::Mat2::identity() * -0.05)
        .unwrap();
    let solid: Real = sc
        .radii()
        .iter()
        .map(|r| core::f64::consts::PI * r * r)
        .sum();
    let mut guard = 0;
    while solid / sc.cell().area() < 0.85 && guard < 100_000 {
        sc.step(dt).unwrap();
        guard += 1;
    }
    sc.set_velocity_gradient(dem2d::geom::Mat2::zeros())
        .unwrap();
    for _ in 0..50_000 {
        if sc.step(dt).unwrap().unbalanced_ratio < 1e-6 {
            break;
        }
    }
    let st = *sc.last_stats();
    assert!(
        st.contacts > 150 && st.unbalanced_ratio < 1e-3,
        "not jammed: {st:?}"
    );
    let mut p = *sc.params();
    p.damping.local = 0.0;
    p.integrator = integ;
    p.model = frictionless(1.0e4, 0.0);
    sc.set_params(p).unwrap();
    let mut rng = Rng(3);
    for k in 0..sc.len() {
        sc.set_motion(
            k,
            Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5) * 1e-4,
            0.0,
        )
        .unwrap();
    }
    sc.compute_forces().unwrap();
    let mut rows = vec![0.0; 3 * sc.len()];
    let dt_g = sc.packing_critical_step(&mut rows);
    (sc, dt_g)
}

//! `Scene::run`: many steps in one call, statistics of the last step only,
//! the same bits as the steps taken one by one.

mod common;
use common::*;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::integrate::{Damping, Integrator};
use dem2d::scene::{RunError, Scene};
use dem2d::Status;

/// A frictional gas with random motion in a cell of velocity gradient `l`;
/// `damping`, gravity and the integrator select the step's variants.
fn sample(damping: Damping, gravity: bool, integrator: Integrator, l: Mat2) -> Scene<'static> {
    let mut sc = gas(150, 0.4, 0.6, 0.42, coulomb(1e4, 1e4, 0.5, 0.1), 11);
    let mut p = *sc.params();
    p.skin = 0.08;
    p.damping = damping;
    p.integrator = integrator;
    if gravity {
        p.gravity = Vec2::new(0.0, -0.2);
    }
    sc.set_params(p).unwrap();
    let mut rng = Rng(5);
    for k in 0..sc.len() {
        let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
        sc.set_motion(k, v, rng.uniform() - 0.5).unwrap();
    }
    sc.set_velocity_gradient(l).unwrap();
    sc
}

/// The cells of the tests: compressing, and still (where the steps of a
/// run write the next drift ahead with the kick).
fn cells() -> [Mat2; 2] {
    [Mat2::identity() * -0.05, Mat2::zeros()]
}

#[test]
fn a_run_is_the_same_steps_bit_for_bit() {
    let variants = [
        (Damping::NONE, false, Integrator::VelocityVerlet),
        (Damping::NONE, true, Integrator::SymplecticEuler),
        (
            Damping {
                local: 0.3,
                viscous: 0.5,
            },
            true,
            Integrator::VelocityVerlet,
        ),
        (Damping::NONE, false, Integrator::ForwardEuler),
    ];
    for ((damping, gravity, integrator), l) in
        variants.into_iter().flat_map(|v| cells().map(|l| (v, l)))
    {
        let mut a = sample(damping, gravity, integrator, l);
        let mut b = sample(damping, gravity, integrator, l);
        let dt = 0.2 * a.critical_time_step();
        let mut rebuilds = 0;
        for _ in 0..400 {
            rebuilds += a.step(dt).unwrap().rebuilt as usize;
        }
        let r = b.run(dt, 400).unwrap();
        assert_eq!(r.steps, 400);
        assert_eq!(r.rebuilds, rebuilds, "{integrator:?}");
        assert!(rebuilds > 1, "the runs rebuild their lists");
        assert!(
            snapshot(&a) == snapshot(&b),
            "{damping:?} {gravity} {integrator:?} {l:?}"
        );
        // The last step's statistics are all there.
        assert_eq!(r.last, *a.last_stats());
        assert_eq!(*b.last_stats(), *a.last_stats());
        assert!(r.last.kinetic_translational > 0.0 && r.last.mean_contact_force >= 0.0);
        // The compressed gas has contacts at its last step.
        assert!(l == Mat2::zeros() || r.last.mean_contact_force > 0.0);
        assert_eq!(a.time(), b.time());
    }
}

#[test]
fn a_failing_run_stops_after_the_last_good_step() {
    for l in cells() {
        failing_run(l);
    }
}

/// A run in a cell of velocity gradient `l` that fails, against the same
/// steps one by one.
fn failing_run(l: Mat2) {
    // A disk is sent at a listed neighbour, 0.035 per step (inside
    // the skin's 0.04), into an overlap beyond the limit within a few
    // steps. One by one first, to see where it fails.
    let aimed = || {
        let mut sc = sample(Damping::NONE, false, Integrator::VelocityVerlet, l);
        let dt = 0.2 * sc.critical_time_step();
        sc.run(dt, 50).unwrap();
        // An overlap limit of 5 % of the smaller radius.
        let mut p = *sc.params();
        p.max_overlap_fraction = 0.05;
        sc.set_params(p).unwrap();
        sc.compute_forces().unwrap();
        let (pairs, shifts) = sc.pairs();
        let q = shifts.iter().position(|s| *s == [0, 0]).unwrap();
        let (i, j) = (pairs[q][0] as usize, pairs[q][1] as usize);
        let b = sc.positions()[j] - sc.positions()[i];
        sc.set_motion(i, b * (0.035 / b.norm() / dt), 0.0).unwrap();
        sc.compute_forces().unwrap();
        (sc, dt)
    };
    let (mut a, dt) = aimed();
    let mut fails_at = None;
    let mut before = snapshot(&a);
    for k in 0..40 {
        let s0 = snapshot(&a);
        if let Err(e) = a.step(dt) {
            fails_at = Some((k, e));
            before = s0;
            break;
        }
    }
    let (k, e) = fails_at.expect("the aimed disk fails a step");
    assert!(k > 0, "the first steps succeed");
    let (mut b, _) = aimed();
    let r = b.run(dt, 40).unwrap_err();
    assert_eq!(r, RunError { done: k, status: e });
    assert!(snapshot(&b) == before);
    // The last good step was one without statistics: they read NaN, not 0
    // (which would read as equilibrium).
    let st = *b.last_stats();
    assert!(st.unbalanced_ratio.is_nan() && st.kinetic_translational.is_nan());
    assert_eq!(st.contacts, a.last_stats().contacts);
    assert!(a.last_stats().unbalanced_ratio.is_finite());
    // Arguments are checked before any step.
    assert_eq!(
        b.run(Real::NAN, 3),
        Err(RunError {
            done: 0,
            status: Status::NonFiniteInput
        })
    );
    assert_eq!(b.run(-dt, 3).unwrap_err().status, Status::InvalidArgument);
    assert!(snapshot(&b) == before);
    assert_eq!(b.run(dt, 0).unwrap().steps, 0);
}

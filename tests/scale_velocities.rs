//! A thermostat's rescale keeps the forces and changes nothing else.

mod common;
use common::*;
use dem2d::geom::Vec2;
use dem2d::Status;

#[test]
fn rescaling_velocities_matches_setting_them_one_by_one() {
    let mut a = gas(100, 0.3, 0.5, 0.4, frictionless(1e4, 0.1), 3);
    let mut rng = Rng(8);
    for k in 0..a.len() {
        let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
        a.set_motion(k, v, 0.3).unwrap();
    }
    let dt = 0.1 * a.critical_time_step();
    for _ in 0..200 {
        a.step(dt).unwrap();
    }
    let spins = a.spins().to_vec();
    let v0 = a.velocities().to_vec();
    let f0 = a.forces().to_vec();
    a.scale_velocities(0.5).unwrap();
    assert_eq!(a.forces(), &f0[..]);
    for (v, w) in a.velocities().iter().zip(&v0) {
        assert_eq!(*v, w * 0.5);
    }
    assert_eq!(a.spins(), &spins[..]);
    assert_eq!(a.scale_velocities(-1.0), Err(Status::InvalidArgument));
    assert_eq!(a.scale_velocities(f64::NAN), Err(Status::NonFiniteInput));
    // Nothing else changed: forces and positions are those of the state
    // before the rescale.
    let b = a.positions().to_vec();
    a.scale_velocities(1.0).unwrap();
    assert_eq!(a.positions(), &b[..]);
}

/// The pair list's rebuild test bounds each step's displacements by the
/// largest speed of the last step; a rescale must raise that bound with the
/// velocities, or a faster approach than the list was kept for goes unseen.
#[test]
fn a_rescale_that_speeds_disks_up_still_finds_their_contact() {
    use dem2d::cell::Cell;
    use dem2d::scene::Disk;
    let mut sc = scene(
        2,
        frictionless(1e4, 0.0),
        Cell::open_box(-10.0, -10.0, 10.0, 10.0),
    );
    let mut p = *sc.params();
    p.skin = 0.1;
    sc.set_params(p).unwrap();
    // A gap of 0.15 (more than the skin: the pair is not listed), closing
    // at 2e-3 per unit time.
    let v0 = 1e-3;
    for (x, v) in [(-0.575, v0), (0.575, -v0)] {
        let mut d = Disk::at_rest(Vec2::new(x, 0.0), 0.5, 1.0);
        d.v = Vec2::new(v, 0.0);
        sc.add_disk(&d).unwrap();
    }
    let dt = 0.05 * sc.critical_time_step();
    sc.step(dt).unwrap();
    assert_eq!(sc.pairs().0.len(), 0);
    // Each disk now moves 0.1 per step: the gap of 0.15 closes within one
    // step, further than a list of skin 0.1 covers (0.05 per disk). Before
    // the speed bound followed the rescale the old, empty list was kept and
    // the disks passed into each other unseen; now the step is refused.
    let factor = 0.1 / (v0 * dt);
    sc.scale_velocities(factor).unwrap();
    let x0 = sc.positions().to_vec();
    assert_eq!(sc.step(dt), Err(Status::StepTooLarge));
    assert_eq!(sc.positions(), &x0[..]);
    // A fifth of the step (0.02 per disk) is covered: the contact is found
    // in the step that makes it.
    let mut touched = false;
    for _ in 0..5 {
        let st = sc.step(0.2 * dt).unwrap();
        let x = sc.positions();
        let gap = (x[1] - x[0]).norm() - 1.0;
        assert_eq!(st.contacts, (gap < 0.0) as usize, "gap {gap}");
        touched |= gap < 0.0;
    }
    assert!(touched);
    // With skin 0 the list is rebuilt every step with the skin that step
    // needs: the same approach at the full step is found at once.
    let mut sc = scene(
        2,
        frictionless(1e4, 0.0),
        Cell::open_box(-10.0, -10.0, 10.0, 10.0),
    );
    for (x, v) in [(-0.575, 0.1 / dt), (0.575, -0.1 / dt)] {
        let mut d = Disk::at_rest(Vec2::new(x, 0.0), 0.5, 1.0);
        d.v = Vec2::new(v, 0.0);
        sc.add_disk(&d).unwrap();
    }
    let st = sc.step(dt).unwrap();
    assert!(st.rebuilt);
    assert_eq!(st.contacts, 1);
    let x = sc.positions();
    let overlap = 1.0 - (x[1] - x[0]).norm();
    assert!((overlap - 0.05).abs() < 1e-9, "overlap {overlap}");
    assert!(sc.step(dt).unwrap().rebuilt);
}

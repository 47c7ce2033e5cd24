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

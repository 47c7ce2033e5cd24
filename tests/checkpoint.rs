//! Checkpoint and restart: a restored scene continues bit for bit.

mod common;
use common::*;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::integrate::{Damping, Integrator};
use dem2d::scene::{Disk, Scene};
use dem2d::Status;

/// A frictional, damped gas with random velocities, compressed by the cell.
fn busy(integrator: Integrator) -> Scene<'static> {
    let mut sc = gas(150, 0.3, 0.5, 0.4, coulomb(1e4, 1e4, 0.5, 0.1), 9);
    let mut p = *sc.params();
    p.skin = 0.1;
    p.integrator = integrator;
    p.damping = Damping {
        local: 0.2,
        viscous: 0.0,
    };
    sc.set_params(p).unwrap();
    let mut rng = Rng(4);
    for k in 0..sc.len() {
        let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
        sc.set_motion(k, v, rng.uniform() - 0.5).unwrap();
    }
    sc.set_velocity_gradient(Mat2::new(-0.12, 0.01, 0.0, -0.1))
        .unwrap();
    sc
}

fn snapshot(sc: &Scene) -> Vec<u64> {
    let mut v: Vec<u64> = Vec::new();
    let mut put = |x: Real| v.push(x.to_bits());
    for x in sc.positions() {
        put(x.x);
        put(x.y);
    }
    for x in sc.velocities() {
        put(x.x);
        put(x.y);
    }
    for w in sc.spins().iter().chain(sc.angles()).chain(sc.torques()) {
        put(*w);
    }
    for f in sc.pair_forces() {
        put(f[0]);
        put(f[1]);
    }
    for h in sc.pair_histories() {
        put(*h);
    }
    sc.cell().h.iter().for_each(|x| put(*x));
    put(sc.time());
    v.extend(sc.ids().iter().map(|i| *i as u64));
    v
}

#[test]
fn a_restored_scene_continues_bit_for_bit() {
    for integrator in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        let mut a = busy(integrator);
        let dt = 0.2 * a.critical_time_step();
        let mut rebuilds = 0;
        for _ in 0..400 {
            rebuilds += a.step(dt).unwrap().rebuilt as u32;
        }
        let mut buf = vec![0u8; a.checkpoint_size()];
        let len = a.write_checkpoint(&mut buf).unwrap();
        assert_eq!(len, buf.len());
        let mut touching = 0;
        for _ in 0..600 {
            let st = a.step(dt).unwrap();
            rebuilds += st.rebuilt as u32;
            touching = touching.max(st.contacts);
        }
        assert!(
            rebuilds > 3,
            "the run must cross list rebuilds ({rebuilds})"
        );
        assert!(touching >= 5, "the run must carry contacts ({touching})");

        // A fresh scene of the same capacities and model, restored.
        let mut b = gas(150, 0.3, 0.5, 0.4, coulomb(1e4, 1e4, 0.5, 0.1), 1);
        b.restore_checkpoint(&buf).unwrap();
        assert_eq!(b.steps(), 400);
        for _ in 0..600 {
            b.step(dt).unwrap();
        }
        assert_eq!(snapshot(&a), snapshot(&b), "{integrator:?}");
        assert_eq!(a.steps(), b.steps());
        assert_eq!(a.params(), b.params());
    }
}

#[test]
fn damaged_or_foreign_checkpoints_are_refused_and_change_nothing() {
    let mut a = busy(Integrator::VelocityVerlet);
    let dt = 0.2 * a.critical_time_step();
    for _ in 0..50 {
        a.step(dt).unwrap();
    }
    let mut buf = vec![0u8; a.checkpoint_size()];
    assert_eq!(
        a.write_checkpoint(&mut buf[..10]),
        Err(Status::BufferTooSmall)
    );
    a.write_checkpoint(&mut buf).unwrap();
    let mut b = busy(Integrator::VelocityVerlet);
    let before = snapshot(&b);
    // One flipped bit anywhere: the checksum catches it.
    for at in [0, 9, 100, buf.len() / 2, buf.len() - 1] {
        let mut bad = buf.clone();
        bad[at] ^= 0x10;
        assert_eq!(
            b.restore_checkpoint(&bad),
            Err(Status::InvalidArgument),
            "byte {at}"
        );
    }
    assert_eq!(
        b.restore_checkpoint(&buf[..buf.len() - 1]),
        Err(Status::InvalidArgument)
    );
    assert_eq!(b.restore_checkpoint(&[]), Err(Status::InvalidArgument));
    // Another capacity.
    let mut c = gas(151, 0.3, 0.5, 0.4, coulomb(1e4, 1e4, 0.5, 0.1), 9);
    assert_eq!(c.restore_checkpoint(&buf), Err(Status::CapacityExceeded));
    assert_eq!(snapshot(&b), before);
    // A frictionless scene has no history room for a frictional checkpoint.
    let mut d = gas(150, 0.3, 0.5, 0.4, frictionless(1e4, 0.1), 9);
    assert_eq!(d.restore_checkpoint(&buf), Err(Status::CapacityExceeded));
}

#[test]
fn a_checkpoint_whose_pairs_name_missing_disks_is_refused() {
    let mut a = busy(Integrator::VelocityVerlet);
    let dt = 0.2 * a.critical_time_step();
    for _ in 0..20 {
        a.step(dt).unwrap();
    }
    let mut buf = vec![0u8; a.checkpoint_size()];
    a.write_checkpoint(&mut buf).unwrap();
    // The pair list's bytes, found whole; one partner index set beyond the
    // disks, and the checksum made good again.
    let pairs = a.pairs().0;
    assert!(pairs.len() >= 2, "{} pairs", pairs.len());
    let bytes: Vec<u8> = pairs
        .iter()
        .flat_map(|p| p.iter().flat_map(|v| v.to_ne_bytes()))
        .collect();
    let at = buf
        .windows(bytes.len())
        .position(|w| w == bytes.as_slice())
        .expect("the pair list in the checkpoint");
    for (k, index) in [(pairs.len() - 1, a.len() as u32), (0, u32::MAX)] {
        let mut bad = buf.clone();
        let j = at + 8 * k + 4;
        bad[j..j + 4].copy_from_slice(&index.to_ne_bytes());
        let body = bad.len() - 8;
        let sum = dem2d::scene::checkpoint_checksum(&bad[..body]);
        bad[body..].copy_from_slice(&sum.to_ne_bytes());
        let mut b = busy(Integrator::VelocityVerlet);
        let before = snapshot(&b);
        assert_eq!(b.restore_checkpoint(&bad), Err(Status::InvalidArgument));
        assert_eq!(snapshot(&b), before);
    }
    // The untouched checkpoint still restores.
    let mut b = busy(Integrator::VelocityVerlet);
    b.restore_checkpoint(&buf).unwrap();
    assert_eq!(snapshot(&b), snapshot(&a));
}

/// Disks settling on the floor of a box of four walls, so that the wall
/// pairs (listed after the walls' totals) are in the checkpoint.
fn walled() -> Scene<'static> {
    let mut sc = walled_box(40, coulomb(1e4, 1e4, 0.4, 0.3), 8.0, 12.0);
    let mut rng = Rng(3);
    for k in 0..40 {
        let x = Vec2::new(0.6 + (k % 8) as Real * 0.95, 0.45 + (k / 8) as Real * 0.95);
        sc.add_disk(&Disk::at_rest(x, 0.35 + 0.1 * rng.uniform(), 1.0))
            .unwrap();
    }
    sc
}

#[test]
fn a_checkpoint_with_walls_restores_and_continues_bit_for_bit() {
    let mut a = walled();
    let dt = 0.2 * a.critical_time_step();
    for _ in 0..200 {
        a.step(dt).unwrap();
    }
    assert!(a.last_stats().wall_contacts > 0, "the floor carries disks");
    let mut buf = vec![0u8; a.checkpoint_size()];
    a.write_checkpoint(&mut buf).unwrap();
    let mut b = walled();
    b.restore_checkpoint(&buf).unwrap();
    assert_eq!(snapshot(&b), snapshot(&a));
    for _ in 0..50 {
        a.step(dt).unwrap();
        b.step(dt).unwrap();
    }
    assert_eq!(snapshot(&b), snapshot(&a));
    assert_eq!(b.wall_forces(), a.wall_forces());
}

//! Periodic consistency, affine motion and transactional failure.

mod common;
use common::*;
use dem2d::cell::Cell;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::scene::{Capacities, Disk, Scene, StepParams};
use dem2d::Status;

fn by_id<T: Copy>(sc: &Scene, v: &[T]) -> Vec<T> {
    let mut out: Vec<(u32, T)> = sc.ids().iter().copied().zip(v.iter().copied()).collect();
    out.sort_by_key(|p| p.0);
    out.into_iter().map(|p| p.1).collect()
}

fn dense(seed: u64) -> Scene<'static> {
    let mut sc = gas(200, 0.4, 0.5, 0.55, coulomb(1.0e4, 1.0e4, 0.5, 0.1), seed);
    let mut p = *sc.params();
    p.skin = 0.1;
    p.damping.local = 0.3;
    sc.set_params(p).unwrap();
    sc.set_velocity_gradient(Mat2::identity() * -0.1).unwrap();
    let dt = sc.default_time_step();
    for _ in 0..3000 {
        sc.step(dt).unwrap();
    }
    sc
}

#[test]
fn translating_the_assembly_changes_no_force() {
    let a = dense(1);
    let shift = Vec2::new(3.37, -1.91);
    let mut b = scene(a.len(), *a.params().model_ref(), *a.cell());
    b.set_params(*a.params()).unwrap();
    let x = by_id(&a, a.positions());
    let r = by_id(&a, a.radii());
    let v = by_id(&a, a.velocities());
    let w = by_id(&a, a.spins());
    let mut a2 = scene(a.len(), *a.params().model_ref(), *a.cell());
    a2.set_params(*a.params()).unwrap();
    for k in 0..x.len() {
        let d = Disk {
            v: v[k],
            omega: w[k],
            ..Disk::at_rest(x[k], r[k], 1.0)
        };
        a2.add_disk(&d).unwrap();
        b.add_disk(&Disk {
            x: x[k] + shift,
            ..d
        })
        .unwrap();
    }
    a2.compute_forces().unwrap();
    b.compute_forces().unwrap();
    let fa = by_id(&a2, a2.forces());
    let fb = by_id(&b, b.forces());
    assert!(a2.last_stats().contacts > 100);
    for (p, q) in fa.iter().zip(&fb) {
        // Round-off of positions (|x| ~ 10, ulp 1.8e-15) against overlaps of
        // ~1e-3 with kn = 1e4: force differences ~ kn * 1e-14.
        assert!((p - q).norm() < 1e-9, "{p} vs {q}");
    }
    // The periodic images make the stress identical too.
    assert!((a2.stress(false) - b.stress(false)).norm() < 1e-9 * a2.stress(false).norm());
}

#[test]
fn contact_free_assembly_moves_affinely_in_a_deforming_cell() {
    let mut sc = gas(50, 0.1, 0.2, 0.1, frictionless(1.0e4, 0.0), 3);
    let mut p = *sc.params();
    p.skin = 0.1;
    sc.set_params(p).unwrap();
    let l = Mat2::new(-0.2, 0.3, 0.05, 0.1);
    sc.set_velocity_gradient(l).unwrap();
    let h0 = sc.cell().h;
    let s0: Vec<Vec2> = by_id(&sc, sc.positions())
        .iter()
        .map(|x| h0.try_inverse().unwrap() * x)
        .collect();
    for _ in 0..1000 {
        let st = sc.step(1e-3).unwrap();
        assert_eq!(st.contacts, 0);
    }
    let h = sc.cell().h;
    let hinv = h.try_inverse().unwrap();
    for (x, s) in by_id(&sc, sc.positions()).iter().zip(&s0) {
        let mut ds = hinv * x - s;
        // Positions are wrapped at rebuilds: compare modulo the lattice.
        ds.x -= ds.x.round();
        ds.y -= ds.y.round();
        // 1000 steps of x' = M x: round-off ~ 1e3 * eps relative.
        assert!(ds.norm() < 1e-12, "scaled coordinates drifted by {ds}");
    }
    // The cell followed h' = (I + dt L) h exactly.
    let mut h_expect = h0;
    for _ in 0..1000 {
        h_expect = (Mat2::identity() + l * 1e-3) * h_expect;
    }
    assert!((h - h_expect).norm() < 1e-14 * h.norm());
}

#[test]
fn failed_step_leaves_the_state_bit_identical() {
    let mut sc = dense(2);
    // Send one disk onto a neighbour so fast that one step overlaps them
    // beyond the limit: first further than the skin covers (refused before
    // it moves anything), then, with a skin that covers it, into an overlap
    // beyond the limit.
    let dt = sc.default_time_step();
    let (pairs, shifts) = sc.pairs();
    let q = shifts.iter().position(|s| *s == [0, 0]).unwrap();
    let (i, j) = (pairs[q][0] as usize, pairs[q][1] as usize);
    let b = sc.positions()[j] - sc.positions()[i];
    for (skin, travel, status) in [
        (0.1, 1.0, Status::StepTooLarge),
        (0.7, 0.3, Status::OverlapTooLarge),
    ] {
        let mut p = *sc.params();
        p.skin = skin;
        sc.set_params(p).unwrap();
        sc.set_motion(i, b * (travel / b.norm() / dt), 0.0).unwrap();
        // Changing a velocity makes the stored forces stale; `step` would
        // first re-evaluate them as a transaction of its own. Do it here so
        // the snapshot is of the state the failing step starts from.
        sc.compute_forces().unwrap();
        let before = snapshot(&sc);
        assert_eq!(sc.step(dt).unwrap_err(), status);
        assert!(before == snapshot(&sc));
    }
    sc.set_motion(i, Vec2::zeros(), 0.0).unwrap();
    // A NaN step is refused up front.
    assert_eq!(sc.step(Real::NAN).unwrap_err(), Status::NonFiniteInput);
    // A velocity that makes positions overflow is caught after the drift.
    let k = 0;
    let v0 = sc.velocities()[k];
    sc.set_motion(k, Vec2::new(1e200, 1e200), 0.0).unwrap();
    sc.compute_forces().unwrap();
    let before = snapshot(&sc);
    // The step's stability check would refuse the step first.
    assert_eq!(sc.step(1e300).unwrap_err(), Status::UnstableStep);
    assert!(before == snapshot(&sc));
    sc.set_stability_check(false);
    let e = sc.step(1e300).unwrap_err();
    assert!(
        matches!(
            e,
            Status::NonFiniteState | Status::OverlapTooLarge | Status::StepTooLarge
        ),
        "{e:?}"
    );
    assert!(before == snapshot(&sc));
    // Restored, the scene steps on.
    sc.set_stability_check(true);
    sc.set_motion(k, v0, 0.0).unwrap();
    sc.step(sc.default_time_step()).unwrap();
}

#[test]
fn capacity_overflow_is_reported_and_harmless() {
    // Room for the particles but only 10 pairs.
    let caps = Capacities {
        pairs: 10,
        ..Capacities::for_particles(200)
    };
    let src = dense(4);
    let mut sc = Scene::new(caps, *src.params(), *src.cell()).unwrap();
    for (x, r) in src.positions().iter().zip(src.radii()) {
        sc.add_disk(&Disk::at_rest(*x, *r, 1.0)).unwrap();
    }
    let before = sc.positions().to_vec();
    assert_eq!(sc.step(1e-4).unwrap_err(), Status::CapacityExceeded);
    assert_eq!(sc.positions(), &before[..]);
    // A full scene refuses another disk.
    let mut tiny = Scene::new(Capacities::for_particles(1), *src.params(), *src.cell()).unwrap();
    tiny.add_disk(&Disk::at_rest(Vec2::new(1.0, 1.0), 0.5, 1.0))
        .unwrap();
    assert_eq!(
        tiny.add_disk(&Disk::at_rest(Vec2::new(3.0, 1.0), 0.5, 1.0))
            .unwrap_err(),
        Status::CapacityExceeded
    );
    assert_eq!(tiny.len(), 1);
    // Bad inputs.
    assert_eq!(
        tiny.add_disk(&Disk::at_rest(Vec2::new(Real::NAN, 1.0), 0.5, 1.0))
            .unwrap_err(),
        Status::NonFiniteInput
    );
    let mut t2 = Scene::new(Capacities::for_particles(2), *src.params(), *src.cell()).unwrap();
    assert_eq!(
        t2.add_disk(&Disk::at_rest(Vec2::new(1.0, 1.0), -0.5, 1.0))
            .unwrap_err(),
        Status::NonPositiveValue
    );
    assert_eq!(
        t2.add_disk(&Disk::at_rest(Vec2::new(1.0, 1.0), 0.5, 0.0))
            .unwrap_err(),
        Status::NonPositiveValue
    );
}

#[test]
fn caller_buffer_scene_matches_owned_scene_bit_for_bit() {
    let src = dense(5);
    let caps = Capacities::for_particles(src.len());
    let params: StepParams = *src.params();
    let bytes = Scene::size_bytes(&caps, &params).unwrap();
    let mut words = vec![0u64; bytes.div_ceil(8)];
    let buf = unsafe { core::slice::from_raw_parts_mut(words.as_mut_ptr() as *mut u8, bytes) };
    let mut a = Scene::init_in(buf, caps, params, *src.cell()).unwrap();
    let mut b = Scene::new(caps, params, *src.cell()).unwrap();
    for (x, r) in src.positions().iter().zip(src.radii()) {
        a.add_disk(&Disk::at_rest(*x, *r, 1.0)).unwrap();
        b.add_disk(&Disk::at_rest(*x, *r, 1.0)).unwrap();
    }
    let dt = b.default_time_step();
    for _ in 0..500 {
        a.step(dt).unwrap();
        b.step(dt).unwrap();
    }
    assert_eq!(a.positions(), b.positions());
    assert_eq!(a.forces(), b.forces());
    // Too small a buffer is refused.
    let mut small = vec![0u64; 4];
    let sbuf = unsafe { core::slice::from_raw_parts_mut(small.as_mut_ptr() as *mut u8, 32) };
    assert_eq!(
        Scene::init_in(sbuf, caps, params, *src.cell()).err(),
        Some(Status::BufferTooSmall)
    );
}

#[test]
fn too_small_periodic_cell_is_refused() {
    let mut sc = scene(2, frictionless(1e4, 0.0), Cell::periodic_rect(2.0, 20.0));
    sc.add_disk(&Disk::at_rest(Vec2::new(1.0, 1.0), 0.5, 1.0))
        .unwrap();
    assert_eq!(sc.step(1e-3).unwrap_err(), Status::CellTooSmall);
}

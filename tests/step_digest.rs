//! Fixed scenes stepped many times must reproduce committed digests of
//! their full state, bit for bit. Any change of the step
//! that alters a single bit of a position, velocity, spin, angle, force,
//! torque, pair list, contact history or step statistic shows up here.
//!
//! The scenes cover what the step can do: friction and no friction, normal
//! dashpots and none, local and viscous damping, the three integrators, a deforming
//! periodic cell (many rebuilds, histories carried across them and across
//! the cell boundary) and disks between planar walls in an open box.
//!
//! When a change of the step is meant to alter results (at round-off level
//! or more), the digests are re-recorded with `DEM2D_PRINT_DIGESTS=1 cargo
//! test --test step_digest -- --nocapture` and the reason is written in the
//! commit that updates them.

mod common;
use common::*;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::integrate::Integrator;
use dem2d::scene::{Disk, Scene};

/// FNV-1a over 64-bit words.
struct Fnv(u64);

impl Fnv {
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn real(&mut self, x: Real) {
        self.word(x.to_bits());
    }
    fn vec(&mut self, v: &[Vec2]) {
        for x in v {
            self.real(x.x);
            self.real(x.y);
        }
    }
    fn reals(&mut self, v: &[Real]) {
        for x in v {
            self.real(*x);
        }
    }
}

/// Digest of the whole committed state, in the scene's particle order.
fn digest(sc: &Scene) -> u64 {
    let mut h = Fnv(0xcbf2_9ce4_8422_2325);
    h.vec(sc.positions());
    h.vec(sc.velocities());
    h.reals(sc.angles());
    h.reals(sc.spins());
    h.vec(sc.forces());
    h.reals(sc.torques());
    for id in sc.ids() {
        h.word(*id as u64);
    }
    let (pairs, shifts) = sc.pairs();
    for (p, s) in pairs.iter().zip(shifts) {
        h.word(p[0] as u64 | (p[1] as u64) << 32);
        h.word(s[0] as u32 as u64 | (s[1] as u32 as u64) << 32);
    }
    h.reals(sc.pair_histories());
    for f in sc.pair_forces() {
        h.real(f[0]);
        h.real(f[1]);
    }
    h.vec(sc.wall_forces());
    for v in sc.cell().h.iter() {
        h.real(*v);
    }
    h.real(sc.time());
    let st = sc.last_stats();
    h.word(st.contacts as u64);
    h.word(st.wall_contacts as u64);
    h.word(st.rebuilt as u64);
    h.reals(&[
        st.mean_contact_force,
        st.mean_unbalanced_force,
        st.unbalanced_ratio,
        st.kinetic_translational,
        st.kinetic_rotational,
        st.max_overlap_ratio,
    ]);
    h.0
}

fn check(name: &str, sc: &Scene, expect: u64) {
    let d = digest(sc);
    if std::env::var_os("DEM2D_PRINT_DIGESTS").is_some() {
        println!("{name}: 0x{d:016x}");
        return;
    }
    assert_eq!(
        d, expect,
        "{name}: digest 0x{d:016x}, committed 0x{expect:016x}"
    );
}

/// A frictional assembly compressed by a deforming cell, then sheared.
#[test]
fn frictional_compression_and_shear() {
    let mut sc = gas(300, 0.4, 0.6, 0.5, coulomb(1.0e4, 1.0e4, 0.5, 0.1), 11);
    let mut p = *sc.params();
    p.skin = 0.1;
    p.damping.local = 0.3;
    sc.set_params(p).unwrap();
    sc.set_velocity_gradient(Mat2::identity() * -0.2).unwrap();
    let dt = sc.default_time_step();
    let mut rebuilds = 0;
    for _ in 0..2500 {
        rebuilds += sc.step(dt).unwrap().rebuilt as usize;
    }
    sc.set_velocity_gradient(Mat2::new(0.0, 0.3, 0.0, 0.0))
        .unwrap();
    for _ in 0..1500 {
        rebuilds += sc.step(dt).unwrap().rebuilt as usize;
    }
    assert!(rebuilds > 20 && sc.last_stats().contacts > 200);
    // Re-recorded when a new velocity gradient stopped re-evaluating the
    // forces of the current state (docs/ARCHITECTURE.md): the switch from
    // compression to shear now keeps the dashpot forces computed with the
    // old gradient, as LAMMPS's fix deform does.
    check(
        "frictional_compression_and_shear",
        &sc,
        0xf55b_73e8_005c_eb63,
    );
}

/// An undamped frictional assembly (its law steps with the dashpot
/// compiled out) compressed and sheared by the cell, then relaxed with
/// local damping (which makes the contacts see evaluation velocities).
#[test]
fn undamped_frictional_shear() {
    let mut sc = gas(300, 0.4, 0.6, 0.5, coulomb(1.0e4, 1.0e4, 0.5, 0.0), 13);
    let mut p = *sc.params();
    p.skin = 0.1;
    sc.set_params(p).unwrap();
    sc.set_velocity_gradient(Mat2::identity() * -0.2).unwrap();
    let dt = sc.default_time_step();
    let mut rebuilds = 0;
    for _ in 0..2600 {
        rebuilds += sc.step(dt).unwrap().rebuilt as usize;
    }
    sc.set_velocity_gradient(Mat2::new(0.0, 0.3, 0.0, 0.0))
        .unwrap();
    for _ in 0..1000 {
        rebuilds += sc.step(dt).unwrap().rebuilt as usize;
    }
    sc.set_velocity_gradient(Mat2::zeros()).unwrap();
    p.damping.local = 0.3;
    sc.set_params(p).unwrap();
    for _ in 0..500 {
        rebuilds += sc.step(dt).unwrap().rebuilt as usize;
    }
    assert!(rebuilds > 20 && sc.last_stats().contacts > 200);
    // Recorded before the undamped laws were stepped with the dashpot
    // compiled out, which left it unchanged.
    check("undamped_frictional_shear", &sc, 0x2832_1234_b31e_99cc);
}

/// A frictionless elastic gas with random velocities.
#[test]
fn frictionless_gas() {
    let mut sc = gas(400, 0.3, 0.5, 0.45, frictionless(1.0e4, 0.0), 5);
    let mut p = *sc.params();
    p.skin = 0.05;
    sc.set_params(p).unwrap();
    let mut rng = Rng(99);
    for k in 0..sc.len() {
        let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
        sc.set_motion(k, v, 0.0).unwrap();
    }
    let dt = sc.default_time_step();
    for _ in 0..3000 {
        sc.step(dt).unwrap();
    }
    check("frictionless_gas", &sc, 0x03e2_355c_9444_c254);
}

/// Each integrator with viscous damping on a spinning frictional gas.
#[test]
fn integrators_with_viscous_damping() {
    let names = [
        "integrators_with_viscous_damping/velocity-verlet",
        "integrators_with_viscous_damping/symplectic-euler",
        "integrators_with_viscous_damping/forward-euler",
    ];
    let expect = [
        0x94d8_5b71_aaee_be0cu64,
        0x7e93_d2b5_4e20_0fcf,
        0x4d79_02d3_f248_7ade,
    ];
    for ((integ, name), e) in Integrator::ALL.iter().zip(names).zip(expect) {
        let mut sc = gas(200, 0.4, 0.5, 0.55, coulomb(1.0e4, 5.0e3, 0.3, 0.2), 21);
        let mut p = *sc.params();
        p.skin = 0.08;
        p.integrator = *integ;
        p.damping.viscous = 0.5;
        sc.set_params(p).unwrap();
        let mut rng = Rng(3);
        for k in 0..sc.len() {
            let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
            sc.set_motion(k, v, 4.0 * (rng.uniform() - 0.5)).unwrap();
        }
        let dt = 0.5 * sc.default_time_step();
        for _ in 0..800 {
            sc.step(dt).unwrap();
        }
        check(name, &sc, e);
    }
}

/// Disks settling under gravity in an open box with four walls.
#[test]
fn disks_between_walls() {
    let mut sc = walled_box(150, coulomb(1.0e4, 1.0e4, 0.4, 0.3), 12.0, 30.0);
    let mut rng = Rng(17);
    for k in 0..150 {
        let x = Vec2::new(1.0 + (k % 10) as Real * 1.1, 1.0 + (k / 10) as Real * 1.1);
        let r = 0.35 + 0.15 * rng.uniform();
        let d = Disk {
            v: Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5),
            ..Disk::at_rest(x, r, 1.0)
        };
        sc.add_disk(&d).unwrap();
    }
    // The lid comes down slowly: a moving wall.
    sc.set_wall_velocity(3, Vec2::new(0.0, -0.5)).unwrap();
    let dt = sc.default_time_step();
    for _ in 0..3000 {
        sc.step(dt).unwrap();
    }
    assert!(sc.last_stats().wall_contacts > 5);
    check("disks_between_walls", &sc, 0xd400_cc50_c57e_e644);
}

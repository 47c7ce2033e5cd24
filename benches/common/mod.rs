//! The benchmark scenes of `benches/step.rs`, shared with
//! `examples/lammps_compare` and `examples/step_profile.rs`: periodic polydisperse assemblies (sizes
//! 0.45-1.40 D50, D50 = 1), a dense jammed packing and a gas (packing
//! fraction 0.80), as compressed or dilute (after driven steps),
//! frictional (mu = 0.5, kt = kn) or frictionless.
#![allow(dead_code)]

use dem2d::cell::Cell;
use dem2d::contact::{Frictionless, LinearCoulomb};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

/// A small deterministic generator (xorshift64*).
pub struct Rng(pub u64);
impl Rng {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> Real {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as Real / (1u64 << 53) as Real
    }
}

/// The contact model of the benches: kn = kt = 1e5, mu = 0.5, normal
/// damping ratio 0.1 (frictionless: kn = 1e5, damping ratio 0.1).
pub fn model(frictional: bool) -> ContactModel {
    if frictional {
        ContactModel::LinearCoulomb(LinearCoulomb {
            kn: 1e5,
            kt: 1e5,
            mu: 0.5,
            damping_ratio: 0.1,
        })
    } else {
        ContactModel::Frictionless(Frictionless {
            kn: 1e5,
            damping_ratio: 0.1,
        })
    }
}

/// Disks with diameters uniform in [0.45, 1.40] on a jittered square grid
/// whose pitch is at least the largest diameter (packing fraction 0.35).
pub fn loose(n: usize, frictional: bool) -> Scene<'static> {
    let phi0 = 0.35;
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let r: Vec<Real> = (0..n)
        .map(|_| 0.5 * (0.45 + 0.95 * rng.uniform()))
        .collect();
    let area: Real = r.iter().map(|r| core::f64::consts::PI * r * r).sum();
    let side = (area / phi0).sqrt();
    let m = (n as Real).sqrt().ceil() as usize;
    let pitch = side / m as Real;
    let mut p = StepParams::new(model(frictional));
    p.skin = 0.1;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::periodic_rect(side, side),
    )
    .unwrap();
    for (k, &rk) in r.iter().enumerate() {
        let room = (pitch - 2.0 * rk).max(0.0);
        let x = Vec2::new(
            ((k % m) as Real + 0.5) * pitch + (rng.uniform() - 0.5) * room,
            ((k / m) as Real + 0.5) * pitch + (rng.uniform() - 0.5) * room,
        );
        sc.add_disk(&Disk::at_rest(x, rk, 1.0)).unwrap();
    }
    sc
}

/// Compresses isotropically with local damping to packing fraction `phi`.
pub fn compress(sc: &mut Scene, phi: Real) {
    let mut p = *sc.params();
    let keep = p.damping;
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    let dt = sc.default_time_step();
    let solid: Real = sc
        .radii()
        .iter()
        .map(|r| core::f64::consts::PI * r * r)
        .sum();
    sc.set_velocity_gradient(Mat2::identity() * -0.5).unwrap();
    while solid / sc.cell().area() < phi {
        sc.step(dt).unwrap();
    }
    sc.set_velocity_gradient(Mat2::zeros()).unwrap();
    p.damping = keep;
    sc.set_params(p).unwrap();
}

/// A gas at packing fraction 0.80, just compressed (about 1.5 contacts per
/// disk), with random velocities of rms ~0.3 (D50 per unit time).
pub fn gas(n: usize, frictional: bool) -> Scene<'static> {
    let mut sc = loose(n, frictional);
    compress(&mut sc, 0.80);
    let mut rng = Rng(7);
    for k in 0..n {
        let v = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
        sc.set_motion(k, v, 0.0).unwrap();
    }
    sc
}

/// A jammed packing: a loose assembly compressed isotropically with local
/// damping to packing fraction 0.84, then relaxed.
pub fn dense(n: usize, frictional: bool) -> Scene<'static> {
    let mut sc = loose(n, frictional);
    compress(&mut sc, 0.84);
    let mut p = *sc.params();
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    let dt = sc.default_time_step();
    for _ in 0..2000 {
        sc.step(dt).unwrap();
    }
    let mut p = *sc.params();
    p.damping.local = 0.0;
    sc.set_params(p).unwrap();
    sc
}

/// Kinetic temperature of the translational motion, `sum m v^2 / (2N - 2)`
/// (two degrees of freedom per disk, less the two of the centre of mass,
/// as LAMMPS's `compute temp` in 2d).
pub fn temperature(sc: &Scene) -> Real {
    let s: Real = sc
        .velocities()
        .iter()
        .zip(sc.inverse_masses())
        .map(|(v, im)| v.norm_squared() / im)
        .sum();
    s / (2.0 * sc.len() as Real - 2.0)
}

/// Scales translational velocities to temperature `t` (LAMMPS `fix
/// temp/rescale N t t 0.0 1.0`: window 0, fraction 1; spins untouched).
pub fn rescale(sc: &mut Scene, t: Real) {
    let f = (t / temperature(sc)).sqrt();
    sc.scale_velocities(f).unwrap();
}

/// Steps between two rescalings of a driven gas.
pub const RESCALE_EVERY: usize = 50;

/// Driven steps that make the dilute gas: the compressed start dissolves
/// after about 10 000 of them at 4 000 disks.
pub const DILUTE_STEPS: usize = 30_000;

/// `steps` steps (a multiple of [`RESCALE_EVERY`]) at the default time
/// step, the translational temperature rescaled to its first value every
/// [`RESCALE_EVERY`] steps.
pub fn drive(sc: &mut Scene, steps: usize) {
    let (dt, t0) = (sc.default_time_step(), temperature(sc));
    for _ in 0..steps / RESCALE_EVERY {
        sc.run(dt, RESCALE_EVERY).unwrap();
        rescale(sc, t0);
    }
}

/// The driven dilute gas: [`gas`] after [`DILUTE_STEPS`] driven steps
/// ([`drive`]), 0.2-0.4 contacts per disk.
pub fn dilute(n: usize, frictional: bool) -> Scene<'static> {
    let mut sc = gas(n, frictional);
    drive(&mut sc, DILUTE_STEPS);
    sc
}

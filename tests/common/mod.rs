//! Helpers shared by the integration tests.
#![allow(dead_code)]

use dem2d::cell::Cell;
use dem2d::contact::{Frictionless, LinearCoulomb};
use dem2d::geom::{Real, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

/// Mass of a disk of radius r, density rho, thickness 1.
pub fn disk_mass(r: Real, rho: Real) -> Real {
    rho * std::f64::consts::PI * r * r
}

pub fn frictionless(kn: Real, zeta: Real) -> ContactModel {
    ContactModel::Frictionless(Frictionless {
        kn,
        damping_ratio: zeta,
    })
}

pub fn coulomb(kn: Real, kt: Real, mu: Real, zeta: Real) -> ContactModel {
    ContactModel::LinearCoulomb(LinearCoulomb {
        kn,
        kt,
        mu,
        damping_ratio: zeta,
    })
}

/// A scene with room for `n` particles.
pub fn scene(n: usize, model: ContactModel, cell: Cell) -> Scene<'static> {
    Scene::new(Capacities::for_particles(n), StepParams::new(model), cell).unwrap()
}

/// A small deterministic generator (xorshift64*), so tests need no crate.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> Real {
        (self.next_u64() >> 11) as Real / (1u64 << 53) as Real
    }
}

/// Places `n` disks with radii uniform in [rmin, rmax] on a jittered grid
/// filling a periodic square cell at area fraction `phi` (no overlaps as
/// long as the grid pitch exceeds 2 rmax). Returns the scene (not stepped).
pub fn gas(
    n: usize,
    rmin: Real,
    rmax: Real,
    phi: Real,
    model: ContactModel,
    seed: u64,
) -> Scene<'static> {
    let mut rng = Rng(seed);
    let radii: Vec<Real> = (0..n)
        .map(|_| rmin + (rmax - rmin) * rng.uniform())
        .collect();
    let area: Real = radii.iter().map(|r| std::f64::consts::PI * r * r).sum();
    let side = (area / phi).sqrt();
    let m = (n as Real).sqrt().ceil() as usize;
    let pitch = side / m as Real;
    assert!(pitch > 2.0 * rmax, "grid too tight for phi = {phi}");
    let mut sc = scene(n, model, Cell::periodic_rect(side, side));
    let room = pitch - 2.0 * rmax;
    for (k, r) in radii.iter().enumerate() {
        let (gx, gy) = ((k % m) as Real, (k / m) as Real);
        let x = Vec2::new(
            (gx + 0.5) * pitch + (rng.uniform() - 0.5) * room,
            (gy + 0.5) * pitch + (rng.uniform() - 0.5) * room,
        );
        sc.add_disk(&Disk::at_rest(x, *r, 1.0)).unwrap();
    }
    sc
}

//! Helpers shared by the integration tests.
#![allow(dead_code)]

use dem2d::cell::Cell;
use dem2d::contact::{Frictionless, LinearCoulomb};
use dem2d::geom::{Mat2, Real, Vec2};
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

/// A `w` x `hgt` open box with room for `n` disks, closed by four planar
/// walls (floor, left, right, lid, in that order), with gravity -9.81 along
/// y and a skin of 0.05; no disks yet.
pub fn walled_box(n: usize, model: ContactModel, w: Real, hgt: Real) -> Scene<'static> {
    let mut sc = scene(n, model, Cell::open_box(0.0, 0.0, w, hgt));
    let mut p = *sc.params();
    p.skin = 0.05;
    p.gravity = Vec2::new(0.0, -9.81);
    sc.set_params(p).unwrap();
    for (pt, nrm) in [
        (Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)),
        (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)),
        (Vec2::new(w, 0.0), Vec2::new(-1.0, 0.0)),
        (Vec2::new(0.0, hgt), Vec2::new(0.0, -1.0)),
    ] {
        sc.add_wall(dem2d::wall::Wall::new(pt, nrm).unwrap())
            .unwrap();
    }
    sc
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

/// A loose periodic sample built by `dem2d::protocol`: `n` diameters of the
/// seeds' distribution (D50 = 1, size seed `seeds.0`) placed on a jittered
/// grid (seed `seeds.1`) at 0.98 of the grid's packing limit; linear law
/// kn = kt = 1e5, damping ratio 0.1, friction `mu`, skin 0.1.
pub fn protocol_sample(n: usize, mu: Real, seeds: (u64, u64)) -> Scene<'static> {
    use dem2d::protocol::{grid_fraction_limit, loose_square, place_on_grid, SizeDistribution};
    let mut d = vec![0.0; n];
    SizeDistribution::default()
        .fill(1.0, seeds.0, &mut d)
        .unwrap();
    let (side, m) = loose_square(&d, 0.98 * grid_fraction_limit(&d)).unwrap();
    let mut slots = vec![0u32; m * m];
    let mut x = vec![Vec2::zeros(); n];
    place_on_grid(&d, side, m, seeds.1, &mut slots, &mut x).unwrap();
    let mut p = StepParams::new(coulomb(1e5, 1e5, mu, 0.1));
    p.skin = 0.1;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::periodic_rect(side, side),
    )
    .unwrap();
    for (xk, dk) in x.iter().zip(&d) {
        sc.add_disk(&Disk::at_rest(*xk, 0.5 * dk, 1.0)).unwrap();
    }
    sc
}

/// A [`protocol_sample`] compacted frictionless to the pressure `p0`, then
/// given friction `mu` and local damping 0.7 and held at `p0` to the strict
/// equilibrium criterion. Returns the scene, its time step and the report of
/// the hold.
pub fn compacted_sample(
    n: usize,
    p0: Real,
    mu: Real,
    seeds: (u64, u64),
) -> (Scene<'static>, Real, dem2d::protocol::CompactionReport) {
    use dem2d::protocol::*;
    let mut sc = protocol_sample(n, 0.0, seeds);
    let dt = sc.default_time_step();
    let eq = Equilibrium::default();
    let c = Compaction {
        target: CompactionTarget::Pressure(p0),
        max_rate: 0.2,
        approach_rate: 3e-3,
        taper: Compaction::TAPER,
        servo: Servo::default(),
        equilibrium: eq.relaxed(),
        max_steps: 400_000,
    };
    let first = compact(&mut sc, &c, dt, |_| {}).unwrap();
    assert!(first.converged, "{first:?}");
    let mut p = *sc.params();
    p.model = coulomb(1e5, 1e5, mu, 0.1);
    p.damping = dem2d::integrate::Damping {
        local: 0.7,
        ..p.damping
    };
    sc.set_params(p).unwrap();
    let eq = Equilibrium {
        max_steps: 100_000,
        ..eq
    };
    let r = hold_pressure(&mut sc, p0, &Servo::default(), &eq, dt, |_| {}).unwrap();
    (sc, dt, r)
}

/// Every committed value a step changes: positions, velocities, spins,
/// angles, forces, pair histories, particle order, cell and time.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    pub x: Vec<Vec2>,
    pub v: Vec<Vec2>,
    pub omega: Vec<Real>,
    pub theta: Vec<Real>,
    pub f: Vec<Vec2>,
    pub hist: Vec<Real>,
    pub ids: Vec<u32>,
    pub h: Mat2,
    pub time: Real,
}

pub fn snapshot(sc: &Scene) -> Snapshot {
    Snapshot {
        x: sc.positions().to_vec(),
        v: sc.velocities().to_vec(),
        omega: sc.spins().to_vec(),
        theta: sc.angles().to_vec(),
        f: sc.forces().to_vec(),
        hist: sc.pair_histories().to_vec(),
        ids: sc.ids().to_vec(),
        h: sc.cell().h,
        time: sc.time(),
    }
}

/// Restitution of the clipped linear spring-dashpot of damping ratio
/// `zeta` (no tension): the contact ends when `kn delta + cn delta' = 0`,
/// at `wd t_f = pi - atan2(2 zeta sqrt(1 - zeta^2), 1 - 2 zeta^2)`, and the
/// bodies part with the relative velocity of that instant (derivation in
/// `tests/two_disk.rs`).
pub fn clipped_restitution(zeta: Real) -> Real {
    if zeta == 0.0 {
        return 1.0;
    }
    let pi = std::f64::consts::PI;
    let s = (1.0 - zeta * zeta).sqrt();
    let phase = pi - (2.0 * zeta * s).atan2(1.0 - 2.0 * zeta * zeta);
    let wt = phase / s; // w t_f
    ((-zeta * wt).exp() * (phase.cos() - zeta / s * phase.sin())).abs()
}

/// The disks `(x, y, r)` of a `side` x `side` square lattice of
/// overlapping disks, perturbed so that the stress is not isotropic: the
/// scene of `examples-c/scene_fabric.c` and of the Python package's tests.
pub fn perturbed_lattice_disks(side: usize) -> Vec<(Real, Real, Real)> {
    let mut v = Vec::with_capacity(side * side);
    for i in 0..side {
        for j in 0..side {
            let k = (i * side + j) as Real;
            v.push((
                i as Real + 0.5 + 0.02 * libm::sin(1.7 * k),
                j as Real + 0.5 + 0.015 * libm::cos(2.3 * k),
                0.52 + 0.01 * libm::sin(k),
            ));
        }
    }
    v
}

/// That lattice in a periodic `side` x `side` cell, kn = kt = 1e6,
/// mu = 0.5, no damping, skin 0.1, density 1; no forces evaluated yet.
pub fn perturbed_lattice(side: usize) -> Scene<'static> {
    let mut p = StepParams::new(coulomb(1.0e6, 1.0e6, 0.5, 0.0));
    p.skin = 0.1;
    let s = side as Real;
    let cell = Cell {
        h: Mat2::new(s, 0.0, 0.0, s),
        origin: Vec2::zeros(),
        l: Mat2::zeros(),
        periodic: true,
    };
    let mut sc = Scene::new(Capacities::for_particles(side * side), p, cell).unwrap();
    for (x, y, r) in perturbed_lattice_disks(side) {
        sc.add_disk(&Disk::at_rest(Vec2::new(x, y), r, 1.0))
            .unwrap();
    }
    sc
}

/// A C slice over `v` (`{NULL, 0}` when empty).
pub fn cs(v: &[f64]) -> dem2d::ffi::dem2d_slice_f64 {
    dem2d::ffi::dem2d_slice_f64 {
        data: if v.is_empty() {
            core::ptr::null()
        } else {
            v.as_ptr()
        },
        len: v.len(),
    }
}

/// A mutable C slice over `v` (`{NULL, 0}` when empty).
pub fn ms(v: &mut [f64]) -> dem2d::ffi::dem2d_slice_mut_f64 {
    dem2d::ffi::dem2d_slice_mut_f64 {
        data: if v.is_empty() {
            core::ptr::null_mut()
        } else {
            v.as_mut_ptr()
        },
        len: v.len(),
    }
}

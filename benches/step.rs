#![allow(missing_docs)]
//! One full step (detection + contact law + integration) on periodic
//! polydisperse assemblies (sizes 0.45-1.40 D50, D50 = 1): a dense jammed
//! packing and a driven dilute gas (packing fraction 0.80), frictional
//! (mu = 0.5, kt = kn) and frictionless. Throughput is reported in
//! particle-steps per second (criterion's "elements").
//!
//! `cargo bench --bench step` (set `DEM2D_BENCH_SIZES=4000,16000,64000`).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use dem2d::cell::Cell;
use dem2d::contact::{Frictionless, LinearCoulomb};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> Real {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as Real / (1u64 << 53) as Real
    }
}

fn model(frictional: bool) -> ContactModel {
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
fn loose(n: usize, frictional: bool) -> Scene<'static> {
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
fn compress(sc: &mut Scene, phi: Real) {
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

/// A driven dilute gas: packing fraction 0.80, random velocities of rms
/// ~0.3 (D50 per unit time).
fn gas(n: usize, frictional: bool) -> Scene<'static> {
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
fn dense(n: usize, frictional: bool) -> Scene<'static> {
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

fn sizes() -> Vec<usize> {
    std::env::var("DEM2D_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![4000, 16000])
}

fn bench_step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    g.sample_size(20);
    for n in sizes() {
        for frictional in [true, false] {
            let tag = if frictional {
                "frictional"
            } else {
                "frictionless"
            };
            let mut sc = dense(n, frictional);
            let dt = sc.default_time_step();
            eprintln!(
                "dense {tag} n={n}: {} contacts ({:.2} per particle)",
                sc.last_stats().contacts,
                2.0 * sc.last_stats().contacts as f64 / n as f64
            );
            g.throughput(Throughput::Elements(n as u64));
            g.bench_with_input(BenchmarkId::new(format!("dense_{tag}"), n), &n, |b, _| {
                b.iter(|| sc.step(dt).unwrap())
            });
            let mut gas = gas(n, frictional);
            let dt = gas.default_time_step();
            gas.step(dt).unwrap();
            g.bench_with_input(BenchmarkId::new(format!("gas_{tag}"), n), &n, |b, _| {
                b.iter(|| gas.step(dt).unwrap())
            });
            eprintln!(
                "gas {tag} n={n}: {:.2} contacts per particle",
                gas.last_stats().contacts as f64 / n as f64
            );
        }
    }
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);

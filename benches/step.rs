#![allow(missing_docs)]
//! One full step (detection + contact law + integration) on periodic
//! polydisperse assemblies (sizes 0.45-1.40 D50, D50 = 1): a dense jammed
//! packing and a driven dilute gas (packing fraction 0.80), frictional
//! (mu = 0.5, kt = kn) and frictionless; each scene one step at a time
//! (`Scene::step`) and in runs of 10 steps (`Scene::run`, `_run10`).
//! Throughput is reported in particle-steps per second (criterion's
//! "elements").
//!
//! `cargo bench --bench step` (4 000, 16 000 and 64 000 disks; `DEM2D_BENCH_SIZES=4000`
//! picks sizes).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
mod common;
use common::{dense, gas};

fn sizes() -> Vec<usize> {
    std::env::var("DEM2D_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![4000, 16000, 64000])
}

/// Steps per `Scene::run` call in the `_run` benches (statistics of the
/// last step only).
const RUN: usize = 10;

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
            g.throughput(Throughput::Elements((RUN * n) as u64));
            g.bench_with_input(
                BenchmarkId::new(format!("dense_{tag}_run{RUN}"), n),
                &n,
                |b, _| b.iter(|| sc.run(dt, RUN).unwrap()),
            );
            let mut gas = gas(n, frictional);
            let dt = gas.default_time_step();
            gas.step(dt).unwrap();
            g.throughput(Throughput::Elements(n as u64));
            g.bench_with_input(BenchmarkId::new(format!("gas_{tag}"), n), &n, |b, _| {
                b.iter(|| gas.step(dt).unwrap())
            });
            g.throughput(Throughput::Elements((RUN * n) as u64));
            g.bench_with_input(
                BenchmarkId::new(format!("gas_{tag}_run{RUN}"), n),
                &n,
                |b, _| b.iter(|| gas.run(dt, RUN).unwrap()),
            );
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

#![allow(missing_docs)]
//! One full step (detection + contact law + integration) on periodic
//! polydisperse assemblies (sizes 0.45-1.40 D50, D50 = 1): a dense jammed
//! packing and a gas at packing fraction 0.80, as compressed (`gas`, about
//! 1.5 contacts per disk) and after 30 000 driven steps (`dilute`, 0.2-0.4
//! contacts per disk), frictional (mu = 0.5, kt = kn) and frictionless;
//! each scene one step at a time (`Scene::step`) and in runs of 10 steps
//! (`Scene::run`, `_run10`).
//! Throughput is reported in particle-steps per second (criterion's
//! "elements").
//!
//! `cargo bench --bench step` (4 000, 16 000 and 64 000 disks; `DEM2D_BENCH_SIZES=4000`
//! picks sizes).

use criterion::measurement::WallTime;
use criterion::{
    criterion_group, criterion_main, BenchmarkGroup, BenchmarkId, Criterion, Throughput,
};
mod common;
use common::{dense, dilute, gas};
use dem2d::scene::Scene;

fn sizes() -> Vec<usize> {
    std::env::var("DEM2D_BENCH_SIZES")
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![4000, 16000, 64000])
}

/// Steps per `Scene::run` call in the `_run` benches (statistics of the
/// last step only).
const RUN: usize = 10;

/// The two benches of one scene: single steps and runs of [`RUN`] steps,
/// named `{name}` and `{name}_run{RUN}`.
fn bench_scene(g: &mut BenchmarkGroup<WallTime>, name: &str, mut sc: Scene, n: usize) {
    let dt = sc.default_time_step();
    sc.step(dt).unwrap();
    eprintln!(
        "{name} n={n}: {:.2} contacts per particle (coordination {:.2})",
        sc.last_stats().contacts as f64 / n as f64,
        2.0 * sc.last_stats().contacts as f64 / n as f64
    );
    g.throughput(Throughput::Elements(n as u64));
    g.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
        b.iter(|| sc.step(dt).unwrap())
    });
    g.throughput(Throughput::Elements((RUN * n) as u64));
    g.bench_with_input(
        BenchmarkId::new(format!("{name}_run{RUN}"), n),
        &n,
        |b, _| b.iter(|| sc.run(dt, RUN).unwrap()),
    );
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
            bench_scene(&mut g, &format!("dense_{tag}"), dense(n, frictional), n);
            bench_scene(&mut g, &format!("gas_{tag}"), gas(n, frictional), n);
            bench_scene(&mut g, &format!("dilute_{tag}"), dilute(n, frictional), n);
        }
    }
    g.finish();
}

criterion_group!(benches, bench_step);
criterion_main!(benches);

//! Steps one of the bench scenes many times, for profilers and quick
//! timings: `cargo run --release --example step_profile -- dense|gas
//! frictional|frictionless [n] [steps]` (defaults: dense frictional 4000
//! 2000). Prints the median wall time per step over blocks of 100 steps,
//! the particle-steps per second and the number of pair-list rebuilds.
//!
//! Under callgrind, count only the timed steps:
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect=step_profile::run
//! target/release/examples/step_profile dense frictional 4000 200`.

#[path = "../benches/common/mod.rs"]
mod common;

use dem2d::geom::Real;
use dem2d::scene::Scene;
use std::time::Instant;

/// The timed part: `steps` steps; returns the rebuild count.
#[inline(never)]
fn run(sc: &mut Scene, dt: Real, steps: usize) -> usize {
    let mut rebuilds = 0;
    for _ in 0..steps {
        rebuilds += sc.step(dt).expect("step").rebuilt as usize;
    }
    rebuilds
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map_or("dense", |s| s.as_str());
    let frictional = args.get(2).map_or(true, |s| s != "frictionless");
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(4000);
    let steps: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let mut sc = match kind {
        "gas" => common::gas(n, frictional),
        _ => common::dense(n, frictional),
    };
    let dt = sc.default_time_step();
    sc.step(dt).expect("step");
    let block = 100.min(steps.max(1));
    let mut times = Vec::new();
    let mut rebuilds = 0;
    let mut done = 0;
    while done < steps {
        let k = block.min(steps - done);
        let t = Instant::now();
        rebuilds += run(&mut sc, dt, k);
        times.push(t.elapsed().as_secs_f64() / k as f64);
        done += k;
    }
    times.sort_by(|a, b| a.total_cmp(b));
    let med = times[times.len() / 2];
    let st = sc.last_stats();
    println!(
        "{kind} {} n={n}: {:.1} us/step, {:.3e} particle-steps/s, {rebuilds} rebuilds in {steps} steps, {:.2} contacts and {:.2} pairs per particle",
        if frictional { "frictional" } else { "frictionless" },
        med * 1e6,
        n as f64 / med,
        st.contacts as f64 / n as f64,
        sc.pairs().0.len() as f64 / n as f64,
    );
}

//! Steps one of the bench scenes many times, for profilers and quick
//! timings: `cargo run --release --example step_profile -- dense|gas|dilute
//! frictional|frictionless [n] [steps] [skin]` (defaults: dense frictional
//! 4000 2000, the bench's skin 0.1; `dilute` is built by 30 000 driven steps
//! of the gas, about 2 s at 4 000 disks), in blocks of one `Scene::run` each
//! (`DEM2D_STEP=1`: `Scene::step` one by one; `DEM2D_ZETA=z`: the timed
//! steps with normal damping ratio `z`, e.g. 0 for the undamped law of the
//! LAMMPS comparison; `DEM2D_LOCAL=a`: local (PFC) damping `a`, as the
//! protocols step; `DEM2D_LANES=1|2|4`: the pair loop's roots and
//! normals that many at a time, `DEM2D_LANES=ab`: blocks alternately two
//! and four at a time, which gives the same bits, so each pair of blocks
//! does the same work and the host's drift cancels in their ratio). Prints the median (and the fastest) time per step over five
//! blocks (time on a CPU, not waiting for one, where Linux says it),
//! the particle-steps per second and the number of pair-list rebuilds.
//!
//! Under callgrind, count only the timed steps:
//! `valgrind --tool=callgrind --collect-atstart=no --toggle-collect=step_profile::run
//! target/release/examples/step_profile dense frictional 4000 200`.

#[path = "../benches/common/mod.rs"]
mod common;

use dem2d::geom::Real;
use dem2d::lanes::Lanes;
use dem2d::scene::{ContactModel, Scene};
use std::time::Instant;

/// Nanoseconds this thread has run on a CPU (Linux), so that time spent
/// waiting for a core on a shared machine is not counted; wall time
/// elsewhere.
fn cpu_ns(wall: Instant) -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| wall.elapsed().as_nanos() as u64)
}

/// The timed part: `steps` steps in one [`Scene::run`] (statistics of the
/// last step only), or one by one with [`Scene::step`] when `DEM2D_STEP`
/// is set; returns the rebuild count.
#[inline(never)]
fn run(sc: &mut Scene, dt: Real, steps: usize) -> usize {
    if std::env::var_os("DEM2D_STEP").is_some() {
        let mut rebuilds = 0;
        for _ in 0..steps {
            rebuilds += sc.step(dt).expect("step").rebuilt as usize;
        }
        rebuilds
    } else {
        sc.run(dt, steps).expect("run").rebuilds
    }
}

/// Blocks of `steps / 40` steps, alternately two and four lanes at a
/// time; prints the median wall time per step of each (the CPU clock
/// ticks too coarsely for short blocks) and the median of the ratios of
/// neighbouring blocks.
fn alternate(sc: &mut Scene, dt: Real, steps: usize) {
    let block = (steps / 40).max(1);
    let (mut two, mut four, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..20 {
        let mut t = [0.0; 2];
        for (k, l) in [Lanes::Two, Lanes::Four].into_iter().enumerate() {
            sc.set_lanes(l).expect("lanes");
            let t0 = Instant::now();
            run(sc, dt, block);
            t[k] = t0.elapsed().as_secs_f64() / block as f64;
        }
        two.push(t[0]);
        four.push(t[1]);
        ratio.push(t[1] / t[0]);
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(|a, b| a.total_cmp(b));
        v[v.len() / 2]
    };
    println!(
        "lanes two {:.1} us/step, four {:.1} us/step, median ratio four/two {:.3} (20 pairs of {block} steps)",
        med(&mut two) * 1e6,
        med(&mut four) * 1e6,
        med(&mut ratio)
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let kind = args.get(1).map_or("dense", |s| s.as_str());
    let frictional = args.get(2).map_or(true, |s| s != "frictionless");
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(4000);
    let steps: usize = args.get(4).and_then(|s| s.parse().ok()).unwrap_or(2000);
    let skin: Option<Real> = args.get(5).and_then(|s| s.parse().ok());
    let mut sc = match kind {
        "gas" => common::gas(n, frictional),
        "dilute" => common::dilute(n, frictional),
        _ => common::dense(n, frictional),
    };
    if let Some(skin) = skin {
        // The scene is prepared with the bench's skin; only the timed steps
        // use another.
        let mut p = *sc.params();
        p.skin = skin;
        sc.set_params(p).expect("skin");
    }
    if let Some(z) = std::env::var("DEM2D_ZETA")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        let mut p = *sc.params();
        match &mut p.model {
            ContactModel::Frictionless(l) => l.damping_ratio = z,
            ContactModel::LinearCoulomb(l) => l.damping_ratio = z,
        }
        sc.set_params(p).expect("damping ratio");
    }
    if let Some(a) = std::env::var("DEM2D_LOCAL")
        .ok()
        .and_then(|s| s.parse().ok())
    {
        let mut p = *sc.params();
        p.damping.local = a;
        sc.set_params(p).expect("local damping");
    }
    let lanes_ab = std::env::var("DEM2D_LANES").ok();
    let width = |s: &str| match s {
        "1" => Lanes::One,
        "2" => Lanes::Two,
        _ => Lanes::Four,
    };
    if let Some(w) = lanes_ab.as_deref().filter(|s| *s != "ab") {
        sc.set_lanes(width(w)).expect("lanes");
    }
    let dt = sc.default_time_step();
    sc.step(dt).expect("step");
    if lanes_ab.as_deref() == Some("ab") {
        alternate(&mut sc, dt, steps);
        return;
    }
    // Five blocks: long enough that the tick-granular CPU clock (a few ms)
    // does not show.
    let block = (steps / 5).max(1);
    let mut times = Vec::new();
    let mut rebuilds = 0;
    let mut done = 0;
    let start = Instant::now();
    while done < steps {
        let k = block.min(steps - done);
        let t = cpu_ns(start);
        rebuilds += run(&mut sc, dt, k);
        times.push((cpu_ns(start) - t) as f64 * 1e-9 / k as f64);
        done += k;
    }
    times.sort_by(|a, b| a.total_cmp(b));
    let med = times[times.len() / 2];
    let min = times[0];
    let st = sc.last_stats();
    println!(
        "{kind} {} n={n}: {:.1} us/step (fastest block {:.1}), {:.3e} particle-steps/s, {rebuilds} rebuilds in {steps} steps, {:.2} contacts and {:.2} pairs per particle, kinetic energy {:.3e}, largest speed {:.3e}",
        if frictional { "frictional" } else { "frictionless" },
        med * 1e6,
        min * 1e6,
        n as f64 / med,
        st.contacts as f64 / n as f64,
        sc.pairs().0.len() as f64 / n as f64,
        st.kinetic_translational + st.kinetic_rotational,
        sc.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max),
    );
}

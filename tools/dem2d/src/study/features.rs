//! Parts (d) and (e): what each model feature costs per step, and how the
//! cost per particle-step and the memory per particle scale from 10^3 to
//! 10^6 disks.
//!
//! The scenes are copies (tiles) of one jammed periodic packing (1000
//! polydisperse disks, frictionless compaction to `p0 / kn = 1e-4`), and of
//! one dilute gas (packing fraction 0.80, random velocities): tiling a
//! periodic state gives the same state at any size, so only `N` changes.
//! Timings are medians of interleaved repeats (the machine is shared).

use super::plot::{figure, Axis, Panel, Series, COLORS};
use super::samples::{self, Packing};
use super::{err, median, Log, Opts, Table};
use crate::row;
use dem2d::cell::Cell;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::scene::{Capacities, Disk, Scene, StepParams};
use dem2d::voidcell::{self, Motion, Options};
use dem2d::wall::Wall;
use plotters::prelude::*;
use std::time::Instant;

/// What [`time_steps`] measured of one scene.
#[derive(Clone, Copy, Debug)]
struct Timing {
    /// Median seconds per step.
    median: f64,
    /// Fastest sample's seconds per step.
    fastest: f64,
    /// Fraction of the timed steps that rebuilt the pair list.
    rebuild_fraction: f64,
}

/// Seconds per step of every scene: the median and the fastest of `reps`
/// interleaved samples of `steps` steps.
fn time_steps(
    scenes: &mut [(String, Scene<'static>)],
    dt: Real,
    steps: u64,
    reps: usize,
) -> Result<Vec<Timing>, String> {
    for (_, sc) in scenes.iter_mut() {
        for _ in 0..3 {
            sc.step(dt).map_err(err("warm-up"))?;
        }
    }
    let mut t = vec![Vec::new(); scenes.len()];
    let mut rebuilt = vec![0u64; scenes.len()];
    for _ in 0..reps {
        for (k, (_, sc)) in scenes.iter_mut().enumerate() {
            let t0 = Instant::now();
            for _ in 0..steps {
                if sc.step(dt).map_err(err("timed step"))?.rebuilt {
                    rebuilt[k] += 1;
                }
            }
            t[k].push(t0.elapsed().as_secs_f64() / steps as f64);
        }
    }
    Ok(t.iter()
        .zip(&rebuilt)
        .map(|(v, r)| Timing {
            median: median(v),
            fastest: v.iter().copied().fold(f64::INFINITY, f64::min),
            rebuild_fraction: *r as f64 / (steps * reps as u64) as f64,
        })
        .collect())
}

/// One void-cell analysis of a scene's current contacts, with the
/// velocities as the motion (the capture of the contacts included).
fn analyse_once(sc: &Scene) -> Result<f64, String> {
    let t0 = Instant::now();
    let (pairs, shifts) = sc.pairs();
    let f = sc.pair_forces();
    let mut p = Vec::new();
    let mut s = Vec::new();
    let mut fnorm = Vec::new();
    for ((pq, sh), fk) in pairs.iter().zip(shifts).zip(f) {
        if fk[0] > 0.0 {
            p.push(*pq);
            s.push(*sh);
            fnorm.push(fk[0]);
        }
    }
    let asm = Assembly {
        positions: sc.positions(),
        radii: sc.radii(),
        pairs: &p,
        shifts: &s,
        forces: &fnorm,
        domain: Domain::Periodic(sc.cell().h),
    };
    let motion = Motion {
        motion: sc.velocities(),
        spins: sc.spins(),
        cell_gradient: Mat2::zeros(),
    };
    let words = voidcell::workspace_size(sc.len(), p.len()).div_ceil(8);
    let mut ws = vec![0u64; words];
    // SAFETY: a u64 buffer viewed as bytes: alignment 8, length 8 * words.
    let bytes = unsafe { std::slice::from_raw_parts_mut(ws.as_mut_ptr() as *mut u8, words * 8) };
    let vc = voidcell::analyse(&asm, &motion, &Options::default(), bytes)
        .map_err(|e| format!("void-cell analysis: {e:?}"))?;
    let cells = vc.graph.cells();
    let t = t0.elapsed().as_secs_f64();
    if cells == 0 {
        return Err("void-cell analysis found no cells".into());
    }
    Ok(t)
}

/// The packing inside four walls: the disks that cross the cell boundary
/// are dropped and the boundary becomes four fixed planar walls. For a
/// moving sample (the gas) the velocities are kept; a jammed packing would
/// unjam into the gaps the dropped disks leave, so only the gas is compared
/// walled against periodic.
fn walled(pk: &Packing, tiles: usize, params: StepParams) -> Result<Scene<'static>, String> {
    let (lx, ly) = (pk.side.0 * tiles as Real, pk.side.1 * tiles as Real);
    let mut keep = Vec::new();
    for a in 0..tiles {
        for b in 0..tiles {
            for k in 0..pk.len() {
                let x = Vec2::new(
                    pk.x[k].x.rem_euclid(pk.side.0) + a as Real * pk.side.0,
                    pk.x[k].y.rem_euclid(pk.side.1) + b as Real * pk.side.1,
                );
                let r = pk.r[k];
                if x.x > r && x.x < lx - r && x.y > r && x.y < ly - r {
                    keep.push((x, r, pk.v[k]));
                }
            }
        }
    }
    let mut sc = Scene::new(
        Capacities::for_particles(keep.len()),
        params,
        Cell::open_box(0.0, 0.0, lx, ly),
    )
    .map_err(err("walled scene"))?;
    for (p, n) in [
        (Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0)),
        (Vec2::new(lx, 0.0), Vec2::new(-1.0, 0.0)),
        (Vec2::new(0.0, 0.0), Vec2::new(0.0, 1.0)),
        (Vec2::new(0.0, ly), Vec2::new(0.0, -1.0)),
    ] {
        sc.add_wall(Wall::new(p, n).map_err(err("wall"))?)
            .map_err(err("wall"))?;
    }
    for (x, r, v) in keep {
        sc.add_disk(&Disk {
            v,
            ..Disk::at_rest(x, r, pk.density)
        })
        .map_err(err("walled scene"))?;
    }
    Ok(sc)
}

/// Runs (d) and (e).
pub fn run(o: &Opts, log: &mut Log) -> Result<(), String> {
    let base_n = if o.quick { 250 } else { 1000 };
    let t0 = Instant::now();
    let dense = samples::dense(base_n, 2, 1e-4, 1e-4)?;
    let gas = samples::gas(base_n, 4, 0.80)?;
    log.line(&format!(
        "feature and scaling samples: {base_n} disks dense ({:.4}) and gas ({:.4}), {:.1} s",
        dense.fraction(),
        gas.fraction(),
        t0.elapsed().as_secs_f64()
    ));
    features(o, log, &dense, &gas)?;
    scaling(o, log, &dense, &gas)
}

fn features(o: &Opts, log: &mut Log, pk: &Packing, gas: &Packing) -> Result<(), String> {
    let tiles = 2;
    let (steps, reps) = if o.quick { (20, 3) } else { (150, 15) };
    let fr = samples::coulomb(0.5, 0.1);
    let variants: Vec<(&str, StepParams)> = vec![
        (
            "frictionless",
            samples::params(samples::frictionless(0.0), 0.0),
        ),
        (
            "frictionless + contact damping",
            samples::params(samples::frictionless(0.1), 0.0),
        ),
        (
            "frictional",
            samples::params(samples::coulomb(0.5, 0.0), 0.0),
        ),
        ("frictional + contact damping", samples::params(fr, 0.0)),
        (
            "frictional + local damping",
            samples::params(samples::coulomb(0.5, 0.0), 0.7),
        ),
        (
            "frictional + contact + local damping",
            samples::params(fr, 0.7),
        ),
    ];
    let mut scenes = Vec::new();
    for (name, p) in &variants {
        scenes.push((name.to_string(), pk.scene(*p, tiles, false)?));
    }
    scenes.push((
        "gas: frictional + contact damping (periodic)".into(),
        gas.scene(samples::params(fr, 0.0), tiles, true)?,
    ));
    scenes.push((
        "gas: frictional + contact damping (4 walls)".into(),
        walled(gas, tiles, samples::params(fr, 0.0))?,
    ));
    // One dt for all: the default fraction of the frictional critical step.
    let dt = scenes[3].1.default_time_step();
    let timed = time_steps(&mut scenes, dt, steps, reps)?;
    let per_step: Vec<f64> = timed.iter().map(|t| t.median).collect();
    let reference = &scenes[3].1;
    let mut ta = Vec::new();
    for _ in 0..if o.quick { 2 } else { 5 } {
        ta.push(analyse_once(reference)?);
    }
    let t_an = median(&ta);
    let mut t = Table::new(&[
        "feature",
        "disks",
        "contacts_per_disk",
        "seconds_per_step",
        "particle_steps_per_s",
        "particle_steps_per_s_fastest_sample",
        "relative_cost",
        "rebuild_fraction",
    ]);
    let base = per_step[0] / scenes[0].1.len() as f64;
    let mut bars: Vec<(String, f64)> = Vec::new();
    for ((name, sc), tm) in scenes.iter().zip(&timed) {
        let (s, fast) = (tm.median, tm.fastest);
        let n = sc.len() as f64;
        let st = sc.last_stats();
        let z = 2.0 * (st.contacts as f64) / n + st.wall_contacts as f64 / n;
        t.push(row![
            name.clone(),
            sc.len(),
            z,
            s,
            n / s,
            n / fast,
            (s / n) / base,
            tm.rebuild_fraction
        ]);
        bars.push((name.clone(), n / s));
    }
    let n_ref = reference.len() as f64;
    for every in [1000u64, 100, 10] {
        let s = per_step[3] + t_an / every as f64;
        let name = format!("frictional + contact damping + void cells every {every} steps");
        let fast = timed[3].fastest + t_an / every as f64;
        t.push(row![
            name.clone(),
            reference.len(),
            f64::NAN,
            s,
            n_ref / s,
            n_ref / fast,
            (s / n_ref) / base,
            timed[3].rebuild_fraction
        ]);
        bars.push((name, n_ref / s));
    }
    t.write(&o.out, "feature_cost.csv")?;
    log.note(&format!(
        "## feature costs: {} disks (dense jammed packing at rest; gas at packing fraction 0.80 where marked), dt = {:.3e}, medians of {reps} x {steps} steps",
        scenes[0].1.len(),
        dt
    ));
    for (name, v) in &bars {
        log.note(&format!(
            "  {name}: {:.3e} particle-steps/s ({:.2}x the frictionless cost)",
            v,
            bars[0].1 / v
        ));
    }
    log.note(&format!(
        "  one void-cell analysis: {:.2} ms = {:.1} steps",
        1e3 * t_an,
        t_an / per_step[3]
    ));
    bar_chart(o, &bars, scenes[0].1.len())
}

fn bar_chart(o: &Opts, bars: &[(String, f64)], n: usize) -> Result<(), String> {
    let e = |x: DrawingAreaErrorKind<std::io::Error>| format!("chart: {x:?}");
    let path = o.out.join("feature_cost.svg");
    let h = 80 + 46 * bars.len() as u32;
    let root = SVGBackend::new(&path, (980, h)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let xmax = bars.iter().map(|b| b.1).fold(0.0, f64::max) * 1.15;
    let nb = bars.len();
    let mut c = ChartBuilder::on(&root)
        .caption(
            format!("What each feature costs: step throughput, {n} disks (dense jammed unless marked gas)"),
            ("sans-serif", 20),
        )
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(20)
        .build_cartesian_2d(0.0..xmax, -0.5..(nb as f64 - 0.5))
        .map_err(e)?;
    c.configure_mesh()
        .disable_y_mesh()
        .disable_y_axis()
        .x_desc("particle-steps per second (median)")
        .x_label_formatter(&|v| super::plot::num(*v))
        .draw()
        .map_err(e)?;
    for (k, (name, v)) in bars.iter().enumerate() {
        let y = (nb - 1 - k) as f64;
        let color = COLORS[if name.contains("void") {
            4
        } else if name.starts_with("gas") {
            3
        } else if name.starts_with("frictionless") {
            0
        } else {
            2
        }];
        c.draw_series(std::iter::once(Rectangle::new(
            [(0.0, y - 0.35), (*v, y + 0.35)],
            color.mix(0.7).filled(),
        )))
        .map_err(e)?;
        c.draw_series(std::iter::once(Text::new(
            format!("{name}: {}", super::plot::num(*v)),
            (0.01 * xmax, y + 0.12),
            ("sans-serif", 14).into_font().color(&BLACK),
        )))
        .map_err(e)?;
    }
    root.present().map_err(e)
}

fn scaling(o: &Opts, log: &mut Log, dense: &Packing, gas: &Packing) -> Result<(), String> {
    let tiles: Vec<usize> = if o.quick {
        vec![2, 4]
    } else {
        vec![1, 2, 4, 8, 16, 32]
    };
    let reps = if o.quick { 3 } else { 7 };
    let params = samples::params(samples::coulomb(0.5, 0.1), 0.0);
    let mut t = Table::new(&[
        "scene",
        "disks",
        "steps_per_sample",
        "samples",
        "ns_per_particle_step",
        "ns_per_particle_step_fastest_sample",
        "particle_steps_per_s",
        "contacts_per_disk",
        "listed_pairs_per_disk",
        "rebuild_fraction",
        "bytes_per_disk_default_capacities",
        "bytes_per_disk_tight_capacities",
    ]);
    let mut pts: Vec<(String, usize, f64, f64, f64)> = Vec::new();
    for (name, pk, moving) in [("dense", dense, false), ("gas", gas, true)] {
        for &k in &tiles {
            let n = pk.len() * k * k;
            let mut sc = pk.scene(params, k, moving)?;
            if moving {
                let mut v = vec![Vec2::zeros(); n];
                samples::randomise(&mut v, 17 + k as u64);
                for (i, vi) in v.iter().enumerate() {
                    sc.set_motion(i, *vi, 0.0).map_err(err("gas"))?;
                }
            }
            let dt = sc.default_time_step();
            let steps = ((2.0e6 / n as f64) as u64).clamp(3, 200);
            let mut one = vec![(name.to_string(), sc)];
            let tm = time_steps(&mut one, dt, steps, reps)?[0];
            let (s, fast) = (tm.median, tm.fastest);
            let sc = &one[0].1;
            let st = sc.last_stats();
            let listed = sc.pairs().0.len();
            let caps = Capacities::for_particles(n);
            let bytes = Scene::size_bytes(&caps, &params).map_err(err("size"))? as f64 / n as f64;
            let tight = Capacities {
                pairs: listed + listed / 4 + 64,
                wall_pairs: 16,
                ..caps
            };
            let tight_b =
                Scene::size_bytes(&tight, &params).map_err(err("size"))? as f64 / n as f64;
            let ns = 1e9 * s / n as f64;
            t.push(row![
                name,
                n,
                steps,
                reps,
                ns,
                1e9 * fast / n as f64,
                n as f64 / s,
                2.0 * st.contacts as f64 / n as f64,
                listed as f64 / n as f64,
                tm.rebuild_fraction,
                bytes,
                tight_b,
            ]);
            log.line(&format!(
                "  scaling {name} {n}: {ns:.1} ns per particle-step"
            ));
            pts.push((name.to_string(), n, ns, bytes, tight_b));
        }
    }
    t.write(&o.out, "scaling.csv")?;
    log.note("## scaling (frictional mu = 0.5, contact damping 0.1, periodic; medians)");
    for (name, n, ns, b, tb) in &pts {
        log.note(&format!(
            "  {name} {n}: {ns:.1} ns per particle-step, {b:.0} bytes per disk ({tb:.0} with tight capacities)"
        ));
    }
    let mut p1 = Panel::new(
        "Cost per particle-step",
        Axis::log("disks"),
        Axis::lin("ns per particle-step (median)"),
    );
    let mut p2 = Panel::new(
        "Memory per disk (Scene::size_bytes / N)",
        Axis::log("disks"),
        Axis::lin("bytes per disk"),
    );
    for (c, name) in ["dense", "gas"].iter().enumerate() {
        let sel: Vec<&(String, usize, f64, f64, f64)> =
            pts.iter().filter(|p| p.0 == *name).collect();
        p1.series.push(Series::line(
            &format!("{name} (frictional, damped)"),
            COLORS[c],
            sel.iter().map(|p| (p.1 as f64, p.2)).collect(),
        ));
        if c == 0 {
            p2.series.push(Series::line(
                "default capacities (6 pairs per disk)",
                COLORS[c],
                sel.iter().map(|p| (p.1 as f64, p.3)).collect(),
            ));
        }
        p2.series.push(Series::line(
            &format!("{name}, capacities fitted to the pair list"),
            COLORS[c + 2],
            sel.iter().map(|p| (p.1 as f64, p.4)).collect(),
        ));
    }
    let ymax = pts.iter().map(|p| p.2).fold(0.0, f64::max) * 1.3;
    p1.y = p1.y.clone().range(0.0, ymax);
    let bmax = pts.iter().map(|p| p.3).fold(0.0, f64::max) * 1.3;
    p2.y = p2.y.clone().range(0.0, bmax);
    p1.notes.push("flat = O(N)".into());
    p1.legend_low = true;
    p2.legend_low = true;
    figure(
        &o.out.join("scaling.svg"),
        "Scaling from 10^3 to 10^6 disks",
        &[p1, p2],
        2,
        620,
        460,
    )
}

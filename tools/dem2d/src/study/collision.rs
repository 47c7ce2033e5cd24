//! Part (a): the two-disk head-on collision (contact duration and
//! restitution against the clipped spring-dashpot solution) and the energy
//! drift of a frictionless elastic gas, for every integrator and a range of
//! time steps across the critical step.

use super::plot::{figure, Axis, Marker, Panel, Series, COLORS};
use super::{err, Log, Opts, Table};
use crate::row;
use dem2d::cell::Cell;
use dem2d::contact::Frictionless;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Integrator;
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::Status;
use std::f64::consts::PI;
use std::time::Instant;

const KN: Real = 1.0e5;
const R: Real = 0.5;
/// Speed of each disk; the relative approach speed is `2 V0`.
const V0: Real = 0.1;
/// Surface gap at the start (plus the phase shift).
const GAP: Real = 0.01;

/// Fractions of the critical step swept in (a).
pub fn fractions(quick: bool) -> Vec<Real> {
    if quick {
        vec![0.05, 0.2, 0.5, 1.0, 1.2]
    } else {
        vec![
            0.01, 0.02, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7, 0.9, 1.0, 1.05, 1.2, 1.5,
        ]
    }
}

/// The clipped spring-dashpot solution for damping ratio `zeta`: the
/// restitution coefficient, the time at which the force returns to zero
/// and the duration of the overlap, in units of `1 / w`
/// (`w = sqrt(kn / m_eff)`). See tests/two_disk.rs for the derivation: the
/// force `kn delta + cn delta'` vanishes at `wd t_f = pi - atan2(2 zeta s,
/// 1 - 2 zeta^2)` (`s = sqrt(1 - zeta^2)`); the disks then separate freely,
/// so the overlap closes `cn / kn = 2 zeta / w` later.
pub fn clipped(zeta: Real) -> (Real, Real, Real) {
    if zeta == 0.0 {
        return (1.0, PI, PI);
    }
    let s = (1.0 - zeta * zeta).sqrt();
    let phase = PI - (2.0 * zeta * s).atan2(1.0 - 2.0 * zeta * zeta);
    let wt = phase / s;
    let e = ((-zeta * wt).exp() * (phase.cos() - zeta / s * phase.sin())).abs();
    (e, wt, wt + 2.0 * zeta)
}

struct Pair {
    scene: Scene<'static>,
    w: Real,
    dt: Real,
}

fn pair(integ: Integrator, zeta: Real, frac: Real, phase: Real) -> Result<Pair, String> {
    let model = ContactModel::Frictionless(Frictionless {
        kn: KN,
        damping_ratio: zeta,
    });
    let mut p = StepParams::new(model);
    p.skin = 0.05;
    p.integrator = integ;
    let mut sc = Scene::new(
        Capacities::for_particles(2),
        p,
        Cell::periodic_rect(20.0, 20.0),
    )
    .map_err(err("two-disk scene"))?;
    // The sweep measures what happens past the limit: the step's stability
    // check, which would refuse such steps, is off (as in the stability part).
    sc.set_stability_check(false);
    let m = PI * R * R;
    let w = (KN / (0.5 * m)).sqrt();
    // The critical step of this pair, as the scene computes it (the
    // damping factor included).
    let dt_c = dem2d::timestep::pair_critical_step(KN, 0.0, zeta, m, m);
    let dt = frac * dt_c;
    // Shift the first disk back by a fraction of one step's travel, so the
    // touch falls at a chosen phase within a step.
    let shift = 2.0 * V0 * dt * phase;
    let x0 = 10.0 - R - 0.5 * GAP - shift;
    let x1 = 10.0 + R + 0.5 * GAP;
    for (x, v) in [(x0, V0), (x1, -V0)] {
        sc.add_disk(&Disk {
            v: Vec2::new(v, 0.0),
            ..Disk::at_rest(Vec2::new(x, 10.0), R, 1.0)
        })
        .map_err(err("two-disk scene"))?;
    }
    Ok(Pair { scene: sc, w, dt })
}

/// One collision: (overlap duration, restitution, steps, wall seconds,
/// simulated time).
struct Outcome {
    duration: Real,
    e: Real,
    steps: u64,
    wall: f64,
    time: Real,
}

fn collide(p: &mut Pair) -> Result<Outcome, Status> {
    let sc = &mut p.scene;
    let dt = p.dt;
    let gap = |sc: &Scene| (sc.positions()[1] - sc.positions()[0]).norm() - 2.0 * R;
    let rel = |sc: &Scene| {
        let (ids, v) = (sc.ids(), sc.velocities());
        let (a, b) = if ids[0] == 0 { (0, 1) } else { (1, 0) };
        v[b].x - v[a].x
    };
    let t_c = PI / p.w;
    let cap = (((3.0 * GAP) / (2.0 * V0) + 20.0 * t_c) / dt).ceil() as u64 + 100;
    let mut g_prev = gap(sc);
    let mut t_prev = sc.time();
    let (mut start, mut end) = (None, None);
    let t0 = Instant::now();
    let mut steps = 0u64;
    while steps < cap {
        sc.step(dt)?;
        steps += 1;
        let g = gap(sc);
        let t = sc.time();
        if start.is_none() && g < 0.0 && g_prev >= 0.0 {
            start = Some(t_prev + (t - t_prev) * g_prev / (g_prev - g));
        }
        if start.is_some() && end.is_none() && g >= 0.0 && g_prev < 0.0 {
            end = Some(t_prev + (t - t_prev) * (-g_prev) / (g - g_prev));
        }
        if let Some(e) = end {
            if t > e + 3.0 * dt {
                break;
            }
        }
        g_prev = g;
        t_prev = t;
    }
    let wall = t0.elapsed().as_secs_f64();
    match (start, end) {
        (Some(a), Some(b)) => Ok(Outcome {
            duration: b - a,
            e: rel(sc) / (2.0 * V0),
            steps,
            wall,
            time: sc.time(),
        }),
        _ => Err(Status::NonFiniteState),
    }
}

/// Everything one (integrator, zeta, fraction) point measured.
#[derive(Clone, Debug)]
pub struct CollisionPoint {
    /// Integrator.
    pub integ: Integrator,
    /// Damping ratio.
    pub zeta: Real,
    /// dt / critical step.
    pub frac: Real,
    /// Steps per analytic contact duration.
    pub steps_per_contact: Real,
    /// Worst relative duration error over the phases (NaN when failed).
    pub duration_err: Real,
    /// Worst relative restitution error over the phases.
    pub e_err: Real,
    /// Relative error of the phase-averaged restitution.
    pub e_mean_err: Real,
}

/// Runs (a) and writes its CSVs and charts.
pub fn run(o: &Opts, log: &mut Log) -> Result<(), String> {
    let phases = if o.quick { 2 } else { 8 };
    let mut t = Table::new(&[
        "integrator",
        "zeta",
        "dt_fraction",
        "dt",
        "steps_per_contact_duration",
        "steps_per_time",
        "wall_s_per_time",
        "duration_expected",
        "duration_mean",
        "duration_rel_err_max",
        "restitution_expected",
        "restitution_mean",
        "restitution_rel_err_max",
        "restitution_mean_rel_err",
        "phases",
        "status",
    ]);
    let mut pts = Vec::new();
    for integ in Integrator::ALL {
        for zeta in [0.0, 0.1] {
            let (e_x, _, dur_w) = clipped(zeta);
            for &frac in &fractions(o.quick) {
                let (mut dsum, mut esum) = (0.0, 0.0);
                let (mut derr, mut eerr): (Real, Real) = (0.0, 0.0);
                let (mut wall, mut time) = (0.0, 0.0);
                let mut status = String::new();
                let mut dt = 0.0;
                let mut w = 0.0;
                for k in 0..phases {
                    let mut p = pair(integ, zeta, frac, k as Real / phases as Real)?;
                    dt = p.dt;
                    w = p.w;
                    match collide(&mut p) {
                        Ok(c) => {
                            let d_x = dur_w / p.w;
                            dsum += c.duration;
                            esum += c.e;
                            derr = derr.max(((c.duration - d_x) / d_x).abs());
                            eerr = eerr.max(((c.e - e_x) / e_x).abs());
                            wall += c.wall;
                            time += c.time;
                            let _ = c.steps;
                        }
                        Err(s) => {
                            status = s.as_str().to_string();
                            break;
                        }
                    }
                }
                let n = phases as Real;
                let ok = status.is_empty();
                let nan = Real::NAN;
                let t_c = dur_w / w;
                let e_mean = if ok { esum / n } else { nan };
                let pt = CollisionPoint {
                    integ,
                    zeta,
                    frac,
                    steps_per_contact: t_c / dt,
                    duration_err: if ok { derr } else { nan },
                    e_err: if ok { eerr } else { nan },
                    e_mean_err: ((e_mean - e_x) / e_x).abs(),
                };
                t.push(row![
                    integ.name(),
                    zeta,
                    frac,
                    dt,
                    t_c / dt,
                    1.0 / dt,
                    if ok { wall / time } else { nan },
                    t_c,
                    if ok { dsum / n } else { nan },
                    pt.duration_err,
                    e_x,
                    e_mean,
                    pt.e_err,
                    pt.e_mean_err,
                    phases as u64,
                    if ok { "ok".to_string() } else { status },
                ]);
                pts.push(pt);
            }
        }
    }
    t.write(&o.out, "collision.csv")?;
    log.line("two-disk collisions done");
    summarise_collisions(&pts, log);
    collision_chart(o, &pts)?;
    gas(o, log)
}

fn summarise_collisions(pts: &[CollisionPoint], log: &mut Log) {
    log.note("## two-disk collision (worst over phases)");
    for target in [0.01, 0.001] {
        for zeta in [0.0, 0.1] {
            for integ in Integrator::ALL {
                let mut best: Option<&CollisionPoint> = None;
                let mut sel: Vec<&CollisionPoint> = pts
                    .iter()
                    .filter(|p| p.integ == integ && p.zeta == zeta)
                    .collect();
                sel.sort_by(|a, b| a.frac.total_cmp(&b.frac));
                for p in sel {
                    if p.e_err <= target && p.duration_err <= target {
                        best = Some(p);
                    } else {
                        break;
                    }
                }
                let text = match best {
                    Some(p) => format!(
                        "dt = {} of critical ({:.1} steps per contact)",
                        p.frac, p.steps_per_contact
                    ),
                    None => "not met at any dt swept".into(),
                };
                log.note(&format!(
                    "  {:.1} % in duration and restitution, zeta {}: {}: {}",
                    100.0 * target,
                    zeta,
                    integ.name(),
                    text
                ));
            }
        }
    }
}

fn collision_chart(o: &Opts, pts: &[CollisionPoint]) -> Result<(), String> {
    let mut panels = Vec::new();
    for zeta in [0.0, 0.1] {
        for (what, get) in [
            (
                "contact duration",
                (|p: &CollisionPoint| p.duration_err) as fn(&CollisionPoint) -> Real,
            ),
            ("restitution", |p: &CollisionPoint| p.e_err),
        ] {
            let mut pan = Panel::new(
                &format!("{what} error, zeta = {zeta}"),
                Axis::log("steps per contact duration (cost)").range(0.8, 400.0),
                Axis::log("relative error (worst phase)").range(1e-8, 10.0),
            );
            for (c, integ) in Integrator::ALL.iter().enumerate() {
                let sel: Vec<&CollisionPoint> = pts
                    .iter()
                    .filter(|p| p.integ == *integ && p.zeta == zeta)
                    .collect();
                let good: Vec<(f64, f64)> = sel
                    .iter()
                    .filter(|p| p.frac <= 1.0 && get(p).is_finite())
                    .map(|p| (p.steps_per_contact, get(p).max(1e-8)))
                    .collect();
                let beyond: Vec<(f64, f64)> = sel
                    .iter()
                    .filter(|p| p.frac > 1.0 || !get(p).is_finite())
                    .map(|p| {
                        let v = get(p);
                        (p.steps_per_contact, if v.is_finite() { v } else { 10.0 })
                    })
                    .collect();
                pan.series.push(Series::line(integ.name(), COLORS[c], good));
                pan.series
                    .push(Series::points("", COLORS[c], beyond, Marker::Cross));
            }
            let (_, _, dur_w) = clipped(zeta);
            let crit = dur_w / (2.0 * dem2d::timestep::damping_factor(zeta));
            pan.vlines.push((crit, "dt = critical".into()));
            pan.hlines.push((0.01, "1 %".into()));
            pan.notes.push("crosses: dt above the critical step".into());
            pan.legend_low = true;
            panels.push(pan);
        }
    }
    figure(
        &o.out.join("collision_accuracy.svg"),
        "Two-disk head-on collision: error against cost",
        &panels,
        2,
        620,
        440,
    )
}

/// A frictionless elastic gas in a periodic box (radii 0.35-0.5, packing
/// fraction 0.5, as tests/elastic_gas.rs), `n` disks.
fn gas_scene(n: usize, integ: Integrator) -> Result<Scene<'static>, String> {
    let phi = 0.5;
    let mut rng = dem2d::protocol::SplitMix64::new(7);
    let radii: Vec<Real> = (0..n).map(|_| 0.35 + 0.15 * rng.uniform()).collect();
    let area: Real = radii.iter().map(|r| PI * r * r).sum();
    let side = (area / phi).sqrt();
    let m = (n as Real).sqrt().ceil() as usize;
    let pitch = side / m as Real;
    let room = pitch - 1.0;
    let mut p = StepParams::new(ContactModel::Frictionless(Frictionless {
        kn: KN,
        damping_ratio: 0.0,
    }));
    p.skin = 0.1;
    p.integrator = integ;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        p,
        Cell::periodic_rect(side, side),
    )
    .map_err(err("gas scene"))?;
    // As for the pair: the sweep runs past the limit with the check off.
    sc.set_stability_check(false);
    let mut v = vec![Vec2::zeros(); n];
    super::samples::randomise(&mut v, 11);
    for (k, r) in radii.iter().enumerate() {
        let (gx, gy) = ((k % m) as Real, (k / m) as Real);
        let x = Vec2::new(
            (gx + 0.5) * pitch + (rng.uniform() - 0.5) * room,
            (gy + 0.5) * pitch + (rng.uniform() - 0.5) * room,
        );
        sc.add_disk(&Disk {
            v: v[k],
            ..Disk::at_rest(x, *r, 1.0)
        })
        .map_err(err("gas scene"))?;
    }
    Ok(sc)
}

fn energy(sc: &Scene) -> Real {
    let (t, r) = sc.kinetic_energy();
    t + r + sc.elastic_energy()
}

struct GasPoint {
    integ: Integrator,
    frac: Real,
    steps_per_time: Real,
    drift: Real,
    spread: Real,
    unstable: bool,
}

fn gas(o: &Opts, log: &mut Log) -> Result<(), String> {
    let (n, t_sim) = if o.quick { (64, 2.0) } else { (256, 20.0) };
    let mut t = Table::new(&[
        "integrator",
        "dt_fraction",
        "dt",
        "steps",
        "steps_per_time",
        "wall_s_per_time",
        "simulated_time",
        "energy_drift",
        "energy_spread",
        "contact_steps",
        "status",
    ]);
    let mut pts = Vec::new();
    for integ in Integrator::ALL {
        for &frac in &fractions(o.quick) {
            let mut sc = gas_scene(n, integ)?;
            let dt = frac * sc.critical_time_step();
            let steps = (t_sim / dt).ceil() as u64;
            sc.compute_forces().map_err(err("gas"))?;
            let e0 = energy(&sc);
            let every = (steps / 2000).max(1);
            let (mut lo, mut hi) = (e0, e0);
            let mut contacts = 0u64;
            let mut status = "ok".to_string();
            let t0 = Instant::now();
            let mut done = 0u64;
            for k in 0..steps {
                match sc.step(dt) {
                    Ok(st) => contacts += st.contacts as u64,
                    Err(s) => {
                        status = s.as_str().to_string();
                        break;
                    }
                }
                done += 1;
                if k % every == 0 {
                    let e = energy(&sc);
                    lo = lo.min(e);
                    hi = hi.max(e);
                    if !(e.is_finite() && e < 2.0 * e0) {
                        status = "energy doubled".into();
                        break;
                    }
                }
            }
            let wall = t0.elapsed().as_secs_f64();
            let e1 = energy(&sc);
            let drift = (e1 - e0) / e0;
            let spread = (hi - lo) / e0;
            let unstable = status != "ok";
            t.push(row![
                integ.name(),
                frac,
                dt,
                done,
                1.0 / dt,
                wall / (done as Real * dt),
                done as Real * dt,
                drift,
                spread,
                contacts,
                status,
            ]);
            pts.push(GasPoint {
                integ,
                frac,
                steps_per_time: 1.0 / dt,
                drift,
                spread,
                unstable,
            });
        }
    }
    t.write(&o.out, "gas_energy.csv")?;
    log.note(&format!(
        "## elastic gas: {n} frictionless disks, simulated time {t_sim}"
    ));
    for integ in Integrator::ALL {
        let mut best = None;
        for p in pts.iter().filter(|p| p.integ == integ) {
            if !p.unstable && p.drift.abs() < 0.01 && p.spread < 0.02 {
                best = Some(p.frac);
            } else {
                break;
            }
        }
        log.note(&format!(
            "  {}: energy drift under 1 % up to dt = {} of critical",
            integ.name(),
            best.map(|f| f.to_string()).unwrap_or_else(|| "none".into())
        ));
    }
    let mut pan = Panel::new(
        "Elastic gas: |energy drift| over a fixed simulated time",
        Axis::log("steps per unit simulated time (cost)"),
        Axis::log("|E(T) - E(0)| / E(0)").range(1e-9, 10.0),
    );
    for (c, integ) in Integrator::ALL.iter().enumerate() {
        let sel: Vec<&GasPoint> = pts.iter().filter(|p| p.integ == *integ).collect();
        pan.series.push(Series::line(
            integ.name(),
            COLORS[c],
            sel.iter()
                .filter(|p| !p.unstable)
                .map(|p| (p.steps_per_time, p.drift.abs().max(1e-9)))
                .collect(),
        ));
        pan.series.push(Series::points(
            "",
            COLORS[c],
            sel.iter()
                .filter(|p| p.unstable)
                .map(|p| (p.steps_per_time, 10.0))
                .collect(),
            Marker::Cross,
        ));
    }
    if let Some(p) = pts.iter().find(|p| p.frac == 1.0) {
        pan.vlines.push((p.steps_per_time, "dt = critical".into()));
    }
    pan.notes
        .push("crosses: the energy doubled or a step was refused".into());
    pan.legend_low = true;
    figure(
        &o.out.join("gas_energy_drift.svg"),
        &format!("Frictionless elastic gas, {n} disks, packing fraction 0.5"),
        &[pan],
        1,
        800,
        520,
    )?;
    log.line("elastic gas done");
    Ok(())
}

//! Part (c): the deviation of a quasi-static biaxial stress-strain curve
//! from a converged reference, against its cost, for the settings that
//! trade speed for accuracy: the time step (per integrator), the
//! equilibrium tolerance, the strain increment and the local damping.
//!
//! Every run starts from the same bits: a frictionless-compacted periodic
//! packing at `p0 / kn = 1e-4`, in equilibrium to an unbalanced ratio of
//! 1e-5, rebuilt with friction (`mu = 0.5`, `kt = kn`, zero tangential
//! history, so it is still in exact equilibrium), then compressed
//! vertically in increments at constant lateral stress with
//! [`dem2d::protocol::BiaxialRun`] to the same final strain (0.04 %: with
//! `p0 / kn = 1e-4` the deviator peaks near 0.03 %). Each increment is
//! applied over 20 steps and relaxed until the unbalanced-force ratio is
//! below the tolerance and the lateral stress within 0.1 % of p0, for at
//! most 20 000 steps (an increment that hits the cap is counted). The
//! lateral servo's per-step gain and cap are scaled with `dt` (see
//! [`servo`]).

use super::plot::{figure, Axis, Marker, Panel, Series, COLORS};
use super::samples::{self, Packing};
use super::{pareto, Log, Opts, Table};
use crate::row;
use dem2d::geom::Real;
use dem2d::integrate::Integrator;
use dem2d::protocol::{Biaxial, BiaxialRun, Equilibrium, Servo};
use std::time::Instant;

/// One setting of the quasi-static program.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Setting {
    integ: Integrator,
    dt_fraction: Real,
    tolerance: Real,
    increment: Real,
    local: Real,
}

/// What one run produced.
#[derive(Clone, Debug)]
struct Curve {
    /// `(vertical strain, q / p0, volumetric strain)`, from the start
    /// state's (0, q0, 0).
    pts: Vec<(Real, Real, Real)>,
    steps: u64,
    wall: f64,
    unconverged: u64,
    failed: Option<String>,
}

const STRESS_TOLERANCE: Real = 1e-3;
const MAX_RELAX: u64 = 20_000;
const ZETA: Real = 0.1;

/// The lateral servo at a time step of `dt_fraction` of the critical step.
/// Its gain and its strain cap act per step, so a smaller step makes the
/// protocol's default servo faster in time, and at `dt = 0.05` it then
/// keeps the packing from settling. Below `dt = 0.1` both are scaled down
/// with the step, so that the servo's rate per unit time is the default's
/// at `dt = 0.1` (gain 0.3, 1e-6 per step); from 0.1 up the defaults are
/// used as they are (a larger per-step gain does not settle either).
fn servo(dt_fraction: Real) -> Servo {
    let d = Servo::default();
    let scale = (dt_fraction / 0.1).min(1.0);
    Servo {
        gain: d.gain * scale,
        max_strain_per_step: d.max_strain_per_step * scale,
    }
}

fn run_one(pk: &Packing, s: &Setting, final_strain: Real) -> Result<Curve, String> {
    let mut p = samples::params(samples::coulomb(0.5, ZETA), s.local);
    p.integrator = s.integ;
    let mut sc = pk.scene(p, 1, false)?;
    // The dt sweep runs up to and past the packing's limit to show what
    // happens there (runs that do not settle, then blow up): the step's
    // stability check, which would refuse those steps, is off.
    sc.set_stability_check(false);
    sc.compute_forces().map_err(super::err("biaxial sample"))?;
    let dt = s.dt_fraction * sc.critical_time_step();
    let program = Biaxial {
        increment: s.increment,
        apply_steps: 20,
        servo: servo(s.dt_fraction),
        equilibrium: Equilibrium {
            unbalanced_ratio: s.tolerance,
            stress_tolerance: STRESS_TOLERANCE,
            min_steps: 20,
            max_steps: MAX_RELAX,
        },
    };
    let mut run = BiaxialRun::start(&sc, program).map_err(super::err("biaxial start"))?;
    let s0 = sc.stress(false);
    let q0 = (s0[(0, 0)] - s0[(1, 1)]) / run.p0;
    let total = (final_strain / s.increment).round() as u64;
    let mut c = Curve {
        pts: vec![(0.0, q0, 0.0)],
        steps: 0,
        wall: 0.0,
        unconverged: 0,
        failed: None,
    };
    let t0 = Instant::now();
    for _ in 0..total {
        let before = sc.steps();
        match run.increment(&mut sc, dt) {
            Ok(r) => {
                c.steps += r.steps;
                if !r.converged {
                    c.unconverged += 1;
                }
                let q = (r.stress[(0, 0)] - r.stress[(1, 1)]) / run.p0;
                c.pts.push((r.strain_vertical, q, r.strain_volumetric));
            }
            Err(e) => {
                c.steps += sc.steps() - before;
                c.failed = Some(e.as_str().to_string());
                break;
            }
        }
    }
    c.wall = t0.elapsed().as_secs_f64();
    Ok(c)
}

/// Linear interpolation of `q` at strain `e` on a curve (None outside it).
fn interp(pts: &[(Real, Real, Real)], e: Real) -> Option<Real> {
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        if e >= a.0 - 1e-15 && e <= b.0 + 1e-15 {
            let t = if b.0 > a.0 {
                (e - a.0) / (b.0 - a.0)
            } else {
                0.0
            };
            return Some(a.1 + t * (b.1 - a.1));
        }
    }
    None
}

/// `(rms deviation / reference peak, |peak error| / reference peak)`.
fn deviation(c: &Curve, reference: &Curve) -> (Real, Real) {
    if c.failed.is_some() {
        return (Real::NAN, Real::NAN);
    }
    let peak_r = reference.pts.iter().map(|p| p.1).fold(0.0, Real::max);
    let peak = c.pts.iter().map(|p| p.1).fold(0.0, Real::max);
    let mut sum = 0.0;
    let mut n = 0;
    for p in &reference.pts[1..] {
        match interp(&c.pts, p.0) {
            Some(q) => {
                sum += (q - p.1) * (q - p.1);
                n += 1;
            }
            None => return (Real::NAN, Real::NAN),
        }
    }
    (
        (sum / n.max(1) as Real).sqrt() / peak_r,
        (peak - peak_r).abs() / peak_r,
    )
}

struct Row {
    sweep: String,
    s: Setting,
    c: Curve,
    rms: Real,
    peak: Real,
}

fn label(sweep: &str, s: &Setting) -> String {
    match sweep {
        "tolerance" => format!("tolerance {}", s.tolerance),
        "increment" => format!("increment {}", s.increment),
        "local_damping" => format!("local damping {}", s.local),
        "reference" | "reference_check" => sweep.replace('_', " "),
        _ => format!("{} dt {}", s.integ.name(), s.dt_fraction),
    }
}

/// Runs (c) and writes its CSVs and charts.
pub fn run(o: &Opts, log: &mut Log) -> Result<(), String> {
    let (n, final_strain) = if o.quick { (60, 1e-4) } else { (200, 4e-4) };
    let t0 = Instant::now();
    let pk = samples::dense(n, 1, 1e-4, 1e-5)?;
    log.line(&format!(
        "quasi-static sample: {} disks, packing fraction {:.4} ({:.1} s)",
        pk.len(),
        pk.fraction(),
        t0.elapsed().as_secs_f64()
    ));
    let base = Setting {
        integ: Integrator::VelocityVerlet,
        dt_fraction: 0.1,
        tolerance: 1e-3,
        increment: 1e-5,
        local: 0.7,
    };
    let reference = Setting {
        dt_fraction: 0.05,
        tolerance: if o.quick { 3e-4 } else { 3e-5 },
        increment: if o.quick { 5e-6 } else { 2.5e-6 },
        ..base
    };
    let mut plan: Vec<(String, Setting)> = vec![
        ("reference".into(), reference),
        (
            "reference_check".into(),
            Setting {
                integ: Integrator::SymplecticEuler,
                ..reference
            },
        ),
    ];
    let integs: Vec<Integrator> = if o.quick {
        vec![Integrator::VelocityVerlet]
    } else {
        Integrator::ALL.to_vec()
    };
    let pick = |quick: &[Real], full: &[Real]| -> Vec<Real> {
        if o.quick {
            quick.to_vec()
        } else {
            full.to_vec()
        }
    };
    let fracs = pick(
        &[0.1, 0.5, 1.2],
        &[0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 0.85, 1.0, 1.2],
    );
    let tols = pick(&[1e-2, 1e-3], &[1e-2, 3e-3, 1e-3, 3e-4, 1e-4]);
    let incs = pick(&[1e-5, 2e-5], &[2.5e-6, 5e-6, 1e-5, 2e-5, 4e-5, 1e-4]);
    let damps = pick(&[0.3, 0.7], &[0.1, 0.3, 0.5, 0.7, 0.9]);
    for integ in &integs {
        for &f in &fracs {
            plan.push((
                format!("dt_{}", integ.name()),
                Setting {
                    integ: *integ,
                    dt_fraction: f,
                    ..base
                },
            ));
        }
    }
    for &t in &tols {
        plan.push((
            "tolerance".into(),
            Setting {
                tolerance: t,
                ..base
            },
        ));
    }
    for &i in &incs {
        plan.push((
            "increment".into(),
            Setting {
                increment: i,
                ..base
            },
        ));
    }
    for &d in &damps {
        plan.push(("local_damping".into(), Setting { local: d, ..base }));
    }
    // Run each distinct setting once.
    let mut done: Vec<(Setting, Curve)> = Vec::new();
    for (k, (sweep, s)) in plan.iter().enumerate() {
        if done.iter().any(|(d, _)| d == s) {
            continue;
        }
        let c = run_one(&pk, s, final_strain)?;
        log.line(&format!(
            "  quasi-static {}/{}: {} -> {} steps, {:.1} s{}",
            k + 1,
            plan.len(),
            label(sweep, s),
            c.steps,
            c.wall,
            c.failed
                .as_ref()
                .map(|f| format!(" (failed: {f})"))
                .unwrap_or_default()
        ));
        done.push((*s, c));
    }
    let curve_of = |s: &Setting| done.iter().find(|(d, _)| d == s).map(|x| x.1.clone());
    let ref_curve = curve_of(&reference).expect("reference ran");
    if ref_curve.failed.is_some() {
        return Err("the quasi-static reference run failed".into());
    }
    let rows: Vec<Row> = plan
        .iter()
        .map(|(sweep, s)| {
            let c = curve_of(s).expect("ran");
            let (rms, peak) = deviation(&c, &ref_curve);
            Row {
                sweep: sweep.clone(),
                s: *s,
                c,
                rms,
                peak,
            }
        })
        .collect();
    let peak_ref = ref_curve.pts.iter().map(|p| p.1).fold(0.0, Real::max);
    let mut t = Table::new(&[
        "sweep",
        "integrator",
        "dt_fraction",
        "unbalanced_tolerance",
        "strain_increment",
        "local_damping",
        "increments",
        "total_steps",
        "particle_steps",
        "wall_s",
        "rms_deviation_over_peak",
        "peak_rel_err",
        "peak_q_over_p0",
        "reference_peak_q_over_p0",
        "unconverged_increments",
        "status",
    ]);
    for r in &rows {
        let peak = r.c.pts.iter().map(|p| p.1).fold(0.0, Real::max);
        t.push(row![
            r.sweep.clone(),
            r.s.integ.name(),
            r.s.dt_fraction,
            r.s.tolerance,
            r.s.increment,
            r.s.local,
            (r.c.pts.len() - 1) as u64,
            r.c.steps,
            r.c.steps * pk.len() as u64,
            r.c.wall,
            r.rms,
            r.peak,
            peak,
            peak_ref,
            r.c.unconverged,
            r.c.failed.clone().unwrap_or_else(|| "ok".into()),
        ]);
    }
    t.write(&o.out, "quasistatic.csv")?;
    let mut ct = Table::new(&[
        "sweep",
        "setting",
        "strain_vertical",
        "q_over_p0",
        "strain_volumetric",
    ]);
    for r in &rows {
        for p in &r.c.pts {
            ct.push(row![r.sweep.clone(), label(&r.sweep, &r.s), p.0, p.1, p.2]);
        }
    }
    ct.write(&o.out, "quasistatic_curves.csv")?;
    summarise(&rows, &ref_curve, pk.len(), final_strain, log);
    charts(o, &rows, &ref_curve)
}

fn summarise(rows: &[Row], reference: &Curve, n: usize, strain: Real, log: &mut Log) {
    let peak_ref = reference.pts.iter().map(|p| p.1).fold(0.0, Real::max);
    log.note(&format!(
        "## quasi-static biaxial: {n} disks to {:.2} % strain; reference {} steps, peak q/p0 {:.4}",
        100.0 * strain,
        reference.steps,
        peak_ref
    ));
    if let Some(r) = rows.iter().find(|r| r.sweep == "reference_check") {
        log.note(&format!(
            "  reference check (symplectic Euler, same settings): rms {:.2e}, peak {:.2e}",
            r.rms, r.peak
        ));
    }
    let cands: Vec<&Row> = rows
        .iter()
        .filter(|r| !r.sweep.starts_with("reference"))
        .collect();
    for (what, get) in [
        ("rms curve deviation", (|r: &Row| r.rms) as fn(&Row) -> Real),
        ("peak stress error", |r: &Row| r.peak),
    ] {
        for target in [0.01, 0.03] {
            let best = cands
                .iter()
                .filter(|r| get(r) <= target)
                .min_by_key(|r| r.c.steps);
            match best {
                Some(r) => log.note(&format!(
                    "  cheapest setting with {what} <= {:.0} %: {} ({} steps, {:.3} of the reference's; error {:.2e})",
                    100.0 * target,
                    label(&r.sweep, &r.s),
                    r.c.steps,
                    r.c.steps as Real / reference.steps as Real,
                    get(r)
                )),
                None => log.note(&format!(
                    "  no setting swept reaches {what} <= {:.0} %",
                    100.0 * target
                )),
            }
        }
    }
    for r in cands.iter().filter(|r| r.c.failed.is_some()) {
        log.note(&format!(
            "  unstable: {} ({})",
            label(&r.sweep, &r.s),
            r.c.failed.as_deref().unwrap_or("")
        ));
    }
}

fn charts(o: &Opts, rows: &[Row], reference: &Curve) -> Result<(), String> {
    let sweeps: Vec<String> = {
        let mut v: Vec<String> = Vec::new();
        for r in rows {
            if !r.sweep.starts_with("reference") && !v.contains(&r.sweep) {
                v.push(r.sweep.clone());
            }
        }
        v
    };
    let mut panels = Vec::new();
    for (what, get) in [
        (
            "rms deviation of q/p0 / reference peak",
            (|r: &Row| r.rms) as fn(&Row) -> Real,
        ),
        ("|peak q - reference peak| / reference peak", |r: &Row| {
            r.peak
        }),
    ] {
        let mut p = Panel::new(
            &format!("Quasi-static curve: {what}"),
            Axis::log("total steps of the loading (cost)"),
            Axis::log(what).range(1e-4, 3.0),
        );
        for (k, sw) in sweeps.iter().enumerate() {
            let mut sel: Vec<&Row> = rows.iter().filter(|r| &r.sweep == sw).collect();
            sel.sort_by_key(|r| r.c.steps);
            p.series.push(Series::points(
                &sw.replace('_', " "),
                COLORS[k % COLORS.len()],
                sel.iter()
                    .filter(|r| get(r).is_finite() && r.c.unconverged == 0)
                    .map(|r| (r.c.steps as f64, get(r).max(1e-4)))
                    .collect(),
                Marker::Dot,
            ));
            p.series.push(Series::points(
                "",
                COLORS[k % COLORS.len()],
                sel.iter()
                    .filter(|r| get(r).is_finite() && r.c.unconverged > 0)
                    .map(|r| (r.c.steps as f64, get(r).max(1e-4)))
                    .collect(),
                Marker::Ring,
            ));
            p.series.push(Series::points(
                "",
                COLORS[k % COLORS.len()],
                sel.iter()
                    .filter(|r| !get(r).is_finite())
                    .map(|r| (r.c.steps.max(1) as f64, 3.0))
                    .collect(),
                Marker::Cross,
            ));
        }
        let cands: Vec<&Row> = rows
            .iter()
            .filter(|r| !r.sweep.starts_with("reference"))
            .collect();
        let pts: Vec<(f64, f64)> = cands.iter().map(|r| (r.c.steps as f64, get(r))).collect();
        let front: Vec<(f64, f64)> = pareto(&pts)
            .into_iter()
            .map(|k| (pts[k].0, pts[k].1.max(1e-4)))
            .collect();
        p.series.push(Series {
            name: "Pareto front".into(),
            color: plotters::style::RGBColor(0, 0, 0),
            pts: front,
            line: true,
            marker: Marker::None,
        });
        p.series.push(Series::points(
            "reference (error 0, drawn at the axis)",
            plotters::style::RGBColor(0, 0, 0),
            vec![(reference.steps as f64, 1e-4)],
            Marker::Dot,
        ));
        p.hlines.push((0.01, "1 %".into()));
        p.notes.push("crosses (top): unstable runs".into());
        p.notes
            .push("rings: some increments hit the 20 000-step relaxation cap".into());
        p.legend_low = true;
        p.legend_left = true;
        panels.push(p);
    }
    figure(
        &o.out.join("quasistatic_pareto.svg"),
        "Quasi-static biaxial compression: error against cost",
        &panels,
        2,
        680,
        520,
    )?;
    let mut p = Panel::new(
        "Deviator stress against vertical strain",
        Axis::lin("vertical strain -e22 (%)"),
        Axis::lin("(sigma11 - sigma22) / p0"),
    );
    let mut show: Vec<&Row> = Vec::new();
    for sw in ["reference", "tolerance", "increment", "local_damping"] {
        let mut sel: Vec<&Row> = rows
            .iter()
            .filter(|r| r.sweep == sw && r.c.failed.is_none() && r.c.unconverged == 0)
            .collect();
        sel.sort_by(|a, b| a.rms.total_cmp(&b.rms));
        if let Some(r) = sel.last() {
            show.push(r);
        }
    }
    if let Some(r) = rows
        .iter()
        .filter(|r| r.sweep.starts_with("dt_") && r.c.failed.is_none() && r.c.unconverged == 0)
        .max_by(|a, b| a.s.dt_fraction.total_cmp(&b.s.dt_fraction))
    {
        show.push(r);
    }
    for (k, r) in show.iter().enumerate() {
        let name = if r.sweep == "reference" {
            "reference".to_string()
        } else {
            format!("{} (worst settled run of its sweep)", label(&r.sweep, &r.s))
        };
        let color = if k == 0 {
            plotters::style::RGBColor(0, 0, 0)
        } else {
            COLORS[k % COLORS.len()]
        };
        let mut s = Series::line(
            &name,
            color,
            r.c.pts.iter().map(|q| (100.0 * q.0, q.1)).collect(),
        );
        s.marker = Marker::None;
        p.series.push(s);
    }
    p.legend_low = true;
    figure(
        &o.out.join("quasistatic_curves.svg"),
        "Quasi-static curves: the reference and the worst settled run of each sweep",
        &[p],
        1,
        900,
        560,
    )
}

//! Part (b): stability boundaries measured by bisection on `dt`, against
//! their exact values.
//!
//! * The wall-squeezed oscillator (one disk preloaded between two walls,
//!   as tests/stability.rs): a linear oscillator of `w = sqrt(2 kn / m)`
//!   while both contacts stay closed; velocity Verlet and symplectic Euler
//!   are stable for `w dt < 2`. Forward Euler multiplies the energy by
//!   `1 + (w dt)^2` every step, at every `dt`: its measured growth per step
//!   is compared with that formula.
//! * A small jammed frictionless packing released with tiny random
//!   velocities (~1e-4, displacement amplitudes ~1e-7 against overlaps ~1e-3, so no contact opens or forms and the
//!   motion is the linearised one). Its limit is `2 / omega_max`, with
//!   `omega_max^2` the largest eigenvalue of `M^-1/2 K M^-1/2` from a power
//!   iteration on the touching contacts' stiffness: the normal springs
//!   `kn n n^T` plus the geometric term `-(f / d) (I - n n^T)` of each
//!   compressed contact (the normal rotates as the disks move sideways).
//!   The limit without the geometric term is reported beside it.

use super::plot::{figure, Axis, Marker, Panel, Series, COLORS};
use super::samples::{self, Packing};
use super::{err, Log, Opts, Table};
use crate::row;
use dem2d::cell::Cell;
use dem2d::contact::Frictionless;
use dem2d::geom::{shift_vec, Real, Vec2};
use dem2d::integrate::Integrator;
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::wall::Wall;

const KN_OSC: Real = 1.0e4;
const R: Real = 0.5;
const PRELOAD: Real = 0.2;

/// One trial run of a bisection.
#[derive(Clone, Copy, Debug)]
struct Trial {
    /// dt over the theoretical limit.
    frac: Real,
    stable: bool,
    /// Largest energy ratio seen (perturbation energy over its start).
    ratio: Real,
    /// Whether the step's stability check refuses `dt` at the start (the
    /// trial itself runs with the check off, to measure the dynamics).
    detected: bool,
}

/// Bisection on `frac` between a stable `lo` and an unstable `hi`
/// (widened if they are not); returns the boundary and every trial.
fn bisect<F>(
    mut lo: Real,
    mut hi: Real,
    iters: usize,
    mut trial: F,
) -> Result<(Real, Vec<Trial>), String>
where
    F: FnMut(Real) -> Result<Trial, String>,
{
    let mut trials = Vec::new();
    for _ in 0..8 {
        let t = trial(lo)?;
        trials.push(t);
        if t.stable {
            break;
        }
        lo *= 0.8;
    }
    for _ in 0..8 {
        let t = trial(hi)?;
        trials.push(t);
        if !t.stable {
            break;
        }
        hi *= 1.25;
    }
    for _ in 0..iters {
        let mid = 0.5 * (lo + hi);
        let t = trial(mid)?;
        trials.push(t);
        if t.stable {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok((0.5 * (lo + hi), trials))
}

fn oscillator(integ: Integrator, x0: Real) -> Result<(Scene<'static>, Real), String> {
    let mut p = StepParams::new(ContactModel::Frictionless(Frictionless {
        kn: KN_OSC,
        damping_ratio: 0.0,
    }));
    // Near the critical step the disk swings across its gap in one step;
    // the skin covers such steps (a step beyond it is refused).
    p.skin = 0.3;
    p.integrator = integ;
    // The overlap limit (0.7 r = 0.35) is reached before a contact can open
    // (the preload is 0.2 and the other side then overlaps 0.35 + 0.15):
    // a growing oscillation is caught by the limit while still linear.
    p.max_overlap_fraction = 0.7;
    let mut sc = Scene::new(
        Capacities::for_particles(1),
        p,
        Cell::open_box(-2.0, -2.0, 2.0, 2.0),
    )
    .map_err(err("oscillator"))?;
    for (x, n) in [(-(R - PRELOAD), 1.0), (R - PRELOAD, -1.0)] {
        sc.add_wall(Wall::new(Vec2::new(x, 0.0), Vec2::new(n, 0.0)).map_err(err("wall"))?)
            .map_err(err("wall"))?;
    }
    sc.add_disk(&Disk::at_rest(Vec2::new(x0, 0.0), R, 1.0))
        .map_err(err("oscillator"))?;
    let m = std::f64::consts::PI * R * R;
    Ok((sc, (2.0 * KN_OSC / m).sqrt()))
}

fn osc_energy(sc: &Scene) -> Real {
    let (t, r) = sc.kinetic_energy();
    t + r + sc.elastic_energy() - KN_OSC * PRELOAD * PRELOAD
}

fn osc_trial(integ: Integrator, frac: Real, steps: u64) -> Result<Trial, String> {
    let (mut sc, w) = oscillator(integ, 1e-5)?;
    let dt = frac * 2.0 / w;
    sc.compute_forces().map_err(err("oscillator"))?;
    let detected = dt > sc.packing_stability_limit().map_err(err("oscillator"))?;
    sc.set_stability_check(false);
    let e0 = osc_energy(&sc);
    let mut ratio: Real = 1.0;
    for _ in 0..steps {
        if sc.step(dt).is_err() {
            return Ok(Trial {
                frac,
                stable: false,
                ratio,
                detected,
            });
        }
        ratio = ratio.max(osc_energy(&sc) / e0);
    }
    Ok(Trial {
        frac,
        stable: true,
        ratio,
        detected,
    })
}

/// The stiffness of a packing's touching contacts: `(i, j, n, f / d)`
/// with the unit normal from `i` to `j`'s image.
struct Stiffness {
    contacts: Vec<(usize, usize, Vec2, Real)>,
    inv_mass: Vec<Real>,
}

impl Stiffness {
    fn of(sc: &Scene) -> Stiffness {
        let h = sc.cell().h;
        let (pairs, shifts) = sc.pairs();
        let x = sc.positions();
        let r = sc.radii();
        let mut contacts = Vec::new();
        for (p, s) in pairs.iter().zip(shifts) {
            let (i, j) = (p[0] as usize, p[1] as usize);
            let b = x[j] + shift_vec(&h, *s) - x[i];
            let d = b.norm();
            let delta = r[i] + r[j] - d;
            if delta > 0.0 {
                contacts.push((i, j, b / d, samples::KN * delta / d));
            }
        }
        Stiffness {
            contacts,
            inv_mass: sc.inverse_masses().to_vec(),
        }
    }

    /// `y = M^-1/2 K M^-1/2 x` for 2 dofs per particle.
    fn apply(&self, x: &[Vec2], y: &mut [Vec2], geometric: bool) {
        y.iter_mut().for_each(|v| *v = Vec2::zeros());
        let s: Vec<Real> = self.inv_mass.iter().map(|m| m.sqrt()).collect();
        for &(i, j, n, f_over_d) in &self.contacts {
            let rel = x[j] * s[j] - x[i] * s[i];
            let un = n.dot(&rel);
            let mut f = n * (samples::KN * un);
            if geometric {
                f -= (rel - n * un) * f_over_d;
            }
            y[j] += f * s[j];
            y[i] -= f * s[i];
        }
    }

    /// The largest eigenvalue by power iteration (Rayleigh quotient).
    fn omega_max_squared(&self, geometric: bool, max_iter: usize) -> (Real, usize) {
        let n = self.inv_mass.len();
        let mut rng = dem2d::protocol::SplitMix64::new(99);
        let mut x: Vec<Vec2> = (0..n)
            .map(|_| Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5))
            .collect();
        let mut y = vec![Vec2::zeros(); n];
        let norm = |v: &[Vec2]| v.iter().map(|a| a.norm_squared()).sum::<Real>().sqrt();
        let mut lambda = 0.0;
        let mut stable_for = 0;
        for it in 0..max_iter {
            let nx = norm(&x);
            x.iter_mut().for_each(|v| *v /= nx);
            self.apply(&x, &mut y, geometric);
            let l: Real = x.iter().zip(&y).map(|(a, b)| a.dot(b)).sum();
            if ((l - lambda) / l).abs() < 1e-14 {
                stable_for += 1;
                if stable_for > 50 {
                    return (l, it);
                }
            } else {
                stable_for = 0;
            }
            lambda = l;
            std::mem::swap(&mut x, &mut y);
        }
        (lambda, max_iter)
    }
}

fn packing_params(integ: Integrator) -> StepParams {
    let mut p = samples::params(samples::frictionless(0.0), 0.0);
    p.integrator = integ;
    p
}

fn packing_trial(
    pk: &Packing,
    integ: Integrator,
    dt_theory: Real,
    frac: Real,
    steps: u64,
) -> Result<Trial, String> {
    let mut sc = pk.scene(packing_params(integ), 1, true)?;
    sc.compute_forces().map_err(err("packing"))?;
    let dt = frac * dt_theory;
    let detected = dt > sc.packing_stability_limit().map_err(err("packing"))?;
    sc.set_stability_check(false);
    let u0 = sc.elastic_energy();
    let (t0, r0) = sc.kinetic_energy();
    let k0 = t0 + r0;
    let mut ratio: Real = 1.0;
    for k in 0..steps {
        if sc.step(dt).is_err() {
            return Ok(Trial {
                frac,
                stable: false,
                ratio,
                detected,
            });
        }
        if k % 10 == 0 {
            let (t, r) = sc.kinetic_energy();
            let e = (t + r + sc.elastic_energy() - u0) / k0;
            ratio = ratio.max(e);
            if e.is_nan() || e >= 1e4 {
                return Ok(Trial {
                    frac,
                    stable: false,
                    ratio,
                    detected,
                });
            }
        }
    }
    Ok(Trial {
        frac,
        stable: true,
        ratio,
        detected,
    })
}

/// Measured stability ratios, for the summary and the test.
pub struct Boundaries {
    /// `(system, integrator, measured, theory)`.
    pub rows: Vec<(String, String, Real, Real)>,
}

/// Runs (b) and writes its CSVs and chart.
pub fn run(o: &Opts, log: &mut Log) -> Result<(), String> {
    let (osc_steps, iters) = if o.quick { (5_000, 20) } else { (20_000, 30) };
    let mut b = Boundaries { rows: Vec::new() };
    let mut trials_t = Table::new(&[
        "system",
        "integrator",
        "dt_over_theory",
        "stable",
        "max_energy_ratio",
        "detected",
    ]);
    let mut all_trials: Vec<(String, Vec<Trial>)> = Vec::new();
    // 1. The oscillator.
    for integ in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        let (lim, tr) = bisect(0.9, 1.1, iters, |f| osc_trial(integ, f, osc_steps))?;
        for t in &tr {
            trials_t.push(row![
                "oscillator",
                integ.name(),
                t.frac,
                t.stable,
                t.ratio,
                t.detected
            ]);
        }
        b.rows
            .push(("oscillator".into(), integ.name().into(), 2.0 * lim, 2.0));
        all_trials.push((format!("oscillator, {}", integ.name()), tr));
    }
    // 2. Forward Euler's growth.
    let mut fe = Table::new(&[
        "w_dt",
        "steps",
        "growth_per_step_measured",
        "growth_per_step_theory",
        "rate_ratio",
    ]);
    let mut fe_pts = Vec::new();
    let fe_fracs: &[Real] = if o.quick {
        &[0.01, 0.1, 0.5, 1.0]
    } else {
        &[0.001, 0.003, 0.01, 0.03, 0.1, 0.2, 0.5, 0.75, 1.0, 1.5]
    };
    for &f in fe_fracs {
        let (mut sc, w) = oscillator(Integrator::ForwardEuler, 0.005)?;
        let wdt = 2.0 * f;
        let dt = wdt / w;
        let g = 1.0 + wdt * wdt;
        // One period, or fewer steps when the energy would outgrow the
        // linear range (the overlap limit allows ~900x).
        let n = ((2.0 * std::f64::consts::PI / wdt).ceil() as u64)
            .min((200f64.ln() / g.ln()).floor().max(1.0) as u64);
        sc.compute_forces().map_err(err("oscillator"))?;
        let e0 = osc_energy(&sc);
        for _ in 0..n {
            sc.step(dt).map_err(err("forward Euler oscillator"))?;
        }
        let measured = (osc_energy(&sc) / e0).powf(1.0 / n as Real);
        let ratio = measured.ln() / g.ln();
        fe.push(row![wdt, n, measured, g, ratio]);
        fe_pts.push((wdt, measured - 1.0, ratio));
    }
    fe.write(&o.out, "stability_forward_euler.csv")?;
    log.line("oscillator done");
    // 3. The dense frictionless packing.
    let (n, steps, p_over_kn) = if o.quick {
        (60, 2_000, 1e-3)
    } else {
        (150, 5_000, 1e-3)
    };
    let mut pk = samples::dense(n, 5, p_over_kn, 1e-5)?;
    samples::randomise(&mut pk.v, 3);
    pk.v.iter_mut().for_each(|v| *v *= 1e-4);
    let mut sc = pk.scene(packing_params(Integrator::VelocityVerlet), 1, true)?;
    sc.compute_forces().map_err(err("packing"))?;
    let stiff = Stiffness::of(&sc);
    let (w2, it) = stiff.omega_max_squared(true, 400_000);
    let (w2_n, _) = stiff.omega_max_squared(false, 400_000);
    let dt_theory = 2.0 / w2.sqrt();
    let dt_normal = 2.0 / w2_n.sqrt();
    let mut rows = vec![0.0; 3 * sc.len()];
    let dt_gersh = sc.packing_critical_step(&mut rows);
    let dt_lanczos = sc.packing_stability_limit().map_err(err("packing"))?;
    let dt_pair = sc.critical_time_step();
    let z = 2.0 * stiff.contacts.len() as Real / sc.len() as Real;
    let mut pack = Table::new(&[
        "integrator",
        "disks",
        "contacts",
        "coordination",
        "dt_measured",
        "dt_theory_2_over_omega_max",
        "ratio_measured_over_theory",
        "dt_theory_normal_springs_only",
        "dt_gershgorin",
        "dt_lanczos",
        "dt_pair",
        "power_iterations",
    ]);
    for integ in [Integrator::VelocityVerlet, Integrator::SymplecticEuler] {
        let (lim, tr) = bisect(0.8, 1.2, if o.quick { 12 } else { 16 }, |f| {
            packing_trial(&pk, integ, dt_theory, f, steps)
        })?;
        for t in &tr {
            trials_t.push(row![
                "packing",
                integ.name(),
                t.frac,
                t.stable,
                t.ratio,
                t.detected
            ]);
        }
        pack.push(row![
            integ.name(),
            sc.len(),
            stiff.contacts.len(),
            z,
            lim * dt_theory,
            dt_theory,
            lim,
            dt_normal,
            dt_gersh,
            dt_lanczos,
            dt_pair,
            it,
        ]);
        b.rows.push((
            "packing".into(),
            integ.name().into(),
            lim * dt_theory,
            dt_theory,
        ));
        all_trials.push((format!("packing, {}", integ.name()), tr));
    }
    pack.write(&o.out, "stability_packing.csv")?;
    trials_t.write(&o.out, "stability_trials.csv")?;
    let map = packing_map(o, &pk, steps)?;
    log.line("packing map done");
    let mut bt = Table::new(&["system", "integrator", "measured", "theory", "ratio"]);
    for (s, i, m, t) in &b.rows {
        bt.push(row![s.clone(), i.clone(), *m, *t, m / t]);
    }
    let fe_worst = fe_pts
        .iter()
        .map(|p| (p.2 - 1.0).abs())
        .fold(0.0, Real::max);
    bt.push(row![
        "oscillator",
        "forward-euler",
        fe_worst,
        0.0,
        1.0 + fe_worst
    ]);
    bt.write(&o.out, "stability_boundaries.csv")?;
    log.note("## stability boundaries (bisection on dt)");
    for (s, i, m, t) in &b.rows {
        log.note(&format!(
            "  {s}, {i}: measured {m:.6e}, theory {t:.6e}, ratio {:.5}",
            m / t
        ));
    }
    log.note(&format!(
        "  oscillator, forward-euler: energy growth per step ln-ratio to ln(1 + (w dt)^2) within {:.2e} over w dt = {}..{}",
        fe_worst,
        fe_pts.first().map(|p| p.0).unwrap_or(0.0),
        fe_pts.last().map(|p| p.0).unwrap_or(0.0)
    ));
    log.note(&format!(
        "  packing: {} disks, coordination {z:.2}, 2/omega_max = {dt_theory:.5e} (normal springs only {dt_normal:.5e}, {:+.2e} relative), Gershgorin bound {dt_gersh:.5e} ({:.3} of it), pair step {dt_pair:.5e} ({:.3} of it)",
        sc.len(),
        dt_normal / dt_theory - 1.0,
        dt_gersh / dt_theory,
        dt_pair / dt_theory,
    ));
    let refused_ok = map
        .iter()
        .filter(|m| m.trial.detected != m.trial.stable)
        .count();
    log.note(&format!(
        "  packing map: {} runs over dt / limit, kt / kn and mu; the step's check refused exactly the unstable ones in {refused_ok}",
        map.len()
    ));
    chart(o, &b, &fe_pts, &all_trials, &map)
}

/// One point of the packing stability map.
struct MapPoint {
    kt_ratio: Real,
    mu: Real,
    /// dt over the packing's Gershgorin bound.
    over_gershgorin: Real,
    trial: Trial,
}

/// The stability map of the dense packing: velocity Verlet at factors of
/// the Lanczos limit of its contact network, for kt / kn of 0, 0.5 and 1
/// and friction 0.1 and 0.5; each run with the step's check off (stable or
/// not) and whether the check would refuse it. Writes
/// `stability_map.csv`. A run is unstable when a step fails or the
/// kinetic energy passes 100 times its start.
fn packing_map(o: &Opts, pk: &Packing, steps: u64) -> Result<Vec<MapPoint>, String> {
    let factors: &[Real] = if o.quick {
        &[0.97, 1.03, 1.8]
    } else {
        &[0.5, 0.9, 0.97, 1.03, 1.1, 1.8]
    };
    let mut t = Table::new(&[
        "kt_over_kn",
        "mu",
        "coordination",
        "dt_over_limit",
        "dt_over_gershgorin",
        "stable",
        "detected",
        "max_energy_ratio",
    ]);
    let mut pts = Vec::new();
    for (kt_ratio, mu) in [(0.0, 0.0), (0.5, 0.1), (0.5, 0.5), (1.0, 0.1), (1.0, 0.5)] {
        let model = if kt_ratio > 0.0 {
            ContactModel::LinearCoulomb(dem2d::contact::LinearCoulomb {
                kn: samples::KN,
                kt: kt_ratio * samples::KN,
                mu,
                damping_ratio: 0.0,
            })
        } else {
            samples::frictionless(0.0)
        };
        let params = samples::params(model, 0.0);
        let mut sc = pk.scene(params, 1, true)?;
        sc.compute_forces().map_err(err("packing map"))?;
        let limit = sc.packing_stability_limit().map_err(err("packing map"))?;
        let gersh = sc
            .packing_critical_time_step()
            .map_err(err("packing map"))?;
        let z = sc.coordination();
        for &f in factors {
            let dt = f * limit;
            let tr = map_trial(pk, params, dt, steps)?;
            let trial = Trial { frac: f, ..tr };
            t.push(row![
                kt_ratio,
                mu,
                z,
                f,
                dt / gersh,
                trial.stable,
                trial.detected,
                trial.ratio
            ]);
            pts.push(MapPoint {
                kt_ratio,
                mu,
                over_gershgorin: dt / gersh,
                trial,
            });
        }
    }
    t.write(&o.out, "stability_map.csv")?;
    Ok(pts)
}

/// One run of the map: as [`packing_trial`] with the given parameters.
fn map_trial(pk: &Packing, params: StepParams, dt: Real, steps: u64) -> Result<Trial, String> {
    let mut sc = pk.scene(params, 1, true)?;
    sc.compute_forces().map_err(err("packing map"))?;
    let detected = dt > sc.packing_stability_limit().map_err(err("packing map"))?;
    sc.set_stability_check(false);
    let (t0, r0) = sc.kinetic_energy();
    let k0 = t0 + r0;
    let mut ratio: Real = 1.0;
    let mut stable = true;
    for _ in 0..steps / 10 {
        if sc.run(dt, 10).is_err() {
            stable = false;
            break;
        }
        let (t, r) = sc.kinetic_energy();
        ratio = ratio.max((t + r) / k0);
        // A stable run stays within a few times its start; Coulomb
        // sliding caps a blow-up at a friction-dependent level (about
        // 2e3 times the start at mu = 0.1, far more at mu = 0.5).
        if ratio.is_nan() || ratio >= 1e2 {
            stable = false;
            break;
        }
    }
    Ok(Trial {
        frac: 0.0,
        stable,
        ratio,
        detected,
    })
}

fn chart(
    o: &Opts,
    b: &Boundaries,
    fe: &[(Real, Real, Real)],
    trials: &[(String, Vec<Trial>)],
    map: &[MapPoint],
) -> Result<(), String> {
    let mut p1 = Panel::new(
        "Measured / theoretical stability limit",
        Axis::lin("case").range(0.5, b.rows.len() as f64 + 0.5),
        Axis::lin("measured dt limit / theory").range(0.9, 1.1),
    );
    for (k, (s, i, m, t)) in b.rows.iter().enumerate() {
        let th = if s == "oscillator" {
            "w dt = 2".to_string()
        } else {
            "2 / omega_max".to_string()
        };
        p1.series.push(Series::points(
            &format!("{s}, {i}: {:.4} ({th})", m / t),
            COLORS[k],
            vec![((k + 1) as f64, m / t)],
            Marker::Dot,
        ));
    }
    p1.hlines.push((1.05, "+5 %".into()));
    p1.hlines.push((0.95, "-5 %".into()));
    p1.hlines.push((1.0, "".into()));
    p1.legend_low = true;
    let mut p2 = Panel::new(
        "Forward Euler on the oscillator: energy growth per step",
        Axis::log("w dt"),
        Axis::log("energy growth per step - 1"),
    );
    let lo = fe.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let hi = fe.iter().map(|p| p.0).fold(0.0, f64::max);
    let line: Vec<(f64, f64)> = (0..=40)
        .map(|k| {
            let x = lo * (hi / lo).powf(k as f64 / 40.0);
            (x, x * x)
        })
        .collect();
    p2.series.push(Series {
        name: "theory (w dt)^2".into(),
        color: COLORS[5],
        pts: line,
        line: true,
        marker: Marker::None,
    });
    p2.series.push(Series::points(
        "measured",
        COLORS[1],
        fe.iter().map(|p| (p.0, p.1)).collect(),
        Marker::Ring,
    ));
    let worst = fe.iter().map(|p| (p.2 - 1.0).abs()).fold(0.0, f64::max);
    p2.notes.push(format!(
        "unstable at every dt; measured rate / formula - 1 <= {worst:.1e}"
    ));
    p2.legend_low = true;
    let mut p3 = Panel::new(
        "Bisection trials: largest energy ratio reached",
        Axis::lin("dt / theoretical limit").range(0.8, 1.2),
        Axis::log("max energy / initial (perturbation)"),
    );
    for (k, (name, tr)) in trials.iter().enumerate() {
        p3.series.push(Series::points(
            name,
            COLORS[k],
            tr.iter()
                .filter(|t| t.stable)
                .map(|t| (t.frac, t.ratio))
                .collect(),
            Marker::Dot,
        ));
        p3.series.push(Series::points(
            "",
            COLORS[k],
            tr.iter()
                .filter(|t| !t.stable)
                .map(|t| (t.frac, t.ratio.max(1.0)))
                .collect(),
            Marker::Cross,
        ));
        p3.series.push(Series::points(
            "",
            COLORS[k],
            tr.iter()
                .filter(|t| t.detected)
                .map(|t| (t.frac, t.ratio.max(1.0)))
                .collect(),
            Marker::Ring,
        ));
    }
    let missed: Vec<Real> = trials
        .iter()
        .flat_map(|(_, tr)| tr)
        .filter(|t| !t.stable && !t.detected)
        .map(|t| (t.frac - 1.0).abs())
        .collect();
    let missed_within = missed.iter().copied().fold(0.0, Real::max);
    let alarms: Vec<Real> = trials
        .iter()
        .flat_map(|(_, tr)| tr)
        .filter(|t| t.stable && t.detected)
        .map(|t| (t.frac - 1.0).abs())
        .collect();
    let within = alarms.iter().copied().fold(0.0, Real::max);
    p3.notes
        .push("dot stable, cross unstable, ring refused by the step's check".into());
    p3.notes.push(format!(
        "{} unstable passed (within {missed_within:.1e} of the limit), {} stable refused (within {within:.1e})",
        missed.len(),
        alarms.len()
    ));
    p3.vlines.push((1.0, "theory".into()));
    let mut p4 = Panel::new(
        "Dense packing: dt over its Gershgorin bound (velocity Verlet)",
        Axis::lin("dt / packing Gershgorin bound"),
        Axis::log("max kinetic energy / initial"),
    );
    let cases = [(0.0, 0.0), (0.5, 0.1), (0.5, 0.5), (1.0, 0.1), (1.0, 0.5)];
    for (k, (kt, mu)) in cases.iter().enumerate() {
        let of = |keep: &dyn Fn(&Trial) -> bool| -> Vec<(f64, f64)> {
            map.iter()
                .filter(|m| m.kt_ratio == *kt && m.mu == *mu && keep(&m.trial))
                .map(|m| (m.over_gershgorin, m.trial.ratio.max(1.0)))
                .collect()
        };
        p4.series.push(Series::points(
            &format!("kt/kn {kt}, mu {mu}"),
            COLORS[k],
            of(&|t| t.stable),
            Marker::Dot,
        ));
        p4.series.push(Series::points(
            "",
            COLORS[k],
            of(&|t| !t.stable),
            Marker::Cross,
        ));
        p4.series.push(Series::points(
            "",
            COLORS[k],
            of(&|t| t.detected),
            Marker::Ring,
        ));
    }
    p4.vlines.push((1.0, "Gershgorin".into()));
    p4.notes
        .push("dot stable, cross unstable, ring refused by the step's check".into());
    p4.notes
        .push("dt at 0.5-1.8 of each network's limit".into());
    p4.legend_low = true;
    figure(
        &o.out.join("stability.svg"),
        "Stability boundaries: measured by bisection on dt against theory",
        &[p1, p2, p3, p4],
        2,
        560,
        460,
    )
}

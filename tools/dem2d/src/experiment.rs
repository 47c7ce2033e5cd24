//! The experiment of both Kuhn papers end to end: preparation, compaction,
//! biaxial compression with snapshots, through the kernel's protocols.

use crate::scene_file::SceneFile;
use crate::snapshot::{analyse, analyse_motion, Analysis, State};
use dem2d::cell::Cell;
use dem2d::contact::LinearCoulomb;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Damping;
use dem2d::protocol::{
    self, compact, grid_fraction_limit, hold_pressure, loose_square, place_on_grid, Biaxial,
    BiaxialRun, Compaction, CompactionReport, CompactionTarget, Equilibrium, IncrementRecord,
    Servo, SizeDistribution,
};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};

/// What the caller sees of a long run.
pub trait Observer {
    /// A phase starts (`total` units of work, 0 when unknown).
    fn phase(&mut self, name: &str, total: u64);
    /// Progress within the phase, with a short status line.
    fn tick(&mut self, done: u64, status: &str);
    /// A phase ends with a one-line summary.
    fn finish(&mut self, summary: &str);
}

fn law(sf: &SceneFile, mu: Real) -> ContactModel {
    ContactModel::LinearCoulomb(LinearCoulomb {
        kn: sf.contact.kn,
        kt: sf.contact.kt,
        mu,
        damping_ratio: sf.contact.damping_ratio,
    })
}

fn err(what: &str) -> impl Fn(dem2d::Status) -> String + '_ {
    move |e| format!("{what}: {}", e.as_str())
}

/// The diameters of the scene file's disks and their weighted median.
fn sizes(sf: &SceneFile) -> Result<(Vec<Real>, Real), String> {
    let p = &sf.particles;
    let n = p.count;
    let dist = SizeDistribution {
        d_min: p.d_min,
        d_max: p.d_max,
    };
    let mut d = vec![0.0; n];
    dist.fill(p.d50, sf.seed, &mut d)
        .map_err(err("particle sizes"))?;
    let mut scratch = vec![0.0; n];
    let d50 = protocol::weighted_median(&d, &mut scratch).map_err(err("D50"))?;
    check_sizes(sf, &d)?;
    Ok((d, d50))
}

/// Checks, with the field named, what the ranges of the scene file alone
/// cannot: that the disks' total area is finite, that the periodic cell
/// stays at least three neighbour bins wide even at a packing fraction of
/// 1 (so that compaction cannot end with "periodic cell too small"), and
/// that the contact law has a finite, non-zero critical time step for the
/// lightest disks.
fn check_sizes(sf: &SceneFile, d: &[Real]) -> Result<(), String> {
    let p = &sf.particles;
    let area: Real = d.iter().map(|x| 0.25 * core::f64::consts::PI * x * x).sum();
    if !(area.is_finite() && area > 0.0) {
        return Err(format!(
            "particles.d50 = {}: the disks' total area is not finite",
            p.d50
        ));
    }
    let d_top = d.iter().fold(0.0, |a: Real, x| a.max(*x));
    let bins = 3.0 * (d_top + sf.integration.skin * p.d50);
    if area.sqrt() < bins {
        let least = (p.count as Real * bins * bins / area).ceil();
        return Err(format!(
            "particles.count = {}: too few disks for the periodic cell, which \
             packed densely would be narrower than three neighbour bins; at least {least} \
             for these sizes",
            p.count
        ));
    }
    let d_low = d.iter().fold(Real::INFINITY, |a: Real, x| a.min(*x));
    let m = p.density * 0.25 * core::f64::consts::PI * d_low * d_low;
    let c = &sf.contact;
    let dt = dem2d::timestep::pair_critical_step(c.kn, c.kt, c.damping_ratio, m, m);
    if !(dt.is_finite() && dt > 0.0 && (c.kn * d_top * p.count as Real).is_finite()) {
        return Err(format!(
            "contact.kn = {}: with particles.density = {} and these sizes the critical \
             time step ({dt}) or the contact forces are not finite",
            c.kn, p.density
        ));
    }
    Ok(())
}

/// Checks what [`prepare`] would refuse, before anything is written.
pub fn preflight(sf: &SceneFile) -> Result<(), String> {
    sizes(sf).map(|_| ())
}

/// Builds the loose sample of the scene file.
pub fn prepare(sf: &SceneFile) -> Result<(Scene<'static>, Real), String> {
    let p = &sf.particles;
    let n = p.count;
    let (d, d50) = sizes(sf)?;
    let limit = grid_fraction_limit(&d);
    let phi = if sf.compaction.initial_fraction > 0.0 {
        sf.compaction.initial_fraction
    } else {
        0.98 * limit
    };
    let (side, m) = loose_square(&d, phi).map_err(|_| {
        format!(
            "compaction.initial_fraction = {phi}: the placement grid holds at most {limit:.3} for these sizes"
        )
    })?;
    let mut slots = vec![0u32; m * m];
    let mut x = vec![Vec2::zeros(); n];
    place_on_grid(&d, side, m, sf.seed ^ 0x5eed, &mut slots, &mut x).map_err(err("placement"))?;
    let mut params = StepParams::new(law(sf, sf.compaction.mu));
    params.integrator = sf.integrator().expect("validated");
    params.skin = sf.integration.skin * p.d50;
    let mut scene = Scene::new(
        Capacities::for_particles(n),
        params,
        Cell::periodic_rect(side, side),
    )
    .map_err(err("scene"))?;
    for (xk, dk) in x.iter().zip(&d) {
        scene
            .add_disk(&Disk::at_rest(*xk, 0.5 * dk, p.density))
            .map_err(err("adding a disk"))?;
    }
    Ok((scene, d50))
}

fn set_damping(
    scene: &mut Scene,
    local: Real,
    mu: Option<(&SceneFile, Real)>,
) -> Result<(), String> {
    let mut p = *scene.params();
    p.damping = Damping { local, ..p.damping };
    if let Some((sf, mu)) = mu {
        p.model = law(sf, mu);
    }
    scene.set_params(p).map_err(err("parameters"))
}

/// Runs the whole experiment (or up to `ctl.stop_after`: `None`).
pub fn run(
    sf: &SceneFile,
    obs: &mut dyn Observer,
    ctl: &mut Control,
) -> Result<Option<Loading>, String> {
    let (mut scene, d50) = prepare(sf)?;
    let dt_critical = scene.critical_time_step();
    let dt = sf.integration.dt_fraction * dt_critical;
    let eq = equilibrium(sf);
    let servo = lateral_servo(sf);
    let mut steps = 0u64;

    // 1. Compaction without local damping (it would hold up the
    //    rearrangements), at the compaction friction, to a loose
    //    equilibrium; then with local damping to the strict one.
    let k = &sf.compaction;
    let target = match k.target.as_str() {
        "void-ratio" => CompactionTarget::VoidRatio(k.void_ratio),
        _ => CompactionTarget::Pressure(k.pressure),
    };
    // Quasi-static approach: inertial number 1e-3 at the target pressure
    // (or at 1e-4 kn for a void-ratio target).
    let p_ref = match target {
        CompactionTarget::Pressure(p) => p,
        CompactionTarget::VoidRatio(_) => 1e-4 * sf.contact.kn,
    };
    let approach = 1e-3 * (p_ref / sf.particles.density).sqrt() / d50;
    let comp = Compaction {
        target,
        max_rate: k.max_rate,
        approach_rate: approach.min(k.max_rate),
        taper: Compaction::TAPER,
        servo,
        equilibrium: eq.relaxed(),
        max_steps: k.max_steps,
    };
    set_damping(&mut scene, 0.0, None)?;
    obs.phase("compaction", 0);
    let first = compact(&mut scene, &comp, dt, |pr| {
        obs.tick(
            pr.steps,
            &format!(
                "e = {:.4}, p = {:.3e}, unbalanced {:.1e}",
                pr.void_ratio, pr.pressure, pr.unbalanced_ratio
            ),
        )
    })
    .map_err(err("compaction"))?;
    steps += first.steps;
    set_damping(&mut scene, sf.integration.local_damping, None)?;
    let p0 = match target {
        CompactionTarget::Pressure(p) => p,
        CompactionTarget::VoidRatio(_) => first.pressure,
    };
    // The strict equilibrium of the compacted state may take longer than an
    // increment's relaxation: it gets the compaction's step cap.
    let eq_compacted = Equilibrium {
        max_steps: k.max_steps,
        ..eq
    };
    let compacted = hold_pressure(&mut scene, p0, &servo, &eq_compacted, dt, |pr| {
        obs.tick(
            first.steps + pr.steps,
            &format!(
                "settling: p = {:.3e}, unbalanced {:.1e}",
                pr.pressure, pr.unbalanced_ratio
            ),
        )
    })
    .map_err(err("compaction equilibrium"))?;
    steps += compacted.steps;
    obs.finish(&format!(
        "compacted: e = {:.4}, p = {:.4e}, coordination {:.3}, unbalanced {:.1e}, {} steps{}",
        compacted.void_ratio,
        compacted.pressure,
        compacted.coordination,
        compacted.unbalanced_ratio,
        first.steps + compacted.steps,
        if compacted.converged {
            ""
        } else {
            " (NOT converged)"
        }
    ));

    // 2. Friction restored at constant p0.
    set_damping(
        &mut scene,
        sf.integration.local_damping,
        Some((sf, sf.contact.mu)),
    )?;
    obs.phase("friction on", 0);
    let held = hold_pressure(&mut scene, p0, &servo, &eq, dt, |pr| {
        obs.tick(
            pr.steps,
            &format!(
                "p = {:.3e}, unbalanced {:.1e}",
                pr.pressure, pr.unbalanced_ratio
            ),
        )
    })
    .map_err(err("equilibrium with friction"))?;
    steps += held.steps;
    obs.finish(&format!(
        "mu = {}: e = {:.4}, p = {:.4e}, coordination {:.3}{}",
        sf.contact.mu,
        held.void_ratio,
        held.pressure,
        held.coordination,
        if held.converged {
            ""
        } else {
            " (NOT converged)"
        }
    ));

    // 3. Biaxial compression with snapshots.
    let run =
        BiaxialRun::start(&scene, biaxial_program(sf, servo, eq)).map_err(err("biaxial start"))?;
    // The state at strain 0 starts any snapshot programmed there.
    let open = snapshot_windows(sf)
        .iter()
        .map(|&(a, _)| (a == 0).then(|| State::capture(&scene, 0.0)))
        .collect();
    // Row 0 of the series: the state the loading starts from (its deviator
    // need not be zero: isotropic compaction leaves some anisotropy).
    let st = *scene.last_stats();
    let initial = IncrementRecord {
        index: 0,
        strain_vertical: 0.0,
        strain_horizontal: 0.0,
        strain_volumetric: 0.0,
        stress: scene.stress(false),
        steps: 0,
        unbalanced_ratio: st.unbalanced_ratio,
        coordination: scene.coordination(),
        kinetic_energy: st.kinetic_translational + st.kinetic_rotational,
        lateral_error: 0.0,
        converged: held.converged,
    };
    let loading = Loading {
        scene,
        run,
        dt,
        dt_critical,
        d50,
        compacted,
        held,
        series: vec![initial],
        snapshot_lines: Vec::new(),
        steps,
    };
    load(sf, loading, open, obs, ctl)
}

/// The equilibrium criterion of a scene file.
fn equilibrium(sf: &SceneFile) -> Equilibrium {
    let e = &sf.equilibrium;
    Equilibrium {
        unbalanced_ratio: e.unbalanced_ratio,
        stress_tolerance: e.stress_tolerance,
        min_steps: e.min_steps,
        max_steps: e.max_steps,
    }
}

/// The stress servo of a scene file (its gain, the default strain cap).
fn lateral_servo(sf: &SceneFile) -> Servo {
    Servo {
        gain: sf.loading.servo_gain,
        ..Servo::default()
    }
}

/// The biaxial program of a scene file.
fn biaxial_program(sf: &SceneFile, servo: Servo, equilibrium: Equilibrium) -> Biaxial {
    Biaxial {
        increment: sf.loading.increment,
        apply_steps: sf.loading.apply_steps,
        servo,
        equilibrium,
    }
}

/// `(start, end)` increments of every snapshot.
fn snapshot_windows(sf: &SceneFile) -> Vec<(u64, u64)> {
    let inc = sf.loading.increment;
    let per = |s: Real| (s / inc).round() as u64;
    sf.snapshots
        .strains
        .iter()
        .map(|&s| (per(s), per(s) + per(sf.snapshots.interval).max(1)))
        .collect()
}

/// A run's state during its loading (everything a checkpoint holds) and,
/// once the loading is done, what the writers report.
pub struct Loading {
    /// The scene.
    pub scene: Scene<'static>,
    /// The biaxial test's reference state and progress.
    pub run: BiaxialRun,
    /// Time step.
    pub dt: Real,
    /// Critical step.
    pub dt_critical: Real,
    /// Sample D50.
    pub d50: Real,
    /// After compaction.
    pub compacted: CompactionReport,
    /// After friction was restored.
    pub held: CompactionReport,
    /// Records so far.
    pub series: Vec<IncrementRecord>,
    /// Summary lines of the snapshots written so far.
    pub snapshot_lines: Vec<String>,
    /// Steps so far.
    pub steps: u64,
}

impl Loading {
    /// The stress difference of a record over the reference pressure,
    /// `(s22 - s11) / p0` compression positive (`s11 - s22` in the
    /// tension-positive stress).
    pub fn deviator(&self, r: &IncrementRecord) -> Real {
        (r.stress[(0, 0)] - r.stress[(1, 1)]) / self.run.p0
    }

    /// The tangent `d((s22 - s11)/p0)/d(strain)` of the series around
    /// vertical strain `e`, over five increments either side.
    pub fn tangent(&self, e: Real) -> Option<Real> {
        let s = &self.series;
        let k = s.iter().position(|r| r.strain_vertical >= e)?;
        let (ra, rb) = (&s[k.saturating_sub(5)], &s[(k + 5).min(s.len() - 1)]);
        (rb.strain_vertical > ra.strain_vertical).then(|| {
            (self.deviator(rb) - self.deviator(ra)) / (rb.strain_vertical - ra.strain_vertical)
        })
    }

    /// The initial tangent, over the first four increments.
    pub fn initial_tangent(&self) -> Option<Real> {
        let s = &self.series;
        let n0 = 4.min(s.len().checked_sub(1)?);
        (n0 > 0).then(|| (self.deviator(&s[n0]) - self.deviator(&s[0])) / s[n0].strain_vertical)
    }
}

/// What the caller controls of the loading: snapshot output, checkpoints
/// and an early stop.
pub struct Control<'c> {
    /// Called with each finished snapshot (writes its files); returns the
    /// summary lines to keep.
    pub on_snapshot: &'c mut dyn FnMut(&Analysis) -> Result<Vec<String>, String>,
    /// Called with each checkpoint's bytes.
    pub on_checkpoint: &'c mut dyn FnMut(&[u8]) -> Result<(), String>,
    /// Write a checkpoint every this many increments (0: never), at the
    /// first increment after it where no snapshot interval is open.
    pub checkpoint_every: u64,
    /// Stop (with a checkpoint) after this increment.
    pub stop_after: Option<u64>,
}

/// Continues the loading of `l` to the final strain (or the stop), with
/// the snapshot starts `open` already captured.
pub fn load(
    sf: &SceneFile,
    mut l: Loading,
    mut open: Vec<Option<State>>,
    obs: &mut dyn Observer,
    ctl: &mut Control,
) -> Result<Option<Loading>, String> {
    let inc = sf.loading.increment;
    let total = (sf.loading.final_strain / inc).round() as u64;
    let windows = snapshot_windows(sf);
    obs.phase("biaxial compression", total);
    let mut since = 0u64;
    while l.run.done < total {
        // The first increment after a snapshot's start also gives the
        // velocity field, mid-way through its loading.
        let velocity_snapshot = windows.iter().any(|&(a, _)| a == l.run.done);
        let mid = sf.loading.apply_steps / 2;
        let mut moving: Option<(State, dem2d::geom::Mat2)> = None;
        let start_strain = l.run.done as Real * inc;
        let rec = l
            .run
            .increment_observed(&mut l.scene, l.dt, |sc, i| {
                if velocity_snapshot && i == mid {
                    moving = Some((State::capture(sc, start_strain), sc.cell().l));
                }
            })
            .map_err(err("biaxial increment"))?;
        if let Some((st, lc)) = moving {
            let u: Vec<Vec2> = st.v.iter().zip(&st.x).map(|(v, x)| v + lc * x).collect();
            let sn = &sf.snapshots;
            let mut an = analyse_motion(
                &st,
                u,
                st.omega.clone(),
                lc,
                start_strain,
                sn.beta_degrees,
                sn.rigid_fraction,
                sn.fast_fraction,
            )?;
            an.velocities = true;
            let lines = (ctl.on_snapshot)(&an)?;
            l.snapshot_lines.extend(lines);
        }
        l.steps += rec.steps;
        let k = rec.index;
        let s = rec.stress;
        obs.tick(
            k,
            &format!(
                "strain {:.3} %, q/p0 = {:.3}, {} steps{}",
                100.0 * rec.strain_vertical,
                (s[(0, 0)] - s[(1, 1)]) / l.run.p0,
                rec.steps,
                if rec.converged { "" } else { ", not converged" }
            ),
        );
        l.series.push(rec);
        let strain = k as Real * inc;
        for (i, &(a, b)) in windows.iter().enumerate() {
            if k == a {
                open[i] = Some(State::capture(&l.scene, strain));
            }
            if k == b {
                let start = open[i].take().ok_or("snapshot start missing")?;
                let end = State::capture(&l.scene, strain);
                let sn = &sf.snapshots;
                let an = analyse(
                    &start,
                    &end,
                    sn.beta_degrees,
                    sn.rigid_fraction,
                    sn.fast_fraction,
                )?;
                let lines = (ctl.on_snapshot)(&an)?;
                l.snapshot_lines.extend(lines);
            }
        }
        since += 1;
        let stop = ctl.stop_after == Some(k);
        let none_open = open.iter().all(Option::is_none);
        if none_open && ((ctl.checkpoint_every > 0 && since >= ctl.checkpoint_every) || stop) {
            (ctl.on_checkpoint)(&crate::checkpoint::encode(sf, &l)?)?;
            since = 0;
        }
        if stop {
            if !none_open {
                return Err(format!(
                    "cannot stop after increment {k}: a snapshot interval is open there"
                ));
            }
            obs.finish(&format!("stopped after increment {k} with a checkpoint"));
            return Ok(None);
        }
    }
    let unconverged = l.series[1..].iter().filter(|r| !r.converged).count();
    obs.finish(&format!(
        "{total} increments to {:.3} % ({unconverged} reached the step cap)",
        100.0 * sf.loading.final_strain
    ));
    Ok(Some(l))
}

/// Rebuilds a [`Loading`] from a checkpoint of the scene file's run.
pub fn resume(sf: &SceneFile, bytes: &[u8]) -> Result<Loading, String> {
    let (scene, _) = prepare(sf)?;
    let servo = lateral_servo(sf);
    let eq = equilibrium(sf);
    let program = biaxial_program(sf, servo, eq);
    crate::checkpoint::decode(sf, bytes, scene, program)
}

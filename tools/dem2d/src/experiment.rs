//! The experiment of seeds 000 and 001 end to end: preparation, compaction,
//! biaxial compression with snapshots, through the kernel's protocols.

use crate::scene_file::SceneFile;
use crate::snapshot::{analyse, Analysis, State};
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

/// Everything a run produced, for the writers.
pub struct Outcome {
    /// Time step used.
    pub dt: Real,
    /// Critical step it is a fraction of.
    pub dt_critical: Real,
    /// Sample D50 (area-weighted median of the drawn sizes).
    pub d50: Real,
    /// End of the frictionless (or low-friction) compaction.
    pub compacted: CompactionReport,
    /// After friction was restored at constant p0.
    pub held: CompactionReport,
    /// The reference pressure p0 and lateral stress target.
    pub p0: Real,
    /// One record per increment.
    pub series: Vec<IncrementRecord>,
    /// The snapshots' analyses.
    pub snapshots: Vec<Analysis>,
    /// Total steps.
    pub steps: u64,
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

/// Builds the loose sample of the scene file.
pub fn prepare(sf: &SceneFile) -> Result<(Scene<'static>, Real), String> {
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

/// Runs the whole experiment.
pub fn run(sf: &SceneFile, obs: &mut dyn Observer) -> Result<Outcome, String> {
    let (mut scene, d50) = prepare(sf)?;
    let dt_critical = scene.critical_time_step();
    let dt = sf.integration.dt_fraction * dt_critical;
    let eq = Equilibrium {
        unbalanced_ratio: sf.equilibrium.unbalanced_ratio,
        stress_tolerance: sf.equilibrium.stress_tolerance,
        min_steps: sf.equilibrium.min_steps,
        max_steps: sf.equilibrium.max_steps,
    };
    let servo = Servo {
        gain: sf.loading.servo_gain,
        ..Servo::default()
    };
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
        taper: 0.05,
        servo,
        equilibrium: Equilibrium {
            unbalanced_ratio: 0.05,
            stress_tolerance: 0.02,
            ..eq
        },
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
    let l = &sf.loading;
    let program = Biaxial {
        increment: l.increment,
        apply_steps: l.apply_steps,
        servo,
        equilibrium: eq,
    };
    let mut run = BiaxialRun::start(&scene, program).map_err(err("biaxial start"))?;
    let total = (l.final_strain / l.increment).round() as u64;
    let per = |s: Real| (s / l.increment).round() as u64;
    let snaps: Vec<(u64, u64)> = sf
        .snapshots
        .strains
        .iter()
        .map(|&s| (per(s), per(s) + per(sf.snapshots.interval).max(1)))
        .collect();
    let mut open: Vec<Option<State>> = vec![None; snaps.len()];
    let mut analyses = Vec::new();
    let mut series = Vec::with_capacity(total as usize);
    let capture = |k: u64,
                   scene: &Scene,
                   open: &mut Vec<Option<State>>,
                   analyses: &mut Vec<Analysis>|
     -> Result<(), String> {
        for (i, &(a, b)) in snaps.iter().enumerate() {
            let strain = run_strain(k, l.increment);
            if k == a {
                open[i] = Some(State::capture(scene, strain));
            }
            if k == b {
                let start = open[i].take().ok_or("snapshot start missing")?;
                let end = State::capture(scene, strain);
                let s = &sf.snapshots;
                analyses.push(analyse(
                    &start,
                    &end,
                    s.beta_degrees,
                    s.rigid_fraction,
                    s.fast_fraction,
                )?);
            }
        }
        Ok(())
    };
    capture(0, &scene, &mut open, &mut analyses)?;
    obs.phase("biaxial compression", total);
    for k in 1..=total {
        let rec = run
            .increment(&mut scene, dt)
            .map_err(err("biaxial increment"))?;
        steps += rec.steps;
        let s = rec.stress;
        obs.tick(
            k,
            &format!(
                "strain {:.3} %, q/p0 = {:.3}, {} steps{}",
                100.0 * rec.strain_vertical,
                (s[(0, 0)] - s[(1, 1)]) / run.p0,
                rec.steps,
                if rec.converged { "" } else { ", not converged" }
            ),
        );
        series.push(rec);
        capture(k, &scene, &mut open, &mut analyses)?;
    }
    let unconverged = series.iter().filter(|r| !r.converged).count();
    obs.finish(&format!(
        "{total} increments to {:.3} % ({unconverged} reached the step cap)",
        100.0 * l.final_strain
    ));
    analyses.sort_by(|a, b| a.start.strain.total_cmp(&b.start.strain));
    Ok(Outcome {
        dt,
        dt_critical,
        d50,
        compacted,
        held,
        p0: run.p0,
        series,
        snapshots: analyses,
        steps,
    })
}

fn run_strain(k: u64, increment: Real) -> Real {
    k as Real * increment
}

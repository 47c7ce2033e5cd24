//! The walled-specimen experiment of Li et al. end to end: deposition under
//! gravity, trimming by the polygon, consolidation to p_c and shearing at
//! constant mean pressure, through the kernel's `protocol::walled`.

use crate::experiment::Observer;
use crate::walled_cells::{CellDetail, CellSample, Frame};
use crate::walled_file::WalledFile;
use dem2d::cell::Cell;
use dem2d::contact::LinearCoulomb;
use dem2d::fabric::WalledStatistics;
use dem2d::geom::{Real, Vec2};
use dem2d::integrate::Damping;
use dem2d::protocol::walled::{
    consolidate, deposit, disk_inside, place_in_rectangle, rectangle_grid, regular_polygon,
    uniform_diameters, Consolidation, SettleReport, Settling, ShearRecord, ShearRun, Shearing,
    Specimen, WallReport, MAX_SIDES,
};
use dem2d::protocol::{Equilibrium, Servo};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use dem2d::wall::Wall;
use std::time::Instant;

fn err(what: &str) -> impl Fn(dem2d::Status) -> String + '_ {
    move |e| format!("{what}: {}", e.as_str())
}

/// A picture of the force network: disk centres, radii, contacts with
/// their normal force, and the walls.
pub struct Network {
    /// Disk centres (m).
    pub x: Vec<Vec2>,
    /// Radii (m).
    pub r: Vec<Real>,
    /// Disk-disk contacts `(i, j, normal force)`.
    pub contacts: Vec<(usize, usize, Real)>,
    /// Wall contacts `(disk, contact point, normal force)`.
    pub wall_contacts: Vec<(usize, Vec2, Real)>,
    /// The polygon's vertices.
    pub polygon: Vec<Vec2>,
}

impl Network {
    fn capture(scene: &Scene, spec: &Specimen) -> Network {
        let (pairs, _) = scene.pairs();
        let contacts = pairs
            .iter()
            .zip(scene.pair_forces())
            .filter(|(_, f)| f[0] > 0.0)
            .map(|(p, f)| (p[0] as usize, p[1] as usize, f[0]))
            .collect();
        let wall_contacts = scene
            .wall_touches()
            .map(|t| (t.disk, t.point, t.force.dot(&t.normal)))
            .collect();
        let mut v = [Vec2::zeros(); MAX_SIDES];
        spec.vertices(scene, &mut v);
        Network {
            x: scene.positions().to_vec(),
            r: scene.radii().to_vec(),
            contacts,
            wall_contacts,
            polygon: v[..spec.sides].to_vec(),
        }
    }
}

/// The void cells of the specimen, closed by its walls (Li et al.,
/// "Void cell statistics"), and their statistics.
pub fn cell_statistics(scene: &Scene, spec: &Specimen) -> Result<WalledStatistics, String> {
    let f = Frame::capture(scene, 0.0, spec.area(scene))?;
    Ok(crate::walled_cells::analyse(&f, None, false)?.0.stats)
}

/// What a walled run produced.
pub struct WalledOutcome {
    /// Disks deposited.
    pub deposited: usize,
    /// How the deposition ended.
    pub deposition: SettleReport,
    /// Disks kept by the trim.
    pub kept: usize,
    /// Sides of the polygon.
    pub sides: usize,
    /// How the consolidation ended.
    pub consolidation: WallReport,
    /// Void ratio before shearing.
    pub void_ratio: Real,
    /// Coordination before shearing.
    pub coordination: Real,
    /// The shearing records, from the consolidated state (row 0).
    pub series: Vec<ShearRecord>,
    /// Time step (s) and the pair critical step it is a fraction of.
    pub dt: (Real, Real),
    /// Wall-clock seconds of deposition, consolidation and shearing.
    pub seconds: [f64; 3],
    /// Steps of deposition, consolidation and shearing.
    pub steps: [u64; 3],
    /// The force network before and after shearing.
    pub networks: [Network; 2],
    /// The void cells' statistics before and after shearing.
    pub cells: [WalledStatistics; 2],
    /// The void cells along the shearing, window by window.
    pub track: CellTrack,
}

/// The void cells along the shearing ([`crate::walled_cells`]): one sample
/// per strain window, and every cell at three states.
#[derive(Default)]
pub struct CellTrack {
    /// The strain window (0: no windows).
    pub window: Real,
    /// One sample per window, in order, then the final state (no window).
    pub samples: Vec<CellSample>,
    /// Every cell before shearing, with the first window's strain (None
    /// for a resumed run, whose first window is lost).
    pub initial: Option<CellDetail>,
    /// Every cell of the map window (the first to start at or after
    /// `cells.map_strain`), with its strain.
    pub map: Option<CellDetail>,
    /// Every cell at the end of the shearing (no strain).
    pub last: Option<CellDetail>,
}

fn law(wf: &WalledFile) -> ContactModel {
    ContactModel::LinearCoulomb(LinearCoulomb {
        kn: wf.contact.kn,
        kt: wf.contact.kt,
        mu: wf.contact.mu,
        damping_ratio: wf.contact.damping_ratio,
    })
}

/// The polygon of the scene file, centred at the origin.
pub fn polygon(wf: &WalledFile) -> Result<Vec<Vec2>, String> {
    let k = wf.sides();
    let t = 2.0 * std::f64::consts::PI / k as Real;
    let radius = (2.0 * wf.specimen.area / (k as Real * t.sin())).sqrt();
    let mut v = [Vec2::zeros(); MAX_SIDES];
    regular_polygon(k, radius, Vec2::zeros(), &mut v).map_err(err("specimen"))?;
    Ok(v[..k].to_vec())
}

fn extent(v: &[Vec2]) -> (Vec2, Vec2) {
    let mut lo = v[0];
    let mut hi = v[0];
    for p in v {
        lo = Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    (lo, hi)
}

/// Runs the whole experiment.
/// Deposition, trimming and consolidation: the specimen ready to shear.
pub fn prepare(wf: &WalledFile, obs: &mut dyn Observer) -> Result<WalledLoading, String> {
    let p = &wf.particles;
    let mean_d = 0.5 * (p.d_min + p.d_max);
    let mean_area =
        0.25 * std::f64::consts::PI * (mean_d * mean_d + (p.d_max - p.d_min).powi(2) / 12.0);
    let poly0 = polygon(wf)?;
    let (lo, hi) = extent(&poly0);
    let (pw, ph) = (hi.x - lo.x, hi.y - lo.y);
    let margin = wf.deposition.margin * mean_d;
    let box_w = pw + 2.0 * margin;
    let deposit_h = ph + 2.0 * margin;
    let n0 = (wf.deposition.fraction * box_w * deposit_h / mean_area).ceil() as usize;
    let gen_h = 2.0 * box_w;
    let (cols, rows) = rectangle_grid(p.d_max, box_w, gen_h);
    if cols * rows < n0 {
        return Err(format!(
            "deposition: the {:.3e} x {:.3e} m generation box holds {} disks on its grid, and {n0} are needed to bury the polygon at deposition.fraction = {}; lower deposition.fraction or deposition.margin",
            box_w, gen_h, cols * rows, wf.deposition.fraction
        ));
    }

    // 1. Deposition under gravity in a box of three planar walls.
    let mut d = vec![0.0; n0];
    uniform_diameters(p.d_min, p.d_max, wf.seed, &mut d).map_err(err("particle sizes"))?;
    let mut slots = vec![0u32; cols * rows];
    let mut x = vec![Vec2::zeros(); n0];
    place_in_rectangle(
        &d,
        Vec2::zeros(),
        box_w,
        gen_h,
        wf.seed ^ 0x5eed,
        &mut slots,
        &mut x,
    )
    .map_err(err("placement"))?;
    let mut params = StepParams::new(law(wf));
    params.thickness = p.thickness;
    params.skin = wf.integration.skin * mean_d;
    params.gravity = Vec2::new(0.0, -wf.deposition.gravity);
    params.damping = Damping {
        local: wf.deposition.local_damping,
        ..Damping::NONE
    };
    let mut dep = Scene::new(
        Capacities::for_particles(n0),
        params,
        Cell::open_box(0.0, 0.0, box_w, gen_h),
    )
    .map_err(err("deposition scene"))?;
    for (wall_point, normal) in [
        (Vec2::zeros(), Vec2::new(0.0, 1.0)),
        (Vec2::zeros(), Vec2::new(1.0, 0.0)),
        (Vec2::new(box_w, 0.0), Vec2::new(-1.0, 0.0)),
    ] {
        dep.add_wall(Wall::new(wall_point, normal).map_err(err("wall"))?)
            .map_err(err("wall"))?;
    }
    for (xk, dk) in x.iter().zip(&d) {
        dep.add_disk(&Disk::at_rest(*xk, 0.5 * dk, p.density))
            .map_err(err("adding a disk"))?;
    }
    let dt_crit = dep.critical_time_step();
    let dt = wf.integration.dt_fraction * dt_crit;
    // The fall from the top of the box takes sqrt(2 h / g).
    let fall = (2.0 * gen_h / wf.deposition.gravity).sqrt() / dt;
    let landing = Settling {
        kinetic_fraction: wf.deposition.quench_fraction,
        unbalanced_ratio: Real::INFINITY,
        min_steps: fall as u64,
        max_steps: wf.deposition.max_steps,
    };
    let t0 = Instant::now();
    obs.phase("deposition", 0);
    let landed = deposit(&mut dep, &landing, dt, |steps, kin| {
        obs.tick(
            steps,
            &format!("falling: kinetic energy / (m g d) = {kin:.2e}"),
        )
    })
    .map_err(err("deposition"))?;
    let mut quench = *dep.params();
    quench.damping.local = wf.integration.local_damping;
    dep.set_params(quench).map_err(err("deposition"))?;
    let settling = Settling {
        kinetic_fraction: wf.deposition.kinetic_fraction,
        unbalanced_ratio: wf.deposition.unbalanced_ratio,
        min_steps: 0,
        max_steps: wf
            .deposition
            .max_steps
            .saturating_sub(landed.steps)
            .max(100),
    };
    let mut settled = deposit(&mut dep, &settling, dt, |steps, kin| {
        obs.tick(
            landed.steps + steps,
            &format!("settling: kinetic energy / (m g d) = {kin:.2e}"),
        )
    })
    .map_err(err("deposition"))?;
    settled.steps += landed.steps;
    settled.settled &= landed.settled;
    let t_dep = t0.elapsed().as_secs_f64();
    obs.finish(&format!(
        "deposited {n0} disks: {} steps, kinetic {:.1e} m g d per disk, unbalanced {:.1e}{}",
        settled.steps,
        settled.kinetic_fraction,
        settled.unbalanced_ratio,
        if settled.settled {
            ""
        } else {
            " (NOT settled)"
        }
    ));

    // 2. Trim by the polygon, centred across the box and between the floor
    //    and the deposit's surface: the highest disk top in each column two
    //    mean diameters wide over the polygon's width, averaged.
    let xs = dep.positions();
    let rs = dep.radii();
    let x_left = 0.5 * box_w + lo.x;
    let ncol = ((pw / (2.0 * mean_d)).floor() as usize).max(1);
    let mut col_top = vec![0.0f64; ncol];
    for (xk, rk) in xs.iter().zip(rs) {
        let c = ((xk.x - x_left) / (2.0 * mean_d)).floor();
        if c >= 0.0 && (c as usize) < ncol {
            col_top[c as usize] = col_top[c as usize].max(xk.y + rk);
        }
    }
    let surface = col_top.iter().sum::<f64>() / ncol as f64;
    let centre = Vec2::new(0.5 * box_w, 0.5 * surface - 0.5 * (lo.y + hi.y));
    let clear = centre.y + lo.y;
    if clear < 2.0 * mean_d {
        return Err(format!(
            "deposition: the deposit ({surface:.4e} m high) leaves the polygon only {clear:.3e} m clear of the floor and the surface, less than two mean diameters; raise deposition.fraction"
        ));
    }
    let poly: Vec<Vec2> = poly0.iter().map(|v| v + centre).collect();
    let keep: Vec<usize> = (0..dep.len())
        .filter(|&k| disk_inside(&poly, xs[k], rs[k]))
        .collect();
    let kept = keep.len();

    // 3. The specimen: the kept disks at rest inside polygon walls, without
    //    gravity, with the shearing's local damping.
    let (plo, phi) = extent(&poly);
    let pad = 0.1 * (phi.x - plo.x);
    let mut params = *dep.params();
    params.gravity = Vec2::zeros();
    params.damping = Damping {
        local: wf.integration.local_damping,
        ..Damping::NONE
    };
    let caps = Capacities {
        walls: MAX_SIDES,
        ..Capacities::for_particles(kept)
    };
    let mut sc = Scene::new(
        caps,
        params,
        Cell::open_box(plo.x - pad, plo.y - pad, phi.x + pad, phi.y + pad),
    )
    .map_err(err("specimen scene"))?;
    for &k in &keep {
        sc.add_disk(&Disk::at_rest(xs[k], rs[k], p.density))
            .map_err(err("adding a disk"))?;
    }
    let spec = Specimen::add_to(&mut sc, &poly).map_err(err("specimen walls"))?;
    let eq = equilibrium(wf);
    let k = &wf.consolidation;
    let cons = Consolidation {
        pressure: k.pressure,
        servo: Servo {
            gain: k.servo_gain,
            max_strain_per_step: k.max_strain_per_step,
        },
        equilibrium: eq,
        max_steps: k.max_steps,
    };
    let t1 = Instant::now();
    obs.phase("consolidation", 0);
    let consolidated = consolidate(&mut sc, &spec, &cons, dt, |pr| {
        obs.tick(
            pr.steps,
            &format!(
                "p = {:.3e} Pa, unbalanced {:.1e}",
                pr.pressure, pr.unbalanced_ratio
            ),
        )
    })
    .map_err(err("consolidation"))?;
    let t_cons = t1.elapsed().as_secs_f64();
    let void_ratio = spec.area(&sc) / sc.solid_area() - 1.0;
    let coordination = sc.coordination();
    obs.finish(&format!(
        "trimmed to {kept} disks in a {}-gon, consolidated: e = {void_ratio:.4}, p = {:.4e} Pa, coordination {coordination:.3}, {} steps{}",
        spec.sides,
        consolidated.pressure,
        consolidated.steps,
        if consolidated.converged { "" } else { " (NOT converged)" }
    ));
    let before = Network::capture(&sc, &spec);
    let cells_before = cell_statistics(&sc, &spec)?;

    // 4. Shearing at constant p: its program and reference state.
    let run = ShearRun::start(&sc, spec, program(wf), k.pressure).map_err(err("shearing start"))?;
    let series = vec![run.record(&sc, 0, 0, consolidated.converged)];
    Ok(WalledLoading {
        scene: sc,
        caps,
        run,
        series,
        before,
        meta: Meta {
            deposited: n0,
            deposition: settled,
            kept,
            consolidation: consolidated,
            void_ratio,
            coordination,
            dt: (dt, dt_crit),
            seconds: [t_dep, t_cons, 0.0],
            steps: [settled.steps, consolidated.steps, 0],
            cells_before,
        },
    })
}

/// The shearing program of a scene file.
pub fn program(wf: &WalledFile) -> Shearing {
    let eq = equilibrium(wf);
    Shearing {
        increment: wf.shearing.increment,
        apply_steps: wf.shearing.apply_steps,
        servo: Servo {
            gain: wf.shearing.servo_gain,
            max_strain_per_step: wf.consolidation.max_strain_per_step,
        },
        equilibrium: eq,
    }
}

fn equilibrium(wf: &WalledFile) -> Equilibrium {
    Equilibrium {
        unbalanced_ratio: wf.equilibrium.unbalanced_ratio,
        stress_tolerance: wf.equilibrium.stress_tolerance,
        min_steps: wf.equilibrium.min_steps,
        max_steps: wf.equilibrium.max_steps,
    }
}

/// What the run knows before shearing, and keeps to its end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Meta {
    /// Disks deposited.
    pub deposited: usize,
    /// How the deposition ended.
    pub deposition: SettleReport,
    /// Disks kept by the trim.
    pub kept: usize,
    /// How the consolidation ended.
    pub consolidation: WallReport,
    /// Void ratio before shearing.
    pub void_ratio: Real,
    /// Coordination before shearing.
    pub coordination: Real,
    /// Time step (s) and the pair critical step it is a fraction of.
    pub dt: (Real, Real),
    /// Wall-clock seconds of deposition, consolidation and shearing so far.
    pub seconds: [f64; 3],
    /// Steps of deposition, consolidation and shearing so far.
    pub steps: [u64; 3],
    /// The void cells' statistics before shearing.
    pub cells_before: WalledStatistics,
}

/// A walled run during its shearing: everything a checkpoint holds.
pub struct WalledLoading {
    /// The specimen.
    pub scene: Scene<'static>,
    /// The specimen scene's capacities (a resumed scene needs the same).
    pub caps: Capacities,
    /// The shearing test's program, reference and progress.
    pub run: ShearRun,
    /// Records so far, from the consolidated state (row 0).
    pub series: Vec<ShearRecord>,
    /// The force network before shearing.
    pub before: Network,
    /// What came before the shearing.
    pub meta: Meta,
}

/// Checkpoints and an early stop during the shearing.
pub struct Control<'c> {
    /// Called with each checkpoint's bytes.
    pub on_checkpoint: &'c mut dyn FnMut(&[u8]) -> Result<(), String>,
    /// A checkpoint every this many increments (0: never).
    pub checkpoint_every: u64,
    /// Stop with a checkpoint after this increment.
    pub stop_after: Option<u64>,
}

/// Runs the whole experiment without checkpoints.
pub fn run(wf: &WalledFile, obs: &mut dyn Observer) -> Result<WalledOutcome, String> {
    let mut never = |_: &[u8]| Ok(());
    let mut ctl = Control {
        on_checkpoint: &mut never,
        checkpoint_every: 0,
        stop_after: None,
    };
    let l = prepare(wf, obs)?;
    Ok(shear(wf, l, obs, &mut ctl)?.expect("no stop was asked for"))
}

/// Shears `l` to the final strain (or to `ctl.stop_after`: `None`).
pub fn shear(
    wf: &WalledFile,
    mut l: WalledLoading,
    obs: &mut dyn Observer,
    ctl: &mut Control,
) -> Result<Option<WalledOutcome>, String> {
    let h = &wf.shearing;
    let dt = l.meta.dt.0;
    let t2 = Instant::now();
    let per_mille = (1000.0 * h.final_strain).round() as u64;
    obs.phase("shearing (eps_q per mille)", per_mille);
    // eps_q grows by about twice the increment when the volume changes
    // little; the cap stops a specimen that would never get there.
    let cap = (4.0 * h.final_strain / h.increment).ceil() as u64;
    let mut since = 0u64;
    // Cell windows on a grid of eps_q: a window runs from the first
    // record at or past k w to the first at or past (k + 1) w, so a resumed
    // run loses only the window it was stopped in.
    let w = wf.cells.window;
    let map_at = wf.cells.map_strain.min(h.final_strain - 2.0 * w).max(0.0);
    let mut track = CellTrack {
        window: w,
        ..CellTrack::default()
    };
    let grid = |eps: Real| (eps / w).floor();
    let fresh = l.series.len() == 1;
    let area = |l: &WalledLoading| l.run.specimen.area(&l.scene);
    let mut frame = if w > 0.0 && fresh {
        Some(Frame::capture(&l.scene, 0.0, area(&l))?)
    } else {
        None
    };
    let mut last_cell = l.series.last().map(|r| grid(r.eps_q)).unwrap_or(0.0);
    while l.series.last().map(|r| r.eps_q).unwrap_or(0.0) < h.final_strain {
        if l.run.done >= cap {
            return Err(format!(
                "shearing: eps_q reached only {:.4} after {cap} increments",
                l.series.last().map(|r| r.eps_q).unwrap_or(0.0)
            ));
        }
        let rec = l
            .run
            .increment(&mut l.scene, dt)
            .map_err(err("shearing increment"))?;
        l.meta.steps[2] += rec.steps;
        obs.tick(
            ((1000.0 * rec.eps_q).floor().max(0.0) as u64).min(per_mille),
            &format!(
                "eta = {:.3}, eps_v = {:.3} %, {} steps{}",
                rec.measures.eta,
                100.0 * rec.eps_v,
                rec.steps,
                if rec.converged { "" } else { ", not converged" }
            ),
        );
        l.series.push(rec);
        if w > 0.0 && grid(rec.eps_q) > last_cell {
            last_cell = grid(rec.eps_q);
            let next = Frame::capture(&l.scene, rec.eps_q, area(&l))?;
            if let Some(start) = frame.take() {
                let initial = track.samples.is_empty() && start.eps_q == 0.0;
                let map = track.map.is_none() && start.eps_q >= map_at;
                let (s, d) = crate::walled_cells::analyse(&start, Some(&next), initial || map)?;
                track.samples.push(s);
                if initial {
                    track.initial = d;
                } else if map {
                    track.map = d;
                }
            }
            frame = Some(next);
        }
        since += 1;
        let stop = ctl.stop_after == Some(rec.index);
        if (ctl.checkpoint_every > 0 && since >= ctl.checkpoint_every) || stop {
            l.meta.seconds[2] += t2.elapsed().as_secs_f64();
            (ctl.on_checkpoint)(&crate::walled_checkpoint::encode(wf, &l)?)?;
            l.meta.seconds[2] -= t2.elapsed().as_secs_f64();
            since = 0;
        }
        if stop {
            obs.finish(&format!(
                "stopped after increment {} with a checkpoint",
                rec.index
            ));
            return Ok(None);
        }
    }
    l.meta.seconds[2] += t2.elapsed().as_secs_f64();
    let last = l.series.last().expect("a record");
    obs.finish(&format!(
        "{} increments to eps_q = {:.2} %: eta = {:.3}, eps_v = {:.3} %, {} reached the step cap",
        l.run.done,
        100.0 * last.eps_q,
        last.measures.eta,
        100.0 * last.eps_v,
        l.series[1..].iter().filter(|r| !r.converged).count()
    ));
    let after = Network::capture(&l.scene, &l.run.specimen);
    // With windows, the final state's analysis gives its statistics too.
    let cells_after = if w > 0.0 {
        let end = Frame::capture(&l.scene, last.eps_q, area(&l))?;
        let (s, d) = crate::walled_cells::analyse(&end, None, true)?;
        track.samples.push(s);
        track.last = d;
        s.stats
    } else {
        cell_statistics(&l.scene, &l.run.specimen)?
    };
    let m = l.meta;
    Ok(Some(WalledOutcome {
        deposited: m.deposited,
        deposition: m.deposition,
        kept: m.kept,
        sides: l.run.specimen.sides,
        consolidation: m.consolidation,
        void_ratio: m.void_ratio,
        coordination: m.coordination,
        series: l.series,
        dt: m.dt,
        seconds: m.seconds,
        steps: m.steps,
        networks: [l.before, after],
        cells: [m.cells_before, cells_after],
        track,
    }))
}

/// A fresh, empty specimen scene of the scene file with capacities
/// `caps`, for a checkpoint to be restored into.
pub fn empty_specimen(wf: &WalledFile, caps: Capacities) -> Result<Scene<'static>, String> {
    let mut params = StepParams::new(law(wf));
    params.thickness = wf.particles.thickness;
    Scene::new(caps, params, Cell::open_box(0.0, 0.0, 1.0, 1.0)).map_err(err("specimen scene"))
}

/// The shearing series as CSV: strains (compression positive, Li's sign),
/// Li's stress measures of the wall stress, both stress tensors (tension
/// positive, Pa), void ratio, coordination and the equilibrium columns.
pub fn series_csv(o: &WalledOutcome) -> String {
    let mut s = String::from(
        "increment,eps1,eps2,eps_v,eps_q,sigma1,sigma2,p,q,eta,friction_angle_deg,\
wall_s11,wall_s12,wall_s21,wall_s22,contact_s11,contact_s12,contact_s21,contact_s22,\
void_ratio,coordination,steps,unbalanced_ratio,kinetic_energy,pressure_error,converged,\
contact_anisotropy_dc,contact_direction_deg,force_anisotropy_Bf,force_direction_deg,sliding_fraction\n",
    );
    for r in &o.series {
        let m = &r.measures;
        let (w, c) = (r.wall_stress, r.contact_stress);
        s += &format!(
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6},{},{:.4e},{:.4e},{:.4e},{},{:.6},{:.3},{:.6},{:.3},{:.6}\n",
            r.index,
            r.eps1,
            r.eps2,
            r.eps_v,
            r.eps_q,
            m.sigma1,
            m.sigma2,
            m.p,
            m.q,
            m.eta,
            m.friction_angle().to_degrees(),
            w[(0, 0)],
            w[(0, 1)],
            w[(1, 0)],
            w[(1, 1)],
            c[(0, 0)],
            c[(0, 1)],
            c[(1, 0)],
            c[(1, 1)],
            r.void_ratio,
            r.coordination,
            r.steps,
            r.unbalanced_ratio,
            r.kinetic_energy,
            r.pressure_error,
            r.converged as u8,
            r.contact_anisotropy.0,
            r.contact_anisotropy.1.to_degrees(),
            r.force_anisotropy.0,
            r.force_anisotropy.1.to_degrees(),
            r.sliding_fraction
        );
    }
    s
}

/// The largest relative difference between the wall stress and the
/// contact stress over the series, in `p` and in `q` (against p).
pub fn stress_agreement(o: &WalledOutcome) -> (Real, Real) {
    let mut dp: Real = 0.0;
    let mut dq: Real = 0.0;
    for r in &o.series {
        let a = r.measures;
        let b = dem2d::protocol::walled::StressMeasures::of(&r.wall_stress);
        dp = dp.max((a.p - b.p).abs() / a.p);
        dq = dq.max((a.q - b.q).abs() / a.p);
    }
    (dp, dq)
}

/// The run's summary, with the measures the paper states.
pub fn summary(wf: &WalledFile, o: &WalledOutcome, wall: f64) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(s, "# dem2d walled run summary (Li et al.)");
    let _ = writeln!(
        s,
        "mu = {}, {}-gon of area {:.4e} m^2, disks {}-{} mm, kn = kt = {:e} N/m, thickness {} mm",
        wf.contact.mu,
        o.sides,
        wf.specimen.area,
        1e3 * wf.particles.d_min,
        1e3 * wf.particles.d_max,
        wf.contact.kn,
        1e3 * wf.particles.thickness
    );
    let _ = writeln!(
        s,
        "dt = {:.4e} s = {} of the pair critical step {:.4e} s",
        o.dt.0, wf.integration.dt_fraction, o.dt.1
    );
    let _ = writeln!(
        s,
        "deposition: {} disks under g = {} m/s^2, {} steps, kinetic energy {:.2e} m g d per disk, settled {}",
        o.deposited, wf.deposition.gravity, o.deposition.steps, o.deposition.kinetic_fraction, o.deposition.settled
    );
    let _ = writeln!(
        s,
        "specimen: {} disks after the trim; consolidated to p = {:.4e} Pa in {} steps (converged {}): void ratio {:.4}, coordination {:.3}",
        o.kept, o.consolidation.pressure, o.consolidation.steps, o.consolidation.converged, o.void_ratio, o.coordination
    );
    if let Some(last) = o.series.last() {
        let peak = o
            .series
            .iter()
            .max_by(|a, b| a.measures.eta.total_cmp(&b.measures.eta))
            .expect("a record");
        // The residual state: the mean eta over the last fifth of eps_q.
        let tail: Vec<&ShearRecord> = o
            .series
            .iter()
            .filter(|r| r.eps_q >= 0.8 * last.eps_q)
            .collect();
        let eta_tail = tail.iter().map(|r| r.measures.eta).sum::<f64>() / tail.len() as f64;
        let phi = |eta: f64| (0.5 * eta).clamp(-1.0, 1.0).asin().to_degrees();
        let _ = writeln!(
            s,
            "shearing: {} increments of {} to eps_q = {:.2} %",
            o.series.len() - 1,
            wf.shearing.increment,
            100.0 * last.eps_q
        );
        let _ = writeln!(
            s,
            "  peak eta {:.4} at eps_q = {:.2} % (friction angle {:.2} deg); final eta {:.4}; mean eta over the last fifth {:.4} ({:.2} deg)",
            peak.measures.eta,
            100.0 * peak.eps_q,
            phi(peak.measures.eta),
            last.measures.eta,
            eta_tail,
            phi(eta_tail)
        );
        let vmax = o.series.iter().map(|r| r.eps_v).fold(f64::MIN, f64::max);
        let vmin = o.series.iter().map(|r| r.eps_v).fold(f64::MAX, f64::min);
        let _ = writeln!(
            s,
            "  eps_v (compression +) at the end {:.3} %, largest contraction {:.3} %, largest dilation {:.3} %; void ratio {:.4} -> {:.4}",
            100.0 * last.eps_v,
            100.0 * vmax.max(0.0),
            -100.0 * vmin.min(0.0),
            o.series[0].void_ratio,
            last.void_ratio
        );
        let (dp, dq) = stress_agreement(o);
        let band = o
            .series
            .iter()
            .map(|r| r.pressure_error)
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "  p held within {:.3} % of p_c at every increment end; wall and contact stress differ by at most {:.2e} p in p and {:.2e} p in q; {} increments hit the step cap",
            100.0 * band,
            dp,
            dq,
            o.series[1..].iter().filter(|r| !r.converged).count()
        );
    }
    for (when, c) in [
        ("before shearing", &o.cells[0]),
        ("at the end", &o.cells[1]),
    ] {
        let _ = writeln!(
            s,
            "void cells {when}: {} cells tiling the polygon to {:.1e} of its area (V - E + F = {}); void ratio from the cells (eq. 12) {:.6} against {:.6} from the areas; eq. 13 gives {:.4} (a wall contact bounds two cells); omega^p = {:.3}, omega^v = {:.3}, mean A^v / mean A^p = {:.3}",
            c.cells,
            ((c.cell_area - c.polygon_area) / c.polygon_area).abs(),
            c.euler,
            c.void_ratio(),
            c.polygon_void_ratio(),
            c.void_ratio_eq13(),
            c.particle_coordination(),
            c.cell_coordination(),
            c.mean_cell_area() / c.mean_particle_area()
        );
    }
    let _ = writeln!(
        s,
        "time: deposition {:.1} s ({} steps), consolidation {:.1} s ({} steps), shearing {:.1} s ({} steps); {:.1} s in all",
        o.seconds[0], o.steps[0], o.seconds[1], o.steps[1], o.seconds[2], o.steps[2], wall
    );
    s
}

//! The walled run's checkpoint: the specimen scene's own checkpoint
//! (versioned and checksummed by the kernel) with its capacities, the
//! shearing program and progress, what came before the shearing, the
//! force network before it and the records so far, under a checksum of
//! its own. A resumed run continues bit for bit.

use crate::checkpoint::{R, W};
use crate::walled::{empty_specimen, Meta, Network, WalledLoading};
use crate::walled_file::WalledFile;
use dem2d::fabric::WalledStatistics;
use dem2d::geom::{Mat2, Vec2};
use dem2d::protocol::walled::{
    SettleReport, ShearRecord, ShearRun, Specimen, StressMeasures, WallReport, MAX_SIDES,
};
use dem2d::scene::Capacities;

const MAGIC: &[u8; 8] = b"DEM2DWLD";
/// 2: the scene file and the code version the run was made with.
const VERSION: u32 = 2;

/// The scene file as a checkpoint records it: its TOML without the output
/// folder (which may move).
fn identity(wf: &WalledFile) -> String {
    let mut wf = wf.clone();
    wf.output = String::new();
    wf.to_toml()
}

fn v2(w: &mut W, v: Vec2) {
    w.f(v.x);
    w.f(v.y);
}

fn rv2(r: &mut R) -> Result<Vec2, String> {
    Ok(Vec2::new(r.f()?, r.f()?))
}

fn wall_report(w: &mut W, r: &WallReport) {
    w.u64(r.steps);
    w.f(r.pressure);
    w.f(r.unbalanced_ratio);
    w.u64(r.converged as u64);
}

fn read_wall_report(r: &mut R) -> Result<WallReport, String> {
    Ok(WallReport {
        steps: r.u64()?,
        pressure: r.f()?,
        unbalanced_ratio: r.f()?,
        converged: r.u64()? != 0,
    })
}

fn stats(w: &mut W, s: &WalledStatistics) {
    for v in [
        s.particles,
        s.nodes,
        s.edges,
        s.cells,
        s.contacts,
        s.wall_contacts,
    ] {
        w.u64(v as u64);
    }
    w.u64(s.valence_sum);
    for v in [s.cell_area, s.polygon_area, s.solid_area] {
        w.f(v);
    }
    w.u64(s.euler as u64);
}

fn read_stats(r: &mut R) -> Result<WalledStatistics, String> {
    Ok(WalledStatistics {
        particles: r.u64()? as usize,
        nodes: r.u64()? as usize,
        edges: r.u64()? as usize,
        cells: r.u64()? as usize,
        contacts: r.u64()? as usize,
        wall_contacts: r.u64()? as usize,
        valence_sum: r.u64()?,
        cell_area: r.f()?,
        polygon_area: r.f()?,
        solid_area: r.f()?,
        euler: r.u64()? as i64,
    })
}

fn record(w: &mut W, r: &ShearRecord) {
    w.u64(r.index);
    for v in [r.eps1, r.eps2, r.eps_v, r.eps_q] {
        w.f(v);
    }
    w.m(&r.wall_stress);
    w.m(&r.contact_stress);
    let m = &r.measures;
    for v in [m.sigma1, m.sigma2, m.p, m.q, m.eta, r.void_ratio] {
        w.f(v);
    }
    w.u64(r.steps);
    for v in [
        r.unbalanced_ratio,
        r.coordination,
        r.kinetic_energy,
        r.pressure_error,
    ] {
        w.f(v);
    }
    w.u64(r.converged as u64);
    for v in [
        r.contact_anisotropy.0,
        r.contact_anisotropy.1,
        r.force_anisotropy.0,
        r.force_anisotropy.1,
        r.sliding_fraction,
    ] {
        w.f(v);
    }
}

fn read_record(r: &mut R) -> Result<ShearRecord, String> {
    let index = r.u64()?;
    let (eps1, eps2, eps_v, eps_q) = (r.f()?, r.f()?, r.f()?, r.f()?);
    let wall_stress: Mat2 = r.m()?;
    let contact_stress: Mat2 = r.m()?;
    let measures = StressMeasures {
        sigma1: r.f()?,
        sigma2: r.f()?,
        p: r.f()?,
        q: r.f()?,
        eta: r.f()?,
    };
    Ok(ShearRecord {
        index,
        eps1,
        eps2,
        eps_v,
        eps_q,
        wall_stress,
        contact_stress,
        measures,
        void_ratio: r.f()?,
        steps: r.u64()?,
        unbalanced_ratio: r.f()?,
        coordination: r.f()?,
        kinetic_energy: r.f()?,
        pressure_error: r.f()?,
        converged: r.u64()? != 0,
        contact_anisotropy: (r.f()?, r.f()?),
        force_anisotropy: (r.f()?, r.f()?),
        sliding_fraction: r.f()?,
    })
}

/// The checkpoint of a walled run of `wf` part-way through its shearing.
pub fn encode(wf: &WalledFile, l: &WalledLoading) -> Result<Vec<u8>, String> {
    let mut scene = vec![0u8; l.scene.checkpoint_size()];
    l.scene
        .write_checkpoint(&mut scene)
        .map_err(|e| format!("checkpoint: {}", e.as_str()))?;
    let mut w = crate::checkpoint::begin(MAGIC, VERSION);
    w.bytes(crate::checkpoint::code_version().as_bytes());
    w.bytes(identity(wf).as_bytes());
    let c = &l.caps;
    for v in [c.particles, c.pairs, c.walls, c.wall_pairs, c.bins] {
        w.u64(v as u64);
    }
    w.bytes(&scene);
    // The shearing run (its program comes from the scene file).
    let sp = &l.run.specimen;
    w.u64(sp.sides as u64);
    w.u64(sp.first_wall as u64);
    v2(&mut w, sp.centre);
    for v in &sp.reference {
        v2(&mut w, *v);
    }
    w.f(l.run.p_target);
    w.u64(l.run.done);
    // What came before.
    let m = &l.meta;
    w.u64(m.deposited as u64);
    let d = &m.deposition;
    w.u64(d.steps);
    w.f(d.kinetic_fraction);
    w.f(d.unbalanced_ratio);
    w.u64(d.settled as u64);
    w.u64(m.kept as u64);
    wall_report(&mut w, &m.consolidation);
    for v in [m.void_ratio, m.coordination, m.dt.0, m.dt.1] {
        w.f(v);
    }
    for v in m.seconds {
        w.f(v);
    }
    for v in m.steps {
        w.u64(v);
    }
    stats(&mut w, &m.cells_before);
    // The network before shearing.
    let n = &l.before;
    w.u64(n.x.len() as u64);
    for (x, r) in n.x.iter().zip(&n.r) {
        v2(&mut w, *x);
        w.f(*r);
    }
    w.u64(n.contacts.len() as u64);
    for &(i, j, f) in &n.contacts {
        w.u64(i as u64);
        w.u64(j as u64);
        w.f(f);
    }
    w.u64(n.wall_contacts.len() as u64);
    for &(i, p, f) in &n.wall_contacts {
        w.u64(i as u64);
        v2(&mut w, p);
        w.f(f);
    }
    w.u64(n.polygon.len() as u64);
    for v in &n.polygon {
        v2(&mut w, *v);
    }
    w.u64(l.series.len() as u64);
    for r in &l.series {
        record(&mut w, r);
    }
    Ok(crate::checkpoint::seal(w))
}

/// A count read from a checkpoint, refused beyond what the rest of the
/// file could hold (`bytes_each` per item).
fn count(r: &mut R, bytes_each: usize) -> Result<usize, String> {
    let n = r.u64()? as usize;
    if n.saturating_mul(bytes_each) > r.0.len().saturating_sub(r.1) {
        return Err("checkpoint: a count beyond the file's size".into());
    }
    Ok(n)
}

/// Reads a walled checkpoint of the run of `wf`; one of other code or of
/// another scene file is refused with the differing field named.
pub fn decode(wf: &WalledFile, bytes: &[u8]) -> Result<WalledLoading, String> {
    let mut r = crate::checkpoint::open(bytes, MAGIC, VERSION, "dem2d walled-run")?;
    let text = |b: &[u8]| String::from_utf8(b.to_vec()).map_err(|_| "checkpoint: bad text");
    let code = text(r.bytes()?)?;
    let made_for = text(r.bytes()?)?;
    crate::checkpoint::check_origin(&code, &made_for, &identity(wf))?;
    let mut c = [0usize; 5];
    for v in &mut c {
        *v = r.u64()? as usize;
    }
    let caps = Capacities {
        particles: c[0],
        pairs: c[1],
        walls: c[2],
        wall_pairs: c[3],
        bins: c[4],
    };
    let scene_bytes = r.bytes()?;
    if caps.particles.saturating_mul(64) > scene_bytes.len() || caps.walls > MAX_SIDES {
        return Err("checkpoint: capacities beyond the scene it holds".into());
    }
    let mut scene = empty_specimen(wf, caps)?;
    scene.restore_checkpoint(scene_bytes).map_err(|e| {
        format!(
            "checkpoint: the scene does not match the scene file ({})",
            e.as_str()
        )
    })?;
    let sides = r.u64()? as usize;
    let first_wall = r.u64()? as usize;
    if !(3..=MAX_SIDES).contains(&sides) || first_wall + sides > scene.walls().len() {
        return Err("checkpoint: a specimen its scene does not hold".into());
    }
    let centre = rv2(&mut r)?;
    let mut reference = [Vec2::zeros(); MAX_SIDES];
    for v in &mut reference {
        *v = rv2(&mut r)?;
    }
    let p_target = r.f()?;
    let done = r.u64()?;
    let run = ShearRun {
        program: crate::walled::program(wf),
        specimen: Specimen {
            sides,
            first_wall,
            centre,
            reference,
        },
        p_target,
        done,
    };
    let deposited = r.u64()? as usize;
    let deposition = SettleReport {
        steps: r.u64()?,
        kinetic_fraction: r.f()?,
        unbalanced_ratio: r.f()?,
        settled: r.u64()? != 0,
    };
    let kept = r.u64()? as usize;
    let consolidation = read_wall_report(&mut r)?;
    let (void_ratio, coordination, dt, dt_crit) = (r.f()?, r.f()?, r.f()?, r.f()?);
    let seconds = [r.f()?, r.f()?, r.f()?];
    let steps = [r.u64()?, r.u64()?, r.u64()?];
    let cells_before = read_stats(&mut r)?;
    let n = count(&mut r, 24)?;
    let (mut x, mut rad) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for _ in 0..n {
        x.push(rv2(&mut r)?);
        rad.push(r.f()?);
    }
    let nc = count(&mut r, 24)?;
    let mut contacts = Vec::with_capacity(nc);
    for _ in 0..nc {
        let (i, j, f) = (r.u64()? as usize, r.u64()? as usize, r.f()?);
        if i >= n || j >= n {
            return Err("checkpoint: a contact beyond its disks".into());
        }
        contacts.push((i, j, f));
    }
    let nw = count(&mut r, 32)?;
    let mut wall_contacts = Vec::with_capacity(nw);
    for _ in 0..nw {
        let (i, p, f) = (r.u64()? as usize, rv2(&mut r)?, r.f()?);
        if i >= n {
            return Err("checkpoint: a wall contact beyond its disks".into());
        }
        wall_contacts.push((i, p, f));
    }
    let np = count(&mut r, 16)?;
    let mut polygon = Vec::with_capacity(np);
    for _ in 0..np {
        polygon.push(rv2(&mut r)?);
    }
    let ns = count(&mut r, 8)?;
    let mut series = Vec::with_capacity(ns);
    for _ in 0..ns {
        series.push(read_record(&mut r)?);
    }
    if series.is_empty() || series.last().map(|s| s.index) != Some(done) {
        return Err("checkpoint: its records do not end at its increment".into());
    }
    // The shearing's own cap on increments (see `walled::shear`).
    let h = &wf.shearing;
    let cap = (4.0 * h.final_strain / h.increment).ceil() as u64;
    if done > cap || series.len() as u64 > done + 1 {
        return Err(format!(
            "checkpoint: {done} increments done, {} recorded: not a shearing of at most {cap}",
            series.len()
        ));
    }
    Ok(WalledLoading {
        scene,
        caps,
        run,
        series,
        before: Network {
            x,
            r: rad,
            contacts,
            wall_contacts,
            polygon,
        },
        meta: Meta {
            deposited,
            deposition,
            kept,
            consolidation,
            void_ratio,
            coordination,
            dt: (dt, dt_crit),
            seconds,
            steps,
            cells_before,
        },
    })
}

//! `dem2d`: the experiments of the papers end to end.
//!
//! ```text
//! dem2d run [SCENE.toml] [--quick] [--out DIR] [--force] [--quiet]
//! dem2d scene [--quick]        print the default scene file
//! dem2d study speed-accuracy [--out DIR] [--quick]
//! ```

mod analyse;
mod charts;
mod checkpoint;
mod contacts;
mod correlation;
mod dump;
#[cfg(test)]
mod dump_fuzz;
mod experiment;
mod fabric;
mod host;
mod output;
mod reproduce;
mod scene_file;
mod snapshot;
mod study;
mod sweep;
mod walled;
mod walled_cell_figures;
mod walled_cells;
mod walled_charts;
mod walled_checkpoint;
mod walled_file;

use experiment::{Loading, Observer};
use indicatif::{ProgressBar, ProgressStyle};
use scene_file::SceneFile;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;
use walled_file::WalledFile;

const USAGE: &str = "usage:
  dem2d run [SCENE.toml] [--kind biaxial|walled] [--quick] [--out DIR]
            [--force] [--quiet] [--checkpoint-every N] [--stop-after K]
      Runs the experiment of the scene file, or of the built-in scene of
      --kind (default biaxial; --quick: a reduced one):
      biaxial: the Kuhn papers' periodic 4008-disk sample, compacted and
        compressed at constant lateral stress (--quick: 1000 disks); writes
        the series, snapshots, charts, maps and VTK files;
      walled: Li et al.'s specimen, deposited under gravity, trimmed by a
        hexagon (a dodecagon above mu = 1), consolidated to 1000 kPa and
        sheared at constant mean pressure to eps_q = 20 % (--quick: about
        400 disks to 5 %); writes series.csv, response.svg, the force
        chains before and after, the void cells along the shearing
        (cell_samples.csv and Figs. 6-19), summary.txt. Its checkpoints
        start with the prepared specimen (--stop-after 0: stop there).
      An existing output folder is only reused with --force. A checkpoint
      (DIR/checkpoint.bin) is written every N increments (default 100; 0:
      never); --stop-after K stops after increment K with a checkpoint.
  dem2d run --resume DIR [--stop-after K] [--quiet]
      Continues the run in DIR from its checkpoint, bit for bit as if it had
      not stopped.
  dem2d sweep [SCENE.toml] [--quick] [--out DIR] [--jobs N] [--mu LIST]
            [--force] [--quiet]
      Li et al.'s friction sweep: one walled specimen per friction (default
      0, 0.1, 0.2, 0.5, 1, 10; --quick: the reduced specimen at 0 and 0.5),
      N at a time (default: one per core), each in DIR/mu_<mu>/, then
      sweep.csv, summary.txt, response.svg (Fig. 2) and void_ratio.svg
      (Fig. 1) in DIR (default dem2d-sweep).
  dem2d reproduce [--quick] [--out DIR] [--jobs N] [--force] [--quiet]
      Runs the experiments of the three papers (the biaxial scene, then the
      friction sweep; --quick: the reduced ones) into DIR/kuhn and DIR/li,
      and writes DIR/REPRODUCTION.md: every stated number and claim of the
      papers beside dem2d's, with a verdict (default dem2d-reproduce).
  dem2d scene [--kind biaxial|walled] [--quick]
      Prints the default scene file (every field, with its default).
  dem2d analyse DUMP [DUMP2] [--out DIR] [--beta DEG] [--force] [--quiet]
            [--cell-gradient L11,L12,L21,L22] [--contacts FILE]
            [--contact-columns ID1,ID2[,FORCE]] [--min-force F|mean]
            [--rotation-column NAME] [--every K]
      Void cells of a LAMMPS or LIGGGHTS dump (columns id, x y or xs ys,
      radius or diameter; vx vy omegaz optional): contacts from overlaps
      (or --contacts), motion from the first to the last frame (or DUMP to
      DUMP2), or the velocities of a single frame, or the structure alone;
      --every K: a time series of frame pairs. Writes the snapshot tables,
      maps and VTK (dem2d analyse --help for more).
  dem2d study speed-accuracy [--out DIR] [--quick] [--quiet]
      The speed-against-accuracy study (CSV and SVG into docs/charts).";

struct Bar {
    bar: Option<ProgressBar>,
    quiet: bool,
    t0: Instant,
}

impl Observer for Bar {
    fn phase(&mut self, name: &str, total: u64) {
        if self.quiet {
            return;
        }
        let b = if total > 0 {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix:>20} [{bar:30}] {pos}/{len} {msg} ({elapsed}, eta {eta})",
                )
                .expect("template")
                .progress_chars("=> "),
            );
            b
        } else {
            let b = ProgressBar::new_spinner();
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix:>20} {spinner} {pos} steps {msg} ({elapsed})",
                )
                .expect("template"),
            );
            b
        };
        b.set_prefix(name.to_string());
        self.bar = Some(b);
    }

    fn tick(&mut self, done: u64, status: &str) {
        if let Some(b) = &self.bar {
            b.set_position(done);
            b.set_message(status.to_string());
        }
    }

    fn finish(&mut self, summary: &str) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
        }
        if !self.quiet {
            println!("[{:7.1} s] {summary}", self.t0.elapsed().as_secs_f64());
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match real_main(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("dem2d: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn real_main(args: &[String]) -> Result<(), String> {
    let mut it = args.iter();
    let cmd = it.next().map(String::as_str).unwrap_or("--help");
    if cmd == "study" {
        return study::main(&args[1..]);
    }
    if cmd == "sweep" {
        return sweep_main(&args[1..]);
    }
    if cmd == "reproduce" {
        return reproduce::main(&args[1..]);
    }
    if cmd == "analyse" {
        return analyse::main(&args[1..]);
    }
    let (mut quick, mut force, mut quiet) = (false, false, false);
    let mut out: Option<PathBuf> = None;
    let mut every: u64 = 100;
    let mut stop_after: Option<u64> = None;
    let mut resume: Option<PathBuf> = None;
    let mut kind: Option<String> = None;
    let count = |v: Option<&String>, what: &str| -> Result<u64, String> {
        let v = v.ok_or(format!("{what} needs a count"))?;
        v.parse().map_err(|_| format!("{what} {v}: not a count"))
    };
    let mut files: Vec<PathBuf> = Vec::new();
    let mut seen: Vec<&str> = Vec::new();
    while let Some(a) = it.next() {
        if a.starts_with('-') {
            seen.push(a);
        }
        match a.as_str() {
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            "--checkpoint-every" => every = count(it.next(), "--checkpoint-every")?,
            "--stop-after" => stop_after = Some(count(it.next(), "--stop-after")?),
            "--resume" => resume = Some(operand(it.next(), "--resume needs a folder")?.into()),
            "--kind" => kind = Some(operand(it.next(), "--kind needs biaxial or walled")?),
            "--quick" => quick = true,
            "--force" => force = true,
            "--quiet" => quiet = true,
            "--out" => out = Some(operand(it.next(), "--out needs a folder")?.into()),
            s if s.starts_with("--") => return Err(format!("unknown option {s}\n{USAGE}")),
            s => files.push(s.into()),
        }
    }
    // `scene` prints a scene file: the run's options are not its own.
    if let Some(o) = seen
        .iter()
        .find(|o| cmd == "scene" && !["--kind", "--quick"].contains(o))
    {
        return Err(format!(
            "scene: {o} is not an option of dem2d scene\n{USAGE}"
        ));
    }
    if let Some(dir) = resume {
        if !files.is_empty() || quick || out.is_some() {
            return Err(
                "--resume takes the scene from its folder; give no scene file, --quick or --out"
                    .into(),
            );
        }
        return resume_run(&dir, stop_after, quiet);
    }
    if files.len() > 1 {
        return Err(format!("more than one scene file\n{USAGE}"));
    }
    let file = files.pop();
    if file.is_some() && kind.is_some() {
        return Err("--kind chooses a built-in scene; a scene file names its own kind".into());
    }
    let text = match &file {
        Some(f) => Some(std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?),
        None => None,
    };
    let kind = match (&text, kind) {
        (Some(t), _) => scene_kind(t)
            .map_err(|e| format!("{}: {e}", file.as_ref().expect("a file").display()))?,
        (None, Some(k)) => k,
        (None, None) => "biaxial".into(),
    };
    if kind == "walled" {
        if file.is_some() && quick {
            return Err("--quick replaces the scene file; give one or the other".into());
        }
        let mut wf = match &text {
            Some(t) => WalledFile::parse(t)
                .map_err(|e| format!("{}: {e}", file.as_ref().expect("a file").display()))?,
            None if quick => WalledFile::quick(),
            None => WalledFile::default(),
        };
        return match cmd {
            "run" => {
                if let Some(o) = out {
                    wf.output = o.display().to_string();
                }
                run_walled(&wf, force, quiet, every, stop_after)
            }
            "scene" => {
                print!("{}", wf.to_toml());
                Ok(())
            }
            other => Err(format!("unknown command {other}\n{USAGE}")),
        };
    }
    if kind != "biaxial" {
        return Err(format!("unknown scene kind {kind:?}: biaxial or walled"));
    }
    let mut sf = match (&file, &text) {
        (Some(f), Some(text)) => {
            SceneFile::parse(text).map_err(|e| format!("{}: {e}", f.display()))?
        }
        _ if quick => SceneFile::quick(),
        _ => SceneFile::default(),
    };
    if file.is_some() && quick {
        return Err("--quick replaces the scene file; give one or the other".into());
    }
    match cmd {
        "run" => {
            if let Some(o) = out {
                sf.output = o.display().to_string();
            }
            run(&sf, force, quiet, every, stop_after)
        }
        "scene" => {
            print!("{}", sf.to_toml());
            Ok(())
        }
        "-h" | "--help" | "help" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown command {other}\n{USAGE}")),
    }
}

/// An option's value: the next argument, unless it is missing or is
/// itself an option (`--out --quiet` is a missing folder, not a folder
/// named `--quiet`).
fn operand(v: Option<&String>, missing: &str) -> Result<String, String> {
    match v {
        Some(v) if !v.starts_with("--") => Ok(v.clone()),
        _ => Err(missing.to_string()),
    }
}

/// The value of `--jobs`: a positive count.
fn job_count(v: Option<&String>) -> Result<usize, String> {
    let v = operand(v, "--jobs needs a count")?;
    v.parse()
        .ok()
        .filter(|j: &usize| *j > 0)
        .ok_or(format!("--jobs {v}: not a positive count"))
}

fn prepare_output(dir: &Path, force: bool) -> Result<(), String> {
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map(|mut d| d.next().is_none())
            .unwrap_or(false);
        if !empty && !force {
            return Err(format!(
                "output folder {} exists and is not empty; pass --force to write over it or choose another with --out",
                dir.display()
            ));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))
}

fn banner(sf: &SceneFile, dir: &Path) {
    println!(
        "dem2d {}: {} disks ({}-{} D50), kn = {:e}, kt = {:e}, mu = {}, output in {}",
        env!("CARGO_PKG_VERSION"),
        sf.particles.count,
        sf.particles.d_min,
        sf.particles.d_max,
        sf.contact.kn,
        sf.contact.kt,
        sf.contact.mu,
        dir.display()
    );
}

/// Snapshot files as they finish, checkpoints, the early stop.
fn control<'c>(
    on_snapshot: &'c mut dyn FnMut(&snapshot::Analysis) -> Result<Vec<String>, String>,
    on_checkpoint: &'c mut dyn FnMut(&[u8]) -> Result<(), String>,
    every: u64,
    stop_after: Option<u64>,
) -> experiment::Control<'c> {
    experiment::Control {
        on_snapshot,
        on_checkpoint,
        checkpoint_every: every,
        stop_after,
    }
}

fn snapshot_writer<'a>(
    dir: &'a Path,
    sf: &'a SceneFile,
) -> impl FnMut(&snapshot::Analysis) -> Result<Vec<String>, String> + 'a {
    move |a| {
        let name = format!("snapshot_{:.4}pct", 100.0 * a.start.strain);
        let mut sd = dir.join(&name);
        let strain = if a.velocities {
            sd = sd.join("velocity");
            format!("velocities at strain {:.4} %", 100.0 * a.start.strain)
        } else {
            format!(
                "strain {:.3} % to {:.3} %",
                100.0 * a.start.strain,
                100.0 * a.end_strain
            )
        };
        std::fs::create_dir_all(&sd).map_err(|e| format!("{}: {e}", sd.display()))?;
        write_snapshot(&sd, a, sf.snapshots.beta_degrees, &strain)?;
        Ok(snapshot_lines(a))
    }
}

fn checkpoint_writer(dir: &Path) -> impl FnMut(&[u8]) -> Result<(), String> + '_ {
    move |bytes| {
        // Written beside and renamed: a crash never leaves half a checkpoint.
        let tmp = dir.join("checkpoint.bin.tmp");
        std::fs::write(&tmp, bytes).map_err(|e| format!("{}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, dir.join("checkpoint.bin")).map_err(|e| format!("checkpoint: {e}"))
    }
}

fn run(
    sf: &SceneFile,
    force: bool,
    quiet: bool,
    every: u64,
    stop_after: Option<u64>,
) -> Result<(), String> {
    let dir = PathBuf::from(&sf.output);
    experiment::preflight(sf)?;
    prepare_output(&dir, force)?;
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    output::write(&dir, "scene.toml", &sf.to_toml()).map_err(io)?;
    let t0 = Instant::now();
    if !quiet {
        banner(sf, &dir);
    }
    let mut bar = Bar {
        bar: None,
        quiet,
        t0,
    };
    let mut snap = snapshot_writer(&dir, sf);
    let mut ckpt = checkpoint_writer(&dir);
    let mut ctl = control(&mut snap, &mut ckpt, every, stop_after);
    let o = experiment::run(sf, &mut bar, &mut ctl)?;
    finish(sf, &dir, o.as_ref(), t0, quiet)
}

/// Runs the biaxial scene `sf` to its end without checkpoints, writing its
/// outputs as `dem2d run` does; returns the loading and every snapshot's
/// analysis (for `dem2d reproduce`).
fn run_keeping(sf: &SceneFile, quiet: bool) -> Result<(Loading, Vec<snapshot::Analysis>), String> {
    let dir = PathBuf::from(&sf.output);
    prepare_output(&dir, true)?;
    output::write(&dir, "scene.toml", &sf.to_toml())
        .map_err(|e| format!("writing into {}: {e}", dir.display()))?;
    let t0 = Instant::now();
    let mut bar = Bar {
        bar: None,
        quiet,
        t0,
    };
    let mut kept = Vec::new();
    let mut write = snapshot_writer(&dir, sf);
    let mut snap = |a: &snapshot::Analysis| {
        kept.push(a.clone());
        write(a)
    };
    let mut never = |_: &[u8]| Ok(());
    let mut ctl = control(&mut snap, &mut never, 0, None);
    let o = experiment::run(sf, &mut bar, &mut ctl)?.ok_or("the run stopped early")?;
    finish(sf, &dir, Some(&o), t0, true)?;
    Ok((o, kept))
}

fn resume_run(dir: &Path, stop_after: Option<u64>, quiet: bool) -> Result<(), String> {
    let text = std::fs::read_to_string(dir.join("scene.toml"))
        .map_err(|e| format!("{}: {e}", dir.join("scene.toml").display()))?;
    if scene_kind(&text)? == "walled" {
        let mut wf = WalledFile::parse(&text)?;
        // The folder may have moved since the run started.
        wf.output = dir.display().to_string();
        let bytes = std::fs::read(dir.join("checkpoint.bin"))
            .map_err(|e| format!("{}: {e}", dir.join("checkpoint.bin").display()))?;
        let l = walled_checkpoint::decode(&wf, &bytes)?;
        if !quiet {
            walled_banner(&wf);
            println!("resuming after increment {}", l.run.done);
        }
        let mut bar = Bar {
            bar: None,
            quiet,
            t0: Instant::now(),
        };
        return shear_walled(&wf, l, &mut bar, 100, stop_after, quiet);
    }
    let sf = SceneFile::parse(&text)?;
    let bytes = std::fs::read(dir.join("checkpoint.bin"))
        .map_err(|e| format!("{}: {e}", dir.join("checkpoint.bin").display()))?;
    let t0 = Instant::now();
    let l = experiment::resume(&sf, &bytes)?;
    if !quiet {
        banner(&sf, dir);
        println!("resuming after increment {}", l.run.done);
    }
    let mut bar = Bar {
        bar: None,
        quiet,
        t0,
    };
    let mut snap = snapshot_writer(dir, &sf);
    let mut ckpt = checkpoint_writer(dir);
    let mut ctl = control(&mut snap, &mut ckpt, 100, stop_after);
    let open = vec![None; sf.snapshots.strains.len()];
    let o = experiment::load(&sf, l, open, &mut bar, &mut ctl)?;
    finish(&sf, dir, o.as_ref(), t0, quiet)
}

fn finish(
    sf: &SceneFile,
    dir: &Path,
    o: Option<&Loading>,
    t0: Instant,
    quiet: bool,
) -> Result<(), String> {
    let Some(o) = o else {
        if !quiet {
            println!(
                "checkpoint in {}; continue with: dem2d run --resume {}",
                dir.display(),
                dir.display()
            );
        }
        return Ok(());
    };
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    let wall = t0.elapsed().as_secs_f64();
    output::write(dir, "series.csv", &output::series_csv(o)).map_err(io)?;
    charts::stress_strain(o, sf, &dir.join("stress_strain.svg"))?;
    let summary = summary(sf, o, wall);
    output::write(dir, "summary.txt", &summary).map_err(io)?;
    if !quiet {
        print!("{summary}");
    }
    Ok(())
}

fn snapshot_lines(a: &snapshot::Analysis) -> Vec<String> {
    let [nodes, edges, cells, rattlers] = a.counts;
    let what = if a.velocities {
        format!(
            "velocities during the increment after {:.3} %",
            100.0 * a.start.strain
        )
    } else {
        format!(
            "snapshot {:.3} % to {:.3} %",
            100.0 * a.start.strain,
            100.0 * a.end_strain
        )
    };
    let mut v = vec![format!(
        "{what}: {} load-bearing particles ({} rattlers), {} contacts, {} void cells",
        nodes, rattlers, edges, cells
    )];
    let l = a.mean_gradient;
    v.push(format!(
        "    mean {} gradient [[{:.3e}, {:.3e}], [{:.3e}, {:.3e}]]",
        if a.velocities {
            "velocity"
        } else {
            "displacement"
        },
        l[(0, 0)],
        l[(0, 1)],
        l[(1, 0)],
        l[(1, 1)]
    ));
    for (k, val) in &a.structures {
        v.push(format!("    {k} = {val:.4}"));
    }
    v.extend(fabric_lines(a));
    v
}

/// The summary's fabric lines (the full list is in `fabric.csv`).
fn fabric_lines(a: &snapshot::Analysis) -> Vec<String> {
    let get = |k: &str| a.fabric.iter().find(|(n, _)| n == k).map(|(_, v)| *v);
    let mut v = Vec::new();
    if let (Some(dc), Some(bf), Some(e2)) = (
        get("contact_anisotropy_dc"),
        get("force_anisotropy_Bf"),
        get("sff_eq2_error_over_p"),
    ) {
        v.push(format!(
            "    fabric: contact anisotropy d^c = {dc:.4}, force anisotropy B^f = {bf:.4}, stress-force-fabric (eq. 2) error {e2:.4} p"
        ));
    }
    if let (Some(e), Some(wp), Some(wv), Some(df)) = (
        get("void_ratio_cells"),
        get("particle_coordination"),
        get("cell_coordination"),
        get("cell_fabric_anisotropy_dF"),
    ) {
        v.push(format!(
            "    void cells: void ratio {e:.4}, coordination {wp:.3} (particles) {wv:.3} (cells), cell fabric anisotropy d^F = {df:.4}"
        ));
    }
    v
}

/// The tables, VTK files and maps of one analysis into `sd`.
fn write_snapshot(sd: &Path, a: &snapshot::Analysis, beta: f64, label: &str) -> Result<(), String> {
    let io = |e: std::io::Error| format!("writing into {}: {e}", sd.display());
    let h = a.start.h;
    let cell = format!(
        "h11,h12,h21,h22,periodic\n{:.17e},{:.17e},{:.17e},{:.17e},{}\n",
        h[(0, 0)],
        h[(0, 1)],
        h[(1, 0)],
        h[(1, 1)],
        a.start.periodic as u8
    );
    output::write(sd, "cell.csv", &cell).map_err(io)?;
    output::write(sd, "cells.csv", &output::cells_csv(a)).map_err(io)?;
    output::write(sd, "cell_vertices.csv", &output::cell_vertices_csv(a)).map_err(io)?;
    output::write(sd, "particles.csv", &output::particles_csv(a)).map_err(io)?;
    output::write(sd, "fabric.csv", &output::fabric_csv(a)).map_err(io)?;
    output::write(sd, "cells.vtk", &output::cells_vtk(a)).map_err(io)?;
    output::write(sd, "particles.vtk", &output::particles_vtk(a)).map_err(io)?;
    charts::cell_map(
        a,
        &|c| a.cells[c].slip[0],
        &format!("Slip deviations beta+ = {beta} deg, {label}"),
        &sd.join("slip_plus.svg"),
    )?;
    charts::cell_map(
        a,
        &|c| a.cells[c].slip[1],
        &format!("Slip deviations beta- = {beta} deg, {label}"),
        &sd.join("slip_minus.svg"),
    )?;
    charts::cell_map(
        a,
        &|c| a.cells[c].d_ratio,
        &format!("|D_i| / |D|, {label}"),
        &sd.join("deformation.svg"),
    )?;
    charts::spin_map(a, &sd.join("rotation.svg"))
}

fn summary(sf: &SceneFile, o: &Loading, wall: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# dem2d run summary");
    let _ = writeln!(
        s,
        "disks {} (sample D50 {:.4}), dt = {:.4e} = {} of the pair critical step {:.4e}",
        sf.particles.count, o.d50, o.dt, sf.integration.dt_fraction, o.dt_critical
    );
    let c = &o.compacted;
    let _ = writeln!(
        s,
        "compacted (mu = {}): void ratio {:.4}, p = {:.4e} (p/kn = {:.2e}), coordination {:.3}, converged {}",
        sf.compaction.mu, c.void_ratio, c.pressure, c.pressure / sf.contact.kn, c.coordination, c.converged
    );
    let h = &o.held;
    let _ = writeln!(
        s,
        "with mu = {}: void ratio {:.4}, p0 = {:.4e}, coordination {:.3}, converged {}",
        sf.contact.mu, h.void_ratio, o.run.p0, h.coordination, h.converged
    );
    if let Some(last) = o.series.last() {
        let dev = |r: &dem2d::protocol::IncrementRecord| o.deviator(r);
        let peak = o.series.iter().map(dev).fold(f64::MIN, f64::max);
        let band = o.series.iter().map(|r| r.lateral_error).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "loading: {} increments to {:.3} %, (s22 - s11)/p0 from {:.4} to {:.4}, peak {:.4}, volumetric strain {:.3} %",
            o.series.len() - 1,
            100.0 * last.strain_vertical,
            dev(&o.series[0]),
            dev(last),
            peak,
            100.0 * last.strain_volumetric
        );
        // Tangent stiffness d((s22 - s11)/p0)/d(strain) around the papers'
        // two states, against the initial one: elastic means a ratio near 1.
        if let Some(t0) = o.initial_tangent() {
            let mut line =
                format!("tangent stiffness (s22 - s11)/p0 per unit strain: initial {t0:.4e}");
            for e in [2e-4, 5e-3] {
                if let Some(t) = o.tangent(e) {
                    line += &format!(
                        ", at {:.2} %: {:.4e} ({:.3} of initial)",
                        100.0 * e,
                        t,
                        t / t0
                    );
                }
            }
            let _ = writeln!(s, "{line}");
        }
        let _ = writeln!(
            s,
            "lateral stress held within {:.3} % of p0 at every increment end; {} increments hit the step cap",
            100.0 * band,
            o.series[1..].iter().filter(|r| !r.converged).count()
        );
    }
    for line in &o.snapshot_lines {
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(s, "{} steps in {:.1} s", o.steps, wall);
    s
}

/// The `kind` of a scene file's text: `biaxial` when it names none.
fn scene_kind(text: &str) -> Result<String, String> {
    let v: toml::Value = toml::from_str(text).map_err(|e| format!("scene file: {e}"))?;
    match v.get("kind") {
        None => Ok("biaxial".into()),
        Some(toml::Value::String(k)) if k == "walled" => Ok(k.clone()),
        Some(k) => Err(format!(
            "scene file: kind = {k}: must be \"walled\" (or absent for the biaxial scene)"
        )),
    }
}

fn walled_banner(wf: &WalledFile) {
    println!(
        "dem2d {}: walled specimen of Li et al., mu = {}, {}-gon of {:.3e} m^2, output in {}",
        env!("CARGO_PKG_VERSION"),
        wf.contact.mu,
        wf.sides(),
        wf.specimen.area,
        wf.output
    );
}

fn run_walled(
    wf: &WalledFile,
    force: bool,
    quiet: bool,
    every: u64,
    stop_after: Option<u64>,
) -> Result<(), String> {
    let t0 = Instant::now();
    let dir = PathBuf::from(&wf.output);
    prepare_output(&dir, force)?;
    output::write(&dir, "scene.toml", &wf.to_toml())
        .map_err(|e| format!("writing into {}: {e}", dir.display()))?;
    if !quiet {
        walled_banner(wf);
    }
    let mut bar = Bar {
        bar: None,
        quiet,
        t0,
    };
    let l = walled::prepare(wf, &mut bar)?;
    // The prepared specimen is checkpointed before its first increment:
    // deposition and consolidation are a third of a run.
    if every > 0 || stop_after == Some(0) {
        checkpoint_writer(&dir)(&walled_checkpoint::encode(wf, &l)?)?;
        if stop_after == Some(0) {
            if !quiet {
                println!(
                    "prepared specimen checkpointed in {}; continue with: dem2d run --resume {}",
                    dir.display(),
                    dir.display()
                );
            }
            return Ok(());
        }
    }
    shear_walled(wf, l, &mut bar, every, stop_after, quiet)
}

/// Shears a prepared or resumed walled run with checkpoints, and writes
/// its outputs when it ends.
fn shear_walled(
    wf: &WalledFile,
    l: walled::WalledLoading,
    obs: &mut dyn experiment::Observer,
    every: u64,
    stop_after: Option<u64>,
    quiet: bool,
) -> Result<(), String> {
    let dir = PathBuf::from(&wf.output);
    let mut ckpt = checkpoint_writer(&dir);
    let mut ctl = walled::Control {
        on_checkpoint: &mut ckpt,
        checkpoint_every: every,
        stop_after,
    };
    let Some(o) = walled::shear(wf, l, obs, &mut ctl)? else {
        if !quiet {
            println!(
                "checkpoint in {}; continue with: dem2d run --resume {}",
                dir.display(),
                dir.display()
            );
        }
        return Ok(());
    };
    let summary = write_walled(wf, &o)?;
    if !quiet {
        print!("{summary}");
    }
    Ok(())
}

/// Writes a finished walled run's files into its output folder; returns
/// the summary.
fn write_walled(wf: &WalledFile, o: &walled::WalledOutcome) -> Result<String, String> {
    let dir = PathBuf::from(&wf.output);
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    output::write(&dir, "series.csv", &walled::series_csv(o)).map_err(io)?;
    let label = format!("mu = {}", wf.contact.mu);
    walled_charts::response(&[(label.clone(), o)], &dir.join("response.svg"))?;
    walled_charts::anisotropy(&[(label.clone(), o)], &dir.join("anisotropy.svg"))?;
    walled_cell_figures::write(&dir, &[(label, o)])?;
    walled_charts::force_chains(
        &o.networks[0],
        &format!("Contact forces before shearing, mu = {}", wf.contact.mu),
        &dir.join("force_chains_initial.svg"),
    )?;
    walled_charts::force_chains(
        &o.networks[1],
        &format!(
            "Contact forces at eps_q = {:.1} %, mu = {}",
            100.0 * o.series.last().map(|r| r.eps_q).unwrap_or(0.0),
            wf.contact.mu
        ),
        &dir.join("force_chains_final.svg"),
    )?;
    let summary = walled::summary(wf, o, o.seconds.iter().sum());
    output::write(&dir, "summary.txt", &summary).map_err(io)?;
    Ok(summary)
}

/// Runs one walled specimen into its output folder (created) and writes
/// its files, without checkpoints; returns the outcome (the sweep's job).
fn run_walled_into(
    wf: &WalledFile,
    obs: &mut dyn experiment::Observer,
) -> Result<walled::WalledOutcome, String> {
    let dir = PathBuf::from(&wf.output);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    output::write(&dir, "scene.toml", &wf.to_toml())
        .map_err(|e| format!("writing into {}: {e}", dir.display()))?;
    let o = walled::run(wf, obs)?;
    write_walled(wf, &o)?;
    Ok(o)
}

/// `dem2d sweep [SCENE.toml] [--quick] [--out DIR] [--jobs N] [--mu LIST]`.
fn sweep_main(args: &[String]) -> Result<(), String> {
    let mut it = args.iter();
    let (mut quick, mut force, mut quiet) = (false, false, false);
    let mut out: Option<PathBuf> = None;
    let mut jobs = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut mus: Option<Vec<f64>> = None;
    let mut file: Option<PathBuf> = None;
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--force" => force = true,
            "--quiet" => quiet = true,
            "--out" => out = Some(operand(it.next(), "--out needs a folder")?.into()),
            "--jobs" => jobs = job_count(it.next())?,
            "--mu" => {
                let v = it.next().ok_or("--mu needs a list such as 0,0.5,10")?;
                let list: Result<Vec<f64>, _> = v.split(',').map(str::parse::<f64>).collect();
                let list = list.map_err(|_| format!("--mu {v}: not a list of numbers"))?;
                if list.is_empty() || list.iter().any(|m| !(m.is_finite() && *m >= 0.0)) {
                    return Err(format!("--mu {v}: each friction must be >= 0 and finite"));
                }
                mus = Some(list);
            }
            "-h" | "--help" => {
                println!("{USAGE}");
                return Ok(());
            }
            s if s.starts_with("--") => return Err(format!("sweep: unknown option {s}\n{USAGE}")),
            s if file.is_none() => file = Some(s.into()),
            s => return Err(format!("sweep: more than one scene file ({s})")),
        }
    }
    if file.is_some() && quick {
        return Err("--quick replaces the scene file; give one or the other".into());
    }
    let base = match &file {
        Some(f) => {
            let t = std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?;
            WalledFile::parse(&t).map_err(|e| format!("{}: {e}", f.display()))?
        }
        None if quick => WalledFile::quick(),
        None => WalledFile::default(),
    };
    let mus = mus.unwrap_or_else(|| {
        if quick {
            vec![0.0, 0.5]
        } else {
            sweep::PAPER_MU.to_vec()
        }
    });
    let dir = out.unwrap_or_else(|| sweep::default_dir(quick));
    sweep::run(&base, &mus, jobs, &dir, force, quiet).map(|_| ())
}

//! `dem2d`: the experiments of the seeds end to end.
//!
//! ```text
//! dem2d run [SCENE.toml] [--quick] [--out DIR] [--force] [--quiet]
//! dem2d scene [--quick]        print the default scene file
//! dem2d study speed-accuracy [--out DIR] [--quick]
//! ```

mod charts;
mod experiment;
mod output;
mod scene_file;
mod snapshot;
mod study;

use experiment::{Observer, Outcome};
use indicatif::{ProgressBar, ProgressStyle};
use scene_file::SceneFile;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage:
  dem2d run [SCENE.toml] [--quick] [--out DIR] [--force] [--quiet]
      Prepares, compacts and compresses the sample of the scene file (the
      seeds' 4008-disk scene by default; --quick: 1000 disks) and writes the
      series, snapshots, charts, maps and VTK files into the output folder.
      An existing output folder is only reused with --force.
  dem2d scene [--quick]
      Prints the default scene file (every field, with its default).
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
    let mut file: Option<PathBuf> = None;
    let (mut quick, mut force, mut quiet) = (false, false, false);
    let mut out: Option<PathBuf> = None;
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--force" => force = true,
            "--quiet" => quiet = true,
            "--out" => out = Some(it.next().ok_or("--out needs a folder")?.into()),
            s if s.starts_with("--") => return Err(format!("unknown option {s}\n{USAGE}")),
            s => {
                if file.replace(s.into()).is_some() {
                    return Err(format!("more than one scene file\n{USAGE}"));
                }
            }
        }
    }
    let mut sf = match &file {
        Some(f) => {
            let text = std::fs::read_to_string(f).map_err(|e| format!("{}: {e}", f.display()))?;
            SceneFile::parse(&text).map_err(|e| format!("{}: {e}", f.display()))?
        }
        None if quick => SceneFile::quick(),
        None => SceneFile::default(),
    };
    if file.is_some() && quick {
        return Err("--quick replaces the scene file; give one or the other".into());
    }
    match cmd {
        "run" => {
            if let Some(o) = out {
                sf.output = o.display().to_string();
            }
            run(&sf, force, quiet)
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

fn run(sf: &SceneFile, force: bool, quiet: bool) -> Result<(), String> {
    let dir = PathBuf::from(&sf.output);
    prepare_output(&dir, force)?;
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    output::write(&dir, "scene.toml", &sf.to_toml()).map_err(io)?;
    let t0 = Instant::now();
    if !quiet {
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
    let mut bar = Bar {
        bar: None,
        quiet,
        t0,
    };
    let o = experiment::run(sf, &mut bar)?;
    let wall = t0.elapsed().as_secs_f64();
    output::write(&dir, "series.csv", &output::series_csv(&o)).map_err(io)?;
    charts::stress_strain(&o, &dir.join("stress_strain.svg"))?;
    for a in &o.snapshots {
        let name = format!("snapshot_{:.4}pct", 100.0 * a.start.strain);
        let sd = dir.join(&name);
        std::fs::create_dir_all(&sd).map_err(io)?;
        output::write(&sd, "cells.csv", &output::cells_csv(a)).map_err(io)?;
        output::write(&sd, "particles.csv", &output::particles_csv(a)).map_err(io)?;
        output::write(&sd, "cells.vtk", &output::cells_vtk(a)).map_err(io)?;
        output::write(&sd, "particles.vtk", &output::particles_vtk(a)).map_err(io)?;
        let strain = format!(
            "{:.3} % to {:.3} %",
            100.0 * a.start.strain,
            100.0 * a.end_strain
        );
        let beta = sf.snapshots.beta_degrees;
        charts::cell_map(
            a,
            &|c| a.cells[c].slip[0],
            &format!("Slip deviations beta+ = {beta} deg, strain {strain}"),
            &sd.join("slip_plus.svg"),
        )?;
        charts::cell_map(
            a,
            &|c| a.cells[c].slip[1],
            &format!("Slip deviations beta- = {beta} deg, strain {strain}"),
            &sd.join("slip_minus.svg"),
        )?;
        charts::cell_map(
            a,
            &|c| a.cells[c].d_ratio,
            &format!("|D_i| / |D|, strain {strain}"),
            &sd.join("deformation.svg"),
        )?;
        charts::spin_map(a, &sd.join("rotation.svg"))?;
    }
    let summary = summary(sf, &o, wall);
    output::write(&dir, "summary.txt", &summary).map_err(io)?;
    if !quiet {
        print!("{summary}");
    }
    Ok(())
}

fn summary(sf: &SceneFile, o: &Outcome, wall: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# dem2d run summary");
    let _ = writeln!(
        s,
        "disks {} (sample D50 {:.4}), dt = {:.4e} = {} of the critical step {:.4e}",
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
        sf.contact.mu, h.void_ratio, o.p0, h.coordination, h.converged
    );
    if let Some(last) = o.series.last() {
        let dev =
            |r: &dem2d::protocol::IncrementRecord| (r.stress[(0, 0)] - r.stress[(1, 1)]) / o.p0;
        let peak = o.series.iter().map(dev).fold(f64::MIN, f64::max);
        let band = o.series.iter().map(|r| r.lateral_error).fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "loading: {} increments to {:.3} %, final (s22 - s11)/p0 = {:.4}, peak {:.4}, volumetric strain {:.3} %",
            o.series.len(),
            100.0 * last.strain_vertical,
            dev(last),
            peak,
            100.0 * last.strain_volumetric
        );
        let _ = writeln!(
            s,
            "lateral stress held within {:.3} % of p0 at every increment end; {} increments hit the step cap",
            100.0 * band,
            o.series.iter().filter(|r| !r.converged).count()
        );
    }
    for a in &o.snapshots {
        let [nodes, edges, cells, rattlers] = a.counts;
        let _ = writeln!(
            s,
            "snapshot {:.3} % to {:.3} %: {} load-bearing particles ({} rattlers), {} contacts, {} void cells",
            100.0 * a.start.strain,
            100.0 * a.end_strain,
            nodes,
            rattlers,
            edges,
            cells
        );
        let l = a.mean_gradient;
        let _ = writeln!(
            s,
            "    mean displacement gradient [[{:.3e}, {:.3e}], [{:.3e}, {:.3e}]]",
            l[(0, 0)],
            l[(0, 1)],
            l[(1, 0)],
            l[(1, 1)]
        );
        for (k, v) in &a.structures {
            let _ = writeln!(s, "    {k} = {v:.4}");
        }
    }
    let _ = writeln!(s, "{} steps in {:.1} s", o.steps, wall);
    s
}

//! `dem2d sweep`: the friction sweep of Li et al., one walled specimen per
//! friction coefficient, run side by side on the machine's cores, each with
//! its own progress bar, then the sweep's table and figures (Figs. 1 and 2).

use crate::experiment::Observer;
use crate::walled::WalledOutcome;
use crate::walled_file::WalledFile;
use indicatif::{MultiProgress, ProgressBar, ProgressStyle};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// The paper's friction coefficients.
pub const PAPER_MU: [f64; 6] = [0.0, 0.1, 0.2, 0.5, 1.0, 10.0];

/// One specimen's result: its outcome and wall-clock seconds, or why it
/// failed.
type Outcome = Result<(WalledOutcome, f64), String>;

/// One specimen's progress line in a shared display.
struct Line {
    multi: Option<MultiProgress>,
    bar: Option<ProgressBar>,
    label: String,
    t0: Instant,
    log: Arc<Mutex<Vec<String>>>,
}

impl Observer for Line {
    fn phase(&mut self, name: &str, total: u64) {
        let Some(m) = &self.multi else { return };
        let b = if total > 0 {
            ProgressBar::new(total).with_style(
                ProgressStyle::with_template(
                    "{prefix:>10} {msg:<40!} [{bar:25}] {pos}/{len} ({elapsed}, eta {eta})",
                )
                .expect("template")
                .progress_chars("=> "),
            )
        } else {
            ProgressBar::new_spinner().with_style(
                ProgressStyle::with_template("{prefix:>10} {msg:<40!} {spinner} {pos} ({elapsed})")
                    .expect("template"),
            )
        };
        let b = m.add(b);
        b.set_prefix(self.label.clone());
        b.set_message(name.to_string());
        if let Some(old) = self.bar.replace(b) {
            old.finish_and_clear();
        }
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
        let line = format!(
            "[{:7.1} s] {}: {summary}",
            self.t0.elapsed().as_secs_f64(),
            self.label
        );
        if let Some(m) = &self.multi {
            let _ = m.println(&line);
        }
        self.log.lock().expect("log").push(line);
    }
}

/// The scene of one friction: the base file with `mu` (and its polygon
/// chosen by friction unless the file fixes it), output in `dir`.
fn scene_for(base: &WalledFile, mu: f64, dir: &Path) -> WalledFile {
    let mut wf = base.clone();
    wf.contact.mu = mu;
    wf.output = dir.join(format!("mu_{mu}")).display().to_string();
    wf
}

/// Runs the sweep over `mus` with `jobs` specimens at a time into `dir`;
/// returns each friction's outcome and seconds.
pub fn run(
    base: &WalledFile,
    mus: &[f64],
    jobs: usize,
    dir: &Path,
    force: bool,
    quiet: bool,
) -> Result<Vec<(f64, WalledOutcome, f64)>, String> {
    crate::prepare_output(dir, force)?;
    let scenes: Vec<WalledFile> = mus.iter().map(|&mu| scene_for(base, mu, dir)).collect();
    for wf in &scenes {
        wf.validate()
            .map_err(|e| format!("mu = {}: {e}", wf.contact.mu))?;
    }
    let t0 = Instant::now();
    let multi = (!quiet).then(MultiProgress::new);
    let log = Arc::new(Mutex::new(Vec::new()));
    // Largest specimens first (the dodecagon of mu = 10 holds the loosest
    // packing and shears longest), so the last job to start is a short one.
    // Workers take from the end of the queue: sort by increasing friction.
    let mut order: Vec<usize> = (0..scenes.len()).collect();
    order.sort_by(|&a, &b| scenes[a].contact.mu.total_cmp(&scenes[b].contact.mu));
    let queue = Arc::new(Mutex::new(order));
    let results: Arc<Mutex<Vec<Option<Outcome>>>> =
        Arc::new(Mutex::new((0..scenes.len()).map(|_| None).collect()));
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(scenes.len()) {
            let (queue, results, log, multi, scenes) = (
                Arc::clone(&queue),
                Arc::clone(&results),
                Arc::clone(&log),
                multi.clone(),
                &scenes,
            );
            s.spawn(move || loop {
                let next = queue.lock().expect("queue").pop();
                let Some(k) = next else { break };
                let wf = &scenes[k];
                let mut line = Line {
                    multi: multi.clone(),
                    bar: None,
                    label: format!("mu = {}", wf.contact.mu),
                    t0,
                    log: Arc::clone(&log),
                };
                let t = Instant::now();
                let r =
                    crate::run_walled_into(wf, &mut line).map(|o| (o, t.elapsed().as_secs_f64()));
                if let Err(e) = &r {
                    // Said at once, in the specimen's folder, not only at
                    // the end of the sweep.
                    let _ = std::fs::write(Path::new(&wf.output).join("error.txt"), e);
                    line.finish(&format!("FAILED: {e}"));
                }
                results.lock().expect("results")[k] = Some(r);
            });
        }
    });
    let results = Arc::try_unwrap(results)
        .map_err(|_| "sweep: results still shared")?
        .into_inner()
        .map_err(|_| "sweep: a worker panicked")?;
    let mut done: Vec<(f64, WalledOutcome, f64)> = Vec::new();
    let mut failed = Vec::new();
    for (wf, r) in scenes.iter().zip(results) {
        match r {
            Some(Ok((o, secs))) => done.push((wf.contact.mu, o, secs)),
            Some(Err(e)) => failed.push(format!("mu = {}: {e}", wf.contact.mu)),
            None => failed.push(format!("mu = {}: not run", wf.contact.mu)),
        }
    }
    let wall = t0.elapsed().as_secs_f64();
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    crate::output::write(dir, "sweep.csv", &table_csv(&done)).map_err(io)?;
    let runs: Vec<(String, &WalledOutcome)> = done
        .iter()
        .map(|(mu, o, _)| (format!("mu = {mu}"), o))
        .collect();
    if !runs.is_empty() {
        crate::walled_charts::response(&runs, &dir.join("response.svg"))?;
        crate::walled_charts::anisotropy(&runs, &dir.join("anisotropy.svg"))?;
        crate::walled_charts::void_ratio_against_friction(
            &done
                .iter()
                .map(|(mu, o, _)| (*mu, o.void_ratio))
                .collect::<Vec<_>>(),
            &dir.join("void_ratio.svg"),
        )?;
        crate::walled_cell_figures::write(dir, &runs)?;
        crate::walled_cell_figures::against_friction(
            &done.iter().map(|(mu, o, _)| (*mu, o)).collect::<Vec<_>>(),
            &dir.join("structure_against_friction.svg"),
        )?;
    }
    let summary = summary(base, &done, &failed, jobs, wall);
    crate::output::write(dir, "summary.txt", &summary).map_err(io)?;
    if !quiet {
        print!("{summary}");
    }
    if failed.is_empty() {
        Ok(done)
    } else {
        Err(format!(
            "sweep: {} specimens failed:\n{}",
            failed.len(),
            failed.join("\n")
        ))
    }
}

/// Peak and residual stress ratio and the volumetric strain at the end.
pub struct Measures {
    /// Largest eta.
    pub eta_peak: f64,
    /// Mean eta over the last fifth of the deviatoric strain.
    pub eta_residual: f64,
    /// eps_v at the end (compression positive).
    pub eps_v_end: f64,
    /// Largest contraction.
    pub eps_v_max: f64,
    /// eps_q at the end.
    pub eps_q_end: f64,
}

/// The measures of a run's series.
pub fn measures(o: &WalledOutcome) -> Measures {
    let last = o.series.last().expect("a record");
    let eta_peak = o
        .series
        .iter()
        .map(|r| r.measures.eta)
        .fold(f64::MIN, f64::max);
    let tail: Vec<f64> = o
        .series
        .iter()
        .filter(|r| r.eps_q >= 0.8 * last.eps_q)
        .map(|r| r.measures.eta)
        .collect();
    Measures {
        eta_peak,
        eta_residual: tail.iter().sum::<f64>() / tail.len() as f64,
        eps_v_end: last.eps_v,
        eps_v_max: o.series.iter().map(|r| r.eps_v).fold(f64::MIN, f64::max),
        eps_q_end: last.eps_q,
    }
}

/// The friction angle (degrees) of a stress ratio, `asin(eta / 2)`.
pub fn angle(eta: f64) -> f64 {
    (0.5 * eta).clamp(-1.0, 1.0).asin().to_degrees()
}

fn table_csv(done: &[(f64, WalledOutcome, f64)]) -> String {
    let mut s = String::from(
        "mu,sides,disks,void_ratio_before_shearing,coordination_before_shearing,eta_peak,friction_angle_peak_deg,eta_residual,friction_angle_residual_deg,eps_q_end,eps_v_end,eps_v_max_contraction,increments,steps,seconds\n",
    );
    for (mu, o, secs) in done {
        let m = measures(o);
        let _ = writeln!(
            s,
            "{mu},{},{},{:.6},{:.4},{:.6},{:.3},{:.6},{:.3},{:.6},{:.6},{:.6},{},{},{:.1}",
            o.sides,
            o.kept,
            o.void_ratio,
            o.coordination,
            m.eta_peak,
            angle(m.eta_peak),
            m.eta_residual,
            angle(m.eta_residual),
            m.eps_q_end,
            m.eps_v_end,
            m.eps_v_max,
            o.series.len() - 1,
            o.steps.iter().sum::<u64>(),
            secs
        );
    }
    s
}

fn summary(
    base: &WalledFile,
    done: &[(f64, WalledOutcome, f64)],
    failed: &[String],
    jobs: usize,
    wall: f64,
) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# dem2d friction sweep (Li et al.)");
    let _ = writeln!(
        s,
        "specimen area {:.4e} m^2, sheared to eps_q = {} %, {} specimens at a time, {:.1} s in all",
        base.specimen.area,
        100.0 * base.shearing.final_strain,
        jobs,
        wall
    );
    let _ = writeln!(
        s,
        "\n| mu | polygon | disks | e before shearing | peak eta (phi) | residual eta (phi) | eps_v at end | largest contraction | time |"
    );
    let _ = writeln!(s, "|---|---|---|---|---|---|---|---|---|");
    for (mu, o, secs) in done {
        let m = measures(o);
        let _ = writeln!(
            s,
            "| {mu} | {}-gon | {} | {:.4} | {:.3} ({:.1} deg) | {:.3} ({:.1} deg) | {:.2} % | {:.2} % | {:.0} s |",
            o.sides,
            o.kept,
            o.void_ratio,
            m.eta_peak,
            angle(m.eta_peak),
            m.eta_residual,
            angle(m.eta_residual),
            100.0 * m.eps_v_end,
            100.0 * m.eps_v_max,
            secs
        );
    }
    let _ = writeln!(
        s,
        "\nThe paper (Sec. Numerical simulations): friction angle 4.6 deg at mu = 0, about 14 deg at mu = 0.2 and no further gain above; eps_v about 0.2 % at mu = 0, 1 % at mu = 0.2 and 2.8 % (dilation) at mu = 10; the void ratio before shearing grows with mu up to mu = 1 (Fig. 1), mu = 10 close to mu = 1."
    );
    for f in failed {
        let _ = writeln!(s, "FAILED {f}");
    }
    s
}

/// The default output folder of a sweep.
pub fn default_dir(quick: bool) -> PathBuf {
    PathBuf::from(if quick {
        "dem2d-sweep-quick"
    } else {
        "dem2d-sweep"
    })
}

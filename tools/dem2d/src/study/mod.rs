//! `dem2d study speed-accuracy`: what each integrator, time step and
//! quasi-static setting costs, and what it gets right.
//!
//! Every part writes a CSV file and an SVG chart into the output folder:
//!
//! | part | CSV | chart |
//! |---|---|---|
//! | two-disk collision (duration, restitution) | `collision.csv` | `collision_accuracy.svg` |
//! | elastic gas energy drift | `gas_energy.csv` | `gas_energy_drift.svg` |
//! | stability boundaries | `stability_*.csv` | `stability.svg` |
//! | quasi-static stress-strain deviation | `quasistatic.csv`, `quasistatic_curves.csv` | `quasistatic_pareto.svg`, `quasistatic_curves.svg` |
//! | feature costs | `feature_cost.csv` | `feature_cost.svg` |
//! | scaling and memory | `scaling.csv` | `scaling.svg` |
//!
//! and `speed_accuracy.txt` collects the headline numbers. Accuracy is
//! charted against step counts (deterministic); wall times are recorded
//! beside them and, for throughput, are medians of interleaved repeats.

mod collision;
mod features;
pub(crate) mod plot;
mod quasistatic;
mod samples;
mod stability;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Command-line usage of the study.
pub const USAGE: &str = "usage:
  dem2d study speed-accuracy [--out DIR] [--quick] [--quiet] [--only PARTS]
      Runs the speed-against-accuracy study (collisions, gas, stability
      boundaries, quasi-static curves, feature costs, scaling) and writes its
      CSV files and SVG charts into DIR (default docs/charts). --quick runs
      a reduced set of points in well under a minute. --only runs some of
      collision, stability, quasistatic, features (comma-separated); the
      summary file is then speed_accuracy_<parts>.txt.";

/// The parts of the study, for `--only`.
pub const PARTS: [&str; 4] = ["collision", "stability", "quasistatic", "features"];

/// Options of a study run.
#[derive(Clone, Debug)]
pub struct Opts {
    /// Output folder.
    pub out: PathBuf,
    /// Fewer, smaller points.
    pub quick: bool,
    /// No progress lines.
    pub quiet: bool,
    /// Only these parts (empty: all): collision, stability, quasistatic,
    /// features.
    pub only: Vec<String>,
}

impl Opts {
    fn wants(&self, part: &str) -> bool {
        self.only.is_empty() || self.only.iter().any(|p| p == part)
    }
}

/// Entry point: `args` are the words after `study`.
pub fn main(args: &[String]) -> Result<(), String> {
    let mut it = args.iter();
    match it.next().map(String::as_str) {
        Some("speed-accuracy") => {}
        Some("-h") | Some("--help") | None => {
            println!("{USAGE}");
            return Ok(());
        }
        Some(other) => return Err(format!("unknown study {other}\n{USAGE}")),
    }
    let mut o = Opts {
        out: PathBuf::from("docs/charts"),
        quick: false,
        quiet: false,
        only: Vec::new(),
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => o.quick = true,
            "--quiet" => o.quiet = true,
            "--out" => o.out = it.next().ok_or("--out needs a folder")?.into(),
            "--only" => {
                let parts = it.next().ok_or("--only needs a list of parts")?;
                o.only = parts.split(',').map(|p| p.trim().to_string()).collect();
                for p in &o.only {
                    if !PARTS.contains(&p.as_str()) {
                        return Err(format!("unknown part {p}: one of {}", PARTS.join(", ")));
                    }
                }
            }
            s => return Err(format!("unknown argument {s}\n{USAGE}")),
        }
    }
    std::fs::create_dir_all(&o.out).map_err(|e| format!("{}: {e}", o.out.display()))?;
    run(&o)
}

/// Runs every part of the study.
pub fn run(o: &Opts) -> Result<(), String> {
    let t0 = Instant::now();
    let mut log = Log {
        quiet: o.quiet,
        t0,
        summary: String::new(),
    };
    let _ = writeln!(
        log.summary,
        "# dem2d study speed-accuracy{}\nmachine: {}\n",
        if o.quick { " --quick" } else { "" },
        machine()
    );
    if o.wants("collision") {
        collision::run(o, &mut log)?;
    }
    if o.wants("stability") {
        stability::run(o, &mut log)?;
    }
    if o.wants("quasistatic") {
        quasistatic::run(o, &mut log)?;
    }
    if o.wants("features") {
        features::run(o, &mut log)?;
    }
    let _ = writeln!(
        log.summary,
        "\ntotal wall time {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    let name = if o.only.is_empty() {
        "speed_accuracy.txt".to_string()
    } else {
        format!("speed_accuracy_{}.txt", o.only.join("_"))
    };
    write(&o.out, &name, &log.summary)?;
    log.line("done");
    Ok(())
}

/// Progress lines and the summary file.
pub struct Log {
    quiet: bool,
    t0: Instant,
    /// The text of `speed_accuracy.txt`.
    pub summary: String,
}

impl Log {
    /// A progress line (stdout, unless quiet).
    pub fn line(&self, s: &str) {
        if !self.quiet {
            println!("[{:7.1} s] {s}", self.t0.elapsed().as_secs_f64());
        }
    }

    /// A line of the summary, also shown as progress.
    pub fn note(&mut self, s: &str) {
        self.line(s);
        let _ = writeln!(self.summary, "{s}");
    }
}

/// The CPU model and core count, from /proc (Linux) when available.
fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|s| s.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    format!(
        "{cpu}, {cores} cores available, {} {}, one thread",
        std::env::consts::OS,
        std::env::consts::ARCH
    )
}

/// Writes `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> Result<(), String> {
    let p = dir.join(name);
    std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))
}

/// One CSV field.
pub trait Field {
    /// The field's text.
    fn field(&self) -> String;
}

impl Field for f64 {
    fn field(&self) -> String {
        if self.is_nan() {
            "nan".into()
        } else if self.is_infinite() {
            if *self > 0.0 { "inf" } else { "-inf" }.into()
        } else {
            format!("{self:e}")
        }
    }
}

macro_rules! int_field {
    ($($t:ty),*) => {$(
        impl Field for $t {
            fn field(&self) -> String {
                self.to_string()
            }
        }
    )*};
}
int_field!(u32, u64, usize, i64, bool);

impl Field for &str {
    fn field(&self) -> String {
        (*self).to_string()
    }
}

impl Field for String {
    fn field(&self) -> String {
        self.clone()
    }
}

/// A CSV table built row by row.
pub struct Table {
    head: Vec<&'static str>,
    rows: Vec<Vec<String>>,
}

/// A row of [`Field`]s.
#[macro_export]
macro_rules! row {
    ($($x:expr),* $(,)?) => {
        vec![$($crate::study::Field::field(&$x)),*]
    };
}

impl Table {
    /// An empty table with these column names.
    pub fn new(head: &[&'static str]) -> Table {
        Table {
            head: head.to_vec(),
            rows: Vec::new(),
        }
    }

    /// Appends a row (one field per column).
    pub fn push(&mut self, r: Vec<String>) {
        assert_eq!(r.len(), self.head.len(), "row width");
        assert!(r.iter().all(|f| !f.contains(',')), "a field with a comma");
        self.rows.push(r);
    }

    /// The CSV text.
    pub fn text(&self) -> String {
        let mut s = self.head.join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.join(","));
            s.push('\n');
        }
        s
    }

    /// Writes the table to `dir/name`.
    pub fn write(&self, dir: &Path, name: &str) -> Result<(), String> {
        write(dir, name, &self.text())
    }
}

/// Median of `v` (NaN when empty).
pub fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let m = s.len() / 2;
    if s.len() % 2 == 1 {
        s[m]
    } else {
        0.5 * (s[m - 1] + s[m])
    }
}

/// The Pareto front of `(cost, error)` points: indices of the points that no
/// cheaper (or equally cheap) point beats in error, by increasing cost.
/// Points with a non-finite error are skipped.
pub fn pareto(points: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..points.len())
        .filter(|&k| points[k].1.is_finite() && points[k].0.is_finite())
        .collect();
    idx.sort_by(|&a, &b| {
        points[a]
            .0
            .total_cmp(&points[b].0)
            .then(points[a].1.total_cmp(&points[b].1))
    });
    let mut front = Vec::new();
    let mut best = f64::INFINITY;
    for k in idx {
        if points[k].1 < best {
            best = points[k].1;
            front.push(k);
        }
    }
    front
}

/// Maps a kernel status into the study's error text.
pub fn err(what: &'static str) -> impl Fn(dem2d::Status) -> String {
    move |e| format!("{what}: {}", e.as_str())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pareto_keeps_the_cheapest_of_each_error_level() {
        let p = [
            (1.0, 5.0),
            (2.0, 3.0),
            (3.0, 4.0),
            (4.0, 1.0),
            (0.5, f64::NAN),
        ];
        assert_eq!(pareto(&p), vec![0, 1, 3]);
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }
}

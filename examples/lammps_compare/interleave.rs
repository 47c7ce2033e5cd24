//! Interleaved timing (`--interleave K`): both engines in one session each,
//! taking turns in blocks, so that the host's drift (a shared machine's
//! clock and neighbours change over minutes) falls on both alike.
//!
//! For each scene and LAMMPS style, one dem2d scene and one `lmp` process
//! start from the same state. `lmp` reads its input from a pipe (through
//! `stdbuf -oL`, so its screen output arrives line by line) and runs one
//! block per `run B pre no post yes` command; its own "Loop time" is the
//! block's time. dem2d steps its scene `B` steps, timed by the wall clock
//! around the steps alone, as LAMMPS's loop time is. One untimed block of
//! each warms both up (lists built, caches filled); then come `K` pairs of
//! blocks, dem2d first in even pairs and LAMMPS first in odd ones (a linear
//! drift then cancels in pairs of pairs). The ratio of each pair's
//! particle-steps per second is one sample; the median and quartiles of the
//! `K` samples are reported, with the distribution-free 95 % interval of
//! the median (for `K` of a few tens or more).
//!
//! Both engines continue their own trajectories, which part after a few
//! hundred steps (as any two runs of a chaotic system do): the scenes stay
//! alike in the measured statistics (the dense packing stays jammed; the
//! gas is rescaled to its temperature every [`RESCALE_EVERY`] steps in both,
//! which is why `B` is a multiple of it).

use super::{median, timed_steps, Case, Lmp, Opts, RESCALE_EVERY};
use std::fmt::Write as _;
use std::fs;
use std::io::{BufRead, BufReader, Write as _};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};

/// The line `lmp` prints after each command group, to tell where its output
/// for that group ends.
const MARK: &str = "@@dem2d-block-done";

/// An `lmp` process that takes its commands from a pipe.
struct LiveLmp {
    child: Child,
    input: ChildStdin,
    output: BufReader<ChildStdout>,
    /// Neighbor list builds so far.
    builds: u64,
}

impl LiveLmp {
    /// Starts `lmp` with its log at `log` and feeds it `setup`.
    fn start(lmp: &str, setup: &str, log: &Path) -> LiveLmp {
        let mut child = Command::new("stdbuf")
            .args(["-oL", lmp, "-nocite", "-log"])
            .arg(log)
            .env("OMP_NUM_THREADS", "1")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot run stdbuf -oL {lmp}: {e}"));
        let input = child.stdin.take().unwrap();
        let output = BufReader::new(child.stdout.take().unwrap());
        let mut l = LiveLmp {
            child,
            input,
            output,
            builds: 0,
        };
        l.commands(setup);
        l
    }

    /// Sends `cmds` and returns `lmp`'s output up to the mark printed after
    /// them; panics on an error (the lines so far in the message).
    fn commands(&mut self, cmds: &str) -> String {
        writeln!(self.input, "{cmds}\nprint \"{MARK}\"").unwrap();
        self.input.flush().unwrap();
        let mut text = String::new();
        loop {
            let mut line = String::new();
            let n = self.output.read_line(&mut line).unwrap();
            if n == 0 || line.contains("ERROR") {
                panic!("lmp stopped or failed:\n{text}{line}");
            }
            if line.trim_end() == MARK {
                return text;
            }
            text.push_str(&line);
        }
    }

    /// One run of `steps` steps (`pre no` after the first); returns its
    /// loop seconds and neighbor list builds.
    fn run(&mut self, steps: u64, first: bool) -> (f64, u64) {
        let pre = if first { "yes" } else { "no" };
        let out = self.commands(&format!("run {steps} pre {pre} post yes"));
        let (secs, _, s, _, total) = super::loop_time(&out);
        assert_eq!(s, steps, "LAMMPS run length");
        // LAMMPS counts the builds of the whole session.
        let builds = total - self.builds;
        self.builds = total;
        (secs, builds)
    }
}

impl Drop for LiveLmp {
    fn drop(&mut self) {
        let _ = writeln!(self.input, "quit");
        let _ = self.input.flush();
        let _ = self.child.wait();
    }
}

/// The quartiles `(q1, median, q3)` of `v` (medians of the halves).
fn quartiles(v: &[f64]) -> (f64, f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let h = s.len() / 2;
    let mut lo = s[..h.max(1)].to_vec();
    let mut hi = s[s.len() - h.max(1)..].to_vec();
    (median(&mut lo), median(&mut s), median(&mut hi))
}

/// The distribution-free 95 % interval of the median of `v`: its order
/// statistics of ranks `floor(n/2 - 0.98 sqrt(n))` and `ceil(1 + n/2 +
/// 0.98 sqrt(n))` (1-based, clamped to the sample), which cover the median
/// of the distribution with probability about 0.95 whatever its shape.
fn median_interval(v: &[f64]) -> (f64, f64) {
    let mut s = v.to_vec();
    s.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = s.len() as f64;
    let half = 0.98 * n.sqrt();
    let lo = (n / 2.0 - half).floor().max(1.0) as usize;
    let hi = ((1.0 + n / 2.0 + half).ceil() as usize).min(s.len());
    (s[lo - 1], s[hi - 1])
}

/// Runs the interleaved timing of every case and style; writes the medians
/// to `out` and every block to `blocks`, and prints them.
pub fn run(cases: &[Case], o: &Opts, out: &Path, blocks: &Path) {
    let pairs = o.interleave;
    let mut raw = String::from(
        "scene,n,style,pair,block_steps,dem2d_seconds,lammps_seconds,dem2d_pps,lammps_pps,\
         ratio,dem2d_rebuilds,lammps_builds,dem2d_contacts_per_disk\n",
    );
    let mut csv = String::from(
        "scene,n,style,block_steps,dt,pairs,dem2d_pps_median,lammps_pps_median,\
         ratio_q1,ratio_median,ratio_q3,ratio_median_lo95,ratio_median_hi95\n",
    );
    println!(
        "\ninterleaved blocks, {pairs} pairs per scene and style \
         (ratio = dem2d / LAMMPS particle-steps per second of neighbouring blocks):"
    );
    for c in cases {
        // Blocks of about c.steps steps, a multiple of RESCALE_EVERY.
        let b = (c.steps.div_ceil(RESCALE_EVERY) * RESCALE_EVERY).max(RESCALE_EVERY);
        let work = c.n as f64 * b as f64;
        for &style in &o.styles {
            let spec = Lmp::timed(c, style, o, b);
            let stem = o.work.join(format!(
                "interleave_{}_{}_{}",
                c.kind.name(),
                c.n,
                style.name().replace('/', "_")
            ));
            let setup = spec.setup();
            fs::write(stem.with_extension("in"), &setup).unwrap();
            let mut lmp = LiveLmp::start(&o.lmp, &setup, &stem.with_extension("log"));
            let mut sc = c.state.scene(o.skin, o.zeta);
            sc.compute_forces().unwrap();
            // Warm-up blocks, untimed.
            lmp.run(b, true);
            timed_steps(&mut sc, c.dt, b, c.t_gas);
            let (mut ours, mut theirs, mut ratio) = (Vec::new(), Vec::new(), Vec::new());
            for k in 0..pairs {
                let (d, l) = if k % 2 == 0 {
                    let d = timed_steps(&mut sc, c.dt, b, c.t_gas);
                    (d, lmp.run(b, false))
                } else {
                    let l = lmp.run(b, false);
                    (timed_steps(&mut sc, c.dt, b, c.t_gas), l)
                };
                let (pd, pl) = (work / d.0, work / l.0);
                ours.push(pd);
                theirs.push(pl);
                ratio.push(pd / pl);
                writeln!(
                    raw,
                    "{},{},{},{k},{b},{:e},{:e},{pd:e},{pl:e},{:.4},{},{},{:.3}",
                    c.kind.name(),
                    c.n,
                    style.name(),
                    d.0,
                    l.0,
                    pd / pl,
                    d.2,
                    l.1,
                    sc.last_stats().contacts as f64 / c.n as f64
                )
                .unwrap();
                eprintln!(
                    "{} n={} pair {k}: dem2d {pd:.3e}, LAMMPS {} {pl:.3e}, ratio {:.2}",
                    c.kind.name(),
                    c.n,
                    style.name(),
                    pd / pl
                );
            }
            let (q1, rm, q3) = quartiles(&ratio);
            let (lo, hi) = median_interval(&ratio);
            let (pd, pl) = (median(&mut ours), median(&mut theirs));
            writeln!(
                csv,
                "{},{},{},{b},{:e},{pairs},{pd:.4e},{pl:.4e},{q1:.3},{rm:.3},{q3:.3},{lo:.3},{hi:.3}",
                c.kind.name(),
                c.n,
                style.name(),
                c.dt
            )
            .unwrap();
            println!(
                "{:>5} n={:>6} block={b:>5} vs {:<19}: ratio {rm:.2} (quartiles {q1:.2}-{q3:.2}, \
                 95 % interval of the median {lo:.2}-{hi:.2}); medians dem2d {pd:.3e}, LAMMPS {pl:.3e}",
                c.kind.name(),
                c.n,
                style.name()
            );
        }
    }
    fs::write(out, &csv).unwrap();
    fs::write(blocks, &raw).unwrap();
    println!("wrote {} and {}", out.display(), blocks.display());
}

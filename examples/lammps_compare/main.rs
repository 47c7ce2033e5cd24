//! dem2d beside LAMMPS on the same scenes: throughput and agreement.
//!
//! For each size and scene (the dense jammed packing and the driven gas of
//! `benches/step.rs`), the state is built once by dem2d, written as a LAMMPS
//! data file, and both engines start from it: a fresh dem2d scene (no contact
//! history) and `lmp` reading the data file (no history either). Both run the
//! same number of steps with the same dt, one after the other, repeated; the
//! medians of particle-steps per second go to a CSV.
//!
//! Physics in both engines: periodic square cell, disks of density 1
//! (mass `pi r^2`, moment of inertia `m r^2 / 2`: LAMMPS `set density/disc`
//! and `fix nve/sphere disc`), velocity Verlet (`fix nve/sphere`), linear
//! normal spring kn = 1e5 with a dashpot of damping ratio 0.1 on every pair
//! (`cn = 2 zeta sqrt(m_eff kn)`), no tension (`limit_damping`), incremental
//! tangential spring kt = kn capped at mu = 0.5 times the normal force, no
//! tangential dashpot. See `docs/PERFORMANCE.md`, "dem2d beside LAMMPS".
//!
//! The agreement checks (two-disk collision in both engines, forces of the
//! first evaluation of the same dense state) run first; the force checks
//! only on the dense states of at most `--agreement-max` disks (each dumps
//! and compares every force through LAMMPS).
//!
//! Large states are tiled: `k x k` copies of a periodic state of `m` disks
//! in a square cell `k` times wider are a periodic state of `n = k^2 m`
//! disks with the same contacts and the same forces in every copy (building
//! 10^6 disks by `benches/common`'s compression would take about 15
//! minutes). Sizes above 64 000 that are `k^2 m` for a standard size `m`
//! (4 000, 16 000, 64 000; the largest is taken) are tiled automatically,
//! e.g. 1 024 000 = 4 x 4 x 64 000; `--tile-from M` tiles from `M` disks
//! instead and `--tile-from 0` builds every size by `benches/common`.
//! Identifiers (LAMMPS atoms 1..n) run copy by copy, the copies in rows,
//! each in the base's order. The dense copies keep the base's velocities
//! and spins; the gas copies get fresh velocities drawn as `common::gas`
//! draws them (components uniform in [-0.5, 0.5), seeded; spins zero, as
//! there), so that the copies do not move in step. The tiled data file is
//! written again on every run (`<scene>_<n>_tiled_<m>.data`).
//!
//! ```text
//! cargo run --release --example lammps_compare -- [options]
//!   --sizes 4000,16000,64000   disk counts
//!   --scenes dense,gas         the scenes to time: dense, gas, dilute
//!                              (the gas after 30 000 driven steps, built
//!                              once by dem2d and cached)
//!   --repeats 3                alternating repeats (medians are reported)
//!   --particle-steps 3.2e7     particle-steps per timed run (steps = this / n,
//!                              at least --min-steps)
//!   --min-steps 500
//!   --styles granular,hooke    LAMMPS pair styles to time (see below;
//!                              `none`: time dem2d alone)
//!   --skin 0.1                 dem2d Verlet skin (D50 = 1)
//!   --lammps-skin 0.1          LAMMPS `neighbor` skin
//!   --work target/lammps-compare   data files, inputs, logs, cached states
//!   --out docs/charts/lammps_compare.csv   medians and ratios; beside it
//!                              lammps_compare<suffix>_runs.csv (every run)
//!                              and lammps_agreement<suffix>.csv for an out
//!                              name lammps_compare<suffix>.csv (<stem>_runs
//!                              and <stem>_agreement.csv for other names)
//!   --lmp lmp                  the LAMMPS binary
//!   --tile-from M              tile every size from the state of M disks
//!                              (0: never; default: automatic, see above)
//!   --agreement-max 100000     largest dense state of the force checks
//!   --zeta 0.1                 normal damping ratio of the timed scenes
//!                              and of the checks (0: undamped, where
//!                              gran/hooke/history has dem2d's law too)
//!   --interleave 0             K > 0: instead of the repeats, both engines
//!                              take turns in K pairs of blocks of about
//!                              --particle-steps each, one session each
//!                              (see `interleave.rs`); --out gets the
//!                              medians, <stem>_runs.csv every block
//! ```
//!
//! LAMMPS styles: `granular` is `pair_style granular` with `hooke`,
//! `damping tsuji` (whose prefactor `sqrt(m_eff kn)` makes the damping ratio
//! the same on every pair, as in dem2d), `tangential linear_history` and
//! `limit_damping`: the same contact law. `hooke` is the classic
//! `pair_style gran/hooke/history`, whose dashpot is `m_eff gamma_n v_n`
//! with one `gamma_n` for all pairs: it is set for the damping ratio 0.1
//! between two D50 disks, so it matches dem2d only for that pair; it is
//! LAMMPS's leaner loop and is timed as well.

#![allow(missing_docs)]

#[path = "../../benches/common/mod.rs"]
mod common;
mod interleave;

use common::{rescale, temperature, DILUTE_STEPS};
use dem2d::cell::Cell;
use dem2d::contact::LinearCoulomb;
use dem2d::geom::{Real, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// The contact law of both engines.
const KN: Real = 1e5;
const KT: Real = 1e5;
const MU: Real = 0.5;
const ZETA: Real = 0.1;
/// Steps between two temperature rescalings of the gas (as `common`'s).
const RESCALE_EVERY: u64 = common::RESCALE_EVERY as u64;

fn law(zeta: Real) -> LinearCoulomb {
    LinearCoulomb {
        kn: KN,
        kt: KT,
        mu: MU,
        damping_ratio: zeta,
    }
}

/// Step parameters of every dem2d scene here: the law with damping ratio
/// `zeta`, Verlet skin `skin`, nothing else.
fn params(skin: Real, zeta: Real) -> StepParams {
    let mut p = StepParams::new(ContactModel::LinearCoulomb(law(zeta)));
    p.skin = skin;
    p
}

// ---------------------------------------------------------------- options

struct Opts {
    sizes: Vec<usize>,
    repeats: usize,
    particle_steps: f64,
    min_steps: u64,
    styles: Vec<Style>,
    skin: Real,
    lammps_skin: Real,
    work: PathBuf,
    out: PathBuf,
    lmp: String,
    /// `None`: tile large sizes automatically (see [`tiling`]); `Some(0)`:
    /// never tile; `Some(m)`: tile from the state of `m` disks.
    tile_from: Option<usize>,
    /// The force agreement runs on the dense states up to this size.
    agreement_max: usize,
    /// Normal damping ratio of the timed scenes and of the checks.
    zeta: Real,
    /// Pairs of interleaved blocks (0: whole runs, repeated).
    interleave: usize,
    /// The scenes to time.
    scenes: Vec<Kind>,
}

/// Prints the options block of this file's doc comment.
fn print_usage() {
    let doc = include_str!("main.rs");
    let usage = doc
        .lines()
        .skip_while(|l| !l.starts_with("//! ```text"))
        .skip(1)
        .take_while(|l| !l.starts_with("//! ```"));
    for l in usage {
        println!(
            "{}",
            l.trim_start_matches("//!").strip_prefix(' ').unwrap_or("")
        );
    }
}

fn opts() -> Opts {
    let mut o = Opts {
        sizes: vec![4000, 16000, 64000],
        repeats: 3,
        particle_steps: 3.2e7,
        min_steps: 500,
        styles: vec![Style::Granular, Style::Hooke],
        skin: 0.1,
        lammps_skin: 0.1,
        work: PathBuf::from("target/lammps-compare"),
        out: PathBuf::from("docs/charts/lammps_compare.csv"),
        lmp: "lmp".into(),
        tile_from: None,
        agreement_max: 100_000,
        zeta: ZETA,
        interleave: 0,
        scenes: vec![Kind::Dense, Kind::Gas],
    };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut k = 0;
    while k < args.len() {
        let key = args[k].as_str();
        if key == "--help" || key == "-h" {
            print_usage();
            std::process::exit(0);
        }
        let val = args
            .get(k + 1)
            .unwrap_or_else(|| panic!("{key} needs a value"));
        match key {
            "--sizes" => o.sizes = val.split(',').map(|s| s.trim().parse().unwrap()).collect(),
            "--repeats" => o.repeats = val.parse().unwrap(),
            "--particle-steps" => o.particle_steps = val.parse().unwrap(),
            "--min-steps" => o.min_steps = val.parse().unwrap(),
            "--styles" => {
                o.styles = val
                    .split(',')
                    .map(str::trim)
                    // `none`: dem2d alone (agreement checks still run).
                    .filter(|s| !s.is_empty() && *s != "none")
                    .map(|s| match s {
                        "granular" => Style::Granular,
                        "hooke" => Style::Hooke,
                        other => panic!("unknown LAMMPS style {other}"),
                    })
                    .collect()
            }
            "--skin" => o.skin = val.parse().unwrap(),
            "--lammps-skin" => o.lammps_skin = val.parse().unwrap(),
            "--work" => o.work = val.into(),
            "--out" => o.out = val.into(),
            "--lmp" => o.lmp = val.clone(),
            "--tile-from" => o.tile_from = Some(val.parse().unwrap()),
            "--agreement-max" => o.agreement_max = val.parse().unwrap(),
            "--zeta" => o.zeta = val.parse().unwrap(),
            "--interleave" => o.interleave = val.parse().unwrap(),
            "--scenes" => {
                o.scenes = val
                    .split(',')
                    .map(|s| match s.trim() {
                        "dense" => Kind::Dense,
                        "gas" => Kind::Gas,
                        "dilute" => Kind::Dilute,
                        other => panic!("unknown scene {other}"),
                    })
                    .collect()
            }
            _ => panic!("unknown option {key}"),
        }
        k += 2;
    }
    o
}

// ---------------------------------------------------------------- state

/// A scene's state in identifier order, as written to a LAMMPS data file.
#[derive(Clone)]
struct State {
    side: Real,
    x: Vec<Vec2>,
    v: Vec<Vec2>,
    omega: Vec<Real>,
    radius: Vec<Real>,
    density: Real,
}

impl State {
    fn of(sc: &Scene) -> State {
        let n = sc.len();
        let (lx, ly) = sc.cell().widths();
        assert!(
            (lx - ly).abs() <= 1e-12 * lx,
            "the benchmark cells are square"
        );
        let side = lx;
        let mut s = State {
            side,
            x: vec![Vec2::zeros(); n],
            v: vec![Vec2::zeros(); n],
            omega: vec![0.0; n],
            radius: vec![0.0; n],
            density: 0.0,
        };
        let thickness = sc.params().thickness;
        for k in 0..n {
            let id = sc.ids()[k] as usize;
            let r = sc.radii()[k];
            let p = sc.positions()[k] - sc.cell().origin;
            s.x[id] = Vec2::new(wrap(p.x, side), wrap(p.y, side));
            s.v[id] = sc.velocities()[k];
            s.omega[id] = sc.spins()[k];
            s.radius[id] = r;
            let rho = 1.0 / (sc.inverse_masses()[k] * std::f64::consts::PI * r * r * thickness);
            if k == 0 {
                s.density = rho;
            }
            assert!(
                (rho - s.density).abs() <= 1e-12 * rho,
                "LAMMPS `set density/disc` takes one density"
            );
        }
        s
    }

    fn len(&self) -> usize {
        self.x.len()
    }

    /// A fresh dem2d scene of this state (no contact history), with the
    /// damping ratio `zeta`.
    fn scene(&self, skin: Real, zeta: Real) -> Scene<'static> {
        let mut sc = Scene::new(
            Capacities::for_particles(self.len()),
            params(skin, zeta),
            Cell::periodic_rect(self.side, self.side),
        )
        .unwrap();
        for k in 0..self.len() {
            sc.add_disk(&Disk {
                x: self.x[k],
                radius: self.radius[k],
                density: self.density,
                v: self.v[k],
                omega: self.omega[k],
            })
            .unwrap();
        }
        sc
    }

    /// LAMMPS data file, `atom_style sphere` (`id type diameter density x
    /// y z`), with a `Velocities` section (`id vx vy vz wx wy wz`). Numbers
    /// are written in the shortest form that reads back to the same double.
    fn write_data(&self, path: &Path) {
        let mut s = String::new();
        writeln!(
            s,
            "dem2d state: {} disks, periodic square cell\n",
            self.len()
        )
        .unwrap();
        writeln!(s, "{} atoms\n1 atom types\n", self.len()).unwrap();
        writeln!(s, "0 {:e} xlo xhi", self.side).unwrap();
        writeln!(s, "0 {:e} ylo yhi", self.side).unwrap();
        writeln!(s, "-0.5 0.5 zlo zhi\n").unwrap();
        writeln!(s, "Atoms # sphere\n").unwrap();
        for k in 0..self.len() {
            writeln!(
                s,
                "{} 1 {:e} {:e} {:e} {:e} 0",
                k + 1,
                2.0 * self.radius[k],
                self.density,
                self.x[k].x,
                self.x[k].y
            )
            .unwrap();
        }
        writeln!(s, "\nVelocities\n").unwrap();
        for k in 0..self.len() {
            writeln!(
                s,
                "{} {:e} {:e} 0 0 0 {:e}",
                k + 1,
                self.v[k].x,
                self.v[k].y,
                self.omega[k]
            )
            .unwrap();
        }
        fs::write(path, s).unwrap();
    }

    /// `k x k` copies of this periodic state in a square cell `k` times
    /// wider: again a periodic packing, with the same contacts and the same
    /// forces in every copy. Identifiers run copy by copy, the copies in
    /// rows (`a` along x, `b` along y: copy `b k + a` at offset `(a, b)
    /// side` holds identifiers `(b k + a) m ..` in the base's order);
    /// velocities and spins are copied.
    fn tiled(&self, k: usize) -> State {
        let m = self.len();
        let side = k as Real * self.side;
        let mut s = State {
            side,
            x: Vec::with_capacity(k * k * m),
            v: Vec::with_capacity(k * k * m),
            omega: Vec::with_capacity(k * k * m),
            radius: Vec::with_capacity(k * k * m),
            density: self.density,
        };
        for b in 0..k {
            for a in 0..k {
                let off = Vec2::new(a as Real * self.side, b as Real * self.side);
                for i in 0..m {
                    let x = self.x[i] + off;
                    s.x.push(Vec2::new(wrap(x.x, side), wrap(x.y, side)));
                }
                s.v.extend_from_slice(&self.v);
                s.omega.extend_from_slice(&self.omega);
                s.radius.extend_from_slice(&self.radius);
            }
        }
        s
    }

    /// Fresh velocities drawn as `common::gas` draws them (components
    /// uniform in [-0.5, 0.5) from the generator seeded with `seed`, here in
    /// identifier order), spins zero as there.
    fn redraw_velocities(&mut self, seed: u64) {
        let mut rng = common::Rng(seed);
        for k in 0..self.len() {
            self.v[k] = Vec2::new(rng.uniform() - 0.5, rng.uniform() - 0.5);
            self.omega[k] = 0.0;
        }
    }

    /// Reads a data file written by [`State::write_data`].
    fn read_data(path: &Path) -> Option<State> {
        let text = fs::read_to_string(path).ok()?;
        let mut lines = text.lines();
        let mut n = 0usize;
        let mut side = 0.0;
        for l in lines.by_ref() {
            let w: Vec<&str> = l.split_whitespace().collect();
            if w.len() == 2 && w[1] == "atoms" {
                n = w[0].parse().ok()?;
            }
            if w.len() == 4 && w[2] == "xlo" {
                side = w[1].parse().ok()?;
            }
            if l.starts_with("Atoms") {
                break;
            }
        }
        let mut s = State {
            side,
            x: vec![Vec2::zeros(); n],
            v: vec![Vec2::zeros(); n],
            omega: vec![0.0; n],
            radius: vec![0.0; n],
            density: 0.0,
        };
        let mut seen = 0;
        for l in lines.by_ref() {
            if l.starts_with("Velocities") {
                break;
            }
            let w: Vec<Real> = l
                .split_whitespace()
                .filter_map(|t| t.parse().ok())
                .collect();
            if w.len() != 7 {
                continue;
            }
            let k = w[0] as usize - 1;
            s.radius[k] = 0.5 * w[2];
            s.density = w[3];
            s.x[k] = Vec2::new(w[4], w[5]);
            seen += 1;
        }
        for l in lines {
            let w: Vec<Real> = l
                .split_whitespace()
                .filter_map(|t| t.parse().ok())
                .collect();
            if w.len() != 7 {
                continue;
            }
            let k = w[0] as usize - 1;
            s.v[k] = Vec2::new(w[1], w[2]);
            s.omega[k] = w[6];
        }
        (seen == n && n > 0).then_some(s)
    }
}

fn wrap(x: Real, side: Real) -> Real {
    let y = x - side * (x / side).floor();
    if y >= side {
        0.0
    } else {
        y
    }
}

// ---------------------------------------------------------------- scenes

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Dense,
    Gas,
    /// The gas after [`DILUTE_STEPS`] steps driven at its temperature, in
    /// which its compressed start has dissolved (0.2-0.4 contacts per disk
    /// instead of about 1.5).
    Dilute,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Dense => "dense",
            Kind::Gas => "gas",
            Kind::Dilute => "dilute",
        }
    }
}

/// The sizes `benches/common` builds (their states are cached in the work
/// folder by a full run) and large states are tiled from.
const STANDARD: [usize; 3] = [4000, 16000, 64000];

/// Seed of `common::gas`'s velocities, used again for a tiled gas.
const GAS_SEED: u64 = 7;

/// `(m, k)` when the state of `n` disks is made of `k x k` tiles of the
/// state of `m` disks (`n = k^2 m`, k >= 2): `--tile-from M` asks for it
/// (0: never tile); without it, sizes above the largest standard one are
/// tiled from the largest standard size that fits.
fn tiling(n: usize, tile_from: Option<usize>) -> Option<(usize, usize)> {
    let tiles = |m: usize| {
        if m == 0 || n % m != 0 {
            return None;
        }
        let q = n / m;
        let k = (q as f64).sqrt().round() as usize;
        (k * k == q && k >= 2).then_some(k)
    };
    match tile_from {
        Some(0) => None,
        Some(m) if m == n => None,
        Some(m) => {
            let k = tiles(m).unwrap_or_else(|| panic!("{n} disks are not k^2 x {m} (k >= 2)"));
            Some((m, k))
        }
        None if n > STANDARD[STANDARD.len() - 1] => STANDARD
            .iter()
            .rev()
            .find_map(|&m| tiles(m).map(|k| (m, k))),
        None => None,
    }
}

/// The state of a benchmark scene of `n` disks, its data file and how it was
/// made: tiled from a smaller state (see [`tiling`]), or built by
/// `benches/common` once and cached as a data file in the work folder.
fn state(kind: Kind, n: usize, o: &Opts) -> (State, PathBuf, String) {
    let Some((m, k)) = tiling(n, o.tile_from) else {
        return built(kind, n, &o.work);
    };
    let (base, _, how) = built(kind, m, &o.work);
    let t = Instant::now();
    let mut s = base.tiled(k);
    if kind != Kind::Dense {
        // Copies of the gas would move in step: fresh velocities instead.
        s.redraw_velocities(GAS_SEED);
    }
    // Tiling is cheap: redone every time, so the file cannot be stale.
    let path = o.work.join(format!("{}_{n}_tiled_{m}.data", kind.name()));
    s.write_data(&path);
    eprintln!(
        "tiled {} n={n} from {k} x {k} copies of n={m} in {:.1} s",
        kind.name(),
        t.elapsed().as_secs_f64()
    );
    let how = format!(
        "{k} x {k} tiles of the {m}-disk state ({how}){}",
        if kind != Kind::Dense {
            ", fresh velocities"
        } else {
            ""
        }
    );
    (s, path, how)
}

/// The state of `n` disks built by `benches/common` (or read from the cache).
fn built(kind: Kind, n: usize, work: &Path) -> (State, PathBuf, String) {
    let path = work.join(format!("{}_{n}.data", kind.name()));
    if let Some(s) = State::read_data(&path) {
        if s.len() == n {
            return (s, path, "benches/common, cached".into());
        }
    }
    let t = Instant::now();
    let s = match kind {
        Kind::Dense => State::of(&common::dense(n, true)),
        Kind::Gas => State::of(&common::gas(n, true)),
        Kind::Dilute => {
            // The comparison's law (with the same skin whatever `--skin`
            // says, so that the cached state does not depend on it).
            let mut sc = State::of(&common::gas(n, true)).scene(0.1, ZETA);
            common::drive(&mut sc, DILUTE_STEPS);
            eprintln!(
                "dilute n={n}: {} contacts per disk after {DILUTE_STEPS} steps",
                sc.last_stats().contacts as f64 / n as f64
            );
            State::of(&sc)
        }
    };
    s.write_data(&path);
    let secs = t.elapsed().as_secs_f64();
    eprintln!("built {} n={n} in {secs:.1} s", kind.name());
    (s, path, format!("benches/common, built in {secs:.0} s"))
}

// ---------------------------------------------------------------- LAMMPS

#[derive(Clone, Copy, PartialEq, Debug)]
enum Style {
    Granular,
    Hooke,
}

impl Style {
    fn name(self) -> &'static str {
        match self {
            Style::Granular => "granular",
            Style::Hooke => "gran/hooke/history",
        }
    }
}

/// The restitution argument of LAMMPS's `damping tsuji` whose prefactor
/// `1.2728 - 4.2783 e + 11.087 e^2 - 22.348 e^3 + 27.467 e^4 - 18.022 e^5 +
/// 4.8218 e^6` (multiplying `sqrt(m_eff kn)`) equals `2 zeta`: then the
/// dashpot is dem2d's `2 zeta sqrt(m_eff kn)` on every pair. Bisection to
/// the last bit (the polynomial decreases on [0, 1]).
fn tsuji_argument(zeta: Real) -> Real {
    let p = |e: Real| {
        1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * e.powi(3) + 27.467 * e.powi(4)
            - 18.022 * e.powi(5)
            + 4.8218 * e.powi(6)
    };
    let target = 2.0 * zeta;
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if p(mid) > target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let e = 0.5 * (lo + hi);
    assert!((p(e) - target).abs() < 1e-14, "tsuji inversion");
    e
}

/// `gamma_n` of `gran/hooke/history` (dashpot `m_eff gamma_n v_n`) that
/// gives the damping ratio `zeta` between two disks of diameter D50 = 1.
fn hooke_gamma_n(zeta: Real, density: Real) -> Real {
    let m50 = density * std::f64::consts::PI * 0.25;
    let meff = 0.5 * m50;
    2.0 * zeta * (KN / meff).sqrt()
}

struct Lmp<'a> {
    data: &'a Path,
    style: Style,
    /// Normal damping ratio.
    zeta: Real,
    density: Real,
    dt: Real,
    skin: Real,
    /// Temperature to rescale to every [`RESCALE_EVERY`] steps.
    rescale: Option<Real>,
    /// Output every step (thermo), and the thermo columns.
    every_step: Option<&'a str>,
    /// A per-atom force dump after the run.
    dump: Option<&'a Path>,
    steps: u64,
}

impl<'a> Lmp<'a> {
    /// The timed run of `steps` steps of case `c` with `style`, as the
    /// options set it (no per-step output, no dump).
    fn timed(c: &'a Case, style: Style, o: &Opts, steps: u64) -> Lmp<'a> {
        Lmp {
            data: &c.data,
            style,
            zeta: o.zeta,
            density: c.state.density,
            dt: c.dt,
            skin: o.lammps_skin,
            rescale: c.t_gas,
            every_step: None,
            dump: None,
            steps,
        }
    }

    /// The input file: [`Lmp::setup`] and a run of `steps` steps.
    fn script(&self) -> String {
        let mut s = self.setup();
        writeln!(s, "run {}", self.steps).unwrap();
        s
    }

    /// Everything of the input file but the run: the state, the styles,
    /// the fixes and the output.
    fn setup(&self) -> String {
        let mut s = String::new();
        let w = &mut s;
        writeln!(w, "# written by examples/lammps_compare").unwrap();
        writeln!(w, "units lj\ndimension 2\natom_style sphere").unwrap();
        writeln!(w, "boundary p p p\ncomm_modify vel yes").unwrap();
        if self.every_step.is_some() {
            // Per-atom values indexed by id in the thermo variables.
            writeln!(w, "atom_modify map array").unwrap();
        }
        writeln!(w, "read_data {}", self.data.display()).unwrap();
        // read_data gives a sphere's mass 4/3 pi r^3 rho; disks have pi r^2 rho.
        writeln!(w, "set group all density/disc {:e}", self.density).unwrap();
        writeln!(w, "neighbor {:e} bin", self.skin).unwrap();
        writeln!(w, "neigh_modify delay 0 every 1 check yes").unwrap();
        match self.style {
            Style::Granular => {
                writeln!(w, "pair_style granular").unwrap();
                // tsuji cannot express zero damping (its prefactor stays
                // above 0 on [0, 1]): a zero `velocity` dashpot instead.
                let (damp, model) = if self.zeta > 0.0 {
                    (tsuji_argument(self.zeta), "tsuji")
                } else {
                    (0.0, "velocity")
                };
                writeln!(
                    w,
                    "pair_coeff * * hooke {KN:e} {damp:e} tangential linear_history {KT:e} 0.0 {MU:e} damping {model} limit_damping"
                )
                .unwrap();
            }
            Style::Hooke => {
                writeln!(
                    w,
                    "pair_style gran/hooke/history {KN:e} {KT:e} {:e} 0.0 {MU:e} 1 limit_damping",
                    hooke_gamma_n(self.zeta, self.density)
                )
                .unwrap();
                writeln!(w, "pair_coeff * *").unwrap();
            }
        }
        writeln!(w, "fix integrate all nve/sphere disc").unwrap();
        writeln!(w, "fix plane all enforce2d").unwrap();
        if let Some(t) = self.rescale {
            writeln!(
                w,
                "fix drive all temp/rescale {RESCALE_EVERY} {t:e} {t:e} 0.0 1.0"
            )
            .unwrap();
        }
        writeln!(w, "timestep {:e}", self.dt).unwrap();
        match self.every_step {
            Some(cols) => {
                writeln!(w, "{cols}").unwrap();
                writeln!(w, "thermo 1\nthermo_modify format float %.17g").unwrap();
            }
            None => writeln!(w, "thermo {}", self.steps.max(1)).unwrap(),
        }
        if let Some(d) = self.dump {
            writeln!(
                w,
                "dump forces all custom 1 {} id fx fy tqz\ndump_modify forces format float %.17g sort id",
                d.display()
            )
            .unwrap();
        }
        s
    }

    /// Runs `lmp` on the script; returns the log text.
    fn run(&self, lmp: &str, stem: &Path) -> String {
        let input = stem.with_extension("in");
        let log = stem.with_extension("log");
        fs::write(&input, self.script()).unwrap();
        let out = Command::new(lmp)
            .args(["-nocite", "-screen", "none", "-in"])
            .arg(&input)
            .arg("-log")
            .arg(&log)
            .env("OMP_NUM_THREADS", "1")
            .output()
            .unwrap_or_else(|e| panic!("cannot run {lmp}: {e}"));
        let text = fs::read_to_string(&log).unwrap_or_default();
        if !out.status.success() || text.contains("ERROR") {
            panic!(
                "{lmp} failed on {}:\n{}\n{}",
                input.display(),
                String::from_utf8_lossy(&out.stderr),
                text.lines()
                    .filter(|l| l.contains("ERROR"))
                    .collect::<Vec<_>>()
                    .join("\n")
            );
        }
        text
    }
}

/// `(loop seconds, CPU seconds, steps, atoms, neighbor list builds)` from a
/// LAMMPS log (CPU seconds from its "% CPU use" line).
fn loop_time(log: &str) -> (f64, f64, u64, usize, u64) {
    let l = log
        .lines()
        .find(|l| l.starts_with("Loop time of"))
        .expect("no loop time in the LAMMPS log");
    let w: Vec<&str> = l.split_whitespace().collect();
    // Loop time of T on P procs for S steps with N atoms
    let t = w[3].parse().unwrap();
    let s = w[8].parse().unwrap();
    let n = w[11].parse().unwrap();
    let builds = log
        .lines()
        .find_map(|l| l.strip_prefix("Neighbor list builds = "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(0);
    let cpu_pct: f64 = log
        .lines()
        .find(|l| l.contains("% CPU use"))
        .and_then(|l| l.split('%').next())
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or(100.0);
    (t, t * cpu_pct / 100.0, s, n, builds)
}

/// The thermo rows of a LAMMPS log (numbers only), between the header that
/// starts with `Step` and the loop time.
fn thermo_rows(log: &str) -> Vec<Vec<f64>> {
    let mut rows = Vec::new();
    let mut on = false;
    for l in log.lines() {
        if l.trim_start().starts_with("Step") {
            on = true;
            continue;
        }
        if l.starts_with("Loop time") {
            on = false;
        }
        if on {
            let r: Option<Vec<f64>> = l.split_whitespace().map(|t| t.parse().ok()).collect();
            if let Some(r) = r {
                rows.push(r);
            }
        }
    }
    rows
}

fn lammps_version(lmp: &str) -> String {
    let out = Command::new(lmp).arg("-h").output();
    out.ok()
        .and_then(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .find(|l| l.contains("Large-scale Atomic/Molecular"))
                .map(|l| l.split(" - ").nth(1).unwrap_or("").trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

// ---------------------------------------------------------------- agreement

/// Contact duration and restitution of a head-on collision from a series of
/// `(time, gap, relative normal velocity)`; the start and end of the overlap
/// are interpolated linearly in the gap between steps.
fn collision(series: &[(f64, f64, f64)]) -> (f64, f64) {
    let mut start = None;
    let mut end = None;
    for w in series.windows(2) {
        let ((t0, g0, _), (t1, g1, _)) = (w[0], w[1]);
        let cross = t0 + (t1 - t0) * g0 / (g0 - g1);
        if start.is_none() && g0 >= 0.0 && g1 < 0.0 {
            start = Some(cross);
        } else if start.is_some() && g0 < 0.0 && g1 >= 0.0 {
            end = Some(cross);
            break;
        }
    }
    let v_in = series[0].2;
    let v_out = series.last().unwrap().2;
    (
        end.expect("no separation") - start.expect("no contact"),
        -v_out / v_in,
    )
}

/// Two equal disks (diameter 1, density 1) approach head-on at relative
/// speed 1 from a gap of 0.01, in dem2d and in LAMMPS, at `dt`.
fn two_disks(dt_fraction: Real, o: &Opts, lmp_style: Style) -> [(f64, f64, f64); 2] {
    let zeta = o.zeta;
    let side = 10.0;
    let gap = 0.01;
    let x1 = Vec2::new(0.5 * side - 0.5 - 0.5 * gap, 0.5 * side);
    let x2 = Vec2::new(0.5 * side + 0.5 + 0.5 * gap, 0.5 * side);
    let s = State {
        side,
        x: vec![x1, x2],
        v: vec![Vec2::new(0.5, 0.0), Vec2::new(-0.5, 0.0)],
        omega: vec![0.0, 0.0],
        radius: vec![0.5, 0.5],
        density: 1.0,
    };
    let mut sc = s.scene(o.skin, zeta);
    let dt = dt_fraction * sc.critical_time_step();
    let total = 0.03;
    let steps = (total / dt).ceil() as u64;
    let sample = |sc: &Scene| {
        let (a, b) = if sc.ids()[0] == 0 { (0, 1) } else { (1, 0) };
        let gap = (sc.positions()[b] - sc.positions()[a]).norm() - 1.0;
        let vrel = sc.velocities()[b].x - sc.velocities()[a].x;
        (sc.time(), gap, vrel)
    };
    let mut ours = vec![sample(&sc)];
    for _ in 0..steps {
        sc.step(dt).unwrap();
        ours.push(sample(&sc));
    }
    let data = o.work.join("two_disks.data");
    s.write_data(&data);
    let cols = "variable gap equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)-1.0\n\
                variable vrel equal vx[2]-vx[1]\n\
                thermo_style custom step time v_gap v_vrel";
    let run = Lmp {
        data: &data,
        style: lmp_style,
        zeta,
        density: 1.0,
        dt,
        skin: o.lammps_skin,
        rescale: None,
        every_step: Some(cols),
        dump: None,
        steps,
    };
    let log = run.run(&o.lmp, &o.work.join("two_disks"));
    let theirs: Vec<(f64, f64, f64)> = thermo_rows(&log)
        .into_iter()
        .filter(|r| r.len() == 4)
        .map(|r| (r[1], r[2], r[3]))
        .collect();
    assert_eq!(theirs.len() as u64, steps + 1, "LAMMPS thermo rows");
    let (ta, ea) = collision(&ours);
    let (tb, eb) = collision(&theirs);
    [(dt, ta, ea), (dt, tb, eb)]
}

/// Forces and torques of the same state in both engines, after `steps`
/// steps (0: the first evaluation, LAMMPS `run 0`) with damping ratio
/// `zeta`. Returns `(max |df| / mean contact force, max |dtorque| / (mean
/// contact force D50), mean contact force, contacts)`.
fn forces_after(
    s: &State,
    data: &Path,
    o: &Opts,
    (style, zeta): (Style, Real),
    steps: u64,
    tag: &str,
) -> [f64; 4] {
    let mut sc = s.scene(o.skin, zeta);
    let dt = sc.default_time_step();
    let mut st = sc.compute_forces().unwrap();
    for _ in 0..steps {
        st = sc.step(dt).unwrap();
    }
    let n = s.len();
    let mut f = vec![Vec2::zeros(); n];
    let mut tq = vec![0.0; n];
    for k in 0..n {
        let id = sc.ids()[k] as usize;
        f[id] = sc.forces()[k];
        tq[id] = sc.torques()[k];
    }
    let dump = o.work.join(format!("forces_{tag}.dump"));
    let run = Lmp {
        data,
        style,
        zeta,
        density: s.density,
        dt,
        skin: o.lammps_skin,
        rescale: None,
        every_step: None,
        dump: Some(&dump),
        steps,
    };
    run.run(&o.lmp, &o.work.join(format!("forces_{tag}")));
    let text = fs::read_to_string(&dump).unwrap();
    // The last snapshot of the dump.
    let last = text.rfind("ITEM: ATOMS").unwrap();
    let mut seen = 0;
    let (mut df, mut dt): (f64, f64) = (0.0, 0.0);
    for l in text[last..].lines().skip(1) {
        let w: Vec<f64> = l.split_whitespace().map(|t| t.parse().unwrap()).collect();
        let id = w[0] as usize - 1;
        df = df.max((Vec2::new(w[1], w[2]) - f[id]).norm());
        dt = dt.max((w[3] - tq[id]).abs());
        seen += 1;
    }
    assert_eq!(seen, n, "LAMMPS dump rows");
    let fm = st.mean_contact_force;
    [df / fm, dt / fm, fm, st.contacts as f64]
}

// ---------------------------------------------------------------- timing

/// dem2d: a fresh scene of the state, forces of the initial state computed
/// (as LAMMPS's setup does, outside its loop time), then `steps` timed
/// steps with the gas rescaled every [`RESCALE_EVERY`] steps. Returns
/// `(wall seconds, CPU seconds, rebuilds, resident bytes the scene added)`.
fn time_dem2d(
    s: &State,
    dt: Real,
    steps: u64,
    t_gas: Option<Real>,
    (skin, zeta): (Real, Real),
) -> (f64, f64, u64, f64) {
    let rss0 = memory_status("VmRSS:");
    let mut sc = s.scene(skin, zeta);
    sc.compute_forces().unwrap();
    let (secs, cpu, rebuilds) = timed_steps(&mut sc, dt, steps, t_gas);
    (secs, cpu, rebuilds, memory_status("VmRSS:") - rss0)
}

/// `steps` steps of `sc`, timed, with the gas rescaled to `t_gas` every
/// [`RESCALE_EVERY`] steps (counted from the first of these steps). Returns
/// `(wall seconds, CPU seconds, rebuilds)`.
fn timed_steps(sc: &mut Scene, dt: Real, steps: u64, t_gas: Option<Real>) -> (f64, f64, u64) {
    let mut rebuilds = 0;
    let cpu = cpu_seconds();
    let t = Instant::now();
    // In runs of RESCALE_EVERY steps (`Scene::run`: statistics of the last
    // step only, as LAMMPS prints thermo output at the end of a run), the
    // gas rescaled after each.
    let mut done = 0;
    while done < steps {
        let k = RESCALE_EVERY.min(steps - done);
        rebuilds += sc.run(dt, k as usize).unwrap().rebuilds as u64;
        done += k;
        if let Some(tg) = t_gas {
            if done % RESCALE_EVERY == 0 {
                rescale(sc, tg);
            }
        }
    }
    (t.elapsed().as_secs_f64(), cpu_seconds() - cpu, rebuilds)
}

/// CPU seconds (user + system) this process has used, from
/// `/proc/self/stat` (clock ticks of 1/100 s; 0 where it is not readable).
fn cpu_seconds() -> f64 {
    let stat = fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // Fields after the command name (which is in parentheses).
    let rest = stat.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let w: Vec<&str> = rest.split_whitespace().collect();
    let tick = |k: usize| w.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    // utime and stime are fields 14 and 15 of the line, 12 and 13 here.
    (tick(11) + tick(12)) / 100.0
}

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

struct Case {
    kind: Kind,
    n: usize,
    state: State,
    data: PathBuf,
    dt: Real,
    steps: u64,
    t_gas: Option<Real>,
    /// Particle-steps per second per repeat: dem2d, then one per style.
    pps: Vec<Vec<f64>>,
    /// The same per CPU second of the engine's process.
    pps_cpu: Vec<Vec<f64>>,
    rebuilds: Vec<u64>,
    /// Resident bytes a dem2d scene added during its timed run (largest).
    dem2d_rss: f64,
    /// LAMMPS's memory estimate (Mbytes) per style, from its last run.
    lammps_mb: Vec<Option<f64>>,
}

/// The files written beside `--out`: every timed run and the agreement
/// checks. `lammps_compare<suffix>.csv` gives `lammps_compare<suffix>_runs.csv`
/// and `lammps_agreement<suffix>.csv`; another name `<stem>.csv` gives
/// `<stem>_runs.csv` and `<stem>_agreement.csv`.
fn siblings(out: &Path) -> (PathBuf, PathBuf) {
    let stem = out
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("lammps_compare");
    let (runs, agree) = match stem.strip_prefix("lammps_compare") {
        Some(suffix) => (
            format!("lammps_compare{suffix}_runs.csv"),
            format!("lammps_agreement{suffix}.csv"),
        ),
        None => (format!("{stem}_runs.csv"), format!("{stem}_agreement.csv")),
    };
    (out.with_file_name(runs), out.with_file_name(agree))
}

/// LAMMPS's own estimate of its memory, in Mbytes ("Per MPI rank memory
/// allocation", the maximum over ranks).
fn lammps_mbytes(log: &str) -> Option<f64> {
    log.lines()
        .find(|l| l.starts_with("Per MPI rank memory allocation"))
        .and_then(|l| l.split('|').nth(2))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse().ok())
}

/// A memory field of this process in bytes (`VmRSS:` resident, `VmHWM:`
/// peak resident, from `/proc/self/status`; 0 where it is not readable).
fn memory_status(field: &str) -> f64 {
    fs::read_to_string("/proc/self/status")
        .unwrap_or_default()
        .lines()
        .find_map(|l| l.strip_prefix(field))
        .and_then(|v| v.split_whitespace().next())
        .and_then(|v| v.parse::<f64>().ok())
        .map_or(0.0, |kb| kb * 1024.0)
}

fn main() {
    let o = opts();
    fs::create_dir_all(&o.work).unwrap();
    if let Some(d) = o.out.parent() {
        fs::create_dir_all(d).unwrap();
    }
    let version = lammps_version(&o.lmp);
    println!("LAMMPS {version}; styles {:?}", o.styles);
    println!(
        "law: kn = {KN:e}, kt = {KT:e}, mu = {MU}, damping ratio {}; \
         tsuji argument {:.17e}, gran/hooke/history gamma_n {:.6e}",
        o.zeta,
        if o.zeta > 0.0 {
            tsuji_argument(o.zeta)
        } else {
            0.0
        },
        hooke_gamma_n(o.zeta, 1.0)
    );
    println!(
        "skin: dem2d {} D50, LAMMPS {} D50 (neigh_modify delay 0 every 1 check yes)",
        o.skin, o.lammps_skin
    );

    // Agreement: the two-disk collision at the default dt and a tenth of it.
    let mut agree = String::from("check,style,dt,dem2d,lammps,difference\n");
    for &style in &o.styles {
        for frac in [0.1, 0.01, 0.001] {
            let [(dt, ta, ea), (_, tb, eb)] = two_disks(frac, &o, style);
            println!(
                "two disks, {} , dt = {dt:.3e} ({frac} of critical): duration dem2d {ta:.6e} \
                 LAMMPS {tb:.6e} (rel diff {:.2e}); restitution dem2d {ea:.6} LAMMPS {eb:.6} \
                 (diff {:.2e})",
                style.name(),
                (ta - tb).abs() / tb,
                (ea - eb).abs()
            );
            writeln!(
                agree,
                "collision_duration,{},{dt:e},{ta:e},{tb:e},{:e}",
                style.name(),
                (ta - tb) / tb
            )
            .unwrap();
            writeln!(
                agree,
                "restitution,{},{dt:e},{ea:e},{eb:e},{:e}",
                style.name(),
                ea - eb
            )
            .unwrap();
        }
    }

    // The states, built once (cached in the work folder).
    let mut cases = Vec::new();
    for &n in &o.sizes {
        for &kind in &o.scenes {
            let (state, data, how) = state(kind, n, &o);
            println!("state {} n={n}: {how}", kind.name());
            let sc = state.scene(o.skin, o.zeta);
            let dt = sc.default_time_step();
            let t_gas = (kind != Kind::Dense).then(|| temperature(&sc));
            let steps = ((o.particle_steps / n as f64).round() as u64).max(o.min_steps);
            cases.push(Case {
                kind,
                n,
                state,
                data,
                dt,
                steps,
                t_gas,
                pps: vec![Vec::new(); 1 + o.styles.len()],
                pps_cpu: vec![Vec::new(); 1 + o.styles.len()],
                rebuilds: vec![0; 1 + o.styles.len()],
                dem2d_rss: 0.0,
                lammps_mb: vec![None; o.styles.len()],
            });
        }
    }

    // Agreement: forces of the first evaluation of the dense states (and
    // after one step, where the tangential springs have their first
    // increment), up to --agreement-max disks.
    for c in cases
        .iter()
        .filter(|c| c.kind == Kind::Dense && c.n <= o.agreement_max)
    {
        for &style in &o.styles {
            // (steps, damping ratio, spins of the state set to zero)
            let checks = [
                (0, o.zeta, false),
                (1, o.zeta, false),
                (1, 0.0, false),
                (1, 0.0, true),
                (10, 0.0, false),
            ];
            for (steps, zeta, still) in checks {
                let tag = format!(
                    "{}_{}_{steps}_{zeta}{}",
                    c.n,
                    style.name().replace('/', "_"),
                    if still { "_nospin" } else { "" }
                );
                let (state, data) = if still {
                    let mut s = c.state.clone();
                    s.omega.fill(0.0);
                    let d = o.work.join(format!("dense_{}_nospin.data", c.n));
                    s.write_data(&d);
                    (s, d)
                } else {
                    (c.state.clone(), c.data.clone())
                };
                let [df, dtq, fm, nc] = forces_after(&state, &data, &o, (style, zeta), steps, &tag);
                let spins = if still { "spins zeroed" } else { "spins kept" };
                println!(
                    "forces after {steps} steps, damping ratio {zeta}, {spins}, dense n={} vs {}: \
                     max |df| = {df:.2e}, max |dtorque| = {dtq:.2e} (relative to the mean \
                     contact force {fm:.4e} and D50; {nc} contacts)",
                    c.n,
                    style.name()
                );
                let spins = if still { "_nospin" } else { "" };
                for (what, v) in [("force", df), ("torque", dtq)] {
                    writeln!(
                        agree,
                        "{what}_max_abs_diff_over_mean_contact_force_n{}_steps{steps}_zeta{zeta}{spins},{},{:e},,,{v:e}",
                        c.n,
                        style.name(),
                        c.dt
                    )
                    .unwrap();
                }
            }
        }
    }
    let (runs_path, agree_path) = siblings(&o.out);
    fs::write(&agree_path, &agree).unwrap();
    if o.interleave > 0 {
        interleave::run(&cases, &o, &o.out, &runs_path);
        return;
    }

    // Timing: the engines alternate within each repeat.
    let mut raw = String::from(
        "repeat,scene,n,steps,engine,seconds,cpu_seconds,particle_steps_per_s,\
         particle_steps_per_cpu_s,rebuilds\n",
    );
    for rep in 0..o.repeats {
        for c in cases.iter_mut() {
            let (secs, cpu, rb, rss) =
                time_dem2d(&c.state, c.dt, c.steps, c.t_gas, (o.skin, o.zeta));
            c.dem2d_rss = c.dem2d_rss.max(rss);
            let work = c.n as f64 * c.steps as f64;
            let pps = work / secs;
            c.pps[0].push(pps);
            c.pps_cpu[0].push(work / cpu);
            c.rebuilds[0] = rb;
            writeln!(
                raw,
                "{rep},{},{},{},dem2d,{secs:e},{cpu:e},{pps:e},{:e},{rb}",
                c.kind.name(),
                c.n,
                c.steps,
                work / cpu
            )
            .unwrap();
            for (si, &style) in o.styles.iter().enumerate() {
                let run = Lmp::timed(c, style, &o, c.steps);
                let stem = o.work.join(format!(
                    "{}_{}_{}",
                    c.kind.name(),
                    c.n,
                    style.name().replace('/', "_")
                ));
                let log = run.run(&o.lmp, &stem);
                let (secs, cpu, steps, atoms, builds) = loop_time(&log);
                assert_eq!((steps, atoms), (c.steps, c.n), "LAMMPS run size");
                let lpps = work / secs;
                c.pps[1 + si].push(lpps);
                c.pps_cpu[1 + si].push(work / cpu);
                c.rebuilds[1 + si] = builds;
                c.lammps_mb[si] = lammps_mbytes(&log);
                writeln!(
                    raw,
                    "{rep},{},{},{},lammps {},{secs:e},{cpu:e},{lpps:e},{:e},{builds}",
                    c.kind.name(),
                    c.n,
                    c.steps,
                    style.name(),
                    work / cpu
                )
                .unwrap();
                eprintln!(
                    "repeat {rep} {} n={}: dem2d {pps:.3e}, LAMMPS {} {lpps:.3e} particle-steps/s",
                    c.kind.name(),
                    c.n,
                    style.name()
                );
            }
        }
    }
    fs::write(&runs_path, &raw).unwrap();

    let mut csv = String::from("scene,n,steps,dt,repeats,dem2d_pps,dem2d_pps_cpu,dem2d_rebuilds");
    for s in &o.styles {
        let tag = match s {
            Style::Granular => "granular",
            Style::Hooke => "hooke",
        };
        write!(
            csv,
            ",lammps_{tag}_pps,lammps_{tag}_pps_cpu,lammps_{tag}_rebuilds,\
             ratio_vs_{tag},ratio_cpu_vs_{tag}"
        )
        .unwrap();
    }
    csv.push('\n');
    println!(
        "\nmedians of {} repeats, particle-steps per second:",
        o.repeats
    );
    for c in cases.iter_mut() {
        let ours = median(&mut c.pps[0]);
        let ours_cpu = median(&mut c.pps_cpu[0]);
        write!(
            csv,
            "{},{},{},{:e},{},{ours:.4e},{ours_cpu:.4e},{}",
            c.kind.name(),
            c.n,
            c.steps,
            c.dt,
            o.repeats,
            c.rebuilds[0]
        )
        .unwrap();
        let mut line = format!(
            "{:>5} n={:>6} steps={:>5}: dem2d {ours:.3e}",
            c.kind.name(),
            c.n,
            c.steps
        );
        for (si, s) in o.styles.iter().enumerate() {
            let theirs = median(&mut c.pps[1 + si]);
            let theirs_cpu = median(&mut c.pps_cpu[1 + si]);
            write!(
                csv,
                ",{theirs:.4e},{theirs_cpu:.4e},{},{:.3},{:.3}",
                c.rebuilds[1 + si],
                ours / theirs,
                ours_cpu / theirs_cpu
            )
            .unwrap();
            write!(
                line,
                " | {} {theirs:.3e} (ratio {:.2}, per CPU s {:.2})",
                s.name(),
                ours / theirs,
                ours_cpu / theirs_cpu
            )
            .unwrap();
        }
        csv.push('\n');
        println!("{line}");
    }
    fs::write(&o.out, &csv).unwrap();

    println!("\nmemory per disk:");
    for c in &cases {
        let caps = Capacities::for_particles(c.n);
        let bytes = Scene::size_bytes(&caps, &params(o.skin, o.zeta)).unwrap();
        let mut line = format!(
            "{:>5} n={:>7}: dem2d scene {:.0} bytes (Scene::size_bytes, \
             Capacities::for_particles",
            c.kind.name(),
            c.n,
            bytes as f64 / c.n as f64,
        );
        // The resident growth says something only when the scene's buffer
        // is mapped afresh (above the allocator's mmap threshold, at most
        // 32 MiB in glibc); smaller ones reuse freed, resident heap pages.
        if bytes > 64 << 20 {
            write!(line, "; {:.0} resident", c.dem2d_rss / c.n as f64).unwrap();
        }
        line.push(')');
        for (si, s) in o.styles.iter().enumerate() {
            if let Some(mb) = c.lammps_mb[si] {
                let per = mb * 1024.0 * 1024.0 / c.n as f64;
                write!(line, " | LAMMPS {} {per:.0} bytes (its estimate)", s.name()).unwrap();
            }
        }
        println!("{line}");
    }
    println!(
        "peak resident memory of this process: {:.2} GiB",
        memory_status("VmHWM:") / (1u64 << 30) as f64
    );
    println!(
        "wrote {}, {} and {}",
        o.out.display(),
        runs_path.display(),
        agree_path.display()
    );
}

//! The scene file: everything a run needs, in TOML, with the papers' scene
//! as the default of every field.
//!
//! Units are consistent but free; the defaults are in units of D50 (length),
//! the disks' density (mass / length^3, with unit thickness) and the normal
//! stiffness scale `kn = 1e5` (force / length). Stress and pressure are in
//! force / length^2; only ratios such as `p / kn` matter physically.

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// A whole scene file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SceneFile {
    /// Output folder (created; an existing one is only reused with `--force`).
    pub output: String,
    /// Seed of the sizes and the placement.
    pub seed: u64,
    /// The particles.
    pub particles: Particles,
    /// The contact law.
    pub contact: Contact,
    /// Time integration and damping.
    pub integration: Integration,
    /// Isotropic compaction.
    pub compaction: Compaction,
    /// Equilibrium criterion of every quasi-static state.
    pub equilibrium: Equilibrium,
    /// The biaxial loading program.
    pub loading: Loading,
    /// Snapshots and their analysis.
    pub snapshots: Snapshots,
}

/// Particle count and sizes.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Particles {
    /// Number of disks (the papers: 4008).
    pub count: usize,
    /// Weighted median diameter D50 (length).
    pub d50: f64,
    /// Smallest diameter / D50 (the papers: 0.45).
    pub d_min: f64,
    /// Largest diameter / D50 (the papers: 1.40).
    pub d_max: f64,
    /// Density (mass / length^3; disks of unit thickness).
    pub density: f64,
}

/// Linear spring-dashpot with a Coulomb slider.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Contact {
    /// Normal stiffness (force / length).
    pub kn: f64,
    /// Tangential stiffness (force / length; the papers: kt = kn).
    pub kt: f64,
    /// Friction coefficient during loading (the papers: 0.5).
    pub mu: f64,
    /// Normal damping ratio (0 = elastic).
    pub damping_ratio: f64,
}

/// Integrator, time step and damping.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Integration {
    /// `velocity-verlet`, `symplectic-euler` or `forward-euler`.
    pub integrator: String,
    /// Time step as a fraction of the pair (two-disk) critical step. A
    /// dense packing's own limit is 0.50-0.71 of that step (0.5 on the
    /// hexagonal lattice with kt = kn): a step above the packing's limit
    /// fails the run with "step above the contact network's stability
    /// limit" (the step's stability check) instead of blowing up silently.
    pub dt_fraction: f64,
    /// PFC-style local damping coefficient (0 to 1).
    pub local_damping: f64,
    /// Verlet skin / D50.
    pub skin: f64,
}

/// Isotropic compaction to a target.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Compaction {
    /// `pressure` or `void-ratio`.
    pub target: String,
    /// Target mean stress p0 (force / length^2) when `target = "pressure"`
    /// (default 3e-4 kn: nearly elastic at 0.02 %, largely plastic at 0.5 %).
    pub pressure: f64,
    /// Target void ratio when `target = "void-ratio"` (Kuhn (particle rotations): 0.1803).
    pub void_ratio: f64,
    /// Friction coefficient during compaction (lowered to reach a dense
    /// state; restored to `contact.mu` afterwards at constant p0).
    pub mu: f64,
    /// Largest compaction strain rate (1 / time).
    pub max_rate: f64,
    /// Initial packing fraction of the loose placement (0 = the densest the
    /// placement grid allows).
    pub initial_fraction: f64,
    /// Cap on the compaction steps.
    pub max_steps: u64,
}

/// When a quasi-static state counts as in equilibrium.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Equilibrium {
    /// Mean unbalanced force / mean contact force below this.
    pub unbalanced_ratio: f64,
    /// Servo-controlled stress within this fraction of p0.
    pub stress_tolerance: f64,
    /// Fewest relaxation steps per increment.
    pub min_steps: u64,
    /// Most relaxation steps per increment.
    pub max_steps: u64,
}

/// Biaxial compression at constant lateral stress.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Loading {
    /// Vertical compressive strain per increment.
    pub increment: f64,
    /// Steps over which an increment is applied.
    pub apply_steps: u32,
    /// Final vertical strain.
    pub final_strain: f64,
    /// Lateral servo gain (0, 1].
    pub servo_gain: f64,
}

/// Snapshots: the states the maps show.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Snapshots {
    /// Vertical strains at which a snapshot starts (the papers: 0.02 % and 0.5 %).
    pub strains: Vec<f64>,
    /// Strain interval over which motion is taken as position differences.
    pub interval: f64,
    /// Slip-filter orientation beta (degrees; Kuhn (slip structures): 52).
    pub beta_degrees: f64,
    /// Fraction of cells counted as nearly rigid (lowest |D_i|).
    pub rigid_fraction: f64,
    /// Fraction of particles counted as the most rapidly rotating.
    pub fast_fraction: f64,
}

impl Default for SceneFile {
    fn default() -> Self {
        SceneFile {
            output: "dem2d-out".into(),
            seed: 1,
            particles: Particles::default(),
            contact: Contact::default(),
            integration: Integration::default(),
            compaction: Compaction::default(),
            equilibrium: Equilibrium::default(),
            loading: Loading::default(),
            snapshots: Snapshots::default(),
        }
    }
}

impl Default for Particles {
    fn default() -> Self {
        Particles {
            count: 4008,
            d50: 1.0,
            d_min: 0.45,
            d_max: 1.40,
            density: 1.0,
        }
    }
}

impl Default for Contact {
    fn default() -> Self {
        Contact {
            kn: 1e5,
            kt: 1e5,
            mu: 0.5,
            damping_ratio: 0.1,
        }
    }
}

impl Default for Integration {
    fn default() -> Self {
        Integration {
            integrator: "velocity-verlet".into(),
            dt_fraction: 0.1,
            local_damping: 0.7,
            skin: 0.1,
        }
    }
}

impl Default for Compaction {
    fn default() -> Self {
        Compaction {
            target: "pressure".into(),
            pressure: 30.0,
            void_ratio: 0.1803,
            mu: 0.0,
            max_rate: 0.2,
            initial_fraction: 0.0,
            max_steps: 1_000_000,
        }
    }
}

impl Default for Equilibrium {
    /// The kernel's defaults ([`dem2d::protocol::Equilibrium`]).
    fn default() -> Self {
        let e = dem2d::protocol::Equilibrium::default();
        Equilibrium {
            unbalanced_ratio: e.unbalanced_ratio,
            stress_tolerance: e.stress_tolerance,
            min_steps: e.min_steps,
            max_steps: e.max_steps,
        }
    }
}

impl Default for Loading {
    fn default() -> Self {
        Loading {
            increment: 1e-5,
            apply_steps: 20,
            final_strain: 0.006,
            servo_gain: 0.3,
        }
    }
}

impl Default for Snapshots {
    fn default() -> Self {
        Snapshots {
            strains: vec![0.0002, 0.005],
            interval: 5e-5,
            beta_degrees: 52.0,
            rigid_fraction: 0.1,
            fast_fraction: 0.1,
        }
    }
}

/// The most disks a scene file may ask for: a run holds about 2 kB per
/// disk (the scene's double-buffered arrays, its pair list and the
/// protocol's), so this bounds it to some 20 GB, refused before anything
/// is allocated or written instead of failing part way.
pub const MAX_COUNT: usize = 10_000_000;

/// The largest diameter a scene file may ask for, relative to D50 (the
/// seeds': 1.40): the neighbour bins are as wide as the largest disk, so a
/// wider spread makes every step scan most of the cell.
pub const MAX_D_MAX: f64 = 20.0;

/// The most loading increments (`final_strain / increment`) a scene file
/// may ask for: each increment is relaxed to equilibrium, so more would
/// not end in any useful time (the seeds' scene has 1 000).
pub const MAX_INCREMENTS: f64 = 1.0e6;

/// A field that is out of range, by its dotted name.
fn bad(errors: &mut String, field: &str, value: impl std::fmt::Display, want: &str) {
    let _ = writeln!(errors, "  {field} = {value}: must be {want}");
}

impl SceneFile {
    /// Parses a scene file; unknown or misspelled fields are errors that
    /// name the field and its line.
    pub fn parse(text: &str) -> Result<SceneFile, String> {
        let s: SceneFile = toml::from_str(text).map_err(|e| format!("scene file: {e}"))?;
        s.validate()?;
        Ok(s)
    }

    /// The smaller scene of `--quick`: 1 000 disks, loading to 0.6 %.
    pub fn quick() -> SceneFile {
        SceneFile {
            output: "dem2d-out-quick".into(),
            particles: Particles {
                count: 1000,
                ..Particles::default()
            },
            ..SceneFile::default()
        }
    }

    /// The scene as TOML (what `dem2d scene` prints).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a scene serialises")
    }

    /// Checks every range; the error lists each bad field by name.
    pub fn validate(&self) -> Result<(), String> {
        let mut e = String::new();
        let p = &self.particles;
        if !(16..=MAX_COUNT).contains(&p.count) {
            bad(
                &mut e,
                "particles.count",
                p.count,
                &format!("in [16, {MAX_COUNT}]"),
            );
        }
        let pos = |e: &mut String, f: &str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                bad(e, f, v, "positive and finite");
            }
        };
        pos(&mut e, "particles.d50", p.d50);
        pos(&mut e, "particles.density", p.density);
        if !(p.d_min > 0.0 && p.d_min <= 1.0) {
            bad(
                &mut e,
                "particles.d_min",
                p.d_min,
                "in (0, 1] (relative to D50)",
            );
        }
        if !(1.0..=MAX_D_MAX).contains(&p.d_max) {
            bad(
                &mut e,
                "particles.d_max",
                p.d_max,
                &format!("in [1, {MAX_D_MAX}] (relative to D50)"),
            );
        }
        let c = &self.contact;
        pos(&mut e, "contact.kn", c.kn);
        if !(c.kt >= 0.0 && c.kt.is_finite()) {
            bad(&mut e, "contact.kt", c.kt, ">= 0");
        }
        if !(c.mu >= 0.0 && c.mu.is_finite()) {
            bad(&mut e, "contact.mu", c.mu, ">= 0");
        }
        if !(0.0..1.0).contains(&c.damping_ratio) {
            bad(
                &mut e,
                "contact.damping_ratio",
                c.damping_ratio,
                "in [0, 1)",
            );
        }
        let i = &self.integration;
        if self.integrator().is_none() {
            bad(
                &mut e,
                "integration.integrator",
                format!("{:?}", i.integrator),
                "\"velocity-verlet\", \"symplectic-euler\" or \"forward-euler\"",
            );
        }
        if !(i.dt_fraction > 0.0 && i.dt_fraction <= 1.0) {
            bad(
                &mut e,
                "integration.dt_fraction",
                i.dt_fraction,
                "in (0, 1]",
            );
        }
        if !(0.0..=1.0).contains(&i.local_damping) {
            bad(
                &mut e,
                "integration.local_damping",
                i.local_damping,
                "in [0, 1]",
            );
        }
        if !(i.skin >= 0.0 && i.skin.is_finite()) {
            bad(&mut e, "integration.skin", i.skin, ">= 0");
        }
        let k = &self.compaction;
        // Both targets are checked, the unused one too.
        for (f, v) in [
            ("compaction.pressure", k.pressure),
            ("compaction.void_ratio", k.void_ratio),
        ] {
            if !v.is_finite() {
                bad(&mut e, f, v, "finite");
            }
        }
        if k.max_steps == 0 {
            bad(&mut e, "compaction.max_steps", k.max_steps, "at least 1");
        }
        match k.target.as_str() {
            "pressure" => pos(&mut e, "compaction.pressure", k.pressure),
            "void-ratio" => pos(&mut e, "compaction.void_ratio", k.void_ratio),
            _ => bad(
                &mut e,
                "compaction.target",
                format!("{:?}", k.target),
                "\"pressure\" or \"void-ratio\"",
            ),
        }
        if !(k.mu >= 0.0 && k.mu.is_finite()) {
            bad(&mut e, "compaction.mu", k.mu, ">= 0");
        }
        pos(&mut e, "compaction.max_rate", k.max_rate);
        if !(0.0..0.785).contains(&k.initial_fraction) {
            bad(
                &mut e,
                "compaction.initial_fraction",
                k.initial_fraction,
                "in [0, 0.785)",
            );
        }
        let q = &self.equilibrium;
        pos(&mut e, "equilibrium.unbalanced_ratio", q.unbalanced_ratio);
        pos(&mut e, "equilibrium.stress_tolerance", q.stress_tolerance);
        if q.max_steps == 0 || q.min_steps > q.max_steps {
            bad(
                &mut e,
                "equilibrium.max_steps",
                q.max_steps,
                ">= min_steps and > 0",
            );
        }
        let l = &self.loading;
        if !(l.increment > 0.0 && l.increment < 0.01) {
            bad(&mut e, "loading.increment", l.increment, "in (0, 0.01)");
        } else if l.final_strain / l.increment > MAX_INCREMENTS {
            bad(
                &mut e,
                "loading.increment",
                l.increment,
                &format!(
                    "at least loading.final_strain / {MAX_INCREMENTS} (at most {MAX_INCREMENTS} increments)"
                ),
            );
        }
        if l.apply_steps == 0 {
            bad(&mut e, "loading.apply_steps", l.apply_steps, "at least 1");
        }
        if !(l.final_strain >= l.increment && l.final_strain < 0.5) {
            bad(
                &mut e,
                "loading.final_strain",
                l.final_strain,
                "in [increment, 0.5)",
            );
        }
        if !(l.servo_gain > 0.0 && l.servo_gain <= 1.0) {
            bad(&mut e, "loading.servo_gain", l.servo_gain, "in (0, 1]");
        }
        let s = &self.snapshots;
        for (n, x) in s.strains.iter().enumerate() {
            if !(*x >= 0.0 && x + s.interval <= l.final_strain) {
                bad(
                    &mut e,
                    &format!("snapshots.strains[{n}]"),
                    x,
                    "in [0, loading.final_strain - snapshots.interval]",
                );
            }
        }
        if !(s.interval >= l.increment && s.interval.is_finite()) {
            bad(
                &mut e,
                "snapshots.interval",
                s.interval,
                ">= loading.increment",
            );
        }
        if !s.beta_degrees.is_finite() {
            bad(&mut e, "snapshots.beta_degrees", s.beta_degrees, "finite");
        }
        for (f, v) in [
            ("snapshots.rigid_fraction", s.rigid_fraction),
            ("snapshots.fast_fraction", s.fast_fraction),
        ] {
            if !(v > 0.0 && v < 1.0) {
                bad(&mut e, f, v, "in (0, 1)");
            }
        }
        if e.is_empty() {
            Ok(())
        } else {
            Err(format!("scene file: out of range:\n{e}"))
        }
    }

    /// The integrator named in the file.
    pub fn integrator(&self) -> Option<dem2d::integrate::Integrator> {
        use dem2d::integrate::Integrator;
        match self.integration.integrator.as_str() {
            "velocity-verlet" => Some(Integrator::VelocityVerlet),
            "symplectic-euler" => Some(Integrator::SymplecticEuler),
            "forward-euler" => Some(Integrator::ForwardEuler),
            _ => None,
        }
    }
}

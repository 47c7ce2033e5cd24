//! The scene file of the walled-specimen experiment of Li et al., "On the
//! internal structure quantification for granular constitutive modelling"
//! (`kind = "walled"`), with the paper's values as defaults.
//!
//! Units are SI (m, kg, s, N, Pa). Where the paper is silent the defaults
//! are what a PFC2D user of its time would have chosen, and each such field
//! says so: the density (2650 kg/m^3, quartz), the specimen's size (from the
//! paper's 3 938 disks at mu = 0), the "low damping" of the deposition and
//! the equilibrium criterion.

use serde::{Deserialize, Serialize};
use std::fmt::Write as _;

/// A whole walled scene file.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct WalledFile {
    /// Always `"walled"`.
    pub kind: String,
    /// Output folder.
    pub output: String,
    /// Seed of the sizes and the placement.
    pub seed: u64,
    /// The disks.
    pub particles: Particles,
    /// The contact law of disks and walls (the paper: the same for both).
    pub contact: Contact,
    /// The specimen polygon.
    pub specimen: Specimen,
    /// Deposition under gravity.
    pub deposition: Deposition,
    /// Consolidation to `p_c`.
    pub consolidation: Consolidation,
    /// Shearing at constant mean pressure.
    pub shearing: Shearing,
    /// Equilibrium after each increment.
    pub equilibrium: Equilibrium,
    /// Time step, damping and skin.
    pub integration: Integration,
    /// The void-cell analyses along the shearing.
    pub cells: Cells,
}

/// Sizes and material of the disks.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Particles {
    /// Smallest diameter (m; paper: 0.1 mm).
    pub d_min: f64,
    /// Largest diameter (m; paper: 0.3 mm); uniform in number between.
    pub d_max: f64,
    /// Thickness (m; paper: 0.2 mm).
    pub thickness: f64,
    /// Density (kg/m^3; not in the paper: 2650, quartz).
    pub density: f64,
}

/// Linear springs and a Coulomb slider.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Contact {
    /// Normal stiffness (N/m; paper: 1e5).
    pub kn: f64,
    /// Tangential stiffness (N/m; paper: 1e5).
    pub kt: f64,
    /// Particle (and wall) friction coefficient (paper: 0, 0.1, 0.2, 0.5,
    /// 1 and 10).
    pub mu: f64,
    /// Normal damping ratio of the contacts (paper: none stated; 0.1).
    pub damping_ratio: f64,
}

/// The specimen polygon.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Specimen {
    /// Number of sides: 6 (hexagon) or 12 (dodecagon; the paper's choice
    /// for mu = 10, where the hexagon's corners arch); 0 chooses 12 for mu
    /// above 1 and 6 otherwise.
    pub sides: usize,
    /// Area of the trimmed polygon (m^2). Not in the paper: 1.55e-4, the
    /// area of 3 938 disks (its count at mu = 0) at a void ratio of 0.155,
    /// about 66 mean diameters across.
    pub area: f64,
}

/// Deposition under gravity in a box twice as high as wide.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Deposition {
    /// Gravity (m/s^2; paper: a scaled 100).
    pub gravity: f64,
    /// Local damping coefficient while the disks fall and settle (the
    /// paper's "low damping": 0.1).
    pub local_damping: f64,
    /// Clear margin, in mean diameters, between the polygon and the box's
    /// sides, and planned between it and the floor and the deposit's
    /// surface (4); the polygon is centred in the deposit, which must leave
    /// it at least two mean diameters clear.
    pub margin: f64,
    /// Packing fraction assumed to size the deposit (0.82, between the
    /// frictional and the frictionless deposits'): the box holds enough
    /// disks to bury the polygon at it.
    pub fraction: f64,
    /// Once the kinetic energy per disk falls below this fraction of the
    /// mean disk's m g d (1e-2: the disks have landed and the structure
    /// has formed), the local damping rises to the consolidation's
    /// (`integration.local_damping`) to quench what motion is left
    /// (without it frictionless deposits rattle for 10^6 more steps).
    pub quench_fraction: f64,
    /// Settled when the kinetic energy per disk is below this fraction of
    /// the mean disk's m g d (1e-4) ...
    pub kinetic_fraction: f64,
    /// ... and the unbalanced-force ratio below this (1e-2).
    pub unbalanced_ratio: f64,
    /// Most steps of the deposition.
    pub max_steps: u64,
}

/// Consolidation of the trimmed specimen.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Consolidation {
    /// Mean pressure p_c (Pa; paper: 1000 kPa).
    pub pressure: f64,
    /// Servo gain (0, 1].
    pub servo_gain: f64,
    /// Largest strain per step of the walls.
    pub max_strain_per_step: f64,
    /// Most steps.
    pub max_steps: u64,
}

/// Shearing in the vertical direction at constant p.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Shearing {
    /// Vertical strain per increment.
    pub increment: f64,
    /// Steps over which an increment is applied.
    pub apply_steps: u32,
    /// Final deviatoric strain eps_q = eps1 - eps2 (paper: 20 %).
    pub final_strain: f64,
    /// Pressure servo gain (0, 1].
    pub servo_gain: f64,
}

/// The equilibrium criterion after each increment (the paper's criteria
/// are not stated: 1e-3, as the Kuhn scene's; at 1e-2 the wall stress and
/// the contact stress of the paper's specimen differed by 5 % in p and
/// 20 % in q at increment ends, and eta at 2 % came out 10 % higher on a
/// 1 418-disk specimen).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Equilibrium {
    /// Mean unbalanced force / mean contact force below this.
    pub unbalanced_ratio: f64,
    /// Mean pressure within this fraction of p_c.
    pub stress_tolerance: f64,
    /// Fewest relaxation steps per increment.
    pub min_steps: u64,
    /// Most relaxation steps per increment.
    pub max_steps: u64,
}

/// Time step and damping of consolidation and shearing.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Integration {
    /// Time step as a fraction of the pair critical step (a dense
    /// packing's own limit is 0.50-0.71 of it; a step above the limit
    /// fails the run through the step's stability check).
    pub dt_fraction: f64,
    /// Local damping of consolidation and shearing (paper: local damping,
    /// PFC's default 0.7).
    pub local_damping: f64,
    /// Verlet skin, in mean diameters.
    pub skin: f64,
}

/// The void-cell analyses along the shearing (Li et al., "Discussion on
/// strain heterogeneity": cells built at the start of each window, their
/// displacement gradients over it).
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Cells {
    /// Deviatoric strain of a window (paper: 0.5 %; 0: no cell analyses).
    pub window: f64,
    /// The window whose cells are mapped starts at the first record at or
    /// past this deviatoric strain (paper: 15 %; at most two windows before
    /// the final strain).
    pub map_strain: f64,
}

impl Default for Cells {
    fn default() -> Self {
        Cells {
            window: 0.005,
            map_strain: 0.15,
        }
    }
}

impl Default for WalledFile {
    fn default() -> Self {
        WalledFile {
            kind: "walled".into(),
            output: "dem2d-walled".into(),
            seed: 1,
            particles: Particles {
                d_min: 1e-4,
                d_max: 3e-4,
                thickness: 2e-4,
                density: 2650.0,
            },
            contact: Contact {
                kn: 1e5,
                kt: 1e5,
                mu: 0.5,
                damping_ratio: 0.1,
            },
            specimen: Specimen {
                sides: 0,
                area: 1.55e-4,
            },
            deposition: Deposition {
                gravity: 100.0,
                local_damping: 0.1,
                margin: 4.0,
                fraction: 0.82,
                quench_fraction: 1e-2,
                kinetic_fraction: 1e-4,
                unbalanced_ratio: 1e-2,
                max_steps: 20_000_000,
            },
            consolidation: Consolidation {
                pressure: 1e6,
                servo_gain: 0.3,
                max_strain_per_step: 2e-6,
                max_steps: 2_000_000,
            },
            shearing: Shearing {
                increment: 1e-4,
                apply_steps: 20,
                final_strain: 0.2,
                servo_gain: 0.3,
            },
            equilibrium: Equilibrium {
                unbalanced_ratio: 1e-3,
                stress_tolerance: 1e-2,
                min_steps: 20,
                max_steps: 20_000,
            },
            integration: Integration {
                dt_fraction: 0.2,
                local_damping: 0.7,
                skin: 0.1,
            },
            cells: Cells::default(),
        }
    }
}

impl Default for Particles {
    fn default() -> Self {
        WalledFile::default().particles
    }
}
impl Default for Contact {
    fn default() -> Self {
        WalledFile::default().contact
    }
}
impl Default for Specimen {
    fn default() -> Self {
        WalledFile::default().specimen
    }
}
impl Default for Deposition {
    fn default() -> Self {
        WalledFile::default().deposition
    }
}
impl Default for Consolidation {
    fn default() -> Self {
        WalledFile::default().consolidation
    }
}
impl Default for Shearing {
    fn default() -> Self {
        WalledFile::default().shearing
    }
}
impl Default for Equilibrium {
    fn default() -> Self {
        WalledFile::default().equilibrium
    }
}
impl Default for Integration {
    fn default() -> Self {
        WalledFile::default().integration
    }
}

fn bad(errors: &mut String, field: &str, value: impl std::fmt::Display, want: &str) {
    let _ = writeln!(errors, "  {field} = {value}: must be {want}");
}

impl WalledFile {
    /// Parses a walled scene file; unknown fields and out-of-range values
    /// are errors naming the field.
    pub fn parse(text: &str) -> Result<WalledFile, String> {
        let s: WalledFile = toml::from_str(text).map_err(|e| format!("scene file: {e}"))?;
        s.validate()?;
        Ok(s)
    }

    /// The reduced scene of `--quick`: a hexagon of about 400 disks,
    /// sheared to 5 %.
    pub fn quick() -> WalledFile {
        let d = WalledFile::default();
        WalledFile {
            output: "dem2d-walled-quick".into(),
            specimen: Specimen {
                sides: 6,
                area: 1.6e-5,
            },
            shearing: Shearing {
                increment: 2.5e-4,
                final_strain: 0.05,
                ..d.shearing
            },
            ..d
        }
    }

    /// The scene as TOML.
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).expect("a scene serialises")
    }

    /// The polygon's side count: the file's, or 12 above mu = 1 and 6
    /// otherwise.
    pub fn sides(&self) -> usize {
        match self.specimen.sides {
            0 if self.contact.mu > 1.0 => 12,
            0 => 6,
            k => k,
        }
    }

    /// Checks every range; the error lists each bad field by name.
    pub fn validate(&self) -> Result<(), String> {
        let mut e = String::new();
        if self.kind != "walled" {
            bad(&mut e, "kind", format!("{:?}", self.kind), "\"walled\"");
        }
        let pos = |e: &mut String, f: &str, v: f64| {
            if !(v.is_finite() && v > 0.0) {
                bad(e, f, v, "positive and finite");
            }
        };
        let frac = |e: &mut String, f: &str, v: f64| {
            if !(v > 0.0 && v < 1.0) {
                bad(e, f, v, "in (0, 1)");
            }
        };
        let p = &self.particles;
        pos(&mut e, "particles.d_min", p.d_min);
        if !(p.d_max >= p.d_min && p.d_max.is_finite()) {
            bad(&mut e, "particles.d_max", p.d_max, ">= particles.d_min");
        }
        pos(&mut e, "particles.thickness", p.thickness);
        pos(&mut e, "particles.density", p.density);
        let c = &self.contact;
        pos(&mut e, "contact.kn", c.kn);
        if !(c.kt >= 0.0 && c.kt.is_finite()) {
            bad(&mut e, "contact.kt", c.kt, ">= 0 and finite");
        }
        if !(c.mu >= 0.0 && c.mu.is_finite()) {
            bad(&mut e, "contact.mu", c.mu, ">= 0 and finite");
        }
        if !(0.0..1.0).contains(&c.damping_ratio) {
            bad(
                &mut e,
                "contact.damping_ratio",
                c.damping_ratio,
                "in [0, 1)",
            );
        }
        let s = &self.specimen;
        if !(s.sides == 0 || (3..=dem2d::protocol::walled::MAX_SIDES).contains(&s.sides)) {
            bad(
                &mut e,
                "specimen.sides",
                s.sides,
                "0 (by friction) or 3 to 12",
            );
        }
        pos(&mut e, "specimen.area", s.area);
        let mean_d = 0.5 * (p.d_min + p.d_max);
        if s.area.is_finite() && mean_d > 0.0 && s.area < 50.0 * mean_d * mean_d {
            bad(
                &mut e,
                "specimen.area",
                s.area,
                "at least 50 mean diameters squared",
            );
        }
        // The deposit buries the polygon in a box a few times its area:
        // bounded like a biaxial scene's count, before anything is
        // allocated (1e6 m^2 asked for 257 TB and aborted).
        let most = crate::scene_file::MAX_COUNT as f64 / 4.0;
        if s.area.is_finite() && mean_d > 0.0 && s.area > most * mean_d * mean_d {
            bad(
                &mut e,
                "specimen.area",
                s.area,
                &format!("at most {most:.0} mean diameters squared"),
            );
        }
        let d = &self.deposition;
        pos(&mut e, "deposition.gravity", d.gravity);
        if !(0.0..1.0).contains(&d.local_damping) {
            bad(
                &mut e,
                "deposition.local_damping",
                d.local_damping,
                "in [0, 1)",
            );
        }
        if !(d.margin >= 1.0 && d.margin.is_finite()) {
            bad(&mut e, "deposition.margin", d.margin, ">= 1");
        }
        frac(&mut e, "deposition.fraction", d.fraction);
        pos(&mut e, "deposition.kinetic_fraction", d.kinetic_fraction);
        if !(d.quench_fraction >= d.kinetic_fraction && d.quench_fraction.is_finite()) {
            bad(
                &mut e,
                "deposition.quench_fraction",
                d.quench_fraction,
                ">= deposition.kinetic_fraction and finite",
            );
        }
        pos(&mut e, "deposition.unbalanced_ratio", d.unbalanced_ratio);
        if d.max_steps == 0 {
            bad(&mut e, "deposition.max_steps", d.max_steps, "> 0");
        }
        let k = &self.consolidation;
        pos(&mut e, "consolidation.pressure", k.pressure);
        if !(k.servo_gain > 0.0 && k.servo_gain <= 1.0) {
            bad(
                &mut e,
                "consolidation.servo_gain",
                k.servo_gain,
                "in (0, 1]",
            );
        }
        pos(
            &mut e,
            "consolidation.max_strain_per_step",
            k.max_strain_per_step,
        );
        if k.max_steps == 0 {
            bad(&mut e, "consolidation.max_steps", k.max_steps, "> 0");
        }
        let h = &self.shearing;
        if !(h.increment > 0.0 && h.increment <= 0.01) {
            bad(&mut e, "shearing.increment", h.increment, "in (0, 0.01]");
        }
        if h.apply_steps == 0 {
            bad(&mut e, "shearing.apply_steps", h.apply_steps, "at least 1");
        }
        if !(h.final_strain >= h.increment && h.final_strain <= 0.5) {
            bad(
                &mut e,
                "shearing.final_strain",
                h.final_strain,
                "in [shearing.increment, 0.5]",
            );
        }
        if !(h.servo_gain > 0.0 && h.servo_gain <= 1.0) {
            bad(&mut e, "shearing.servo_gain", h.servo_gain, "in (0, 1]");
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
        let i = &self.integration;
        if !(i.dt_fraction > 0.0 && i.dt_fraction <= 0.5) {
            bad(
                &mut e,
                "integration.dt_fraction",
                i.dt_fraction,
                "in (0, 0.5]",
            );
        }
        if !(0.0..1.0).contains(&i.local_damping) {
            bad(
                &mut e,
                "integration.local_damping",
                i.local_damping,
                "in [0, 1)",
            );
        }
        if !(i.skin > 0.0 && i.skin.is_finite()) {
            bad(&mut e, "integration.skin", i.skin, "positive");
        }
        let c = &self.cells;
        if !(c.window == 0.0 || (c.window >= h.increment && c.window <= h.final_strain)) {
            bad(
                &mut e,
                "cells.window",
                c.window,
                "0, or in [shearing.increment, shearing.final_strain]",
            );
        }
        if !(c.map_strain >= 0.0 && c.map_strain.is_finite()) {
            bad(&mut e, "cells.map_strain", c.map_strain, ">= 0");
        }
        if e.is_empty() {
            Ok(())
        } else {
            Err(format!("scene file: out of range:\n{e}"))
        }
    }
}

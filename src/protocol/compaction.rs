//! Isotropic compaction of a periodic cell to a target pressure or void
//! ratio, followed by relaxation to equilibrium.
//!
//! The cell shrinks (or grows) equally in both directions. For a pressure
//! target a [`Servo`] sets the rate from the pressure error and the mean
//! affine modulus, at most `max_rate`, and while `p < p0` at most `max_rate
//! (1 - p / p0)` (a fast compression's own dynamic pressure then limits its
//! rate). For
//! a void-ratio target the rate tapers off linearly over the last `taper`
//! of void ratio and the cell stops exactly at the target, then the packing
//! relaxes at constant volume. Friction is
//! whatever the scene's contact law says: to reach dense states, lower it
//! (to 0) for compaction and restore it afterwards with [`hold_pressure`].

use super::servo::{pressure, Equilibrium, Servo};
use crate::geom::{Mat2, Real};
use crate::scene::Scene;
use crate::status::{Result, Status};

/// What compaction aims at.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CompactionTarget {
    /// Mean stress `p` (compression positive).
    Pressure(Real),
    /// Void ratio `e = (A - A_s) / A_s`.
    VoidRatio(Real),
}

/// How to compact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compaction {
    /// The target.
    pub target: CompactionTarget,
    /// Largest compaction strain rate (1 / time, > 0).
    pub max_rate: Real,
    /// Slowest compaction rate towards a void-ratio target (1 / time, > 0),
    /// the rate near the target, where the packing should stay quasi-static
    /// (an inertial number `rate d sqrt(rho / p)` of 1e-3 or less).
    pub approach_rate: Real,
    /// Void-ratio interval over which a void-ratio target is approached
    /// with a linearly decreasing rate.
    pub taper: Real,
    /// The pressure servo.
    pub servo: Servo,
    /// The equilibrium reached at the end.
    pub equilibrium: Equilibrium,
    /// Cap on all steps of the compaction.
    pub max_steps: u64,
}

/// Where a compaction (or a hold) ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompactionReport {
    /// Steps taken.
    pub steps: u64,
    /// Mean stress at the end (compression positive).
    pub pressure: Real,
    /// Void ratio at the end.
    pub void_ratio: Real,
    /// Unbalanced-force ratio of the last step.
    pub unbalanced_ratio: Real,
    /// Coordination number `2 N_c / N` at the end.
    pub coordination: Real,
    /// Whether the equilibrium criterion was met within the caps.
    pub converged: bool,
}

/// Progress of a long run, passed to the caller's callback.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    /// Steps taken so far.
    pub steps: u64,
    /// Current mean stress.
    pub pressure: Real,
    /// Current void ratio.
    pub void_ratio: Real,
    /// Current unbalanced-force ratio.
    pub unbalanced_ratio: Real,
}

impl Compaction {
    /// The usual [`Compaction::taper`]: a void-ratio target is approached
    /// with a decreasing rate over its last 0.05 of void ratio.
    pub const TAPER: Real = 0.05;

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        let t = match self.target {
            CompactionTarget::Pressure(p) => p,
            CompactionTarget::VoidRatio(e) => e,
        };
        if !t.is_finite()
            || !self.max_rate.is_finite()
            || !self.approach_rate.is_finite()
            || !self.taper.is_finite()
        {
            return Err(Status::NonFiniteInput);
        }
        if t <= 0.0 || self.max_rate <= 0.0 || self.approach_rate <= 0.0 || self.taper <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        self.servo.validate()?;
        self.equilibrium.validate()
    }
}

/// How often (in steps) a long run reports progress.
pub const PROGRESS_EVERY: u64 = 500;

fn report(scene: &Scene, steps: u64, converged: bool) -> CompactionReport {
    CompactionReport {
        steps,
        pressure: pressure(scene),
        void_ratio: scene.void_ratio(),
        unbalanced_ratio: scene.last_stats().unbalanced_ratio,
        coordination: scene.coordination(),
        converged,
    }
}

/// Compacts a periodic `scene` isotropically with time step `dt` (see the
/// module docs). `progress` is called every [`PROGRESS_EVERY`] steps. The
/// cell's velocity gradient is zero on return. A step error (a blow-up, a
/// capacity overflow) is returned as is, with the scene at its last good
/// state.
pub fn compact<F: FnMut(&Progress)>(
    scene: &mut Scene,
    c: &Compaction,
    dt: Real,
    mut progress: F,
) -> Result<CompactionReport> {
    c.validate()?;
    if !scene.cell().periodic {
        return Err(Status::Unsupported);
    }
    let mut steps = 0u64;
    let mut settled = 0u64;
    let out = loop {
        if steps >= c.max_steps {
            break report(scene, steps, false);
        }
        let (rate, error) = match c.target {
            CompactionTarget::Pressure(p0) => {
                let (s, (c1, c2)) = scene.stress_and_moduli();
                let p = -0.5 * (s[(0, 0)] + s[(1, 1)]);
                // The servo (proportional to the error near the target, at
                // most `max_rate`), never faster than `max_rate (1 - p /
                // p0)` while below the target: a fast compression's own
                // dynamic pressure then limits its rate.
                let servo = Servo {
                    max_strain_per_step: c.max_rate * dt,
                    ..c.servo
                };
                let r_servo = servo.rate(-p, -p0, 0.5 * (c1 + c2), dt);
                let r = if p < p0 {
                    r_servo.max(-c.max_rate * (1.0 - p / p0))
                } else {
                    r_servo
                };
                (r, (p - p0).abs() / p0)
            }
            CompactionTarget::VoidRatio(e0) => {
                let e = scene.void_ratio();
                if e <= e0 {
                    (0.0, 0.0)
                } else {
                    // Area changes by (1 + r dt)^2: stop exactly at e0.
                    let a_target = scene.solid_area() * (1.0 + e0);
                    let exact = (libm::sqrt(a_target / scene.cell().area()) - 1.0) / dt;
                    let taper = ((e - e0) / c.taper).min(1.0);
                    let r = -(c.max_rate * taper).max(c.approach_rate);
                    (r.max(exact), 0.0)
                }
            }
        };
        scene.set_velocity_gradient(Mat2::identity() * rate)?;
        let st = match scene.step(dt) {
            Ok(st) => st,
            Err(e) => {
                scene.set_velocity_gradient(Mat2::zeros())?;
                return Err(e);
            }
        };
        steps += 1;
        let at_target = match c.target {
            CompactionTarget::Pressure(_) => true,
            CompactionTarget::VoidRatio(e0) => {
                rate == 0.0 && scene.void_ratio() <= e0 * (1.0 + 1e-12)
            }
        };
        if at_target && st.contacts > 0 && c.equilibrium.met(&st, error) {
            settled += 1;
        } else {
            settled = 0;
        }
        if settled >= c.equilibrium.min_steps.max(1) {
            break report(scene, steps, true);
        }
        if steps % PROGRESS_EVERY == 0 {
            progress(&Progress {
                steps,
                pressure: pressure(scene),
                void_ratio: scene.void_ratio(),
                unbalanced_ratio: st.unbalanced_ratio,
            });
        }
    };
    scene.set_velocity_gradient(Mat2::zeros())?;
    Ok(out)
}

/// Holds the mean stress at `p0` with an isotropic servo until the packing
/// is in equilibrium (e.g. after friction was switched on).
pub fn hold_pressure<F: FnMut(&Progress)>(
    scene: &mut Scene,
    p0: Real,
    servo: &Servo,
    eq: &Equilibrium,
    dt: Real,
    progress: F,
) -> Result<CompactionReport> {
    let c = Compaction {
        target: CompactionTarget::Pressure(p0),
        max_rate: servo.max_strain_per_step / dt,
        approach_rate: servo.max_strain_per_step / dt,
        taper: 1.0,
        servo: *servo,
        equilibrium: *eq,
        max_steps: eq.max_steps,
    };
    compact(scene, &c, dt, progress)
}

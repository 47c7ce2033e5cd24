//! Quasi-static biaxial compression of a periodic cell at constant lateral
//! stress (both Kuhn papers).
//!
//! The vertical strain is applied in equal increments: each increment moves
//! the cell's height over `apply_steps` steps at a constant rate chosen so
//! that the height lands exactly on its programmed value (`h22 = h22_0 (1 -
//! k de)` after increment `k`, engineering strain, compression positive),
//! then the scene relaxes at fixed height until it is in equilibrium
//! ([`Equilibrium`]). Throughout, a [`Servo`] drives the horizontal strain
//! rate so that the average `sigma_11` stays at its initial value.

use super::servo::{Equilibrium, Servo};
use crate::geom::{Mat2, Real};
use crate::scene::Scene;
use crate::status::{Result, Status};

/// The loading program.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biaxial {
    /// Vertical compressive strain per increment (> 0), e.g. 1e-5.
    pub increment: Real,
    /// Steps over which one increment is applied (>= 1).
    pub apply_steps: u32,
    /// The lateral stress servo.
    pub servo: Servo,
    /// Equilibrium after each increment.
    pub equilibrium: Equilibrium,
}

impl Default for Biaxial {
    /// Increments of 1e-5 over 20 steps, default servo and equilibrium.
    fn default() -> Self {
        Biaxial {
            increment: 1e-5,
            apply_steps: 20,
            servo: Servo::default(),
            equilibrium: Equilibrium::default(),
        }
    }
}

impl Biaxial {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        super::servo::validate_increments(
            self.increment,
            self.apply_steps,
            &self.servo,
            &self.equilibrium,
        )
    }
}

/// What one increment did and where it ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IncrementRecord {
    /// Increment number, from 1.
    pub index: u64,
    /// Vertical engineering strain `-(h22 - h22_0) / h22_0` (compression
    /// positive).
    pub strain_vertical: Real,
    /// Horizontal engineering strain `(h11 - h11_0) / h11_0` (extension
    /// positive).
    pub strain_horizontal: Real,
    /// Volumetric strain `(A - A_0) / A_0` (dilation positive).
    pub strain_volumetric: Real,
    /// Average stress from the contacts (tension positive).
    pub stress: Mat2,
    /// Steps taken in this increment (apply plus relaxation).
    pub steps: u64,
    /// Unbalanced-force ratio at the end.
    pub unbalanced_ratio: Real,
    /// Coordination number `2 N_c / N` at the end.
    pub coordination: Real,
    /// Translational plus rotational kinetic energy at the end.
    pub kinetic_energy: Real,
    /// Relative error of `sigma_11` against its target at the end.
    pub lateral_error: Real,
    /// Whether the equilibrium criterion was met within the step cap.
    pub converged: bool,
}

/// A biaxial test in progress: the reference state and the program. It is
/// plain data (`Copy`), so a checkpoint stores it beside the scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiaxialRun {
    /// The program.
    pub program: Biaxial,
    /// Cell matrix at the start.
    pub h0: Mat2,
    /// Target `sigma_11` (tension positive), the initial value.
    pub sigma11: Real,
    /// Initial mean stress `p0` (compression positive), the stress scale.
    pub p0: Real,
    /// Increments done.
    pub done: u64,
}

impl BiaxialRun {
    /// Starts a test from the scene's current (equilibrated) state: the
    /// lateral target is the current `sigma_11`.
    pub fn start(scene: &Scene, program: Biaxial) -> Result<BiaxialRun> {
        program.validate()?;
        let c = scene.cell();
        if !c.periodic {
            return Err(Status::Unsupported);
        }
        if c.h[(0, 1)] != 0.0 || c.h[(1, 0)] != 0.0 {
            // The program is written for a rectangular cell.
            return Err(Status::Unsupported);
        }
        let s = scene.stress(false);
        let p0 = -0.5 * (s[(0, 0)] + s[(1, 1)]);
        if p0 <= 0.0 {
            // Nothing carries load: there is no stress to hold.
            return Err(Status::NonPositiveValue);
        }
        Ok(BiaxialRun {
            program,
            h0: c.h,
            sigma11: s[(0, 0)],
            p0,
            done: 0,
        })
    }

    /// The programmed vertical strain after `k` increments.
    pub fn programmed_strain(&self, k: u64) -> Real {
        k as Real * self.program.increment
    }

    fn lateral_rate(&self, scene: &Scene, dt: Real) -> (Real, Real) {
        let (s, (c1, _)) = scene.stress_and_moduli();
        let rate = self.program.servo.rate(s[(0, 0)], self.sigma11, c1, dt);
        (rate, (s[(0, 0)] - self.sigma11).abs() / self.p0)
    }

    /// Applies the next increment and relaxes the scene (time step `dt`).
    /// On a step error the scene is at its last good state, the velocity
    /// gradient is zero and the increment is not counted.
    pub fn increment(&mut self, scene: &mut Scene, dt: Real) -> Result<IncrementRecord> {
        self.increment_observed(scene, dt, |_, _| {})
    }

    /// [`BiaxialRun::increment`], calling `during(scene, i)` after apply
    /// step `i` (the scene then moves at the loading rate, with the cell's
    /// velocity gradient set: the state to take velocities from).
    pub fn increment_observed<F: FnMut(&Scene, u32)>(
        &mut self,
        scene: &mut Scene,
        dt: Real,
        during: F,
    ) -> Result<IncrementRecord> {
        let r = self.run_increment(scene, dt, during);
        scene.set_velocity_gradient(Mat2::zeros())?;
        r
    }

    fn run_increment<F: FnMut(&Scene, u32)>(
        &mut self,
        scene: &mut Scene,
        dt: Real,
        mut during: F,
    ) -> Result<IncrementRecord> {
        let pr = self.program;
        let k = self.done + 1;
        let h22_target = self.h0[(1, 1)] * (1.0 - self.programmed_strain(k));
        let n = pr.apply_steps;
        let mut steps = 0u64;
        for i in 0..n {
            // The rate that lands exactly on the target in the remaining steps.
            let ratio = h22_target / scene.cell().h[(1, 1)];
            let l22 = (libm::pow(ratio, 1.0 / (n - i) as Real) - 1.0) / dt;
            let (l11, _) = self.lateral_rate(scene, dt);
            scene.set_velocity_gradient(Mat2::new(l11, 0.0, 0.0, l22))?;
            scene.step(dt)?;
            steps += 1;
            during(scene, i);
        }
        let eq = pr.equilibrium;
        let mut settled = 0u64;
        let mut relax = 0u64;
        let converged = loop {
            let (l11, err) = self.lateral_rate(scene, dt);
            let st = *scene.last_stats();
            if relax >= eq.min_steps && eq.met(&st, err) {
                settled += 1;
                if settled >= 2 {
                    break true;
                }
            } else {
                settled = 0;
            }
            if relax >= eq.max_steps {
                break false;
            }
            scene.set_velocity_gradient(Mat2::new(l11, 0.0, 0.0, 0.0))?;
            scene.step(dt)?;
            relax += 1;
        };
        steps += relax;
        self.done = k;
        let h = scene.cell().h;
        let st = *scene.last_stats();
        let (_, err) = self.lateral_rate(scene, dt);
        Ok(IncrementRecord {
            index: k,
            strain_vertical: -(h[(1, 1)] - self.h0[(1, 1)]) / self.h0[(1, 1)],
            strain_horizontal: (h[(0, 0)] - self.h0[(0, 0)]) / self.h0[(0, 0)],
            strain_volumetric: h.determinant() / self.h0.determinant() - 1.0,
            stress: scene.stress(false),
            steps,
            unbalanced_ratio: st.unbalanced_ratio,
            coordination: scene.coordination(),
            kinetic_energy: st.kinetic_translational + st.kinetic_rotational,
            lateral_error: err,
            converged,
        })
    }
}

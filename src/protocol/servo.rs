//! Stress control of a periodic cell and the equilibrium criterion.
//!
//! A servo sets the cell's strain rate in a stress-controlled direction from
//! the stress error: the strain needed to remove the error if the packing
//! responded affinely is `(sigma_target - sigma) / C` with `C` the affine
//! modulus ([`Scene::affine_moduli`]); a fraction `gain` of it is applied
//! per step, capped at `max_strain_per_step`. Since the affine modulus is an
//! upper bound of the packing's stiffness, a gain below 1 never overshoots
//! in the quasi-static limit; 0.2-0.5 settles in a few tens of steps.
//! Stress and strain are tension-positive (the crate's convention).

use crate::geom::Real;
use crate::scene::{Scene, StepStats};
use crate::status::{Result, Status};

/// Gains of a cell stress servo.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Fraction of the affine strain correction applied per step (0, 1].
    pub gain: Real,
    /// Largest strain change per step in a servo-controlled direction.
    pub max_strain_per_step: Real,
}

impl Default for Servo {
    /// Gain 0.3, at most 1e-6 strain per step.
    fn default() -> Self {
        Servo {
            gain: 0.3,
            max_strain_per_step: 1e-6,
        }
    }
}

impl Servo {
    /// Checks `0 < gain <= 1` and a positive, finite strain cap.
    pub fn validate(&self) -> Result<()> {
        if !self.gain.is_finite() || !self.max_strain_per_step.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if self.gain <= 0.0 || self.gain > 1.0 || self.max_strain_per_step <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }

    /// The strain rate (1 / time) that moves `sigma` towards `target` in a
    /// direction of affine modulus `modulus`, for a step `dt`. Without
    /// contacts (`modulus == 0`) the cell is moved at the cap, in the
    /// direction of the error.
    pub fn rate(&self, sigma: Real, target: Real, modulus: Real, dt: Real) -> Real {
        let err = target - sigma;
        let de = if modulus > 0.0 {
            self.gain * err / modulus
        } else if err != 0.0 {
            self.max_strain_per_step.copysign(err)
        } else {
            0.0
        };
        de.clamp(-self.max_strain_per_step, self.max_strain_per_step) / dt
    }
}

/// When a quasi-static state counts as in equilibrium.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// Largest mean unbalanced force over mean contact force
    /// ([`StepStats::unbalanced_ratio`]).
    pub unbalanced_ratio: Real,
    /// Largest stress error of a servo-controlled component, relative to the
    /// reference pressure.
    pub stress_tolerance: Real,
    /// Fewest steps of relaxation (lets a disturbance propagate).
    pub min_steps: u64,
    /// Most steps of relaxation; the state is reported as not converged
    /// beyond it.
    pub max_steps: u64,
}

impl Equilibrium {
    /// The loose criterion at which a compaction stops before the packing
    /// is settled to the strict one: unbalanced ratio 0.05, stress within
    /// 2 % of the target; the step limits of `self`.
    pub fn relaxed(self) -> Equilibrium {
        Equilibrium {
            unbalanced_ratio: 0.05,
            stress_tolerance: 0.02,
            ..self
        }
    }
}

impl Default for Equilibrium {
    /// Unbalanced ratio 1e-3, stress within 0.5 % of p0, 20 to 20 000 steps.
    fn default() -> Self {
        Equilibrium {
            unbalanced_ratio: 1e-3,
            stress_tolerance: 5e-3,
            min_steps: 20,
            max_steps: 20_000,
        }
    }
}

impl Equilibrium {
    /// Checks positive, finite tolerances and `min_steps <= max_steps`.
    pub fn validate(&self) -> Result<()> {
        if !self.unbalanced_ratio.is_finite() || !self.stress_tolerance.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if self.unbalanced_ratio <= 0.0 || self.stress_tolerance <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        if self.min_steps > self.max_steps || self.max_steps == 0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }

    /// Whether a step's statistics and the servo's relative stress error
    /// meet the criterion.
    pub fn met(&self, st: &StepStats, stress_error: Real) -> bool {
        st.unbalanced_ratio <= self.unbalanced_ratio && stress_error <= self.stress_tolerance
    }
}

/// Checks a quasi-static program of increments: a finite strain
/// `increment` in (0, 1), at least one step to apply it, and its servo and
/// equilibrium criterion (the biaxial and the walled programs).
pub(crate) fn validate_increments(
    increment: Real,
    apply_steps: u32,
    servo: &Servo,
    equilibrium: &Equilibrium,
) -> Result<()> {
    if !increment.is_finite() {
        return Err(Status::NonFiniteInput);
    }
    if increment <= 0.0 || increment >= 1.0 || apply_steps == 0 {
        return Err(Status::InvalidArgument);
    }
    servo.validate()?;
    equilibrium.validate()
}

/// Mean stress `p = -(sigma_11 + sigma_22) / 2` (compression positive) of a
/// scene's contacts.
pub fn pressure(scene: &Scene) -> Real {
    let s = scene.stress(false);
    -0.5 * (s[(0, 0)] + s[(1, 1)])
}

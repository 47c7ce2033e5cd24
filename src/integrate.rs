//! Time integrators and damping.
//!
//! Every integrator here is written as one pattern, so one loop serves all:
//!
//! ```text
//! v_d  = v + c_pre dt a_old                 (drift velocity)
//! x'   = M x + dt v_d                       (M = I + dt L: affine cell map)
//! v_e  = v_d + c_eval dt a_old              (velocity seen by dashpots and damping)
//! a'   = a(x', v_d, v_e)                    (forces at the new positions)
//! v'   = v_d + dt (c_kick a_old + c_new a')
//! ```
//!
//! Tangential springs are incremented with the drift velocity `v_d`, which
//! is exactly the motion the positions made in the step; dashpots and
//! damping see `v_e`, the best estimate of the velocity at the new
//! positions. For velocity Verlet `v_e = v + dt a_old` is a second-order
//! prediction of `v(t + dt)`, so a velocity-dependent force stays second
//! order (LAMMPS evaluates it at the half-step velocity, which is first
//! order: its restitution converges linearly in `dt`).
//!
//! | integrator | c_pre | c_eval | c_kick | c_new | as in |
//! |---|---|---|---|---|---|
//! | velocity Verlet | 1/2 | 1/2 | 0 | 1/2 | LAMMPS `nve/sphere` (with a predicted velocity for dashpots) |
//! | symplectic Euler | 0 | 0 | 0 | 1 | PFC central difference, YADE leapfrog (velocities at half steps) |
//! | forward Euler | 0 | 1 | 1 | 0 | the known-bad reference: `a(x_n, v_n)` |
//!
//! Velocities are the fluctuating part `v - L x` in a deforming periodic
//! cell, so a particle without contacts moves affinely with the cell.
//! Rotation uses the same coefficients for the angle and the spin.
//!
//! Stability on an undamped linear oscillator of frequency `w`: velocity
//! Verlet and symplectic Euler are stable for `w dt < 2`; forward Euler
//! multiplies the energy by `1 + (w dt)^2` every step and is never stable.

use crate::geom::Real;
use crate::status::{Result, Status};

/// A time integrator.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Velocity Verlet (kick-drift-kick), second order, symplectic.
    #[default]
    VelocityVerlet = 0,
    /// Symplectic Euler (drift with the current velocity, then kick with the
    /// new forces): the central-difference / leapfrog scheme of PFC and YADE
    /// with velocities at half steps. Second order in positions.
    SymplecticEuler = 1,
    /// Forward (explicit) Euler: first order, unstable for any undamped
    /// oscillation; kept as the known-bad reference.
    ForwardEuler = 2,
}

impl Integrator {
    /// Every integrator, in numeric order.
    pub const ALL: [Integrator; 3] = [
        Integrator::VelocityVerlet,
        Integrator::SymplecticEuler,
        Integrator::ForwardEuler,
    ];

    /// Converts a raw integer (from C).
    pub fn from_raw(raw: i32) -> Result<Integrator> {
        Integrator::ALL
            .iter()
            .copied()
            .find(|i| *i as i32 == raw)
            .ok_or(Status::InvalidArgument)
    }

    /// The coefficients of the pattern above.
    #[inline]
    pub fn coefficients(self) -> Coefficients {
        let c = |pre, eval, kick, new| Coefficients {
            pre,
            eval,
            kick,
            new,
        };
        match self {
            Integrator::VelocityVerlet => c(0.5, 0.5, 0.0, 0.5),
            Integrator::SymplecticEuler => c(0.0, 0.0, 0.0, 1.0),
            Integrator::ForwardEuler => c(0.0, 1.0, 1.0, 0.0),
        }
    }

    /// The largest stable `w dt` on an undamped linear oscillator (infinity
    /// is not representable as "never": forward Euler returns 0).
    pub fn stability_limit(self) -> Real {
        match self {
            Integrator::VelocityVerlet | Integrator::SymplecticEuler => 2.0,
            Integrator::ForwardEuler => 0.0,
        }
    }

    /// A short name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::VelocityVerlet => "velocity-verlet",
            Integrator::SymplecticEuler => "symplectic-euler",
            Integrator::ForwardEuler => "forward-euler",
        }
    }
}

/// The coefficients of one integrator (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Weight of the old acceleration in the drift velocity.
    pub pre: Real,
    /// Weight of the old acceleration added to the drift velocity for the
    /// velocity-dependent forces.
    pub eval: Real,
    /// Weight of the old acceleration in the final kick.
    pub kick: Real,
    /// Weight of the new acceleration in the final kick.
    pub new: Real,
}

/// Damping that acts on the particles (contact damping is part of the
/// contact law).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Damping {
    /// PFC-style local non-viscous damping coefficient `alpha` in `[0, 1)`:
    /// each force (and torque) component `F_k` gets
    /// `-alpha |F_k| sign(v_k)` (dimensionless; 0 = off, PFC's default 0.7).
    pub local: Real,
    /// Global viscous damping rate `c` (1 / time): a force `-c m v` and a
    /// torque `-c I omega` (0 = off).
    pub viscous: Real,
}

impl Damping {
    /// No damping.
    pub const NONE: Damping = Damping {
        local: 0.0,
        viscous: 0.0,
    };

    /// Checks the documented ranges.
    pub fn validate(&self) -> Result<()> {
        if !self.local.is_finite() || !self.viscous.is_finite() {
            return Err(Status::NonFiniteInput);
        }
        if !(0.0..1.0).contains(&self.local) || self.viscous < 0.0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }

    /// The damped value of one force component `f` acting on a degree of
    /// freedom moving at `v`, with `m` its mass (or moment of inertia).
    #[inline(always)]
    pub fn apply(&self, f: Real, v: Real, m: Real) -> Real {
        let mut out = f;
        if self.local > 0.0 && v != 0.0 {
            let d = self.local * f.abs();
            out -= if v > 0.0 { d } else { -d };
        }
        if self.viscous > 0.0 {
            out -= self.viscous * m * v;
        }
        out
    }
}

//! The papers' contact model: a linear normal spring with an optional
//! dashpot and no tension, and (for the frictional law) an incremental
//! linear tangential spring capped by a Coulomb slider (Cundall and Strack
//! 1979).

use super::{ContactForce, ContactKinematics, ContactLaw};
use crate::geom::{sqrt, Real};

/// Normal force of a linear spring-dashpot without tension:
/// `fn = max(0, kn overlap - cn v_n)`, with `cn` the pair constant
/// ([`dashpot_coefficient`]). Without `DASHPOT` the dashpot is left out,
/// as it is at `zeta = 0`.
#[inline(always)]
fn normal_force<const DASHPOT: bool>(kn: Real, zeta: Real, k: &ContactKinematics) -> Real {
    let mut f = kn * k.overlap;
    if DASHPOT && zeta > 0.0 {
        f -= k.pair_constant * k.normal_velocity;
    }
    if f > 0.0 {
        f
    } else {
        0.0
    }
}

/// The normal dashpot coefficient `cn = 2 zeta sqrt(m_eff kn)` (force time
/// / length; 0 without damping), the pair constant of both linear laws.
#[inline(always)]
pub fn dashpot_coefficient(kn: Real, zeta: Real, effective_mass: Real) -> Real {
    if zeta > 0.0 {
        2.0 * zeta * sqrt(effective_mass * kn)
    } else {
        0.0
    }
}

/// Frictionless disks: a linear normal spring and dashpot; no tangential
/// force and no history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frictionless {
    /// Normal stiffness (force / length).
    pub kn: Real,
    /// Normal damping ratio (dimensionless, 0 for elastic contacts).
    pub damping_ratio: Real,
}

impl ContactLaw for Frictionless {
    const HISTORY: usize = 0;
    const TANGENTIAL: bool = false;

    #[inline(always)]
    fn force(&self, k: &ContactKinematics, _: &mut [Real]) -> ContactForce {
        ContactForce {
            normal: normal_force::<true>(self.kn, self.damping_ratio, k),
            tangential: 0.0,
        }
    }

    #[inline(always)]
    fn pair_constant(&self, effective_mass: Real) -> Real {
        dashpot_coefficient(self.kn, self.damping_ratio, effective_mass)
    }

    fn stiffness(&self) -> (Real, Real) {
        (self.kn, 0.0)
    }

    fn damping_ratio(&self) -> Real {
        self.damping_ratio
    }

    fn elastic_energy(&self, overlap: Real, _: &[Real]) -> Real {
        0.5 * self.kn * overlap * overlap
    }
}

/// Linear normal spring and dashpot, incremental linear tangential spring
/// with a Coulomb limit `|ft| <= mu fn` (the model of the three papers with no
/// rolling resistance). History: the tangential force along `t` (one value).
///
/// The increment is `ft -= kt dut` with `dut` the relative tangential
/// displacement of the contact points over the step; in the step a contact
/// forms, `dut` counts only the part of the step since the touch (estimated
/// as `overlap / approach speed`), which keeps the tangential response
/// second order in `dt`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearCoulomb {
    /// Normal stiffness (force / length).
    pub kn: Real,
    /// Tangential stiffness (force / length).
    pub kt: Real,
    /// Friction coefficient (dimensionless).
    pub mu: Real,
    /// Normal damping ratio (dimensionless).
    pub damping_ratio: Real,
}

impl ContactLaw for LinearCoulomb {
    const HISTORY: usize = 1;

    #[inline(always)]
    fn force(&self, k: &ContactKinematics, hist: &mut [Real]) -> ContactForce {
        self.force_with::<true>(k, hist)
    }

    #[inline(always)]
    fn pair_constant(&self, effective_mass: Real) -> Real {
        dashpot_coefficient(self.kn, self.damping_ratio, effective_mass)
    }

    fn stiffness(&self) -> (Real, Real) {
        (self.kn, self.kt)
    }

    fn damping_ratio(&self) -> Real {
        self.damping_ratio
    }

    fn elastic_energy(&self, overlap: Real, hist: &[Real]) -> Real {
        let t = if self.kt > 0.0 {
            0.5 * hist[0] * hist[0] / self.kt
        } else {
            0.0
        };
        0.5 * self.kn * overlap * overlap + t
    }
}

impl LinearCoulomb {
    /// [`ContactLaw::force`], with the dashpot left out unless `DASHPOT`.
    #[inline(always)]
    fn force_with<const DASHPOT: bool>(
        &self,
        k: &ContactKinematics,
        hist: &mut [Real],
    ) -> ContactForce {
        let fnorm = normal_force::<DASHPOT>(self.kn, self.damping_ratio, k);
        let limit = self.mu * fnorm;
        let mut du = k.tangential_velocity * k.dt;
        if hist[0] == 0.0 {
            // A new contact touched part-way through the step: count only
            // the tangential motion since the touch, `overlap / v_approach`
            // ago. Without this the first increment is a full step's and the
            // tangential phase is off by up to `w_t dt` (first order).
            let approach = -k.normal_velocity * k.dt;
            if approach > k.overlap {
                du *= k.overlap / approach;
            }
        }
        // The Coulomb cap as two selects (`limit >= 0`, so the second never
        // undoes the first), which compile without branches: whether a
        // contact slides is not predictable from one contact to the next.
        let ft = hist[0] - self.kt * du;
        let ft = if ft > limit { limit } else { ft };
        let ft = if ft < -limit { -limit } else { ft };
        hist[0] = ft;
        ContactForce {
            normal: fnorm,
            tangential: ft,
        }
    }
}

/// A law whose dashpot can be compiled out, for [`Elastic`].
pub(crate) trait Undamped: ContactLaw {
    /// [`ContactLaw::force`] with the dashpot left out: the force itself
    /// where the damping ratio is 0.
    fn force_undamped(&self, k: &ContactKinematics, hist: &mut [Real]) -> ContactForce;
}

impl Undamped for Frictionless {
    #[inline(always)]
    fn force_undamped(&self, k: &ContactKinematics, _: &mut [Real]) -> ContactForce {
        ContactForce {
            normal: normal_force::<false>(self.kn, self.damping_ratio, k),
            tangential: 0.0,
        }
    }
}

impl Undamped for LinearCoulomb {
    #[inline(always)]
    fn force_undamped(&self, k: &ContactKinematics, hist: &mut [Real]) -> ContactForce {
        self.force_with::<false>(k, hist)
    }
}

/// A law whose damping ratio is zero, with its dashpot compiled out: a
/// scene steps with it when the ratio is 0, so that its force loop neither
/// reads the pair constants nor selects away a zero dashpot force. The
/// forces are those of the law itself, bit for bit (its dashpot term is
/// skipped at a ratio of 0 too).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Elastic<L>(pub L);

impl<L: Undamped> ContactLaw for Elastic<L> {
    const HISTORY: usize = L::HISTORY;
    const TANGENTIAL: bool = L::TANGENTIAL;

    #[inline(always)]
    fn force(&self, k: &ContactKinematics, hist: &mut [Real]) -> ContactForce {
        self.0.force_undamped(k, hist)
    }

    #[inline(always)]
    fn pair_constant(&self, _: Real) -> Real {
        0.0
    }

    fn stiffness(&self) -> (Real, Real) {
        self.0.stiffness()
    }

    fn damping_ratio(&self) -> Real {
        0.0
    }

    fn flip_history(&self, hist: &mut [Real]) {
        self.0.flip_history(hist)
    }

    fn elastic_energy(&self, overlap: Real, hist: &[Real]) -> Real {
        self.0.elastic_energy(overlap, hist)
    }
}

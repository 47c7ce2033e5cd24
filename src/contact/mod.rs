//! Contact laws: the force between two touching disks (or a disk and a
//! wall) from the contact's kinematics and its history.
//!
//! A law is a type implementing [`ContactLaw`]; the force loop is generic
//! over it, so each law is compiled into its own loop with no dynamic
//! dispatch. A law says how many history values it stores per contact
//! ([`ContactLaw::HISTORY`]): zero for a frictionless law, so a frictionless
//! scene stores no tangential history at all. New laws (Hertz-Mindlin,
//! rolling resistance) are new types; the loop does not change.
//!
//! Sign conventions: the contact normal `n` points from disk `i` to disk `j`
//! (from a disk into a wall for wall contacts), the tangent is
//! `t = perp(n)` (n rotated by +90 degrees). The force on `j` is
//! `fn * n + ft * t`, the force on `i` is its opposite; `fn >= 0` pushes the
//! disks apart.

mod dashpot;
mod linear;

pub use dashpot::{damping_ratio_from_restitution, restitution_from_damping_ratio};
pub(crate) use linear::Elastic;
pub use linear::{dashpot_coefficient, Frictionless, LinearCoulomb};

use crate::geom::Real;

/// What a law sees of one contact during one step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactKinematics {
    /// Overlap `r_i + r_j - d > 0` (length).
    pub overlap: Real,
    /// Relative normal velocity of `j` with respect to `i`, positive when the
    /// disks separate (length / time).
    pub normal_velocity: Real,
    /// Relative tangential velocity of `j`'s contact point with respect to
    /// `i`'s, along `t`, spins included (length / time).
    pub tangential_velocity: Real,
    /// Effective mass `m_i m_j / (m_i + m_j)` (the disk's mass on a wall).
    pub effective_mass: Real,
    /// The law's [`ContactLaw::pair_constant`] of this effective mass.
    pub pair_constant: Real,
    /// Time step of the increment (time); the tangential displacement
    /// increment is `tangential_velocity * dt`.
    pub dt: Real,
}

/// The force a law returns for one contact.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactForce {
    /// Normal force on `j` along `n` (force, >= 0 for the laws here).
    pub normal: Real,
    /// Tangential force on `j` along `t` (force).
    pub tangential: Real,
}

/// A contact law. Implementors are small `Copy` parameter sets.
pub trait ContactLaw: Copy {
    /// Number of history values stored per contact (at most 4, checked
    /// when the force loop of the law is compiled).
    const HISTORY: usize;

    /// False when the law never returns a tangential force (then the force
    /// loop skips the torques, which stay zero). Default true.
    const TANGENTIAL: bool = true;

    /// The force of a touching contact. `hist` holds the history from the
    /// previous step (zeros for a new contact) and is updated in place; its
    /// length is [`ContactLaw::HISTORY`].
    fn force(&self, k: &ContactKinematics, hist: &mut [Real]) -> ContactForce;

    /// A value the law derives from a pair's effective mass alone (a
    /// dashpot coefficient, say). A scene computes it once per listed pair
    /// at each pair-list rebuild, so the step does not repeat the divisions
    /// and roots it takes, and hands it back in
    /// [`ContactKinematics::pair_constant`]. The default is the effective
    /// mass itself.
    #[inline(always)]
    fn pair_constant(&self, effective_mass: Real) -> Real {
        effective_mass
    }

    /// Rewrites a history when the contact's orientation is swapped
    /// (`i` and `j` exchanged, `n -> -n`, `t -> -t`). The default leaves it
    /// unchanged, which is right for a tangential force stored along `t`
    /// (the force on the new `j` is `ft` along the new `t`).
    fn flip_history(&self, _hist: &mut [Real]) {}

    /// Largest stiffness of the law in its normal and tangential modes
    /// (force / length), for the critical time step.
    fn stiffness(&self) -> (Real, Real);

    /// The normal damping ratio of the law (0 when undamped).
    fn damping_ratio(&self) -> Real;

    /// Elastic energy stored in a contact with this overlap and history.
    fn elastic_energy(&self, overlap: Real, hist: &[Real]) -> Real;
}

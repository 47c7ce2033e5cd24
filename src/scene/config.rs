//! What a scene is made of: capacities, the contact model, the integrator,
//! damping and the other parameters of a step.

use crate::contact::{ContactLaw, Frictionless, LinearCoulomb};
use crate::geom::{Real, Vec2};
use crate::integrate::{Damping, Integrator};
use crate::status::{Result, Status};

/// Fixed capacities of a scene, set at creation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capacities {
    /// Largest number of particles.
    pub particles: usize,
    /// Largest number of listed pairs (contacts plus near misses within the
    /// skin).
    pub pairs: usize,
    /// Largest number of walls (lines and segments).
    pub walls: usize,
    /// Largest number of listed disk-wall pairs.
    pub wall_pairs: usize,
    /// Largest number of bins (coarser bins are used beyond it).
    pub bins: usize,
}

impl Capacities {
    /// Generous defaults for `n` particles: 6 pairs per particle (a dense
    /// packing with a skin of 0.1 D50 lists about 3), 8 walls, one wall pair
    /// per particle, two bins per particle.
    /// (Saturating: a count whose defaults overflow gives capacities that
    /// [`crate::scene::Scene::size_bytes`] refuses with `CapacityExceeded`.)
    pub fn for_particles(n: usize) -> Capacities {
        Capacities {
            particles: n,
            pairs: n.saturating_mul(6).saturating_add(64),
            walls: 8,
            wall_pairs: n.saturating_add(16),
            bins: n.saturating_mul(2).saturating_add(64),
        }
    }
}

/// The contact model of a scene, chosen once; the step dispatches on it
/// outside the force loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactModel {
    /// Linear normal spring-dashpot, no friction, no history.
    Frictionless(Frictionless),
    /// Linear normal spring-dashpot, linear tangential spring, Coulomb limit.
    LinearCoulomb(LinearCoulomb),
}

impl ContactModel {
    /// History values per contact.
    pub fn history_len(&self) -> usize {
        match self {
            ContactModel::Frictionless(_) => Frictionless::HISTORY,
            ContactModel::LinearCoulomb(_) => LinearCoulomb::HISTORY,
        }
    }

    /// `(kn, kt)` stiffnesses (force / length).
    pub fn stiffness(&self) -> (Real, Real) {
        match self {
            ContactModel::Frictionless(l) => l.stiffness(),
            ContactModel::LinearCoulomb(l) => l.stiffness(),
        }
    }

    /// Normal damping ratio.
    pub fn damping_ratio(&self) -> Real {
        match self {
            ContactModel::Frictionless(l) => l.damping_ratio(),
            ContactModel::LinearCoulomb(l) => l.damping_ratio(),
        }
    }

    /// The law's pair constant ([`ContactLaw::pair_constant`]).
    #[inline]
    pub fn pair_constant(&self, effective_mass: Real) -> Real {
        match self {
            ContactModel::Frictionless(l) => l.pair_constant(effective_mass),
            ContactModel::LinearCoulomb(l) => l.pair_constant(effective_mass),
        }
    }

    /// Rewrites a history for a contact whose orientation is swapped.
    pub fn flip_history(&self, hist: &mut [Real]) {
        match self {
            ContactModel::Frictionless(l) => l.flip_history(hist),
            ContactModel::LinearCoulomb(l) => l.flip_history(hist),
        }
    }

    /// Elastic energy of a contact.
    pub fn elastic_energy(&self, overlap: Real, hist: &[Real]) -> Real {
        match self {
            ContactModel::Frictionless(l) => l.elastic_energy(overlap, hist),
            ContactModel::LinearCoulomb(l) => l.elastic_energy(overlap, hist),
        }
    }

    /// Checks the parameters: finite, stiffnesses positive (kt may be 0),
    /// friction and damping ratio non-negative, damping ratio below 1.
    pub fn validate(&self) -> Result<()> {
        let (kn, kt, mu, z) = match self {
            ContactModel::Frictionless(l) => (l.kn, 0.0, 0.0, l.damping_ratio),
            ContactModel::LinearCoulomb(l) => (l.kn, l.kt, l.mu, l.damping_ratio),
        };
        if ![kn, kt, mu, z].iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if kn <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        if kt < 0.0 || mu < 0.0 || !(0.0..1.0).contains(&z) {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }
}

/// The parameters of a step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepParams {
    /// Contact model.
    pub model: ContactModel,
    /// Time integrator.
    pub integrator: Integrator,
    /// Particle damping.
    pub damping: Damping,
    /// Gravitational acceleration (length / time^2).
    pub gravity: Vec2,
    /// Verlet skin added to the contact distance of listed pairs (length).
    pub skin: Real,
    /// Largest allowed overlap as a fraction of the smaller radius; a step
    /// beyond it is refused with `OverlapTooLarge` (default 0.5).
    pub max_overlap_fraction: Real,
    /// Thickness of the disks (length; default 1): mass is
    /// `density pi r^2 thickness`, stress is per unit volume.
    pub thickness: Real,
}

impl StepParams {
    /// Defaults around a contact model: velocity Verlet, no damping, no
    /// gravity, skin 0 (set it from the particle size, e.g. 0.1 D50),
    /// overlap limit 0.5, thickness 1.
    pub fn new(model: ContactModel) -> StepParams {
        StepParams {
            model,
            integrator: Integrator::VelocityVerlet,
            damping: Damping::NONE,
            gravity: Vec2::zeros(),
            skin: 0.0,
            max_overlap_fraction: 0.5,
            thickness: 1.0,
        }
    }

    /// The contact model.
    pub fn model_ref(&self) -> &ContactModel {
        &self.model
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        self.model.validate()?;
        self.damping.validate()?;
        let v = [
            self.gravity.x,
            self.gravity.y,
            self.skin,
            self.max_overlap_fraction,
            self.thickness,
        ];
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if self.thickness <= 0.0 {
            return Err(Status::NonPositiveValue);
        }
        if self.skin < 0.0 || self.max_overlap_fraction <= 0.0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }
}

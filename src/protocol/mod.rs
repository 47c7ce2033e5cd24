//! Loading protocols of the papers' experiments: sample preparation
//! (polydisperse sizes, placement without overlap), isotropic compaction to
//! a pressure or a void ratio, quasi-static biaxial compression at
//! constant lateral stress with a stress servo (the Kuhn papers), and the
//! walled specimen of Li et al. (deposition, trimming by a polygon,
//! consolidation and shearing at constant mean pressure, [`walled`]). Everything works on a
//! [`crate::scene::Scene`] through its public interface, allocates nothing
//! and is deterministic for a given seed.

pub mod biaxial;
pub mod compaction;
pub mod placement;
pub mod rng;
pub mod servo;
pub mod sizes;
pub mod walled;

pub use biaxial::{Biaxial, BiaxialRun, IncrementRecord};
pub use compaction::{
    compact, hold_pressure, Compaction, CompactionReport, CompactionTarget, Progress,
};
pub use placement::{grid_fraction_limit, loose_square, place_on_grid};
pub use rng::SplitMix64;
pub use servo::{pressure, Equilibrium, Servo};
pub use sizes::{weighted_median, SizeDistribution};

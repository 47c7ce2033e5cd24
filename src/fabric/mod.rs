//! Fabric tensors and the structure identities of Li et al. (internal
//! structure quantification): contact-normal fabric, the
//! stress-force-fabric relation, void-cell and void-vector fabrics, and
//! the void ratio and coordination from cell statistics.
//!
//! Every function works on borrowed input ([`Contacts`], the
//! [`VoidCells`](crate::voidcell::VoidCells) of an analysis, or plain
//! slices) and returns small values; nothing allocates.
//!
//! Conventions:
//! - Directions are unit vectors `n = (cos theta, sin theta)`; a moment
//!   tensor is `N = <n n>` (trace 1), its direction tensor of the third
//!   kind `D = 4 (N - I/2)` (Kanatani 1984) with magnitude
//!   `d = 2 (N_1 - N_2)` ([`Anisotropy`]). Li et al. writes every such
//!   tensor as `d [[cos phi, sin phi], [sin phi, -cos phi]]`; the angles
//!   reported here are the principal directions `phi / 2`.
//! - Stresses are tension positive, as everywhere in the crate; Li et al.
//!   writes compression positive, and fields that keep its sign say so.
//! - Equations whose extracted text is garbled are reconstructed from the
//!   prose and Kanatani (1984); each item says what was reconstructed.

mod cells;
mod contacts;
mod directional;
mod sff;
mod voids;
mod walled;

pub use cells::{
    cell_fabric, cell_fabric_tensor, cell_orientation, shape_index, void_cell_fabric,
    void_cell_vectors, void_vector_fabric, CellFabric, VoidVectorFabric, ISOTROPIC_SHAPE,
};
pub use contacts::{contact_fabric, contact_stress, ContactFabric, Contacts};
pub use directional::{Anisotropy, VectorFit};
pub use sff::{stress_force_fabric, StressForceFabric};
pub use voids::{valence_histogram, void_statistics, VoidStatistics};
pub use walled::{
    walled_statistics, walled_valences, walled_void_vector_iter, walled_void_vectors,
    WalledStatistics,
};

//! Read access to per-particle arrays beyond those of `mod.rs`.

use super::Scene;
use crate::geom::Real;

impl Scene<'_> {
    /// Inverse moments of inertia, in the current (internal) order
    /// (1 / (mass length^2)).
    pub fn inverse_inertias(&self) -> &[Real] {
        &self.s.stat.inv_inertia[..self.n]
    }
}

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

impl Scene<'_> {
    /// Multiplies every particle's velocity by `factor` (spins untouched), as
    /// a thermostat's rescale does (LAMMPS `fix temp/rescale`). The forces
    /// of the current state are kept: the rescale acts between steps like an
    /// impulse, and the next force evaluation sees the new velocities. The
    /// speed bound of the pair list's rebuild test is scaled too.
    ///
    /// Errors: `NonFiniteInput` for a non-finite factor, `InvalidArgument`
    /// for a negative one; nothing is changed then.
    pub fn scale_velocities(&mut self, factor: Real) -> crate::status::Result<()> {
        if !factor.is_finite() {
            return Err(crate::status::Status::NonFiniteInput);
        }
        if factor < 0.0 {
            return Err(crate::status::Status::InvalidArgument);
        }
        for v in &mut self.s.cur.v[..self.n] {
            *v *= factor;
        }
        // The pair list's rebuild test bounds the next step's displacements
        // by the largest speed: it scales with the velocities.
        self.v_max *= factor;
        Ok(())
    }
}

impl Scene<'_> {
    /// The disk-disk contacts of the last force evaluation as the fabric
    /// module takes them ([`crate::fabric::Contacts`]): positions, listed
    /// pairs and shifts, their `[normal, tangential]` forces (pairs with no
    /// force are skipped there), and the periodic cell or the open plane.
    /// Wall contacts are not included.
    pub fn contacts(&self) -> crate::fabric::Contacts<'_> {
        let (pairs, shifts) = self.pairs();
        crate::fabric::Contacts {
            positions: self.positions(),
            pairs,
            shifts,
            forces: self.pair_forces(),
            domain: if self.cell.periodic {
                crate::graph::Domain::Periodic(self.cell.h)
            } else {
                crate::graph::Domain::Open
            },
        }
    }
}

//! Stiffness estimates of the packing, for stress servos.

use super::contact_sums::PairSums;
use super::Scene;
use crate::geom::{Mat2, Real};

impl<'a> Scene<'a> {
    /// The affine (Voigt) estimate of the packing's moduli `C_1111` and
    /// `C_2222` (stress): `(1 / V) sum |b|^2 (kn n_i^4 + kt n_1^2 n_2^2)` over
    /// the contacts that carry a normal force, with `b` the branch vector and
    /// `n = b / |b|` (the tangential term as if every contact sticks).
    /// It is the stress change per unit strain if every contact followed the
    /// cell's deformation affinely, an upper bound of the true stiffness; a
    /// servo that divides by it never overshoots for a gain below 1.
    pub fn affine_moduli(&self) -> (Real, Real) {
        let vol = self.cell.h.determinant() * self.params.thickness;
        let (_, c1, c2) = self.contact_pass(false, true);
        (c1 / vol, c2 / vol)
    }

    /// [`Scene::stress`] (without the kinetic part) and
    /// [`Scene::affine_moduli`] from one pass over the contacts, for servos
    /// that need both every step; the same numbers, bit for bit.
    pub fn stress_and_moduli(&self) -> (Mat2, (Real, Real)) {
        let vol = self.cell.h.determinant() * self.params.thickness;
        let (s, c1, c2) = self.contact_pass(true, true);
        (s / vol, (c1 / vol, c2 / vol))
    }

    /// One pass over the listed pairs: `-sum b (x) f_j` over the pairs with a
    /// force (when `stress`) and the unnormalised affine moduli over those
    /// with a normal force (when `moduli`). Volume division is the caller's.
    pub(super) fn contact_pass(&self, stress: bool, moduli: bool) -> (Mat2, Real, Real) {
        let (pairs, shifts) = self.pairs();
        let sums = PairSums {
            x: self.positions(),
            pairs,
            shifts,
            forces: self.pair_forces(),
            h: self.cell.h,
            k: self.params.model.stiffness(),
        };
        match (stress, moduli) {
            (true, true) => sums.sums::<true, true>(self.lanes),
            (true, false) => sums.sums::<true, false>(self.lanes),
            (false, true) => sums.sums::<false, true>(self.lanes),
            (false, false) => (Mat2::zeros(), 0.0, 0.0),
        }
    }

    /// Total solid area of the disks (length^2).
    pub fn solid_area(&self) -> Real {
        self.radii()
            .iter()
            .map(|r| core::f64::consts::PI * r * r)
            .sum()
    }

    /// Void ratio `(A - A_s) / A_s` of the cell (area `det h`) against the
    /// disks' solid area.
    pub fn void_ratio(&self) -> Real {
        let solid = self.solid_area();
        (self.cell.area() - solid) / solid
    }

    /// Coordination number `2 N_c / N` with `N_c` the contacts that carry a
    /// normal force (all particles counted, rattlers included).
    pub fn coordination(&self) -> Real {
        if self.n == 0 {
            return 0.0;
        }
        let nc = self.pair_forces().iter().filter(|f| f[0] > 0.0).count();
        2.0 * nc as Real / self.n as Real
    }
}

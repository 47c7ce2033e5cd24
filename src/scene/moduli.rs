//! Stiffness estimates of the packing, for stress servos.

use super::Scene;
use crate::geom::{shift_vec, Real};

impl<'a> Scene<'a> {
    /// The affine (Voigt) estimate of the packing's moduli `C_1111` and
    /// `C_2222` (stress): `(1 / V) sum |b|^2 (kn n_i^4 + kt n_1^2 n_2^2)` over
    /// the contacts that carry a normal force, with `b` the branch vector and
    /// `n = b / |b|` (the tangential term as if every contact sticks).
    /// It is the stress change per unit strain if every contact followed the
    /// cell's deformation affinely, an upper bound of the true stiffness; a
    /// servo that divides by it never overshoots for a gain below 1.
    pub fn affine_moduli(&self) -> (Real, Real) {
        let h = self.cell.h;
        let vol = h.determinant() * self.params.thickness;
        let (kn, kt) = self.params.model.stiffness();
        let (pairs, shifts) = self.pairs();
        let forces = self.pair_forces();
        let (mut c1, mut c2) = (0.0, 0.0);
        for ((pair, s), f) in pairs.iter().zip(shifts).zip(forces) {
            if f[0] <= 0.0 {
                continue;
            }
            let b =
                self.s.cur.x[pair[1] as usize] + shift_vec(&h, *s) - self.s.cur.x[pair[0] as usize];
            let l2 = b.norm_squared();
            if l2 > 0.0 {
                let cross = kt * b.x * b.x * b.y * b.y / l2;
                c1 += kn * b.x * b.x * b.x * b.x / l2 + cross;
                c2 += kn * b.y * b.y * b.y * b.y / l2 + cross;
            }
        }
        (c1 / vol, c2 / vol)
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

//! The stress-force-fabric relation (Li et al., eqs. 1, 2, 6 and 7; Li and
//! Yu 2013 after Rothenburg and Bathurst 1989).
//!
//! Li et al. counts every particle-particle contact twice, once per side,
//! with the contact vector `v` from the contact point to that particle's
//! centre, its direction `n = v / |v|`, and the force `f` on that particle:
//! `M = 2 N_c` entries, and eq. 1 reads `sigma = (M / V) <v (x) f>`
//! (compression positive). The directional dependence of `v` and `f` is
//! fitted with the rank-two forms the paper uses,
//! `<v>|n ~ v0 (n + G^c n)` and `<f>|n ~ f0 (n + G^f n)`, here by least
//! squares over the entries ([`VectorFit`]): `v0 (I + G^c) = <v n> N^-1`,
//! `f0 (I + G^f) = <f n> N^-1`, with `N = <n n>`. The residuals of these
//! fits are orthogonal to `n`, which turns the relation into an identity:
//!
//! `(M / V) <v (x) f> = (M v0 f0 / 2V) (I + G^c)(I + D/2)(I + G^f)^T
//!  + (M / V) <r^v (x) r^f>`
//!
//! with `D = 4 (N - I/2)` and `r` the residuals. Expanded,
//! `(I + G^c)(I + D/2)(I + G^f)^T = I + D/2 + G^c + G^f^T + J` where the
//! joint products `J = G^c D/2 + D G^f^T/2 + G^c G^f^T + G^c D G^f^T/2` are
//! of second order. Eq. 2 of Li et al.,
//! `sigma ~ (M / 2V) zeta v0 f0 [(1 + h) I + G^f^T + D/2 + G^c]`, keeps the
//! first-order terms; its scalars are reconstructed as
//! `h = tr(J) / 2` (the paper's "contribution from the joint products") and
//! `zeta` such that the first invariant is exact (the paper's isotropic
//! correlation of `v` and `f` in one direction, about 1.025 there).
//! The garbled eq. 2 prints a `G^v_ij` as its last term; it is the contact
//! vector tensor `G^c`, as the following prose says.
//!
//! Eq. 6, `L^c = <v n> = v0 [(I + G^c)/2 + (D + G^c D)/4]`, is the same
//! identity with `f` replaced by `n` (exact here, not an approximation; the
//! paper prints the last product as `D_im G_jm`, the transpose of
//! `(G^c D)_ij` when the skew parts vanish). Eq. 7,
//! `sigma ~ (M / 2V) zeta v0 f0 (I + C^c + G^f^T)` with
//! `C^c = 2 L^c / tr(L^c) - I = G^c + D/2 + O(2)`, folds the contact
//! normal density and the contact vector anisotropy into one tensor.
//!
//! For disks `v` is parallel to `n`, so the fit of a purely radial length
//! variation `|v| = l0 (1 + a_l cos 2(theta - theta_l))` under an isotropic
//! density gives `G^c` of magnitude `a_l / 2` (half goes to the normal,
//! half to the tangential part of the fitted vector): the classical
//! `q / p = (a_c + a_l + a_n + a_t) / 2` of Rothenburg and Bathurst is the
//! deviator of `D/2 + G^c + G^f^T`, with `d^c = a_c` and, when the force
//! anisotropies are coaxial, `B^f = (a_n + a_t) / 2`.

use super::contacts::{contact_fabric, positive, ContactFabric, Contacts};
use super::directional::{Anisotropy, Moments, VectorFit};
use crate::geom::{outer, Mat2, Real};
use crate::status::{Result, Status};

/// The stress-force-fabric decomposition of a set of contacts. The fits,
/// `J` and the residual correlation keep Li et al.'s sign (compression
/// gives `f0 > 0`); the stresses are tension positive like the rest of the
/// crate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressForceFabric {
    /// Entries `M = 2 N_c` (both sides of every contact, Li et al.).
    pub entries: usize,
    /// The volume `V` the stress is averaged over (length^3).
    pub volume: Real,
    /// Contact-normal fabric: `N`, `D`, `d^c` (eqs. 3-5).
    pub normal: ContactFabric,
    /// Contact vector moment tensor `L^c = <v n>` (eq. 6, length);
    /// `tr(L^c)` is the mean contact vector length.
    pub vector_moment: Mat2,
    /// `C^c = 2 L^c / tr(L^c) - I` (before eq. 7).
    pub combined: Anisotropy,
    /// Fit of the contact vectors, `v0 (I + G^c)`: `scale = v0` (length),
    /// `g = G^c`, `anisotropy` its magnitude `B^c` and direction.
    pub vector: VectorFit,
    /// Fit of the contact forces, `f0 (I + G^f)`: `scale = f0` (force),
    /// `g = G^f` (with the normal and tangential parts together),
    /// `anisotropy` the magnitude `B^f` and direction `beta^f / 2`.
    pub force: VectorFit,
    /// Joint products `J` (second order, dimensionless).
    pub joint: Mat2,
    /// Residual correlation `<r^v (x) r^f>` (length force).
    pub residual: Mat2,
    /// `h = tr(J) / 2` (eq. 2).
    pub h: Real,
    /// `zeta` of eq. 2, from the first invariant.
    pub zeta: Real,
    /// The contact stress, tension positive: `-(M / V) <v (x) f>` (eq. 1
    /// with the crate's sign), computed as [`super::contact_stress`] does
    /// (the same bits).
    pub stress: Mat2,
}

impl StressForceFabric {
    /// `M v0 f0 / 2V`, the prefactor of eqs. 2 and 7 without `zeta`
    /// (force / length^2).
    pub fn prefactor(&self) -> Real {
        self.entries as Real * self.vector.scale * self.force.scale / (2.0 * self.volume)
    }

    /// The exact decomposition, tension positive:
    /// `-[(M v0 f0 / 2V)(I + D/2 + G^c + G^f^T + J) + (M / V) <r^v r^f>]`.
    /// Equal to the field `stress` to rounding.
    pub fn stress_exact(&self) -> Mat2 {
        let first = Mat2::identity() + self.first_order();
        let m_v = self.entries as Real / self.volume;
        -((first + self.joint) * self.prefactor() + self.residual * m_v)
    }

    /// Eq. 2, tension positive:
    /// `-(M / 2V) zeta v0 f0 [(1 + h) I + G^f^T + D/2 + G^c]`. Its first
    /// invariant is exact; its deviator is exact to first order in the
    /// anisotropies.
    pub fn stress_eq2(&self) -> Mat2 {
        let t = Mat2::identity() * (1.0 + self.h) + self.first_order();
        -t * (self.zeta * self.prefactor())
    }

    /// Eq. 7, tension positive: `-(M / 2V) zeta v0 f0 (I + C^c + G^f^T)`,
    /// exact to first order in the anisotropies (its first invariant lacks
    /// the factor `1 + h`).
    pub fn stress_eq7(&self) -> Mat2 {
        let t = Mat2::identity() + self.combined.tensor + self.force.g.transpose();
        -t * (self.zeta * self.prefactor())
    }

    /// `D/2 + G^c + G^f^T`.
    fn first_order(&self) -> Mat2 {
        self.normal.anisotropy.tensor * 0.5 + self.vector.g + self.force.g.transpose()
    }
}

/// The stress-force-fabric decomposition of `contacts` averaged over
/// `volume` (see the module notes).
///
/// Errors: those of [`Contacts::validate`]; `LengthMismatch` when `forces`
/// is empty or no pair counts; `NonPositiveValue` for a `volume <= 0` or
/// not finite; `InvalidArgument` when the contact normals are all parallel
/// (`det N <= 1e-12`: no fit in two dimensions) or the mean normal force
/// `f0` is zero.
pub fn stress_force_fabric(contacts: &Contacts, volume: Real) -> Result<StressForceFabric> {
    if contacts.forces.is_empty() {
        return Err(Status::LengthMismatch);
    }
    if !positive(volume) {
        return Err(Status::NonPositiveValue);
    }
    let normal = contact_fabric(contacts)?;
    // Both sides of a contact enter Li et al.'s averages: n n and f n are
    // the same on both (n and f flip together), the two contact vectors
    // t |b| and (1 - t) |b| along their normals give |b| n n together, and
    // v (x) f adds up to b (x) f_j. Averages over the M = 2 N_c entries are
    // therefore pair means of n n, (|b| / 2) n n and f n.
    let mut vec = Moments::default();
    let mut force = Moments::default();
    let mut stress = Mat2::zeros();
    for br in contacts.branches() {
        vec.add(br.n * (0.5 * br.len), br.n);
        force.add(br.f, br.n);
        stress -= outer(br.b, br.f);
    }
    let stress = stress / volume;
    let (nn, vn) = vec.means();
    let (_, fnm) = force.means();
    let vector = VectorFit::new(&vn, &nn)?;
    let force = VectorFit::new(&fnm, &nn)?;
    let m = 2 * normal.contacts;
    // Residual correlation over both sides: the sides' contact vectors
    // are t |b| (-n) and (1 - t) |b| n, their residuals against A n add
    // up, with the force residual's sign flip, to (|b| n - 2 A^v n) (x) r^f
    // per pair; the contact point t cancels.
    let mut res = Mat2::zeros();
    for br in contacts.branches() {
        let rv = br.n * br.len - vector.a * br.n * 2.0;
        res += outer(rv, force.residual(br.f, br.n));
    }
    let residual = res / m as Real;
    let d = normal.anisotropy.tensor;
    let (gc, gft) = (vector.g, force.g.transpose());
    let joint = (gc * d + d * gft) * 0.5 + gc * gft + gc * d * gft * 0.5;
    let h = 0.5 * joint.trace();
    let pre = m as Real * vector.scale * force.scale / (2.0 * volume);
    let zeta = -stress.trace() / (2.0 * pre * (1.0 + h));
    if !zeta.is_finite() {
        return Err(Status::InvalidArgument);
    }
    Ok(StressForceFabric {
        entries: m,
        volume,
        normal,
        vector_moment: vn,
        combined: Anisotropy::of_deviator(&(vn * (2.0 / vn.trace()) - Mat2::identity())),
        vector,
        force,
        joint,
        residual,
        h,
        zeta,
        stress,
    })
}

//! Contacts as the fabric sees them, their validation, the contact-normal
//! fabric (Li et al., eqs. 3-5) and the contact stress (eq. 1).

use super::directional::Anisotropy;
use crate::geom::{finite2, outer, perp, shift_vec, sqrt, Mat2, Real, Shift, Vec2};
use crate::graph::Domain;
use crate::status::{Result, Status};

/// Particle contacts with their forces, borrowed from the caller.
///
/// A contact `c` joins particle `i = pairs[c][0]` to the image of
/// `j = pairs[c][1]` under shift `n = shifts[c]`: branch vector
/// `b = x_j + h n - x_i`, unit normal `n_c = b / |b|`. Radii are not
/// needed: every quantity here sums both sides of a contact, and the
/// contact point cancels from those sums.
#[derive(Clone, Copy, Debug)]
pub struct Contacts<'a> {
    /// Particle centres (length).
    pub positions: &'a [Vec2],
    /// Particle index pairs `[i, j]`.
    pub pairs: &'a [[u32; 2]],
    /// Image shift of each pair, or empty for "all zero".
    pub shifts: &'a [Shift],
    /// Force on `j` of each pair as `[normal, tangential]` components
    /// along `n_c` and `perp(n_c)` (compression has a positive normal
    /// component), as [`crate::scene::Scene::pair_forces`] and
    /// `dem2d_contact_forces` give them (force). Pairs with both components
    /// zero are not contacts and are skipped (Li et al.: a contact exists
    /// only where there is an interaction). Empty: every pair is a
    /// contact, and only geometric fabrics can be computed.
    pub forces: &'a [[Real; 2]],
    /// Open plane or periodic cell.
    pub domain: Domain,
}

/// `x` is finite and positive (false for NaN).
#[inline]
pub(crate) fn positive(x: Real) -> bool {
    x.is_finite() && x > 0.0
}

/// One counted contact: branch vector, its length, unit normal and the
/// force on `j` as a vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Branch {
    pub b: Vec2,
    pub len: Real,
    pub n: Vec2,
    pub f: Vec2,
}

impl<'a> Contacts<'a> {
    /// Checks lengths, values, indices, shifts and the cell. Errors:
    /// `LengthMismatch` (shifts or forces of the wrong length),
    /// `NonFiniteInput`, `DegenerateCell` (`det h <= 0`), `IndexOutOfRange`,
    /// `InvalidArgument` (a shift in an open domain, a shift beyond
    /// [`MAX_SHIFT`](crate::graph::MAX_SHIFT), a counted contact of zero length).
    pub fn validate(&self) -> Result<()> {
        let n_c = self.pairs.len();
        if !(self.shifts.is_empty() || self.shifts.len() == n_c)
            || !(self.forces.is_empty() || self.forces.len() == n_c)
        {
            return Err(Status::LengthMismatch);
        }
        if let Domain::Periodic(h) = self.domain {
            if !h.iter().all(|v| v.is_finite()) {
                return Err(Status::NonFiniteInput);
            }
            if h.determinant() <= 0.0 {
                return Err(Status::DegenerateCell);
            }
        }
        if !self.positions.iter().all(|x| finite2(*x))
            || !self.forces.iter().flatten().all(|f| f.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        let n_p = self.positions.len();
        for (c, &pair) in self.pairs.iter().enumerate() {
            crate::graph::check_contact(pair, self.shift(c), n_p, self.domain)?;
        }
        for c in 0..n_c {
            if let Some(br) = self.branch(c) {
                if !positive(br.len) {
                    return Err(Status::InvalidArgument);
                }
            }
        }
        Ok(())
    }

    /// Image shift of pair `c` (zero when `shifts` is empty).
    #[inline]
    pub fn shift(&self, c: usize) -> Shift {
        crate::geom::shift_at(self.shifts, c)
    }

    /// Whether pair `c` is a contact (a non-zero force, or no forces given).
    #[inline]
    pub fn counts(&self, c: usize) -> bool {
        self.forces.is_empty() || self.forces[c] != [0.0, 0.0]
    }

    /// Number of contacts (pairs that count).
    pub fn count(&self) -> usize {
        (0..self.pairs.len()).filter(|&c| self.counts(c)).count()
    }

    /// Branch, normal and force of pair `c`, or `None` when it does not
    /// count. Call after [`Contacts::validate`].
    #[inline]
    pub(crate) fn branch(&self, c: usize) -> Option<Branch> {
        if !self.counts(c) {
            return None;
        }
        let [i, j] = self.pairs[c];
        let h = self.domain.cell();
        let b =
            self.positions[j as usize] + shift_vec(&h, self.shift(c)) - self.positions[i as usize];
        let len = sqrt(b.norm_squared());
        let n = b / len;
        let f = match self.forces.get(c) {
            Some(&[fnorm, ft]) => n * fnorm + perp(n) * ft,
            None => Vec2::zeros(),
        };
        Some(Branch { b, len, n, f })
    }

    /// Every counted contact, in pair order.
    pub(crate) fn branches(&self) -> impl Iterator<Item = Branch> + '_ {
        (0..self.pairs.len()).filter_map(move |c| self.branch(c))
    }
}

/// The contact-normal fabric (Li et al., eqs. 3-5; Kanatani 1984).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactFabric {
    /// Contacts counted, `N_c` (each pair once; Li et al. counts both sides,
    /// `M = 2 N_c`, which leaves every average here unchanged).
    pub contacts: usize,
    /// Moment tensor (fabric tensor of the first kind)
    /// `N = phi = (1 / N_c) sum n n` (eq. 5): symmetric, trace 1.
    pub moment: Mat2,
    /// Fabric tensor of the third kind `D = 4 (N - I/2)` with magnitude
    /// `d^c = 2 (N_1 - N_2)` (the Rothenburg-Bathurst `a`) and major
    /// principal direction `phi^c / 2`.
    pub anisotropy: Anisotropy,
}

impl ContactFabric {
    /// Fabric tensor of the second kind `F = I + D = 4 (N - I/4)` (eq. 4).
    pub fn second_kind(&self) -> Mat2 {
        Mat2::identity() + self.anisotropy.tensor
    }

    /// The density of contact normals approximated to rank two,
    /// `E(n) = (1 + D : n n) / (2 pi)` (eq. 3), per radian, in the direction
    /// of the unit vector `n`. It is negative in some directions when
    /// `d^c > 1`.
    pub fn density(&self, n: Vec2) -> Real {
        (1.0 + self.anisotropy.along(n)) / (2.0 * core::f64::consts::PI)
    }
}

/// The contact-normal fabric of `contacts` (Li et al., eq. 5).
///
/// Errors: those of [`Contacts::validate`]; `LengthMismatch` when no pair
/// counts.
pub fn contact_fabric(contacts: &Contacts) -> Result<ContactFabric> {
    contacts.validate()?;
    let mut nn = Mat2::zeros();
    let mut k = 0usize;
    for br in contacts.branches() {
        nn += outer(br.n, br.n);
        k += 1;
    }
    if k == 0 {
        return Err(Status::LengthMismatch);
    }
    let moment = nn / k as Real;
    Ok(ContactFabric {
        contacts: k,
        moment,
        anisotropy: Anisotropy::of_moment(&moment),
    })
}

/// The average stress of the contacts, `sigma = -(1 / V) sum b (x) f_j`
/// over the counted pairs, tension positive (force / length^2 for a volume
/// in length^3; `V = det h` times the thickness on a torus). Li et al.,
/// eq. 1 sums `v (x) f` over both sides of every contact, with `v` from
/// the contact point to each particle centre and `f` the force on that
/// particle, compression positive: the two sides add up to `b (x) f_j`,
/// so this is eq. 1 with the crate's sign. The same numbers as
/// [`crate::scene::Scene::stress`] without the kinetic part.
///
/// Errors: those of [`Contacts::validate`]; `LengthMismatch` when `forces`
/// is empty; `NonPositiveValue` when `volume <= 0` or is not finite.
pub fn contact_stress(contacts: &Contacts, volume: Real) -> Result<Mat2> {
    contacts.validate()?;
    if contacts.forces.is_empty() {
        return Err(Status::LengthMismatch);
    }
    if !positive(volume) {
        return Err(Status::NonPositiveValue);
    }
    let mut s = Mat2::zeros();
    for br in contacts.branches() {
        s -= outer(br.b, br.f);
    }
    Ok(s / volume)
}

//! Void-cell fabrics (Li et al., eqs. 8-10) and void-vector fabrics
//! (eqs. 21-23).

use super::directional::{Anisotropy, Moments, VectorFit};
use crate::geom::{finite2, outer, sqrt, Mat2, Real, Vec2};
use crate::status::{Result, Status};
use crate::voidcell::VoidCells;

/// Cells whose shape index is below this have no orientation: their `Z`
/// is isotropic to rounding (a square or an equilateral triangle gives
/// about 1e-16), and they count as the isotropic average `I/2` in the
/// orientation tensor.
pub const ISOTROPIC_SHAPE: Real = 1e-9;

/// The void-cell shape index of Li et al. (after eq. 8),
/// `Delta = (sqrt(Z1/Z2) - 1) / (sqrt(Z1/Z2) + 1)
///        = (sqrt Z1 - sqrt Z2) / (sqrt Z1 + sqrt Z2)`
/// for the principal values `Z1 >= Z2 >= 0` of `Z = 4 I / A`: 0 for a
/// circle (or a square, or an equilateral triangle), `(a - b) / (a + b)`
/// for an ellipse or an `a` by `b` rectangle, 1 for a segment. 0 for a
/// zero `Z`.
pub fn shape_index(z: &Mat2) -> Real {
    let (z1, z2) = principal(z);
    let (s1, s2) = (sqrt(z1.max(0.0)), sqrt(z2.max(0.0)));
    if s1 + s2 > 0.0 {
        (s1 - s2) / (s1 + s2)
    } else {
        0.0
    }
}

/// The fabric tensor `S^v` of one void cell (Li et al., before eq. 10):
/// principal values `A (1 + Delta) / 2` and `A (1 - Delta) / 2` along the
/// principal directions of `Z`, so `tr S^v = A`. Reconstructed in closed
/// form as `S^v = (A / 2) I + A dev(Z) / (tr Z + 2 sqrt(det Z))`, which
/// needs no eigenvectors (`tr Z + 2 sqrt(det Z) = (sqrt Z1 + sqrt Z2)^2`).
/// For an `a` by `b` rectangle it is `a b / (a + b) diag(a, b)` (length^2).
pub fn cell_fabric_tensor(area: Real, z: &Mat2) -> Mat2 {
    let zs = crate::geom::sym(z);
    let tr = zs.trace();
    let den = tr + 2.0 * sqrt(zs.determinant().max(0.0));
    let half = Mat2::identity() * (0.5 * area);
    if den > 0.0 {
        half + (zs - Mat2::identity() * (0.5 * tr)) * (area / den)
    } else {
        half
    }
}

/// The orientation of a void cell: the unit major principal direction of
/// `Z` (Li et al., "its principal direction gives information on the void
/// cell orientation"), or `None` when the shape index is below
/// [`ISOTROPIC_SHAPE`].
pub fn cell_orientation(z: &Mat2) -> Option<Vec2> {
    if shape_index(z) < ISOTROPIC_SHAPE {
        return None;
    }
    let t = Anisotropy::of_deviator(z).direction;
    Some(Vec2::new(crate::geom::cos(t), crate::geom::sin(t)))
}

/// Principal values `(Z1, Z2)`, `Z1 >= Z2`, of the symmetric part of `z`.
fn principal(z: &Mat2) -> (Real, Real) {
    let m = 0.5 * (z[(0, 0)] + z[(1, 1)]);
    let a = Anisotropy::of_deviator(z).magnitude;
    (m + a, m - a)
}

/// The void-cell fabrics of an assembly (Li et al., eqs. 9 and 10).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CellFabric {
    /// Cells `N^v`.
    pub cells: usize,
    /// `F^s = (1 / N^v) sum S^v` (eq. 10, length^2), an unweighted mean
    /// of tensors that each scale with their cell's area.
    pub tensor: Mat2,
    /// Mean cell area `tr F^s` (length^2).
    pub mean_area: Real,
    /// `4 dev(F^s) / tr(F^s)` with magnitude
    /// `d^F = 2 (F1 - F2) / (F1 + F2)` (after eq. 10) and the major
    /// principal direction of `F^s`.
    pub anisotropy: Anisotropy,
    /// Mean shape index `Delta` of the cells.
    pub mean_shape: Real,
    /// Moment tensor of the cell orientations `N^S = (1 / N^v) sum o o`,
    /// with `I / 2` for a cell without orientation (trace 1).
    pub orientation: Mat2,
    /// Direction tensor of the orientations, `D^S = 4 (N^S - I/2)`, with
    /// magnitude `d^S` (eq. 9).
    pub orientation_anisotropy: Anisotropy,
    /// Cells without orientation (shape index below [`ISOTROPIC_SHAPE`]).
    pub isotropic_cells: usize,
}

/// The void-cell fabrics of cells with areas `area` and second moments of
/// area about their centroids `inertia` (`I_ij = int r_i r_j dA`), from
/// which `Z = 4 I / A` (eq. 8).
///
/// Errors: `LengthMismatch` (different lengths, or no cells);
/// `NonFiniteInput`; `ZeroAreaCell` (an area `<= 0`).
pub fn cell_fabric(area: &[Real], inertia: &[Mat2]) -> Result<CellFabric> {
    if area.len() != inertia.len() || area.is_empty() {
        return Err(Status::LengthMismatch);
    }
    let mut out = CellFabric {
        cells: area.len(),
        ..CellFabric::default()
    };
    let mut f = Mat2::zeros();
    let mut o = Mat2::zeros();
    let mut shape = 0.0;
    for (&a, i) in area.iter().zip(inertia) {
        if !a.is_finite() || !i.iter().all(|v| v.is_finite()) {
            return Err(Status::NonFiniteInput);
        }
        if a <= 0.0 {
            return Err(Status::ZeroAreaCell);
        }
        let z = i * (4.0 / a);
        f += cell_fabric_tensor(a, &z);
        shape += shape_index(&z);
        match cell_orientation(&z) {
            Some(e) => o += outer(e, e),
            None => {
                o += Mat2::identity() * 0.5;
                out.isotropic_cells += 1;
            }
        }
    }
    let k = area.len() as Real;
    out.tensor = f / k;
    out.mean_area = out.tensor.trace();
    out.anisotropy = Anisotropy::of_moment(&out.tensor);
    out.mean_shape = shape / k;
    out.orientation = o / k;
    out.orientation_anisotropy = Anisotropy::of_moment(&out.orientation);
    Ok(out)
}

/// [`cell_fabric`] of the cells of a void-cell analysis.
pub fn void_cell_fabric(cells: &VoidCells) -> Result<CellFabric> {
    cell_fabric(cells.area, cells.inertia)
}

/// The void-vector fabrics (Li et al., eqs. 21-23). The direction of a void
/// vector `v` is `n = v / |v|`; vectors of zero length have none and are
/// skipped.
///
/// The mean void vector in direction `n` is fitted as `U0 (n + G^v n)`
/// by least squares ([`VectorFit`]), the treatment the paper applies to
/// the contact vectors: then `H^v = U0 (I + G^v)` (eq. 23) is the fitted
/// matrix itself, the component of the fit along `n` is
/// `U0 (1 + B^v cos(2 theta - beta^v))` (eq. 22), and the moment tensor
/// `L^v = <v n> = U0 [(I + G^v)/2 + (D^v + G^v D^v)/4]` holds exactly (the
/// expansion after eq. 23). Because void vectors are radial (`v = |v| n`),
/// under an isotropic density a length variation of amplitude `a` gives
/// `B^v = a / 2`; with few directions (a lattice) the fit interpolates
/// exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VoidVectorFabric {
    /// Void vectors counted `M` (non-zero length).
    pub vectors: usize,
    /// Moment tensor of the directions `N^v = <n n>` (trace 1).
    pub moment: Mat2,
    /// `D^v = 4 (N^v - I/2)` with magnitude `d^v` (eq. 21).
    pub density: Anisotropy,
    /// `L^v = <v n>` (length); `tr L^v` is the mean void vector length.
    pub vector_moment: Mat2,
    /// The fit: `a = H^v` (eq. 23, length), `scale = U0` (the directional
    /// average of the void vector length, the paper's `v0`), `g = G^v`,
    /// `anisotropy` the magnitude `B^v` and direction `beta^v / 2`
    /// (eq. 22).
    pub fit: VectorFit,
}

/// The void-vector fabrics of the vectors `v` (see [`VoidVectorFabric`]).
///
/// Errors: `NonFiniteInput`; `LengthMismatch` when no vector has a
/// non-zero length; `InvalidArgument` when all are parallel (no fit in two
/// dimensions).
pub fn void_vector_fabric(v: &[Vec2]) -> Result<VoidVectorFabric> {
    vector_fabric_of(v.iter().copied())
}

/// [`void_vector_fabric`] of the vectors an iterator gives (walked twice:
/// the check, then the sums).
pub(crate) fn vector_fabric_of(v: impl Iterator<Item = Vec2> + Clone) -> Result<VoidVectorFabric> {
    if !v.clone().all(finite2) {
        return Err(Status::NonFiniteInput);
    }
    let mut m = Moments::default();
    for x in v {
        let len = sqrt(x.norm_squared());
        if len > 0.0 {
            m.add(x, x / len);
        }
    }
    if m.count == 0.0 {
        return Err(Status::LengthMismatch);
    }
    let (nn, vn) = m.means();
    Ok(VoidVectorFabric {
        vectors: m.count as usize,
        moment: nn,
        density: Anisotropy::of_moment(&nn),
        vector_moment: vn,
        fit: VectorFit::new(&vn, &nn)?,
    })
}

/// [`void_vector_fabric`] of the void vectors of every cell of a void-cell
/// analysis (the outer face of an open domain excluded).
pub fn void_cell_vectors(cells: &VoidCells) -> Result<VoidVectorFabric> {
    let end = cells.graph.face_offsets[cells.graph.cells()] as usize;
    void_vector_fabric(&cells.void_vectors[..end])
}

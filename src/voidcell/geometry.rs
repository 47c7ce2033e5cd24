//! Cell geometry: centroid, second moment of area, valence, contact points
//! and void vectors (Li et al., eqs. 8 and 18).
//!
//! Every cell is integrated relative to its own first corner, so that
//! coordinates far from the origin cost no digits.

use super::ContactPoint;
use crate::geom::{cross, Mat2, Real, Vec2};
use crate::graph::ParticleGraph;

/// Running sums of the polygon moment formulas over directed edges
/// `p -> q` (corners relative to any fixed origin).
#[derive(Clone, Copy, Default)]
struct MomentSum {
    twice_area: Real,
    first: Vec2,
    xx: Real,
    yy: Real,
    xy: Real,
}

impl MomentSum {
    #[inline]
    fn add_edge(&mut self, p: Vec2, q: Vec2) {
        let c = cross(p, q);
        self.twice_area += c;
        self.first += (p + q) * c;
        self.xx += (p.x * p.x + p.x * q.x + q.x * q.x) * c;
        self.yy += (p.y * p.y + p.y * q.y + q.y * q.y) * c;
        self.xy += (p.x * q.y + 2.0 * p.x * p.y + 2.0 * q.x * q.y + q.x * p.y) * c;
    }

    /// Centroid and second moment about the centroid, for area `area`.
    #[inline]
    fn finish(&self, area: Real) -> (Vec2, Mat2) {
        let g = self.first / (6.0 * area);
        let ixy = self.xy / 24.0;
        let about_origin = Mat2::new(self.xx / 12.0, ixy, ixy, self.yy / 12.0);
        (g, about_origin - crate::geom::outer(g, g) * area)
    }
}

/// Moments of a simple polygon with corners `p` (counter-clockwise for a
/// positive area), integrated relative to `p[0]`:
/// area `A = 1/2 sum p_k x p_{k+1}`, centroid
/// `c = 1/(6A) sum (p_k + p_{k+1}) (p_k x p_{k+1})` and the second moment
/// of area about the centroid `I_ij = int r_i r_j dA` (Li et al., the tensor
/// below eq. 7), from `int x^2 dA = 1/12 sum (x_k^2 + x_k x_{k+1} +
/// x_{k+1}^2) (p_k x p_{k+1})`, `int x y dA = 1/24 sum (x_k y_{k+1} +
/// 2 x_k y_k + 2 x_{k+1} y_{k+1} + x_{k+1} y_k) (p_k x p_{k+1})` minus
/// `A c c^T`. Returns `(A, c, I)`; an empty slice gives zeros.
pub fn polygon_moments(p: &[Vec2]) -> (Real, Vec2, Mat2) {
    let Some(&o) = p.first() else {
        return (0.0, Vec2::zeros(), Mat2::zeros());
    };
    let mut m = MomentSum::default();
    for k in 0..p.len() {
        let q = p[(k + 1) % p.len()];
        m.add_edge(p[k] - o, q - o);
    }
    let area = 0.5 * m.twice_area;
    if area == 0.0 {
        return (0.0, o, Mat2::zeros());
    }
    let (g, i) = m.finish(area);
    (area, o + g, i)
}

/// The fraction `t` of the branch vector from the origin particle (radius
/// `ro`) to the head (radius `rt`) at which the contact point sits.
#[inline]
pub(crate) fn contact_fraction(rule: ContactPoint, ro: Real, rt: Real) -> Real {
    match rule {
        ContactPoint::RadiusSplit => ro / (ro + rt),
        ContactPoint::Midpoint => 0.5,
    }
}

/// Centroids (absolute, in the image of each cell's first corner), second
/// moments, valences and void vectors of the cells of `g`. Void vectors of
/// the outer face (open domain) are set to zero.
pub(crate) fn cell_geometry(
    g: &ParticleGraph,
    rule: ContactPoint,
    centroid: &mut [Vec2],
    inertia: &mut [Mat2],
    valence: &mut [u32],
    void_vectors: &mut [Vec2],
) {
    let radii = g.assembly.radii;
    let x = g.assembly.positions;
    for f in 0..g.cells() {
        let r = g.face_range(f);
        let (off, end) = (r.start, r.end);
        let area = g.face_area[f];
        let mut m = MomentSum::default();
        let mut p = Vec2::zeros();
        for k in off..end {
            let q = if k + 1 == end {
                Vec2::zeros()
            } else {
                g.relative_position(off, k + 1)
            };
            m.add_edge(p, q);
            p = q;
        }
        let (c, i) = m.finish(area);
        centroid[f] = x[g.face_nodes[off] as usize] + c;
        inertia[f] = i;
        valence[f] = (end - off) as u32;
        let mut p = Vec2::zeros();
        for k in off..end {
            let kn = if k + 1 == end { off } else { k + 1 };
            let q = if kn == off {
                Vec2::zeros()
            } else {
                g.relative_position(off, kn)
            };
            let t = contact_fraction(
                rule,
                radii[g.face_nodes[k] as usize],
                radii[g.face_nodes[kn] as usize],
            );
            void_vectors[k] = c - (p + (q - p) * t);
            p = q;
        }
    }
    for v in &mut void_vectors[g.face_offsets[g.cells()] as usize..] {
        *v = Vec2::zeros();
    }
}

//! Cell kinematics: the vertex (Bagi 1996, Kuhn 1999) and contact-point
//! (Li et al., eqs. 16-20) forms of the cell gradient, the assembly mean
//! (Kuhn (slip structures), eq. 1), and the particle spins at the cells' corners.

use super::geometry::contact_fraction;
use super::{ContactPoint, Means, Motion};
use crate::geom::{frobenius, outer, perp, shift_vec, sym, Mat2, Real, Vec2};
use crate::graph::ParticleGraph;
use crate::graph::Sum;

/// `phi v` with the permutation tensor `phi = [[0, 1], [-1, 0]]` of
/// Li et al. (eq. 17): for an edge vector `e` of a counter-clockwise
/// boundary, `phi e` is the outward normal times the edge length.
#[inline]
pub(crate) fn phi(v: Vec2) -> Vec2 {
    Vec2::new(v.y, -v.x)
}

/// Compensated sum of 2x2 tensors (the assembly means of large assemblies
/// stay exact to rounding of the terms).
#[derive(Clone, Copy, Default)]
struct MatSum([Sum; 4]);

impl MatSum {
    fn add(&mut self, m: &Mat2) {
        for (s, v) in self.0.iter_mut().zip(m.iter()) {
            s.add(*v);
        }
    }
    fn value(&self) -> Mat2 {
        Mat2::from_iterator(self.0.iter().map(|s| s.value()))
    }
}

/// Everything the kinematics writes, one entry per cell.
pub(crate) struct KinematicsOut<'s> {
    pub gradient: &'s mut [Mat2],
    pub contact_gradient: &'s mut [Mat2],
    pub d_norm: &'s mut [Real],
    pub corner_spin: &'s mut [Real],
    /// Per-particle scratch (zeroed by the caller).
    pub stamp: &'s mut [u32],
}

/// Computes, for every cell `f` with corners `k` (relative positions `p_k`
/// and motions `m_k = u_k - u_0 + L_cell h S_k`, both relative to the first
/// corner):
/// - the vertex form `L = (1/A) sum_k (m_k + m_{k+1})/2 (x) phi(p_{k+1} -
///   p_k)`, exact for an affine field;
/// - the contact-point form `L = (1/A) sum_k dU_k (x) phi(v_k)` (Li et al.,
///   eq. 19 in the crate's sign convention, `e = -L`), with
///   `dU_k = m_{k+1} - m_k` the relative motion across the contact on edge
///   `k` (plus, when `spins_at` names the contact-point rule, the rotation terms `w_{k+1} perp(c_k -
///   p_{k+1}) - w_k perp(c_k - p_k)`) and `v_k` the void vector;
/// - `|D|` (Kuhn (particle rotations), eq. 2) and the mean spin of the distinct corner
///   particles;
///
/// and returns the assembly means (Kuhn (slip structures), eq. 1).
pub(crate) fn cell_kinematics(
    g: &ParticleGraph,
    motion: &Motion,
    spins_at: Option<ContactPoint>,
    void_vectors: &[Vec2],
    out: KinematicsOut,
) -> Means {
    let u = motion.motion;
    let w = motion.spins;
    let radii = g.assembly.radii;
    let lh = motion.cell_gradient * g.assembly.domain.cell();
    let mut sum_al = MatSum::default();
    let mut sum_a = Sum::default();
    for f in 0..g.cells() {
        let r = g.face_range(f);
        let (off, end) = (r.start, r.end);
        let u0 = u[g.face_nodes[off] as usize];
        let corner = |k: usize| -> (Vec2, Vec2) {
            if k == end || k == off {
                (Vec2::zeros(), Vec2::zeros())
            } else {
                (
                    g.relative_position(off, k),
                    u[g.face_nodes[k] as usize] - u0 + shift_vec(&lh, g.face_shifts[k]),
                )
            }
        };
        let mut al = Mat2::zeros();
        let mut alc = Mat2::zeros();
        let (mut p, mut m) = corner(off);
        let mut spin_sum = 0.0;
        let mut distinct = 0u32;
        for (k, v) in void_vectors.iter().enumerate().take(end).skip(off) {
            let (q, mq) = corner(k + 1);
            let e = q - p;
            al += outer((m + mq) * 0.5, phi(e));
            let mut du = mq - m;
            let node = g.face_nodes[k] as usize;
            if let Some(rule) = spins_at {
                // Rigid rotation of both disks at the contact point c = p + t e:
                // w_head perp(c - q) - w_origin perp(c - p), c - q = (t - 1) e.
                let head = g.face_nodes[if k + 1 == end { off } else { k + 1 }] as usize;
                let t = contact_fraction(rule, radii[node], radii[head]);
                du += perp(e) * (w[head] * (t - 1.0) - w[node] * t);
            }
            alc += outer(du, phi(*v));
            if out.stamp[node] != f as u32 + 1 {
                out.stamp[node] = f as u32 + 1;
                spin_sum += w[node];
                distinct += 1;
            }
            p = q;
            m = mq;
        }
        let a = g.face_area[f];
        sum_al.add(&al);
        sum_a.add(a);
        let l = al / a;
        out.gradient[f] = l;
        out.contact_gradient[f] = alc / a;
        out.d_norm[f] = frobenius(&sym(&l));
        out.corner_spin[f] = spin_sum / distinct as Real;
    }
    let area = sum_a.value();
    let gradient = sum_al.value() / area;
    let (mut spin, mut n) = (0.0, 0usize);
    for (v, &k) in g.node_kept.iter().enumerate() {
        if k != 0 {
            spin += w[v];
            n += 1;
        }
    }
    Means {
        area,
        gradient,
        d_norm: frobenius(&sym(&gradient)),
        material_spin: 0.5 * (gradient[(1, 0)] - gradient[(0, 1)]),
        particle_spin: spin / n as Real,
    }
}

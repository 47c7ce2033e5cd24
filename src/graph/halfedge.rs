//! The half-edge structure: the rotation system of the kept graph, with the
//! half-edges leaving each node sorted counter-clockwise by `atan2` of
//! their branch vectors.

use super::filter::Kept;
use super::{ends, Assembly};
use crate::arena::Arena;
use crate::geom::{atan2, shift_vec, Mat2, Real, Vec2};
use crate::status::{Result, Status};

/// Arrays of the rotation system.
pub(crate) struct HalfEdgeWork<'a> {
    rot_off: &'a mut [u32],
    cursor: &'a mut [u32],
    rot: &'a mut [u32],
    slot: &'a mut [u32],
    angle: &'a mut [Real],
}

impl<'a> HalfEdgeWork<'a> {
    pub fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        let two_c = n_c.checked_mul(2).ok_or(Status::CapacityExceeded)?;
        Ok(HalfEdgeWork {
            rot_off: a.take(n_p + 1)?,
            cursor: a.take(n_p)?,
            rot: a.take(two_c)?,
            slot: a.take(two_c)?,
            angle: a.take(two_c)?,
        })
    }
}

/// The kept graph as a rotation system.
pub(crate) struct HalfEdges<'a> {
    pub edge_contact: &'a [u32],
    pub node_kept: &'a [u8],
    /// Half-edges leaving node `v`: `rot[rot_off[v]..rot_off[v + 1]]`,
    /// counter-clockwise by angle.
    rot_off: &'a [u32],
    rot: &'a [u32],
    /// Position of each half-edge in its origin's rotation.
    slot: &'a [u32],
}

/// Branch vector of half-edge `he`: `x_head + h n - x_origin`.
#[inline]
fn branch(asm: &Assembly, h: &Mat2, edges: &[u32], he: u32) -> Vec2 {
    let (o, t, n) = ends(asm, edges, he);
    asm.positions[t] - asm.positions[o] + shift_vec(h, n)
}

impl HalfEdges<'_> {
    /// Number of half-edges.
    #[inline]
    pub fn len(&self) -> usize {
        2 * self.edge_contact.len()
    }

    /// The half-edge after `he` along its face (cell on the left): at the
    /// head `v` of `he`, the half-edge leaving `v` just before the twin of
    /// `he` in counter-clockwise order (the next one clockwise).
    #[inline]
    pub fn next(&self, asm: &Assembly, he: u32) -> u32 {
        let (_, v, _) = ends(asm, self.edge_contact, he);
        let (lo, hi) = (self.rot_off[v], self.rot_off[v + 1]);
        let s = self.slot[(he ^ 1) as usize];
        let k = if s == 0 { hi - lo - 1 } else { s - 1 };
        self.rot[(lo + k) as usize]
    }
}

/// Builds the rotation system of the kept graph.
pub(crate) fn build<'a>(
    asm: &Assembly,
    kept: Kept<'a>,
    w: HalfEdgeWork<'a>,
) -> Result<HalfEdges<'a>> {
    let n_p = asm.positions.len();
    let edges: &'a [u32] = kept.edge_contact;
    let n_he = 2 * edges.len();
    let h = asm.domain.cell();
    for he in 0..n_he as u32 {
        let (o, _, _) = ends(asm, edges, he);
        w.rot_off[o + 1] += 1;
    }
    for v in 0..n_p {
        w.rot_off[v + 1] += w.rot_off[v];
        w.cursor[v] = w.rot_off[v];
    }
    for he in 0..n_he as u32 {
        let (o, _, _) = ends(asm, edges, he);
        w.rot[w.cursor[o] as usize] = he;
        w.cursor[o] += 1;
        let b = branch(asm, &h, edges, he);
        if b == Vec2::zeros() {
            // Two particles on the same spot: no embedding.
            return Err(Status::NonPlanarGraph);
        }
        // atan2 in (-pi, pi]: -pi (from y = -0.0) is the same ray as pi.
        let a = atan2(b.y, b.x);
        w.angle[he as usize] = if a == -core::f64::consts::PI {
            core::f64::consts::PI
        } else {
            a
        };
    }
    let angle = &*w.angle;
    for v in 0..n_p {
        let r = &mut w.rot[w.rot_off[v] as usize..w.rot_off[v + 1] as usize];
        r.sort_unstable_by(|a, b| angle[*a as usize].total_cmp(&angle[*b as usize]));
        // Two branch vectors along one ray overlap: not planar.
        if r.windows(2)
            .any(|p| angle[p[0] as usize] == angle[p[1] as usize])
        {
            return Err(Status::NonPlanarGraph);
        }
        for (k, &he) in r.iter().enumerate() {
            w.slot[he as usize] = k as u32;
        }
    }
    Ok(HalfEdges {
        edge_contact: edges,
        node_kept: kept.node_kept,
        rot_off: w.rot_off,
        rot: w.rot,
        slot: w.slot,
    })
}

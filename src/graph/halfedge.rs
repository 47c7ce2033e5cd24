//! The half-edge structure: the rotation system of the kept graph, with the
//! half-edges leaving each node sorted counter-clockwise by the direction
//! angle of their branch vectors (compared through a pseudo-angle that
//! orders exactly as `atan2`).

use super::filter::Kept;
use super::{ends, Assembly};
use crate::arena::Arena;
use crate::geom::{shift_vec, Mat2, Real, Vec2};
use crate::status::{Result, Status};

/// Arrays of the rotation system (scratch: dead once the faces are
/// traced).
pub(crate) struct HalfEdgeWork<'a> {
    rot_off: &'a mut [u32],
    cursor: &'a mut [u32],
    rot: &'a mut [u32],
    slot: &'a mut [u32],
    angle: &'a mut [Real],
}

impl<'a> HalfEdgeWork<'a> {
    /// Only `rot_off` relies on zeros (it counts); `cursor` is set for
    /// every node and `rot`, `slot` and `angle` for every half-edge before
    /// they are read.
    pub fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        let two_c = n_c.checked_mul(2).ok_or(Status::CapacityExceeded)?;
        Ok(HalfEdgeWork {
            rot_off: a.take(n_p + 1)?,
            cursor: a.take_unzeroed(n_p)?,
            rot: a.take_unzeroed(two_c)?,
            slot: a.take_unzeroed(two_c)?,
            angle: a.take_unzeroed(two_c)?,
        })
    }
}

/// The kept graph as a rotation system: the kept network (`'a`, part of
/// the finished graph) and the rotations (`'s`, scratch).
pub(crate) struct HalfEdges<'a, 's> {
    pub edge_contact: &'a [u32],
    pub node_kept: &'a [u8],
    /// Half-edges leaving node `v`: `rot[rot_off[v]..rot_off[v + 1]]`,
    /// counter-clockwise by angle.
    rot_off: &'s [u32],
    rot: &'s [u32],
    /// Position of each half-edge in its origin's rotation.
    slot: &'s [u32],
}

/// Branch vector of half-edge `he`: `x_head + h n - x_origin`.
#[inline]
fn branch(asm: &Assembly, h: &Mat2, edges: &[u32], he: u32) -> Vec2 {
    let (o, t, n) = ends(asm, edges, he);
    asm.positions[t] - asm.positions[o] + shift_vec(h, n)
}

impl HalfEdges<'_, '_> {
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

/// A strictly increasing function of the direction angle of `b` over
/// `(-pi, pi]`, in `(-2, 2]`, without a transcendental function: the
/// "diamond angle" `y / (|x| + |y|)` unfolded quadrant by quadrant. Two
/// directions compare as their `atan2` do; `-0.0` for `y` counts as `+0.0`
/// (the ray along negative `x` is at the top of the range, like `pi`).
#[inline]
pub(crate) fn pseudo_angle(b: Vec2) -> Real {
    let (x, y) = (b.x, b.y);
    let s = x.abs() + y.abs();
    if y >= 0.0 {
        if x >= 0.0 {
            y / s
        } else {
            2.0 - y / s
        }
    } else if x < 0.0 {
        -2.0 - y / s
    } else {
        y / s
    }
}

/// Sorts the half-edges of one node by angle: insertion sort for the few a
/// node usually has, the library sort beyond.
#[inline]
fn sort_by_angle(r: &mut [u32], angle: &[Real]) {
    if r.len() > 16 {
        r.sort_unstable_by(|a, b| angle[*a as usize].total_cmp(&angle[*b as usize]));
        return;
    }
    for k in 1..r.len() {
        let e = r[k];
        let a = angle[e as usize];
        let mut j = k;
        while j > 0 && angle[r[j - 1] as usize] > a {
            r[j] = r[j - 1];
            j -= 1;
        }
        r[j] = e;
    }
}

/// Builds the rotation system of the kept graph.
pub(crate) fn build<'a, 's>(
    asm: &Assembly,
    kept: Kept<'a>,
    w: HalfEdgeWork<'s>,
) -> Result<HalfEdges<'a, 's>> {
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
        w.angle[he as usize] = pseudo_angle(b);
    }
    let angle = &*w.angle;
    for v in 0..n_p {
        let r = &mut w.rot[w.rot_off[v] as usize..w.rot_off[v + 1] as usize];
        sort_by_angle(r, angle);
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

#[cfg(test)]
mod tests {
    use super::pseudo_angle;
    use crate::geom::{atan2, Vec2};

    /// The pseudo-angle orders directions exactly as `atan2` on `(-pi,
    /// pi]` (with `-pi` folded onto `pi`), axes and signed zeros included.
    /// (Directions within an ulp of `-pi`, which `atan2` rounds onto `-pi`
    /// and so folds onto `pi`, the pseudo-angle keeps just above `-2`.)
    #[test]
    fn pseudo_angle_orders_as_atan2() {
        let mut dirs = [Vec2::zeros(); 400];
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for d in dirs.iter_mut().skip(12) {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let a = (s >> 11) as f64 / (1u64 << 53) as f64;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let b = (s >> 11) as f64 / (1u64 << 53) as f64;
            *d = Vec2::new(2.0 * a - 1.0, 2.0 * b - 1.0) * 1e3;
        }
        let axes = [
            (1.0, 0.0),
            (0.0, 1.0),
            (-1.0, 0.0),
            (0.0, -1.0),
            (-1.0, -0.0),
            (1.0, -0.0),
            (1.0, 1.0),
            (-1.0, 1.0),
            (-1.0, -1.0),
            (1.0, -1.0),
            (-1.0, 1e-300),
            (-1.0, -1e-12),
        ];
        for (d, (x, y)) in dirs.iter_mut().zip(axes) {
            *d = Vec2::new(x, y);
        }
        let angle = |d: &Vec2| {
            let a = atan2(d.y, d.x);
            if a == -core::f64::consts::PI {
                core::f64::consts::PI
            } else {
                a
            }
        };
        for p in &dirs {
            for q in &dirs {
                assert_eq!(
                    angle(p).partial_cmp(&angle(q)),
                    pseudo_angle(*p).partial_cmp(&pseudo_angle(*q)),
                    "{p:?} {q:?}"
                );
            }
        }
    }
}

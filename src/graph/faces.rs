//! Face tracing and the checks of the embedding.
//!
//! Each face is walked with `next` (cell on the left) from its first
//! unvisited half-edge. Corners are unwrapped along the walk by adding the
//! integer image steps of the half-edges, so a face that crosses the
//! periodic boundary needs no special treatment; a face whose steps do not
//! sum to zero winds around the torus and means the graph is not an
//! embedding of the assembly.

use super::halfedge::HalfEdges;
use super::{ends, face_capacity, Assembly, Domain, GraphReport, ParticleGraph, NONE};
use crate::arena::Arena;
use crate::geom::{cross, shift_vec, Real, Shift, Vec2};
use crate::status::{Result, Status};

/// Arrays of the faces (part of the finished graph).
pub(crate) struct FaceWork<'a> {
    halfedge_face: &'a mut [u32],
    face_offsets: &'a mut [u32],
    face_halfedges: &'a mut [u32],
    face_nodes: &'a mut [u32],
    face_shifts: &'a mut [Shift],
    face_area: &'a mut [Real],
}

impl<'a> FaceWork<'a> {
    /// None relies on zeros: `halfedge_face` is filled with `NONE` over
    /// the half-edges, and the face arrays are written up to the faces and
    /// entries traced, which is all the graph exposes.
    pub fn carve(a: &mut Arena<'a>, n_c: usize) -> Result<Self> {
        let two_c = n_c.checked_mul(2).ok_or(Status::CapacityExceeded)?;
        let cap = face_capacity(n_c);
        Ok(FaceWork {
            halfedge_face: a.take_unzeroed(two_c)?,
            face_offsets: a.take_unzeroed(cap + 1)?,
            face_halfedges: a.take_unzeroed(two_c)?,
            face_nodes: a.take_unzeroed(two_c)?,
            face_shifts: a.take_unzeroed(two_c)?,
            face_area: a.take_unzeroed(cap)?,
        })
    }
}

/// Compensated (Neumaier) sum, so that the area total of a large assembly
/// is not limited by the summation.
#[derive(Clone, Copy, Default)]
pub(crate) struct Sum {
    s: Real,
    c: Real,
}

impl Sum {
    /// Adds `x`.
    #[inline]
    pub fn add(&mut self, x: Real) {
        let t = self.s + x;
        if self.s.abs() >= x.abs() {
            self.c += (self.s - t) + x;
        } else {
            self.c += (x - t) + self.s;
        }
        self.s = t;
    }

    /// The sum.
    #[inline]
    pub fn value(&self) -> Real {
        self.s + self.c
    }
}

/// Relative tolerance of the periodic area-sum check: the compensated sum
/// of face areas, each computed relative to its own corner (relative error
/// a few ulps per face), matches `det h` to far better than this, while one
/// misplaced cell of an assembly of up to 10^8 cells changes it by more.
const AREA_SUM_RTOL: Real = 1e-9;

/// Traces the faces and checks them; returns the finished graph.
pub(crate) fn trace<'a>(
    asm: &Assembly<'a>,
    he: HalfEdges<'a, '_>,
    w: FaceWork<'a>,
    mut report: GraphReport,
) -> Result<ParticleGraph<'a>> {
    let FaceWork {
        halfedge_face,
        face_offsets: offsets,
        face_halfedges: fhe,
        face_nodes: nodes,
        face_shifts: shifts,
        face_area: areas,
    } = w;
    let n_he = he.len();
    let cap = areas.len().min(face_capacity(asm.pairs.len()));
    let h = asm.domain.cell();
    let x = asm.positions;
    let hf = &mut halfedge_face[..n_he];
    hf.fill(NONE);
    let mut nf = 0usize;
    let mut pos = 0usize;
    for start in 0..n_he as u32 {
        if hf[start as usize] != NONE {
            continue;
        }
        if nf >= cap {
            // Only faces of one or two half-edges can exceed 3F <= 2E.
            return Err(Status::NonPlanarGraph);
        }
        let off = pos;
        offsets[nf] = off as u32;
        let mut e = start;
        let mut s = [0i64; 2];
        loop {
            let (o, _, n) = ends(asm, he.edge_contact, e);
            hf[e as usize] = nf as u32;
            fhe[pos] = e;
            nodes[pos] = o as u32;
            shifts[pos] = [
                i32::try_from(s[0]).map_err(|_| Status::InvalidArgument)?,
                i32::try_from(s[1]).map_err(|_| Status::InvalidArgument)?,
            ];
            pos += 1;
            s[0] += n[0] as i64;
            s[1] += n[1] as i64;
            e = he.next(asm, e);
            if e == start {
                break;
            }
        }
        if s != [0, 0] || pos - off < 3 {
            // The face winds around the torus, or is a digon / loop: the
            // rotation system is not an embedding of the assembly.
            return Err(Status::NonPlanarGraph);
        }
        // Shoelace relative to the first corner, p_0 = 0.
        let x0 = x[nodes[off] as usize];
        let rel = |k: usize| x[nodes[k] as usize] - x0 + shift_vec(&h, shifts[k]);
        let mut twice = 0.0;
        let mut scale = 0.0;
        let mut p = Vec2::zeros();
        for k in off + 1..pos {
            let q = rel(k);
            let c = cross(p, q);
            twice += c;
            scale += c.abs();
            p = q;
        }
        let area = 0.5 * twice;
        // Rounding bound of the sum of `len` cross products.
        let tol = 2.0 * (pos - off) as Real * Real::EPSILON * scale;
        if area.abs() <= tol {
            return Err(Status::ZeroAreaCell);
        }
        areas[nf] = area;
        nf += 1;
    }
    offsets[nf] = pos as u32;

    // Euler: V - E + F = 2 - 2g with g = 0 (plane, outer face counted) or
    // g = 1 (torus).
    let chi = report.nodes as i64 - report.edges as i64 + nf as i64;
    let want = match asm.domain {
        Domain::Open => 2,
        Domain::Periodic(_) => 0,
    };
    if chi != want {
        return Err(Status::NonPlanarGraph);
    }
    let negatives = areas[..nf].iter().filter(|a| **a < 0.0).count();
    let mut outer_area = 0.0;
    match asm.domain {
        Domain::Periodic(hm) => {
            if negatives != 0 {
                return Err(Status::NonPlanarGraph);
            }
            let mut sum = Sum::default();
            for a in &areas[..nf] {
                sum.add(*a);
            }
            let det = hm.determinant();
            if (sum.value() - det).abs() > AREA_SUM_RTOL * det {
                return Err(Status::NonPlanarGraph);
            }
        }
        Domain::Open => {
            if negatives != 1 {
                return Err(Status::NonPlanarGraph);
            }
            let outer = areas[..nf].iter().position(|a| *a < 0.0).unwrap_or(0);
            outer_area = areas[outer];
            move_face_last(offsets, fhe, nodes, shifts, areas, hf, outer, nf);
        }
    }
    report.cells = (nf - usize::from(asm.domain == Domain::Open)) as u32;
    Ok(ParticleGraph {
        assembly: *asm,
        edge_contact: he.edge_contact,
        node_kept: he.node_kept,
        halfedge_face: hf,
        face_offsets: &offsets[..nf + 1],
        face_halfedges: &fhe[..pos],
        face_nodes: &nodes[..pos],
        face_shifts: &shifts[..pos],
        face_area: &areas[..nf],
        outer_area,
        report,
    })
}

/// Renumbers face `f` of `nf` as the last one, keeping the others in order.
#[allow(clippy::too_many_arguments)]
fn move_face_last(
    offsets: &mut [u32],
    fhe: &mut [u32],
    nodes: &mut [u32],
    shifts: &mut [Shift],
    areas: &mut [Real],
    hf: &mut [u32],
    f: usize,
    nf: usize,
) {
    let lo = offsets[f] as usize;
    let hi = offsets[f + 1] as usize;
    let end = offsets[nf] as usize;
    let len = hi - lo;
    fhe[lo..end].rotate_left(len);
    nodes[lo..end].rotate_left(len);
    shifts[lo..end].rotate_left(len);
    areas[f..nf].rotate_left(1);
    for g in f + 1..nf {
        offsets[g] = offsets[g + 1] - len as u32;
    }
    for v in hf.iter_mut() {
        if *v as usize == f {
            *v = (nf - 1) as u32;
        } else if *v as usize > f {
            *v -= 1;
        }
    }
}

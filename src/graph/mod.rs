//! The particle graph of the load-bearing disks (Kuhn, slip structures,
//! "Methods"; Kuhn, particle rotations, "Rotating clusters"): nodes are particle centres, edges are
//! force-bearing contacts (branch vectors), faces are the void cells.
//!
//! [`build`] runs in three steps, one module each:
//! - `filter`: validates the input, drops contacts that bear no load,
//!   removes particles with fewer than two contacts (repeatedly), and keeps
//!   the largest connected component (floating clusters are dropped);
//! - `halfedge`: a half-edge structure with the half-edges around each node
//!   sorted counter-clockwise by `atan2` of their branch vectors;
//! - `faces`: traces the faces (void cells), counter-clockwise with positive
//!   signed area, in coordinates unwrapped along each face, and checks the
//!   embedding (Euler relation, areas, closure).
//!
//! [`walled`] closes the graph of a convex polygon specimen by its walls
//! (an augmented assembly of disks, wall nodes and corners), so that its
//! cells tile the polygon.
//!
//! A half-edge `he` belongs to kept edge `he >> 1`; `he & 1 == 0` runs from
//! `pairs[c][0]` to `pairs[c][1]` with image shift `shifts[c]`, `he & 1 == 1`
//! runs back with the opposite shift.

mod faces;
mod filter;
mod halfedge;
pub mod walled;

pub(crate) use faces::Sum;

use crate::arena::Arena;
use crate::geom::{shift_vec, Mat2, Real, Shift, Vec2};
use crate::status::{Result, Status};

/// "No value" marker for `u32` indices (a face, a cluster, a component).
pub const NONE: u32 = u32::MAX;

/// The domain the particles live in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Domain {
    /// An unbounded plane: every image shift is zero; the graph has one
    /// outer face of negative signed area besides the void cells.
    Open,
    /// A periodic cell (a torus) with cell matrix `h` whose columns are the
    /// cell vectors; `det h` must be positive (right-handed cell). The image
    /// of particle `j` under shift `n` sits at `x_j + h n`.
    Periodic(Mat2),
}

impl Domain {
    /// The cell matrix `h`, or zero for an open domain (so that `h n = 0`).
    pub fn cell(&self) -> Mat2 {
        match self {
            Domain::Open => Mat2::zeros(),
            Domain::Periodic(h) => *h,
        }
    }
}

/// Particles and contacts, as a host code holds them (borrowed, never
/// copied).
#[derive(Clone, Copy, Debug)]
pub struct Assembly<'a> {
    /// Particle centres `x_i` (any units; need not lie inside the cell).
    pub positions: &'a [Vec2],
    /// Particle radii `r_i > 0`, one per particle.
    pub radii: &'a [Real],
    /// Contacts as particle index pairs `[i, j]` (either orientation).
    pub pairs: &'a [[u32; 2]],
    /// Image shift `n` of each contact (branch vector `x_j + h n - x_i`),
    /// one per pair, or empty for "all zero". Components must satisfy
    /// `|n_k| <= MAX_SHIFT`.
    pub shifts: &'a [Shift],
    /// Normal force of each contact (compression positive); a contact bears
    /// load when its force exceeds the threshold of [`build`].
    pub forces: &'a [Real],
    /// Open plane or periodic cell.
    pub domain: Domain,
}

/// Largest accepted magnitude of an image-shift component.
pub const MAX_SHIFT: i32 = 1 << 20;

/// Checks one contact `[i, j]` with image shift `n` among `n_particles`
/// particles of `domain`: `IndexOutOfRange` for an index beyond them,
/// `InvalidArgument` for a shift component beyond [`MAX_SHIFT`] or a
/// non-zero shift in an open domain.
pub(crate) fn check_contact(
    [i, j]: [u32; 2],
    n: Shift,
    n_particles: usize,
    domain: Domain,
) -> Result<()> {
    if i as usize >= n_particles || j as usize >= n_particles {
        return Err(Status::IndexOutOfRange);
    }
    if n[0].abs() > MAX_SHIFT || n[1].abs() > MAX_SHIFT {
        return Err(Status::InvalidArgument);
    }
    if domain == Domain::Open && n != [0, 0] {
        return Err(Status::InvalidArgument);
    }
    Ok(())
}

impl Assembly<'_> {
    /// Image shift of contact `c` (zero when `shifts` is empty).
    #[inline]
    pub fn shift(&self, c: usize) -> Shift {
        crate::geom::shift_at(self.shifts, c)
    }
}

/// What the filter removed and what the graph holds.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GraphReport {
    /// Contacts given.
    pub contacts_in: u32,
    /// Contacts whose force exceeds the threshold.
    pub bearing_contacts: u32,
    /// Particles removed by the "fewer than two contacts" rule, applied
    /// repeatedly (including particles with no bearing contact at all).
    pub rattlers: u32,
    /// Connected components dropped besides the kept one (floating
    /// clusters such as a ring of three rattlers).
    pub floating_clusters: u32,
    /// Particles in the dropped components.
    pub floating_particles: u32,
    /// Nodes V of the kept graph.
    pub nodes: u32,
    /// Edges E of the kept graph.
    pub edges: u32,
    /// Void cells F (bounded faces; the outer face of an open domain is
    /// not counted).
    pub cells: u32,
}

/// The kept particle graph and its faces, as views into the workspace.
///
/// Faces are listed as runs of half-edges: face `f` is
/// `face_halfedges[face_offsets[f]..face_offsets[f + 1]]`, walked
/// counter-clockwise (cell on the left). Cells are faces `0..cells`; in an
/// open domain the outer face is the extra last face, `cells`.
#[derive(Clone, Copy, Debug)]
pub struct ParticleGraph<'a> {
    /// The input the graph was built from.
    pub assembly: Assembly<'a>,
    /// Input contact index of each kept edge.
    pub edge_contact: &'a [u32],
    /// 1 for a particle in the kept graph, 0 otherwise (one per particle).
    pub node_kept: &'a [u8],
    /// Face of each half-edge (the face on its left).
    pub halfedge_face: &'a [u32],
    /// Start of each face's run (faces + 1 entries).
    pub face_offsets: &'a [u32],
    /// Half-edges of each face, in walking order.
    pub face_halfedges: &'a [u32],
    /// Corner particle of each face entry: the origin of its half-edge.
    pub face_nodes: &'a [u32],
    /// Image of each corner relative to the face's first corner: corner
    /// `k` sits at `x_{node_k} + h S_k` in the unwrapped face, `S_0 = 0`.
    pub face_shifts: &'a [Shift],
    /// Signed area of each face (outer face negative), from the shoelace
    /// formula relative to the face's first corner.
    pub face_area: &'a [Real],
    /// Signed area of the outer face (open domain), 0 on a torus.
    pub outer_area: Real,
    /// Counts.
    pub report: GraphReport,
}

impl<'a> ParticleGraph<'a> {
    /// Number of void cells (bounded faces).
    #[inline]
    pub fn cells(&self) -> usize {
        self.report.cells as usize
    }

    /// The run `[start, end)` of face `f` in the per-entry arrays.
    #[inline]
    pub fn face_range(&self, f: usize) -> core::ops::Range<usize> {
        self.face_offsets[f] as usize..self.face_offsets[f + 1] as usize
    }

    /// Input contact index of half-edge `he`.
    #[inline]
    pub fn halfedge_contact(&self, he: u32) -> usize {
        self.edge_contact[(he >> 1) as usize] as usize
    }

    /// Origin particle, head particle and image step (origin to head) of
    /// half-edge `he`.
    #[inline]
    pub fn halfedge_ends(&self, he: u32) -> (usize, usize, Shift) {
        ends(&self.assembly, self.edge_contact, he)
    }

    /// Position of face entry `k` relative to its face's first corner
    /// `k0`: `x_{node_k} - x_{node_k0} + h S_k` (exact reproduction of the
    /// same corner wherever it is visited).
    #[inline]
    pub fn relative_position(&self, k0: usize, k: usize) -> Vec2 {
        let x = self.assembly.positions;
        let h = self.assembly.domain.cell();
        x[self.face_nodes[k] as usize] - x[self.face_nodes[k0] as usize]
            + shift_vec(&h, self.face_shifts[k])
    }
}

/// Origin, head and image step of half-edge `he` over the edge list
/// `edges` (input contact index per edge): `he & 1 == 0` runs from
/// `pairs[c][0]` to `pairs[c][1]` with shift `n`, `he & 1 == 1` back with
/// `-n`.
#[inline]
pub(crate) fn ends(asm: &Assembly, edges: &[u32], he: u32) -> (usize, usize, Shift) {
    let c = edges[(he >> 1) as usize] as usize;
    let [i, j] = asm.pairs[c];
    let n = asm.shift(c);
    if he & 1 == 0 {
        (i as usize, j as usize, n)
    } else {
        (j as usize, i as usize, [-n[0], -n[1]])
    }
}

/// The arrays of the finished graph (the filter's kept network and the
/// faces), which outlive the build.
pub(crate) struct GraphOut<'a> {
    kept: filter::KeptWork<'a>,
    faces: faces::FaceWork<'a>,
}

impl<'a> GraphOut<'a> {
    /// Carves the arrays for `n_p` particles and `n_c` contacts (the same
    /// code computes the size on a counting arena).
    pub fn carve(arena: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        Ok(GraphOut {
            kept: filter::KeptWork::carve(arena, n_p, n_c)?,
            faces: faces::FaceWork::carve(arena, n_c)?,
        })
    }
}

/// Bytes of the scratch region of [`build_in`]: the filter's arrays, and
/// then, in the same memory, the rotation system's (the filter's are dead
/// by then).
pub(crate) fn scratch_size(n_p: usize, n_c: usize) -> Result<usize> {
    let filter = Arena::measure(|a| filter::FilterWork::carve(a, n_p, n_c))?;
    let rotation = Arena::measure(|a| halfedge::HalfEdgeWork::carve(a, n_p, n_c))?;
    Ok(filter.max(rotation))
}

/// The workspace of [`build`]: the graph's arrays and the scratch region.
struct GraphWork<'a> {
    out: GraphOut<'a>,
    scratch: &'a mut [u8],
}

impl<'a> GraphWork<'a> {
    fn carve(arena: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        Ok(GraphWork {
            out: GraphOut::carve(arena, n_p, n_c)?,
            scratch: arena.take_unzeroed(scratch_size(n_p, n_c)?)?,
        })
    }
}

/// Upper bound on the number of faces of a valid graph with `n_c` edges:
/// every face has at least three half-edges, so `3 F <= 2 E`.
pub(crate) fn face_capacity(n_c: usize) -> usize {
    // `2 n_c / 3 + 1` without the overflow of `2 n_c`.
    n_c / 3 * 2 + (n_c % 3) * 2 / 3 + 1
}

/// Workspace bytes [`build`] needs for `n_p` particles and `n_c` contacts
/// (`usize::MAX` if the size overflows).
pub fn workspace_size(n_p: usize, n_c: usize) -> usize {
    let mut a = Arena::counting();
    match GraphWork::carve(&mut a, n_p, n_c) {
        Ok(_) => a.used(),
        Err(_) => usize::MAX,
    }
}

/// Builds the particle graph of the load-bearing particles and traces its
/// faces, in `workspace` (8-byte aligned, at least [`workspace_size`]
/// bytes). A contact bears load when `force > force_threshold`.
///
/// Errors: `LengthMismatch`, `IndexOutOfRange`, `NonFiniteInput`,
/// `NonPositiveValue` (radius), `DegenerateCell` (`det h <= 0`),
/// `InvalidArgument` (non-zero shift in an open domain, shift too large),
/// `SelfContact`, `DuplicateContact` (same pair and shift, either
/// orientation), `EmptyGraph` (nothing left, or on a torus a network that
/// does not wrap in both directions), `NonPlanarGraph` (branch vectors
/// overlap or cross: Euler relation, face closure, face signs or area sum
/// violated), `ZeroAreaCell`, `BufferTooSmall`, `MisalignedBuffer`.
pub fn build<'a>(
    assembly: &Assembly<'a>,
    force_threshold: Real,
    workspace: &'a mut [u8],
) -> Result<ParticleGraph<'a>> {
    let n_p = assembly.positions.len();
    let n_c = assembly.pairs.len();
    let mut arena = Arena::new(workspace)?;
    let work = GraphWork::carve(&mut arena, n_p, n_c)?;
    build_in(assembly, force_threshold, work.out, work.scratch)
}

/// [`build`] on already carved arrays: `out` receives the graph, `scratch`
/// (at least [`scratch_size`] bytes, 8-byte aligned, any contents) holds
/// the filter's arrays and then the rotation system, and is free again on
/// return.
pub(crate) fn build_in<'a>(
    assembly: &Assembly<'a>,
    force_threshold: Real,
    out: GraphOut<'a>,
    scratch: &mut [u8],
) -> Result<ParticleGraph<'a>> {
    let n_p = assembly.positions.len();
    let n_c = assembly.pairs.len();
    let mut report = GraphReport {
        contacts_in: n_c as u32,
        ..GraphReport::default()
    };
    let kept = {
        let mut arena = Arena::new(&mut *scratch)?;
        let work = filter::FilterWork::carve(&mut arena, n_p, n_c)?;
        filter::validate(assembly, force_threshold, work.order, work.adj_off)?;
        filter::filter(assembly, force_threshold, work, out.kept, &mut report)?
    };
    let mut arena = Arena::new(scratch)?;
    let work = halfedge::HalfEdgeWork::carve(&mut arena, n_p, n_c)?;
    let he = halfedge::build(assembly, kept, work)?;
    faces::trace(assembly, he, out.faces, report)
}

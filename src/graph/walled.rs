//! The closure of the particle graph by the walls of a convex polygon
//! specimen (Li et al.: "the void cells between boundary
//! particles and walls have been identified in order to tessellate the
//! whole space enclosed by the specimen boundaries").
//!
//! [`close`] turns a specimen (disks, disk-disk contacts, disk-wall
//! contacts and the polygon) into an **augmented assembly** in an open
//! domain, written into a caller workspace of [`workspace_size`] bytes:
//!
//! - nodes: the particles (all of them, same indices), then the
//!   **boundary nodes** in counter-clockwise order from vertex 0: each
//!   polygon corner, followed by the **wall nodes** of its side sorted
//!   along it. A wall node is the point of the side nearest the centre of
//!   a disk that bears on it (the foot of the centre), so that the cell
//!   boundary lies on the polygon; a contact whose nearest point is a
//!   corner (beyond the end of its side) is joined to that corner.
//! - edges: the load-bearing disk-disk contacts, then one **wall-contact
//!   edge** from each bearing disk to its wall node, then the
//!   **wall-chain edges** joining consecutive boundary nodes around the
//!   polygon (through the corners). Contacts come first, so
//!   `pairs[..contact_edges()]` are the contacts a fabric counts, each
//!   wall contact once.
//!
//! The outer face of this plane graph is the polygon boundary; every
//! bounded face is a void cell, the boundary cells closed by the walls, and
//! [`crate::voidcell::analyse`] of [`Closure::assembly`] with
//! [`Closure::motion`] gives cells that tile the polygon. Each node and
//! edge carries a tag ([`NodeKind`], [`EdgeKind`]) and its source index in
//! the specimen, so fabrics can exclude what is not a contact
//! (`crate::fabric::walled_statistics` and friends).
//!
//! **Why an augmented assembly.** The graph build, the face tracing and
//! every cell quantity work unchanged on it: a wall node is a node like any
//! other, its motion is given like a particle's, and the periodic and open
//! paths keep their code and their bits. The alternative, teaching the
//! filter and the rotation system about walls, would put branches for a
//! second kind of node into every analysis.
//!
//! **Filtering.** The closure applies the load-bearing filter itself,
//! because wall contacts count for it: a contact (disk-disk or disk-wall)
//! bears load when its normal force exceeds the threshold; disks with fewer
//! than two bearing contacts are peeled repeatedly, a wall contact counting
//! as one (so a disk with one disk contact and one wall contact stays);
//! only the disks connected to a wall through the remaining contacts are
//! kept (a floating cluster inside the specimen is not part of the cell
//! system). The wall nodes of peeled or floating disks are dropped, with
//! their contacts. What is written is therefore already the kept network;
//! analysed with the same threshold (or a lower one) nothing more is
//! removed except the dropped disks, which are isolated nodes and count as
//! rattlers in the graph's report. Wall-chain edges carry the force
//! `Real::MAX`, so they bear for any threshold below it.
//!
//! **Boundary nodes as nodes.** They get the smallest positive radius
//! (`Real::MIN_POSITIVE`): the radius-split contact point of a wall-contact
//! edge is then the wall node itself (`r / (r + MIN_POSITIVE) == 1` in
//! floating point), so void vectors of wall contacts run from the wall,
//! and boundary nodes add nothing to a solid area or to the area-weighted
//! `D50` of the structures (their weight `r^2` is zero). They spin with
//! their wall ([`BoundaryMotion`]), which is what the corner spins and the
//! mean particle spin of an analysis see for them.

use super::{Assembly, Domain, NONE};
use crate::arena::Arena;
use crate::geom::{cross, finite2, Mat2, Real, Vec2};
use crate::status::{Result, Status};

/// A convex polygon specimen, borrowed from the caller.
///
/// Wall `k` is the side from `vertices[k]` to `vertices[(k + 1) % n]`.
#[derive(Clone, Copy, Debug)]
pub struct Specimen<'a> {
    /// Disk centres (length), strictly inside the polygon.
    pub positions: &'a [Vec2],
    /// Disk radii `> 0` (length).
    pub radii: &'a [Real],
    /// Disk-disk contacts `[i, j]`, no image shifts (the plane).
    pub pairs: &'a [[u32; 2]],
    /// Normal force of each disk-disk contact (compression positive).
    pub forces: &'a [Real],
    /// Disk-wall contacts `[disk, wall]`.
    pub wall_pairs: &'a [[u32; 2]],
    /// Contact point of each wall contact (length): on its side, to within
    /// the disk's overlap with it (the middle of the overlap, as
    /// [`crate::scene::Scene::wall_touches`] gives it, lies half of it
    /// behind the wall). It is checked, not used: the cell system puts the
    /// contact at the wall node.
    pub wall_points: &'a [Vec2],
    /// Normal force of each wall contact (compression positive).
    pub wall_forces: &'a [Real],
    /// Polygon vertices, counter-clockwise, strictly convex (at least 3).
    pub vertices: &'a [Vec2],
}

/// What a node of the augmented assembly is (stored as `u8`).
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A particle; its source is its own index.
    Particle = 0,
    /// A wall node; its source is the wall contact.
    WallNode = 1,
    /// A polygon corner; its source is the vertex.
    Corner = 2,
}

/// What an edge of the augmented assembly is (stored as `u8`).
#[repr(u8)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EdgeKind {
    /// A disk-disk contact; its source is the specimen's contact index.
    Contact = 0,
    /// A disk to its wall node (or corner); its source is the wall contact.
    WallContact = 1,
    /// Two consecutive boundary nodes along the polygon; its source is the
    /// side (wall) it lies on. Not a contact.
    WallChain = 2,
}

impl NodeKind {
    fn of(v: u8) -> NodeKind {
        match v {
            0 => NodeKind::Particle,
            1 => NodeKind::WallNode,
            _ => NodeKind::Corner,
        }
    }
}

impl EdgeKind {
    fn of(v: u8) -> EdgeKind {
        match v {
            0 => EdgeKind::Contact,
            1 => EdgeKind::WallContact,
            _ => EdgeKind::WallChain,
        }
    }
}

/// What the closure kept.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ClosureReport {
    /// Disks kept (bearing, connected to a wall).
    pub disks: u32,
    /// Disks peeled by the "fewer than two contacts" rule (wall contacts
    /// counted), repeatedly.
    pub rattlers: u32,
    /// Disks left after peeling but not connected to any wall.
    pub floating: u32,
    /// Disk-disk contacts written (bearing, between kept disks).
    pub contacts: u32,
    /// Wall contacts written (bearing, of kept disks).
    pub wall_contacts: u32,
    /// Of those, joined to a corner (their nearest point of the side).
    pub corner_contacts: u32,
    /// Boundary nodes: corners and wall nodes.
    pub boundary_nodes: u32,
    /// Nodes of the augmented assembly (every particle and the boundary
    /// nodes).
    pub nodes: u32,
    /// Edges of the augmented assembly.
    pub edges: u32,
}

/// The augmented assembly, as views into the workspace of [`close`].
#[derive(Clone, Copy, Debug)]
pub struct Closure<'a> {
    /// The specimen it closes.
    pub specimen: Specimen<'a>,
    /// The load-bearing threshold it was built with.
    pub force_threshold: Real,
    /// Node positions: the particles, then the boundary nodes.
    pub positions: &'a [Vec2],
    /// Node radii (`Real::MIN_POSITIVE` for boundary nodes).
    pub radii: &'a [Real],
    /// Edges: contacts, wall-contact edges, wall-chain edges.
    pub pairs: &'a [[u32; 2]],
    /// Edge forces (the specimen's normal forces; `Real::MAX` on the
    /// chain).
    pub forces: &'a [Real],
    /// [`NodeKind`] of each node, as `u8`.
    pub node_kind: &'a [u8],
    /// Source of each node: particle, wall contact or vertex index.
    pub node_source: &'a [u32],
    /// [`EdgeKind`] of each edge, as `u8`.
    pub edge_kind: &'a [u8],
    /// Source of each edge: contact, wall contact or side index.
    pub edge_source: &'a [u32],
    /// Side of each boundary node (node `particles() + b`); a corner's is
    /// the side that starts at it.
    pub boundary_side: &'a [u32],
    /// Place of each boundary node along its side, as a fraction in
    /// `[0, 1)` (0 for a corner).
    pub boundary_along: &'a [Real],
    /// Counts.
    pub report: ClosureReport,
}

/// How the boundary nodes move, for [`Closure::motion`].
#[derive(Clone, Copy, Debug)]
pub enum BoundaryMotion<'m> {
    /// The polygon deforms homogeneously with gradient `gradient` about
    /// `centre`, which moves by `centre_motion`: a boundary node at `x`
    /// moves by `centre_motion + gradient (x - centre)` and spins at the
    /// material spin `(L21 - L12) / 2`. With particles moved by the same
    /// field, every cell's gradient is `gradient`.
    Affine {
        /// Velocity (or displacement) gradient `L_w`.
        gradient: Mat2,
        /// Centre of the deformation.
        centre: Vec2,
        /// Motion of the centre.
        centre_motion: Vec2,
    },
    /// The motion of each side's two ends, `[start, end]` per wall (one per
    /// vertex, the side from vertex `k` to `k + 1`), interpolated linearly
    /// along the side as [`crate::wall::Wall::velocity_at`] does; a corner
    /// moves with the start of its side. A boundary node spins at its
    /// side's rate of turn `((b - a) x (v_b - v_a)) / |b - a|^2`.
    Ends(&'m [[Vec2; 2]]),
}

impl<'a> Closure<'a> {
    /// Number of particles (the first nodes).
    #[inline]
    pub fn particles(&self) -> usize {
        self.specimen.positions.len()
    }

    /// Number of nodes.
    #[inline]
    pub fn nodes(&self) -> usize {
        self.positions.len()
    }

    /// The edges that are contacts: disk-disk and wall-contact edges, a
    /// prefix of `pairs`.
    #[inline]
    pub fn contact_edges(&self) -> usize {
        (self.report.contacts + self.report.wall_contacts) as usize
    }

    /// Kind of node `v`.
    #[inline]
    pub fn node(&self, v: usize) -> NodeKind {
        NodeKind::of(self.node_kind[v])
    }

    /// Kind of edge `e`.
    #[inline]
    pub fn edge(&self, e: usize) -> EdgeKind {
        EdgeKind::of(self.edge_kind[e])
    }

    /// The augmented assembly, in the open plane, for
    /// [`crate::voidcell::analyse`] (with the closure's threshold).
    pub fn assembly(&self) -> Assembly<'a> {
        Assembly {
            positions: self.positions,
            radii: self.radii,
            pairs: self.pairs,
            shifts: &[],
            forces: self.forces,
            domain: Domain::Open,
        }
    }

    /// The contacts as the fabric takes them, geometric only (no forces):
    /// disk-disk contacts and wall contacts, each once, a wall contact's
    /// branch from the disk's centre to its wall node. The wall chain is
    /// left out.
    pub fn contacts(&self) -> crate::fabric::Contacts<'a> {
        crate::fabric::Contacts {
            positions: self.positions,
            pairs: &self.pairs[..self.contact_edges()],
            shifts: &[],
            forces: &[],
            domain: Domain::Open,
        }
    }

    /// Fills the motion of every node: the particles' motion and spins as
    /// given, the boundary nodes' from `boundary`. `out` and `out_spins`
    /// need one entry per node.
    ///
    /// Errors (nothing written): `LengthMismatch` (inputs not one per
    /// particle, outputs not one per node, `Ends` not one per side),
    /// `NonFiniteInput`.
    pub fn motion(
        &self,
        particles: &[Vec2],
        spins: &[Real],
        boundary: &BoundaryMotion,
        out: &mut [Vec2],
        out_spins: &mut [Real],
    ) -> Result<()> {
        let n_p = self.particles();
        let n = self.nodes();
        if particles.len() != n_p || spins.len() != n_p || out.len() != n || out_spins.len() != n {
            return Err(Status::LengthMismatch);
        }
        let finite = match boundary {
            BoundaryMotion::Affine {
                gradient,
                centre,
                centre_motion,
            } => {
                gradient.iter().all(|v| v.is_finite())
                    && finite2(*centre)
                    && finite2(*centre_motion)
            }
            BoundaryMotion::Ends(ends) => {
                if ends.len() != self.specimen.vertices.len() {
                    return Err(Status::LengthMismatch);
                }
                ends.iter().flatten().all(|v| finite2(*v))
            }
        };
        if !finite || !particles.iter().all(|u| finite2(*u)) || !spins.iter().all(|w| w.is_finite())
        {
            return Err(Status::NonFiniteInput);
        }
        out[..n_p].copy_from_slice(particles);
        out_spins[..n_p].copy_from_slice(spins);
        let verts = self.specimen.vertices;
        for b in 0..n - n_p {
            let x = self.positions[n_p + b];
            let (u, w) = match boundary {
                BoundaryMotion::Affine {
                    gradient,
                    centre,
                    centre_motion,
                } => (
                    centre_motion + gradient * (x - centre),
                    0.5 * (gradient[(1, 0)] - gradient[(0, 1)]),
                ),
                BoundaryMotion::Ends(ends) => {
                    let k = self.boundary_side[b] as usize;
                    let [va, vb] = ends[k];
                    let t = verts[(k + 1) % verts.len()] - verts[k];
                    (
                        va + (vb - va) * self.boundary_along[b],
                        cross(t, vb - va) / t.norm_squared(),
                    )
                }
            };
            out[n_p + b] = u;
            out_spins[n_p + b] = w;
        }
        Ok(())
    }
}

/// Nearest point of the segment `a -> b` to `x`: the fraction along it,
/// clamped to `[0, 1]`, and the point.
#[inline]
fn foot(a: Vec2, b: Vec2, x: Vec2) -> (Real, Vec2) {
    let t = b - a;
    let f = ((x - a).dot(&t) / t.norm_squared()).clamp(0.0, 1.0);
    (f, a + t * f)
}

/// The arrays of [`close`]: results first, then scratch.
struct ClosureWork<'a> {
    positions: &'a mut [Vec2],
    radii: &'a mut [Real],
    pairs: &'a mut [[u32; 2]],
    forces: &'a mut [Real],
    node_kind: &'a mut [u8],
    node_source: &'a mut [u32],
    edge_kind: &'a mut [u8],
    edge_source: &'a mut [u32],
    boundary_side: &'a mut [u32],
    boundary_along: &'a mut [Real],
    // Scratch.
    deg: &'a mut [u32],
    adj_off: &'a mut [u32],
    adj: &'a mut [u32],
    alive: &'a mut [u8],
    removed: &'a mut [u8],
    reached: &'a mut [u8],
    stack: &'a mut [u32],
    order: &'a mut [u32],
    side_off: &'a mut [u32],
    wall_node: &'a mut [u32],
    cursor: &'a mut [u32],
}

impl<'a> ClosureWork<'a> {
    fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize, n_w: usize, n_v: usize) -> Result<Self> {
        let over = |x: Option<usize>| x.ok_or(Status::CapacityExceeded);
        let nodes = over(n_p.checked_add(n_w).and_then(|v| v.checked_add(n_v)))?;
        let edges = over(
            n_c.checked_add(n_w)
                .and_then(|v| v.checked_add(n_w))
                .and_then(|v| v.checked_add(n_v)),
        )?;
        let two_c = over(n_c.checked_mul(2))?;
        Ok(ClosureWork {
            positions: a.take_unzeroed(nodes)?,
            radii: a.take_unzeroed(nodes)?,
            pairs: a.take_unzeroed(edges)?,
            forces: a.take_unzeroed(edges)?,
            node_kind: a.take_unzeroed(nodes)?,
            node_source: a.take_unzeroed(nodes)?,
            edge_kind: a.take_unzeroed(edges)?,
            edge_source: a.take_unzeroed(edges)?,
            boundary_side: a.take_unzeroed(n_w + n_v)?,
            boundary_along: a.take_unzeroed(n_w + n_v)?,
            deg: a.take_unzeroed(n_p)?,
            adj_off: a.take_unzeroed(n_p + 1)?,
            adj: a.take_unzeroed(two_c)?,
            alive: a.take_unzeroed(n_c)?,
            removed: a.take_unzeroed(n_p)?,
            reached: a.take_unzeroed(n_p)?,
            stack: a.take_unzeroed(n_p)?,
            order: a.take_unzeroed(n_w)?,
            side_off: a.take_unzeroed(n_v + 1)?,
            wall_node: a.take_unzeroed(n_w)?,
            cursor: a.take_unzeroed(n_v)?,
        })
    }
}

/// Workspace bytes [`close`] needs for `n_particles` disks, `n_contacts`
/// disk-disk contacts, `n_wall_contacts` wall contacts and `n_vertices`
/// polygon vertices (`usize::MAX` if the size overflows). The augmented
/// assembly has at most `n_particles + n_wall_contacts + n_vertices` nodes
/// and `n_contacts + 2 n_wall_contacts + n_vertices` edges: size the
/// analysis' workspace with those ([`Closure::nodes`] and `pairs.len()`
/// give the exact counts once closed).
pub fn workspace_size(
    n_particles: usize,
    n_contacts: usize,
    n_wall_contacts: usize,
    n_vertices: usize,
) -> usize {
    let mut a = Arena::counting();
    match ClosureWork::carve(&mut a, n_particles, n_contacts, n_wall_contacts, n_vertices) {
        Ok(_) => a.used(),
        Err(_) => usize::MAX,
    }
}

/// Relative slack of the wall-point check, beyond the disk's overlap.
const POINT_RTOL: Real = 1e-9;

/// Checks the specimen without writing anything (see [`close`]).
fn validate(s: &Specimen, threshold: Real) -> Result<()> {
    let n_p = s.positions.len();
    let n_v = s.vertices.len();
    if s.radii.len() != n_p
        || s.forces.len() != s.pairs.len()
        || s.wall_points.len() != s.wall_pairs.len()
        || s.wall_forces.len() != s.wall_pairs.len()
    {
        return Err(Status::LengthMismatch);
    }
    let nodes = n_p as u64 + s.wall_pairs.len() as u64 + n_v as u64;
    let edges = s.pairs.len() as u64 + 2 * s.wall_pairs.len() as u64 + n_v as u64;
    if nodes >= NONE as u64 || edges >= (NONE / 2) as u64 {
        return Err(Status::CapacityExceeded);
    }
    if !threshold.is_finite()
        || !s.positions.iter().all(|x| finite2(*x))
        || !s.radii.iter().all(|r| r.is_finite())
        || !s.forces.iter().all(|f| f.is_finite())
        || !s.wall_points.iter().all(|x| finite2(*x))
        || !s.wall_forces.iter().all(|f| f.is_finite())
        || !s.vertices.iter().all(|x| finite2(*x))
    {
        return Err(Status::NonFiniteInput);
    }
    if s.radii.iter().any(|&r| r <= 0.0) {
        return Err(Status::NonPositiveValue);
    }
    // Counter-clockwise and strictly convex: every turn to the left, and
    // every triangle of the fan from vertex 0 positive (which rules out a
    // star polygon that turns left twice around).
    if n_v < 3 {
        return Err(Status::InvalidArgument);
    }
    let v = s.vertices;
    for k in 0..n_v {
        let (a, b, c) = (v[k], v[(k + 1) % n_v], v[(k + 2) % n_v]);
        if cross(b - a, c - b) <= 0.0 {
            return Err(Status::InvalidArgument);
        }
    }
    for k in 1..n_v - 1 {
        if cross(v[k] - v[0], v[k + 1] - v[0]) <= 0.0 {
            return Err(Status::InvalidArgument);
        }
    }
    let inside = |x: Vec2| (0..n_v).all(|k| cross(v[(k + 1) % n_v] - v[k], x - v[k]) > 0.0);
    if !s.positions.iter().all(|x| inside(*x)) {
        return Err(Status::InvalidArgument);
    }
    for &[i, j] in s.pairs {
        if i as usize >= n_p || j as usize >= n_p {
            return Err(Status::IndexOutOfRange);
        }
        if i == j {
            return Err(Status::SelfContact);
        }
    }
    for (&[d, w], &p) in s.wall_pairs.iter().zip(s.wall_points) {
        let (d, w) = (d as usize, w as usize);
        if d >= n_p || w >= n_v {
            return Err(Status::IndexOutOfRange);
        }
        let (a, b) = (v[w], v[(w + 1) % n_v]);
        let x = s.positions[d];
        let r = s.radii[d];
        let overlap = (r - (x - foot(a, b, x).1).norm()).max(0.0);
        let off = (p - foot(a, b, p).1).norm();
        if off > overlap + POINT_RTOL * r {
            return Err(Status::InvalidArgument);
        }
    }
    Ok(())
}

/// Closes the specimen's particle graph by its walls (see the module
/// notes), in `workspace` (8-byte aligned, at least [`workspace_size`]
/// bytes). A contact bears load when its normal force exceeds
/// `force_threshold`.
///
/// Errors, found before anything is written: `LengthMismatch` (radii,
/// forces, wall points or wall forces not one per item),
/// `NonFiniteInput`, `NonPositiveValue` (a radius), `InvalidArgument`
/// (fewer than three vertices, a polygon that is not strictly convex and
/// counter-clockwise, a disk centre not strictly inside it, a wall
/// contact point farther from its side than the disk's overlap with it
/// plus `1e-9` of its radius), `IndexOutOfRange` (a contact naming a disk,
/// or a wall contact a disk or wall, out of range), `SelfContact`,
/// `CapacityExceeded`, `BufferTooSmall`, `MisalignedBuffer`. Found while
/// building, in the workspace: `DuplicateContact` (a disk and a wall
/// twice), `NonPlanarGraph` (two boundary nodes at one point). Duplicate
/// disk-disk contacts are left to the analysis, which refuses them.
pub fn close<'a>(
    specimen: &Specimen<'a>,
    force_threshold: Real,
    workspace: &'a mut [u8],
) -> Result<Closure<'a>> {
    let s = specimen;
    let (n_p, n_c, n_w, n_v) = (
        s.positions.len(),
        s.pairs.len(),
        s.wall_pairs.len(),
        s.vertices.len(),
    );
    // Carving writes nothing (every array is taken unzeroed), so a refused
    // specimen leaves the workspace as it was.
    let mut arena = Arena::new(workspace)?;
    let w = ClosureWork::carve(&mut arena, n_p, n_c, n_w, n_v)?;
    validate(s, force_threshold)?;
    let bears = |f: Real| f > force_threshold;
    let mut report = ClosureReport::default();

    // 1. Degrees (bearing disk-disk and wall contacts) and the adjacency
    //    of the bearing disk-disk contacts.
    w.deg.fill(0);
    for (c, &[i, j]) in s.pairs.iter().enumerate() {
        let b = bears(s.forces[c]);
        w.alive[c] = b as u8;
        if b {
            w.deg[i as usize] += 1;
            w.deg[j as usize] += 1;
        }
    }
    w.adj_off[0] = 0;
    for d in 0..n_p {
        w.adj_off[d + 1] = w.adj_off[d] + w.deg[d];
        w.stack[d] = w.adj_off[d];
    }
    for (c, &[i, j]) in s.pairs.iter().enumerate() {
        if w.alive[c] != 0 {
            for v in [i, j] {
                let slot = &mut w.stack[v as usize];
                w.adj[*slot as usize] = c as u32;
                *slot += 1;
            }
        }
    }
    for (&[d, _], &f) in s.wall_pairs.iter().zip(s.wall_forces) {
        if bears(f) {
            w.deg[d as usize] += 1;
        }
    }

    // 2. Peel disks with fewer than two bearing contacts, repeatedly; wall
    //    contacts are never peeled (the walls stay).
    let mut top = 0usize;
    for d in 0..n_p {
        let peel = w.deg[d] < 2;
        w.removed[d] = peel as u8;
        if peel {
            w.stack[top] = d as u32;
            top += 1;
            report.rattlers += 1;
        }
    }
    while top > 0 {
        top -= 1;
        let d = w.stack[top] as usize;
        for k in w.adj_off[d]..w.adj_off[d + 1] {
            let c = w.adj[k as usize] as usize;
            if w.alive[c] == 0 {
                continue;
            }
            w.alive[c] = 0;
            let [i, j] = s.pairs[c];
            let other = (i ^ j ^ d as u32) as usize;
            w.deg[other] -= 1;
            if w.removed[other] == 0 && w.deg[other] < 2 {
                w.removed[other] = 1;
                report.rattlers += 1;
                w.stack[top] = other as u32;
                top += 1;
            }
        }
    }

    // 3. The disks connected to a wall: search from every disk with a
    //    bearing wall contact.
    w.reached.fill(0);
    for (&[d0, _], &f) in s.wall_pairs.iter().zip(s.wall_forces) {
        let d0 = d0 as usize;
        if !bears(f) || w.removed[d0] != 0 || w.reached[d0] != 0 {
            continue;
        }
        w.reached[d0] = 1;
        w.stack[0] = d0 as u32;
        let mut top = 1usize;
        while top > 0 {
            top -= 1;
            let d = w.stack[top] as usize;
            for k in w.adj_off[d]..w.adj_off[d + 1] {
                let c = w.adj[k as usize] as usize;
                if w.alive[c] == 0 {
                    continue;
                }
                let [i, j] = s.pairs[c];
                let other = (i ^ j ^ d as u32) as usize;
                if w.reached[other] == 0 {
                    w.reached[other] = 1;
                    w.stack[top] = other as u32;
                    top += 1;
                }
            }
        }
    }
    for d in 0..n_p {
        if w.removed[d] == 0 {
            if w.reached[d] != 0 {
                report.disks += 1;
            } else {
                report.floating += 1;
            }
        }
    }

    // 4. The kept wall contacts bucketed by side (counting sort, stable in
    //    the contact index), each bucket sorted along its side.
    let kept_wall = |c: usize| {
        let d = s.wall_pairs[c][0] as usize;
        bears(s.wall_forces[c]) && w.reached[d] != 0
    };
    w.side_off.fill(0);
    for c in 0..n_w {
        if kept_wall(c) {
            w.side_off[s.wall_pairs[c][1] as usize + 1] += 1;
        }
    }
    for k in 0..n_v {
        w.side_off[k + 1] += w.side_off[k];
    }
    let n_kept = w.side_off[n_v] as usize;
    w.cursor.copy_from_slice(&w.side_off[..n_v]);
    for c in 0..n_w {
        if kept_wall(c) {
            let k = s.wall_pairs[c][1] as usize;
            w.order[w.cursor[k] as usize] = c as u32;
            w.cursor[k] += 1;
        }
    }
    let fraction = |c: u32| {
        let [d, k] = s.wall_pairs[c as usize];
        let k = k as usize;
        foot(
            s.vertices[k],
            s.vertices[(k + 1) % n_v],
            s.positions[d as usize],
        )
        .0
    };
    for k in 0..n_v {
        let bucket = &mut w.order[w.side_off[k] as usize..w.side_off[k + 1] as usize];
        bucket.sort_unstable_by(|&a, &b| {
            fraction(a)
                .total_cmp(&fraction(b))
                .then(s.wall_pairs[a as usize][0].cmp(&s.wall_pairs[b as usize][0]))
        });
        if bucket
            .windows(2)
            .any(|p| s.wall_pairs[p[0] as usize][0] == s.wall_pairs[p[1] as usize][0])
        {
            return Err(Status::DuplicateContact);
        }
    }

    // 5. Nodes: the particles, then the boundary counter-clockwise from
    //    vertex 0, each corner followed by the wall nodes of its side.
    w.positions[..n_p].copy_from_slice(s.positions);
    w.radii[..n_p].copy_from_slice(s.radii);
    w.node_kind[..n_p].fill(NodeKind::Particle as u8);
    for (d, src) in w.node_source[..n_p].iter_mut().enumerate() {
        *src = d as u32;
    }
    w.wall_node[..n_w].fill(NONE);
    let mut nb = 0usize;
    for k in 0..n_v {
        let corner = n_p + nb;
        let (a, b) = (s.vertices[k], s.vertices[(k + 1) % n_v]);
        let next_corner_index = |nb_end: usize| {
            // The next corner's node (vertex 0 is the first boundary node).
            if k + 1 == n_v {
                n_p
            } else {
                n_p + nb_end
            }
        };
        w.positions[corner] = a;
        w.node_kind[corner] = NodeKind::Corner as u8;
        w.node_source[corner] = k as u32;
        w.boundary_side[nb] = k as u32;
        w.boundary_along[nb] = 0.0;
        nb += 1;
        let lo = w.side_off[k] as usize;
        let hi = w.side_off[k + 1] as usize;
        // Contacts beyond the end of the side are joined to the next
        // corner once its node index is known.
        let mut at_end = lo..lo;
        for q in lo..hi {
            let c = w.order[q] as usize;
            let x = s.positions[s.wall_pairs[c][0] as usize];
            let (f, p) = foot(a, b, x);
            if f <= 0.0 || p == a {
                w.wall_node[c] = corner as u32;
                report.corner_contacts += 1;
            } else if f >= 1.0 || p == b {
                if at_end.is_empty() {
                    at_end = q..hi;
                }
            } else {
                let v = n_p + nb;
                w.positions[v] = p;
                w.node_kind[v] = NodeKind::WallNode as u8;
                w.node_source[v] = c as u32;
                w.boundary_side[nb] = k as u32;
                w.boundary_along[nb] = f;
                w.wall_node[c] = v as u32;
                nb += 1;
            }
        }
        let next = next_corner_index(nb) as u32;
        for q in at_end {
            w.wall_node[w.order[q] as usize] = next;
            report.corner_contacts += 1;
        }
    }
    for v in n_p..n_p + nb {
        w.radii[v] = Real::MIN_POSITIVE;
    }
    for b in 0..nb {
        if w.positions[n_p + b] == w.positions[n_p + (b + 1) % nb] {
            return Err(Status::NonPlanarGraph);
        }
    }

    // 6. Edges: bearing contacts of kept disks, wall-contact edges, the
    //    chain.
    let mut ne = 0usize;
    for (c, &[i, _]) in s.pairs.iter().enumerate() {
        if w.alive[c] != 0 && w.reached[i as usize] != 0 {
            w.pairs[ne] = s.pairs[c];
            w.forces[ne] = s.forces[c];
            w.edge_kind[ne] = EdgeKind::Contact as u8;
            w.edge_source[ne] = c as u32;
            ne += 1;
        }
    }
    report.contacts = ne as u32;
    for c in 0..n_w {
        let v = w.wall_node[c];
        if v != NONE {
            w.pairs[ne] = [s.wall_pairs[c][0], v];
            w.forces[ne] = s.wall_forces[c];
            w.edge_kind[ne] = EdgeKind::WallContact as u8;
            w.edge_source[ne] = c as u32;
            ne += 1;
        }
    }
    report.wall_contacts = (ne - report.contacts as usize) as u32;
    debug_assert_eq!(report.wall_contacts as usize, n_kept);
    for b in 0..nb {
        w.pairs[ne] = [(n_p + b) as u32, (n_p + (b + 1) % nb) as u32];
        w.forces[ne] = Real::MAX;
        w.edge_kind[ne] = EdgeKind::WallChain as u8;
        w.edge_source[ne] = w.boundary_side[b];
        ne += 1;
    }
    report.boundary_nodes = nb as u32;
    report.nodes = (n_p + nb) as u32;
    report.edges = ne as u32;
    let nn = n_p + nb;
    Ok(Closure {
        specimen: *s,
        force_threshold,
        positions: &w.positions[..nn],
        radii: &w.radii[..nn],
        pairs: &w.pairs[..ne],
        forces: &w.forces[..ne],
        node_kind: &w.node_kind[..nn],
        node_source: &w.node_source[..nn],
        edge_kind: &w.edge_kind[..ne],
        edge_source: &w.edge_source[..ne],
        boundary_side: &w.boundary_side[..nb],
        boundary_along: &w.boundary_along[..nb],
        report,
    })
}

/// A specimen owned by the caller's heap, taken from a [`Scene`] whose
/// walls are the sides of the polygon (feature `alloc`).
///
/// [`Scene`]: crate::scene::Scene
#[cfg(feature = "alloc")]
#[derive(Clone, Debug, Default)]
pub struct SpecimenData {
    /// Disk centres.
    pub positions: alloc::vec::Vec<Vec2>,
    /// Disk radii.
    pub radii: alloc::vec::Vec<Real>,
    /// Listed disk pairs.
    pub pairs: alloc::vec::Vec<[u32; 2]>,
    /// Their normal forces (zero for pairs not touching).
    pub forces: alloc::vec::Vec<Real>,
    /// Touching disk-wall contacts `[disk, wall]`.
    pub wall_pairs: alloc::vec::Vec<[u32; 2]>,
    /// Their contact points (the middle of the overlap).
    pub wall_points: alloc::vec::Vec<Vec2>,
    /// Their normal forces, the wall's force on the disk along the normal.
    pub wall_forces: alloc::vec::Vec<Real>,
    /// The polygon: each wall's first end.
    pub vertices: alloc::vec::Vec<Vec2>,
    /// Each wall's end velocities `[start, end]`, for
    /// [`BoundaryMotion::Ends`].
    pub wall_ends: alloc::vec::Vec<[Vec2; 2]>,
}

#[cfg(feature = "alloc")]
impl SpecimenData {
    /// The specimen of a scene's last force evaluation: its disks, listed
    /// pairs with their normal forces, touching wall contacts
    /// ([`crate::scene::Scene::wall_touches`]), and the polygon of its
    /// walls. The walls must be segments, wall `k`'s end exactly wall
    /// `k + 1`'s first end (a closed polygon, as a polygon of
    /// [`crate::wall::Wall::segment`]s driven with equal velocities at
    /// shared ends stays); otherwise `InvalidArgument`, as for pairs
    /// across a periodic boundary. Convexity and orientation are checked
    /// by [`close`].
    pub fn from_scene(scene: &crate::scene::Scene) -> Result<SpecimenData> {
        let walls = scene.walls();
        let n_v = walls.len();
        if n_v < 3
            || walls.iter().any(|w| !w.is_segment())
            || (0..n_v).any(|k| walls[k].end != walls[(k + 1) % n_v].point)
        {
            return Err(Status::InvalidArgument);
        }
        let (pairs, shifts) = scene.pairs();
        if shifts.iter().any(|n| *n != [0, 0]) {
            return Err(Status::InvalidArgument);
        }
        let mut d = SpecimenData {
            positions: scene.positions().to_vec(),
            radii: scene.radii().to_vec(),
            pairs: pairs.to_vec(),
            forces: scene.pair_forces().iter().map(|f| f[0]).collect(),
            vertices: walls.iter().map(|w| w.point).collect(),
            wall_ends: walls.iter().map(|w| [w.velocity, w.end_velocity]).collect(),
            ..SpecimenData::default()
        };
        for t in scene.wall_touches() {
            d.wall_pairs.push([t.disk as u32, t.wall as u32]);
            d.wall_points.push(t.point);
            d.wall_forces.push(t.force.dot(&t.normal));
        }
        Ok(d)
    }

    /// The borrowed specimen.
    pub fn specimen(&self) -> Specimen<'_> {
        Specimen {
            positions: &self.positions,
            radii: &self.radii,
            pairs: &self.pairs,
            forces: &self.forces,
            wall_pairs: &self.wall_pairs,
            wall_points: &self.wall_points,
            wall_forces: &self.wall_forces,
            vertices: &self.vertices,
        }
    }
}

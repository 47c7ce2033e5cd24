//! The fabric of a walled specimen: the void-ratio identities (Li et al.,
//! eqs. 11-15), cell valences and void vectors of the cells of a
//! [`Closure`], with the wall chain excluded.
//!
//! Counting, after Li et al.: the particles `N^p` are the disks (the
//! boundary nodes are not particles and have no area); a wall contact is
//! one contact of its disk for the particle coordination
//! `omega^p = (2 E_c + N_w) / N^p`, with `E_c` the disk-disk contacts and
//! `N_w` the wall contacts; a cell's **contact valence** counts the
//! contact edges on its boundary walk (disk-disk and wall-contact edges,
//! not the wall chain), so a wall contact, which bounds two boundary
//! cells, counts twice in the cell system: `N^v omega^v = 2 E_c + 2 N_w =
//! N^p omega^p + N_w`. That is why eq. 13 is approximate for a walled
//! specimen, while eqs. 12 and 15 are exact. Void vectors run from the
//! contact points of the contact edges (a wall contact's at its wall node)
//! to the cell centroids; the wall chain carries none.

use super::cells::{vector_fabric_of, VoidVectorFabric};
use crate::geom::{Real, Vec2};
use crate::graph::walled::{Closure, EdgeKind};
use crate::graph::Sum;
use crate::status::{Result, Status};
use crate::voidcell::VoidCells;

/// Cell and particle statistics of a walled specimen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WalledStatistics {
    /// Disks `N^p` (every particle given, rattlers included).
    pub particles: usize,
    /// Nodes `V` of the kept graph (disks, wall nodes, corners).
    pub nodes: usize,
    /// Edges `E` of the kept graph (contacts, wall contacts, wall chain).
    pub edges: usize,
    /// Cells `N^v` (bounded faces).
    pub cells: usize,
    /// Disk-disk contacts `E_c` in the kept graph.
    pub contacts: usize,
    /// Wall contacts `N_w` in the kept graph.
    pub wall_contacts: usize,
    /// Sum of the cells' contact valences, `2 E_c + 2 N_w`.
    pub valence_sum: u64,
    /// `A_sam = sum A^v` (eq. 11, length^2), compensated sum.
    pub cell_area: Real,
    /// Area of the polygon from its vertices (length^2), compensated sum.
    pub polygon_area: Real,
    /// Solid area `sum pi r^2` of the disks (length^2).
    pub solid_area: Real,
    /// `V - E + F` with the bounded faces only: 1 for a plane graph.
    pub euler: i64,
}

impl WalledStatistics {
    /// Mean cell area `mean(A^v)` (length^2).
    pub fn mean_cell_area(&self) -> Real {
        self.cell_area / self.cells as Real
    }

    /// Mean particle area `mean(A^p)` (length^2).
    pub fn mean_particle_area(&self) -> Real {
        self.solid_area / self.particles as Real
    }

    /// Eq. 12, `e = (N^v / N^p)(mean A^v / mean A^p) - 1 = A_sam / A_s - 1`.
    pub fn void_ratio(&self) -> Real {
        self.cell_area / self.solid_area - 1.0
    }

    /// The void ratio of the polygon, `(A_polygon - A_s) / A_s`; equal to
    /// [`WalledStatistics::void_ratio`] to round-off, since the cells tile
    /// the polygon.
    pub fn polygon_void_ratio(&self) -> Real {
        (self.polygon_area - self.solid_area) / self.solid_area
    }

    /// Particle coordination `omega^p = (2 E_c + N_w) / N^p`: a wall
    /// contact counts once, for its disk.
    pub fn particle_coordination(&self) -> Real {
        (2 * self.contacts + self.wall_contacts) as Real / self.particles as Real
    }

    /// Cell coordination `omega^v`, the mean contact valence.
    pub fn cell_coordination(&self) -> Real {
        self.valence_sum as Real / self.cells as Real
    }

    /// Eq. 13, `e = (mean A^v / mean A^p)(omega^p / omega^v) - 1`:
    /// approximate, since `N^v omega^v = N^p omega^p + N_w` (each wall
    /// contact counted twice in the cell system).
    pub fn void_ratio_eq13(&self) -> Real {
        self.mean_cell_area() / self.mean_particle_area() * self.particle_coordination()
            / self.cell_coordination()
            - 1.0
    }
}

/// `LengthMismatch` unless `cells` is an analysis of `closure`'s assembly.
fn check(cells: &VoidCells, closure: &Closure) -> Result<()> {
    let a = &cells.graph.assembly;
    if a.positions.len() != closure.positions.len()
        || a.pairs.len() != closure.pairs.len()
        || cells.graph.cells() == 0
    {
        return Err(Status::LengthMismatch);
    }
    Ok(())
}

/// Kind of the edge of half-edge `he`.
#[inline]
fn kind(cells: &VoidCells, closure: &Closure, he: u32) -> EdgeKind {
    closure.edge(cells.graph.halfedge_contact(he))
}

/// The statistics of the cells of a walled specimen (see
/// [`WalledStatistics`]); `cells` must be the analysis of
/// `closure.assembly()`.
///
/// Errors: `LengthMismatch` (not that analysis, or no cells).
pub fn walled_statistics(cells: &VoidCells, closure: &Closure) -> Result<WalledStatistics> {
    check(cells, closure)?;
    let g = &cells.graph;
    let (mut contacts, mut wall_contacts) = (0usize, 0usize);
    for &c in g.edge_contact {
        match closure.edge(c as usize) {
            EdgeKind::Contact => contacts += 1,
            EdgeKind::WallContact => wall_contacts += 1,
            EdgeKind::WallChain => {}
        }
    }
    let end = g.face_offsets[g.cells()] as usize;
    let valence_sum = g.face_halfedges[..end]
        .iter()
        .filter(|&&he| kind(cells, closure, he) != EdgeKind::WallChain)
        .count() as u64;
    let mut area = Sum::default();
    for a in cells.area {
        area.add(*a);
    }
    let v = closure.specimen.vertices;
    let mut poly = Sum::default();
    for k in 1..v.len() - 1 {
        poly.add(0.5 * crate::geom::cross(v[k] - v[0], v[k + 1] - v[0]));
    }
    let mut solid = Sum::default();
    for r in closure.specimen.radii {
        solid.add(core::f64::consts::PI * r * r);
    }
    let r = &g.report;
    Ok(WalledStatistics {
        particles: closure.particles(),
        nodes: r.nodes as usize,
        edges: r.edges as usize,
        cells: g.cells(),
        contacts,
        wall_contacts,
        valence_sum,
        cell_area: area.value(),
        polygon_area: poly.value(),
        solid_area: solid.value(),
        euler: r.nodes as i64 - r.edges as i64 + g.cells() as i64,
    })
}

/// The contact valence of every cell (contact edges on its boundary walk,
/// the wall chain not counted) into `out`, one per cell; for
/// [`super::valence_histogram`] (eqs. 14-15).
///
/// Errors (nothing written): `LengthMismatch` (not the analysis of
/// `closure`, or `out` not one per cell).
pub fn walled_valences(cells: &VoidCells, closure: &Closure, out: &mut [u32]) -> Result<()> {
    check(cells, closure)?;
    let g = &cells.graph;
    if out.len() != g.cells() {
        return Err(Status::LengthMismatch);
    }
    for (f, o) in out.iter_mut().enumerate() {
        *o = g.face_halfedges[g.face_range(f)]
            .iter()
            .filter(|&&he| kind(cells, closure, he) != EdgeKind::WallChain)
            .count() as u32;
    }
    Ok(())
}

/// The void vectors of the cells' contact edges (the wall chain left out),
/// in face-entry order.
pub fn walled_void_vector_iter<'c>(
    cells: &'c VoidCells<'c>,
    closure: &'c Closure<'c>,
) -> impl Iterator<Item = Vec2> + Clone + 'c {
    let g = &cells.graph;
    let end = g.face_offsets[g.cells()] as usize;
    g.face_halfedges[..end]
        .iter()
        .zip(&cells.void_vectors[..end])
        .filter(move |(&he, _)| kind(cells, closure, he) != EdgeKind::WallChain)
        .map(|(_, v)| *v)
}

/// [`super::void_vector_fabric`] of the void vectors of the cells' contact
/// edges (a wall contact's from its wall node, counted in both boundary
/// cells it bounds; the wall chain excluded).
///
/// Errors: `LengthMismatch` (not the analysis of `closure`), and those of
/// [`super::void_vector_fabric`].
pub fn walled_void_vectors(cells: &VoidCells, closure: &Closure) -> Result<VoidVectorFabric> {
    check(cells, closure)?;
    vector_fabric_of(walled_void_vector_iter(cells, closure))
}

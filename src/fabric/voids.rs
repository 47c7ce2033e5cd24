//! Void ratio and coordination from cell statistics (Li et al., eqs.
//! 11-15) and Euler's relation of the particle graph.

use crate::geom::Real;
use crate::graph::{Domain, Sum};
use crate::status::{Result, Status};
use crate::voidcell::VoidCells;

/// Cell and particle statistics of a void-cell analysis.
///
/// Counting: `N^p` is every particle given (rattlers and dropped floating
/// clusters included: they are solid), `V`, `E` the nodes and edges of the
/// kept graph, `N^v` its cells. A cell's valence is the number of
/// half-edges on its boundary walk, so a bridge inside a cell counts twice
/// and every edge borders cells twice in all: on a torus
/// `sum valence = 2 E` exactly.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VoidStatistics {
    /// Particles `N^p`.
    pub particles: usize,
    /// Nodes `V` of the kept graph.
    pub nodes: usize,
    /// Edges `E` of the kept graph (the load-bearing contacts).
    pub edges: usize,
    /// Cells `N^v`.
    pub cells: usize,
    /// Sum of the cell valences (half-edges on the cells' boundaries).
    pub valence_sum: u64,
    /// `A_sam = sum A^v = N^v mean(A^v)` (eq. 11, length^2), compensated
    /// sum; `det h` on a torus.
    pub cell_area: Real,
    /// Solid area `A_s = sum pi r^2 = N^p mean(A^p)` (length^2).
    pub solid_area: Real,
    /// Euler characteristic `V - E + F` of the kept graph with every face
    /// counted (the outer face of an open domain too): 0 on a torus, 2 in
    /// the plane.
    pub euler: i64,
    /// Whether the domain is a torus.
    pub periodic: bool,
}

impl VoidStatistics {
    /// Mean cell area `mean(A^v)` (length^2).
    pub fn mean_cell_area(&self) -> Real {
        self.cell_area / self.cells as Real
    }

    /// Mean particle area `mean(A^p)` (length^2).
    pub fn mean_particle_area(&self) -> Real {
        self.solid_area / self.particles as Real
    }

    /// Void ratio `e = A_sam / A_s - 1 = (N^v / N^p)(mean A^v / mean A^p) - 1`
    /// (eq. 12). On a torus it is the void ratio of the cell, `det h / A_s -
    /// 1`; in an open domain that of the region the cells cover.
    pub fn void_ratio(&self) -> Real {
        self.cell_area / self.solid_area - 1.0
    }

    /// Particle coordination `omega^p = 2 E / N^p` over all particles (the
    /// load-bearing contacts of the graph; rattlers count as particles with
    /// none).
    pub fn particle_coordination(&self) -> Real {
        2.0 * self.edges as Real / self.particles as Real
    }

    /// Coordination of the kept graph `2 E / V`.
    pub fn graph_coordination(&self) -> Real {
        2.0 * self.edges as Real / self.nodes as Real
    }

    /// Cell coordination `omega^v`, the mean valence.
    pub fn cell_coordination(&self) -> Real {
        self.valence_sum as Real / self.cells as Real
    }

    /// Eq. 13, `e = (mean A^v / mean A^p)(omega^p / omega^v) - 1`. It is
    /// eq. 12 exactly when `N^p omega^p = N^v omega^v`, which holds on a
    /// torus (both are `2 E`); in an open domain the outer boundary's
    /// half-edges belong to no cell and the two differ by them (the paper's
    /// "particle-wall contacts counted twice").
    pub fn void_ratio_eq13(&self) -> Real {
        self.mean_cell_area() / self.mean_particle_area() * self.particle_coordination()
            / self.cell_coordination()
            - 1.0
    }

    /// The cell coordination Euler's relation implies from the graph
    /// coordination `w = 2 E / V` (Satake 1985, the relation after eq. 15,
    /// garbled in extraction): `omega^v = 2 w / (w - 2)`. Exact on a torus
    /// (`V - E + F = 0` with `V = 2E / w`, `F = 2E / omega^v`).
    pub fn euler_cell_coordination(&self) -> Real {
        let w = self.graph_coordination();
        2.0 * w / (w - 2.0)
    }
}

/// The statistics of a void-cell analysis (see [`VoidStatistics`]).
///
/// Errors: `LengthMismatch` when there are no cells.
pub fn void_statistics(cells: &VoidCells) -> Result<VoidStatistics> {
    let g = &cells.graph;
    let nf = g.cells();
    if nf == 0 {
        return Err(Status::LengthMismatch);
    }
    let mut area = Sum::default();
    for a in cells.area {
        area.add(*a);
    }
    let mut solid = Sum::default();
    for r in g.assembly.radii {
        solid.add(core::f64::consts::PI * r * r);
    }
    let periodic = matches!(g.assembly.domain, Domain::Periodic(_));
    let faces = nf as i64 + if periodic { 0 } else { 1 };
    let r = &g.report;
    Ok(VoidStatistics {
        particles: g.assembly.positions.len(),
        nodes: r.nodes as usize,
        edges: r.edges as usize,
        cells: nf,
        valence_sum: cells.valence.iter().map(|&v| v as u64).sum(),
        cell_area: area.value(),
        solid_area: solid.value(),
        euler: r.nodes as i64 - r.edges as i64 + faces,
        periodic,
    })
}

/// Cells grouped by valence (Li et al., eq. 14): `count[k]` and
/// `area[k]` receive the number and total area of the cells of valence `k`,
/// the last entry those of valence `count.len() - 1` or more. Then
/// `A_sam = sum_k area[k]` and, with `h_k = count[k] / N^v` and the mean
/// areas `area[k] / count[k]`, eq. 15:
/// `e = (N^v / N^p) sum_k h_k mean(A^v)_k / mean(A^p) - 1`.
///
/// Errors: `LengthMismatch` when `valence` and `cell_area` differ in
/// length or the outputs are empty or differ in length (nothing written).
pub fn valence_histogram(
    valence: &[u32],
    cell_area: &[Real],
    count: &mut [u64],
    area: &mut [Real],
) -> Result<()> {
    if valence.len() != cell_area.len() || count.is_empty() || count.len() != area.len() {
        return Err(Status::LengthMismatch);
    }
    count.fill(0);
    area.fill(0.0);
    let last = count.len() - 1;
    for (&v, &a) in valence.iter().zip(cell_area) {
        let k = (v as usize).min(last);
        count[k] += 1;
        area[k] += a;
    }
    Ok(())
}

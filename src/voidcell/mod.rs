//! Void-cell analysis: geometry, kinematics and deformation structures of
//! the faces of the particle graph (the three papers).
//!
//! One call, [`analyse`], takes a host code's particles, contacts and
//! motion and a caller workspace of [`workspace_size`] bytes, and returns
//! views into that workspace. Nothing is allocated.
//!
//! Conventions:
//! - Cells are the bounded faces of the [`graph`](crate::graph::build), walked
//!   counter-clockwise. The **valence** of a cell is the number of
//!   half-edges on its boundary walk: a bridge or dangling edge inside a
//!   cell is walked twice (once each way) and counts twice, and a particle
//!   met twice on the walk is counted twice. Its contributions to area,
//!   moments and gradients cancel exactly.
//! - **Contact points** split the branch vector in proportion to the radii,
//!   `c = x_i + r_i / (r_i + r_j) (x_j + h n - x_i)`
//!   ([`ContactPoint::RadiusSplit`], the default; it always lies on the
//!   branch and differs from the overlap midpoint `r_i - delta/2` by
//!   `delta (r_j - r_i) / (2 (r_i + r_j))`), or sit at the branch midpoint
//!   ([`ContactPoint::Midpoint`]).
//! - **Void vectors** run from the contact point to the cell centroid
//!   (Li et al., after eq. 18).
//! - **Motion** is a velocity or a displacement per particle; the image of
//!   particle `j` under shift `n` moves by `u_j + L_cell h n`.
//! - The vertex and contact-point gradients agree exactly (for any motion)
//!   when the contact points are the branch midpoints and the contact form
//!   uses the relative motion of the particle centres (no spins): both are
//!   then the boundary integral of the same field. In general the contact
//!   form minus the vertex form is
//!   `(1/A) sum_edges (t_e - 1/2) (m_k - m_{k+1}) (x) phi(e)` for contact
//!   points at fraction `t_e` of edge `e: k -> k+1`, plus the spin terms.

mod clusters;
mod geometry;
mod kinematics;
mod slip;

pub use clusters::{Cluster, StructureOptions, StructureStats, Structures};
pub use geometry::polygon_moments;
pub use slip::{deformation_ratio, slip_filter, slip_pattern, SlipSense};

use crate::arena::Arena;
use crate::geom::{finite2, skew, sym, Mat2, Real, Vec2};
use crate::graph::{self, Assembly, GraphOut, ParticleGraph};
use crate::status::{Result, Status};

/// The motion to analyse, one entry per particle of the [`Assembly`].
#[derive(Clone, Copy, Debug)]
pub struct Motion<'a> {
    /// Velocity or displacement `u_i` of each particle centre.
    pub motion: &'a [Vec2],
    /// Spin (or rotation increment) of each particle, counter-clockwise
    /// positive.
    pub spins: &'a [Real],
    /// Velocity (or displacement) gradient of the periodic cell, `L_cell`
    /// with `dh/dt = L_cell h`: the image of `j` under shift `n` moves by
    /// `u_j + L_cell h n`. Ignored in an open domain (must be finite).
    pub cell_gradient: Mat2,
}

/// Where a contact sits on its branch vector.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ContactPoint {
    /// At `r_i / (r_i + r_j)` of the branch from `x_i`.
    #[default]
    RadiusSplit = 0,
    /// At the branch midpoint.
    Midpoint = 1,
}

/// Analysis settings.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// A contact bears load when its force exceeds this (default 0).
    pub force_threshold: Real,
    /// Contact-point rule for void vectors and the contact-point form.
    pub contact_point: ContactPoint,
    /// Include the particle spins in the relative motion at the contact
    /// points of the contact-point form (default false: centre motions).
    pub contact_form_spins: bool,
    /// Settings of the structure analysis.
    pub structures: StructureOptions,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            force_threshold: 0.0,
            contact_point: ContactPoint::RadiusSplit,
            contact_form_spins: false,
            structures: StructureOptions::default(),
        }
    }
}

/// Assembly means.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Means {
    /// Total cell area `A = sum A_i` (`det h` on a torus, the enclosed area
    /// in an open domain).
    pub area: Real,
    /// Mean gradient `L = (1/A) sum A_i L_i` (Kuhn (slip structures), eq. 1).
    pub gradient: Mat2,
    /// `|D|` of the mean gradient (Kuhn (particle rotations), eq. 2).
    pub d_norm: Real,
    /// Material spin of the mean gradient, `(L21 - L12) / 2`.
    pub material_spin: Real,
    /// Mean spin of the load-bearing particles.
    pub particle_spin: Real,
}

/// The results: views into the workspace, valid while it is borrowed.
///
/// Per-cell arrays have one entry per cell (`graph.cells()`); per-entry
/// arrays follow `graph.face_offsets` (all faces, the outer face of an open
/// domain last).
#[derive(Clone, Copy, Debug)]
pub struct VoidCells<'a> {
    /// The particle graph, its faces, and the filter report.
    pub graph: ParticleGraph<'a>,
    /// Cell areas `A_i > 0`.
    pub area: &'a [Real],
    /// Cell centroids, in the image of each cell's first corner (which may
    /// lie outside the periodic cell).
    pub centroid: &'a [Vec2],
    /// Valences (half-edges walked; see the module notes).
    pub valence: &'a [u32],
    /// Second moments of area about the centroid, `I_ij = int r_i r_j dA`.
    pub inertia: &'a [Mat2],
    /// Cell gradients `L_i`, vertex form (Bagi 1996, Kuhn 1999).
    pub gradient: &'a [Mat2],
    /// Cell gradients from the contact-point form (Li et al., eq. 19 with
    /// the crate's sign, `L = -e`).
    pub contact_gradient: &'a [Mat2],
    /// `|D_i|`, Frobenius norm of `sym(L_i)` (Kuhn (particle rotations), eq. 2).
    pub d_norm: &'a [Real],
    /// Mean spin of the distinct particles at each cell's corners.
    pub corner_spin: &'a [Real],
    /// Void vectors (contact point to centroid) of each face entry: entry
    /// `k` belongs to the edge from corner `k` to corner `k + 1`. Zero on
    /// the outer face.
    pub void_vectors: &'a [Vec2],
    /// Assembly means.
    pub means: Means,
    /// Nearly rigid clusters and rotation statistics (Kuhn (particle rotations)).
    pub structures: Structures<'a>,
}

impl VoidCells<'_> {
    /// `Z = 4 I / A` of cell `f` (Li et al., eq. 8).
    pub fn z(&self, f: usize) -> Mat2 {
        self.inertia[f] * (4.0 / self.area[f])
    }

    /// Rate of deformation `D_i = sym(L_i)` of cell `f`.
    pub fn d(&self, f: usize) -> Mat2 {
        sym(&self.gradient[f])
    }

    /// Spin tensor `W_i = skew(L_i)` of cell `f`.
    pub fn w(&self, f: usize) -> Mat2 {
        skew(&self.gradient[f])
    }

    /// Material spin `w_i = (L21 - L12) / 2` of cell `f` (counter-clockwise
    /// positive).
    pub fn material_spin(&self, f: usize) -> Real {
        let l = &self.gradient[f];
        0.5 * (l[(1, 0)] - l[(0, 1)])
    }

    /// Deviation `L_i - L` of cell `f` from the assembly mean (Kuhn (slip structures)).
    pub fn deviation(&self, f: usize) -> Mat2 {
        self.gradient[f] - self.means.gradient
    }
}

/// The workspace of the analysis: the graph's arrays, then one region that
/// holds the graph build's scratch (the filter's arrays, then the rotation
/// system) and, once the graph is traced, the cell arrays.
struct Work<'a> {
    graph: GraphOut<'a>,
    region: &'a mut [u8],
}

impl<'a> Work<'a> {
    fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        let cells = Arena::measure(|a| CellWork::carve(a, n_p, n_c))?;
        let region = graph::scratch_size(n_p, n_c)?.max(cells);
        Ok(Work {
            graph: GraphOut::carve(a, n_p, n_c)?,
            region: a.take_unzeroed(region)?,
        })
    }
}

/// The cell arrays, carved from the region once the graph is built.
struct CellWork<'a> {
    centroid: &'a mut [Vec2],
    inertia: &'a mut [Mat2],
    valence: &'a mut [u32],
    gradient: &'a mut [Mat2],
    contact_gradient: &'a mut [Mat2],
    d_norm: &'a mut [Real],
    corner_spin: &'a mut [Real],
    void_vectors: &'a mut [Vec2],
    /// Per-particle marks of the kinematics and then of the structures.
    stamp: &'a mut [u32],
    clusters: clusters::ClusterWork<'a>,
}

impl<'a> CellWork<'a> {
    /// Every per-cell and per-entry array is written for each cell and
    /// entry of the graph before it is read; only `stamp` relies on zeros
    /// (the kinematics expects it zeroed; the structures refill it).
    fn carve(a: &mut Arena<'a>, n_p: usize, n_c: usize) -> Result<Self> {
        let cap = graph::face_capacity(n_c);
        let two_c = n_c.checked_mul(2).ok_or(Status::CapacityExceeded)?;
        Ok(CellWork {
            centroid: a.take_unzeroed(cap)?,
            inertia: a.take_unzeroed(cap)?,
            valence: a.take_unzeroed(cap)?,
            gradient: a.take_unzeroed(cap)?,
            contact_gradient: a.take_unzeroed(cap)?,
            d_norm: a.take_unzeroed(cap)?,
            corner_spin: a.take_unzeroed(cap)?,
            void_vectors: a.take_unzeroed(two_c)?,
            stamp: a.take(n_p)?,
            clusters: clusters::ClusterWork::carve(a, n_p, cap)?,
        })
    }
}

/// Workspace bytes [`analyse`] needs for `n_particles` particles and
/// `n_contacts` contacts, computed by the same layout code on a counting
/// arena (`usize::MAX` if the size overflows).
pub fn workspace_size(n_particles: usize, n_contacts: usize) -> usize {
    let mut a = Arena::counting();
    match Work::carve(&mut a, n_particles, n_contacts) {
        Ok(_) => a.used(),
        Err(_) => usize::MAX,
    }
}

/// Runs the whole analysis: the load-bearing particle graph and its cells
/// ([`graph::build`]), cell geometry, vertex- and contact-point-form
/// gradients, assembly means, and structures, in `workspace` (8-byte
/// aligned, at least [`workspace_size`] bytes).
///
/// Errors: those of [`graph::build`]; `LengthMismatch` when the motion or
/// spins do not have one entry per particle; `NonFiniteInput` for a
/// non-finite motion, spin or cell gradient; `InvalidArgument` for options
/// out of range.
pub fn analyse<'a>(
    assembly: &Assembly<'a>,
    motion: &Motion<'a>,
    options: &Options,
    workspace: &'a mut [u8],
) -> Result<VoidCells<'a>> {
    let n_p = assembly.positions.len();
    if motion.motion.len() != n_p || motion.spins.len() != n_p {
        return Err(Status::LengthMismatch);
    }
    if !motion.motion.iter().all(|u| finite2(*u))
        || !motion.spins.iter().all(|w| w.is_finite())
        || !motion.cell_gradient.iter().all(|v| v.is_finite())
    {
        return Err(Status::NonFiniteInput);
    }
    options.structures.validate()?;
    let n_c = assembly.pairs.len();
    let mut arena = Arena::new(workspace)?;
    let work = Work::carve(&mut arena, n_p, n_c)?;
    let g = graph::build_in(
        assembly,
        options.force_threshold,
        work.graph,
        &mut *work.region,
    )?;
    let w = CellWork::carve(&mut Arena::new(work.region)?, n_p, n_c)?;
    let nf = g.cells();
    let n_entries = g.face_nodes.len();
    let void_vectors = &mut w.void_vectors[..n_entries];
    geometry::cell_geometry(
        &g,
        options.contact_point,
        &mut w.centroid[..nf],
        &mut w.inertia[..nf],
        &mut w.valence[..nf],
        void_vectors,
    );
    let means = kinematics::cell_kinematics(
        &g,
        motion,
        options.contact_form_spins.then_some(options.contact_point),
        void_vectors,
        kinematics::KinematicsOut {
            gradient: &mut w.gradient[..nf],
            contact_gradient: &mut w.contact_gradient[..nf],
            d_norm: &mut w.d_norm[..nf],
            corner_spin: &mut w.corner_spin[..nf],
            stamp: w.stamp,
        },
    );
    let gradient = &w.gradient[..nf];
    let d_norm = &w.d_norm[..nf];
    let valence = &w.valence[..nf];
    let structures = clusters::structures(
        &g,
        clusters::CellFields {
            d_norm,
            gradient,
            valence,
            spins: motion.spins,
        },
        &options.structures,
        w.clusters,
        w.stamp,
    );
    Ok(VoidCells {
        graph: g,
        area: &g.face_area[..nf],
        centroid: &w.centroid[..nf],
        valence,
        inertia: &w.inertia[..nf],
        gradient,
        contact_gradient: &w.contact_gradient[..nf],
        d_norm,
        corner_spin: &w.corner_spin[..nf],
        void_vectors,
        means,
        structures,
    })
}

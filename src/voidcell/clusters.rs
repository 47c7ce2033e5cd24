//! Deformation structures of Kuhn (particle rotations): nearly rigid rotating clusters,
//! valence of the least and most deforming cells, the fastest-rotating
//! particles.

use crate::arena::{Arena, Plain};
use crate::geom::{sqrt, Real};
use crate::graph::{ParticleGraph, NONE};
use crate::status::{Result, Status};

/// What counts as a structure.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StructureOptions {
    /// Fraction of the cells, lowest `|D_i|` first, that are "nearly
    /// rigid" (in `[0, 1]`; `ceil(fraction * cells)` cells are taken).
    pub rigid_fraction: Real,
    /// Fraction for the valence statistics of the least and the most
    /// deforming cells (Kuhn (particle rotations) uses 0.1).
    pub extreme_fraction: Real,
    /// Fraction of the load-bearing particles listed as fastest rotating
    /// (largest `|spin|`).
    pub fastest_fraction: Real,
    /// Median diameter `D50` for cluster sizes; `0` computes the
    /// area-weighted median diameter of the load-bearing particles.
    pub d50: Real,
}

impl Default for StructureOptions {
    fn default() -> Self {
        StructureOptions {
            rigid_fraction: 0.2,
            extreme_fraction: 0.1,
            fastest_fraction: 0.1,
            d50: 0.0,
        }
    }
}

impl StructureOptions {
    pub(crate) fn validate(&self) -> Result<()> {
        let frac = |v: Real| v.is_finite() && (0.0..=1.0).contains(&v);
        if !(frac(self.rigid_fraction)
            && frac(self.extreme_fraction)
            && frac(self.fastest_fraction))
        {
            return Err(Status::InvalidArgument);
        }
        if !self.d50.is_finite() || self.d50 < 0.0 {
            return Err(Status::InvalidArgument);
        }
        Ok(())
    }
}

/// One nearly rigid cluster: nearly rigid cells joined across shared
/// edges.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Cluster {
    /// Number of cells.
    pub cells: u32,
    /// +1 when every cell's material spin `w = (L21 - L12)/2` is positive
    /// (counter-clockwise), -1 when every one is negative, 0 otherwise.
    pub spin_sign: i32,
    /// Total area of its cells.
    pub area: Real,
    /// Size in `D50`: the equivalent diameter `sqrt(4 area / pi)` over
    /// `D50`.
    pub size: Real,
    /// Mean valence of its cells.
    pub mean_valence: Real,
}

// SAFETY: repr(C), fields u32, i32, f64 x3 (no padding: 4 + 4 + 8 + 8 + 8),
// all-zero bytes are a valid value.
unsafe impl Plain for Cluster {}

/// Scalar results of the structure analysis.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StructureStats {
    /// `D50` used for the cluster sizes.
    pub d50: Real,
    /// Number of nearly rigid cells.
    pub rigid_cells: u32,
    /// Number of clusters.
    pub clusters: u32,
    /// Clusters whose cells all spin one way (`spin_sign != 0`).
    pub uniform_clusters: u32,
    /// Particles counted for `spin_match_fraction` (distinct corners of
    /// the cells of uniform clusters, counted once per cluster).
    pub corner_particles: u32,
    /// Fraction of those particles whose spin has their cluster's sign
    /// (0 when none).
    pub spin_match_fraction: Real,
    /// Mean valence of the `extreme_fraction` least deforming cells.
    pub low_valence: Real,
    /// Mean valence of the `extreme_fraction` most deforming cells.
    pub high_valence: Real,
}

/// Views of the structure analysis.
#[derive(Clone, Copy, Debug)]
pub struct Structures<'a> {
    /// Cluster of each cell, or `NONE` when the cell is not nearly rigid.
    pub cell_cluster: &'a [u32],
    /// The clusters, numbered in order of their lowest cell index.
    pub clusters: &'a [Cluster],
    /// Load-bearing particles with the largest `|spin|`, fastest first.
    pub fastest: &'a [u32],
    /// Scalars.
    pub stats: StructureStats,
}

/// Arrays of the structure analysis.
pub(crate) struct ClusterWork<'a> {
    order: &'a mut [u32],
    parent: &'a mut [u32],
    cell_cluster: &'a mut [u32],
    clusters: &'a mut [Cluster],
    particles: &'a mut [u32],
}

impl<'a> ClusterWork<'a> {
    /// None relies on zeros: each array is written (over the cells, the
    /// clusters found or the kept particles) before it is read.
    pub fn carve(a: &mut Arena<'a>, n_p: usize, cap: usize) -> Result<Self> {
        Ok(ClusterWork {
            order: a.take_unzeroed(cap)?,
            // One more than the cells: the group starts of up to `cap`
            // clusters.
            parent: a.take_unzeroed(cap + 1)?,
            cell_cluster: a.take_unzeroed(cap)?,
            clusters: a.take_unzeroed(cap)?,
            particles: a.take_unzeroed(n_p)?,
        })
    }
}

/// The radius below which half of the disks' area `sum r^2` lies (the
/// smallest `r` whose cumulative area, smallest first, reaches half),
/// by weighted quickselect in O(n); `parts` is reordered.
fn weighted_median_radius(parts: &mut [u32], radii: &[Real]) -> Real {
    if parts.is_empty() {
        return 0.0;
    }
    let w = |v: u32| radii[v as usize] * radii[v as usize];
    let key = |a: &u32, b: &u32| {
        radii[*a as usize]
            .total_cmp(&radii[*b as usize])
            .then(a.cmp(b))
    };
    let total: Real = parts.iter().map(|v| w(*v)).sum();
    // Invariant: the answer lies in `s`, and `below` is the area of the
    // disks smaller than everything in `s`.
    let mut s = parts;
    let mut below = 0.0;
    loop {
        if s.len() <= 16 {
            s.sort_unstable_by(key);
            let mut acc = below;
            for v in s.iter() {
                acc += w(*v);
                if acc >= 0.5 * total {
                    return radii[*v as usize];
                }
            }
            return radii[s[s.len() - 1] as usize];
        }
        let mid = s.len() / 2;
        let (lo, pivot, _) = s.select_nth_unstable_by(mid, key);
        let lo_area: Real = lo.iter().map(|v| w(*v)).sum();
        let p = *pivot;
        if below + lo_area >= 0.5 * total {
            s = &mut s[..mid];
        } else if below + lo_area + w(p) >= 0.5 * total {
            return radii[p as usize];
        } else {
            below += lo_area + w(p);
            s = &mut s[mid + 1..];
        }
    }
}

/// `ceil(fraction * n)`, clamped to `n`.
fn count_of(fraction: Real, n: usize) -> usize {
    let k = fraction * n as Real;
    let c = k as usize;
    (if (c as Real) < k { c + 1 } else { c }).min(n)
}

fn find(parent: &mut [u32], mut a: u32) -> u32 {
    while parent[a as usize] != a {
        let up = parent[parent[a as usize] as usize];
        parent[a as usize] = up;
        a = up;
    }
    a
}

/// Per-cell inputs of the structure analysis.
pub(crate) struct CellFields<'s> {
    pub d_norm: &'s [Real],
    pub gradient: &'s [crate::geom::Mat2],
    pub valence: &'s [u32],
    pub spins: &'s [Real],
}

/// Runs the structure analysis.
pub(crate) fn structures<'a>(
    g: &ParticleGraph,
    cells: CellFields,
    opts: &StructureOptions,
    w: ClusterWork<'a>,
    stamp: &mut [u32],
) -> Structures<'a> {
    let nf = g.cells();
    let spin = |f: usize| 0.5 * (cells.gradient[f][(1, 0)] - cells.gradient[f][(0, 1)]);
    let order = &mut w.order[..nf];
    for (k, o) in order.iter_mut().enumerate() {
        *o = k as u32;
    }
    let by_rate = |a: &u32, b: &u32| {
        cells.d_norm[*a as usize]
            .total_cmp(&cells.d_norm[*b as usize])
            .then(a.cmp(b))
    };
    let mut stats = StructureStats::default();
    let n_ext = count_of(opts.extreme_fraction, nf);
    let n_rigid = count_of(opts.rigid_fraction, nf);
    // Only sets are needed (the most deforming `n_ext`, the least deforming
    // `n_ext` and `n_rigid`): nested selections instead of a sort, O(F).
    // The key (rate, index) is a total order, so the sets are unique.
    let m = n_ext.max(n_rigid);
    if m + n_ext <= nf {
        if n_ext > 0 {
            order.select_nth_unstable_by(nf - n_ext, by_rate);
        }
        let low = &mut order[..nf - n_ext];
        if m < low.len() {
            low.select_nth_unstable_by(m, by_rate);
        }
        let k = n_ext.min(n_rigid);
        if k < m {
            low[..m].select_nth_unstable_by(k, by_rate);
        }
    } else {
        order.sort_unstable_by(by_rate);
    }
    if n_ext > 0 {
        let mean_val = |s: &[u32]| {
            s.iter()
                .map(|f| cells.valence[*f as usize] as Real)
                .sum::<Real>()
                / s.len() as Real
        };
        stats.low_valence = mean_val(&order[..n_ext]);
        stats.high_valence = mean_val(&order[nf - n_ext..]);
    }

    // Nearly rigid cells, joined across shared edges (union-find).
    stats.rigid_cells = n_rigid as u32;
    let parent = &mut w.parent[..nf];
    let cc = &mut w.cell_cluster[..nf];
    cc.fill(NONE);
    for (f, p) in parent.iter_mut().enumerate() {
        *p = f as u32;
    }
    for &f in &order[..n_rigid] {
        cc[f as usize] = 0;
    }
    for e in 0..g.edge_contact.len() {
        let (a, b) = (g.halfedge_face[2 * e], g.halfedge_face[2 * e + 1]);
        if (a as usize) < nf && (b as usize) < nf && cc[a as usize] == 0 && cc[b as usize] == 0 {
            let (ra, rb) = (find(parent, a), find(parent, b));
            if ra != rb {
                parent[ra.max(rb) as usize] = ra.min(rb);
            }
        }
    }
    // Number the clusters by their lowest cell; `order` is reused for the
    // cluster id of each root.
    let mut n_cl = 0usize;
    for f in 0..nf {
        if cc[f] == NONE {
            continue;
        }
        let r = find(parent, f as u32) as usize;
        let id = if r == f {
            order[f] = n_cl as u32;
            w.clusters[n_cl] = Cluster {
                spin_sign: 2, // unset
                ..Cluster::default()
            };
            n_cl += 1;
            n_cl - 1
        } else {
            order[r] as usize
        };
        cc[f] = id as u32;
        let c = &mut w.clusters[id];
        c.cells += 1;
        c.area += g.face_area[f];
        c.mean_valence += cells.valence[f] as Real;
        let s = spin(f);
        let sign = if s > 0.0 {
            1
        } else if s < 0.0 {
            -1
        } else {
            0
        };
        c.spin_sign = if c.spin_sign == 2 || c.spin_sign == sign {
            sign
        } else {
            0
        };
    }
    let clusters = &mut w.clusters[..n_cl];
    stats.clusters = n_cl as u32;

    // D50: given, or the area-weighted median diameter of the kept
    // particles.
    let parts = &mut *w.particles;
    let mut n_kept = 0usize;
    for (v, &k) in g.node_kept.iter().enumerate() {
        if k != 0 {
            parts[n_kept] = v as u32;
            n_kept += 1;
        }
    }
    let parts = &mut parts[..n_kept];
    let radii = g.assembly.radii;
    stats.d50 = if opts.d50 > 0.0 {
        opts.d50
    } else {
        2.0 * weighted_median_radius(parts, radii)
    };
    for c in clusters.iter_mut() {
        c.mean_valence /= c.cells as Real;
        c.size = sqrt(4.0 * c.area / core::f64::consts::PI) / stats.d50;
    }
    stats.uniform_clusters = clusters.iter().filter(|c| c.spin_sign != 0).count() as u32;

    // Spin sign of the distinct corner particles of each uniform cluster:
    // cells grouped by cluster, in cell order within each (`order` reused),
    // `stamp` = cluster + 1.
    // A counting sort by cluster, stable in the cell index; `parent`, free
    // after the numbering, holds the running start of each group.
    let start = &mut w.parent[..n_cl + 1];
    start.fill(0);
    for &c in cc.iter() {
        if c != NONE {
            start[c as usize + 1] += 1;
        }
    }
    for k in 1..start.len() {
        start[k] += start[k - 1];
    }
    let n_r = start[n_cl] as usize;
    for (f, &c) in cc.iter().enumerate() {
        if c != NONE {
            let s = &mut start[c as usize];
            order[*s as usize] = f as u32;
            *s += 1;
        }
    }
    let grouped = &order[..n_r];
    stamp.fill(0);
    let (mut seen, mut matched) = (0u32, 0u32);
    for &f in grouped.iter() {
        let id = cc[f as usize];
        let sign = clusters[id as usize].spin_sign;
        if sign == 0 {
            continue;
        }
        for k in g.face_range(f as usize) {
            let v = g.face_nodes[k] as usize;
            if stamp[v] == id + 1 {
                continue;
            }
            stamp[v] = id + 1;
            seen += 1;
            let s = cells.spins[v];
            if (sign > 0 && s > 0.0) || (sign < 0 && s < 0.0) {
                matched += 1;
            }
        }
    }
    stats.corner_particles = seen;
    stats.spin_match_fraction = if seen > 0 {
        matched as Real / seen as Real
    } else {
        0.0
    };

    // Fastest rotating particles.
    let spins = cells.spins;
    let faster = |a: &u32, b: &u32| {
        spins[*b as usize]
            .abs()
            .total_cmp(&spins[*a as usize].abs())
            .then(a.cmp(b))
    };
    let n_fast = count_of(opts.fastest_fraction, n_kept);
    // Select the fastest, then order only them.
    if n_fast < parts.len() {
        parts.select_nth_unstable_by(n_fast, faster);
    }
    parts[..n_fast].sort_unstable_by(faster);
    Structures {
        cell_cluster: cc,
        clusters,
        fastest: &parts[..n_fast],
        stats,
    }
}

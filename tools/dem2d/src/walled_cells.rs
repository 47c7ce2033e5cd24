//! The void cells of a walled specimen along its shearing (Li et al.,
//! "Void cell statistics", "Void cell based fabric quantification" and
//! "Discussion on strain heterogeneity"; Kuhn and Bagi for the contact
//! kinematics).
//!
//! The shearing is cut into **windows** of a fixed deviatoric strain (the
//! paper's 0.5 %). At the start of each window the specimen is captured
//! ([`Frame`]); at its end the cells of the start are built (closed by the
//! walls), and the particles' displacements and rotations over the window
//! are their motion. One analysis then gives the start state's structure
//! (statistics, cell fabrics, void vectors) and the window's kinematics
//! (each cell's displacement gradient, the contacts' rolling and sliding),
//! which is what the paper does: "take the configuration when the void cell
//! system is constructed as the reference undeformed configuration".
//!
//! Sign: the paper's strain is compression positive, `e = -grad u`; the
//! kernel's gradient is `L = grad u`, so every `e` here is `-L`. The cell
//! gradient is the vertex form (Bagi 1996, Kuhn 1999): its area-weighted
//! mean over the cells equals the walls' displacement gradient exactly,
//! because the cells tile the polygon and the wall nodes move with the
//! walls (eq. 24 holds to round-off).

use crate::snapshot::Workspace;
use dem2d::fabric::{
    shape_index, void_cell_fabric, walled_statistics, walled_valences, walled_void_vectors,
    CellFabric, VoidVectorFabric, WalledStatistics,
};
use dem2d::geom::{perp, Mat2, Real, Vec2};
use dem2d::graph::walled::{self, BoundaryMotion, ClosureReport, NodeKind, SpecimenData};
use dem2d::scene::Scene;

fn err(what: &str) -> impl Fn(dem2d::Status) -> String + '_ {
    move |e| format!("{what}: {}", e.as_str())
}

/// A captured state of the specimen: what the cells and the motion of a
/// window need.
pub struct Frame {
    /// Deviatoric strain of the state.
    pub eps_q: Real,
    /// Disks, contacts with forces, wall contacts and the polygon.
    pub data: SpecimenData,
    /// Each disk's identifier (the scene may reorder its disks).
    pub ids: Vec<u32>,
    /// Each disk's rotation angle (rad).
    pub angles: Vec<Real>,
    /// Stress-force-fabric errors of eqs. 2 and 7 against the contact
    /// stress, over `p` (NaN when the decomposition is refused).
    pub sff_error: (Real, Real),
}

impl Frame {
    /// The state of `scene` at deviatoric strain `eps_q`; `area` is the
    /// polygon's area (for the stress-force-fabric's volume).
    pub fn capture(scene: &Scene, eps_q: Real, area: Real) -> Result<Frame, String> {
        let data = SpecimenData::from_scene(scene).map_err(err("void cells"))?;
        let vol = area * scene.params().thickness;
        let sff_error = match dem2d::fabric::stress_force_fabric(&scene.contacts(), vol) {
            Ok(d) => {
                let s = d.stress;
                let p = -0.5 * s.trace();
                (
                    (d.stress_eq2() - s).norm() / p,
                    (d.stress_eq7() - s).norm() / p,
                )
            }
            Err(_) => (Real::NAN, Real::NAN),
        };
        Ok(Frame {
            eps_q,
            data,
            ids: scene.ids().to_vec(),
            angles: scene.angles().to_vec(),
            sff_error,
        })
    }
}

/// Area fractions and means of the four components of the cells' strain
/// over a window (Li et al., Figs. 18 and 19), component `(i, j)` of each
/// matrix for `e_ij`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StrainSplit {
    /// Area-weighted mean strain of the cells, `sum A e / sum A`.
    pub mean: Mat2,
    /// The walls' strain over the window, `-(F_end F_start^-1 - I)`.
    pub walls: Mat2,
    /// Area fraction of the cells where the component is positive.
    pub positive_fraction: Mat2,
    /// Area-weighted mean of the component over the cells where it is
    /// positive (0 where there are none).
    pub positive_mean: Mat2,
    /// The same over the cells where it is negative (a negative number).
    pub negative_mean: Mat2,
}

/// Rolling and sliding at the load-bearing disk-disk contacts over a
/// window (Kuhn and Bagi, "Contact rolling and deformation in granular
/// media"), and the counter-rotating neighbours.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactMotion {
    /// Load-bearing disk-disk contacts at the window's start.
    pub contacts: usize,
    /// Mean `|sliding|`: the relative tangential displacement of the two
    /// material points at the contact (length).
    pub mean_sliding: Real,
    /// Mean `|rolling|`: the mean distance the contact point travels on
    /// the two surfaces, `(r_i dth_i - r_j dth_j - (r_i - r_j) dbeta) / 2`
    /// with `dbeta` the turn of the branch (length).
    pub mean_rolling: Real,
    /// Of the contacts, the fraction whose disks turned in opposite senses
    /// (the roller-bearing pairs).
    pub counter_rotating: Real,
}

/// The structure of one state (the start of a window) and, when the
/// window's end is given, its kinematics.
#[derive(Clone, Copy, Debug)]
pub struct CellSample {
    /// Deviatoric strain at the start of the window.
    pub eps_q: Real,
    /// Deviatoric strain at its end (= `eps_q` without a window).
    pub eps_q_end: Real,
    /// Void-ratio identities, coordinations (eqs. 11-15).
    pub stats: WalledStatistics,
    /// What the closure kept and peeled.
    pub closure: ClosureReport,
    /// Solid area of the disks the cells are built on (rattlers and
    /// floating disks left out).
    pub kept_solid_area: Real,
    /// Void-cell fabrics `F^s` (`d^F`) and orientations (`d^s`), eqs. 9-10.
    pub fabric: CellFabric,
    /// Void-vector fabric: `d^v`, `B^v`, `v0` (eqs. 21-23).
    pub voids: VoidVectorFabric,
    /// Stress-force-fabric errors of eqs. 2 and 7, over `p`.
    pub sff_error: (Real, Real),
    /// The window's strain split (None without a window).
    pub strain: Option<StrainSplit>,
    /// The window's contact kinematics (None without a window).
    pub contact_motion: Option<ContactMotion>,
}

impl CellSample {
    /// `omega^p` with the rattlers: wall contacts once, over every disk.
    pub fn coordination_all(&self) -> Real {
        self.stats.particle_coordination()
    }

    /// `omega^p` without the rattlers: over the disks the cells are built
    /// on.
    pub fn coordination_kept(&self) -> Real {
        (2 * self.stats.contacts + self.stats.wall_contacts) as Real
            / (self.closure.disks as Real).max(1.0)
    }

    /// `mean A^v / mean A^p` with every disk in `mean A^p`.
    pub fn area_ratio_all(&self) -> Real {
        self.stats.mean_cell_area() / self.stats.mean_particle_area()
    }

    /// `mean A^v / mean A^p` with the kept disks only.
    pub fn area_ratio_kept(&self) -> Real {
        self.stats.mean_cell_area() / (self.kept_solid_area / self.closure.disks as Real)
    }
}

/// Every cell of one analysis, for the maps and distributions.
#[derive(Clone, Debug, Default)]
pub struct CellDetail {
    /// Deviatoric strain of the state the cells belong to.
    pub eps_q: Real,
    /// Each cell's corners, counter-clockwise.
    pub polygons: Vec<Vec<Vec2>>,
    /// Areas `A^v`.
    pub area: Vec<Real>,
    /// `pi sqrt(det Z)`, the area of the cell's equivalent ellipse (Fig. 7).
    pub ellipse_area: Vec<Real>,
    /// Shape index `Delta^v` (Fig. 8).
    pub shape: Vec<Real>,
    /// Contact valence (Fig. 13).
    pub valence: Vec<u32>,
    /// Strain `e = -L` over the window (empty without one).
    pub strain: Vec<Mat2>,
    /// The walls' strain over the window (zero without one).
    pub walls: Mat2,
    /// Disk centres and radii, for drawing.
    pub disks: Vec<(Vec2, Real)>,
    /// Load-bearing contacts whose disks turned in opposite senses over
    /// the window, both faster than 80 % of the disks (centre pairs), for
    /// the roller-bearing map.
    pub counter_rotating: Vec<(Vec2, Vec2)>,
    /// The polygon.
    pub polygon: Vec<Vec2>,
}

/// The displacements and rotations of `start`'s disks to `end`, matched by
/// identifier.
fn motion_between(start: &Frame, end: &Frame) -> Result<(Vec<Vec2>, Vec<Real>), String> {
    let n = start.ids.len();
    if end.ids.len() != n || end.data.vertices.len() != start.data.vertices.len() {
        return Err("void cells: the window's end has other disks or walls".into());
    }
    let mut at = vec![usize::MAX; n];
    for (k, &id) in end.ids.iter().enumerate() {
        let slot = at
            .get_mut(id as usize)
            .ok_or("void cells: a disk identifier beyond the count")?;
        *slot = k;
    }
    let mut u = Vec::with_capacity(n);
    let mut w = Vec::with_capacity(n);
    for (i, &id) in start.ids.iter().enumerate() {
        let k = at[id as usize];
        if k == usize::MAX {
            return Err("void cells: a disk is missing at the window's end".into());
        }
        u.push(end.data.positions[k] - start.data.positions[i]);
        w.push(end.angles[k] - start.angles[i]);
    }
    Ok((u, w))
}

/// The displacement gradient `F_end F_start^-1 - I` of the polygon over
/// the window, from three of its vertices (exact for a homogeneously
/// driven polygon).
fn polygon_gradient(start: &[Vec2], end: &[Vec2]) -> Mat2 {
    let a = Mat2::from_columns(&[start[1] - start[0], start[2] - start[0]]);
    let b = Mat2::from_columns(&[end[1] - end[0], end[2] - end[0]]);
    match a.try_inverse() {
        Some(ai) => b * ai - Mat2::identity(),
        None => Mat2::zeros(),
    }
}

/// Area fractions and means of `strain` weighted by `area`.
fn split(area: &[Real], strain: &[Mat2], walls: Mat2) -> StrainSplit {
    let total: Real = area.iter().sum();
    let mut s = StrainSplit {
        walls,
        ..StrainSplit::default()
    };
    for i in 0..2 {
        for j in 0..2 {
            let (mut pa, mut pm, mut na, mut nm, mut m) = (0.0, 0.0, 0.0, 0.0, 0.0);
            for (&a, e) in area.iter().zip(strain) {
                let v = e[(i, j)];
                m += a * v;
                if v > 0.0 {
                    pa += a;
                    pm += a * v;
                } else if v < 0.0 {
                    na += a;
                    nm += a * v;
                }
            }
            s.mean[(i, j)] = m / total;
            s.positive_fraction[(i, j)] = pa / total;
            s.positive_mean[(i, j)] = if pa > 0.0 { pm / pa } else { 0.0 };
            s.negative_mean[(i, j)] = if na > 0.0 { nm / na } else { 0.0 };
        }
    }
    s
}

/// Rolling and sliding of the load-bearing disk-disk contacts of `start`
/// under displacements `u` and rotations `w`; also the centre pairs of the
/// counter-rotating ones.
fn contact_motion(
    start: &Frame,
    threshold: Real,
    u: &[Vec2],
    w: &[Real],
) -> (ContactMotion, Vec<(Vec2, Vec2)>) {
    let d = &start.data;
    let (mut n, mut slide, mut roll, mut counter) = (0usize, 0.0, 0.0, 0usize);
    let mut pairs = Vec::new();
    // The map keeps the counter-rotating pairs whose two disks both turn
    // faster than four in five disks: the roller bearings of the rotation
    // chains, not every gear-like pair.
    let mut speed: Vec<Real> = w.iter().map(|x| x.abs()).collect();
    speed.sort_by(|a, b| a.total_cmp(b));
    let fast = speed
        .get((0.8 * speed.len() as Real) as usize)
        .copied()
        .unwrap_or(0.0);
    for (p, &f) in d.pairs.iter().zip(&d.forces) {
        if f <= threshold {
            continue;
        }
        let (i, j) = (p[0] as usize, p[1] as usize);
        let branch = d.positions[j] - d.positions[i];
        let len = branch.norm();
        if len <= 0.0 {
            continue;
        }
        let t = perp(branch / len);
        let du = u[j] - u[i];
        let (ri, rj) = (d.radii[i], d.radii[j]);
        let dbeta = t.dot(&du) / len;
        slide += (t.dot(&du) - ri * w[i] - rj * w[j]).abs();
        roll += (0.5 * (ri * w[i] - rj * w[j] - (ri - rj) * dbeta)).abs();
        if w[i] * w[j] < 0.0 {
            counter += 1;
            if w[i].abs().min(w[j].abs()) > fast {
                pairs.push((d.positions[i], d.positions[j]));
            }
        }
        n += 1;
    }
    let k = (n as Real).max(1.0);
    (
        ContactMotion {
            contacts: n,
            mean_sliding: slide / k,
            mean_rolling: roll / k,
            counter_rotating: counter as Real / k,
        },
        pairs,
    )
}

/// The cells of `start` (closed by the walls), with the motion to `end`
/// when given: the sample, and every cell when `detail`.
pub fn analyse(
    start: &Frame,
    end: Option<&Frame>,
    detail: bool,
) -> Result<(CellSample, Option<CellDetail>), String> {
    let spec = start.data.specimen();
    let n_p = spec.positions.len();
    let mut ws = Workspace::new(walled::workspace_size(
        n_p,
        spec.pairs.len(),
        spec.wall_pairs.len(),
        spec.vertices.len(),
    ));
    let c = walled::close(&spec, 0.0, ws.bytes()).map_err(err("void cells"))?;
    let (u, w) = match end {
        Some(e) => motion_between(start, e)?,
        None => (vec![Vec2::zeros(); n_p], vec![0.0; n_p]),
    };
    let nv = spec.vertices.len();
    let vertex_motion: Vec<Vec2> = match end {
        Some(e) => (0..nv)
            .map(|k| e.data.vertices[k] - start.data.vertices[k])
            .collect(),
        None => vec![Vec2::zeros(); nv],
    };
    let ends: Vec<[Vec2; 2]> = (0..nv)
        .map(|k| [vertex_motion[k], vertex_motion[(k + 1) % nv]])
        .collect();
    let mut node_u = vec![Vec2::zeros(); c.nodes()];
    let mut node_w = vec![0.0; c.nodes()];
    c.motion(
        &u,
        &w,
        &BoundaryMotion::Ends(&ends),
        &mut node_u,
        &mut node_w,
    )
    .map_err(err("void cells"))?;
    let mut wa = Workspace::new(dem2d::voidcell::workspace_size(c.nodes(), c.pairs.len()));
    let opts = dem2d::voidcell::Options {
        force_threshold: c.force_threshold,
        ..dem2d::voidcell::Options::default()
    };
    let m = dem2d::voidcell::Motion {
        motion: &node_u,
        spins: &node_w,
        cell_gradient: Mat2::zeros(),
    };
    let cells = dem2d::voidcell::analyse(&c.assembly(), &m, &opts, wa.bytes())
        .map_err(err("void cells"))?;
    let stats = walled_statistics(&cells, &c).map_err(err("void cell statistics"))?;
    let fabric = void_cell_fabric(&cells).map_err(err("void cell fabric"))?;
    let voids = walled_void_vectors(&cells, &c).map_err(err("void vectors"))?;
    let g = &cells.graph;
    let kept_solid_area = (0..n_p)
        .filter(|&v| g.node_kept[v] != 0 && c.node(v) == NodeKind::Particle)
        .map(|v| core::f64::consts::PI * spec.radii[v] * spec.radii[v])
        .sum();
    // The kinematics exist only with a window's end.
    let strain: Vec<Mat2> = match end {
        Some(_) => cells.gradient.iter().map(|l| -l).collect(),
        None => Vec::new(),
    };
    let walls = match end {
        Some(e) => -polygon_gradient(&start.data.vertices, &e.data.vertices),
        None => Mat2::zeros(),
    };
    let kinematics = end.map(|_| contact_motion(start, c.force_threshold, &u, &w));
    let sample = CellSample {
        eps_q: start.eps_q,
        eps_q_end: end.map(|e| e.eps_q).unwrap_or(start.eps_q),
        stats,
        closure: c.report,
        kept_solid_area,
        fabric,
        voids,
        sff_error: start.sff_error,
        strain: end.map(|_| split(cells.area, &strain, walls)),
        contact_motion: kinematics.as_ref().map(|k| k.0),
    };
    if !detail {
        return Ok((sample, None));
    }
    let mut valence = vec![0u32; g.cells()];
    walled_valences(&cells, &c, &mut valence).map_err(err("void cell valences"))?;
    let mut d = CellDetail {
        eps_q: start.eps_q,
        valence,
        area: cells.area.to_vec(),
        walls,
        polygon: spec.vertices.to_vec(),
        disks: spec
            .positions
            .iter()
            .zip(spec.radii)
            .map(|(x, r)| (*x, *r))
            .collect(),
        counter_rotating: kinematics.map(|k| k.1).unwrap_or_default(),
        strain,
        ..CellDetail::default()
    };
    for f in 0..g.cells() {
        let r = g.face_range(f);
        d.polygons
            .push(r.map(|k| c.positions[g.face_nodes[k] as usize]).collect());
        let z = cells.z(f);
        d.shape.push(shape_index(&z));
        d.ellipse_area
            .push(core::f64::consts::PI * z.determinant().max(0.0).sqrt());
    }
    Ok((sample, Some(d)))
}

/// Density of `values` over `bins` equal bins on `[lo, hi]`: the bin
/// centres and `weight / (total weight x width)`, each value weighted by
/// `weights` (1 without; the area-fraction density `W` of eq. 24 when the
/// weights are the cell areas). Values outside are left out of the bins
/// but counted in the total.
pub fn weighted_density(
    values: &[Real],
    weights: Option<&[Real]>,
    lo: Real,
    hi: Real,
    bins: usize,
) -> Vec<(Real, Real)> {
    let width = (hi - lo) / bins as Real;
    let mut h = vec![0.0; bins];
    let mut total = 0.0;
    for (k, &v) in values.iter().enumerate() {
        let wt = weights.map(|w| w[k]).unwrap_or(1.0);
        total += wt;
        if v >= lo && v < hi {
            h[(((v - lo) / width) as usize).min(bins - 1)] += wt;
        }
    }
    h.iter()
        .enumerate()
        .map(|(b, &c)| (lo + (b as Real + 0.5) * width, c / (total * width)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::walled_file::WalledFile;

    struct Silent;
    impl crate::experiment::Observer for Silent {
        fn phase(&mut self, _: &str, _: u64) {}
        fn tick(&mut self, _: u64, _: &str) {}
        fn finish(&mut self, _: &str) {}
    }

    /// A consolidated specimen of about 90 disks (as the command's tiny
    /// test scene).
    fn specimen() -> (Frame, Real) {
        let wf: WalledFile = toml::from_str(
            "kind = \"walled\"\nseed = 4\n[specimen]\narea = 4e-6\n[shearing]\nincrement = 5e-4\nfinal_strain = 0.01\n",
        )
        .unwrap();
        let l = crate::walled::prepare(&wf, &mut Silent).unwrap();
        let area = l.run.specimen.area(&l.scene);
        (Frame::capture(&l.scene, 0.0, area).unwrap(), area)
    }

    /// `start` moved by the displacement gradient `g` about the origin,
    /// each disk turned by `turn`.
    fn moved(start: &Frame, g: Mat2, turn: Real) -> Frame {
        let mut d = start.data.clone();
        for x in d.positions.iter_mut().chain(d.vertices.iter_mut()) {
            *x += g * *x;
        }
        Frame {
            eps_q: start.eps_q + 0.005,
            data: d,
            ids: start.ids.clone(),
            angles: start.angles.iter().map(|a| a + turn).collect(),
            sff_error: start.sff_error,
        }
    }

    #[test]
    fn an_affine_motion_gives_every_cell_the_walls_strain() {
        let (start, _) = specimen();
        let g = Mat2::new(1.2e-3, 4e-4, -2.5e-4, -3e-3);
        let end = moved(&start, g, 0.0);
        let (s, d) = analyse(&start, Some(&end), true).unwrap();
        let d = d.unwrap();
        // Positions near 1e-3 m moved by about 3e-6 m: the displacements
        // carry about 1e-16 m of rounding, a cell gradient about 1e-16 /
        // 1e-4 m = 1e-12.
        for e in &d.strain {
            assert!((e + g).abs().max() < 1e-9, "cell strain {e} against {}", -g);
        }
        let split = s.strain.unwrap();
        assert!((split.walls + g).abs().max() < 1e-12);
        assert!((split.mean - split.walls).abs().max() < 1e-12);
        // Every cell has e22 > 0 and e11 < 0.
        assert_eq!(split.positive_fraction[(1, 1)], 1.0);
        assert_eq!(split.positive_fraction[(0, 0)], 0.0);
        assert!((split.positive_mean[(1, 1)] + g[(1, 1)]).abs() < 1e-9);
    }

    #[test]
    fn a_rigid_turn_neither_rolls_nor_slides_beyond_the_overlaps() {
        let (start, _) = specimen();
        let a = 1e-3;
        // The linear field of a turn by `a`, every disk turned by `a`.
        let g = Mat2::new(0.0, -a, a, 0.0);
        let end = moved(&start, g, a);
        let (s, _) = analyse(&start, Some(&end), false).unwrap();
        let m = s.contact_motion.unwrap();
        assert!(m.contacts > 50);
        // Rolling: (r_i a - r_j a - (r_i - r_j) a) / 2 = 0 up to rounding.
        assert!(m.mean_rolling < 1e-15, "rolling {}", m.mean_rolling);
        // Sliding: a |branch| - a (r_i + r_j) = -a overlap; the overlaps
        // of a specimen at 1 MPa with kn = 1e5 N/m are below 1 % of a
        // radius.
        let r_max = start.data.radii.iter().fold(0.0, |m: Real, r| m.max(*r));
        assert!(
            m.mean_sliding < a * 0.01 * r_max,
            "sliding {}",
            m.mean_sliding
        );
        // All disks turn the same way: no counter-rotating pairs.
        assert_eq!(m.counter_rotating, 0.0);
        // The strain of a turn is its skew part only.
        let e = s.strain.unwrap().mean;
        assert!((e[(0, 0)]).abs() < 1e-12 && (e[(1, 1)]).abs() < 1e-12);
    }

    #[test]
    fn the_density_integrates_to_the_fraction_inside_its_range() {
        let v = [0.05, 0.15, 0.15, 0.95, 1.5];
        let w = [1.0, 2.0, 1.0, 1.0, 5.0];
        let d = weighted_density(&v, Some(&w), 0.0, 1.0, 10);
        let width = 0.1;
        let total: Real = d.iter().map(|p| p.1 * width).sum();
        assert!((total - 0.5).abs() < 1e-12);
        assert!((d[1].1 - 3.0 / (10.0 * width)).abs() < 1e-12);
        assert!((d[1].0 - 0.15).abs() < 1e-12);
    }
}

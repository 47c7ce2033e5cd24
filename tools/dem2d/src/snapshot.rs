//! A snapshot: the state at a chosen strain, the motion to a later state
//! (position differences, as in Kuhn (particle rotations)) and the void-cell analysis of it.

use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::scene::Scene;
use dem2d::voidcell::{self, Motion, Options, SlipSense, StructureOptions};

/// A scene's state in particle-id order.
#[derive(Clone, Debug)]
pub struct State {
    /// Vertical strain of the state.
    pub strain: Real,
    /// Cell matrix.
    pub h: Mat2,
    /// Lower corner of the cell (zero for a scene; a dump's box corner).
    pub origin: Vec2,
    /// Periodic cell (else an open domain).
    pub periodic: bool,
    /// The id written for each particle (a scene's particle ids; a dump's
    /// atom ids).
    pub ids: Vec<u64>,
    /// Positions (wrapped into the cell `origin + h [0, 1)^2`).
    pub x: Vec<Vec2>,
    /// Radii.
    pub r: Vec<Real>,
    /// Rotation angles.
    pub angle: Vec<Real>,
    /// Velocities (fluctuating part), zero when `velocities` is false.
    pub v: Vec<Vec2>,
    /// Whether `v` and `omega` were known (a scene's are; a dump's only
    /// when it has the columns).
    pub velocities: bool,
    /// Spins.
    pub omega: Vec<Real>,
    /// Contacts with a normal force: ids, image shift, `[fn, ft]`.
    pub contacts: Vec<([u32; 2], [i32; 2], [Real; 2])>,
    /// A contact bears load when its normal force exceeds this.
    pub min_force: Real,
}

impl State {
    /// Captures `scene` at vertical strain `strain`.
    pub fn capture(scene: &Scene, strain: Real) -> State {
        let n = scene.len();
        let ids = scene.ids();
        let mut s = State {
            strain,
            h: scene.cell().h,
            origin: scene.cell().origin,
            periodic: scene.cell().periodic,
            ids: (0..n as u64).collect(),
            x: vec![Vec2::zeros(); n],
            r: vec![0.0; n],
            angle: vec![0.0; n],
            v: vec![Vec2::zeros(); n],
            velocities: true,
            omega: vec![0.0; n],
            contacts: Vec::new(),
            min_force: 0.0,
        };
        for (k, &id) in ids.iter().enumerate() {
            let i = id as usize;
            s.x[i] = scene.positions()[k];
            s.r[i] = scene.radii()[k];
            s.angle[i] = scene.angles()[k];
            s.v[i] = scene.velocities()[k];
            s.omega[i] = scene.spins()[k];
        }
        let (pairs, shifts) = scene.pairs();
        for ((p, sh), f) in pairs.iter().zip(shifts).zip(scene.pair_forces()) {
            if f[0] > 0.0 {
                let (a, b) = (ids[p[0] as usize], ids[p[1] as usize]);
                s.contacts.push(([a, b], *sh, *f));
            }
        }
        s
    }
}

/// One void cell's results.
#[derive(Clone, Debug)]
pub struct CellRow {
    /// Corner positions, unwrapped around the first corner.
    pub polygon: Vec<Vec2>,
    /// Corner particles (indices into the state) with their image shifts:
    /// corner `k` sits at `x[i] + h n`.
    pub corners: Vec<(u32, [i32; 2])>,
    /// Area.
    pub area: Real,
    /// Centroid (wrapped into the cell).
    pub centroid: Vec2,
    /// Valence (half-edges walked).
    pub valence: u32,
    /// Displacement gradient over the interval.
    pub l: Mat2,
    /// `|D_i| / |D|`.
    pub d_ratio: Real,
    /// Slip filter for `beta+` and `beta-`.
    pub slip: [Real; 2],
    /// Material rotation `(L21 - L12) / 2` over the interval.
    pub material_rotation: Real,
    /// Mean rotation of the corner particles over the interval.
    pub corner_rotation: Real,
    /// Nearly rigid cluster id, or -1.
    pub cluster: i64,
}

/// A snapshot's analysis.
#[derive(Clone, Debug)]
pub struct Analysis {
    /// The state at the start.
    pub start: State,
    /// The motion is the velocity field of `start` (rates), not the
    /// displacements to a later state.
    pub velocities: bool,
    /// Vertical strain at the end of the interval.
    pub end_strain: Real,
    /// Displacements of the particles over the interval (id order).
    pub displacement: Vec<Vec2>,
    /// Rotation increments of the particles over the interval.
    pub rotation: Vec<Real>,
    /// Whether each particle is in the load-bearing graph.
    pub load_bearing: Vec<bool>,
    /// Whether each particle is among the most rapidly rotating.
    pub fastest: Vec<bool>,
    /// The cells.
    pub cells: Vec<CellRow>,
    /// Whether a motion was analysed: without one (a single frame without
    /// velocities) only the structure is meaningful (geometry, graph,
    /// fabric), and the gradients, rotations and clusters are zero.
    pub motion: bool,
    /// Whether the particle rotations over the interval are known.
    pub rotations: bool,
    /// Whether the mean deformation is distinguishable from rounding, so
    /// that `D_ratio` and the slip filters (ratios to it) are defined.
    pub deformation: bool,
    /// What was left out and why, for the summary.
    pub notes: Vec<String>,
    /// The gradient of the periodic cell that the motion was analysed with.
    pub cell_gradient: Mat2,
    /// Mean displacement gradient `F - I` of the cell.
    pub mean_gradient: Mat2,
    /// Graph counts: nodes, edges, cells, rattlers.
    pub counts: [u32; 4],
    /// Named scalars of the structure analysis (Kuhn (particle rotations)).
    pub structures: Vec<(String, Real)>,
    /// Named fabric values (Li et al.), see `crate::fabric`.
    pub fabric: Vec<(String, Real)>,
}

/// Analyses the motion from `a` to `b`: geometry and contacts of `a`,
/// displacements `b - a` unwrapped to the affine image nearest to each
/// particle, rotation increments as spins.
pub fn analyse(
    a: &State,
    b: &State,
    beta_deg: Real,
    rigid: Real,
    fast: Real,
) -> Result<Analysis, String> {
    let (disp, rot, gradient) = displacements(a, b)?;
    analyse_motion(a, disp, rot, gradient, b.strain, beta_deg, rigid, fast)
}

/// The displacements from `a` to `b` (positions relative to the cell
/// origin, same particles in the same order), each unwrapped to the affine
/// image nearest to it, the rotation increments, and the cell's
/// displacement gradient `F - I`.
pub fn displacements(a: &State, b: &State) -> Result<(Vec<Vec2>, Vec<Real>, Mat2), String> {
    let f = b.h * a.h.try_inverse().ok_or("degenerate cell")?;
    let hinv = b.h.try_inverse().ok_or("degenerate cell")?;
    let disp: Vec<Vec2> =
        a.x.iter()
            .zip(&b.x)
            .map(|(x0, x1)| {
                let mut d = x1 - f * x0;
                let s = hinv * d;
                d -= b.h * Vec2::new(s.x.round(), s.y.round());
                d + (f - Mat2::identity()) * x0
            })
            .collect();
    let rot: Vec<Real> = a.angle.iter().zip(&b.angle).map(|(p, q)| q - p).collect();
    Ok((disp, rot, f - Mat2::identity()))
}

/// Analyses a given motion of state `a` (displacements or velocities,
/// rotations or spins, and the cell's gradient).
#[allow(clippy::too_many_arguments)]
pub fn analyse_motion(
    a: &State,
    disp: Vec<Vec2>,
    rot: Vec<Real>,
    cell_gradient: Mat2,
    end_strain: Real,
    beta_deg: Real,
    rigid: Real,
    fast: Real,
) -> Result<Analysis, String> {
    analyse_with(
        a,
        Some((disp, rot, cell_gradient)),
        end_strain,
        beta_deg,
        rigid,
        fast,
    )
}

/// The structure of state `a` alone (graph, cells, fabric), without a
/// motion: the motion-dependent fields are zero and flagged as absent.
pub fn analyse_structure(a: &State) -> Result<Analysis, String> {
    let mut an = analyse_with(a, None, a.strain, 0.0, 0.1, 0.1)?;
    an.notes.push(
        "no motion (a single frame without vx vy columns): the structure only (graph, cells, \
         fabric); gradients, D_ratio, slip filters, rotations, clusters and their maps need \
         two frames or dumped velocities"
            .into(),
    );
    Ok(an)
}

/// What a failure of the void-cell analysis means for the user.
pub fn explain(e: dem2d::status::Status) -> String {
    use dem2d::status::Status as S;
    match e {
        S::EmptyGraph => "no load-bearing network (EmptyGraph): once the disks with fewer than \
             two contacts are removed, repeatedly, nothing is left, or on a periodic box the \
             network does not wrap around in both directions. This is a gas or a loose \
             packing, not a jammed one. The contacts are the overlapping disk pairs (or those \
             of --contacts) whose force exceeds --min-force (default 0): check that the radius \
             (or diameter) column is the contact radius, lower --min-force, or analyse a frame \
             of the packing under load"
            .into(),
        S::NonPlanarGraph => "branch vectors cross (NonPlanarGraph): overlaps this large \
             (a disk overlapping beyond its neighbours) do not make a planar contact network; \
             check the radius (or diameter) column"
            .into(),
        S::DegenerateCell => "the box has zero or negative area (DegenerateCell)".into(),
        S::ZeroAreaCell => "a void cell of zero area (ZeroAreaCell): coincident or \
             collinear disk centres"
            .into(),
        other => format!("{} ({other:?})", other.as_str()),
    }
}

/// The analysis of `a` with `motion` (displacements or velocities, spins
/// or rotations, the cell's gradient) or without one.
fn analyse_with(
    a: &State,
    motion: Option<(Vec<Vec2>, Vec<Real>, Mat2)>,
    end_strain: Real,
    beta_deg: Real,
    rigid: Real,
    fast: Real,
) -> Result<Analysis, String> {
    let n = a.x.len();
    let moving = motion.is_some();
    let (disp, rot, cell_gradient) =
        motion.unwrap_or_else(|| (vec![Vec2::zeros(); n], vec![0.0; n], Mat2::zeros()));
    let pairs: Vec<[u32; 2]> = a.contacts.iter().map(|c| c.0).collect();
    let shifts: Vec<[i32; 2]> = a.contacts.iter().map(|c| c.1).collect();
    let forces: Vec<Real> = a.contacts.iter().map(|c| c.2[0]).collect();
    let force_pairs: Vec<[Real; 2]> = a.contacts.iter().map(|c| c.2).collect();
    let domain = if a.periodic {
        Domain::Periodic(a.h)
    } else {
        Domain::Open
    };
    let asm = Assembly {
        positions: &a.x,
        radii: &a.r,
        pairs: &pairs,
        shifts: &shifts,
        forces: &forces,
        domain,
    };
    let motion = Motion {
        motion: &disp,
        spins: &rot,
        cell_gradient,
    };
    let opts = Options {
        structures: StructureOptions {
            rigid_fraction: rigid,
            fastest_fraction: fast,
            ..StructureOptions::default()
        },
        force_threshold: a.min_force,
        ..Options::default()
    };
    let mut ws = Workspace::try_new(voidcell::workspace_size(n, pairs.len()))?;
    let vc = voidcell::analyse(&asm, &motion, &opts, ws.bytes())
        .map_err(|e| format!("void-cell analysis: {}", explain(e)))?;
    let nc = vc.graph.cells();
    let mut notes = Vec::new();
    // The mean deformation against the rounding of the motion it comes
    // from: a rigid motion, or velocities without their affine part, give
    // a mean D of rounding size and ratios to it of 1e16.
    let mean = disp.iter().sum::<Vec2>() / (n.max(1) as Real);
    let spread = disp.iter().map(|u| (u - mean).norm()).fold(0.0, Real::max);
    let size = vc.means.area.abs().sqrt().max(Real::MIN_POSITIVE);
    let scale = spread / size + cell_gradient.norm();
    let deformation = moving && vc.means.d_norm > 1e-9 * scale && vc.means.d_norm.is_finite();
    if moving && !deformation {
        notes.push(format!(
            "the mean deformation |D| = {:.3e} is rounding against the motion's scale {scale:.3e} \
             (a rigid motion, or velocities without the affine part of the box's deformation): \
             D_ratio, the slip filters and their maps are left out",
            vc.means.d_norm
        ));
    }
    let beta = beta_deg.to_radians();
    let mut plus = vec![0.0; nc];
    let mut minus = vec![0.0; nc];
    let mut ratio = vec![0.0; nc];
    if deformation {
        voidcell::slip_filter(&vc, beta, SlipSense::Plus, &mut plus)
            .map_err(|e| format!("slip filter: {}", explain(e)))?;
        voidcell::slip_filter(&vc, beta, SlipSense::Minus, &mut minus)
            .map_err(|e| format!("slip filter: {}", explain(e)))?;
        voidcell::deformation_ratio(&vc, &mut ratio)
            .map_err(|e| format!("|D_i|/|D|: {}", explain(e)))?;
    }
    let g = &vc.graph;
    let mut cells = Vec::with_capacity(nc);
    for c in 0..nc {
        let range = g.face_range(c);
        let k0 = range.start;
        let x0 = a.x[g.face_nodes[k0] as usize];
        let polygon = range
            .clone()
            .map(|k| x0 + g.relative_position(k0, k))
            .collect();
        let corners = range.map(|k| (g.face_nodes[k], g.face_shifts[k])).collect();
        let s = if a.periodic {
            a.origin + hinv_wrap(&a.h, vc.centroid[c] - a.origin)
        } else {
            vc.centroid[c]
        };
        let cl = vc.structures.cell_cluster[c];
        cells.push(CellRow {
            polygon,
            corners,
            area: vc.area[c],
            centroid: s,
            valence: vc.valence[c],
            l: vc.gradient[c],
            d_ratio: ratio[c],
            slip: [plus[c], minus[c]],
            material_rotation: vc.material_spin(c),
            corner_rotation: vc.corner_spin[c],
            cluster: if cl == dem2d::graph::NONE || !moving {
                -1
            } else {
                cl as i64
            },
        });
    }
    let r = g.report;
    let st = vc.structures.stats;
    let big = vc
        .structures
        .clusters
        .iter()
        .map(|c| c.size)
        .fold(0.0, Real::max);
    let mut structures = vec![("d50".to_string(), st.d50)];
    if moving {
        structures.extend([
            ("rigid_cells".to_string(), st.rigid_cells as Real),
            ("clusters".to_string(), st.clusters as Real),
            ("largest_cluster_size_d50".to_string(), big),
            (
                "uniform_spin_clusters".to_string(),
                st.uniform_clusters as Real,
            ),
            ("spin_match_fraction".to_string(), st.spin_match_fraction),
            ("valence_least_deforming".to_string(), st.low_valence),
            ("valence_most_deforming".to_string(), st.high_valence),
        ]);
    }
    let fabric = crate::fabric::scalars(
        &vc,
        &dem2d::fabric::Contacts {
            positions: &a.x,
            pairs: &pairs,
            shifts: &shifts,
            forces: &force_pairs,
            domain,
        },
    );
    let mut fastest = vec![false; n];
    if moving {
        for &p in vc.structures.fastest {
            fastest[p as usize] = true;
        }
    }
    Ok(Analysis {
        start: a.clone(),
        velocities: false,
        end_strain,
        displacement: disp.clone(),
        rotation: rot.clone(),
        load_bearing: g.node_kept.iter().map(|&k| k != 0).collect(),
        fastest,
        cells,
        motion: moving,
        rotations: moving,
        deformation,
        notes,
        cell_gradient,
        mean_gradient: vc.means.gradient,
        counts: [r.nodes, r.edges, r.cells, r.rattlers],
        structures,
        fabric,
    })
}

/// Wraps a point into the cell `h` with its origin at 0.
fn hinv_wrap(h: &Mat2, x: Vec2) -> Vec2 {
    let s = h.try_inverse().map(|hi| hi * x).unwrap_or(x);
    h * Vec2::new(s.x - s.x.floor(), s.y - s.y.floor())
}

/// An aligned byte buffer for the kernel's workspaces (8-byte aligned,
/// zeroed).
pub(crate) struct Workspace(Vec<u64>);

impl Workspace {
    pub(crate) fn new(bytes: usize) -> Workspace {
        Workspace(vec![0u64; bytes.div_ceil(8)])
    }
    /// As [`Workspace::new`], with a refusal instead of an abort when the
    /// memory is not there (or the size overflowed to `usize::MAX`).
    pub(crate) fn try_new(bytes: usize) -> Result<Workspace, String> {
        let words = bytes.div_ceil(8);
        let mut v: Vec<u64> = Vec::new();
        if bytes == usize::MAX || v.try_reserve_exact(words).is_err() {
            return Err(format!(
                "the void-cell analysis needs {bytes} bytes of workspace, which cannot be allocated"
            ));
        }
        v.resize(words, 0);
        Ok(Workspace(v))
    }
    pub(crate) fn bytes(&mut self) -> &mut [u8] {
        let n = self.0.len() * 8;
        // SAFETY: a u64 buffer viewed as bytes: the same memory, and u8 has
        // no alignment or validity requirement.
        unsafe { std::slice::from_raw_parts_mut(self.0.as_mut_ptr() as *mut u8, n) }
    }
}

//! The void-cell analysis through C: given positions, radii, contacts and
//! motion, into a caller workspace and caller tables.

use super::boundary::{disjoint, finite, guard, input, out, range};
use super::types::{
    dem2d_slice_f64, dem2d_slice_i32, dem2d_slice_mut_f64, dem2d_slice_mut_u32, dem2d_slice_u32,
    mat2, pairs_of, rows, vec2s,
};
use crate::graph::{Assembly, Domain};
use crate::status::{Result, Status};
use crate::voidcell::{
    self, slip_filter, ContactPoint, Motion, Options, SlipSense, StructureOptions,
};

/// What the analysis reads (`n = radii.len` particles,
/// `nc = pairs.len / 2` contacts).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_voidcell_input {
    /// Particle centres `x0, y0, x1, y1, ...` (`2 n`; need not lie inside
    /// the periodic cell).
    pub positions: dem2d_slice_f64,
    /// Radii (`n`, > 0).
    pub radii: dem2d_slice_f64,
    /// Contacts as index pairs `i0, j0, i1, j1, ...` (`2 nc`, either
    /// orientation, each pair and shift once).
    pub pairs: dem2d_slice_u32,
    /// Image shift of each contact `n0x, n0y, ...` (`2 nc`; branch vector
    /// `x_j + h n - x_i`), or empty for all zero.
    pub shifts: dem2d_slice_i32,
    /// Normal force of each contact (`nc`, compression positive): a contact
    /// bears load when its force exceeds the threshold.
    pub normal_forces: dem2d_slice_f64,
    /// `DEM2D_CELL_PERIODIC` (1) for a periodic cell `h`, `DEM2D_CELL_OPEN`
    /// (0) for an open plane (shifts must be 0).
    pub periodic: i32,
    /// Cell matrix, row-major `{h11, h12, h21, h22}`, columns the cell
    /// vectors, `det h > 0` (periodic only; ignored otherwise).
    pub h: [f64; 4],
    /// Velocity (or displacement) gradient of the cell, row-major
    /// (`dh/dt = L h`): the image of `j` under shift `n` moves by
    /// `u_j + L h n`. Zero in an open plane.
    pub cell_gradient: [f64; 4],
    /// Velocity or displacement of each particle (`2 n`).
    pub motion: dem2d_slice_f64,
    /// Spin or rotation increment of each particle (`n`,
    /// counter-clockwise positive).
    pub spins: dem2d_slice_f64,
}

/// Analysis settings; fill with `dem2d_voidcell_options_default`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_voidcell_options {
    /// A contact bears load when its normal force exceeds this (default 0).
    pub force_threshold: f64,
    /// `DEM2D_CONTACT_POINT_RADIUS_SPLIT` (0): contact points split the
    /// branch in proportion to the radii (default);
    /// `DEM2D_CONTACT_POINT_MIDPOINT` (1): at the branch midpoint.
    pub contact_point: i32,
    /// 1 to include the particle spins in the contact-point form of the
    /// gradient (default 0).
    pub contact_form_spins: i32,
    /// Fraction of the cells, least deforming first, that are nearly rigid
    /// (default 0.2).
    pub rigid_fraction: f64,
    /// Fraction for the valence of the least / most deforming cells
    /// (default 0.1).
    pub extreme_fraction: f64,
    /// Fraction of the load-bearing particles listed as fastest rotating
    /// (default 0.1).
    pub fastest_fraction: f64,
    /// Median diameter for cluster sizes; 0 computes it (default 0).
    pub d50: f64,
    /// Slip angle `beta` of the slip filter (radians, default 0).
    pub slip_beta: f64,
    /// Slip sense: `DEM2D_SLIP_PLUS` (+1, `beta+`, default) or
    /// `DEM2D_SLIP_MINUS` (-1, `beta-`).
    pub slip_sense: i32,
}

/// Per-cell tables the caller lends, one row per void cell. Each may be
/// empty (`{NULL, 0}`: not wanted); a non-empty one must hold at least the
/// number of cells rows, or the call returns `DEM2D_STATUS_BUFFER_TOO_SMALL`
/// (with the number of cells in `*n_cells`).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct dem2d_voidcell_cells {
    /// Cell areas `A_i > 0` (1 per cell).
    pub area: dem2d_slice_mut_f64,
    /// Valences: half-edges on the cell's boundary walk (1 per cell).
    pub valence: dem2d_slice_mut_u32,
    /// Centroids `x, y` (2 per cell), in the image of each cell's first
    /// corner (possibly outside the periodic cell).
    pub centroid: dem2d_slice_mut_f64,
    /// Cell gradients `L_i`, vertex form, row-major `L11, L12, L21, L22`
    /// (4 per cell); `D_i` and `W_i` are its symmetric and skew parts.
    pub gradient: dem2d_slice_mut_f64,
    /// `|D_i|`, Frobenius norm of the rate of deformation (1 per cell).
    pub d_norm: dem2d_slice_mut_f64,
    /// Material spin `w_i = W_21 = (L21 - L12) / 2` (1 per cell).
    pub material_spin: dem2d_slice_mut_f64,
    /// Slip filter `(L_i - L) : Phi(beta, sense) / (|L| |Phi|)` for the
    /// options' slip angle and sense (1 per cell); requires a non-zero mean
    /// gradient (`DEM2D_STATUS_INVALID_ARGUMENT` otherwise).
    pub slip: dem2d_slice_mut_f64,
}

/// Assembly means, graph counts and structure statistics.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct dem2d_voidcell_summary {
    /// Contacts given.
    pub contacts_in: u32,
    /// Contacts whose force exceeds the threshold.
    pub bearing_contacts: u32,
    /// Particles removed by the fewer-than-two-contacts rule.
    pub rattlers: u32,
    /// Dropped floating clusters.
    pub floating_clusters: u32,
    /// Particles in the dropped clusters.
    pub floating_particles: u32,
    /// Nodes V of the kept graph.
    pub nodes: u32,
    /// Edges E of the kept graph.
    pub edges: u32,
    /// Void cells F (V - E + F = 0 on a torus, 1 in an open plane).
    pub cells: u32,
    /// Total cell area (`det h` on a torus).
    pub area: f64,
    /// Area-weighted mean gradient `L`, row-major.
    pub gradient: [f64; 4],
    /// `|D|` of the mean gradient.
    pub d_norm: f64,
    /// Material spin of the mean gradient.
    pub material_spin: f64,
    /// Mean spin of the load-bearing particles.
    pub particle_spin: f64,
    /// `D50` used for the cluster sizes.
    pub d50: f64,
    /// Nearly rigid cells.
    pub rigid_cells: u32,
    /// Nearly rigid clusters.
    pub clusters: u32,
    /// Clusters whose cells all spin one way.
    pub uniform_clusters: u32,
    /// Particles counted for `spin_match_fraction`.
    pub corner_particles: u32,
    /// Fraction of those whose spin has their cluster's sign.
    pub spin_match_fraction: f64,
    /// Mean valence of the least deforming cells.
    pub low_valence: f64,
    /// Mean valence of the most deforming cells.
    pub high_valence: f64,
}

/// Writes the default options (threshold 0, radius-split contact points,
/// no spins in the contact form, fractions 0.2 / 0.1 / 0.1, computed D50,
/// slip angle 0, sense +1).
///
/// Ownership: `options` is borrowed for the call; NULL gives
/// `DEM2D_STATUS_NULL_POINTER`. Thread-safe.
///
/// Caller's obligations:
/// A non-NULL pointer must be valid for writes for the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_voidcell_options_default(
    options: *mut dem2d_voidcell_options,
) -> Status {
    guard(|| {
        let s = StructureOptions::default();
        // SAFETY: checked non-null.
        unsafe {
            *out(options)? = dem2d_voidcell_options {
                force_threshold: 0.0,
                contact_point: 0,
                contact_form_spins: 0,
                rigid_fraction: s.rigid_fraction,
                extreme_fraction: s.extreme_fraction,
                fastest_fraction: s.fastest_fraction,
                d50: s.d50,
                slip_beta: 0.0,
                slip_sense: 1,
            }
        };
        Ok(())
    })
}

/// Workspace bytes `dem2d_voidcell_analyse` needs for `n_particles`
/// particles and `n_contacts` contacts, into `*bytes`. The workspace must
/// also be 8-byte aligned (`malloc` memory is).
///
/// Errors: NULL `bytes`; sizes whose workspace would overflow `size_t`
/// (`DEM2D_STATUS_CAPACITY_EXCEEDED`). Ownership: `bytes` is borrowed for
/// the call. Thread-safe.
///
/// Caller's obligations:
/// A non-NULL pointer must be valid for writes for the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_voidcell_workspace_size(
    n_particles: usize,
    n_contacts: usize,
    bytes: *mut usize,
) -> Status {
    guard(|| {
        let b = voidcell::workspace_size(n_particles, n_contacts);
        if b == usize::MAX {
            return Err(Status::CapacityExceeded);
        }
        // SAFETY: checked non-null.
        unsafe { *out(bytes)? = b };
        Ok(())
    })
}

/// An upper bound on the number of void cells of `n_contacts` contacts
/// (`2 n_contacts / 3 + 1`), into `*cells`: tables of this many rows are
/// always large enough. Ownership: `cells` is borrowed for the call; NULL
/// gives `DEM2D_STATUS_NULL_POINTER`. Thread-safe.
///
/// Caller's obligations:
/// A non-NULL pointer must be valid for writes for the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_voidcell_max_cells(n_contacts: usize, cells: *mut usize) -> Status {
    guard(|| {
        // SAFETY: checked non-null.
        unsafe { *out(cells)? = crate::graph::face_capacity(n_contacts) };
        Ok(())
    })
}

/// True when every result the call may copy out is finite: one sum per
/// table (a sum is finite only when each term is) and the summary's
/// values.
fn results_finite(vc: &voidcell::VoidCells) -> bool {
    let sum = |v: &[f64]| v.iter().sum::<f64>();
    let m = &vc.means;
    let st = &vc.structures.stats;
    let probes = [
        sum(vc.area),
        vc.centroid.iter().map(|c| c.x + c.y).sum(),
        vc.gradient.iter().map(|l| l.sum()).sum(),
        sum(vc.d_norm),
        (0..vc.area.len()).map(|k| vc.material_spin(k)).sum(),
        m.area,
        m.gradient.sum(),
        m.d_norm,
        m.material_spin,
        m.particle_spin,
        st.d50,
        st.spin_match_fraction,
        st.low_valence,
        st.high_valence,
    ];
    probes.iter().all(|p| p.is_finite())
}

pub(super) fn options_in(o: &dem2d_voidcell_options) -> Result<(Options, f64, SlipSense)> {
    finite(&[
        o.force_threshold,
        o.rigid_fraction,
        o.extreme_fraction,
        o.fastest_fraction,
        o.d50,
        o.slip_beta,
    ])?;
    let contact_point = match o.contact_point {
        0 => ContactPoint::RadiusSplit,
        1 => ContactPoint::Midpoint,
        _ => return Err(Status::InvalidArgument),
    };
    let contact_form_spins = match o.contact_form_spins {
        0 => false,
        1 => true,
        _ => return Err(Status::InvalidArgument),
    };
    let sense = match o.slip_sense {
        1 => SlipSense::Plus,
        -1 => SlipSense::Minus,
        _ => return Err(Status::InvalidArgument),
    };
    let opts = Options {
        force_threshold: o.force_threshold,
        contact_point,
        contact_form_spins,
        structures: StructureOptions {
            rigid_fraction: o.rigid_fraction,
            extreme_fraction: o.extreme_fraction,
            fastest_fraction: o.fastest_fraction,
            d50: o.d50,
        },
    };
    opts.structures.validate()?;
    Ok((opts, o.slip_beta, sense))
}

/// Runs the void-cell analysis: the
/// load-bearing particle graph, its cells, their geometry and kinematics,
/// the assembly means and the structures; copies the per-cell tables the
/// caller asks for into `cells` and the scalars into `*summary`.
///
/// Arguments:
/// - `assembly`: the particles, contacts and motion (see `dem2d_voidcell_input`).
/// - `options`: settings, or NULL for the defaults.
/// - `workspace`, `workspace_len`: scratch of at least
///   `dem2d_voidcell_workspace_size` bytes, 8-byte aligned; its contents
///   afterwards are unspecified.
/// - `cells`: the per-cell tables wanted, or NULL for none.
/// - `n_cells`: receives the number of void cells (may be NULL). It is
///   written on success and on `DEM2D_STATUS_BUFFER_TOO_SMALL` from a
///   table (the size query: call with empty tables, or size them with
///   `dem2d_voidcell_max_cells`).
/// - `summary`: receives the means and counts (may be NULL).
///
/// Errors (nothing written but `*n_cells` as above): NULL pointers, wrong
/// lengths, indices out of range, NaN or infinity in any array, radii
/// `<= 0`, `det h <= 0` (`DEGENERATE_CELL`), non-zero shifts in an open
/// plane, self or duplicate contacts, no load-bearing network
/// (`EMPTY_GRAPH`), crossing branch vectors (`NON_PLANAR_GRAPH`), a
/// workspace that is too small (`BUFFER_TOO_SMALL`) or not 8-byte aligned
/// (`MISALIGNED_BUFFER`), a table that overlaps an input or the workspace
/// (`INVALID_ARGUMENT`), options out of range (`INVALID_ARGUMENT`), a
/// void cell of zero or negative area (`ZERO_AREA_CELL`), a result that
/// is not finite, of a motion near the largest floats
/// (`NON_FINITE_STATE`; nothing written, `*n_cells` neither).
///
/// Ownership: every pointer is borrowed for the call only; the caller
/// allocates and frees the workspace and the tables. Thread-safe as long as
/// concurrent calls use distinct workspaces and tables.
///
/// Caller's obligations:
/// Every non-NULL pointer must be valid for the reads and writes this
/// documentation describes, for the duration of the call.
#[no_mangle]
pub unsafe extern "C" fn dem2d_voidcell_analyse(
    assembly: *const dem2d_voidcell_input,
    options: *const dem2d_voidcell_options,
    workspace: *mut core::ffi::c_void,
    workspace_len: usize,
    cells: *const dem2d_voidcell_cells,
    n_cells: *mut usize,
    summary: *mut dem2d_voidcell_summary,
) -> Status {
    guard(|| {
        // SAFETY: per the contract.
        let inp = unsafe { *input(assembly)? };
        let (opts, beta, sense) = if options.is_null() {
            let mut d = core::mem::MaybeUninit::<dem2d_voidcell_options>::uninit();
            // SAFETY: writes a full value into `d`.
            let s = unsafe { dem2d_voidcell_options_default(d.as_mut_ptr()) };
            debug_assert_eq!(s, Status::Ok);
            // SAFETY: initialised just above.
            options_in(&unsafe { d.assume_init() })?
        } else {
            // SAFETY: non-null per the contract.
            options_in(unsafe { &*options })?
        };
        // SAFETY: the slices per the contract.
        let (x, r, p, s, f, u, w) = unsafe {
            (
                inp.positions.get()?,
                inp.radii.get()?,
                inp.pairs.get()?,
                inp.shifts.get()?,
                inp.normal_forces.get()?,
                inp.motion.get()?,
                inp.spins.get()?,
            )
        };
        let tables = if cells.is_null() {
            None
        } else {
            // SAFETY: non-null per the contract.
            Some(unsafe { *cells })
        };
        // SAFETY: per the contract (the workspace is bytes).
        let ws = unsafe { super::boundary::slice_mut(workspace as *mut u8, workspace_len)? };
        let n = r.len();
        let domain = match inp.periodic {
            0 => Domain::Open,
            1 => {
                finite(&inp.h)?;
                Domain::Periodic(mat2(&inp.h))
            }
            _ => return Err(Status::InvalidArgument),
        };
        finite(&inp.cell_gradient)?;
        let asm = Assembly {
            positions: vec2s(x, n)?,
            radii: r,
            pairs: pairs_of(p)?,
            shifts: pairs_of(s)?,
            forces: f,
            domain,
        };
        let motion = Motion {
            motion: vec2s(u, n)?,
            spins: w,
            cell_gradient: mat2(&inp.cell_gradient),
        };
        // SAFETY: the tables per the contract.
        let t = match tables {
            None => None,
            Some(t) => Some(unsafe {
                (
                    t.area.get()?,
                    t.valence.get()?,
                    t.centroid.get()?,
                    t.gradient.get()?,
                    t.d_norm.get()?,
                    t.material_spin.get()?,
                    t.slip.get()?,
                )
            }),
        };
        let ins = [
            range(x),
            range(r),
            range(p),
            range(s),
            range(f),
            range(u),
            range(w),
        ];
        let mut outs = [(0usize, 0usize); 8];
        outs[0] = range(ws);
        if let Some(t) = &t {
            outs[1] = range(t.0);
            outs[2] = range(t.1);
            outs[3] = range(t.2);
            outs[4] = range(t.3);
            outs[5] = range(t.4);
            outs[6] = range(t.5);
            outs[7] = range(t.6);
        }
        disjoint(&outs, &ins)?;
        let need = voidcell::workspace_size(n, asm.pairs.len());
        if ws.len() < need {
            return Err(Status::BufferTooSmall);
        }
        let vc = voidcell::analyse(&asm, &motion, &opts, ws)?;
        let nf = vc.area.len();
        if !results_finite(&vc) {
            return Err(Status::NonFiniteState);
        }
        if let Some(t) = t {
            let small = |len: usize, per: usize| len != 0 && len < nf * per;
            if small(t.0.len(), 1)
                || small(t.1.len(), 1)
                || small(t.2.len(), 2)
                || small(t.3.len(), 4)
                || small(t.4.len(), 1)
                || small(t.5.len(), 1)
                || small(t.6.len(), 1)
            {
                if !n_cells.is_null() {
                    // SAFETY: non-null, borrowed for the call.
                    unsafe { *n_cells = nf };
                }
                return Err(Status::BufferTooSmall);
            }
            if !t.6.is_empty() {
                // Fails (writing nothing) when the mean gradient is zero.
                slip_filter(&vc, beta, sense, &mut t.6[..nf])?;
            }
            if !t.0.is_empty() {
                t.0[..nf].copy_from_slice(vc.area);
            }
            if !t.1.is_empty() {
                t.1[..nf].copy_from_slice(vc.valence);
            }
            if !t.2.is_empty() {
                for (k, c) in vc.centroid.iter().enumerate() {
                    t.2[2 * k] = c.x;
                    t.2[2 * k + 1] = c.y;
                }
            }
            if !t.3.is_empty() {
                for (k, l) in vc.gradient.iter().enumerate() {
                    t.3[4 * k..4 * k + 4].copy_from_slice(&rows(l));
                }
            }
            if !t.4.is_empty() {
                t.4[..nf].copy_from_slice(vc.d_norm);
            }
            if !t.5.is_empty() {
                for (k, o) in t.5[..nf].iter_mut().enumerate() {
                    *o = vc.material_spin(k);
                }
            }
        }
        if !n_cells.is_null() {
            // SAFETY: non-null, borrowed for the call.
            unsafe { *n_cells = nf };
        }
        if !summary.is_null() {
            let g = vc.graph.report;
            let m = vc.means;
            let st = vc.structures.stats;
            // SAFETY: non-null, borrowed for the call.
            unsafe {
                *summary = dem2d_voidcell_summary {
                    contacts_in: g.contacts_in,
                    bearing_contacts: g.bearing_contacts,
                    rattlers: g.rattlers,
                    floating_clusters: g.floating_clusters,
                    floating_particles: g.floating_particles,
                    nodes: g.nodes,
                    edges: g.edges,
                    cells: g.cells,
                    area: m.area,
                    gradient: rows(&m.gradient),
                    d_norm: m.d_norm,
                    material_spin: m.material_spin,
                    particle_spin: m.particle_spin,
                    d50: st.d50,
                    rigid_cells: st.rigid_cells,
                    clusters: st.clusters,
                    uniform_clusters: st.uniform_clusters,
                    corner_particles: st.corner_particles,
                    spin_match_fraction: st.spin_match_fraction,
                    low_valence: st.low_valence,
                    high_valence: st.high_valence,
                }
            };
        }
        Ok(())
    })
}

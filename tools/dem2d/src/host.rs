//! `dem2d analyse`: the void-cell analysis of a host simulation's dump
//! files (LAMMPS, LIGGGHTS), after the fact.
//!
//! Contacts are found geometrically with the kernel's own detection (a disk
//! pair overlaps: a contact whose "force" is the overlap), which is what a
//! linear contact law's force is proportional to. Positions stay in the
//! dump's frame: a row inside the box keeps its coordinates exactly, a row
//! outside a periodic box is wrapped into it (`lo + h [0, 1)`).
//!
//! The motion is one of:
//! - the displacement between two frames (first and last of one file, or
//!   the first of each of two files), matched by atom id; rotations are not
//!   in a position dump and are left out;
//! - for a single frame with `vx vy`, the velocities, with the affine part
//!   of the box's deformation that they imply: a least-squares fit of
//!   `v = c + L (x - xbar)` over all particles (full velocities, as LAMMPS
//!   dumps them, carry the streaming part of a deforming box), or the
//!   gradient given with `--cell-gradient`; spins from `omegaz`;
//! - for a single frame without velocities, none: the structure only.

use crate::contacts::ContactList;
use crate::dump::{self, Frame};
use crate::snapshot::{analyse_motion, analyse_structure, displacements, Analysis, State};
use dem2d::cell::Cell;
use dem2d::contact::Frictionless;
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use std::collections::HashMap;
use std::path::Path;

/// Settings of the analysis of dumps.
#[derive(Clone, Debug)]
pub struct HostOptions {
    /// Slip-pattern angle (degrees).
    pub beta: Real,
    /// The periodic box's velocity gradient for a single frame's
    /// velocities, instead of the fit.
    pub cell_gradient: Option<Mat2>,
    /// The contacts, instead of the overlaps.
    pub contacts: Option<ContactList>,
    /// The load-bearing threshold on the normal force.
    pub min_force: MinForce,
}

/// Which contacts bear load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MinForce {
    /// Those whose normal force exceeds this.
    Above(Real),
    /// Those whose normal force exceeds the mean of the positive ones (the
    /// strong-force network).
    Mean,
}

/// Positions wrapped into a periodic box, `lo + h [0, 1)^2`; rows already
/// in it keep their exact coordinates.
fn wrapped(f: &Frame, periodic: bool) -> Vec<Vec2> {
    let h = f.h();
    let hinv = match h.try_inverse() {
        Some(hi) if periodic => hi,
        _ => return f.x.clone(),
    };
    f.x.iter()
        .map(|p| {
            let s = hinv * (p - f.lo);
            let inside = |t: Real| (0.0..1.0).contains(&t);
            if inside(s.x) && inside(s.y) {
                return *p;
            }
            let t = Vec2::new(s.x - s.x.floor(), s.y - s.y.floor());
            let t = t.map(|v| if v < 1.0 { v } else { 0.0 });
            f.lo + h * t
        })
        .collect()
}

/// The state of a frame with its contacts (the listed ones, or the
/// overlaps), in the frame's row order.
fn state_of(f: &Frame, o: &HostOptions) -> Result<State, String> {
    let mut s = match &o.contacts {
        Some(list) => listed(f, list)?,
        None => detected(f)?,
    };
    let forces: Vec<Real> = s
        .contacts
        .iter()
        .map(|c| c.2[0])
        .filter(|f| *f > 0.0)
        .collect();
    s.min_force = match o.min_force {
        MinForce::Above(t) => t,
        MinForce::Mean => forces.iter().sum::<Real>() / forces.len().max(1) as Real,
    };
    Ok(s)
}

/// The state of a frame with the contacts of `list`.
fn listed(f: &Frame, list: &ContactList) -> Result<State, String> {
    let n = f.x.len();
    if n == 0 {
        return Err(format!("the frame at line {} has no atoms", f.line));
    }
    let periodic = box_periodic(f)?;
    let h = f.h();
    let x = wrapped(f, periodic);
    let hinv = h.try_inverse().ok_or("degenerate box")?;
    let index: HashMap<u64, usize> = f.id.iter().enumerate().map(|(k, id)| (*id, k)).collect();
    let image = |k: usize| {
        let m = hinv * (f.x[k] - x[k]);
        [m.x.round() as i32, m.y.round() as i32]
    };
    let mut contacts = Vec::new();
    for r in &list.rows {
        let at = |id: u64| {
            index.get(&id).copied().ok_or(format!(
                "{}: line {}: atom {id} is not in the frame at line {} of the dump",
                list.source, r.line, f.line
            ))
        };
        let (a, b) = (at(r.ids[0])?, at(r.ids[1])?);
        let shift = match (r.shift, periodic) {
            (Some(s), true) => {
                // Listed against the dumped positions; these may have been
                // wrapped.
                let (ma, mb) = (image(a), image(b));
                [s[0] + mb[0] - ma[0], s[1] + mb[1] - ma[1]]
            }
            (Some(s), false) if s != [0, 0] => {
                return Err(format!(
                    "{}: line {}: an image shift in a box that is not periodic",
                    list.source, r.line
                ))
            }
            (None, true) => {
                let m = hinv * (x[b] - x[a]);
                [-(m.x.round() as i32), -(m.y.round() as i32)]
            }
            _ => [0, 0],
        };
        let branch = x[b] + h * dem2d::geom::Vec2::new(shift[0] as Real, shift[1] as Real) - x[a];
        let reach = f.radius[a] + f.radius[b];
        if branch.norm() > 1.5 * reach || !branch.norm().is_finite() {
            return Err(format!(
                "{}: line {}: atoms {} and {} are {:.4e} apart, more than 1.5 times their \
                 radii's sum {reach:.4e}: not a contact (are the id columns right?)",
                list.source,
                r.line,
                r.ids[0],
                r.ids[1],
                branch.norm()
            ));
        }
        // A force vector: its normal part, along the branch.
        let force = match r.vector {
            Some([fx, fy]) => (fx * branch.x + fy * branch.y).abs() / branch.norm(),
            None => r.force,
        };
        if !force.is_finite() {
            return Err(format!(
                "{}: line {}: the contact's normal force is not finite (coincident atoms?)",
                list.source, r.line
            ));
        }
        contacts.push(([a as u32, b as u32], shift, [force, 0.0]));
    }
    Ok(State {
        strain: 0.0,
        h,
        origin: f.lo,
        periodic,
        ids: f.id.clone(),
        x,
        r: f.radius.clone(),
        angle: vec![0.0; n],
        velocities: f.v.is_some(),
        v: f.v.clone().unwrap_or_else(|| vec![Vec2::zeros(); n]),
        omega: f.omega.clone().unwrap_or_else(|| vec![0.0; n]),
        contacts,
        min_force: 0.0,
    })
}

/// Whether the frame's box is periodic (in both directions; one only is
/// refused).
fn box_periodic(f: &Frame) -> Result<bool, String> {
    if f.periodic[0] != f.periodic[1] {
        return Err(format!(
            "the box of the frame at line {} is periodic in one direction only; only boxes \
             periodic in x and y (pp pp) or in neither are analysed",
            f.line
        ));
    }
    Ok(f.periodic[0])
}

/// The state of a frame with its overlaps as contacts.
fn detected(f: &Frame) -> Result<State, String> {
    let n = f.x.len();
    if n == 0 {
        return Err(format!("the frame at line {} has no atoms", f.line));
    }
    let h = f.h();
    let periodic = box_periodic(f)?;
    let x = wrapped(f, periodic);
    let cell = if periodic {
        Cell {
            h,
            origin: f.lo,
            ..Cell::periodic_rect(h[(0, 0)], h[(1, 1)])
        }
    } else {
        // Room around the particles: the box need not bound their disks.
        let pad = 2.0 * f.radius.iter().cloned().fold(0.0, Real::max);
        let (mut lo, mut hi) = (f.lo, f.hi);
        for p in &x {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        Cell::open_box(lo.x - pad, lo.y - pad, hi.x + pad, hi.y + pad)
    };
    let model = ContactModel::Frictionless(Frictionless {
        kn: 1.0,
        damping_ratio: 0.0,
    });
    let mut p = StepParams::new(model);
    p.max_overlap_fraction = 1.0;
    let mut caps = Capacities::for_particles(n);
    caps.pairs = 8 * n + 64;
    let detect = |e: dem2d::status::Status| {
        use dem2d::status::Status as S;
        let what = match e {
            S::CellTooSmall => {
                "the periodic box must be wider than a few of the largest disks".to_string()
            }
            S::DegenerateCell => "the box has no area in double precision".into(),
            S::OverlapTooLarge => "two disks overlap by more than the smaller one's radius; \
                 check the radius (or diameter) column"
                .into(),
            S::CapacityExceeded => "more than 8 neighbouring pairs per disk: disks this large \
                 for their spacing are not a packing; check the radius (or diameter) column"
                .into(),
            _ => e.as_str().to_string(),
        };
        format!("contact detection: {what} ({e:?})")
    };
    let mut sc = Scene::new(caps, p, cell).map_err(detect)?;
    for (x, r) in x.iter().zip(&f.radius) {
        sc.add_disk(&Disk::at_rest(*x, *r, 1.0)).map_err(detect)?;
    }
    sc.compute_forces().map_err(detect)?;
    let mut s = State::capture(&sc, 0.0);
    // The scene may hold a particle at another image of its dumped
    // position: express the contacts' shifts against the dumped positions.
    if periodic {
        let hinv = h.try_inverse().ok_or("degenerate box")?;
        let k: Vec<[i32; 2]> =
            s.x.iter()
                .zip(&x)
                .map(|(xs, xd)| {
                    let m = hinv * (xs - xd);
                    [m.x.round() as i32, m.y.round() as i32]
                })
                .collect();
        for c in &mut s.contacts {
            let [a, b] = c.0;
            let (ka, kb) = (k[a as usize], k[b as usize]);
            c.1 = [c.1[0] + kb[0] - ka[0], c.1[1] + kb[1] - ka[1]];
        }
    }
    s.x = x;
    s.origin = f.lo;
    s.ids = f.id.clone();
    s.velocities = f.v.is_some();
    s.v = f.v.clone().unwrap_or_else(|| vec![Vec2::zeros(); n]);
    s.omega = f.omega.clone().unwrap_or_else(|| vec![0.0; n]);
    Ok(s)
}

/// Reads the frames of a dump file, the errors naming it; `angle` names
/// the rotation column.
pub fn read(p: &Path, angle: Option<&str>) -> Result<Vec<Frame>, String> {
    let t = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
    dump::parse_with(&t, angle).map_err(|e| format!("{}: {e}", p.display()))
}

/// Reads the frames to compare from one or two files.
pub fn frames(files: &[&Path], angle: Option<&str>) -> Result<(Frame, Option<Frame>), String> {
    let read = |p: &Path| read(p, angle);
    match files {
        [one] => {
            let mut fr = read(one)?;
            let last = (fr.len() > 1).then(|| fr.pop().expect("two frames"));
            Ok((fr.swap_remove(0), last))
        }
        [a, b] => Ok((read(a)?.swap_remove(0), Some(read(b)?.swap_remove(0)))),
        _ => Err("give one dump file (first and last frames) or two".into()),
    }
}

/// The least-squares velocity gradient of `v = c + L (x - xbar)` over the
/// particles, or `None` when the positions do not span the plane.
pub fn fit_gradient(x: &[Vec2], v: &[Vec2]) -> Option<Mat2> {
    let n = x.len() as Real;
    let xbar = x.iter().sum::<Vec2>() / n;
    let vbar = v.iter().sum::<Vec2>() / n;
    let mut m = Mat2::zeros();
    let mut b = Mat2::zeros();
    for (xi, vi) in x.iter().zip(v) {
        let dx = xi - xbar;
        m += dx * dx.transpose();
        b += (vi - vbar) * dx.transpose();
    }
    Some(b * m.try_inverse()?)
}

/// The analysis of the motion from `a` to `b` (or of `a`'s velocities, or
/// of `a`'s structure alone), and a line saying which.
pub fn analyse_frames(
    a: &Frame,
    b: Option<&Frame>,
    o: &HostOptions,
) -> Result<(Analysis, String), String> {
    let sa = state_of(a, o)?;
    match b {
        Some(b) => {
            if b.id.len() != a.id.len() {
                return Err(format!(
                    "the two frames hold different atoms ({} and {})",
                    a.id.len(),
                    b.id.len()
                ));
            }
            if b.periodic != a.periodic {
                return Err("the two frames' boxes differ in periodicity".into());
            }
            let index: HashMap<u64, usize> =
                b.id.iter().enumerate().map(|(k, id)| (*id, k)).collect();
            let mut sb = sa.clone();
            sb.h = b.h();
            sb.origin = b.lo;
            let xb = wrapped(b, sa.periodic);
            for (k, id) in a.id.iter().enumerate() {
                let j = *index.get(id).ok_or_else(|| {
                    format!(
                        "atom {id} of the frame at line {} is missing from the frame at line {}",
                        a.line, b.line
                    )
                })?;
                // Relative to the box corner, so that the box's deformation
                // maps the corner to the corner.
                sb.x[k] = xb[j] - b.lo;
            }
            let mut s0 = sa.clone();
            for x in &mut s0.x {
                *x -= a.lo;
            }
            let (disp, _, gradient) = displacements(&s0, &sb)?;
            let rot = match (&a.angle, &b.angle) {
                (Some(ta), Some(tb)) => {
                    a.id.iter()
                        .zip(ta)
                        .map(|(id, t)| tb[index[id]] - t)
                        .collect()
                }
                _ => vec![0.0; disp.len()],
            };
            let rotations = a.angle.is_some() && b.angle.is_some();
            let mut an = analyse_motion(&sa, disp, rot, gradient, 0.0, o.beta, 0.1, 0.1)?;
            an.rotations = rotations;
            if !rotations {
                an.notes.push(
                    "no rotation angle column (theta, f_rot or --rotation-column) in both frames: \
                     rotations left out"
                        .into(),
                );
            }
            let label = format!(
                "displacements from timestep {} to {}",
                a.timestep, b.timestep
            );
            Ok((an, label))
        }
        None => match &a.v {
            None => Ok((
                analyse_structure(&sa)?,
                format!("timestep {} (structure only)", a.timestep),
            )),
            Some(v) => {
                let (l, how) = match o.cell_gradient {
                    Some(l) => (l, "given with --cell-gradient"),
                    None => (
                        fit_gradient(&sa.x, v)
                            .ok_or("the particle positions do not span the plane")?,
                        "fitted to the velocities",
                    ),
                };
                if !l.iter().all(|v| v.is_finite()) {
                    return Err(format!(
                        "the box velocity gradient {how} overflows: velocities up to {:.3e} are too large to analyse",
                        v.iter().map(|u| u.amax()).fold(0.0, Real::max)
                    ));
                }
                let w = sa.omega.clone();
                let mut an = analyse_motion(&sa, v.clone(), w, l, 0.0, o.beta, 0.1, 0.1)?;
                an.velocities = true;
                an.rotations = a.omega.is_some();
                if !an.rotations {
                    an.notes
                        .push("no omegaz column: spins and rotation maps left out".into());
                }
                let label = format!(
                    "velocities at timestep {}, box velocity gradient {how} [[{:.6e}, {:.6e}], [{:.6e}, {:.6e}]]",
                    a.timestep,
                    l[(0, 0)],
                    l[(0, 1)],
                    l[(1, 0)],
                    l[(1, 1)]
                );
                Ok((an, label))
            }
        },
    }
}

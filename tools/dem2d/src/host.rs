//! `dem2d analyse`: the void-cell analysis of a host simulation's dump
//! files (LAMMPS, LIGGGHTS), after the fact.
//!
//! Contacts are found geometrically with the kernel's own detection (a disk
//! pair overlaps: a contact whose "force" is the overlap), which is what a
//! linear contact law's force is proportional to. Motion is the
//! displacement between two frames (first and last of one file, or the
//! first of each of two files), or, for a single frame, the dumped
//! velocities and `omegaz`. Rotations between two frames are not in a
//! position dump and are taken as zero (the spin columns of the maps are
//! then empty).

use crate::dump::{self, Frame};
use crate::snapshot::{analyse, analyse_motion, Analysis, State};
use dem2d::cell::Cell;
use dem2d::contact::Frictionless;
use dem2d::geom::Mat2;
use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
use std::collections::HashMap;
use std::path::Path;

/// The state of a frame with its contacts, in the frame's row order.
fn state_of(f: &Frame) -> Result<State, String> {
    let n = f.x.len();
    let h = f.h();
    let periodic = f.periodic[0] && f.periodic[1];
    if f.periodic[0] != f.periodic[1] {
        return Err("boxes periodic in one direction only are not analysed yet".into());
    }
    let cell = if periodic {
        Cell::periodic_rect(h[(0, 0)], h[(1, 1)])
    } else {
        // Room around the particles: the box need not bound their disks.
        let pad = 2.0 * f.radius.iter().cloned().fold(0.0, f64::max);
        Cell::open_box(-pad, -pad, h[(0, 0)] + pad, h[(1, 1)] + pad)
    };
    let model = ContactModel::Frictionless(Frictionless {
        kn: 1.0,
        damping_ratio: 0.0,
    });
    let mut p = StepParams::new(model);
    p.max_overlap_fraction = 1.0;
    let mut caps = Capacities::for_particles(n);
    caps.pairs = 8 * n + 64;
    let mut sc =
        Scene::new(caps, p, cell).map_err(|e| format!("contact detection: {}", e.as_str()))?;
    for (x, r) in f.x.iter().zip(&f.radius) {
        sc.add_disk(&Disk::at_rest(x - f.lo, *r, 1.0))
            .map_err(|e| format!("contact detection: {}", e.as_str()))?;
    }
    sc.compute_forces()
        .map_err(|e| format!("contact detection: {}", e.as_str()))?;
    let mut s = State::capture(&sc, 0.0);
    if let Some(v) = &f.v {
        s.v = v.clone();
    }
    if let Some(w) = &f.omega {
        s.omega = w.clone();
    }
    Ok(s)
}

/// Reads the frames to compare from one or two files.
pub fn frames(files: &[&Path]) -> Result<(Frame, Option<Frame>), String> {
    let read = |p: &Path| -> Result<Vec<Frame>, String> {
        let t = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
        dump::parse(&t).map_err(|e| format!("{}: {e}", p.display()))
    };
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

/// The analysis of the motion from `a` to `b` (or of `a`'s velocities).
pub fn analyse_frames(a: &Frame, b: Option<&Frame>, beta: f64) -> Result<Analysis, String> {
    let sa = state_of(a)?;
    match b {
        Some(b) => {
            let index: HashMap<u64, usize> =
                b.id.iter().enumerate().map(|(k, id)| (*id, k)).collect();
            let mut sb = sa.clone();
            sb.h = b.h();
            for (k, id) in a.id.iter().enumerate() {
                let j = *index.get(id).ok_or_else(|| {
                    format!("atom {id} of the first frame is missing from the second")
                })?;
                sb.x[k] = b.x[j] - b.lo;
            }
            if b.id.len() != a.id.len() {
                return Err("the two frames hold different atoms".into());
            }
            analyse(&sa, &sb, beta, 0.1, 0.1)
        }
        None => {
            let v =
                a.v.clone()
                    .ok_or("a single frame needs vx vy columns (or give two frames)")?;
            let w = a.omega.clone().unwrap_or_else(|| vec![0.0; v.len()]);
            analyse_motion(&sa, v, w, Mat2::zeros(), 0.0, beta, 0.1, 0.1)
        }
    }
}

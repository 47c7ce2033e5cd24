//! Relabelling particles and contacts, moving particles to other periodic
//! images, and rotating by 90 degrees change only labels and rotate the
//! tensors.

mod voidcell_common;

use dem2d::geom::{inverse, Mat2, Real, Vec2};
use dem2d::voidcell::{Options, VoidCells};
use std::collections::HashMap;
use voidcell_common::*;

/// Per-cell values keyed by the sorted corner particles.
struct Cell {
    area: Real,
    centroid: Vec2,
    inertia: Mat2,
    gradient: Mat2,
    contact: Mat2,
}

fn cells_by_key(c: &VoidCells, label: impl Fn(u32) -> u32) -> HashMap<Vec<u32>, Cell> {
    let g = &c.graph;
    let mut m = HashMap::new();
    for f in 0..g.cells() {
        let mut key: Vec<u32> = g.face_range(f).map(|k| label(g.face_nodes[k])).collect();
        key.sort_unstable();
        let old = m.insert(
            key,
            Cell {
                area: c.area[f],
                centroid: c.centroid[f],
                inertia: c.inertia[f],
                gradient: c.gradient[f],
                contact: c.contact_gradient[f],
            },
        );
        assert!(old.is_none(), "corner sets identify the cells here");
    }
    m
}

/// Compares two keyed cell sets, the second mapped back by `rot` (tensors
/// `R T R^T`, vectors `R v`); centroids compared modulo the lattice `h`
/// (a cell's first corner may be another image), exactly without one.
fn compare(a: &HashMap<Vec<u32>, Cell>, b: &HashMap<Vec<u32>, Cell>, rot: Mat2, h: Option<Mat2>) {
    assert_eq!(a.len(), b.len());
    let scale = a.values().map(|c| c.gradient.norm()).fold(0.0, Real::max);
    for (k, x) in a {
        let y = &b[k];
        // Different first corners and rotation starts reorder the rounding
        // of O(valence) terms: 1e-12 relative to the cell (or the largest
        // gradient for the gradients of random motion).
        assert!((x.area - y.area).abs() < 1e-12 * x.area);
        assert!((rot * x.inertia * rot.transpose() - y.inertia).norm() < 1e-12 * x.inertia.norm());
        assert!((rot * x.gradient * rot.transpose() - y.gradient).norm() < 1e-12 * scale);
        assert!((rot * x.contact * rot.transpose() - y.contact).norm() < 1e-12 * scale);
        let d = y.centroid - rot * x.centroid;
        match h {
            // Centroids of size ~10 agree to a few ulps modulo the lattice.
            Some(h) => {
                let d = inverse(&h).unwrap() * d;
                assert!((d - d.map(|v| v.round())).norm() < 1e-12, "{d:?}");
            }
            None => assert!(d.norm() < 1e-12, "{d:?}"),
        }
    }
}

fn scene_and_motion(seed: u64) -> (Scene, Vec<Vec2>, Vec<Real>, Mat2) {
    let mut s = perturbed(10, 8, 0.1, 0.2, seed);
    s.map(&Mat2::new(1.0, 0.2, 0.0, 1.05));
    let mut rng = Rng(seed + 50);
    let u =
        s.x.iter()
            .map(|_| Vec2::new(rng.sym(), rng.sym()))
            .collect();
    let w = s.x.iter().map(|_| rng.sym()).collect();
    (s, u, w, Mat2::new(0.3, -0.1, 0.2, 0.05))
}

#[test]
fn relabelling_particles_and_contacts() {
    let (s, u, w, l) = scene_and_motion(1);
    let n = s.x.len();
    // Permutation of particles: new index of old i is perm[i].
    let mut rng = Rng(77);
    let mut perm: Vec<u32> = (0..n as u32).collect();
    for i in (1..n).rev() {
        perm.swap(i, (rng.next_u64() % (i as u64 + 1)) as usize);
    }
    let mut t = s.clone();
    let (mut u2, mut w2) = (u.clone(), w.clone());
    for i in 0..n {
        let p = perm[i] as usize;
        t.x[p] = s.x[i];
        t.r[p] = s.r[i];
        u2[p] = u[i];
        w2[p] = w[i];
    }
    // Contacts reversed at random and listed in reverse order.
    t.pairs.clear();
    t.shifts.clear();
    t.forces.clear();
    for c in (0..s.pairs.len()).rev() {
        let [i, j] = s.pairs[c];
        let nn = s.shifts[c];
        if rng.unit() < 0.5 {
            t.contact(perm[i as usize], perm[j as usize], nn, s.forces[c]);
        } else {
            t.contact(
                perm[j as usize],
                perm[i as usize],
                [-nn[0], -nn[1]],
                s.forces[c],
            );
        }
    }
    let mut inv = vec![0u32; n];
    for i in 0..n {
        inv[perm[i] as usize] = i as u32;
    }
    let mut wa = Workspace::for_scene(&s);
    let a = run(&s, &u, &w, l, &Options::default(), &mut wa).unwrap();
    let mut wb = Workspace::for_scene(&t);
    let b = run(&t, &u2, &w2, l, &Options::default(), &mut wb).unwrap();
    assert_eq!(a.graph.report, b.graph.report);
    compare(
        &cells_by_key(&a, |v| v),
        &cells_by_key(&b, |v| inv[v as usize]),
        Mat2::identity(),
        Some(s.h()),
    );
    assert!(rel_err(&b.means.gradient, &a.means.gradient) < 1e-12);
}

#[test]
fn moving_particles_to_other_images() {
    let (s, u, w, l) = scene_and_motion(2);
    let h = s.h();
    let mut rng = Rng(5);
    let m: Vec<[i32; 2]> =
        s.x.iter()
            .map(|_| {
                [
                    (rng.next_u64() % 5) as i32 - 2,
                    (rng.next_u64() % 5) as i32 - 2,
                ]
            })
            .collect();
    let mut t = s.clone();
    let mut u2 = u.clone();
    for i in 0..s.x.len() {
        let hm = h * Vec2::new(m[i][0] as Real, m[i][1] as Real);
        t.x[i] += hm;
        // The image moves by u + L_cell h m.
        u2[i] += l * hm;
    }
    for (c, p) in t.pairs.iter().enumerate() {
        let (a, b) = (m[p[0] as usize], m[p[1] as usize]);
        let n = t.shifts[c];
        t.shifts[c] = [n[0] - b[0] + a[0], n[1] - b[1] + a[1]];
    }
    let mut wa = Workspace::for_scene(&s);
    let a = run(&s, &u, &w, l, &Options::default(), &mut wa).unwrap();
    let mut wb = Workspace::for_scene(&t);
    let b = run(&t, &u2, &w, l, &Options::default(), &mut wb).unwrap();
    assert_eq!(a.graph.report, b.graph.report);
    compare(
        &cells_by_key(&a, |v| v),
        &cells_by_key(&b, |v| v),
        Mat2::identity(),
        Some(h),
    );
    assert!(rel_err(&b.means.gradient, &a.means.gradient) < 1e-12);
}

#[test]
fn rotating_by_90_degrees() {
    let (s, u, w, l) = scene_and_motion(3);
    let rot = Mat2::new(0.0, -1.0, 1.0, 0.0);
    let mut t = s.clone();
    t.map(&rot);
    let u2: Vec<Vec2> = u.iter().map(|v| rot * v).collect();
    let l2 = rot * l * rot.transpose();
    let mut wa = Workspace::for_scene(&s);
    let a = run(&s, &u, &w, l, &Options::default(), &mut wa).unwrap();
    let mut wb = Workspace::for_scene(&t);
    let b = run(&t, &u2, &w, l2, &Options::default(), &mut wb).unwrap();
    assert_eq!(a.graph.report, b.graph.report);
    compare(
        &cells_by_key(&a, |v| v),
        &cells_by_key(&b, |v| v),
        rot,
        Some(t.h()),
    );
    assert!(
        rel_err(
            &b.means.gradient,
            &(rot * a.means.gradient * rot.transpose())
        ) < 1e-12
    );
    // Spins are invariant under a rotation.
    assert!((a.means.material_spin - b.means.material_spin).abs() < 1e-12 * l.norm());
    // Same for an open patch.
    let o = s.open_patch();
    let mut ot = o.clone();
    ot.map(&rot);
    let mut wa = Workspace::for_scene(&o);
    let a = run(&o, &u, &w, l, &Options::default(), &mut wa).unwrap();
    let mut wb = Workspace::for_scene(&ot);
    let b = run(&ot, &u2, &w, l2, &Options::default(), &mut wb).unwrap();
    compare(
        &cells_by_key(&a, |v| v),
        &cells_by_key(&b, |v| v),
        rot,
        None,
    );
    assert!((a.graph.outer_area - b.graph.outer_area).abs() < 1e-12 * a.graph.outer_area.abs());
}

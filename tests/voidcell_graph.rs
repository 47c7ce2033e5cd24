//! The particle graph: filter, faces, Euler relation, areas.

mod voidcell_common;

use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::{self, Domain};
use dem2d::voidcell::{self, polygon_moments, Options};
use voidcell_common::*;

/// Builds the graph of `s` and hands it to `f`.
fn with_graph<R>(s: &Scene, f: impl FnOnce(&graph::ParticleGraph) -> R) -> R {
    let mut ws = Workspace::new(graph::workspace_size(s.x.len(), s.pairs.len()));
    let g = graph::build(&s.assembly(), 0.0, ws.bytes()).expect("graph");
    f(&g)
}

fn euler(g: &graph::ParticleGraph) -> i64 {
    let r = g.report;
    r.nodes as i64 - r.edges as i64 + r.cells as i64
}

#[test]
fn hexagonal_lattice_is_a_torus_of_triangles() {
    let s = triangular(6, 4, 1.0);
    with_graph(&s, |g| {
        let r = g.report;
        assert_eq!((r.nodes, r.edges, r.cells), (24, 72, 48));
        assert_eq!(euler(g), 0);
        assert_eq!((r.rattlers, r.floating_clusters), (0, 0));
        let a = 3f64.sqrt() / 4.0;
        for f in 0..g.cells() {
            assert_eq!(g.face_range(f).len(), 3);
            // Exact lattice: each triangle has area sqrt(3)/4 to rounding
            // of coordinates of size ~6 (a few ulps of 6^2).
            assert!((g.face_area[f] - a).abs() < 1e-13, "{}", g.face_area[f]);
        }
        let total: Real = g.face_area.iter().sum();
        // Rounding of 48 terms of size 0.43: < 1e-13 relative.
        assert!((total - s.h().determinant()).abs() < 1e-12 * total);
    });
}

#[test]
fn sheared_perturbed_torus_tiles_det_h() {
    for seed in 0..4 {
        let mut s = perturbed(12, 10, 0.12, 0.25, seed);
        s.map(&Mat2::new(1.1, 0.35, -0.05, 0.9));
        with_graph(&s, |g| {
            assert_eq!(euler(g), 0);
            assert!(g.report.cells > 0 && g.face_area.iter().all(|a| *a > 0.0));
            let total: Real = g.face_area.iter().sum();
            // ~200 cells summed naively: rounding < 1e-13 relative.
            let det = s.h().determinant();
            assert!((total - det).abs() < 1e-12 * det, "{total} vs {det}");
            // Every corner shift is consistent: corners rebuilt from the
            // unwrapped positions close each face.
            for f in 0..g.cells() {
                let r = g.face_range(f);
                let p: Vec<Vec2> = r.clone().map(|k| g.relative_position(r.start, k)).collect();
                let (a, _, _) = polygon_moments(&p);
                assert!((a - g.face_area[f]).abs() < 1e-12 * a.abs().max(1.0));
            }
        });
    }
}

#[test]
fn square_lattice_rattler_is_removed() {
    let mut s = square(5);
    // Particle 12 (centre) keeps only its contact to the right.
    let mut kept = 0;
    for (c, p) in s.pairs.iter().enumerate() {
        if p.contains(&12) {
            if *p == [12, 13] {
                kept += 1;
            } else {
                s.forces[c] = 0.0;
            }
        }
    }
    assert_eq!(kept, 1);
    with_graph(&s, |g| {
        let r = g.report;
        assert_eq!(r.rattlers, 1);
        assert_eq!(r.bearing_contacts, 50 - 3);
        assert_eq!((r.nodes, r.edges), (24, 46));
        assert_eq!(euler(g), 0);
        // Four unit squares merged into one 2x2 cell of valence 8.
        let big: Vec<usize> = (0..g.cells())
            .filter(|f| g.face_range(*f).len() == 8)
            .collect();
        assert_eq!(big.len(), 1);
        assert!((g.face_area[big[0]] - 4.0).abs() < 1e-14);
        assert_eq!(g.node_kept[12], 0);
    });
}

#[test]
fn floating_ring_of_rattlers_is_dropped() {
    let mut s = square(4);
    // Three extra disks in contact with each other only, far inside one
    // cell of the lattice (they are not planar with the lattice edges but
    // sit inside a single face).
    let base = s.x.len() as u32;
    for p in [(0.4, 0.4), (0.6, 0.4), (0.5, 0.57)] {
        s.x.push(Vec2::new(p.0, p.1));
        s.r.push(0.1);
    }
    s.contact(base, base + 1, [0, 0], 1.0);
    s.contact(base + 1, base + 2, [0, 0], 1.0);
    s.contact(base + 2, base, [0, 0], 1.0);
    with_graph(&s, |g| {
        let r = g.report;
        assert_eq!((r.floating_clusters, r.floating_particles), (1, 3));
        assert_eq!((r.nodes, r.edges, r.cells), (16, 32, 16));
        assert_eq!(euler(g), 0);
        let total: Real = g.face_area.iter().sum();
        assert!((total - 16.0).abs() < 1e-13);
    });
}

#[test]
fn open_chain_with_dangling_tail() {
    // A square ring 0-1-2-3 with a tail 3-4-5 hanging off it.
    let s = Scene::open(
        &[
            (0.0, 0.0),
            (1.0, 0.0),
            (1.0, 1.0),
            (0.0, 1.0),
            (-1.0, 1.5),
            (-2.0, 2.0),
        ],
        &[[0, 1], [1, 2], [2, 3], [3, 0], [3, 4], [4, 5]],
    );
    with_graph(&s, |g| {
        let r = g.report;
        assert_eq!(r.rattlers, 2);
        assert_eq!((r.nodes, r.edges, r.cells), (4, 4, 1));
        assert_eq!(euler(g), 1);
        assert!((g.face_area[0] - 1.0).abs() < 1e-15);
        assert!((g.outer_area + 1.0).abs() < 1e-15);
        // Outer face is the extra last one, clockwise.
        assert_eq!(g.face_offsets.len(), 3);
    });
}

/// A hexagonal ring of radius 2 with a triangle inside hung on a bridge.
fn ring_with_hanging_triangle() -> Scene {
    let mut pts: Vec<(Real, Real)> = (0..6)
        .map(|k| {
            let t = k as Real * core::f64::consts::PI / 3.0;
            (2.0 * t.cos(), 2.0 * t.sin())
        })
        .collect();
    pts.extend([(0.9, 0.0), (0.0, 0.3), (0.0, -0.3)]);
    let mut pairs: Vec<[u32; 2]> = (0..6).map(|k| [k, (k + 1) % 6]).collect();
    pairs.extend([[6, 7], [7, 8], [8, 6], [0, 6]]);
    Scene::open(&pts, &pairs)
}

#[test]
fn bridge_is_walked_twice_and_cancels() {
    let s = ring_with_hanging_triangle();
    with_graph(&s, |g| {
        let r = g.report;
        assert_eq!((r.nodes, r.edges, r.cells), (9, 10, 2));
        assert_eq!(euler(g), 1);
        let hex = 6.0 * 3f64.sqrt() / 4.0 * 4.0;
        let tri = 0.5 * 0.9 * 0.6;
        let mut areas: Vec<Real> = g.face_area[..2].to_vec();
        areas.sort_by(|a, b| a.total_cmp(b));
        // Areas of size ~10 from coordinates of size ~2: a few ulps.
        assert!((areas[0] - tri).abs() < 1e-14);
        assert!((areas[1] - (hex - tri)).abs() < 1e-13);
        // The ring cell walks 6 ring edges, the bridge twice and the 3
        // triangle edges: valence 11 (bridge counted twice).
        let ring = (0..2).find(|f| g.face_range(*f).len() != 3).unwrap();
        assert_eq!(g.face_range(ring).len(), 11);
        assert!((g.outer_area + hex).abs() < 1e-13);
    });
    // Affine motion: the bridge's two walks cancel, the ring cell gets L.
    let l = Mat2::new(0.3, -0.7, 0.2, -0.1);
    let u = affine(&s, &l, Vec2::new(5.0, -2.0));
    let w = vec![0.0; s.x.len()];
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, Mat2::zeros(), &Options::default(), &mut ws).unwrap();
    for f in 0..2 {
        // Relative error at rounding level of O(10) terms: 1e-13.
        assert!(rel_err(&c.gradient[f], &l) < 1e-13);
    }
    assert_eq!(c.valence.iter().copied().max(), Some(11));
}

#[test]
fn open_perturbed_patch_euler_and_enclosed_area() {
    // Cut a patch out of a perturbed triangular lattice: drop the periodic
    // contacts, so that the domain is open.
    let mut s = perturbed(10, 8, 0.1, 0.15, 7);
    let keep: Vec<bool> = s.shifts.iter().map(|n| *n == [0, 0]).collect();
    let mut k = 0;
    s.pairs.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    let mut k = 0;
    s.forces.retain(|_| {
        k += 1;
        keep[k - 1]
    });
    s.shifts.clear();
    s.domain = Domain::Open;
    with_graph(&s, |g| {
        assert_eq!(euler(g), 1);
        assert!(g.face_area[..g.cells()].iter().all(|a| *a > 0.0));
        let total: Real = g.face_area[..g.cells()].iter().sum();
        // Enclosed area = minus the outer face area; both sums of O(100)
        // terms of size ~0.5: 1e-12 relative.
        assert!((total + g.outer_area).abs() < 1e-12 * total);
        // The outer boundary as a polygon encloses the same area.
        let r = g.face_range(g.cells());
        let p: Vec<Vec2> = r.clone().map(|k| g.relative_position(r.start, k)).collect();
        let (a, _, _) = polygon_moments(&p);
        assert!((a - g.outer_area).abs() < 1e-12 * total);
    });
    let _ = voidcell::workspace_size(1, 1);
}

//! Cell kinematics: patch tests, assembly mean, rigid motion, vertex form
//! versus contact-point form.

mod voidcell_common;

use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::Domain;
use dem2d::voidcell::{ContactPoint, Options};
use voidcell_common::*;

fn l0() -> Mat2 {
    Mat2::new(-1.3e-3, 0.42e-3, -0.17e-3, 0.8e-3)
}

fn sheared(seed: u64) -> Scene {
    let mut s = perturbed(12, 10, 0.12, 0.25, seed);
    s.map(&Mat2::new(1.1, 0.35, -0.05, 0.9));
    s
}

/// An open patch (contacts across the periodic boundary dropped).
fn open_patch(seed: u64) -> Scene {
    perturbed(10, 8, 0.1, 0.2, seed).open_patch()
}

#[test]
fn affine_motion_gives_every_cell_the_imposed_gradient() {
    for seed in 0..3 {
        for s in [sheared(seed), open_patch(seed)] {
            let l = l0();
            let u = affine(&s, &l, Vec2::new(0.3, -0.2));
            let w = vec![0.0; s.x.len()];
            let mut ws = Workspace::for_scene(&s);
            let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
            assert!(c.graph.cells() > 50);
            for f in 0..c.graph.cells() {
                // Sums of ~valence terms of relative motions: rounding of
                // a few ulps times the cell's aspect (cells here are
                // compact), far below 1e-12.
                assert!(
                    rel_err(&c.gradient[f], &l) < 1e-12,
                    "{f}: {}",
                    rel_err(&c.gradient[f], &l)
                );
            }
            assert!(rel_err(&c.means.gradient, &l) < 1e-12);
        }
    }
}

#[test]
fn affine_patch_test_far_from_the_origin() {
    // Positions quantised to 2^-20 so that x + 1e6 is exact: then the only
    // rounding is the kernel's, and integrating relative to each cell's
    // first corner must keep the same 1e-12 as near the origin. (With
    // absolute coordinates, shoelace terms of size 1e12 would leave ~1e-4
    // absolute error in areas of size ~0.5.)
    let q = (1u64 << 20) as Real;
    for mut s in [sheared(5), open_patch(5)] {
        for x in &mut s.x {
            *x = Vec2::new((x.x * q).round() / q, (x.y * q).round() / q);
        }
        let l = l0();
        let local = affine(&s, &l, Vec2::zeros());
        let offset = Vec2::new(1e6, -2e6);
        for x in &mut s.x {
            *x += offset;
        }
        let w = vec![0.0; s.x.len()];
        let mut ws = Workspace::for_scene(&s);
        let c = run(&s, &local, &w, l, &Options::default(), &mut ws).unwrap();
        for f in 0..c.graph.cells() {
            assert!(rel_err(&c.gradient[f], &l) < 1e-12);
            // Centroids come back in absolute coordinates.
            assert!((c.centroid[f] - offset).norm() < 20.0);
        }
        let total: Real = c.area.iter().sum();
        if let Domain::Periodic(h) = s.domain {
            assert!((total - h.determinant()).abs() < 1e-12 * total);
        }
    }
}

#[test]
fn periodic_mean_equals_cell_gradient_with_fluctuations() {
    for seed in 0..3 {
        let s = sheared(seed);
        let l = l0();
        let mut rng = Rng(100 + seed);
        // Affine field plus an arbitrary per-particle fluctuation, ten
        // times larger than the affine relative motion of neighbours.
        let u: Vec<Vec2> =
            s.x.iter()
                .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-2)
                .collect();
        let w = vec![0.0; s.x.len()];
        let mut ws = Workspace::for_scene(&s);
        let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
        // Fluctuations cancel between neighbouring cells exactly in exact
        // arithmetic; ~200 cell terms of size 1e-2 each leave rounding of
        // ~1e-16 * 1e-2 * sqrt(200) against |L| ~ 1.6e-3: 1e-12 is loose.
        assert!(
            rel_err(&c.means.gradient, &l) < 1e-12,
            "{}",
            rel_err(&c.means.gradient, &l)
        );
        let sum_a: Real = c.area.iter().sum();
        assert!((c.means.area - sum_a).abs() < 1e-12 * sum_a);
        // Individual cells do deviate.
        assert!((0..c.graph.cells()).any(|f| rel_err(&c.gradient[f], &l) > 1.0));
    }
}

#[test]
fn rigid_rotation_has_no_deformation() {
    let rate = 0.37;
    let wmat = Mat2::new(0.0, -rate, rate, 0.0);
    for s in [sheared(1), open_patch(1)] {
        let u = affine(&s, &wmat, Vec2::new(1.0, 2.0));
        let w = vec![rate; s.x.len()];
        let mut ws = Workspace::for_scene(&s);
        let c = run(&s, &u, &w, wmat, &Options::default(), &mut ws).unwrap();
        for f in 0..c.graph.cells() {
            // Same rounding as the affine patch test, relative to |W|.
            assert!(c.d_norm[f] < 1e-12 * rate);
            assert!((c.material_spin(f) - rate).abs() < 1e-12 * rate);
            assert!(c.d(f).norm() < 1e-12 * rate);
            assert!(rel_err(&c.w(f), &wmat) < 1e-12);
            // Uniform particle spin: the corner mean is exact to rounding
            // of a mean of a few equal numbers.
            assert!((c.corner_spin[f] - rate).abs() < 1e-15);
        }
        assert!(c.means.d_norm < 1e-12 * rate);
        assert!((c.means.material_spin - rate).abs() < 1e-12 * rate);
        assert!((c.means.particle_spin - rate).abs() < 1e-14);
    }
}

/// Largest `|A - B|` over cells, relative to the largest `|B|`.
fn max_rel(a: &[Mat2], b: &[Mat2]) -> Real {
    let scale = b.iter().map(|m| m.norm()).fold(0.0, Real::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, Real::max)
        / scale
}

fn random_motion(s: &Scene, seed: u64) -> (Vec<Vec2>, Vec<Real>) {
    let mut rng = Rng(seed);
    let u =
        s.x.iter()
            .map(|_| Vec2::new(rng.sym(), rng.sym()))
            .collect();
    let w = s.x.iter().map(|_| rng.sym()).collect();
    (u, w)
}

#[test]
fn contact_form_equals_vertex_form_at_midpoints() {
    let opts = Options {
        contact_point: ContactPoint::Midpoint,
        ..Options::default()
    };
    for s in [sheared(2), open_patch(2)] {
        let (u, w) = random_motion(&s, 9);
        let lc = Mat2::new(0.1, 0.2, -0.3, 0.05);
        let mut ws = Workspace::for_scene(&s);
        let c = run(&s, &u, &w, lc, &opts, &mut ws).unwrap();
        // Both forms integrate the same piecewise field; they differ only
        // by the order of rounding of O(valence) terms of size |u| / d:
        // 1e-13 of the largest cell gradient.
        let e = max_rel(c.contact_gradient, c.gradient);
        assert!(e < 1e-13, "{e}");
    }
}

#[test]
fn contact_form_at_radius_split_differs_by_the_derived_correction() {
    // Contact points at fraction t of each edge: contact - vertex form =
    // (1/A) sum_e (t_e - 1/2) (m_k - m_{k+1}) (x) phi(e).
    let s = sheared(3);
    let (u, w) = random_motion(&s, 11);
    let lc = Mat2::new(0.1, 0.2, -0.3, 0.05);
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, lc, &Options::default(), &mut ws).unwrap();
    let g = &c.graph;
    let h = s.h();
    let phi = |v: Vec2| Vec2::new(v.y, -v.x);
    let mut predicted = Vec::new();
    for f in 0..g.cells() {
        let r = g.face_range(f);
        let k0 = r.start;
        let mot = |k: usize| {
            let sh = g.face_shifts[k];
            u[g.face_nodes[k] as usize] - u[g.face_nodes[k0] as usize]
                + lc * h * Vec2::new(sh[0] as Real, sh[1] as Real)
        };
        let mut corr = Mat2::zeros();
        for k in r.clone() {
            let kn = if k + 1 == r.end { k0 } else { k + 1 };
            let e = g.relative_position(k0, kn) - g.relative_position(k0, k);
            let (ro, rt) = (
                s.r[g.face_nodes[k] as usize],
                s.r[g.face_nodes[kn] as usize],
            );
            let t = ro / (ro + rt);
            corr += (mot(k) - mot(kn)) * phi(e).transpose() * (t - 0.5);
        }
        predicted.push(c.gradient[f] + corr / c.area[f]);
    }
    // The correction is O(0.2) of the gradient here (radii vary 20 %), so
    // the identity is not trivially satisfied; rounding as above.
    let e = max_rel(c.contact_gradient, &predicted);
    assert!(e < 1e-13, "{e}");
    assert!(max_rel(c.contact_gradient, c.gradient) > 1e-3);
}

#[test]
fn contact_form_with_spins_sees_no_deformation_in_rigid_motion() {
    let rate = 0.25;
    let wmat = Mat2::new(0.0, -rate, rate, 0.0);
    let opts = Options {
        contact_form_spins: true,
        ..Options::default()
    };
    for s in [sheared(4), open_patch(4)] {
        let u = affine(&s, &wmat, Vec2::new(-3.0, 0.5));
        let w = vec![rate; s.x.len()];
        let mut ws = Workspace::for_scene(&s);
        let c = run(&s, &u, &w, wmat, &opts, &mut ws).unwrap();
        for f in 0..c.graph.cells() {
            // Rigid motion: the contact points of touching disks move
            // together, so every relative contact motion is zero to
            // rounding (1e-13 of rate * d).
            assert!(c.contact_gradient[f].norm() < 1e-12 * rate);
            // The vertex form still sees the material spin.
            assert!((c.material_spin(f) - rate).abs() < 1e-12 * rate);
        }
    }
}

//! Slip patterns (Kuhn (slip structures)) and deformation structures (Kuhn (particle rotations)).

mod voidcell_common;

use dem2d::geom::{frobenius, perp, Mat2, Real, Vec2};
use dem2d::graph::NONE;
use dem2d::voidcell::{deformation_ratio, slip_filter, slip_pattern, Options, SlipSense};
use dem2d::Status;
use voidcell_common::*;

#[test]
fn slip_patterns_are_traceless_unit_slips() {
    for k in 0..73 {
        let b = k as Real * 0.0873 - 3.2;
        let (c, s) = (b.cos(), b.sin());
        for (sense, dir, nrm) in [
            (SlipSense::Plus, Vec2::new(c, s), Vec2::new(s, -c)),
            (SlipSense::Minus, Vec2::new(c, -s), Vec2::new(s, c)),
        ] {
            let p = slip_pattern(b, sense);
            // libm sin/cos are correctly rounded to ~1 ulp: traceless and
            // unit norm to a few ulps.
            assert!(p.trace().abs() < 1e-15);
            assert!((frobenius(&p) - 1.0).abs() < 1e-15);
            // The outer product of a slip direction and its normal.
            assert!((p - dir * nrm.transpose()).norm() < 1e-15);
            assert!(dir.dot(&nrm).abs() < 1e-15);
        }
        // Mirror images of each other across the x axis.
        let m = Mat2::new(1.0, 0.0, 0.0, -1.0);
        let d = m * slip_pattern(b, SlipSense::Plus) * m - slip_pattern(b, SlipSense::Minus);
        assert!(d.norm() < 1e-15);
    }
}

#[test]
fn filters_of_an_affine_field() {
    let s = perturbed(10, 8, 0.1, 0.2, 3);
    let l = Mat2::new(-1.0, 0.3, 0.1, 0.6);
    let u = affine(&s, &l, Vec2::zeros());
    let w = vec![0.0; s.x.len()];
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
    let nf = c.graph.cells();
    let mut out = vec![1.0; nf];
    slip_filter(&c, 52f64.to_radians(), SlipSense::Minus, &mut out).unwrap();
    // Every cell has the mean gradient to 1e-12 (patch test): no slip.
    assert!(out.iter().all(|v| v.abs() < 1e-12));
    deformation_ratio(&c, &mut out).unwrap();
    assert!(out.iter().all(|v| (v - 1.0).abs() < 1e-12));
    assert_eq!(
        slip_filter(&c, 0.3, SlipSense::Plus, &mut out[..nf - 1]),
        Err(Status::BufferTooSmall)
    );
}

#[test]
fn slip_filter_is_the_normalised_projection_of_the_deviation() {
    let s = perturbed(10, 8, 0.1, 0.2, 4);
    let l = Mat2::new(-1.0, 0.3, 0.1, 0.6);
    let mut rng = Rng(3);
    let u: Vec<Vec2> =
        s.x.iter()
            .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 0.3)
            .collect();
    let w = vec![0.0; s.x.len()];
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
    let nf = c.graph.cells();
    let beta: Real = 0.9;
    let mut out = vec![0.0; nf];
    slip_filter(&c, beta, SlipSense::Plus, &mut out).unwrap();
    let (cb, sb) = (beta.cos(), beta.sin());
    // Kuhn (slip structures) eq. 3 with the corrected (2,2) sign, written out here.
    let phi = Mat2::new(cb * sb, -cb * cb, sb * sb, -cb * sb);
    for (f, got) in out.iter().enumerate() {
        let d = c.deviation(f);
        let want = (d[(0, 0)] * phi[(0, 0)]
            + d[(0, 1)] * phi[(0, 1)]
            + d[(1, 0)] * phi[(1, 0)]
            + d[(1, 1)] * phi[(1, 1)])
            / frobenius(&c.means.gradient);
        // Same arithmetic in another order: a few ulps of |L_i|/|L|.
        assert!((got - want).abs() < 1e-13 * (1.0 + want.abs()));
    }
    assert!(out.iter().any(|v| v.abs() > 0.1));
}

/// Two rigid regions spinning opposite ways in a deforming assembly.
#[test]
fn rotating_clusters() {
    let s = perturbed(16, 16, 0.08, 0.0, 8);
    let l = Mat2::new(-1e-3, 0.0, 0.0, 1e-3);
    let centres = [Vec2::new(4.0, 4.0), Vec2::new(11.0, 10.0)];
    let spins = [2e-3, -3e-3];
    let region = |x: &Vec2| centres.iter().position(|c| (x - c).norm() < 2.6);
    let mut rng = Rng(21);
    let mut u = Vec::new();
    let mut w = Vec::new();
    for x in &s.x {
        match region(x) {
            Some(k) => {
                u.push(l * centres[k] + perp(x - centres[k]) * spins[k]);
                w.push(spins[k]);
            }
            None => {
                u.push(l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-3);
                w.push(rng.sym() * 1e-2);
            }
        }
    }
    let inside = |c: &dem2d::voidcell::VoidCells, f: usize| -> Option<usize> {
        let g = &c.graph;
        let ks: Vec<Option<usize>> = g
            .face_range(f)
            .map(|k| region(&s.x[g.face_nodes[k] as usize]))
            .collect();
        ks[0].filter(|_| ks.iter().all(|k| *k == ks[0]))
    };
    // First pass to count the rigid cells.
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
    let nf = c.graph.cells();
    let per_region: Vec<usize> = (0..2)
        .map(|k| (0..nf).filter(|f| inside(&c, *f) == Some(k)).count())
        .collect();
    let n_rigid = per_region[0] + per_region[1];
    assert!(per_region.iter().all(|n| *n > 10));
    let mut opts = Options::default();
    // ceil((n - 0.5) / nf * nf) = n: exactly the rigid cells.
    opts.structures.rigid_fraction = (n_rigid as Real - 0.5) / nf as Real;
    opts.structures.d50 = 1.0;
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &opts, &mut ws).unwrap();
    let st = c.structures;
    assert_eq!(st.stats.rigid_cells as usize, n_rigid);
    assert_eq!(st.stats.clusters, 2);
    assert_eq!(st.stats.uniform_clusters, 2);
    for f in 0..nf {
        match inside(&c, f) {
            Some(_) => {
                // Rigid motion: |D| at rounding of the 1e-3 gradient.
                assert!(c.d_norm[f] < 1e-15);
                assert_ne!(st.cell_cluster[f], NONE);
            }
            None => assert_eq!(st.cell_cluster[f], NONE),
        }
    }
    for k in 0..2 {
        let f = (0..nf).find(|f| inside(&c, *f) == Some(k)).unwrap();
        let cl = st.clusters[st.cell_cluster[f] as usize];
        assert_eq!(cl.cells as usize, per_region[k]);
        assert_eq!(cl.spin_sign, if spins[k] > 0.0 { 1 } else { -1 });
        let area: Real = (0..nf)
            .filter(|f| inside(&c, *f) == Some(k))
            .map(|f| c.area[f])
            .sum();
        assert!((cl.area - area).abs() < 1e-12 * area);
        assert!((cl.size - (4.0 * area / core::f64::consts::PI).sqrt()).abs() < 1e-12 * cl.size);
        let val: Real = (0..nf)
            .filter(|f| inside(&c, *f) == Some(k))
            .map(|f| c.valence[f] as Real)
            .sum();
        assert!((cl.mean_valence - val / cl.cells as Real).abs() < 1e-12);
    }
    // Corner particles of rigid cells all spin with their cluster.
    assert!(st.stats.corner_particles > 0);
    assert_eq!(st.stats.spin_match_fraction, 1.0);
}

#[test]
fn valence_extremes_fastest_particles_and_d50() {
    let s = perturbed(14, 12, 0.1, 0.25, 6);
    let mut rng = Rng(8);
    let l = Mat2::new(-1e-3, 2e-4, 0.0, 1e-3);
    let u: Vec<Vec2> =
        s.x.iter()
            .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-3)
            .collect();
    let w: Vec<Real> = s.x.iter().map(|_| rng.sym()).collect();
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
    let nf = c.graph.cells();
    let mut order: Vec<usize> = (0..nf).collect();
    order.sort_by(|a, b| c.d_norm[*a].total_cmp(&c.d_norm[*b]).then(a.cmp(b)));
    let k = (0.1 * nf as Real).ceil() as usize;
    let mean =
        |s: &[usize]| s.iter().map(|f| c.valence[*f] as Real).sum::<Real>() / s.len() as Real;
    let st = c.structures.stats;
    assert!((st.low_valence - mean(&order[..k])).abs() < 1e-12);
    assert!((st.high_valence - mean(&order[nf - k..])).abs() < 1e-12);
    assert!(c.valence.iter().any(|v| *v > 3));
    // Fastest: the top 10 % of the kept particles by |spin|.
    let mut kept: Vec<usize> = (0..s.x.len())
        .filter(|v| c.graph.node_kept[*v] != 0)
        .collect();
    kept.sort_by(|a, b| w[*b].abs().total_cmp(&w[*a].abs()).then(a.cmp(b)));
    let n_fast = (0.1 * kept.len() as Real).ceil() as usize;
    let got: Vec<usize> = c.structures.fastest.iter().map(|v| *v as usize).collect();
    assert_eq!(got, kept[..n_fast].to_vec());
    // D50: area-weighted median diameter of the kept particles.
    let mut r: Vec<Real> = kept.iter().map(|v| s.r[*v]).collect();
    r.sort_by(|a, b| a.total_cmp(b));
    let total: Real = r.iter().map(|x| x * x).sum();
    let mut acc = 0.0;
    let d50 = r
        .iter()
        .find(|x| {
            acc += *x * *x;
            acc >= 0.5 * total
        })
        .unwrap()
        * 2.0;
    assert_eq!(st.d50, d50);
}

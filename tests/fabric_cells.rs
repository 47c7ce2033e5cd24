//! Void-cell and void-vector fabrics (Li et al., eqs. 8-10 and 21-23) and
//! the void-ratio and coordination identities (eqs. 11-15, Euler's
//! relation) on lattices and perturbed periodic assemblies.
//!
//! Tolerances: lattice values are means of a few hundred floating-point
//! terms of size about 1, so 1e-14 (some 50 ulps) bounds their rounding;
//! 1e-13 where a quotient of such means enters (`4 dev(T) / tr(T)`,
//! `2 (F1 - F2) / (F1 + F2)`), 1e-12 for principal angles (an `atan2` of
//! nearly cancelling differences) and for sums over all cells compared with
//! `det h`. Counts and Euler characteristics are exact.

mod voidcell_common;

use dem2d::fabric::{
    cell_fabric, cell_fabric_tensor, cell_orientation, shape_index, valence_histogram,
    void_cell_fabric, void_cell_vectors, void_statistics, void_vector_fabric,
};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::voidcell::{polygon_moments, ContactPoint, Options};
use dem2d::Status;
use std::f64::consts::PI;
use voidcell_common::*;

/// Zero motion: the geometry does not depend on it.
struct Still(Vec<Vec2>, Vec<Real>);

impl Still {
    fn of(s: &Scene) -> Still {
        Still(vec![Vec2::zeros(); s.x.len()], vec![0.0; s.x.len()])
    }
}

fn analyse<'a>(
    s: &'a Scene,
    z: &'a Still,
    ws: &'a mut Workspace,
    opts: &Options,
) -> dem2d::voidcell::VoidCells<'a> {
    run(s, &z.0, &z.1, Mat2::zeros(), opts, ws).unwrap()
}

#[test]
fn shape_index_and_cell_tensor_of_a_rectangle() {
    // An a by b rectangle: I = diag(a^3 b, a b^3) / 12, Z = diag(a^2, b^2) / 3,
    // Delta = (a - b) / (a + b) as for an ellipse, S = a b / (a + b) diag(a, b).
    let (a, b) = (3.0, 1.25);
    let p = [
        Vec2::new(0.0, 0.0),
        Vec2::new(a, 0.0),
        Vec2::new(a, b),
        Vec2::new(0.0, b),
    ];
    let (area, _, i) = polygon_moments(&p);
    let z = i * (4.0 / area);
    assert!((z - Mat2::new(a * a / 3.0, 0.0, 0.0, b * b / 3.0)).norm() < 1e-14);
    assert!((shape_index(&z) - (a - b) / (a + b)).abs() < 1e-15);
    let s = cell_fabric_tensor(area, &z);
    let want = Mat2::new(a, 0.0, 0.0, b) * (a * b / (a + b));
    assert!((s - want).norm() < 1e-14, "{s:?}");
    assert!((s.trace() - area).abs() < 1e-14);
    // Major/minor principal value ratio sqrt(Z1 / Z2) = a / b.
    assert!((s[(0, 0)] / s[(1, 1)] - a / b).abs() < 1e-14);
    assert!((cell_orientation(&z).unwrap() - Vec2::new(1.0, 0.0)).norm() < 1e-15);
    // A square and an equilateral triangle have no orientation.
    let sq = Mat2::identity() * 2.0;
    assert_eq!(shape_index(&sq), 0.0);
    assert!(cell_orientation(&sq).is_none());
    assert_eq!(cell_fabric_tensor(4.0, &sq), Mat2::identity() * 2.0);
    let t = [
        Vec2::new(0.0, 0.0),
        Vec2::new(1.0, 0.0),
        Vec2::new(0.5, 0.75f64.sqrt()),
    ];
    let (area, _, i) = polygon_moments(&t);
    assert!(shape_index(&(i * (4.0 / area))) < 1e-15);
    // Rotating the cell rotates S.
    let r = Mat2::new(0.6, -0.8, 0.8, 0.6);
    let zr = r * z * r.transpose();
    let sr = cell_fabric_tensor(a * b, &zr);
    assert!((sr - r * want * r.transpose()).norm() < 1e-14);
}

#[test]
fn lattices_give_the_cell_fabrics_of_their_cells() {
    // Square lattice: unit squares, isotropic.
    let s = square(6);
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let f = void_cell_fabric(&c).unwrap();
    assert_eq!(f.cells, 36);
    assert!((f.tensor - Mat2::identity() * 0.5).norm() < 1e-14, "{f:?}");
    assert!((f.mean_area - 1.0).abs() < 1e-14);
    assert!(f.anisotropy.magnitude < 1e-13);
    assert_eq!(f.isotropic_cells, 36);
    assert_eq!(f.orientation, Mat2::identity() * 0.5);
    // Stretched to a by b rectangles: F^s = S of one rectangle,
    // d^F = 2 (a - b) / (a + b), every cell oriented along x (d^S = 2).
    let (a, b) = (1.4, 0.9);
    let mut s = square(6);
    s.map(&Mat2::new(a, 0.0, 0.0, b));
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let f = void_cell_fabric(&c).unwrap();
    let want = Mat2::new(a, 0.0, 0.0, b) * (a * b / (a + b));
    assert!((f.tensor - want).norm() < 1e-14, "{f:?}");
    assert!((f.anisotropy.magnitude - 2.0 * (a - b) / (a + b)).abs() < 1e-13);
    assert!(f.anisotropy.direction.abs() < 1e-12);
    assert!((f.mean_shape - (a - b) / (a + b)).abs() < 1e-14);
    assert_eq!(f.isotropic_cells, 0);
    assert!((f.orientation_anisotropy.magnitude - 2.0).abs() < 1e-14);
    // Triangular lattice: equilateral triangles, isotropic to rounding.
    let s = triangular(6, 4, 1.0);
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let f = void_cell_fabric(&c).unwrap();
    let tri = 0.75f64.sqrt() / 2.0;
    assert!((f.mean_area - tri).abs() < 1e-14);
    assert!(
        f.anisotropy.magnitude < 1e-12 && f.mean_shape < 1e-12,
        "{f:?}"
    );
    assert_eq!(f.isotropic_cells, f.cells);
}

#[test]
fn void_vectors_of_a_stretched_square_lattice() {
    // Cells a by b with equal radii: the void vectors run from the edge
    // midpoints to the cell centres, (+-a/2, 0) and (0, +-b/2), equally
    // many. N^v = I/2, L^v = diag(a, b) / 4, and the fit interpolates the
    // four directions: H^v = diag(a, b) / 2, U0 = (a + b) / 4,
    // B^v = (a - b) / (a + b) along x (eqs. 21-23).
    let (a, b) = (1.4, 0.9);
    let mut s = square(6);
    s.map(&Mat2::new(a, 0.0, 0.0, b));
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let v = void_cell_vectors(&c).unwrap();
    assert_eq!(v.vectors, 4 * 36);
    assert!((v.moment - Mat2::identity() * 0.5).norm() < 1e-15);
    assert!(v.density.magnitude < 1e-14);
    assert!((v.vector_moment - Mat2::new(a, 0.0, 0.0, b) * 0.25).norm() < 1e-14);
    assert!((v.fit.a - Mat2::new(a, 0.0, 0.0, b) * 0.5).norm() < 1e-14);
    assert!((v.fit.scale - 0.25 * (a + b)).abs() < 1e-14);
    assert!((v.fit.anisotropy.magnitude - (a - b) / (a + b)).abs() < 1e-13);
    assert!(v.fit.anisotropy.direction.abs() < 1e-12);
    // Eq. 22: the fitted length along x and along y.
    assert!(((v.fit.at(Vec2::new(1.0, 0.0))).x - 0.5 * a).abs() < 1e-14);
    assert!(((v.fit.at(Vec2::new(0.0, 1.0))).y - 0.5 * b).abs() < 1e-14);
}

#[test]
fn void_vector_moment_identity_on_a_perturbed_assembly() {
    // L^v = U0 [(I + G^v)/2 + (D^v + G^v D^v)/4] holds for the least-squares
    // fit whatever the data (rounding of means of O(1000) terms).
    let s = perturbed(12, 10, 0.15, 0.2, 21);
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let v = void_cell_vectors(&c).unwrap();
    let (g, d) = (v.fit.g, v.density.tensor);
    let l = ((Mat2::identity() + g) * 0.5 + (d + g * d) * 0.25) * v.fit.scale;
    assert!((l - v.vector_moment).norm() < 1e-14 * v.vector_moment.norm());
    assert!((v.moment.trace() - 1.0).abs() < 1e-15);
    // Midpoint contact points move the vectors but keep the count.
    let opts = Options {
        contact_point: ContactPoint::Midpoint,
        ..Options::default()
    };
    let mut ws2 = Workspace::for_scene(&s);
    let z_c2 = Still::of(&s);
    let c2 = analyse(&s, &z_c2, &mut ws2, &opts);
    let v2 = void_cell_vectors(&c2).unwrap();
    assert_eq!(v2.vectors, v.vectors);
    assert!(v2.vector_moment != v.vector_moment);
}

#[test]
fn void_ratio_and_coordination_identities_on_the_torus() {
    let s = perturbed(14, 12, 0.15, 0.25, 22);
    let mut ws = Workspace::for_scene(&s);
    let z_c = Still::of(&s);
    let c = analyse(&s, &z_c, &mut ws, &Options::default());
    let st = void_statistics(&c).unwrap();
    assert!(st.periodic);
    assert!(st.nodes < st.particles, "the drop makes rattlers: {st:?}");
    // Euler on the torus, exactly.
    assert_eq!(st.euler, 0);
    // Every half-edge borders one cell: sum of valences = 2 E.
    assert_eq!(st.valence_sum, 2 * st.edges as u64);
    // Eq. 11: the cell areas tile the cell (compensated sums).
    let det = s.h().determinant();
    assert!((st.cell_area - det).abs() < 1e-13 * det);
    // Eq. 12 against the void ratio of the cell and the disks.
    let solid: Real = s.r.iter().map(|r| PI * r * r).sum();
    let e = det / solid - 1.0;
    assert!(
        (st.void_ratio() - e).abs() < 1e-13,
        "{} vs {e}",
        st.void_ratio()
    );
    let e12 = st.cells as Real / st.particles as Real * st.mean_cell_area()
        / st.mean_particle_area()
        - 1.0;
    assert!((e12 - e).abs() < 1e-13);
    // Eq. 13: N^p omega^p = N^v omega^v = 2E makes it exact.
    assert!((st.void_ratio_eq13() - e).abs() < 1e-13);
    // Euler's relation between the coordinations (Satake):
    // omega^v = 2 w / (w - 2) with w = 2E / V.
    assert!((st.cell_coordination() - st.euler_cell_coordination()).abs() < 1e-12);
    // Eqs. 14-15 by valence (the last bucket gathers valences >= 9).
    let mut count = [0u64; 10];
    let mut area = [0.0; 10];
    valence_histogram(c.valence, c.area, &mut count, &mut area).unwrap();
    assert_eq!(count.iter().sum::<u64>(), st.cells as u64);
    assert_eq!(count[..3].iter().sum::<u64>(), 0);
    let nv = st.cells as Real;
    let mut sum = 0.0;
    for k in 0..10 {
        if count[k] > 0 {
            let h = count[k] as Real / nv;
            sum += h * (area[k] / count[k] as Real) / st.mean_particle_area();
        }
    }
    let e15 = nv / st.particles as Real * sum - 1.0;
    assert!((e15 - e).abs() < 1e-13, "{e15} vs {e}");
    // With one bucket everything lands in it.
    let mut one = [0u64; 1];
    let mut one_a = [0.0; 1];
    valence_histogram(c.valence, c.area, &mut one, &mut one_a).unwrap();
    assert_eq!(one[0], st.cells as u64);
}

#[test]
fn open_patch_statistics_count_the_outer_face() {
    let s = perturbed(10, 8, 0.1, 0.0, 23);
    let o = s.open_patch();
    let mut ws = Workspace::for_scene(&o);
    let z_c = Still::of(&o);
    let c = analyse(&o, &z_c, &mut ws, &Options::default());
    let st = void_statistics(&c).unwrap();
    assert!(!st.periodic);
    // V - E + F = 2 with the outer face.
    assert_eq!(st.euler, 2);
    // The outer boundary's half-edges belong to no cell.
    let outer = c.graph.face_range(c.graph.cells()).len() as u64;
    assert_eq!(st.valence_sum + outer, 2 * st.edges as u64);
    // Eq. 11: the cells cover the area inside the outer boundary.
    assert!((st.cell_area + c.graph.outer_area).abs() < 1e-12 * st.cell_area);
}

#[test]
fn rotation_rotates_the_cell_fabrics() {
    let s = perturbed(10, 8, 0.15, 0.2, 24);
    let r = Mat2::new(0.0, -1.0, 1.0, 0.0);
    let mut t = s.clone();
    t.map(&r);
    let mut wa = Workspace::for_scene(&s);
    let z_a = Still::of(&s);
    let a = analyse(&s, &z_a, &mut wa, &Options::default());
    let mut wb = Workspace::for_scene(&t);
    let z_b = Still::of(&t);
    let b = analyse(&t, &z_b, &mut wb, &Options::default());
    let rt = |m: &Mat2| r * m * r.transpose();
    // Sums of the same cells in another order, at rounding.
    let (fa, fb) = (void_cell_fabric(&a).unwrap(), void_cell_fabric(&b).unwrap());
    assert!((fb.tensor - rt(&fa.tensor)).norm() < 1e-13 * fa.tensor.norm());
    assert!((fb.orientation - rt(&fa.orientation)).norm() < 1e-13);
    assert_eq!(fa.isotropic_cells, fb.isotropic_cells);
    let (va, vb) = (
        void_cell_vectors(&a).unwrap(),
        void_cell_vectors(&b).unwrap(),
    );
    assert!((vb.fit.a - rt(&va.fit.a)).norm() < 1e-13 * va.fit.a.norm());
    assert!((vb.moment - rt(&va.moment)).norm() < 1e-13);
    let (sa, sb) = (void_statistics(&a).unwrap(), void_statistics(&b).unwrap());
    assert_eq!(
        (sa.cells, sa.edges, sa.valence_sum),
        (sb.cells, sb.edges, sb.valence_sum)
    );
}

#[test]
fn bad_cell_input_is_refused() {
    let i = [Mat2::identity(); 2];
    assert_eq!(cell_fabric(&[1.0], &i).unwrap_err(), Status::LengthMismatch);
    assert_eq!(cell_fabric(&[], &[]).unwrap_err(), Status::LengthMismatch);
    assert_eq!(
        cell_fabric(&[1.0, 0.0], &i).unwrap_err(),
        Status::ZeroAreaCell
    );
    assert_eq!(
        cell_fabric(&[1.0, Real::NAN], &i).unwrap_err(),
        Status::NonFiniteInput
    );
    assert!(cell_fabric(&[1.0, 2.0], &i).is_ok());
    assert_eq!(
        void_vector_fabric(&[Vec2::zeros()]).unwrap_err(),
        Status::LengthMismatch
    );
    assert_eq!(
        void_vector_fabric(&[Vec2::new(1.0, Real::INFINITY)]).unwrap_err(),
        Status::NonFiniteInput
    );
    // All parallel: no two-dimensional fit.
    assert_eq!(
        void_vector_fabric(&[Vec2::new(1.0, 1.0), Vec2::new(-2.0, -2.0)]).unwrap_err(),
        Status::InvalidArgument
    );
    let (mut c, mut a) = ([0u64; 3], [0.0; 3]);
    assert_eq!(
        valence_histogram(&[3, 4], &[1.0], &mut c, &mut a).unwrap_err(),
        Status::LengthMismatch
    );
    assert_eq!(
        valence_histogram(&[3], &[1.0], &mut c[..2], &mut a).unwrap_err(),
        Status::LengthMismatch
    );
    assert_eq!(
        valence_histogram(&[3], &[1.0], &mut [], &mut []).unwrap_err(),
        Status::LengthMismatch
    );
}

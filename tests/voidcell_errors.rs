//! Bad input gives its status code, never a panic.

mod voidcell_common;

use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::Domain;
use dem2d::voidcell::{self, Motion, Options};
use dem2d::Status;
use voidcell_common::*;

/// Runs the analysis with zero motion; returns the error, if any.
fn status(s: &Scene) -> Option<Status> {
    status_with(s, &Options::default())
}

fn status_with(s: &Scene, opts: &Options) -> Option<Status> {
    let u = vec![Vec2::zeros(); s.x.len()];
    let w = vec![0.0; s.x.len()];
    let mut ws = Workspace::for_scene(s);
    run(s, &u, &w, Mat2::zeros(), opts, &mut ws).err()
}

fn good() -> Scene {
    square(4)
}

#[test]
fn the_reference_scene_is_fine() {
    assert_eq!(status(&good()), None);
}

#[test]
fn out_of_range_index() {
    let mut s = good();
    s.pairs[3] = [0, 16];
    assert_eq!(status(&s), Some(Status::IndexOutOfRange));
}

/// A hub with more contacts than the pairwise check handles (the sorted
/// path): a duplicate among them is still found, in either orientation.
#[test]
fn duplicate_contacts_at_a_hub() {
    let mut s = good();
    for k in 1..16u32 {
        s.contact(0, k, [1, 1], 0.0);
    }
    for k in 1..4u32 {
        s.contact(0, k, [-1, 1], 0.0);
    }
    // No duplicate yet: the sorted path must not report one.
    assert_ne!(status(&s), Some(Status::DuplicateContact));
    s.contact(7, 0, [-1, -1], 0.0);
    assert_eq!(status(&s), Some(Status::DuplicateContact));
}

#[test]
fn duplicate_contacts_in_either_orientation() {
    let mut s = good();
    let (p, n) = (s.pairs[5], s.shifts[5]);
    s.contact(p[0], p[1], n, 1.0);
    assert_eq!(status(&s), Some(Status::DuplicateContact));
    let mut s = good();
    // Contact 3 -> 0 across the boundary, shift [1, 0]; listed back as
    // 0 -> 3 with shift [-1, 0].
    let c = (0..s.pairs.len()).find(|c| s.shifts[*c] == [1, 0]).unwrap();
    let p = s.pairs[c];
    s.contact(p[1], p[0], [-1, 0], 0.0);
    assert_eq!(status(&s), Some(Status::DuplicateContact));
    // The same pair with another shift is a different contact.
    let mut s = good();
    s.contact(p[1], p[0], [1, 0], 0.0);
    assert_eq!(status(&s), None);
}

#[test]
fn self_contact_without_shift() {
    let mut s = good();
    s.contact(2, 2, [0, 0], 1.0);
    assert_eq!(status(&s), Some(Status::SelfContact));
}

#[test]
fn single_particle_touching_its_own_images_is_valid() {
    // One disk in a triangular cell: three loop contacts, V=1, E=3, F=2.
    let h = Mat2::new(1.0, 0.5, 0.0, 3f64.sqrt() / 2.0);
    let mut s = Scene {
        x: vec![Vec2::new(0.2, 0.3)],
        r: vec![0.5],
        pairs: vec![],
        shifts: vec![],
        forces: vec![],
        domain: Domain::Periodic(h),
    };
    for n in [[1, 0], [0, 1], [-1, 1]] {
        s.contact(0, 0, n, 1.0);
    }
    let l = Mat2::new(0.1, 0.2, 0.3, -0.1);
    let u = vec![Vec2::new(1.0, -1.0)];
    let w = vec![0.0];
    let mut ws = Workspace::for_scene(&s);
    let c = run(&s, &u, &w, l, &Options::default(), &mut ws).unwrap();
    assert_eq!(c.graph.report.cells, 2);
    for f in 0..2 {
        // Two triangles of area det h / 2, each moving affinely with L.
        assert!((c.area[f] - h.determinant() / 2.0).abs() < 1e-15);
        assert!(rel_err(&c.gradient[f], &l) < 1e-14);
    }
}

#[test]
fn non_finite_values() {
    let mut s = good();
    s.x[3].x = Real::NAN;
    assert_eq!(status(&s), Some(Status::NonFiniteInput));
    let mut s = good();
    s.r[1] = Real::INFINITY;
    assert_eq!(status(&s), Some(Status::NonFiniteInput));
    let mut s = good();
    s.forces[7] = Real::NAN;
    assert_eq!(status(&s), Some(Status::NonFiniteInput));
    let mut s = good();
    s.domain = Domain::Periodic(Mat2::new(4.0, Real::NAN, 0.0, 4.0));
    assert_eq!(status(&s), Some(Status::NonFiniteInput));
    let s = good();
    let opts = Options {
        force_threshold: Real::NAN,
        ..Options::default()
    };
    assert_eq!(status_with(&s, &opts), Some(Status::NonFiniteInput));
    // Motion, spins, cell gradient.
    let n = s.x.len();
    let mut u = vec![Vec2::zeros(); n];
    let mut w = vec![0.0; n];
    let mut ws = Workspace::for_scene(&s);
    u[2].y = Real::INFINITY;
    assert_eq!(
        run(&s, &u, &w, Mat2::zeros(), &Options::default(), &mut ws).err(),
        Some(Status::NonFiniteInput)
    );
    u[2].y = 0.0;
    w[5] = Real::NAN;
    assert_eq!(
        run(&s, &u, &w, Mat2::zeros(), &Options::default(), &mut ws).err(),
        Some(Status::NonFiniteInput)
    );
    w[5] = 0.0;
    let bad = Mat2::new(0.0, Real::NAN, 0.0, 0.0);
    assert_eq!(
        run(&s, &u, &w, bad, &Options::default(), &mut ws).err(),
        Some(Status::NonFiniteInput)
    );
}

#[test]
fn non_positive_radius_and_degenerate_cell() {
    let mut s = good();
    s.r[0] = 0.0;
    assert_eq!(status(&s), Some(Status::NonPositiveValue));
    let mut s = good();
    s.domain = Domain::Periodic(Mat2::new(4.0, 8.0, 2.0, 4.0));
    assert_eq!(status(&s), Some(Status::DegenerateCell));
    let mut s = good();
    // Left-handed cell.
    s.domain = Domain::Periodic(Mat2::new(4.0, 0.0, 0.0, -4.0));
    assert_eq!(status(&s), Some(Status::DegenerateCell));
}

#[test]
fn shifts_in_an_open_domain_and_too_large() {
    let mut s = good();
    s.domain = Domain::Open;
    assert_eq!(status(&s), Some(Status::InvalidArgument));
    let mut s = good();
    s.shifts[0] = [1 << 21, 0];
    assert_eq!(status(&s), Some(Status::InvalidArgument));
}

#[test]
fn lengths_must_agree() {
    let mut s = good();
    s.r.pop();
    assert_eq!(status(&s), Some(Status::LengthMismatch));
    let mut s = good();
    s.forces.pop();
    assert_eq!(status(&s), Some(Status::LengthMismatch));
    let mut s = good();
    s.shifts.pop();
    assert_eq!(status(&s), Some(Status::LengthMismatch));
    let s = good();
    let u = vec![Vec2::zeros(); s.x.len() - 1];
    let w = vec![0.0; s.x.len()];
    let mut ws = Workspace::for_scene(&s);
    assert_eq!(
        run(&s, &u, &w, Mat2::zeros(), &Options::default(), &mut ws).err(),
        Some(Status::LengthMismatch)
    );
}

#[test]
fn crossing_branch_vectors_are_not_planar() {
    // Both diagonals of one square of the lattice.
    let mut s = good();
    s.contact(0, 5, [0, 0], 1.0);
    assert_eq!(status(&s), None, "one diagonal is planar");
    s.contact(1, 4, [0, 0], 1.0);
    assert_eq!(status(&s), Some(Status::NonPlanarGraph));
    // A long contact across two squares.
    let mut s = good();
    s.contact(0, 6, [0, 0], 1.0);
    assert_eq!(status(&s), Some(Status::NonPlanarGraph));
    // A long contact across the periodic boundary.
    let mut s = good();
    s.contact(0, 15, [0, -1], 1.0);
    assert_eq!(status(&s), Some(Status::NonPlanarGraph));
    // Open domain: a square with both diagonals.
    let s = Scene::open(
        &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)],
        &[[0, 1], [1, 2], [2, 3], [3, 0], [0, 2], [1, 3]],
    );
    assert_eq!(status(&s), Some(Status::NonPlanarGraph));
    // Two branch vectors along one ray (collinear overlap).
    let s = Scene::open(
        &[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (1.0, 1.0)],
        &[[0, 1], [1, 2], [0, 2], [1, 3], [3, 2]],
    );
    assert_eq!(status(&s), Some(Status::NonPlanarGraph));
}

#[test]
fn zero_area_cell() {
    // Coordinates so small that the cell's cross products underflow to
    // zero: a cell of zero area with distinct edge directions.
    let t = 1e-170;
    let mut s = Scene::open(&[(0.0, 0.0), (t, 0.0), (t, t)], &[[0, 1], [1, 2], [2, 0]]);
    s.r = vec![1e-171; 3];
    assert_eq!(status(&s), Some(Status::ZeroAreaCell));
}

#[test]
fn empty_graphs() {
    let mut s = good();
    s.forces.iter_mut().for_each(|f| *f = 0.0);
    assert_eq!(status(&s), Some(Status::EmptyGraph));
    let mut s = good();
    s.pairs.clear();
    s.shifts.clear();
    s.forces.clear();
    assert_eq!(status(&s), Some(Status::EmptyGraph));
    // A periodic network that does not wrap: a lone triangle.
    let mut s = good();
    s.forces.iter_mut().for_each(|f| *f = 0.0);
    s.contact(0, 5, [0, 0], 1.0);
    let c = s.pairs.iter().position(|p| *p == [0, 1]).unwrap();
    s.forces[c] = 1.0;
    let c = s.pairs.iter().position(|p| *p == [1, 5]).unwrap();
    s.forces[c] = 1.0;
    assert_eq!(status(&s), Some(Status::EmptyGraph));
    // A horizontal ring wraps in one direction only.
    let mut s = good();
    for (c, n) in s.shifts.iter().enumerate() {
        let p = s.pairs[c];
        let row0 = p[0] < 4 && p[1] < 4 && n[1] == 0;
        s.forces[c] = if row0 { 1.0 } else { 0.0 };
    }
    assert_eq!(status(&s), Some(Status::EmptyGraph));
}

#[test]
fn workspace_and_options() {
    let s = good();
    let u = vec![Vec2::zeros(); s.x.len()];
    let w = vec![0.0; s.x.len()];
    let m = Motion {
        motion: &u,
        spins: &w,
        cell_gradient: Mat2::zeros(),
    };
    let need = voidcell::workspace_size(s.x.len(), s.pairs.len());
    let mut ws = Workspace::new(need);
    let buf = ws.bytes();
    assert_eq!(
        voidcell::analyse(&s.assembly(), &m, &Options::default(), &mut buf[..need - 8]).err(),
        Some(Status::BufferTooSmall)
    );
    assert_eq!(
        voidcell::analyse(&s.assembly(), &m, &Options::default(), &mut buf[1..]).err(),
        Some(Status::MisalignedBuffer)
    );
    let mut opts = Options::default();
    opts.structures.rigid_fraction = 1.5;
    assert_eq!(
        voidcell::analyse(&s.assembly(), &m, &opts, buf).err(),
        Some(Status::InvalidArgument)
    );
    assert!(voidcell::analyse(&s.assembly(), &m, &Options::default(), buf).is_ok());
}

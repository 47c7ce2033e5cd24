//! Void cells of a walled specimen (Li et al.): the particle
//! graph closed by the walls of a convex polygon tiles the polygon, the
//! void-ratio identities hold with the wall chain excluded, an affine
//! motion of particles and walls gives every cell the imposed gradient,
//! peeled disks lose their wall nodes, and bad specimens are refused
//! before anything is written.

mod voidcell_common;
use dem2d::fabric::{self, contact_fabric};
use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::walled::{
    self, BoundaryMotion, Closure, EdgeKind, NodeKind, Specimen, SpecimenData,
};
use dem2d::voidcell::{self, Motion, Options, VoidCells};
use dem2d::Status;
use std::f64::consts::PI;
use voidcell_common::{rel_err, Rng, Workspace};

/// A specimen owned by the test.
struct Owned {
    x: Vec<Vec2>,
    r: Vec<Real>,
    pairs: Vec<[u32; 2]>,
    forces: Vec<Real>,
    wall_pairs: Vec<[u32; 2]>,
    wall_points: Vec<Vec2>,
    wall_forces: Vec<Real>,
    vertices: Vec<Vec2>,
}

impl Owned {
    fn specimen(&self) -> Specimen<'_> {
        Specimen {
            positions: &self.x,
            radii: &self.r,
            pairs: &self.pairs,
            forces: &self.forces,
            wall_pairs: &self.wall_pairs,
            wall_points: &self.wall_points,
            wall_forces: &self.wall_forces,
            vertices: &self.vertices,
        }
    }

    /// Contacts from geometry: disk pairs that overlap, and disks that
    /// overlap a side (point at the middle of the overlap, as a scene
    /// gives it); forces proportional to the overlaps.
    fn contacts_from_geometry(&mut self) {
        let n = self.x.len();
        for i in 0..n {
            for j in i + 1..n {
                let d = (self.x[j] - self.x[i]).norm();
                let delta = self.r[i] + self.r[j] - d;
                if delta > 0.0 {
                    self.pairs.push([i as u32, j as u32]);
                    self.forces.push(delta);
                }
            }
        }
        let nv = self.vertices.len();
        for i in 0..n {
            for k in 0..nv {
                let (a, b) = (self.vertices[k], self.vertices[(k + 1) % nv]);
                let t = b - a;
                let f = ((self.x[i] - a).dot(&t) / t.norm_squared()).clamp(0.0, 1.0);
                let p = a + t * f;
                let d = (self.x[i] - p).norm();
                let delta = self.r[i] - d;
                if delta > 0.0 {
                    let nrm = (self.x[i] - p) / d;
                    self.wall_pairs.push([i as u32, k as u32]);
                    self.wall_points
                        .push(self.x[i] - nrm * (self.r[i] - 0.5 * delta));
                    self.wall_forces.push(delta);
                }
            }
        }
    }
}

const M: i32 = 6;

/// A regular hexagon filled with a triangular lattice patch of `M` rings
/// (unit spacing, 127 disks), jittered by up to 0.005, radii in
/// [0.515, 0.525): every lattice neighbour overlaps, every disk of the
/// outer ring overlaps the side 0.5 beyond its row (the six corner disks
/// two sides).
fn hexagon(seed: u64) -> Owned {
    let mut rng = Rng(seed);
    let (a1, a2) = (Vec2::new(1.0, 0.0), Vec2::new(0.5, 0.75f64.sqrt()));
    let mut x = Vec::new();
    let mut r = Vec::new();
    for i in -M..=M {
        for j in -M..=M {
            if i.abs().max(j.abs()).max((i + j).abs()) <= M {
                let jit = Vec2::new(rng.sym(), rng.sym()) * 0.0035;
                x.push(a1 * i as Real + a2 * j as Real + jit);
                r.push(0.515 + 0.01 * rng.unit());
            }
        }
    }
    let inradius = M as Real * 0.75f64.sqrt() + 0.5;
    let circ = inradius / (PI / 6.0).cos();
    let vertices = (0..6)
        .map(|k| {
            let t = PI / 3.0 * k as Real;
            Vec2::new(t.cos(), t.sin()) * circ
        })
        .collect();
    let mut s = Owned {
        x,
        r,
        pairs: vec![],
        forces: vec![],
        wall_pairs: vec![],
        wall_points: vec![],
        wall_forces: vec![],
        vertices,
    };
    s.contacts_from_geometry();
    s
}

fn polygon_area(v: &[Vec2]) -> Real {
    (0..v.len())
        .map(|k| {
            let (p, q) = (v[k], v[(k + 1) % v.len()]);
            0.5 * (p.x * q.y - q.x * p.y)
        })
        .sum()
}

fn closure_ws(s: &Specimen) -> Workspace {
    Workspace::new(walled::workspace_size(
        s.positions.len(),
        s.pairs.len(),
        s.wall_pairs.len(),
        s.vertices.len(),
    ))
}

/// Analyses the closure with the given node motion.
fn analyse<'a>(
    c: &Closure<'a>,
    u: &'a [Vec2],
    w: &'a [Real],
    ws: &'a mut Workspace,
) -> VoidCells<'a> {
    *ws = Workspace::new(voidcell::workspace_size(c.nodes(), c.pairs.len()));
    let opts = Options {
        force_threshold: c.force_threshold,
        ..Options::default()
    };
    let m = Motion {
        motion: u,
        spins: w,
        cell_gradient: Mat2::zeros(),
    };
    voidcell::analyse(&c.assembly(), &m, &opts, ws.bytes()).unwrap()
}

/// The cells of the hexagon tile it: areas positive and summing to the
/// polygon's to 1e-12, Euler's relation with the bounded faces, the cell
/// counts of the lattice (216 triangles, 36 boundary quadrilaterals, 6
/// corner cells), and the void ratio of eq. 12 and of eqs. 14-15 equal to
/// the polygon's.
#[test]
fn the_cells_of_a_hexagon_tile_it_and_give_its_void_ratio() {
    let s = hexagon(11);
    let n_p = s.x.len();
    assert_eq!(n_p, 127);
    // The outer ring: 36 disks, the 6 corner disks on two sides.
    assert_eq!(s.wall_pairs.len(), 42);
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    let rep = c.report;
    assert_eq!((rep.disks, rep.rattlers, rep.floating), (127, 0, 0));
    assert_eq!((rep.wall_contacts, rep.corner_contacts), (42, 0));
    assert_eq!(rep.boundary_nodes, 48);
    // Tags: particles first, the chain last, counter-clockwise.
    assert!((0..n_p).all(|v| c.node(v) == NodeKind::Particle));
    let corners = (n_p..c.nodes())
        .filter(|&v| c.node(v) == NodeKind::Corner)
        .count();
    assert_eq!(corners, 6);
    let chain: Vec<usize> = (0..c.pairs.len())
        .filter(|&e| c.edge(e) == EdgeKind::WallChain)
        .collect();
    assert_eq!(chain.len(), 48);
    assert_eq!(chain[0], c.contact_edges());

    let zeros = vec![Vec2::zeros(); c.nodes()];
    let spins = vec![0.0; c.nodes()];
    let mut wa = Workspace::new(8);
    let cells = analyse(&c, &zeros, &spins, &mut wa);
    let g = &cells.graph;
    assert_eq!(g.cells(), 216 + 36 + 6);
    assert_eq!(g.report.rattlers, 0);
    assert!(cells.area.iter().all(|&a| a > 0.0));
    let euler = g.report.nodes as i64 - g.report.edges as i64 + g.cells() as i64;
    assert_eq!(euler, 1);
    assert_eq!(g.report.nodes as usize, 127 + 48);

    let st = fabric::walled_statistics(&cells, &c).unwrap();
    let a_poly = polygon_area(&s.vertices);
    assert!(((st.cell_area - a_poly) / a_poly).abs() < 1e-12);
    assert!(((st.polygon_area - a_poly) / a_poly).abs() < 1e-14);
    // The outer face is the polygon, walked clockwise.
    assert!(((g.outer_area + a_poly) / a_poly).abs() < 1e-12);
    assert_eq!(st.euler, 1);
    assert_eq!((st.contacts, st.wall_contacts), (342, 42));
    assert_eq!(st.valence_sum, 2 * 342 + 2 * 42);
    let e_poly = (a_poly - st.solid_area) / st.solid_area;
    let e12 = st.void_ratio();
    assert!(e12 > 0.0 && e12 < 0.2, "e = {e12}");
    assert!((e12 - e_poly).abs() < 1e-12 * (1.0 + e_poly));
    assert!((e12 - st.polygon_void_ratio()).abs() < 1e-12);
    // Eq. 12 in its own form.
    let e12b = st.cells as Real / st.particles as Real * st.mean_cell_area()
        / st.mean_particle_area()
        - 1.0;
    assert!((e12b - e_poly).abs() < 1e-12);

    // Eqs. 14-15: grouping by contact valence reproduces eq. 12.
    let mut val = vec![0u32; g.cells()];
    fabric::walled_valences(&cells, &c, &mut val).unwrap();
    assert_eq!(val.iter().filter(|&&v| v == 3).count(), 216 + 36);
    assert_eq!(val.iter().filter(|&&v| v == 2).count(), 6);
    let (mut count, mut area) = (vec![0u64; 8], vec![0.0; 8]);
    fabric::valence_histogram(&val, cells.area, &mut count, &mut area).unwrap();
    let nv = g.cells() as Real;
    let mean_ap = st.mean_particle_area();
    let mut sum = 0.0;
    for k in 0..8 {
        if count[k] > 0 {
            let h = count[k] as Real / nv;
            sum += h * (area[k] / count[k] as Real) / mean_ap;
        }
    }
    let e15 = nv / n_p as Real * sum - 1.0;
    assert!((e15 - e_poly).abs() < 1e-12, "{e15} vs {e_poly}");
    // Eq. 13 is approximate: the cells count each wall contact twice,
    // N^v w^v = N^p w^p + N_w.
    let np_wp = st.particle_coordination() * n_p as Real;
    let nv_wv = st.cell_coordination() * nv;
    assert!((nv_wv - np_wp - 42.0).abs() < 1e-9);
    let e13 = st.void_ratio_eq13();
    assert!((e13 - ((1.0 + e12) * np_wp / nv_wv - 1.0)).abs() < 1e-12);
    assert!(
        (e13 - e12).abs() > 1e-3,
        "eq. 13 should differ: {e13} {e12}"
    );

    // Void vectors: one per contact edge of every cell; a wall contact's
    // runs from its wall node.
    let vf = fabric::walled_void_vectors(&cells, &c).unwrap();
    assert_eq!(vf.vectors as u64, st.valence_sum);
    for f in 0..g.cells() {
        for k in g.face_range(f) {
            let e = g.halfedge_contact(g.face_halfedges[k]);
            if c.edge(e) == EdgeKind::WallContact {
                // Whichever way the cell walks the edge, the contact point
                // is the wall node.
                let node = c.pairs[e][1];
                let want = cells.centroid[f] - c.positions[node as usize];
                assert!(
                    (cells.void_vectors[k] - want).norm() < 1e-12,
                    "{:?} vs {want:?}",
                    cells.void_vectors[k]
                );
            }
        }
    }
    // The contact fabric counts every wall contact once.
    let cf = contact_fabric(&c.contacts()).unwrap();
    assert_eq!(cf.contacts, 342 + 42);
}

/// Affine patch test: particles and boundary nodes moved by one
/// non-symmetric gradient about an off-centre point give every cell,
/// boundary cells included, that gradient; from the gradient and from the
/// walls' end velocities alike.
#[test]
fn an_affine_motion_of_particles_and_walls_gives_every_cell_its_gradient() {
    let s = hexagon(5);
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    let l = Mat2::new(0.3, -1.1, 0.45, -0.2);
    let centre = Vec2::new(0.7, -0.4);
    let uc = Vec2::new(0.25, 0.5);
    let field = |x: Vec2| uc + l * (x - centre);
    let u: Vec<Vec2> = s.x.iter().map(|x| field(*x)).collect();
    let w: Vec<Real> = (0..s.x.len()).map(|k| 0.01 * k as Real).collect();
    let ends: Vec<[Vec2; 2]> = (0..6)
        .map(|k| [field(s.vertices[k]), field(s.vertices[(k + 1) % 6])])
        .collect();
    for boundary in [
        BoundaryMotion::Affine {
            gradient: l,
            centre,
            centre_motion: uc,
        },
        BoundaryMotion::Ends(&ends),
    ] {
        let mut um = vec![Vec2::zeros(); c.nodes()];
        let mut wm = vec![0.0; c.nodes()];
        c.motion(&u, &w, &boundary, &mut um, &mut wm).unwrap();
        for (m, x) in um.iter().zip(c.positions) {
            assert!((m - field(*x)).norm() < 1e-13);
        }
        // Boundary nodes spin with the walls: the material spin here.
        let spin = 0.5 * (l[(1, 0)] - l[(0, 1)]);
        if let BoundaryMotion::Affine { .. } = boundary {
            assert!(wm[s.x.len()..].iter().all(|&x| x == spin));
        }
        let mut wa = Workspace::new(8);
        let cells = analyse(&c, &um, &wm, &mut wa);
        let mut worst: Real = 0.0;
        let mut boundary_cells = 0;
        for f in 0..cells.graph.cells() {
            worst = worst.max(rel_err(&cells.gradient[f], &l));
            let g = &cells.graph;
            if g.face_nodes[g.face_range(f)]
                .iter()
                .any(|&v| v as usize >= s.x.len())
            {
                boundary_cells += 1;
            }
        }
        assert_eq!(boundary_cells, 42);
        assert!(worst < 1e-12, "worst cell relative error {worst}");
        assert!(rel_err(&cells.means.gradient, &l) < 1e-13);
    }
}

/// A square with four disks: A in the bottom-left corner (two wall
/// contacts), B bottom-right (two wall contacts and A), D with one disk
/// contact (B) and one wall contact, which keeps it, and C with only a
/// wall contact, which is peeled with its wall node. The cells still tile
/// the square.
#[test]
fn a_disk_with_one_disk_and_one_wall_contact_bears_and_a_peeled_disk_loses_its_wall_node() {
    let x = vec![
        Vec2::new(1.0, 1.0), // A
        Vec2::new(3.0, 1.0), // B
        Vec2::new(2.0, 3.0), // C
        Vec2::new(3.0, 3.0), // D
    ];
    let vertices = vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(4.0, 0.0),
        Vec2::new(4.0, 4.0),
        Vec2::new(0.0, 4.0),
    ];
    let wall_pairs = vec![[0, 0], [0, 3], [1, 0], [1, 1], [2, 2], [3, 1]];
    let wall_points = vec![
        Vec2::new(1.0, 0.0),
        Vec2::new(0.0, 1.0),
        Vec2::new(3.0, 0.0),
        Vec2::new(4.0, 1.0),
        Vec2::new(2.0, 4.0),
        Vec2::new(4.0, 3.0),
    ];
    let s = Owned {
        x,
        r: vec![1.0; 4],
        pairs: vec![[0, 1], [1, 3], [2, 3]],
        // C-D carries no load.
        forces: vec![1.0, 1.0, 0.0],
        wall_pairs,
        wall_points,
        wall_forces: vec![1.0; 6],
        vertices,
    };
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    let rep = c.report;
    assert_eq!((rep.disks, rep.rattlers, rep.floating), (3, 1, 0));
    assert_eq!((rep.contacts, rep.wall_contacts), (2, 5));
    // Four corners and five wall nodes; C's (at (2, 4)) is not among them.
    assert_eq!(rep.boundary_nodes, 9);
    assert!(c.positions[4..].iter().all(|p| *p != Vec2::new(2.0, 4.0)));
    let zeros = vec![Vec2::zeros(); c.nodes()];
    let spins = vec![0.0; c.nodes()];
    let mut wa = Workspace::new(8);
    let cells = analyse(&c, &zeros, &spins, &mut wa);
    let g = &cells.graph;
    // V = 3 + 9, E = 2 + 5 + 9, F = 1 - V + E.
    assert_eq!(
        (g.report.nodes, g.report.edges, g.report.cells),
        (12, 16, 5)
    );
    assert_eq!(g.report.rattlers, 1);
    let st = fabric::walled_statistics(&cells, &c).unwrap();
    assert!((st.cell_area - 16.0).abs() < 1e-14);
    assert!(cells.area.iter().all(|&a| a > 0.0));
    // D bears: two contacts, one of them the wall's.
    assert!(g.node_kept[3] == 1 && g.node_kept[2] == 0);
    // The particle coordination counts wall contacts once: (2*2 + 5) / 4.
    assert!((st.particle_coordination() - 9.0 / 4.0).abs() < 1e-15);
    // With D-B not bearing either, D is peeled too, and so is its wall node.
    let mut s2 = s;
    s2.forces[1] = 0.0;
    let spec2 = s2.specimen();
    let mut ws2 = closure_ws(&spec2);
    let c2 = walled::close(&spec2, 0.0, ws2.bytes()).unwrap();
    assert_eq!((c2.report.disks, c2.report.rattlers), (2, 2));
    assert_eq!(c2.report.boundary_nodes, 8);
}

/// A disk in an obtuse corner of a hexagon touches one side along it and
/// the other at its end: that contact is joined to the corner, and the
/// disk closes a triangle against the walls.
#[test]
fn a_contact_beyond_the_end_of_a_side_is_joined_to_the_corner() {
    let vertices: Vec<Vec2> = (0..6)
        .map(|k| {
            let t = PI / 3.0 * k as Real;
            Vec2::new(t.cos(), t.sin()) * 2.0
        })
        .collect();
    let mut s = Owned {
        x: vec![Vec2::new(1.7, -0.3)],
        r: vec![0.45],
        pairs: vec![],
        forces: vec![],
        wall_pairs: vec![],
        wall_points: vec![],
        wall_forces: vec![],
        vertices,
    };
    s.contacts_from_geometry();
    assert_eq!(s.wall_pairs, vec![[0, 0], [0, 5]]);
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    assert_eq!(c.report.corner_contacts, 1);
    assert_eq!(c.report.boundary_nodes, 7);
    // The contact with side 0 ends at vertex 0, the first boundary node.
    assert_eq!(c.pairs[0], [0, 1]);
    let zeros = vec![Vec2::zeros(); c.nodes()];
    let spins = vec![0.0; c.nodes()];
    let mut wa = Workspace::new(8);
    let cells = analyse(&c, &zeros, &spins, &mut wa);
    assert_eq!(cells.graph.cells(), 2);
    let mut val = cells.valence.to_vec();
    val.sort();
    assert_eq!(val, [3, 8]);
    let a = polygon_area(&s.vertices);
    let st = fabric::walled_statistics(&cells, &c).unwrap();
    assert!(((st.cell_area - a) / a).abs() < 1e-14);
    assert!(cells.area.iter().all(|&x| x > 0.0));
}

/// A specimen with nothing bearing is the polygon as one cell.
#[test]
fn without_bearing_contacts_the_polygon_is_one_cell() {
    let mut s = hexagon(3);
    s.forces.iter_mut().for_each(|f| *f = 0.0);
    s.wall_forces.iter_mut().for_each(|f| *f = -1.0);
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    assert_eq!((c.report.disks, c.report.rattlers), (0, 127));
    let zeros = vec![Vec2::zeros(); c.nodes()];
    let spins = vec![0.0; c.nodes()];
    let mut wa = Workspace::new(8);
    let cells = analyse(&c, &zeros, &spins, &mut wa);
    assert_eq!(cells.graph.cells(), 1);
    let a = polygon_area(&s.vertices);
    assert!((cells.area[0] - a).abs() < 1e-12 * a);
}

/// Refused specimens: a documented status, and the workspace untouched.
#[test]
fn bad_specimens_are_refused_and_nothing_is_written() {
    let base = hexagon(7);
    let check = |s: &Owned, want: Status| {
        let spec = s.specimen();
        let mut ws = closure_ws(&spec);
        ws.bytes().fill(0xA5);
        let got = walled::close(&spec, 0.0, ws.bytes()).map(|_| ());
        assert_eq!(got, Err(want));
        assert!(ws.bytes().iter().all(|&b| b == 0xA5), "workspace written");
    };
    let edit = |f: &dyn Fn(&mut Owned)| {
        let mut s = hexagon(7);
        f(&mut s);
        s
    };
    // Clockwise.
    check(&edit(&|s| s.vertices.reverse()), Status::InvalidArgument);
    // Non-convex: a vertex pulled inside.
    check(&edit(&|s| s.vertices[2] *= 0.5), Status::InvalidArgument);
    // A star (pentagram) turns left everywhere but twice around.
    check(
        &edit(&|s| {
            s.vertices = (0..5)
                .map(|k| {
                    let t = 4.0 * PI / 5.0 * k as Real;
                    Vec2::new(t.cos(), t.sin()) * 20.0
                })
                .collect();
            s.wall_pairs.clear();
            s.wall_points.clear();
            s.wall_forces.clear();
        }),
        Status::InvalidArgument,
    );
    // Two vertices only.
    check(&edit(&|s| s.vertices.truncate(2)), Status::InvalidArgument);
    // A wall contact naming a disk or a wall out of range.
    check(
        &edit(&|s| s.wall_pairs[3][0] = s.x.len() as u32),
        Status::IndexOutOfRange,
    );
    check(&edit(&|s| s.wall_pairs[3][1] = 6), Status::IndexOutOfRange);
    // A disk-disk contact out of range.
    check(
        &edit(&|s| s.pairs[0][1] = s.x.len() as u32),
        Status::IndexOutOfRange,
    );
    // A contact point off the polygon: 0.1 inside, beyond any overlap.
    check(
        &edit(&|s| {
            let [d, _] = s.wall_pairs[5];
            let p = s.wall_points[5];
            s.wall_points[5] = p + (s.x[d as usize] - p).normalize() * 0.1;
        }),
        Status::InvalidArgument,
    );
    // A contact point on another side.
    check(
        &edit(&|s| s.wall_pairs[5][1] = (s.wall_pairs[5][1] + 3) % 6),
        Status::InvalidArgument,
    );
    // A disk outside the polygon.
    check(
        &edit(&|s| s.x[0] = Vec2::new(100.0, 0.0)),
        Status::InvalidArgument,
    );
    // Lengths, values.
    check(
        &edit(&|s| {
            s.wall_forces.pop();
        }),
        Status::LengthMismatch,
    );
    check(&edit(&|s| s.r[4] = 0.0), Status::NonPositiveValue);
    check(
        &edit(&|s| s.wall_points[0].x = Real::NAN),
        Status::NonFiniteInput,
    );
    check(&edit(&|s| s.pairs[2] = [3, 3]), Status::SelfContact);
    // The same disk and wall twice is found while sorting the boundary.
    let mut s = edit(&|_| {});
    s.wall_pairs.push(s.wall_pairs[0]);
    s.wall_points.push(s.wall_points[0]);
    s.wall_forces.push(1.0);
    let spec = s.specimen();
    let mut ws = closure_ws(&spec);
    assert_eq!(
        walled::close(&spec, 0.0, ws.bytes()).map(|_| ()),
        Err(Status::DuplicateContact)
    );
    // Too small a workspace.
    let spec = base.specimen();
    let mut ws = closure_ws(&spec);
    let n = ws.bytes().len() - 8;
    assert_eq!(
        walled::close(&spec, 0.0, &mut ws.bytes()[..n]).map(|_| ()),
        Err(Status::BufferTooSmall)
    );
    // The motion: lengths.
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    let u = vec![Vec2::zeros(); base.x.len()];
    let w = vec![0.0; base.x.len()];
    let mut um = vec![Vec2::new(7.0, 7.0); c.nodes()];
    let mut wm = vec![7.0; c.nodes()];
    let ends = vec![[Vec2::zeros(); 2]; 5];
    assert_eq!(
        c.motion(&u, &w, &BoundaryMotion::Ends(&ends), &mut um, &mut wm),
        Err(Status::LengthMismatch)
    );
    assert_eq!(
        c.motion(&u[1..], &w, &BoundaryMotion::Ends(&ends), &mut um, &mut wm),
        Err(Status::LengthMismatch)
    );
    let bad = BoundaryMotion::Affine {
        gradient: Mat2::new(Real::NAN, 0.0, 0.0, 0.0),
        centre: Vec2::zeros(),
        centre_motion: Vec2::zeros(),
    };
    assert_eq!(
        c.motion(&u, &w, &bad, &mut um, &mut wm),
        Err(Status::NonFiniteInput)
    );
    assert!(um.iter().all(|v| *v == Vec2::new(7.0, 7.0)) && wm.iter().all(|&v| v == 7.0));
}

/// From a scene: a hexagon of segments squeezed onto a loose packing (as
/// in tests/segment_walls.rs) for a few thousand steps; its wall touches
/// and pairs close the graph, and the cells tile the hexagon as the walls
/// have it.
#[test]
fn a_squeezed_scene_hexagon_is_tiled_by_its_cells() {
    use dem2d::cell::Cell;
    use dem2d::contact::LinearCoulomb;
    use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
    use dem2d::wall::Wall;
    let kn = 1.0e5;
    let model = ContactModel::LinearCoulomb(LinearCoulomb {
        kn,
        kt: kn,
        mu: 0.3,
        damping_ratio: 0.3,
    });
    let n = 90;
    let mut sc = Scene::new(
        Capacities::for_particles(n),
        StepParams::new(model),
        Cell::open_box(-7.0, -7.0, 7.0, 7.0),
    )
    .unwrap();
    let mut p = *sc.params();
    p.skin = 0.05;
    p.damping.local = 0.7;
    sc.set_params(p).unwrap();
    let rad = 5.5;
    let verts: Vec<Vec2> = (0..6)
        .map(|i| {
            let t = 2.0 * PI * (i as Real + 0.5) / 6.0;
            Vec2::new(t.cos(), t.sin()) * rad
        })
        .collect();
    for i in 0..6 {
        sc.add_wall(Wall::segment(verts[i], verts[(i + 1) % 6]).unwrap())
            .unwrap();
    }
    let mut rng = Rng(9);
    let mut added = 0;
    'rows: for row in -6..=6 {
        for col in -6..=6 {
            let x = Vec2::new(col as Real * 1.05, row as Real * 1.05);
            let r = 0.4 + 0.1 * rng.unit();
            if x.norm() + r < rad * (PI / 6.0).cos() - 0.05 {
                sc.add_disk(&Disk::at_rest(x, r, 1.0)).unwrap();
                added += 1;
                if added == n {
                    break 'rows;
                }
            }
        }
    }
    let dt = 0.05 * (PI * 0.16 / kn).sqrt();
    let area_of = |sc: &Scene| {
        let v: Vec<Vec2> = sc.walls().iter().map(|w| w.point).collect();
        polygon_area(&v)
    };
    let solid: Real = sc.radii().iter().map(|r| PI * r * r).sum();
    let rate = -5e-5 / dt;
    while solid / area_of(&sc) < 0.84 {
        let walls: Vec<Wall> = sc.walls().to_vec();
        for (k, w) in walls.iter().enumerate() {
            sc.set_wall_end_velocities(k, w.point * rate, w.end * rate)
                .unwrap();
        }
        sc.step(dt).unwrap();
    }
    for k in 0..6 {
        sc.set_wall_velocity(k, Vec2::zeros()).unwrap();
    }
    sc.run(dt, 2000).unwrap();
    let data = SpecimenData::from_scene(&sc).unwrap();
    assert!(
        data.wall_pairs.len() >= 12,
        "{} wall contacts",
        data.wall_pairs.len()
    );
    let spec = data.specimen();
    let mut ws = closure_ws(&spec);
    let c = walled::close(&spec, 0.0, ws.bytes()).unwrap();
    assert!(c.report.disks as usize > n / 2);
    let zeros = vec![Vec2::zeros(); c.nodes()];
    let spins = vec![0.0; c.nodes()];
    let mut wa = Workspace::new(8);
    let cells = analyse(&c, &zeros, &spins, &mut wa);
    let st = fabric::walled_statistics(&cells, &c).unwrap();
    let a = area_of(&sc);
    assert!(((st.cell_area - a) / a).abs() < 1e-12);
    assert!(cells.area.iter().all(|&x| x > 0.0));
    assert_eq!(st.euler, 1);
    assert!((st.void_ratio() - (a - solid) / solid).abs() < 1e-12);
    assert_eq!(st.wall_contacts as u32, c.report.wall_contacts);
}

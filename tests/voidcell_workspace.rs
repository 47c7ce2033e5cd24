//! The workspace's prior contents never reach the results: an analysis in a
//! workspace full of garbage bytes, or one left by a different analysis,
//! gives the same bits as one in a zeroed workspace; and the results of two
//! fixed assemblies match committed digests (any change of layout, sharing
//! or traversal order must leave every output bit unchanged).

mod voidcell_common;

use dem2d::geom::{Mat2, Real, Vec2};
use dem2d::graph::Domain;
use dem2d::voidcell::{ContactPoint, Options, VoidCells};
use voidcell_common::*;

/// Every output of an analysis as a list of words (floats by their bits).
fn words(c: &VoidCells) -> Vec<u64> {
    let mut w: Vec<u64> = Vec::new();
    let g = &c.graph;
    let f = |w: &mut Vec<u64>, v: Real| w.push(v.to_bits());
    let v2 = |w: &mut Vec<u64>, v: &Vec2| w.extend(v.iter().map(|x| x.to_bits()));
    let m2 = |w: &mut Vec<u64>, m: &Mat2| w.extend(m.iter().map(|x| x.to_bits()));
    let r = g.report;
    w.extend(
        [
            r.contacts_in,
            r.bearing_contacts,
            r.rattlers,
            r.floating_clusters,
            r.floating_particles,
            r.nodes,
            r.edges,
            r.cells,
        ]
        .map(u64::from),
    );
    w.extend(g.edge_contact.iter().map(|&v| v as u64));
    w.extend(g.node_kept.iter().map(|&v| v as u64));
    w.extend(g.halfedge_face.iter().map(|&v| v as u64));
    w.extend(g.face_offsets.iter().map(|&v| v as u64));
    w.extend(g.face_halfedges.iter().map(|&v| v as u64));
    w.extend(g.face_nodes.iter().map(|&v| v as u64));
    w.extend(g.face_shifts.iter().flatten().map(|&v| v as u32 as u64));
    g.face_area.iter().for_each(|&a| f(&mut w, a));
    f(&mut w, g.outer_area);
    c.area.iter().for_each(|&a| f(&mut w, a));
    c.centroid.iter().for_each(|v| v2(&mut w, v));
    w.extend(c.valence.iter().map(|&v| v as u64));
    c.inertia.iter().for_each(|m| m2(&mut w, m));
    c.gradient.iter().for_each(|m| m2(&mut w, m));
    c.contact_gradient.iter().for_each(|m| m2(&mut w, m));
    c.d_norm.iter().for_each(|&a| f(&mut w, a));
    c.corner_spin.iter().for_each(|&a| f(&mut w, a));
    c.void_vectors.iter().for_each(|v| v2(&mut w, v));
    let m = c.means;
    f(&mut w, m.area);
    m2(&mut w, &m.gradient);
    f(&mut w, m.d_norm);
    f(&mut w, m.material_spin);
    f(&mut w, m.particle_spin);
    let s = &c.structures;
    w.extend(s.cell_cluster.iter().map(|&v| v as u64));
    for cl in s.clusters {
        w.extend([cl.cells as u64, cl.spin_sign as u32 as u64]);
        f(&mut w, cl.area);
        f(&mut w, cl.size);
        f(&mut w, cl.mean_valence);
    }
    w.extend(s.fastest.iter().map(|&v| v as u64));
    let st = s.stats;
    f(&mut w, st.d50);
    w.extend(
        [
            st.rigid_cells,
            st.clusters,
            st.uniform_clusters,
            st.corner_particles,
        ]
        .map(u64::from),
    );
    f(&mut w, st.spin_match_fraction);
    f(&mut w, st.low_valence);
    f(&mut w, st.high_valence);
    w
}

/// FNV-1a over the words' bytes.
fn digest(w: &[u64]) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64;
    for b in w.iter().flat_map(|v| v.to_le_bytes()) {
        h = (h ^ b as u64).wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// A perturbed periodic lattice with a motion (affine plus fluctuation)
/// and spins.
fn periodic() -> (Scene, Vec<Vec2>, Vec<Real>, Mat2) {
    let s = perturbed(24, 20, 0.1, 0.2, 7);
    let l = Mat2::new(-1e-3, 2e-4, 0.0, 1e-3);
    let mut rng = Rng(11);
    let u =
        s.x.iter()
            .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 1e-4)
            .collect();
    let w = s.x.iter().map(|_| rng.sym() * 1e-3).collect();
    (s, u, w, l)
}

/// The same kind of lattice cut open: contacts across the periodic
/// boundary dropped (its edge particles are then peeled or bound the outer
/// face).
fn open() -> (Scene, Vec<Vec2>, Vec<Real>, Mat2) {
    let mut s = perturbed(22, 18, 0.12, 0.15, 5);
    let keep: Vec<bool> = s.shifts.iter().map(|n| *n == [0, 0]).collect();
    fn pick<T: Copy>(v: &[T], keep: &[bool]) -> Vec<T> {
        v.iter()
            .zip(keep)
            .filter(|(_, k)| **k)
            .map(|(x, _)| *x)
            .collect()
    }
    s.pairs = pick(&s.pairs, &keep);
    s.forces = pick(&s.forces, &keep);
    s.shifts = pick(&s.shifts, &keep);
    s.domain = Domain::Open;
    let mut rng = Rng(13);
    let l = Mat2::new(2e-3, -1e-3, 5e-4, -1e-3);
    let u =
        s.x.iter()
            .map(|x| l * x + Vec2::new(rng.sym(), rng.sym()) * 2e-4)
            .collect();
    let w = s.x.iter().map(|_| rng.sym() * 2e-3).collect();
    (s, u, w, l)
}

fn open_options() -> Options {
    let mut o = Options {
        contact_point: ContactPoint::Midpoint,
        contact_form_spins: true,
        ..Options::default()
    };
    o.structures.rigid_fraction = 0.5;
    o
}

/// The words of an analysis in a workspace first filled with `byte`.
fn analysed_in(
    scene: &(Scene, Vec<Vec2>, Vec<Real>, Mat2),
    opts: &Options,
    ws: &mut Workspace,
) -> Vec<u64> {
    let (s, u, w, l) = scene;
    words(&run(s, u, w, *l, opts, ws).expect("analysis"))
}

fn filled(s: &Scene, byte: u8) -> Workspace {
    let mut ws = Workspace::for_scene(s);
    ws.bytes().fill(byte);
    ws
}

#[test]
fn garbage_in_the_workspace_changes_nothing() {
    for (scene, opts) in [(periodic(), Options::default()), (open(), open_options())] {
        let zeroed = analysed_in(&scene, &opts, &mut filled(&scene.0, 0));
        for byte in [0xA5, 0xFF, 0x01, 0x80] {
            let dirty = analysed_in(&scene, &opts, &mut filled(&scene.0, byte));
            assert!(dirty == zeroed, "fill byte {byte:#x}");
        }
    }
}

#[test]
fn a_workspace_left_by_other_analyses_changes_nothing() {
    let (p, o) = (periodic(), open());
    let fresh_p = analysed_in(&p, &Options::default(), &mut filled(&p.0, 0));
    let fresh_o = analysed_in(&o, &open_options(), &mut filled(&o.0, 0));
    // One workspace large enough for both, used in turn (each run leaves
    // marks, counts and indices the next one must not read).
    let need = dem2d::voidcell::workspace_size(p.0.x.len(), p.0.pairs.len()).max(
        dem2d::voidcell::workspace_size(o.0.x.len(), o.0.pairs.len()),
    );
    let mut ws = Workspace::new(need);
    for _ in 0..2 {
        assert!(analysed_in(&p, &Options::default(), &mut ws) == fresh_p);
        assert!(analysed_in(&o, &open_options(), &mut ws) == fresh_o);
        assert!(analysed_in(&o, &Options::default(), &mut ws) != fresh_o);
    }
}

/// Digests of every output bit of the two assemblies (periodic with the
/// default options, open with midpoint contacts, spins in the contact form
/// and half the cells nearly rigid), recorded before the workspace layout
/// was changed to share memory between phases and skip zeroing.
#[test]
fn results_match_the_recorded_digests() {
    let p = periodic();
    let o = open();
    let dp = digest(&analysed_in(&p, &Options::default(), &mut filled(&p.0, 0)));
    let d_o = digest(&analysed_in(&o, &open_options(), &mut filled(&o.0, 0)));
    println!("periodic {dp:#018x} open {d_o:#018x}");
    assert_eq!(dp, PERIODIC_DIGEST, "periodic");
    assert_eq!(d_o, OPEN_DIGEST, "open");
}

const PERIODIC_DIGEST: u64 = 0xe079_7e52_0731_f383;
const OPEN_DIGEST: u64 = 0xa531_ba05_d7db_aaa0;

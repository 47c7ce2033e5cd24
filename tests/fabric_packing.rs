//! Fabric identities on a real packing: 300 polydisperse frictional disks
//! compacted in a periodic cell with `dem2d::protocol`. The stress-force-
//! fabric decomposition reproduces `Scene::stress`, and the void-ratio and
//! coordination identities hold on its void cells.

mod common;

use dem2d::fabric::{
    contact_fabric, contact_stress, stress_force_fabric, void_cell_fabric, void_cell_vectors,
    void_statistics,
};
use dem2d::geom::{Mat2, Real, Shift, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::voidcell::{self, Motion, Options};
use std::sync::OnceLock;

/// The packing's state, copied out of the scene once.
struct Packing {
    x: Vec<Vec2>,
    r: Vec<Real>,
    pairs: Vec<[u32; 2]>,
    shifts: Vec<Shift>,
    forces: Vec<[Real; 2]>,
    h: Mat2,
    thickness: Real,
    stress: Mat2,
    /// `contact_stress` of `Scene::contacts`.
    scene_contacts_stress: Mat2,
    void_ratio: Real,
}

/// Frictionless compaction to p0 = 10 (dense), then friction 0.5 and
/// equilibrium at the same pressure, as in `tests/protocol.rs`.
fn build() -> Packing {
    let (sc, _, r) = common::compacted_sample(300, 10.0, 0.5, (31, 32));
    assert!(r.converged, "{r:?}");
    let (pairs, shifts) = sc.pairs();
    Packing {
        x: sc.positions().to_vec(),
        r: sc.radii().to_vec(),
        pairs: pairs.to_vec(),
        shifts: shifts.to_vec(),
        forces: sc.pair_forces().to_vec(),
        h: sc.cell().h,
        thickness: sc.params().thickness,
        stress: sc.stress(false),
        scene_contacts_stress: contact_stress(
            &sc.contacts(),
            sc.cell().h.determinant() * sc.params().thickness,
        )
        .unwrap(),
        void_ratio: sc.void_ratio(),
    }
}

fn packing() -> &'static Packing {
    static P: OnceLock<Packing> = OnceLock::new();
    P.get_or_init(build)
}

impl Packing {
    fn contacts(&self) -> dem2d::fabric::Contacts<'_> {
        dem2d::fabric::Contacts {
            positions: &self.x,
            pairs: &self.pairs,
            shifts: &self.shifts,
            forces: &self.forces,
            domain: Domain::Periodic(self.h),
        }
    }

    fn volume(&self) -> Real {
        self.h.determinant() * self.thickness
    }
}

#[test]
fn decomposition_reproduces_the_scene_stress() {
    let p = packing();
    let c = p.contacts();
    // Same pairs, same order, same operations as `Scene::stress`.
    assert_eq!(contact_stress(&c, p.volume()).unwrap(), p.stress);
    assert_eq!(p.scene_contacts_stress, p.stress);
    let d = stress_force_fabric(&c, p.volume()).unwrap();
    assert_eq!(d.stress, p.stress);
    let s = p.stress;
    let pr = -0.5 * s.trace();
    assert!(pr > 9.0 && pr < 11.0, "pressure {pr}");
    // The identity: rounding of sums of O(1000) terms.
    assert!((d.stress_exact() - s).norm() < 1e-12 * s.norm(), "{d:?}");
    assert!((d.stress_eq2().trace() - s.trace()).abs() < 1e-12 * s.norm());
    let n = contact_fabric(&c).unwrap();
    assert!((n.moment.trace() - 1.0).abs() < 1e-15);
    assert_eq!(n, d.normal);
    // Eqs. 2 and 7. With X = D/2 + G^c + G^f^T, the error of eq. 2 is
    // exactly pre [dev J + (1 - zeta) X] + (M / V) dev(R) (module notes of
    // `fabric::sff`, tension positive with a minus): the joint products J
    // are of second order in the anisotropies (eps_sum = d^c / 2 + B^c +
    // B^f, each a magnitude of one term of X), zeta - 1 is the isotropic
    // part of the residual correlation R of contact vector and force, and
    // dev(R) its anisotropic part, which Li et al.'s simplification 1
    // neglects (a statistical, not an anisotropic, term: it falls with the
    // number of contacts).
    let dev = |m: &Mat2| m - Mat2::identity() * (0.5 * m.trace());
    let eps = 0.5 * d.normal.anisotropy.magnitude
        + d.vector.anisotropy.magnitude
        + d.force.anisotropy.magnitude;
    let x = d.normal.anisotropy.tensor * 0.5 + d.vector.g + d.force.g.transpose();
    let pre = d.prefactor();
    let m_v = d.entries as Real / d.volume;
    let err = -(dev(&d.joint) + x * (1.0 - d.zeta)) * pre - dev(&d.residual) * m_v;
    assert!((d.stress_eq2() + err - s).norm() < 1e-12 * s.norm());
    let joint = dev(&d.joint).norm() * pre / pr;
    let iso = (d.zeta - 1.0).abs() * x.norm() * pre / pr;
    let aniso = dev(&d.residual).norm() * m_v / pr;
    // Second order: the joint products have coefficients of at most 1/2
    // (star test), so |dev J| <= eps_sum^2 / 2 with room.
    assert!(joint <= 0.5 * eps * eps, "{joint} vs {eps}");
    // zeta - 1 is a few per cent (Li et al.: 1.025), times X: second order.
    assert!(iso <= 0.05 * 2.0 * eps, "{iso}");
    // The anisotropic residual correlation of 300 disks (about 600
    // contacts, forces and lengths with relative spreads near 1 and 0.3):
    // of order 0.3 / sqrt(600), about 1.2 % (1.5 % here); 3 % bounds it.
    assert!(aniso < 0.03, "{aniso}");
    let e2 = (d.stress_eq2() - s).norm() / pr;
    let e7 = (d.stress_eq7() - s).norm() / pr;
    assert!(e2 <= joint + iso + aniso + 1e-12, "{e2}");
    // Eq. 7 differs from eq. 2 by second-order terms (C^c - D/2 - G^c and
    // the missing 1 + h).
    assert!((e7 - e2).abs() <= eps * eps + d.h.abs(), "{e7} {e2}");
    // The first-order terms carry the deviator (here 9 % of p, the error
    // 1.4 %): the error is a fraction of it.
    assert!(e2 < 0.3 * dev(&s).norm() / pr, "{e2}");
    // Li et al.: zeta around 1.025, h from 0 to 0.01.
    assert!((d.zeta - 1.0).abs() < 0.1 && d.h.abs() < 0.02, "{d:?}");
}

#[test]
fn void_cells_of_the_packing_satisfy_the_identities() {
    let p = packing();
    let fnorm: Vec<Real> = p.forces.iter().map(|f| f[0]).collect();
    let asm = Assembly {
        positions: &p.x,
        radii: &p.r,
        pairs: &p.pairs,
        shifts: &p.shifts,
        forces: &fnorm,
        domain: Domain::Periodic(p.h),
    };
    let u = vec![Vec2::zeros(); p.x.len()];
    let w = vec![0.0; p.x.len()];
    let mut ws = vec![0u64; voidcell::workspace_size(p.x.len(), p.pairs.len()).div_ceil(8)];
    // SAFETY: a u64 buffer viewed as bytes.
    let bytes =
        unsafe { core::slice::from_raw_parts_mut(ws.as_mut_ptr() as *mut u8, ws.len() * 8) };
    let m = Motion {
        motion: &u,
        spins: &w,
        cell_gradient: Mat2::zeros(),
    };
    let cells = voidcell::analyse(&asm, &m, &Options::default(), bytes).unwrap();
    let st = void_statistics(&cells).unwrap();
    // Eq. 12 is the scene's void ratio (rounding of the area sums).
    assert!((st.void_ratio() - p.void_ratio).abs() < 1e-12, "{st:?}");
    // Eq. 13 and Euler's relations hold exactly on the torus.
    assert!((st.void_ratio_eq13() - p.void_ratio).abs() < 1e-12);
    assert_eq!(st.euler, 0);
    assert_eq!(st.valence_sum, 2 * st.edges as u64);
    assert!((st.cell_coordination() - st.euler_cell_coordination()).abs() < 1e-12);
    // A jammed packing: above isostatic (3 for frictional disks) among the
    // kept nodes, and cells of more than three sides on average.
    assert!(
        st.graph_coordination() > 3.0 && st.cell_coordination() > 3.0,
        "{st:?}"
    );
    let f = void_cell_fabric(&cells).unwrap();
    assert!((f.mean_area - st.mean_cell_area()).abs() < 1e-12 * f.mean_area);
    assert!((f.orientation.trace() - 1.0).abs() < 1e-14);
    assert!(f.anisotropy.magnitude < 1.0 && f.mean_shape > 0.0 && f.mean_shape < 1.0);
    let v = void_cell_vectors(&cells).unwrap();
    assert_eq!(v.vectors, st.valence_sum as usize);
    let (g, d) = (v.fit.g, v.density.tensor);
    let l = ((Mat2::identity() + g) * 0.5 + (d + g * d) * 0.25) * v.fit.scale;
    assert!((l - v.vector_moment).norm() < 1e-13 * v.vector_moment.norm());
}

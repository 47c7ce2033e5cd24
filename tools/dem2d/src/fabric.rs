//! The fabric scalars of a snapshot (Li et al.): contact-normal and force
//! anisotropies, the stress-force-fabric relation's accuracy, void-cell and
//! void-vector fabrics, and the void-ratio identities, as named values for
//! `fabric.csv` and the summaries.

use dem2d::fabric::{
    stress_force_fabric, void_cell_fabric, void_cell_vectors, void_statistics, Contacts,
};
use dem2d::geom::{Mat2, Real};
use dem2d::voidcell::VoidCells;

/// Named fabric values of the cells `vc` built from `contacts`. A group
/// whose kernel refuses the input (too few contacts, all parallel) is left
/// out. Angles are principal directions in degrees from the x axis.
pub fn scalars(vc: &VoidCells, contacts: &Contacts) -> Vec<(String, Real)> {
    let mut v: Vec<(String, Real)> = Vec::new();
    let mut put = |k: &str, x: Real| v.push((k.to_string(), x));
    let stats = void_statistics(vc).ok();
    if let Some(st) = &stats {
        put("void_ratio_cells", st.void_ratio());
        put("void_ratio_eq13", st.void_ratio_eq13());
        put("particle_coordination", st.particle_coordination());
        put("cell_coordination", st.cell_coordination());
        put("euler_cell_coordination", st.euler_cell_coordination());
        put("euler_characteristic", st.euler as Real);
        put("mean_cell_area", st.mean_cell_area());
    }
    // Only ratios and dimensionless values are reported, so any positive
    // volume serves: the area the cells cover.
    let volume = stats.map_or(1.0, |s| s.cell_area);
    if let Ok(d) = stress_force_fabric(contacts, volume) {
        let s = d.stress;
        let p = (-0.5 * s.trace()).abs().max(Real::MIN_POSITIVE);
        let dev = |m: &Mat2| (m - Mat2::identity() * (0.5 * m.trace())).norm() / p;
        put("contact_anisotropy_dc", d.normal.anisotropy.magnitude);
        put(
            "contact_direction_deg",
            d.normal.anisotropy.direction.to_degrees(),
        );
        put(
            "contact_vector_anisotropy_Bc",
            d.vector.anisotropy.magnitude,
        );
        put("force_anisotropy_Bf", d.force.anisotropy.magnitude);
        put(
            "force_direction_deg",
            d.force.anisotropy.direction.to_degrees(),
        );
        put("sff_zeta", d.zeta);
        put("sff_h", d.h);
        put("stress_deviator_over_p", dev(&s));
        put("sff_eq2_error_over_p", (d.stress_eq2() - s).norm() / p);
        put("sff_eq7_error_over_p", (d.stress_eq7() - s).norm() / p);
    }
    if let Ok(f) = void_cell_fabric(vc) {
        put("cell_fabric_anisotropy_dF", f.anisotropy.magnitude);
        put(
            "cell_fabric_direction_deg",
            f.anisotropy.direction.to_degrees(),
        );
        put(
            "cell_orientation_anisotropy_dS",
            f.orientation_anisotropy.magnitude,
        );
        put("mean_shape_index", f.mean_shape);
    }
    if let Ok(w) = void_cell_vectors(vc) {
        put("void_vector_density_anisotropy_dv", w.density.magnitude);
        put(
            "void_vector_length_anisotropy_Bv",
            w.fit.anisotropy.magnitude,
        );
        put("void_vector_mean_length_U0", w.fit.scale);
    }
    v
}

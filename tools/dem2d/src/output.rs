//! Writers: CSV series and tables, legacy VTK for ParaView.

use crate::experiment::Loading;
use crate::snapshot::Analysis;
use std::fmt::Write as _;
use std::io;
use std::path::Path;

/// Columns of `series.csv` (stress compression positive, as the papers
/// plot it).
pub const SERIES_COLUMNS: &[&str] = &[
    "increment",
    "strain_vertical",
    "strain_horizontal",
    "strain_volumetric",
    "sigma11",
    "sigma22",
    "sigma12",
    "deviator_over_p0",
    "coordination",
    "unbalanced_ratio",
    "kinetic_energy",
    "lateral_error",
    "steps",
    "converged",
];

/// The per-increment series as CSV.
pub fn series_csv(o: &Loading) -> String {
    let mut s = SERIES_COLUMNS.join(",");
    s.push('\n');
    for r in &o.series {
        let st = r.stress;
        let (s11, s22, s12) = (-st[(0, 0)], -st[(1, 1)], -st[(0, 1)]);
        let _ = writeln!(
            s,
            "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.6},{:.4e},{:.4e},{:.4e},{},{}",
            r.index,
            r.strain_vertical,
            r.strain_horizontal,
            r.strain_volumetric,
            s11,
            s22,
            s12,
            (s22 - s11) / o.run.p0,
            r.coordination,
            r.unbalanced_ratio,
            r.kinetic_energy,
            r.lateral_error,
            r.steps,
            r.converged as u8
        );
    }
    s
}

/// Columns of `cells.csv`.
pub const CELL_COLUMNS: &[&str] = &[
    "cell",
    "area",
    "cx",
    "cy",
    "valence",
    "L11",
    "L12",
    "L21",
    "L22",
    "D_ratio",
    "slip_plus",
    "slip_minus",
    "material_rotation",
    "corner_rotation",
    "cluster",
];

/// The fabric values of a snapshot as one row under their names.
pub fn fabric_csv(a: &Analysis) -> String {
    let names: Vec<&str> = a.fabric.iter().map(|(k, _)| k.as_str()).collect();
    let values: Vec<String> = a.fabric.iter().map(|(_, v)| format!("{v:.17e}")).collect();
    format!("{}\n{}\n", names.join(","), values.join(","))
}

/// The per-cell table of a snapshot.
pub fn cells_csv(a: &Analysis) -> String {
    let mut s = CELL_COLUMNS.join(",");
    s.push('\n');
    for (i, c) in a.cells.iter().enumerate() {
        let _ = writeln!(
            s,
            "{i},{:.9e},{:.9e},{:.9e},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{}",
            c.area,
            c.centroid.x,
            c.centroid.y,
            c.valence,
            c.l[(0, 0)],
            c.l[(0, 1)],
            c.l[(1, 0)],
            c.l[(1, 1)],
            c.d_ratio,
            c.slip[0],
            c.slip[1],
            c.material_rotation,
            c.corner_rotation,
            c.cluster
        );
    }
    s
}

/// Columns of `particles.csv`.
pub const PARTICLE_COLUMNS: &[&str] = &[
    "id",
    "x",
    "y",
    "radius",
    "ux",
    "uy",
    "rotation",
    "vx",
    "vy",
    "spin",
    "load_bearing",
    "fastest",
];

/// The per-particle table of a snapshot.
pub fn particles_csv(a: &Analysis) -> String {
    let st = &a.start;
    let mut s = PARTICLE_COLUMNS.join(",");
    s.push('\n');
    for i in 0..st.x.len() {
        let _ = writeln!(
            s,
            "{i},{:.9e},{:.9e},{:.9e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{},{}",
            st.x[i].x,
            st.x[i].y,
            st.r[i],
            a.displacement[i].x,
            a.displacement[i].y,
            a.rotation[i],
            st.v[i].x,
            st.v[i].y,
            st.omega[i],
            a.load_bearing[i] as u8,
            a.fastest[i] as u8
        );
    }
    s
}

/// The void cells as VTK polygons (legacy ASCII) with their fields.
pub fn cells_vtk(a: &Analysis) -> String {
    let np: usize = a.cells.iter().map(|c| c.polygon.len()).sum();
    let nc = a.cells.len();
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(
        s,
        "dem2d void cells at vertical strain {:.6e}",
        a.start.strain
    );
    let _ = writeln!(s, "ASCII\nDATASET POLYDATA\nPOINTS {np} double");
    for c in &a.cells {
        for p in &c.polygon {
            let _ = writeln!(s, "{:.9e} {:.9e} 0", p.x, p.y);
        }
    }
    let _ = writeln!(s, "POLYGONS {nc} {}", nc + np);
    let mut k = 0;
    for c in &a.cells {
        let _ = write!(s, "{}", c.polygon.len());
        for _ in &c.polygon {
            let _ = write!(s, " {k}");
            k += 1;
        }
        s.push('\n');
    }
    let _ = writeln!(s, "CELL_DATA {nc}");
    let field = |s: &mut String, name: &str, f: &dyn Fn(&crate::snapshot::CellRow) -> f64| {
        let _ = writeln!(s, "SCALARS {name} double 1\nLOOKUP_TABLE default");
        for c in &a.cells {
            let _ = writeln!(s, "{:.6e}", f(c));
        }
    };
    field(&mut s, "area", &|c| c.area);
    field(&mut s, "valence", &|c| c.valence as f64);
    field(&mut s, "D_ratio", &|c| c.d_ratio);
    field(&mut s, "slip_plus", &|c| c.slip[0]);
    field(&mut s, "slip_minus", &|c| c.slip[1]);
    field(&mut s, "material_rotation", &|c| c.material_rotation);
    field(&mut s, "cluster", &|c| c.cluster as f64);
    let _ = writeln!(s, "TENSORS L double");
    for c in &a.cells {
        let l = c.l;
        let _ = writeln!(
            s,
            "{:.6e} {:.6e} 0 {:.6e} {:.6e} 0 0 0 0",
            l[(0, 0)],
            l[(0, 1)],
            l[(1, 0)],
            l[(1, 1)]
        );
    }
    s
}

/// The particles as VTK points with radius, displacement and rotation.
pub fn particles_vtk(a: &Analysis) -> String {
    let st = &a.start;
    let n = st.x.len();
    let mut s = String::new();
    let _ = writeln!(s, "# vtk DataFile Version 3.0");
    let _ = writeln!(s, "dem2d particles at vertical strain {:.6e}", st.strain);
    let _ = writeln!(s, "ASCII\nDATASET POLYDATA\nPOINTS {n} double");
    for x in &st.x {
        let _ = writeln!(s, "{:.9e} {:.9e} 0", x.x, x.y);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    let _ = writeln!(s, "SCALARS radius double 1\nLOOKUP_TABLE default");
    for r in &st.r {
        let _ = writeln!(s, "{r:.9e}");
    }
    let _ = writeln!(s, "SCALARS rotation double 1\nLOOKUP_TABLE default");
    for r in &a.rotation {
        let _ = writeln!(s, "{r:.6e}");
    }
    let _ = writeln!(s, "SCALARS load_bearing int 1\nLOOKUP_TABLE default");
    for b in &a.load_bearing {
        let _ = writeln!(s, "{}", *b as u8);
    }
    let _ = writeln!(s, "VECTORS displacement double");
    for u in &a.displacement {
        let _ = writeln!(s, "{:.6e} {:.6e} 0", u.x, u.y);
    }
    s
}

/// Writes `text` to `dir/name`.
pub fn write(dir: &Path, name: &str, text: &str) -> io::Result<()> {
    std::fs::write(dir.join(name), text)
}

/// Writes `text` to `path` through a temporary file beside it and a
/// rename, so that a failed write never leaves a truncated file.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).map_err(|e| format!("{}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

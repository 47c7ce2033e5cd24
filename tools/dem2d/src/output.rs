//! Writers: CSV series and tables, legacy VTK for ParaView.

use crate::experiment::Loading;
use crate::snapshot::Analysis;
use std::fmt::Write as _;
use std::io::{self, Write as _};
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

/// One value of a table's row, from the row's index and item.
type Value<'a, T> = &'a dyn Fn(usize, &T) -> String;

/// A table's column: its name, whether it is written, its values.
type Column<'a, T> = (&'static str, bool, Value<'a, T>);

/// A table: the columns that are on, in order, and one row of values per
/// item (every value formatted so that it reads back to the same double).
fn table<T>(items: &[T], cols: &[Column<T>]) -> String {
    let on: Vec<_> = cols.iter().filter(|c| c.1).collect();
    let mut s = on.iter().map(|c| c.0).collect::<Vec<_>>().join(",");
    s.push('\n');
    for (i, it) in items.iter().enumerate() {
        for (k, c) in on.iter().enumerate() {
            if k > 0 {
                s.push(',');
            }
            s.push_str(&(c.2)(i, it));
        }
        s.push('\n');
    }
    s
}

/// The shortest decimal that reads back to the same double (as `%.17g`
/// does, without the noise digits).
fn g(x: f64) -> String {
    format!("{x:e}")
}

/// Columns of `cells.csv`, with whether each needs a motion (`m`), the
/// mean deformation (`d`) or the rotations (`r`); the rest are structure.
pub const CELL_COLUMNS: &[(&str, char)] = &[
    ("cell", 's'),
    ("area", 's'),
    ("cx", 's'),
    ("cy", 's'),
    ("valence", 's'),
    ("L11", 'm'),
    ("L12", 'm'),
    ("L21", 'm'),
    ("L22", 'm'),
    ("D_ratio", 'd'),
    ("slip_plus", 'd'),
    ("slip_minus", 'd'),
    ("material_rotation", 'm'),
    ("corner_rotation", 'r'),
    ("cluster", 'm'),
];

/// Whether a column needing `need` is written for `a`.
fn shown(a: &Analysis, need: char) -> bool {
    match need {
        'm' => a.motion,
        'd' => a.deformation,
        'r' => a.rotations,
        'v' => a.start.velocities,
        _ => true,
    }
}

/// The fabric values of a snapshot as one row under their names.
pub fn fabric_csv(a: &Analysis) -> String {
    let names: Vec<&str> = a.fabric.iter().map(|(k, _)| k.as_str()).collect();
    let values: Vec<String> = a.fabric.iter().map(|(_, v)| g(*v)).collect();
    format!("{}\n{}\n", names.join(","), values.join(","))
}

/// The per-cell table of a snapshot: the columns its analysis defines.
pub fn cells_csv(a: &Analysis) -> String {
    use crate::snapshot::CellRow;
    let f: [Value<CellRow>; 15] = [
        &|i, _| i.to_string(),
        &|_, c| g(c.area),
        &|_, c| g(c.centroid.x),
        &|_, c| g(c.centroid.y),
        &|_, c| c.valence.to_string(),
        &|_, c| g(c.l[(0, 0)]),
        &|_, c| g(c.l[(0, 1)]),
        &|_, c| g(c.l[(1, 0)]),
        &|_, c| g(c.l[(1, 1)]),
        &|_, c| g(c.d_ratio),
        &|_, c| g(c.slip[0]),
        &|_, c| g(c.slip[1]),
        &|_, c| g(c.material_rotation),
        &|_, c| g(c.corner_rotation),
        &|_, c| c.cluster.to_string(),
    ];
    let cols: Vec<Column<CellRow>> = CELL_COLUMNS
        .iter()
        .zip(f)
        .map(|(&(name, need), f)| (name, shown(a, need), f))
        .collect();
    table(&a.cells, &cols)
}

/// Columns of `cell_vertices.csv`.
pub const VERTEX_COLUMNS: &[&str] = &["cell", "corner", "id", "sx", "sy", "x", "y"];

/// The corners of every cell, one row each in walking order
/// (counter-clockwise): the particle's id, the image shift `(sx, sy)` of
/// the corner (it sits at the particle's position in `particles.csv` plus
/// `h (sx, sy)`), and that position.
pub fn cell_vertices_csv(a: &Analysis) -> String {
    let st = &a.start;
    let mut s = VERTEX_COLUMNS.join(",");
    s.push('\n');
    for (c, cell) in a.cells.iter().enumerate() {
        // Shifts are relative to the first corner, whose particle is in
        // the cell: the polygon is unwrapped around it.
        for (k, (&(i, n), p)) in cell.corners.iter().zip(&cell.polygon).enumerate() {
            let _ = writeln!(
                s,
                "{c},{k},{},{},{},{},{}",
                st.ids[i as usize],
                n[0],
                n[1],
                g(p.x),
                g(p.y)
            );
        }
    }
    s
}

/// Columns of `particles.csv`, with what each needs (as [`CELL_COLUMNS`];
/// `v`: velocities known).
pub const PARTICLE_COLUMNS: &[(&str, char)] = &[
    ("id", 's'),
    ("x", 's'),
    ("y", 's'),
    ("radius", 's'),
    ("ux", 'm'),
    ("uy", 'm'),
    ("rotation", 'r'),
    ("vx", 'v'),
    ("vy", 'v'),
    ("spin", 'v'),
    ("load_bearing", 's'),
    ("fastest", 'm'),
];

/// The per-particle table of a snapshot.
pub fn particles_csv(a: &Analysis) -> String {
    let st = &a.start;
    let f: [Value<u64>; 12] = [
        &|_, id| id.to_string(),
        &|i, _| g(st.x[i].x),
        &|i, _| g(st.x[i].y),
        &|i, _| g(st.r[i]),
        &|i, _| g(a.displacement[i].x),
        &|i, _| g(a.displacement[i].y),
        &|i, _| g(a.rotation[i]),
        &|i, _| g(st.v[i].x),
        &|i, _| g(st.v[i].y),
        &|i, _| g(st.omega[i]),
        &|i, _| (a.load_bearing[i] as u8).to_string(),
        &|i, _| (a.fastest[i] as u8).to_string(),
    ];
    let cols: Vec<Column<u64>> = PARTICLE_COLUMNS
        .iter()
        .zip(f)
        .map(|(&(name, need), f)| (name, shown(a, need), f))
        .collect();
    table(&st.ids, &cols)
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
            let _ = writeln!(s, "{:e} {:e} 0", p.x, p.y);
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
    if a.deformation {
        field(&mut s, "D_ratio", &|c| c.d_ratio);
        field(&mut s, "slip_plus", &|c| c.slip[0]);
        field(&mut s, "slip_minus", &|c| c.slip[1]);
    }
    if !a.motion {
        return s;
    }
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
        let _ = writeln!(s, "{:e} {:e} 0", x.x, x.y);
    }
    let _ = writeln!(s, "VERTICES {n} {}", 2 * n);
    for i in 0..n {
        let _ = writeln!(s, "1 {i}");
    }
    let _ = writeln!(s, "POINT_DATA {n}");
    let _ = writeln!(s, "SCALARS radius double 1\nLOOKUP_TABLE default");
    for r in &st.r {
        let _ = writeln!(s, "{r:e}");
    }
    if a.rotations {
        let _ = writeln!(s, "SCALARS rotation double 1\nLOOKUP_TABLE default");
        for r in &a.rotation {
            let _ = writeln!(s, "{r:.6e}");
        }
    }
    let _ = writeln!(s, "SCALARS id long 1\nLOOKUP_TABLE default");
    for id in &st.ids {
        let _ = writeln!(s, "{id}");
    }
    let _ = writeln!(s, "SCALARS load_bearing int 1\nLOOKUP_TABLE default");
    for b in &a.load_bearing {
        let _ = writeln!(s, "{}", *b as u8);
    }
    if !a.motion {
        return s;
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

/// Writes `text` to `path` through a temporary file beside it
/// (`NAME.tmp`) and a rename, so that a failed write never leaves a
/// truncated file under the final name; the error names the file.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), String> {
    write_atomic_with(path, |f| f.write_all(text.as_bytes()))
}

/// As [`write_atomic`], with the content written by `fill`.
pub fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut std::fs::File) -> io::Result<()>,
) -> Result<(), String> {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    let tmp = path.with_file_name(name);
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        fill(&mut f)?;
        f.sync_all()?;
        drop(f);
        std::fs::rename(&tmp, path)
    })();
    result.map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("writing {}: {e}", path.display())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_that_fails_midway_leaves_neither_file_nor_temporary() {
        let dir = std::env::temp_dir().join(format!("dem2d-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("slip_plus.svg");
        // As a full disk does: part of the content, then an error.
        let e = write_atomic_with(&path, |f| {
            f.write_all(b"<svg")?;
            Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"))
        })
        .unwrap_err();
        assert!(
            e.contains(&path.display().to_string()) && e.contains("no space"),
            "{e}"
        );
        assert!(std::fs::read_dir(&dir).unwrap().next().is_none());
        write_atomic(&path, "<svg/>").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "<svg/>");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

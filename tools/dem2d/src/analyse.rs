//! `dem2d analyse DUMP [DUMP2] [options]`: its arguments, and its output
//! folder, which appears complete or not at all.
//!
//! Every file is written into a staging folder beside the output folder
//! (`.NAME.partial-PID`), each through a temporary file and a rename; the
//! staging folder becomes the output folder (or its files move into an
//! existing one, with `--force`) only when all are written. A failure at
//! any point removes the staging folder, so no empty or half-written
//! output folder is left, and the error names the file.

use crate::host::{self, HostOptions, MinForce};
use crate::output;
use crate::snapshot::Analysis;
use dem2d::geom::Mat2;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The command's help.
pub const HELP: &str = "usage: dem2d analyse DUMP [DUMP2] [--out DIR] [--beta DEG]
                     [--cell-gradient L11,L12,L21,L22] [--contacts FILE]
                     [--contact-columns ID1,ID2[,FORCE]] [--min-force F|mean]
                     [--rotation-column NAME] [--every K] [--force] [--quiet]
  The void cells of a LAMMPS or LIGGGHTS text dump (dump custom: columns id,
  x y (or xu yu, xs ys, xsu ysu), radius or diameter; vx vy and omegaz
  optional; an orthogonal box or one with an xy tilt only, periodic
  (pp pp) or not). Contacts are the
  overlapping disk pairs (the overlap standing for the force), or those
  listed with --contacts. The motion is:
    two frames (the first and last of DUMP, or the first of DUMP and of
      DUMP2): the displacements between them, matched by atom id, and the
      rotations from a column of angles (theta, f_rot, f_rot[3]);
    one frame with vx vy: the velocities, with the box's velocity gradient
      fitted to them by least squares (v = c + L x), or given with
      --cell-gradient;
    one frame without velocities: none; the structure only (graph, cells,
      fabric), the motion's tables and maps are left out with a note.
  Writes into DIR (default dem2d-analysis): summary.txt, cell.csv,
  cells.csv, cell_vertices.csv, particles.csv, fabric.csv, cells.vtk,
  particles.vtk and the maps (slip_plus.svg, slip_minus.svg,
  deformation.svg, rotation.svg) the motion allows; the README lists every
  column with its units. An existing non-empty DIR is only written into
  with --force; on failure nothing is left behind.
options:
  --out DIR        the output folder
  --beta DEG       the slip-pattern angle in degrees (default 52)
  --cell-gradient L11,L12,L21,L22
                   the periodic box's velocity gradient (1/time) for a
                   single frame's velocities, instead of the fit
  --contacts FILE  the contacts of the (first) frame instead of the overlaps:
                   a LAMMPS dump local (compute property/local patom1
                   patom2 and compute pair/local force; the frame at the
                   dump's timestep) or LIGGGHTS pair/gran/local dump, or a
                   CSV file; columns id1 id2 (or patom1 patom2), optional
                   fn (or force) and sx sy (image shift of the second atom;
                   else the nearest image)
  --contact-columns ID1,ID2[,FORCE | ,FX,FY[,FZ]]
                   the names of the id and force columns of FILE (with
                   FX,FY: the normal force is the force's projection on
                   the branch vector, as for LIGGGHTS pair/gran/local)
  --min-force F|mean
                   contacts bear load when their normal force exceeds F
                   (default 0), or the mean positive force (the strong
                   network); with overlaps F is an overlap (length)
  --rotation-column NAME
                   the column of rotation angles about z (radians,
                   accumulated) for the rotations between two frames
  --every K        a time series: frames 0 and K, K and 2K, ... of DUMP, one
                   row each in DIR/series.csv (counts, box and mean
                   gradients, structure and fabric values), and summary.txt;
                   with --contacts (a dump local), each pair's contacts are
                   the frame at its first timestep
  --force          write into an existing non-empty folder
  --quiet          print nothing on success
  -h, --help       this text";

/// `dem2d analyse` with the arguments after the command name.
pub fn main(args: &[String]) -> Result<(), String> {
    let mut it = args.iter();
    let (mut force, mut quiet) = (false, false);
    let mut out: Option<PathBuf> = None;
    let mut beta = 52.0;
    let mut cell_gradient = None;
    let mut contacts: Option<PathBuf> = None;
    let mut columns: Option<Vec<String>> = None;
    let mut min_force = MinForce::Above(0.0);
    let mut angle: Option<String> = None;
    let mut every: Option<usize> = None;
    let mut files: Vec<PathBuf> = Vec::new();
    let value = |v: Option<&String>, opt: &str, what: &str| -> Result<String, String> {
        match v {
            Some(v) if !v.starts_with("--") => Ok(v.clone()),
            _ => Err(format!("analyse: {opt} needs {what}")),
        }
    };
    while let Some(a) = it.next() {
        match a.as_str() {
            "-h" | "--help" => {
                println!("{HELP}");
                return Ok(());
            }
            "--force" => force = true,
            "--quiet" => quiet = true,
            "--out" => out = Some(value(it.next(), "--out", "a folder")?.into()),
            "--beta" => {
                let v = value(it.next(), "--beta", "an angle in degrees")?;
                beta = v
                    .parse::<f64>()
                    .ok()
                    .filter(|b| b.is_finite())
                    .ok_or(format!(
                        "analyse: --beta {v}: the slip-pattern angle must be a finite number of degrees"
                    ))?;
            }
            "--cell-gradient" => {
                let v = value(it.next(), "--cell-gradient", "L11,L12,L21,L22")?;
                let l: Vec<f64> = v
                    .split(',')
                    .map(|t| t.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .ok()
                    .filter(|l: &Vec<f64>| l.len() == 4 && l.iter().all(|x| x.is_finite()))
                    .ok_or(format!(
                        "analyse: --cell-gradient {v}: four finite numbers L11,L12,L21,L22 (1/time)"
                    ))?;
                cell_gradient = Some(Mat2::new(l[0], l[1], l[2], l[3]));
            }
            "--every" => {
                let v = value(it.next(), "--every", "a frame count")?;
                every = Some(
                    v.parse()
                        .ok()
                        .filter(|k: &usize| *k > 0)
                        .ok_or(format!("analyse: --every {v}: a positive number of frames"))?,
                );
            }
            "--rotation-column" => {
                angle = Some(value(it.next(), "--rotation-column", "a column name")?)
            }
            "--contacts" => contacts = Some(value(it.next(), "--contacts", "a file")?.into()),
            "--contact-columns" => {
                let v = value(it.next(), "--contact-columns", "ID1,ID2[,FORCE]")?;
                let c: Vec<String> = v.split(',').map(|t| t.trim().to_string()).collect();
                if !(2..=5).contains(&c.len()) || c.iter().any(String::is_empty) {
                    return Err(format!(
                        "analyse: --contact-columns {v}: the two atom id columns, then optionally the normal force column or the force's FX,FY[,FZ] columns, comma-separated"
                    ));
                }
                columns = Some(c);
            }
            "--min-force" => {
                let v = value(it.next(), "--min-force", "a force or 'mean'")?;
                min_force = if v == "mean" {
                    MinForce::Mean
                } else {
                    MinForce::Above(
                        v.parse::<f64>()
                            .ok()
                            .filter(|f| f.is_finite() && *f >= 0.0)
                            .ok_or(format!(
                                "analyse: --min-force {v}: a finite force >= 0, or 'mean'"
                            ))?,
                    )
                };
            }
            s if s.starts_with('-') && s.len() > 1 => {
                return Err(format!(
                    "analyse: unknown option {s} (see dem2d analyse --help)"
                ))
            }
            s => files.push(s.into()),
        }
    }
    if files.is_empty() || files.len() > 2 {
        return Err(format!(
            "analyse: give one dump file (its first and last frames, or its only frame) or two\n{HELP}"
        ));
    }
    let dir = out.unwrap_or_else(|| PathBuf::from("dem2d-analysis"));
    check_output(&dir, force)?;
    if let Some(k) = every {
        if files.len() != 1 || cell_gradient.is_some() {
            return Err(
                "analyse: --every analyses the frames of one dump (no DUMP2 or --cell-gradient)"
                    .into(),
            );
        }
        let lists = match &contacts {
            None => None,
            Some(p) => {
                let t = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
                let mut frames = crate::contacts::parse_frames(&t, columns.as_deref())
                    .map_err(|e| format!("{}: {e}", p.display()))?;
                for (_, l) in &mut frames {
                    l.source = p.display().to_string();
                }
                Some(frames)
            }
        };
        let opts = HostOptions {
            beta,
            cell_gradient: None,
            contacts: None,
            min_force,
        };
        return series(&files[0], k, angle.as_deref(), &opts, lists, &dir, quiet);
    }
    let refs: Vec<&Path> = files.iter().map(PathBuf::as_path).collect();
    let (a, b) = host::frames(&refs, angle.as_deref())?;
    if cell_gradient.is_some() && (b.is_some() || a.v.is_none()) {
        return Err(
            "analyse: --cell-gradient is for a single frame's velocities (one frame with vx vy)"
                .into(),
        );
    }
    if columns.is_some() && contacts.is_none() {
        return Err("analyse: --contact-columns names the columns of --contacts FILE".into());
    }
    let contacts = match &contacts {
        None => None,
        Some(p) => {
            let t = std::fs::read_to_string(p).map_err(|e| format!("{}: {e}", p.display()))?;
            let mut list = crate::contacts::parse(&t, a.timestep, columns.as_deref())
                .map_err(|e| format!("{}: {e}", p.display()))?;
            list.source = p.display().to_string();
            Some(list)
        }
    };
    let given = contacts
        .as_ref()
        .map(|c| (c.rows.len(), c.forces, c.source.clone()));
    let opts = HostOptions {
        beta,
        cell_gradient,
        contacts,
        min_force,
    };
    let (mut an, label) = host::analyse_frames(&a, b.as_ref(), &opts)
        .map_err(|e| format!("{}: {e}", files[0].display()))?;
    match given {
        Some((n, forces, source)) => an.notes.push(format!(
            "contacts: the {n} listed in {source}{}",
            if forces {
                ""
            } else {
                " (no force column: each bears the force 1)"
            }
        )),
        None => an.notes.push(
            "contacts: the overlapping disk pairs, the overlap standing for the force".into(),
        ),
    }
    if an.start.min_force > 0.0 {
        an.notes.push(format!(
            "load-bearing contacts: normal force above {:e}{}",
            an.start.min_force,
            if opts.min_force == MinForce::Mean {
                " (the mean of the positive forces)"
            } else {
                ""
            }
        ));
    }
    finite(&an).map_err(|e| format!("{}: {e}", files[0].display()))?;
    let undefined: Vec<String> = an
        .fabric
        .iter()
        .filter(|(_, v)| !v.is_finite())
        .map(|(k, _)| k.clone())
        .collect();
    if !undefined.is_empty() {
        an.fabric.retain(|(_, v)| v.is_finite());
        an.notes.push(format!(
            "fabric values undefined for this packing, left out: {}",
            undefined.join(", ")
        ));
    }
    let summary = summary(&an, &label, a.id.len());
    write_all(&dir, &an, &label, beta, &summary)?;
    if !quiet {
        print!("{summary}");
    }
    Ok(())
}

/// `--every K`: frames 0 and K, K and 2K, ... of `file`, one row each in
/// `series.csv`; a pair whose analysis fails is listed in `summary.txt`.
#[allow(clippy::too_many_arguments)]
fn series(
    file: &Path,
    k: usize,
    angle: Option<&str>,
    opts: &HostOptions,
    lists: Option<Vec<(u64, crate::contacts::ContactList)>>,
    dir: &Path,
    quiet: bool,
) -> Result<(), String> {
    let frames = host::read(file, angle)?;
    if frames.len() <= k {
        return Err(format!(
            "{}: --every {k} needs more than {k} frames; the dump has {}",
            file.display(),
            frames.len()
        ));
    }
    // Per pair: the fixed columns, then the named values.
    type Row = (Vec<String>, Vec<(String, f64)>);
    let mut rows: Vec<Row> = Vec::new();
    let mut names: Vec<String> = Vec::new();
    let mut summary = String::new();
    let mut failed = 0;
    for i in (0..frames.len() - k).step_by(k) {
        let (a, b) = (&frames[i], &frames[i + k]);
        let span = format!("timesteps {} to {}", a.timestep, b.timestep);
        // The contacts of the pair's first frame, from its timestep's
        // frame of the contact dump.
        let mut o = opts.clone();
        if let Some(lists) = &lists {
            match lists.iter().position(|(ts, _)| *ts == a.timestep) {
                Some(j) => o.contacts = Some(lists[j].1.clone()),
                None => {
                    failed += 1;
                    let _ = writeln!(
                        summary,
                        "{span}: not analysed: the contact dump has no frame at timestep {}",
                        a.timestep
                    );
                    continue;
                }
            }
        }
        let an = host::analyse_frames(a, Some(b), &o).and_then(|(an, _)| {
            finite(&an)?;
            Ok(an)
        });
        let an = match an {
            Ok(an) => an,
            Err(e) => {
                failed += 1;
                let _ = writeln!(summary, "{span}: not analysed: {e}");
                continue;
            }
        };
        let [nodes, edges, cells, rattlers] = an.counts;
        let (l, c) = (an.mean_gradient, an.cell_gradient);
        let time = |f: &crate::dump::Frame| f.time.map_or(String::new(), |t| format!("{t:e}"));
        let fixed = vec![
            a.timestep.to_string(),
            b.timestep.to_string(),
            time(a),
            time(b),
            a.id.len().to_string(),
            nodes.to_string(),
            rattlers.to_string(),
            edges.to_string(),
            cells.to_string(),
            format!("{:e}", c[(0, 0)]),
            format!("{:e}", c[(0, 1)]),
            format!("{:e}", c[(1, 0)]),
            format!("{:e}", c[(1, 1)]),
            format!("{:e}", l[(0, 0)]),
            format!("{:e}", l[(0, 1)]),
            format!("{:e}", l[(1, 0)]),
            format!("{:e}", l[(1, 1)]),
            (an.deformation as u8).to_string(),
        ];
        let named: Vec<(String, f64)> = an
            .structures
            .iter()
            .chain(&an.fabric)
            .filter(|(_, v)| v.is_finite())
            .cloned()
            .collect();
        for (n, _) in &named {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
        let _ = writeln!(
            summary,
            "{span}: {nodes} load-bearing ({rattlers} rattlers), {edges} contacts, {cells} void cells, mean gradient [[{:.4e}, {:.4e}], [{:.4e}, {:.4e}]]",
            l[(0, 0)],
            l[(0, 1)],
            l[(1, 0)],
            l[(1, 1)]
        );
        rows.push((fixed, named));
    }
    if rows.is_empty() {
        return Err(format!(
            "{}: no pair of frames could be analysed:\n{summary}",
            file.display()
        ));
    }
    let mut csv = SERIES_COLUMNS.join(",");
    for n in &names {
        csv.push(',');
        csv.push_str(n);
    }
    csv.push('\n');
    for (fixed, named) in &rows {
        csv.push_str(&fixed.join(","));
        for n in &names {
            csv.push(',');
            if let Some((_, v)) = named.iter().find(|(m, _)| m == n) {
                let _ = write!(csv, "{v:e}");
            }
        }
        csv.push('\n');
    }
    let head = format!(
        "{}: {} frames, {} pairs every {k} frames, {} analysed{}\n",
        file.display(),
        frames.len(),
        rows.len() + failed,
        rows.len(),
        if failed > 0 {
            format!(", {failed} not (below)")
        } else {
            String::new()
        }
    );
    let summary = head + &summary;
    staged(dir, |stage| {
        for (n, text) in [("series.csv", &csv), ("summary.txt", &summary)] {
            output::write_atomic(&stage.join(n), text).map_err(|e| {
                e.replace(
                    &stage.join(n).display().to_string(),
                    &dir.join(n).display().to_string(),
                )
            })?;
        }
        Ok(vec!["series.csv", "summary.txt"])
    })?;
    if !quiet {
        print!("{summary}");
    }
    Ok(())
}

/// The fixed columns of the `--every` time series (then the structure and
/// fabric values under their names; an empty field where a pair has none).
pub const SERIES_COLUMNS: &[&str] = &[
    "timestep_start",
    "timestep_end",
    "time_start",
    "time_end",
    "particles",
    "load_bearing",
    "rattlers",
    "contacts",
    "cells",
    "box_L11",
    "box_L12",
    "box_L21",
    "box_L22",
    "mean_L11",
    "mean_L12",
    "mean_L21",
    "mean_L22",
    "mean_deformation",
];

/// Refuses an analysis with a non-finite value in a written column (a
/// motion so large that the gradients overflow), before anything is
/// written.
pub(crate) fn finite(an: &Analysis) -> Result<(), String> {
    let bad = |what: &str, k: usize| {
        Err(format!(
            "the analysis overflows ({what} {k} is not finite): the motion is too large to analyse"
        ))
    };
    for (k, c) in an.cells.iter().enumerate() {
        let mut v = vec![c.area, c.centroid.x, c.centroid.y];
        if an.motion {
            v.extend(c.l.iter().copied());
            v.extend([c.material_rotation, c.corner_rotation]);
        }
        if an.deformation {
            v.extend([c.d_ratio, c.slip[0], c.slip[1]]);
        }
        if !v.iter().all(|x| x.is_finite()) {
            return bad("cell", k);
        }
    }
    for (k, u) in an.displacement.iter().enumerate() {
        if !(u.x.is_finite() && u.y.is_finite() && an.rotation[k].is_finite()) {
            return bad("particle", k);
        }
    }
    Ok(())
}

/// Refuses an existing non-empty output folder without `--force`, before
/// any work.
fn check_output(dir: &Path, force: bool) -> Result<(), String> {
    if dir.exists() {
        if !dir.is_dir() {
            return Err(format!(
                "output folder {} exists and is not a folder",
                dir.display()
            ));
        }
        let empty = std::fs::read_dir(dir)
            .map(|mut d| d.next().is_none())
            .map_err(|e| format!("{}: {e}", dir.display()))?;
        if !empty && !force {
            return Err(format!(
                "output folder {} exists and is not empty; pass --force to write over it or choose another with --out",
                dir.display()
            ));
        }
    }
    Ok(())
}

/// The summary: what was analysed, the counts, the notes, the structure
/// and fabric values.
fn summary(an: &Analysis, label: &str, n: usize) -> String {
    let [nodes, edges, cells, rattlers] = an.counts;
    let mut s = format!(
        "{n} particles, {label}: {nodes} load-bearing ({rattlers} rattlers), {edges} contacts, {cells} void cells\n"
    );
    if an.motion {
        let l = an.mean_gradient;
        let _ = writeln!(
            s,
            "    mean {} gradient of the cells [[{:.6e}, {:.6e}], [{:.6e}, {:.6e}]]",
            if an.velocities {
                "velocity"
            } else {
                "displacement"
            },
            l[(0, 0)],
            l[(0, 1)],
            l[(1, 0)],
            l[(1, 1)]
        );
    }
    for note in &an.notes {
        let _ = writeln!(s, "    note: {note}");
    }
    for (k, v) in &an.structures {
        let _ = writeln!(s, "    {k} = {v:.4}");
    }
    for line in crate::fabric_lines(an) {
        let _ = writeln!(s, "{line}");
    }
    s
}

/// A folder that is removed, with the parents created for it, unless it
/// is kept.
struct Staging {
    path: PathBuf,
    created_top: Option<PathBuf>,
    keep: bool,
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.keep {
            let _ = std::fs::remove_dir_all(&self.path);
            if let Some(top) = &self.created_top {
                let _ = std::fs::remove_dir_all(top);
            }
        }
    }
}

/// The first missing folder on the way to `dir` (the one to remove again).
fn first_missing(dir: &Path) -> Option<PathBuf> {
    let mut top = None;
    let mut p = Some(dir);
    while let Some(q) = p {
        if q.as_os_str().is_empty() || q.exists() {
            break;
        }
        top = Some(q.to_path_buf());
        p = q.parent();
    }
    top
}

/// Writes every output of `an` into `dir`, all or nothing.
fn write_all(
    dir: &Path,
    an: &Analysis,
    label: &str,
    beta: f64,
    summary: &str,
) -> Result<(), String> {
    staged(dir, |stage| {
        write_files(stage, dir, an, label, beta, summary)
    })
}

/// Runs `fill` on a staging folder beside `dir`, which then becomes `dir`
/// (or whose files, named by `fill`'s result, move into an existing
/// `dir`); on failure nothing is left.
fn staged(
    dir: &Path,
    fill: impl FnOnce(&Path) -> Result<Vec<&'static str>, String>,
) -> Result<(), String> {
    // An existing folder by its real name (`--out .` has none of its own).
    let real = match std::fs::canonicalize(dir) {
        Ok(p) => p,
        Err(_) => dir.to_path_buf(),
    };
    let parent = match real.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = real
        .file_name()
        .ok_or(format!("{}: not a folder name", dir.display()))?
        .to_string_lossy()
        .into_owned();
    let created_top = first_missing(&parent);
    let path = parent.join(format!(".{name}.partial-{}", std::process::id()));
    let mut staging = Staging {
        path: path.clone(),
        created_top,
        keep: false,
    };
    std::fs::create_dir_all(&path).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let names = fill(&path)?;
    // All written: the staging folder becomes the output folder, or its
    // files move into the existing one.
    if !dir.exists() {
        std::fs::rename(&path, dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    } else {
        for n in &names {
            std::fs::rename(path.join(n), dir.join(n))
                .map_err(|e| format!("writing {}: {e}", dir.join(n).display()))?;
        }
    }
    staging.keep = !path.exists();
    Ok(())
}

/// The files of the analysis into `stage`, errors naming them under
/// `dir`; returns their names.
fn write_files(
    stage: &Path,
    dir: &Path,
    an: &Analysis,
    label: &str,
    beta: f64,
    summary: &str,
) -> Result<Vec<&'static str>, String> {
    let mut names = Vec::new();
    let renamed = |e: String, n: &str| {
        e.replace(
            &stage.join(n).display().to_string(),
            &dir.join(n).display().to_string(),
        )
    };
    let mut put = |n: &'static str, text: &str| -> Result<(), String> {
        output::write_atomic(&stage.join(n), text).map_err(|e| renamed(e, n))?;
        names.push(n);
        Ok(())
    };
    let (h, o, l) = (an.start.h, an.start.origin, an.cell_gradient);
    put(
        "cell.csv",
        &format!(
            "h11,h12,h21,h22,periodic,xlo,ylo,L11,L12,L21,L22\n{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e},{:e}\n",
            h[(0, 0)],
            h[(0, 1)],
            h[(1, 0)],
            h[(1, 1)],
            an.start.periodic as u8,
            o.x,
            o.y,
            l[(0, 0)],
            l[(0, 1)],
            l[(1, 0)],
            l[(1, 1)]
        ),
    )?;
    put("cells.csv", &output::cells_csv(an))?;
    put("cell_vertices.csv", &output::cell_vertices_csv(an))?;
    put("particles.csv", &output::particles_csv(an))?;
    put("fabric.csv", &output::fabric_csv(an))?;
    put("cells.vtk", &output::cells_vtk(an))?;
    put("particles.vtk", &output::particles_vtk(an))?;
    put("summary.txt", summary)?;
    // The maps draw the box from its corner.
    let mut m = an.clone();
    for c in &mut m.cells {
        for p in &mut c.polygon {
            *p -= o;
        }
    }
    for x in &mut m.start.x {
        *x -= o;
    }
    let mut chart = |n: &'static str, draw: &dyn Fn(&Path) -> Result<(), String>| {
        let tmp = stage.join(format!("{n}.tmp"));
        draw(&tmp)
            .and_then(|()| std::fs::rename(&tmp, stage.join(n)).map_err(|e| e.to_string()))
            .map_err(|e| format!("writing {}: {e}", dir.join(n).display()))?;
        names.push(n);
        Ok::<(), String>(())
    };
    if m.deformation {
        chart("slip_plus.svg", &|p| {
            crate::charts::cell_map(
                &m,
                &|c| m.cells[c].slip[0],
                &format!("Slip deviations beta+ = {beta} deg, {label}"),
                p,
            )
        })?;
        chart("slip_minus.svg", &|p| {
            crate::charts::cell_map(
                &m,
                &|c| m.cells[c].slip[1],
                &format!("Slip deviations beta- = {beta} deg, {label}"),
                p,
            )
        })?;
        chart("deformation.svg", &|p| {
            crate::charts::cell_map(
                &m,
                &|c| m.cells[c].d_ratio,
                &format!("|D_i| / |D|, {label}"),
                p,
            )
        })?;
    }
    if m.rotations {
        chart("rotation.svg", &|p| crate::charts::spin_map(&m, p))?;
    }
    Ok(names)
}

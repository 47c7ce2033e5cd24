//! `dem2d analyse` on dumps as other codes write them: a single frame with
//! or without velocities, two frames, a box whose corner is not at the
//! origin, and the refusals (malformed dumps, bad options, a gas), which
//! must name what is wrong and leave no output folder behind.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dem2d() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dem2d"))
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-analyse-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `dem2d analyse` with `args`.
fn analyse(args: &[&str]) -> Output {
    dem2d().arg("analyse").args(args).output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A CSV file as a header and rows of named fields.
fn csv(path: &Path) -> (Vec<String>, Vec<HashMap<String, f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|v| v.parse::<f64>().unwrap()).collect();
            assert_eq!(v.len(), head.len(), "{}", path.display());
            head.iter().cloned().zip(v).collect()
        })
        .collect();
    (head, rows)
}

/// The box corner of the test dumps: not the origin.
const LO: [f64; 2] = [-3.0, 2.0];
/// Lattice columns and rows.
const M: usize = 12;
const N: usize = 12;

/// A slightly perturbed triangular lattice of slightly overlapping unit
/// disks in a periodic box at `LO`, stretched by `scale`, each atom with a
/// velocity `L (x - LO) + (0.3, 0)` when `l` is given. Atom ids are
/// `3 k + 7` (not row numbers).
fn lattice(timestep: u64, scale: [f64; 2], l: Option<[f64; 4]>) -> String {
    let (w, h) = (M as f64, N as f64 * 3f64.sqrt() / 2.0);
    let mut seed = 12345u64;
    let mut jitter = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e-4
    };
    let mut t = format!(
        "ITEM: TIMESTEP\n{timestep}\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp pp\n{:?} {:?}\n{:?} {:?}\n-0.5 0.5\n",
        M * N,
        LO[0],
        LO[0] + w * scale[0],
        LO[1],
        LO[1] + h * scale[1]
    );
    t += if l.is_some() {
        "ITEM: ATOMS id type x y z radius vx vy omegaz\n"
    } else {
        "ITEM: ATOMS id type x y z radius\n"
    };
    for j in 0..N {
        for i in 0..M {
            let k = j * M + i;
            let x = LO[0] + ((i as f64 + 0.5 * (j % 2) as f64 + 0.25) + jitter()) * scale[0];
            let y = LO[1] + ((j as f64 + 0.5) * 3f64.sqrt() / 2.0 + jitter()) * scale[1];
            t += &format!("{} 1 {x:?} {y:?} 0 0.5005", 3 * k + 7);
            if let Some(l) = l {
                let (dx, dy) = (x - LO[0], y - LO[1]);
                t += &format!(
                    " {:?} {:?} 0.01",
                    l[0] * dx + l[1] * dy + 0.3,
                    l[2] * dx + l[3] * dy
                );
            }
            t.push('\n');
        }
    }
    t
}

#[test]
fn a_single_frame_without_velocities_gives_its_structure() {
    let dir = tmp("structure");
    let dump = dir.join("one.dump");
    let text = lattice(100, [1.0, 1.0], None);
    std::fs::write(&dump, &text).unwrap();
    let out = dir.join("out");
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(
        summary.contains("structure only") && summary.contains("note: no motion"),
        "{summary}"
    );
    let (ch, cells) = csv(&out.join("cells.csv"));
    assert_eq!(ch, ["cell", "area", "cx", "cy", "valence"]);
    assert_eq!(cells.len(), 2 * M * N);
    // The particles keep the dump's ids and exact positions.
    let (_, parts) = csv(&out.join("particles.csv"));
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(9)
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(parts.len(), rows.len());
    for (p, r) in parts.iter().zip(&rows) {
        assert_eq!(
            (p["id"], p["x"], p["y"], p["radius"]),
            (r[0], r[2], r[3], r[5])
        );
        assert_eq!(p["load_bearing"], 1.0);
    }
    for f in [
        "fabric.csv",
        "cells.vtk",
        "particles.vtk",
        "cell.csv",
        "cell_vertices.csv",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    for f in [
        "slip_plus.svg",
        "slip_minus.svg",
        "deformation.svg",
        "rotation.svg",
    ] {
        assert!(!out.join(f).exists(), "{f}");
    }
    // Every cell corner is a particle's position plus its image shift.
    let (_, cell) = csv(&out.join("cell.csv"));
    let (w, h) = (cell[0]["h11"], cell[0]["h22"]);
    assert_eq!((cell[0]["xlo"], cell[0]["ylo"]), (LO[0], LO[1]));
    let at: HashMap<u64, (f64, f64)> = parts
        .iter()
        .map(|p| (p["id"] as u64, (p["x"], p["y"])))
        .collect();
    let (_, corners) = csv(&out.join("cell_vertices.csv"));
    assert_eq!(corners.len(), 3 * cells.len());
    let mut shifted = 0;
    for c in &corners {
        let (x, y) = at[&(c["id"] as u64)];
        assert!((x + w * c["sx"] - c["x"]).abs() < 1e-12, "{c:?}");
        assert!((y + h * c["sy"] - c["y"]).abs() < 1e-12, "{c:?}");
        shifted += (c["sx"] != 0.0 || c["sy"] != 0.0) as usize;
    }
    assert!(shifted > 0, "the lattice wraps around the box");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every cell's gradient is `e` (the patch test), in `out/cells.csv`.
fn every_cell_has(out: &Path, e: [f64; 4], tol: f64) -> Vec<HashMap<String, f64>> {
    let (_, cells) = csv(&out.join("cells.csv"));
    assert_eq!(cells.len(), 2 * M * N);
    for c in &cells {
        for (k, name) in ["L11", "L12", "L21", "L22"].iter().enumerate() {
            assert!((c[*name] - e[k]).abs() < tol, "{name}: {c:?}");
        }
    }
    cells
}

#[test]
fn a_single_frame_with_velocities_uses_the_affine_part_they_imply() {
    let dir = tmp("velocities");
    let l = [1e-3, 4e-4, 0.0, -2e-3];
    let dump = dir.join("v.dump");
    std::fs::write(&dump, lattice(100, [1.0, 1.0], Some(l))).unwrap();
    let out = dir.join("out");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(o.stdout.is_empty());
    // The fitted gradient makes the cells across the box's edges right too.
    let cells = every_cell_has(&out, l, 1e-12);
    for c in &cells {
        // An affine field: every cell deforms as the mean.
        assert!((c["D_ratio"] - 1.0).abs() < 1e-9, "{c:?}");
        assert!(c["slip_plus"].abs() < 1e-9);
    }
    let (_, cell) = csv(&out.join("cell.csv"));
    assert!((cell[0]["L12"] - l[1]).abs() < 1e-12);
    for f in ["slip_plus.svg", "deformation.svg", "rotation.svg"] {
        let s = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(s.trim_end().ends_with("</svg>"), "{f}");
    }
    let (ph, _) = csv(&out.join("particles.csv"));
    assert!(ph.contains(&"spin".to_string()) && ph.contains(&"vx".to_string()));

    // Velocities without a deformation (a translation): no ratios of
    // rounding, the motion's columns without D_ratio and the slip filters.
    let dump = dir.join("t.dump");
    std::fs::write(&dump, lattice(100, [1.0, 1.0], Some([0.0; 4]))).unwrap();
    let out = dir.join("out-t");
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (ch, _) = csv(&out.join("cells.csv"));
    assert!(
        ch.contains(&"L11".to_string()) && !ch.contains(&"D_ratio".to_string()),
        "{ch:?}"
    );
    assert!(!out.join("slip_plus.svg").exists());
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(summary.contains("note: the mean deformation"), "{summary}");

    // A given box gradient replaces the fit.
    let out = dir.join("out-g");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--cell-gradient",
        "0,0,0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("given with --cell-gradient"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn two_frames_give_the_imposed_deformation_in_a_box_off_the_origin() {
    let dir = tmp("two");
    let e = [1.5e-3, -2.0e-3];
    let dump = dir.join("run.dump");
    let text = lattice(100, [1.0, 1.0], None) + &lattice(200, [1.0 + e[0], 1.0 + e[1]], None);
    std::fs::write(&dump, text).unwrap();
    let out = dir.join("out");
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    every_cell_has(&out, [e[0], 0.0, 0.0, e[1]], 1e-12);
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("from timestep 100 to 200"), "{summary}");
    assert!(summary.contains("no rotation angle column"), "{summary}");
    assert!(!out.join("rotation.svg").exists());
    assert!(out.join("slip_plus.svg").exists());

    // An existing output folder is refused without --force and written
    // into with it.
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("--force"));
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("partial"))
        .collect();
    assert!(left.is_empty(), "{left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `dem2d analyse` on `text` into a folder that must not appear; returns
/// the message.
fn refused(name: &str, text: &str, extra: &[&str]) -> String {
    let dir = tmp(name);
    let dump = dir.join(format!("{name}.dump"));
    std::fs::write(&dump, text).unwrap();
    let out = dir.join("out").join("deeper");
    let o = analyse(
        &[
            &[dump.to_str().unwrap(), "--out", out.to_str().unwrap()],
            extra,
        ]
        .concat(),
    );
    assert!(!o.status.success());
    assert!(
        !dir.join("out").exists(),
        "{name}: an output folder was left behind"
    );
    let e = stderr(&o);
    assert!(!e.contains("panicked"), "{e}");
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 1, "{name}: {names:?}");
    let _ = std::fs::remove_dir_all(&dir);
    e
}

#[test]
fn malformed_dumps_are_refused_with_file_line_and_field() {
    let good = lattice(100, [1.0, 1.0], None);
    let e = refused("dup", &good.replacen("\n10 1 ", "\n7 1 ", 1), &[]);
    assert!(
        e.contains("dup.dump: line 11, column 1 'id': atom id 7 appears twice"),
        "{e}"
    );
    let e = refused("nan", &good.replacen(" 0 0.5005\n", " 0 nan\n", 1), &[]);
    assert!(
        e.contains("nan.dump: line 10, column 6 'radius'") && e.contains("not finite"),
        "{e}"
    );
    let huge = good.replacen(
        "NUMBER OF ATOMS\n144\n",
        "NUMBER OF ATOMS\n1000000000000\n",
        1,
    );
    let e = refused("huge", &huge, &[]);
    assert!(
        e.contains("huge.dump: line 154") && e.contains("after 144 of the 1000000000000"),
        "{e}"
    );
    let e = refused("cols", &good.replacen(" 0 0.5005\n", " 0\n", 1), &[]);
    assert!(
        e.contains("cols.dump: line 10: 5 values") && e.contains("names 6 columns"),
        "{e}"
    );
    let e = refused("trunc", &good[..good.len() / 2], &[]);
    assert!(e.contains("trunc.dump: line "), "{e}");
    // Finite but so large that the analysis would overflow: refused, no
    // NaN written.
    let v = lattice(100, [1.0, 1.0], Some([1e-3, 0.0, 0.0, -1e-3]));
    let mut lines: Vec<String> = v.lines().map(String::from).collect();
    let mut row: Vec<&str> = lines[9].split(' ').collect();
    row[6] = "1e308";
    lines[9] = row.join(" ");
    let e = refused("vast", &(lines.join("\n") + "\n"), &[]);
    assert!(
        e.contains("vast.dump") && e.contains("too large to analyse"),
        "{e}"
    );
}

#[test]
fn bad_options_and_a_gas_are_refused_with_what_to_do() {
    let good = lattice(100, [1.0, 1.0], None);
    let e = refused("beta", &good, &["--beta", "nan"]);
    assert!(
        e.contains("--beta nan") && e.contains("finite number of degrees"),
        "{e}"
    );
    let e = refused("opt", &good, &["--checkpoint-every", "3"]);
    assert!(e.contains("unknown option --checkpoint-every"), "{e}");
    let e = refused("grad", &good, &["--cell-gradient", "1,2,3"]);
    assert!(e.contains("--cell-gradient 1,2,3"), "{e}");
    // Disks far apart: no load-bearing network.
    let gas = good.replace(" 0 0.5005\n", " 0 0.2\n");
    let e = refused("gas", &gas, &[]);
    assert!(
        e.contains("gas.dump") && e.contains("EmptyGraph") && e.contains("a gas"),
        "{e}"
    );

    let help = analyse(&["--help"]);
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).starts_with("usage: dem2d analyse"));
    // The other commands refuse options that are not theirs.
    let o = dem2d().args(["run", "--beta", "30"]).output().unwrap();
    assert!(!o.status.success() && stderr(&o).contains("unknown option --beta"));
    let o = dem2d().args(["scene", "--out", "x"]).output().unwrap();
    assert!(!o.status.success() && stderr(&o).contains("--out is not an option of dem2d scene"));
    assert!(!Path::new("x").exists());
    // An option's missing value is not taken from the next option.
    let o = dem2d().args(["run", "--out", "--quiet"]).output().unwrap();
    assert!(!o.status.success() && stderr(&o).contains("--out needs a folder"));
    assert!(!Path::new("--quiet").exists());
}

#[test]
fn a_failed_write_names_the_file_and_leaves_no_staging_folder() {
    let dir = tmp("write");
    let dump = dir.join("one.dump");
    std::fs::write(&dump, lattice(100, [1.0, 1.0], None)).unwrap();
    let out = dir.join("out");
    // A folder where a table should go: its rename fails.
    std::fs::create_dir_all(out.join("cells.csv").join("x")).unwrap();
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--force",
    ]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains(&out.join("cells.csv").display().to_string()),
        "{e}"
    );
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn listed_contacts_replace_the_overlaps_and_a_force_threshold_thins_them() {
    let dir = tmp("contacts");
    let text = lattice(100, [1.0, 1.0], None);
    let dump = dir.join("one.dump");
    std::fs::write(&dump, &text).unwrap();
    // The overlapping pairs by the nearest image, with forces 1, 2 and 3
    // in turn.
    let p: Vec<Vec<f64>> = text
        .lines()
        .skip(9)
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (w, h) = (M as f64, N as f64 * 3f64.sqrt() / 2.0);
    let (mut csv, mut local, mut vectors) = (String::from("id1,id2,fn\n"), Vec::new(), Vec::new());
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let (mut dx, mut dy) = (p[b][2] - p[a][2], p[b][3] - p[a][3]);
            dx -= w * (dx / w).round();
            dy -= h * (dy / h).round();
            if dx.hypot(dy) < p[a][5] + p[b][5] {
                let f = 1 + local.len() % 3;
                csv += &format!("{},{},{f}\n", p[a][0], p[b][0]);
                local.push(format!("{} {} {f}", p[a][0], p[b][0]));
                // The force on the first atom: normal (away from the second)
                // plus a tangential part that must not count.
                let d = dx.hypot(dy);
                let (nx, ny) = (-dx / d, -dy / d);
                let (fx, fy) = (f as f64 * nx - 0.7 * ny, f as f64 * ny + 0.7 * nx);
                vectors.push(format!("{} {} {fx:?} {fy:?} 0", p[a][0], p[b][0]));
            }
        }
    }
    assert_eq!(local.len(), 3 * M * N);
    let list = dir.join("c.csv");
    std::fs::write(&list, &csv).unwrap();
    let out = dir.join("all");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--contacts",
        list.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("432 contacts, 288 void cells"),
        "{summary}"
    );
    assert!(summary.contains("the 432 listed in"), "{summary}");

    // A LAMMPS dump local with its own column names and a force
    // threshold: the contacts of force 2 and 3, two thirds of them.
    let ldump = dir.join("pairs.local");
    std::fs::write(
        &ldump,
        format!(
            "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n{}\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ENTRIES c_p[1] c_p[2] c_f\n{}\n",
            local.len(),
            local.join("\n")
        ),
    )
    .unwrap();
    let strong = |min: &str, out: &str| {
        let out = dir.join(out);
        analyse(&[
            dump.to_str().unwrap(),
            "--contacts",
            ldump.to_str().unwrap(),
            "--contact-columns",
            "c_p[1],c_p[2],c_f",
            "--min-force",
            min,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    let o = strong("1.5", "strong");
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("288 contacts, 144 void cells"),
        "{summary}"
    );
    assert!(summary.contains("normal force above 1.5e0"), "{summary}");
    // LIGGGHTS pair/gran/local: force components, the normal force their
    // projection on the branch.
    let gran = dir.join("gran.local");
    std::fs::write(
        &gran,
        format!(
            "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ENTRIES\n{}\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ENTRIES c_g[7] c_g[8] c_g[10] c_g[11] c_g[12]\n{}\n",
            vectors.len(),
            vectors.join("\n")
        ),
    )
    .unwrap();
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--contacts",
        gran.to_str().unwrap(),
        "--contact-columns",
        "c_g[7],c_g[8],c_g[10],c_g[11],c_g[12]",
        "--min-force",
        "1.5",
        "--out",
        dir.join("gran").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout);
    assert!(
        summary.contains("288 contacts, 144 void cells"),
        "{summary}"
    );
    // Above the mean (2), a third of a lattice's contacts: no network,
    // explained.
    let o = strong("mean", "mean");
    let e = stderr(&o);
    assert!(
        !o.status.success() && e.contains("EmptyGraph") && e.contains("--min-force"),
        "{e}"
    );
    assert!(!dir.join("mean").exists());

    // An atom the frame does not have: the contact file and its line.
    let bad = dir.join("bad.csv");
    std::fs::write(&bad, csv.replacen("\n7,", "\n99999,", 1)).unwrap();
    let out = dir.join("bad");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--contacts",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && !out.exists());
    assert!(
        stderr(&o).contains("bad.csv: line 2: atom 99999 is not in the frame"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `text` (one frame) with a `theta` column: `theta(k)` for row `k`.
fn with_theta(text: &str, theta: impl Fn(usize) -> f64) -> String {
    let mut out = String::new();
    for (k, l) in text.lines().enumerate() {
        out += l;
        if l.starts_with("ITEM: ATOMS") {
            out += " theta";
        } else if k >= 9 {
            out += &format!(" {:?}", theta(k - 9));
        }
        out.push('\n');
    }
    out
}

#[test]
fn two_frames_with_rotation_angles_give_the_rotations() {
    let dir = tmp("rotations");
    let a = with_theta(&lattice(100, [1.0, 1.0], None), |k| 0.5 * k as f64);
    let b = with_theta(&lattice(200, [1.001, 0.999], None), |k| {
        0.5 * k as f64 + if k % 2 == 0 { 1e-3 } else { -2e-3 }
    });
    let dump = dir.join("run.dump");
    std::fs::write(&dump, a + &b).unwrap();
    let out = dir.join("out");
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (_, parts) = csv(&out.join("particles.csv"));
    for (k, p) in parts.iter().enumerate() {
        let want = if k % 2 == 0 { 1e-3 } else { -2e-3 };
        assert!((p["rotation"] - want).abs() < 1e-12, "{p:?}");
    }
    let (ch, _) = csv(&out.join("cells.csv"));
    assert!(ch.contains(&"corner_rotation".to_string()));
    assert!(out.join("rotation.svg").exists());
    // A named column that is not there.
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--out",
        dir.join("none").to_str().unwrap(),
        "--rotation-column",
        "c_orient",
    ]);
    assert!(
        !o.status.success()
            && stderr(&o).contains("line 9 (ITEM: ATOMS): no rotation column 'c_orient'"),
        "{}",
        stderr(&o)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn every_k_frames_give_one_time_series() {
    let dir = tmp("every");
    // Four frames stretched by 1e-3 more each in x; the third a gas (its
    // disks shrunk), so the pairs that start from it fail and are listed.
    let frame = |i: usize| lattice(100 * i as u64, [1.0 + 1e-3 * i as f64, 1.0], None);
    let gas = frame(2).replace(" 0 0.5005\n", " 0 0.2\n");
    let dump = dir.join("run.dump");
    std::fs::write(&dump, frame(0) + &frame(1) + &gas + &frame(3)).unwrap();
    let out = dir.join("series");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--every",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // Pairs (0, 1) and (1, 2) start from packings; (2, 3) from the gas.
    assert_eq!(rows.len(), 2, "{text}");
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    assert_eq!(
        (rows[0][col("timestep_start")], rows[1][col("timestep_end")]),
        ("0", "200")
    );
    let e0: f64 = rows[0][col("mean_L11")].parse().unwrap();
    assert!((e0 - 1e-3).abs() < 1e-9, "{e0}");
    assert_eq!(rows[0][col("cells")], "288");
    assert!(head.contains(&"void_ratio_cells"));
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(
        summary.contains("3 pairs every 1 frames, 2 analysed, 1 not"),
        "{summary}"
    );
    assert!(
        summary.contains("timesteps 200 to 300: not analysed") && summary.contains("EmptyGraph"),
        "{summary}"
    );
    assert!(!out.join("cells.csv").exists());
    // With the contacts of a dump local, one frame per pair's start: the
    // pair whose start has none is listed.
    let mut local = String::new();
    for ts in [0, 100] {
        let rows = contact_rows(&frame(0));
        local += &format!(
            "ITEM: TIMESTEP\n{ts}\nITEM: NUMBER OF ENTRIES\n{}\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ENTRIES patom1 patom2\n{}\n",
            rows.len(),
            rows.join("\n")
        );
    }
    let ldump = dir.join("pairs.local");
    std::fs::write(&ldump, local).unwrap();
    let out = dir.join("listed");
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--every",
        "1",
        "--contacts",
        ldump.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(
        summary.contains("3 pairs every 1 frames, 2 analysed"),
        "{summary}"
    );
    assert!(
        summary.contains("the contact dump has no frame at timestep 200"),
        "{summary}"
    );
    let o = analyse(&[
        dump.to_str().unwrap(),
        "--every",
        "4",
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && stderr(&o).contains("--every 4 needs more than 4 frames"));
    assert!(!dir.join("x").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

/// `text` (one frame of `lattice`) in a box tilted by `tilt` (a whole
/// number of lattice spacings, so the lattice is periodic in it too), then
/// sheared by `gamma` (positions and tilt), as LAMMPS writes a triclinic
/// box (`BOX BOUNDS xy xz yz` with the bounding box).
fn sheared(text: &str, tilt: f64, gamma: f64) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let b = |k: usize| -> Vec<f64> { lines[k].split(' ').map(|v| v.parse().unwrap()).collect() };
    let (x, y) = (b(5), b(6));
    let xy = tilt + gamma * (y[1] - y[0]);
    let mut out = lines[..4].join("\n");
    out += &format!(
        "\nITEM: BOX BOUNDS xy xz yz pp pp pp\n{:?} {:?} {xy:?}\n{:?} {:?} 0\n-0.5 0.5 0\n{}\n",
        x[0] + xy.min(0.0),
        x[1] + xy.max(0.0),
        y[0],
        y[1],
        lines[8]
    );
    for l in &lines[9..] {
        let mut t: Vec<String> = l.split(' ').map(String::from).collect();
        let (px, py): (f64, f64) = (t[2].parse().unwrap(), t[3].parse().unwrap());
        t[2] = format!("{:?}", px + gamma * (py - y[0]));
        out += &t.join(" ");
        out.push('\n');
    }
    out
}

#[test]
fn a_sheared_triclinic_box_gives_the_imposed_shear() {
    let dir = tmp("triclinic");
    let dump = dir.join("shear.dump");
    let base = lattice(100, [1.0, 1.0], None);
    let later = lattice(200, [1.0, 1.0], None);
    // A box tilted by three spacings (rows outside it are wrapped in),
    // then sheared by 2e-3.
    std::fs::write(
        &dump,
        sheared(&base, 3.0, 0.0) + &sheared(&later, 3.0, 2e-3),
    )
    .unwrap();
    let out = dir.join("out");
    let o = analyse(&[dump.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    every_cell_has(&out, [0.0, 2e-3, 0.0, 0.0], 1e-12);
    let (_, cell) = csv(&out.join("cell.csv"));
    assert_eq!((cell[0]["h11"], cell[0]["h12"]), (M as f64, 3.0));
    let (_, parts) = csv(&out.join("particles.csv"));
    let (h12, h22) = (cell[0]["h12"], cell[0]["h22"]);
    for p in &parts {
        // Inside the tilted box: 0 <= s < 1 in its own coordinates.
        let sy = (p["y"] - LO[1]) / h22;
        let sx = (p["x"] - LO[0] - h12 * sy) / M as f64;
        assert!(
            (0.0..1.0).contains(&sx) && (0.0..1.0).contains(&sy),
            "{p:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The overlapping pairs of a `lattice` frame (nearest image) as `id1 id2`.
fn contact_rows(text: &str) -> Vec<String> {
    let p: Vec<Vec<f64>> = text
        .lines()
        .skip(9)
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    let (w, h) = (M as f64, N as f64 * 3f64.sqrt() / 2.0);
    let mut rows = Vec::new();
    for a in 0..p.len() {
        for b in a + 1..p.len() {
            let (mut dx, mut dy) = (p[b][2] - p[a][2], p[b][3] - p[a][3]);
            dx -= w * (dx / w).round();
            dy -= h * (dy / h).round();
            if dx.hypot(dy) < p[a][5] + p[b][5] {
                rows.push(format!("{} {}", p[a][0], p[b][0]));
            }
        }
    }
    rows
}

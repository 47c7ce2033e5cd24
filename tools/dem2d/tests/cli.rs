//! The command end to end on a tiny scene, and its refusals.

use std::path::{Path, PathBuf};
use std::process::Command;

const TINY: &str = r#"
seed = 3
[particles]
count = 120
[loading]
increment = 2e-5
final_strain = 2e-4
[snapshots]
strains = [2e-5]
interval = 4e-5
"#;

fn dem2d() -> Command {
    Command::new(env!("CARGO_BIN_EXE_dem2d"))
}

/// `dem2d run SCENE --quiet --out OUT` followed by `extra`, run to its end.
fn run_scene(scene: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    dem2d()
        .args([
            "run",
            scene.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .args(extra)
        .output()
        .unwrap()
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    for r in &rows {
        assert_eq!(r.len(), head.len(), "{}", path.display());
    }
    (head, rows)
}

#[test]
fn a_tiny_scene_runs_end_to_end_and_its_outputs_parse() {
    let dir = tmp("run");
    let scene = dir.join("tiny.toml");
    std::fs::write(&scene, TINY).unwrap();
    let out = dir.join("out");
    assert!(run_scene(&scene, &out, &[]).status.success());
    let (head, rows) = csv(&out.join("series.csv"));
    assert_eq!(head[0], "increment");
    // Row 0 is the starting state, then one row per increment.
    assert_eq!(rows.len(), 11);
    let sv = head.iter().position(|h| h == "strain_vertical").unwrap();
    for (k, r) in rows.iter().enumerate() {
        // The vertical strain follows the program.
        assert_eq!(r[0], k as f64);
        assert!((r[sv] - 2e-5 * k as f64).abs() < 1e-12);
    }
    let snap = out.join("snapshot_0.0020pct");
    let (ch, cells) = csv(&snap.join("cells.csv"));
    assert_eq!(ch[1], "area");
    assert!(!cells.is_empty());
    let (_, parts) = csv(&snap.join("particles.csv"));
    assert_eq!(parts.len(), 120);
    // The fabric values: one row under their names; on the torus Euler's
    // relation and the void-ratio identities (Li et al., eqs. 12-13) hold to
    // rounding, and the stress-force-fabric relation (eq. 2) reproduces
    // the stress to a fraction of the pressure.
    let (fh, fv) = csv(&snap.join("fabric.csv"));
    assert_eq!(fv.len(), 1);
    let get = |k: &str| {
        fv[0][fh
            .iter()
            .position(|h| h == k)
            .unwrap_or_else(|| panic!("{k}"))]
    };
    assert_eq!(get("euler_characteristic"), 0.0);
    assert!((get("void_ratio_cells") - get("void_ratio_eq13")).abs() < 1e-12);
    assert!((get("cell_coordination") - get("euler_cell_coordination")).abs() < 1e-12);
    assert!(get("void_ratio_cells") > 0.0 && get("void_ratio_cells") < 0.5);
    assert!(get("sff_eq2_error_over_p") < 0.1, "{fh:?} {fv:?}");
    assert!((0.0..=2.0).contains(&get("contact_anisotropy_dc")));
    // The velocity field of the loading increment after the snapshot start.
    let (vh, vcells) = csv(&snap.join("velocity/cells.csv"));
    assert_eq!(vh, ch);
    assert!(!vcells.is_empty());
    let summary = std::fs::read_to_string(out.join("summary.txt")).unwrap();
    assert!(summary.contains("mean velocity gradient"), "{summary}");
    assert!(summary.contains("fabric: contact anisotropy"), "{summary}");
    let (vfh, _) = csv(&snap.join("velocity/fabric.csv"));
    assert_eq!(vfh, fh);
    let vtk = std::fs::read_to_string(snap.join("cells.vtk")).unwrap();
    assert!(vtk.starts_with("# vtk DataFile Version 3.0\n"));
    let polys = vtk
        .lines()
        .find(|l| l.starts_with("POLYGONS "))
        .and_then(|l| l.split(' ').nth(1))
        .and_then(|n| n.parse::<usize>().ok())
        .unwrap();
    assert_eq!(polys, cells.len());
    let pv = std::fs::read_to_string(snap.join("particles.vtk")).unwrap();
    assert!(pv.contains("POINTS 120 double"));
    for f in [
        "stress_strain.svg",
        "snapshot_0.0020pct/slip_plus.svg",
        "snapshot_0.0020pct/slip_minus.svg",
        "snapshot_0.0020pct/deformation.svg",
        "snapshot_0.0020pct/rotation.svg",
    ] {
        let s = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            s.contains("<svg") && s.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    // The same state as a LAMMPS dump, and an affinely deformed copy of
    // it: `dem2d analyse` must give every cell exactly the imposed
    // gradient (the patch test, through files and contact detection).
    let (_, cell) = csv(&snap.join("cell.csv"));
    let side = [cell[0][0], cell[0][3]];
    assert_eq!((cell[0][1], cell[0][2], cell[0][4]), (0.0, 0.0, 1.0));
    let e = [1.5e-3, -2.0e-3];
    let dump = |scale: [f64; 2]| {
        let mut t = format!(
            "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n{}\nITEM: BOX BOUNDS pp pp pp\n0 {:.17e}\n0 {:.17e}\n-0.5 0.5\nITEM: ATOMS id x y z radius\n",
            parts.len(),
            side[0] * scale[0],
            side[1] * scale[1]
        );
        for p in &parts {
            t += &format!(
                "{} {:.17e} {:.17e} 0 {:.17e}\n",
                p[0] as u64 + 1,
                p[1] * scale[0],
                p[2] * scale[1],
                p[3]
            );
        }
        t
    };
    let d0 = dir.join("a.dump");
    let d1 = dir.join("b.dump");
    std::fs::write(&d0, dump([1.0, 1.0])).unwrap();
    std::fs::write(&d1, dump([1.0 + e[0], 1.0 + e[1]])).unwrap();
    let an = dir.join("an");
    let st = dem2d()
        .args([
            "analyse",
            d0.to_str().unwrap(),
            d1.to_str().unwrap(),
            "--quiet",
            "--out",
            an.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(st.success());
    let (h, rows) = csv(&an.join("cells.csv"));
    let l11 = h.iter().position(|c| c == "L11").unwrap();
    assert!(!rows.is_empty());
    for r in &rows {
        // Positions carry 17 digits; the gradient of a cell of size ~1 in a
        // cell of size ~10 keeps ~1e-12 relative of the imposed 1e-3.
        assert!((r[l11] - e[0]).abs() < 1e-9 * e[0].abs(), "{r:?}");
        assert!(r[l11 + 1].abs() < 1e-12 && r[l11 + 2].abs() < 1e-12);
        assert!((r[l11 + 3] - e[1]).abs() < 1e-9 * e[1].abs(), "{r:?}");
    }

    // An existing output folder is not written over without --force.
    let again = run_scene(&scene, &out, &[]);
    assert!(!again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let _ = std::fs::remove_dir_all(&dir);
}

fn refused(text: &str) -> String {
    let dir = tmp(&format!("bad{}", text.len()));
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, text).unwrap();
    let o = run_scene(&scene, &dir.join("o"), &[]);
    assert!(!o.status.success());
    assert!(
        !dir.join("o").exists(),
        "nothing is written for a bad scene"
    );
    let _ = std::fs::remove_dir_all(&dir);
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_scene_files_are_refused_with_the_field_named() {
    let e = refused("[contact]\nknn = 3.0\n");
    assert!(e.contains("knn"), "{e}");
    let e = refused("[contact]\nmu = -1.0\n");
    assert!(e.contains("contact.mu"), "{e}");
    let e = refused("[particles]\ncount = \"many\"\n");
    assert!(e.contains("count"), "{e}");
    let e = refused("[integration]\nintegrator = \"rk4\"\n");
    assert!(e.contains("integration.integrator"), "{e}");
    let e = refused("[snapshots]\nstrains = [0.9]\n");
    assert!(e.contains("snapshots.strains[0]"), "{e}");
}

#[test]
fn the_default_scene_prints_and_parses_back() {
    let o = dem2d().arg("scene").output().unwrap();
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("count = 4008"));
    let dir = tmp("scene");
    let f = dir.join("s.toml");
    std::fs::write(&f, &text).unwrap();
    // Parsing back: an invalid field would fail; run it only to the parse
    // (an existing non-empty output folder stops it before any work).
    let out = dir.join("full");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("x"), "x").unwrap();
    let r = run_scene(&f, &out, &[]);
    assert!(String::from_utf8_lossy(&r.stderr).contains("exists and is not empty"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_resumed_run_matches_an_uninterrupted_one_bit_for_bit() {
    let dir = tmp("resume");
    let scene = dir.join("tiny.toml");
    std::fs::write(&scene, TINY).unwrap();
    let whole = dir.join("whole");
    let part = dir.join("part");
    let run = |args: &[&str]| dem2d().args(args).output().unwrap();
    assert!(run_scene(&scene, &whole, &[]).status.success());
    // A stop inside a snapshot interval is refused (the interval would be
    // lost), then a stop after it works.
    let o = run_scene(&scene, &part, &["--stop-after", "2"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("snapshot interval is open"));
    let o = run_scene(&scene, &part, &["--force", "--stop-after", "3"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(part.join("checkpoint.bin").exists());
    assert!(!part.join("series.csv").exists());
    // Two legs: to 6, then to the end.
    let p = part.to_str().unwrap();
    assert!(run(&["run", "--resume", p, "--quiet", "--stop-after", "6"])
        .status
        .success());
    let o = run(&["run", "--resume", p, "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "series.csv",
        "snapshot_0.0020pct/cells.csv",
        "snapshot_0.0020pct/particles.csv",
    ] {
        let a = std::fs::read(whole.join(f)).unwrap();
        let b = std::fs::read(part.join(f)).unwrap();
        assert!(a == b, "{f} differs after the restart");
    }
    // A damaged checkpoint is refused by name.
    let ck = part.join("checkpoint.bin");
    let mut bytes = std::fs::read(&ck).unwrap();
    let mid = bytes.len() / 2;
    bytes[mid] ^= 1;
    std::fs::write(&ck, bytes).unwrap();
    let o = run(&["run", "--resume", p, "--quiet"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("checksum"));
    let _ = std::fs::remove_dir_all(&dir);
}

const TINY_WALLED: &str = r#"
kind = "walled"
seed = 4
[specimen]
area = 4e-6
[shearing]
increment = 5e-4
final_strain = 0.01
"#;

#[test]
fn a_tiny_walled_specimen_runs_end_to_end() {
    let dir = tmp("walled");
    let scene = dir.join("walled.toml");
    std::fs::write(&scene, TINY_WALLED).unwrap();
    let out = dir.join("out");
    let o = run_scene(&scene, &out, &[]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (head, rows) = csv(&out.join("series.csv"));
    let col = |n: &str| head.iter().position(|h| h == n).unwrap();
    let (eq, p, conv) = (col("eps_q"), col("p"), col("converged"));
    assert!(rows.len() > 5);
    assert_eq!(rows[0][eq], 0.0);
    assert!(rows.last().unwrap()[eq] >= 0.01);
    for r in &rows[1..] {
        // Every increment ends in equilibrium, p within 1 % of 1000 kPa.
        assert_eq!(r[conv], 1.0);
        assert!((r[p] - 1e6).abs() <= 1e4, "p = {}", r[p]);
    }
    for f in [
        "summary.txt",
        "response.svg",
        "force_chains_initial.svg",
        "force_chains_final.svg",
        "scene.toml",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // The scene it wrote runs again as it is.
    let again = dem2d()
        .args(["scene", out.join("scene.toml").to_str().unwrap()])
        .output()
        .unwrap();
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("kind = \"walled\""));
}

#[test]
fn walled_scene_errors_name_the_field_and_write_nothing() {
    let dir = tmp("walled-bad");
    for (text, field) in [
        (
            "kind = \"walled\"\n[specimen]\nsides = 2\n",
            "specimen.sides",
        ),
        (
            "kind = \"walled\"\n[consolidation]\npressure = -1.0\n",
            "consolidation.pressure",
        ),
        ("kind = \"walled\"\n[specimen]\nsidez = 6\n", "sidez"),
        ("kind = \"walls\"\n", "kind"),
    ] {
        let scene = dir.join("bad.toml");
        std::fs::write(&scene, text).unwrap();
        let out = dir.join("out");
        let o = run_scene(&scene, &out, &[]);
        assert!(!o.status.success());
        let msg = String::from_utf8_lossy(&o.stderr);
        assert!(msg.contains(field), "{text}: {msg}");
        assert!(!out.exists(), "{text}: wrote {}", out.display());
    }
}

#[test]
fn a_tiny_sweep_runs_each_friction_and_writes_the_table() {
    let dir = tmp("sweep");
    let scene = dir.join("walled.toml");
    std::fs::write(&scene, TINY_WALLED).unwrap();
    let out = dir.join("out");
    let o = dem2d()
        .args([
            "sweep",
            scene.to_str().unwrap(),
            "--mu",
            "0,0.5",
            "--jobs",
            "2",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (head, rows) = csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 2);
    let mu = head.iter().position(|h| h == "mu").unwrap();
    let e = head
        .iter()
        .position(|h| h == "void_ratio_before_shearing")
        .unwrap();
    assert_eq!((rows[0][mu], rows[1][mu]), (0.0, 0.5));
    for r in &rows {
        assert!(r[e] > 0.05 && r[e] < 0.6, "void ratio {}", r[e]);
    }
    for f in [
        "mu_0/series.csv",
        "mu_0.5/series.csv",
        "response.svg",
        "void_ratio.svg",
    ] {
        assert!(out.join(f).exists(), "{f}");
    }
    // A bad friction list is refused before anything runs.
    let bad = dem2d()
        .args([
            "sweep",
            "--mu",
            "0,-1",
            "--out",
            dir.join("bad").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--mu"));
    assert!(!dir.join("bad").exists());
}

#[test]
fn a_stopped_walled_run_resumes_bit_for_bit() {
    let dir = tmp("walled-resume");
    let scene = dir.join("walled.toml");
    std::fs::write(&scene, TINY_WALLED).unwrap();
    let whole = dir.join("whole");
    assert!(run_scene(&scene, &whole, &[]).status.success());
    let part = dir.join("part");
    let o = run_scene(
        &scene,
        &part,
        &["--stop-after", "4", "--checkpoint-every", "3"],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(part.join("checkpoint.bin").exists());
    assert!(!part.join("series.csv").exists());
    let o = dem2d()
        .args(["run", "--resume", part.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let a = std::fs::read_to_string(whole.join("series.csv")).unwrap();
    let b = std::fs::read_to_string(part.join("series.csv")).unwrap();
    assert_eq!(a, b, "the resumed series differs");
    // A damaged checkpoint is refused with a clear message.
    let mut bytes = std::fs::read(part.join("checkpoint.bin")).unwrap();
    let k = bytes.len() / 2;
    bytes[k] ^= 1;
    std::fs::write(part.join("checkpoint.bin"), bytes).unwrap();
    let o = dem2d()
        .args(["run", "--resume", part.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("checksum"));
}

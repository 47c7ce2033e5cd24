//! The Python package (`python/dem2d`, ctypes over libdem2d.so) gives the
//! Rust API's results bit for bit. This test computes the Rust results of
//! three cases (the void cells and the contact fabric of
//! examples-c/data/hex_patch.txt, and a sheared periodic scene), writes
//! them to a reference file as the bits of every double, builds the shared
//! library (`make lib`), and runs the package's pytest suite against both.
//!
//! It needs a Python 3 with numpy and pytest (`python3`, or
//! `/usr/bin/python3`, or `$DEM2D_PYTHON`); without one it is skipped with
//! a note, unless `DEM2D_REQUIRE_PYTHON` is set (CI sets it).

mod common;

use dem2d::fabric::{contact_fabric, Contacts};
use dem2d::geom::{Mat2, Vec2};
use dem2d::graph::{Assembly, Domain};
use dem2d::voidcell::{self, slip_filter, Motion, Options, SlipSense};
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A Python with numpy and pytest, if there is one.
fn python() -> Option<String> {
    let mut c: Vec<String> = std::env::var("DEM2D_PYTHON").into_iter().collect();
    c.extend(["python3".to_string(), "/usr/bin/python3".to_string()]);
    c.into_iter().find(|p| {
        Command::new(p)
            .args(["-c", "import numpy, pytest"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

/// One reference line: a name and the bits of its values in hex.
fn line(out: &mut String, name: &str, v: impl IntoIterator<Item = f64>) {
    write!(out, "{name}").unwrap();
    for x in v {
        write!(out, " {:016x}", x.to_bits()).unwrap();
    }
    out.push('\n');
}

fn m4(m: &Mat2) -> [f64; 4] {
    [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]]
}

/// The void cells (slip filter at beta = 0.5, the minus sense) and the
/// contact fabric of hex_patch.txt.
fn hex_patch(out: &mut String) {
    let text = std::fs::read_to_string(root().join("examples-c/data/hex_patch.txt")).unwrap();
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty());
    let nums = |l: &str| -> Vec<f64> {
        l.split_whitespace()
            .filter_map(|w| w.parse::<f64>().ok())
            .collect()
    };
    let h = nums(lines.next().unwrap());
    let l = nums(lines.next().unwrap());
    let n = nums(lines.next().unwrap())[0] as usize;
    let (mut x, mut r, mut u, mut w) = (vec![], vec![], vec![], vec![]);
    for _ in 0..n {
        let v = nums(lines.next().unwrap());
        x.push(Vec2::new(v[0], v[1]));
        r.push(v[2]);
        u.push(Vec2::new(v[3], v[4]));
        w.push(v[5]);
    }
    let nc = nums(lines.next().unwrap())[0] as usize;
    let (mut pairs, mut shifts, mut f) = (vec![], vec![], vec![]);
    for _ in 0..nc {
        let v = nums(lines.next().unwrap());
        pairs.push([v[0] as u32, v[1] as u32]);
        shifts.push([v[2] as i32, v[3] as i32]);
        f.push(v[4]);
    }
    let hm = Mat2::new(h[0], h[1], h[2], h[3]);
    let asm = Assembly {
        positions: &x,
        radii: &r,
        pairs: &pairs,
        shifts: &shifts,
        forces: &f,
        domain: Domain::Periodic(hm),
    };
    let motion = Motion {
        motion: &u,
        spins: &w,
        cell_gradient: Mat2::new(l[0], l[1], l[2], l[3]),
    };
    let mut ws = vec![0u64; voidcell::workspace_size(n, nc) / 8 + 1];
    // SAFETY: the u64 buffer viewed as bytes.
    let bytes = unsafe { std::slice::from_raw_parts_mut(ws.as_mut_ptr() as *mut u8, ws.len() * 8) };
    let vc = voidcell::analyse(&asm, &motion, &Options::default(), bytes).unwrap();
    let nf = vc.area.len();
    let mut slip = vec![0.0; nf];
    slip_filter(&vc, 0.5, SlipSense::Minus, &mut slip).unwrap();
    line(out, "cells_area", vc.area.iter().copied());
    line(out, "cells_valence", vc.valence.iter().map(|v| *v as f64));
    line(
        out,
        "cells_centroid",
        vc.centroid.iter().flat_map(|c| [c.x, c.y]),
    );
    line(out, "cells_gradient", vc.gradient.iter().flat_map(m4));
    line(out, "cells_d_norm", vc.d_norm.iter().copied());
    line(
        out,
        "cells_material_spin",
        (0..nf).map(|k| vc.material_spin(k)),
    );
    line(out, "cells_slip", slip.iter().copied());
    let m = vc.means;
    line(
        out,
        "means",
        [m.area, m.d_norm, m.material_spin, m.particle_spin],
    );
    let forces: Vec<[f64; 2]> = f.iter().map(|f| [*f, 0.0]).collect();
    let fab = contact_fabric(&Contacts {
        positions: &x,
        pairs: &pairs,
        shifts: &shifts,
        forces: &forces,
        domain: Domain::Periodic(hm),
    })
    .unwrap();
    line(
        out,
        "fabric",
        [fab.contacts as f64]
            .into_iter()
            .chain(m4(&fab.moment))
            .chain(m4(&fab.anisotropy.tensor))
            .chain([fab.anisotropy.magnitude, fab.anisotropy.direction]),
    );
}

/// A perturbed 6 x 6 lattice of overlapping disks in a periodic cell
/// sheared at `L12 = 0.05`, 200 steps of 1e-4 after its forces were
/// evaluated: positions, velocities and spins by id, the stress and the
/// cell (the same scene in python/tests/test_dem2d.py).
fn scene(out: &mut String) {
    let mut sc = common::perturbed_lattice(6);
    sc.compute_forces().unwrap();
    line(out, "scene_stress0", m4(&sc.stress(false)));
    sc.set_velocity_gradient(Mat2::new(0.0, 0.05, 0.0, 0.0))
        .unwrap();
    sc.run(1e-4, 200).unwrap();
    let n = sc.len();
    let (mut x, mut v, mut w) = (vec![0.0; 2 * n], vec![0.0; 2 * n], vec![0.0; n]);
    for k in 0..n {
        let id = sc.ids()[k] as usize;
        x[2 * id] = sc.positions()[k].x;
        x[2 * id + 1] = sc.positions()[k].y;
        v[2 * id] = sc.velocities()[k].x;
        v[2 * id + 1] = sc.velocities()[k].y;
        w[id] = sc.spins()[k];
    }
    line(out, "scene_positions", x);
    line(out, "scene_velocities", v);
    line(out, "scene_spins", w);
    line(out, "scene_stress", m4(&sc.stress(true)));
    line(out, "scene_cell", m4(&sc.cell().h));
}

#[test]
fn python_package_matches_rust_bit_for_bit() {
    let Some(py) = python() else {
        assert!(
            std::env::var_os("DEM2D_REQUIRE_PYTHON").is_none(),
            "no python3 with numpy and pytest"
        );
        eprintln!("skipped: no python3 with numpy and pytest (apt-get install python3-numpy python3-pytest)");
        return;
    };
    let target = root().join("target/capi");
    let o = Command::new("make")
        .current_dir(root())
        .arg("lib")
        .arg(format!("CARGO={}", env!("CARGO")))
        .arg(format!("CARGO_TARGET_DIR={}", target.display()))
        .output()
        .expect("make lib");
    assert!(
        o.status.success(),
        "make lib failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let mut reference = String::new();
    hex_patch(&mut reference);
    scene(&mut reference);
    let dir = root().join("target/python-test");
    std::fs::create_dir_all(&dir).unwrap();
    let ref_path = dir.join("reference.txt");
    std::fs::write(&ref_path, reference).unwrap();
    let o = Command::new(&py)
        .current_dir(root().join("python"))
        .env("PYTHONPATH", root().join("python"))
        .env("PYTHONDONTWRITEBYTECODE", "1")
        .env("DEM2D_LIBRARY", target.join("capi/libdem2d.so"))
        .env("DEM2D_REFERENCE", &ref_path)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "tests"])
        .output()
        .expect("pytest");
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "pytest failed:\n{text}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        !text.contains("skipped"),
        "no test may skip with the reference:\n{text}"
    );
}

/// The package's version (pyproject.toml, `dem2d.__version__`) and the C
/// API version its declarations describe are the crate's.
#[test]
fn python_package_version_is_the_crate_version() {
    let v = env!("CARGO_PKG_VERSION");
    let read = |p: &str| std::fs::read_to_string(root().join("python").join(p)).unwrap();
    assert!(read("pyproject.toml").contains(&format!("\nversion = \"{v}\"\n")));
    assert!(read("dem2d/__init__.py").contains(&format!("\n__version__ = \"{v}\"\n")));
    let required = format!(
        "\nREQUIRED = ({}, {}, {})\n",
        env!("CARGO_PKG_VERSION_MAJOR"),
        env!("CARGO_PKG_VERSION_MINOR"),
        env!("CARGO_PKG_VERSION_PATCH")
    );
    assert!(read("dem2d/_lib.py").contains(&required), "{required}");
}

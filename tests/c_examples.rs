//! The C examples are tests: the static library is built, every example is
//! compiled with gcc / g++ at full warnings as errors, run, and checked.
//! `DEM2D_SANITIZE=1` adds `-fsanitize=address,undefined` (used by CI).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Builds libdem2d.a once, in its own target directory (so the outer
/// `cargo test` build lock is not contended).
fn staticlib() -> &'static Path {
    static LIB: OnceLock<PathBuf> = OnceLock::new();
    LIB.get_or_init(|| {
        let target = root().join("target/capi");
        let status = Command::new(env!("CARGO"))
            .current_dir(root())
            .env("CARGO_TARGET_DIR", &target)
            .args([
                "rustc",
                "--release",
                "--lib",
                "--features",
                "capi",
                "--crate-type",
                "staticlib",
            ])
            .status()
            .expect("cargo rustc");
        assert!(status.success(), "building the static library failed");
        target.join("release/libdem2d.a")
    })
}

fn sanitize() -> Vec<&'static str> {
    if std::env::var_os("DEM2D_SANITIZE").is_some() {
        vec![
            "-fsanitize=address,undefined",
            "-fno-omit-frame-pointer",
            "-g",
        ]
    } else {
        vec![]
    }
}

fn compile(src: &str, cxx: bool) -> PathBuf {
    let lib = staticlib();
    let out_dir = root().join("target/capi/examples");
    std::fs::create_dir_all(&out_dir).unwrap();
    let exe = out_dir.join(Path::new(src).file_stem().unwrap());
    let mut cmd = Command::new(if cxx { "g++" } else { "gcc" });
    if cxx {
        cmd.args(["-Wall", "-Wextra", "-Werror"]);
    } else {
        cmd.args(["-std=c99", "-Wall", "-Wextra", "-Wpedantic", "-Werror"]);
    }
    cmd.args(sanitize())
        .arg("-I")
        .arg(root().join("include"))
        .arg(root().join("examples-c").join(src))
        .arg("-o")
        .arg(&exe)
        .arg(lib)
        .args(["-lpthread", "-ldl", "-lm"]);
    let o = cmd.output().expect("compiler");
    assert!(
        o.status.success(),
        "compiling {src} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    exe
}

fn run(exe: &Path) -> String {
    let o = Command::new(exe).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "{} failed:\n{out}\n{}",
        exe.display(),
        String::from_utf8_lossy(&o.stderr)
    );
    out
}

#[test]
fn two_disks_in_c_matches_rust_bit_for_bit() {
    let out = run(&compile("two_disks.c", false));
    let line = out
        .lines()
        .find(|l| l.starts_with("positions"))
        .expect("positions line");
    // The same scene through the Rust API.
    use dem2d::cell::Cell;
    use dem2d::contact::Frictionless;
    use dem2d::geom::Vec2;
    use dem2d::scene::{Capacities, ContactModel, Disk, Scene, StepParams};
    let mut p = StepParams::new(ContactModel::Frictionless(Frictionless {
        kn: 1.0e5,
        damping_ratio: 0.0,
    }));
    p.skin = 0.05;
    let mut sc = Scene::new(
        Capacities::for_particles(2),
        p,
        Cell::periodic_rect(20.0, 20.0),
    )
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(0.1, 0.0),
        ..Disk::at_rest(Vec2::new(9.475, 10.0), 0.5, 1.0)
    })
    .unwrap();
    sc.add_disk(&Disk {
        v: Vec2::new(-0.1, 0.0),
        ..Disk::at_rest(Vec2::new(10.525, 10.0), 0.5, 1.0)
    })
    .unwrap();
    let pi = core::f64::consts::PI;
    let m = pi * 0.25;
    let dt = pi * (0.5 * m / 1.0e5_f64).sqrt() / 50.0;
    let mut touching = false;
    for _ in 0..4000 {
        let st = sc.step(dt).unwrap();
        if st.contacts > 0 {
            touching = true;
        } else if touching {
            break;
        }
    }
    let mut xy = [0.0; 4];
    for (id, x) in sc.ids().iter().zip(sc.positions()) {
        xy[2 * *id as usize] = x.x;
        xy[2 * *id as usize + 1] = x.y;
    }
    let c_vals: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .map(parse_hex_float)
        .collect();
    assert_eq!(c_vals.len(), 4);
    for (c, r) in c_vals.iter().zip(xy) {
        assert_eq!(c.to_bits(), r.to_bits(), "C {c} vs Rust {r}");
    }
}

#[test]
fn header_compiles_as_cpp_twice() {
    run(&compile("header_twice.cpp", true));
}

/// Parses C's `%a` output (`0x1.8p+3`, `-0x0p+0`).
fn parse_hex_float(s: &str) -> f64 {
    let (neg, s) = s.strip_prefix('-').map_or((false, s), |r| (true, r));
    let s = s.strip_prefix("0x").expect("hex float");
    let (mant, exp) = s.split_once('p').expect("exponent");
    let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
    let mut v = u64::from_str_radix(int, 16).unwrap() as f64;
    let mut scale = 1.0 / 16.0;
    for ch in frac.chars() {
        v += ch.to_digit(16).unwrap() as f64 * scale;
        scale /= 16.0;
    }
    let e: i32 = exp.parse().unwrap();
    let v = v * 2f64.powi(e);
    if neg {
        -v
    } else {
        v
    }
}

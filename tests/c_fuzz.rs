//! A short randomized campaign over the C entry points
//! (`tests/fuzz/capi_fuzz.c`): fixed seeds, every call checked for "an
//! error writes nothing and changes no state, OK gives finite outputs,
//! nothing aborts". Built against the shipped static library (profile
//! `capi`, `panic = "abort"`); `DEM2D_SANITIZE=1` adds AddressSanitizer
//! and UBSan, as for the C examples. `DEM2D_FUZZ_ROUNDS` and
//! `DEM2D_FUZZ_SEEDS` (a count) make a longer campaign.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn harness() -> PathBuf {
    let target = root().join("target/capi");
    let status = Command::new(env!("CARGO"))
        .current_dir(root())
        .env("CARGO_TARGET_DIR", &target)
        .args([
            "rustc",
            "--profile",
            "capi",
            "--lib",
            "--features",
            "capi",
            "--crate-type",
            "staticlib",
        ])
        .status()
        .expect("cargo rustc");
    assert!(status.success(), "building the static library failed");
    let out = target.join("fuzz");
    std::fs::create_dir_all(&out).unwrap();
    let exe = out.join("capi_fuzz");
    let mut cmd = Command::new("gcc");
    cmd.args([
        "-std=c99",
        "-O1",
        "-Wall",
        "-Wextra",
        "-Wpedantic",
        "-Werror",
    ]);
    if std::env::var_os("DEM2D_SANITIZE").is_some() {
        cmd.args([
            "-fsanitize=address,undefined",
            "-fno-omit-frame-pointer",
            "-g",
        ]);
    }
    let o = cmd
        .arg("-I")
        .arg(root().join("include"))
        .arg(root().join("tests/fuzz/capi_fuzz.c"))
        .arg("-o")
        .arg(&exe)
        .arg(target.join("capi/libdem2d.a"))
        .args(["-lpthread", "-ldl", "-lm"])
        .output()
        .expect("gcc");
    assert!(
        o.status.success(),
        "compiling the harness failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    exe
}

#[test]
fn the_c_entry_points_keep_their_promises_under_random_calls() {
    let exe = harness();
    let env = |k: &str, d: u64| {
        std::env::var(k)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let (seeds, rounds) = (env("DEM2D_FUZZ_SEEDS", 6), env("DEM2D_FUZZ_ROUNDS", 20000));
    for seed in 1..=seeds {
        let o = Command::new(&exe)
            .args([seed.to_string(), rounds.to_string()])
            .output()
            .unwrap();
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(
            o.status.success(),
            "seed {seed}:\n{out}\n{}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(out.contains("no violation"), "{out}");
        println!("{out}");
    }
}

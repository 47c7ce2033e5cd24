//! The no_std proof: `tools/nostd-check`, a `#![no_std]`
//! staticlib with its own panic handler depending on dem2d without default
//! features, must build.

#[test]
fn nostd_staticlib_builds() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = std::process::Command::new(env!("CARGO"))
        .current_dir(root.join("tools/nostd-check"))
        .env("CARGO_TARGET_DIR", root.join("target/nostd"))
        .args(["build", "--quiet"])
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "no_std build failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

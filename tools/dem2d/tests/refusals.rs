//! Scene files whose values pass a naive range check but cannot run (too
//! large for memory, too small for the cell, no progress) are refused
//! before anything is written, with the field named.

use std::path::PathBuf;
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-refusal-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `dem2d run` on `text`; asserts that it fails without creating
/// its output folder and returns the message.
fn refused(name: &str, text: &str) -> String {
    let dir = tmp(name);
    let scene = dir.join("bad.toml");
    std::fs::write(&scene, text).unwrap();
    let out = dir.join("o");
    let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args([
            "run",
            scene.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    let msg = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(!o.status.success(), "{text}: {msg}");
    assert!(!out.exists(), "{text}: wrote {}", out.display());
    let _ = std::fs::remove_dir_all(&dir);
    msg
}

#[test]
fn a_count_too_large_for_memory_is_refused_by_name() {
    for n in ["1000000000000", "9223372036854775807", "10000001"] {
        let e = refused(
            &format!("count{}", n.len()),
            &format!("[particles]\ncount = {n}\n"),
        );
        assert!(e.contains("particles.count"), "{n}: {e}");
        assert!(!e.contains("panicked"), "{n}: {e}");
    }
}

//! A walled run checkpoints its prepared specimen before shearing, and a
//! run resumed from it ends as the uninterrupted one.

use std::path::PathBuf;
use std::process::Command;

const TINY_WALLED: &str = r#"
kind = "walled"
seed = 4
[specimen]
area = 4e-6
[shearing]
increment = 5e-4
final_strain = 0.01
"#;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-wckpt-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dem2d(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args(args)
        .output()
        .unwrap()
}

#[test]
fn a_run_stopped_after_its_preparation_resumes_bit_for_bit() {
    let dir = tmp("prepared");
    let scene = dir.join("walled.toml");
    std::fs::write(&scene, TINY_WALLED).unwrap();
    let (whole, part) = (dir.join("whole"), dir.join("part"));
    let s = scene.to_str().unwrap();
    let o = dem2d(&["run", s, "--quiet", "--out", whole.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = dem2d(&[
        "run",
        s,
        "--quiet",
        "--out",
        part.to_str().unwrap(),
        "--stop-after",
        "0",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(part.join("checkpoint.bin").exists());
    assert!(!part.join("series.csv").exists());
    let o = dem2d(&["run", "--resume", part.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "series.csv",
        "cell_samples.csv",
        "cells_initial.csv",
        "cells_window.csv",
    ] {
        let a = std::fs::read_to_string(whole.join(f)).unwrap();
        let b = std::fs::read_to_string(part.join(f)).unwrap();
        assert_eq!(a, b, "the resumed {f} differs");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

//! A walled run checkpoints its prepared specimen before shearing, and a
//! run resumed from it ends as the uninterrupted one.

mod common;
use common::{dem2d, tmp, TINY_WALLED};

#[test]
fn a_run_stopped_after_its_preparation_resumes_bit_for_bit() {
    let dir = tmp("wckpt", "prepared");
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

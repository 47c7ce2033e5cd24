//! What the command's integration tests share: a fresh folder per test,
//! the command, and the tiny walled scene.

#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

/// A tiny walled scene: about 90 disks, sheared to eps_q = 1 %.
pub const TINY_WALLED: &str = r#"
kind = "walled"
seed = 4
[specimen]
area = 4e-6
[shearing]
increment = 5e-4
final_strain = 0.01
"#;

/// An empty folder for one test (`group`, `name`, this process).
pub fn tmp(group: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `dem2d ARGS`, run to its end.
pub fn dem2d(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args(args)
        .output()
        .unwrap()
}

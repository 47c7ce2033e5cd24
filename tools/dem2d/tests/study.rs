//! `dem2d study speed-accuracy --quick`: every CSV parses, every chart is
//! an SVG, and the measured stability boundaries are within 5 % of theory.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("dem2d-study-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Columns that hold names rather than numbers.
const TEXT: [&str; 7] = [
    "integrator",
    "status",
    "system",
    "sweep",
    "setting",
    "feature",
    "scene",
];

/// Parses a CSV: every row as wide as the header, every non-text field a
/// number (`nan` and `inf` allowed, `true`/`false` for flags).
fn csv(path: &Path) -> Vec<HashMap<String, String>> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut rows = Vec::new();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        assert_eq!(f.len(), head.len(), "{}: {l}", path.display());
        for (h, v) in head.iter().zip(&f) {
            if !TEXT.contains(&h.as_str()) && *v != "true" && *v != "false" {
                assert!(
                    v.parse::<f64>().is_ok(),
                    "{}: column {h} = {v:?}",
                    path.display()
                );
            }
        }
        rows.push(
            head.iter()
                .cloned()
                .zip(f.iter().map(|s| s.to_string()))
                .collect(),
        );
    }
    assert!(!rows.is_empty(), "{} has no rows", path.display());
    rows
}

#[test]
fn quick_study_writes_parsable_csvs_charts_and_stability_within_five_percent() {
    let out = tmp("quick");
    let st = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args([
            "study",
            "speed-accuracy",
            "--quick",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ])
        .status()
        .unwrap();
    assert!(st.success());
    for f in [
        "collision.csv",
        "gas_energy.csv",
        "stability_forward_euler.csv",
        "stability_packing.csv",
        "stability_trials.csv",
        "quasistatic.csv",
        "quasistatic_curves.csv",
        "feature_cost.csv",
        "scaling.csv",
    ] {
        csv(&out.join(f));
    }
    let b = csv(&out.join("stability_boundaries.csv"));
    assert_eq!(b.len(), 5);
    for r in &b {
        let ratio: f64 = r["ratio"].parse().unwrap();
        assert!(
            (ratio - 1.0).abs() < 0.05,
            "{} {}: measured / theory = {ratio}",
            r["system"],
            r["integrator"]
        );
    }
    // Below the critical step the symplectic schemes keep a collision's
    // restitution within a few per cent; forward Euler gains energy.
    let c = csv(&out.join("collision.csv"));
    let e = |integ: &str, frac: &str| -> f64 {
        c.iter()
            .find(|r| r["integrator"] == integ && r["zeta"] == "0e0" && r["dt_fraction"] == frac)
            .map(|r| r["restitution_mean"].parse().unwrap())
            .unwrap()
    };
    assert!((e("velocity-verlet", "5e-2") - 1.0).abs() < 0.01);
    assert!(e("forward-euler", "5e-2") > 1.01);
    let q = csv(&out.join("quasistatic.csv"));
    assert!(q.iter().any(|r| r["status"] != "ok"), "dt 1.2 must fail");
    assert!(q
        .iter()
        .any(|r| r["sweep"] == "reference" && r["status"] == "ok"));
    for f in [
        "collision_accuracy.svg",
        "gas_energy_drift.svg",
        "stability.svg",
        "quasistatic_pareto.svg",
        "quasistatic_curves.svg",
        "feature_cost.svg",
        "scaling.svg",
    ] {
        let s = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            s.contains("<svg") && s.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    assert!(out.join("speed_accuracy.txt").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unknown_study_and_part_are_refused() {
    for args in [
        vec!["study", "nope"],
        vec!["study", "speed-accuracy", "--only", "nothing"],
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
            .args(&args)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?}");
    }
}

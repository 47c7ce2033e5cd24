//! `dem2d reproduce --quick`: the report's three sections, a verdict on
//! every row, and the rows that are identities or the papers' own
//! numbers.

use std::process::Command;

#[test]
fn the_quick_reproduction_writes_a_report_with_a_verdict_per_row() {
    let dir = std::env::temp_dir().join(format!("dem2d-reproduce-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let o = Command::new(env!("CARGO_BIN_EXE_dem2d"))
        .args([
            "reproduce",
            "--quick",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = std::fs::read_to_string(dir.join("REPRODUCTION.md")).unwrap();
    for title in [
        "Slip deformation structures in granular materials",
        "Particle rotations in granular materials",
        "On the internal structure quantification for granular constitutive modelling",
    ] {
        assert!(r.contains(title), "missing section {title}");
    }
    let verdicts = [
        "**agrees**",
        "**same trend**",
        "**differs**",
        "**not measurable**",
    ];
    let rows: Vec<&str> = r
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| claim") && !l.starts_with("| ---"))
        .collect();
    assert!(rows.len() >= 20, "{} rows", rows.len());
    for l in &rows {
        assert_eq!(verdicts.iter().filter(|v| l.contains(*v)).count(), 1, "{l}");
        // Five columns: six unescaped bars.
        assert_eq!(l.replace("\\|", "").matches('|').count(), 6, "{l}");
    }
    // Euler's relation on the torus is an identity: it must agree.
    let euler = rows
        .iter()
        .find(|l| l.contains("V - E + F = 0, so"))
        .unwrap();
    assert!(euler.contains("**agrees**"), "{euler}");
    for stated in ["3.61", "5.40", "4.6 deg", "1-4 D50", "7-8 D50"] {
        assert!(
            rows.iter().any(|l| l.contains(stated)),
            "no row states {stated}"
        );
    }
    for f in [
        "kuhn/series.csv",
        "kuhn/stress_strain.svg",
        "li/sweep.csv",
        "li/response.svg",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

//! The void cells along a walled run, through the command: the files it
//! writes and the identities they must satisfy.

mod common;
use common::{dem2d, tmp, TINY_WALLED};
use std::path::Path;

/// The tiny walled scene with windows of 0.4 %.
fn scene() -> String {
    format!("{TINY_WALLED}[cells]\nwindow = 0.004\n")
}

/// Header and rows of a CSV; empty fields read as NaN, the first column
/// of `cell_samples.csv` (the run's label) is dropped.
fn csv(path: &Path, drop_first: bool) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let skip = usize::from(drop_first);
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .skip(skip)
        .map(String::from)
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .skip(skip)
                .map(|v| {
                    if v.is_empty() {
                        f64::NAN
                    } else {
                        v.parse().unwrap()
                    }
                })
                .collect()
        })
        .collect();
    for r in &rows {
        assert_eq!(r.len(), head.len(), "{}", path.display());
    }
    (head, rows)
}

#[test]
fn the_cells_of_a_walled_run_tile_it_and_their_strains_average_to_the_walls() {
    let dir = tmp("cells", "run");
    let file = dir.join("walled.toml");
    std::fs::write(&file, scene()).unwrap();
    let out = dir.join("out");
    let o = dem2d(&[
        "run",
        file.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "cell_evolution.svg",
        "cell_correlations.svg",
        "cell_shapes.svg",
        "cells_map.svg",
        "strain_maps.svg",
        "strain_density.svg",
        "strain_fractions.svg",
        "contact_motion.svg",
        "roller_bearings.svg",
    ] {
        let t = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(
            t.starts_with("<svg") && t.trim_end().ends_with("</svg>"),
            "{f}"
        );
    }
    let (head, rows) = csv(&out.join("cell_samples.csv"), true);
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("{n}"))
    };
    // Windows of 0.4 % to 1 %: two windows and the final state.
    assert_eq!(rows.len(), 3, "{rows:?}");
    for r in &rows {
        // Eq. 12 against the polygon: the cells tile it.
        let (e, ep) = (r[col("void_ratio_cells")], r[col("void_ratio_polygon")]);
        assert!((e - ep).abs() < 1e-12 * ep, "{e} against {ep}");
        assert!(r[col("omega_p_kept")] >= r[col("omega_p_all")]);
        for n in ["d_F", "d_s", "d_v", "B_v"] {
            assert!((0.0..1.0).contains(&r[col(n)]), "{n} = {}", r[col(n)]);
        }
    }
    for r in &rows[..2] {
        // Windows run between crossings of a grid of 0.4 %: each spans
        // 0.4 % to within one increment's eps_q (about 0.1 %).
        let span = r[col("eps_q_end")] - r[col("eps_q_start")];
        assert!((span - 0.004).abs() < 0.0015, "window of {span}");
        // Eq. 24: the area-weighted mean strain of the cells is the walls'
        // (the cells tile the polygon, the wall nodes move with the walls).
        for n in ["e11", "e12", "e21", "e22"] {
            let (m, w) = (r[col(&format!("{n}_mean"))], r[col(&format!("{n}_walls"))]);
            assert!((m - w).abs() < 1e-10 * 0.004, "{n}: {m} against {w}");
            let f = r[col(&format!("{n}_positive_fraction"))];
            assert!((0.0..=1.0).contains(&f));
            assert!(r[col(&format!("{n}_positive_mean"))] >= 0.0);
            assert!(r[col(&format!("{n}_negative_mean"))] <= 0.0);
        }
        // Vertical compression: e22 > 0 and e11 < 0 on average.
        assert!(r[col("e22_walls")] > 0.0 && r[col("e11_walls")] < 0.0);
        let c = r[col("counter_rotating_fraction")];
        assert!((0.0..=1.0).contains(&c));
        assert!(r[col("mean_rolling_m")] > 0.0 && r[col("mean_sliding_m")] > 0.0);
    }
    // The map window's cells, recomputed from their own file: the area
    // sum is the polygon's, the weighted mean strain the sample's.
    let (ch, cells) = csv(&out.join("cells_window.csv"), false);
    let cc = |n: &str| ch.iter().position(|h| h == n).unwrap();
    let area: f64 = cells.iter().map(|c| c[cc("area_m2")]).sum();
    let e22: f64 = cells
        .iter()
        .map(|c| c[cc("area_m2")] * c[cc("e22")])
        .sum::<f64>()
        / area;
    let second = &rows[1];
    assert!((e22 - second[col("e22_mean")]).abs() < 1e-12, "{e22}");
    let na: f64 = cells
        .iter()
        .map(|c| c[cc("area_m2")] * c[cc("e22_nonaffine")])
        .sum::<f64>()
        / area;
    assert!(na.abs() < 1e-10 * 0.004, "non-affine mean {na}");
    for c in &cells {
        assert!(c[cc("ellipse_area_m2")] > 0.0);
        assert!((0.0..1.0).contains(&c[cc("shape_index")]));
    }
    // The area-fraction density of e22 integrates to at most 1 (cells
    // outside its range are left out).
    let text = std::fs::read_to_string(out.join("strain_density.csv")).unwrap();
    let w: Vec<(f64, f64)> = text
        .lines()
        .skip(1)
        .filter(|l| l.starts_with("e22,"))
        .map(|l| {
            let v: Vec<f64> = l.split(',').skip(1).map(|x| x.parse().unwrap()).collect();
            (v[0], v[1])
        })
        .collect();
    let width = w[1].0 - w[0].0;
    let total: f64 = w.iter().map(|p| p.1 * width).sum();
    assert!(total > 0.5 && total <= 1.0 + 1e-12, "{total}");
    let _ = std::fs::remove_dir_all(&dir);
}

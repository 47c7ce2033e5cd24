//! The void-cell figures of the walled experiment (Li et al., Figs. 6-19)
//! and the contact kinematics along the shearing, each with the CSV behind
//! it.

use crate::study::plot::{figure, Axis, Panel, Series, COLORS};
use crate::walled::WalledOutcome;
use crate::walled_cells::{weighted_density, CellDetail, CellSample};
use crate::walled_charts::{frame, svg_open};
use dem2d::geom::{Real, Vec2};
use std::fmt::Write as _;
use std::path::Path;

/// A labelled run.
pub type Run<'a> = (String, &'a WalledOutcome);

const COMPONENTS: [(usize, usize, &str); 4] =
    [(0, 0, "e11"), (0, 1, "e12"), (1, 0, "e21"), (1, 1, "e22")];

fn colour(k: usize) -> plotters::style::RGBColor {
    COLORS[k % COLORS.len()]
}

/// The windows' samples (the final, window-less one left out).
fn windows(o: &WalledOutcome) -> impl Iterator<Item = &CellSample> + Clone {
    o.track.samples.iter().filter(|s| s.strain.is_some())
}

/// Every sample of every run, one row each: the structure at the start of
/// a window, the window's strain split and contact kinematics.
pub fn samples_csv(runs: &[Run]) -> String {
    let mut s = String::from(
        "run,eps_q_start,eps_q_end,cells,disks_kept,rattlers,floating,contacts,wall_contacts,\
         void_ratio_cells,void_ratio_polygon,void_ratio_eq13,omega_p_all,omega_p_kept,omega_v,\
         omega_v_euler,area_ratio_all,area_ratio_kept,mean_cell_area_m2,d_F,d_s,mean_shape,\
         isotropic_cells,d_v,B_v,v0_m,sff_eq2_error_over_p,sff_eq7_error_over_p",
    );
    for (_, _, n) in COMPONENTS {
        let _ = write!(
            s,
            ",{n}_mean,{n}_walls,{n}_positive_fraction,{n}_positive_mean,{n}_negative_mean"
        );
    }
    s += ",bearing_contacts,mean_sliding_m,mean_rolling_m,rolling_over_sliding,counter_rotating_fraction\n";
    for (label, o) in runs {
        for c in &o.track.samples {
            let st = &c.stats;
            let wp = c.coordination_kept();
            let _ = write!(
                s,
                "{label},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                c.eps_q,
                c.eps_q_end,
                st.cells,
                c.closure.disks,
                c.closure.rattlers,
                c.closure.floating,
                st.contacts,
                st.wall_contacts,
                st.void_ratio(),
                st.polygon_void_ratio(),
                st.void_ratio_eq13(),
                c.coordination_all(),
                wp,
                st.cell_coordination(),
                2.0 * wp / (wp - 2.0),
                c.area_ratio_all(),
                c.area_ratio_kept(),
                st.mean_cell_area(),
                c.fabric.anisotropy.magnitude,
                c.fabric.orientation_anisotropy.magnitude,
                c.fabric.mean_shape,
                c.fabric.isotropic_cells,
                c.voids.density.magnitude,
                c.voids.fit.anisotropy.magnitude,
                c.voids.fit.scale,
                c.sff_error.0,
                c.sff_error.1,
            );
            for (i, j, _) in COMPONENTS {
                match &c.strain {
                    Some(e) => {
                        let _ = write!(
                            s,
                            ",{},{},{},{},{}",
                            e.mean[(i, j)],
                            e.walls[(i, j)],
                            e.positive_fraction[(i, j)],
                            e.positive_mean[(i, j)],
                            e.negative_mean[(i, j)]
                        );
                    }
                    None => s += ",,,,,",
                }
            }
            match &c.contact_motion {
                Some(m) => {
                    let _ = writeln!(
                        s,
                        ",{},{},{},{},{}",
                        m.contacts,
                        m.mean_sliding,
                        m.mean_rolling,
                        m.mean_rolling / m.mean_sliding,
                        m.counter_rotating
                    );
                }
                None => s += ",,,,,\n",
            }
        }
    }
    s
}

/// Every cell of one analysis: area, `pi sqrt(det Z)`, shape index,
/// valence, and the strain over its window (total and non-affine) when it
/// has one.
pub fn cells_csv(d: &CellDetail) -> String {
    let mut s =
        String::from("cell,area_m2,ellipse_area_m2,shape_index,valence,centroid_x_m,centroid_y_m");
    if !d.strain.is_empty() {
        for (_, _, n) in COMPONENTS {
            let _ = write!(s, ",{n}");
        }
        for (_, _, n) in COMPONENTS {
            let _ = write!(s, ",{n}_nonaffine");
        }
    }
    s.push('\n');
    for f in 0..d.area.len() {
        let c = centroid(&d.polygons[f]);
        let _ = write!(
            s,
            "{f},{:.17e},{:.17e},{:.17e},{},{:.17e},{:.17e}",
            d.area[f], d.ellipse_area[f], d.shape[f], d.valence[f], c.x, c.y
        );
        if let Some(e) = d.strain.get(f) {
            for (i, j, _) in COMPONENTS {
                let _ = write!(s, ",{:.17e}", e[(i, j)]);
            }
            for (i, j, _) in COMPONENTS {
                let _ = write!(s, ",{:.17e}", e[(i, j)] - d.walls[(i, j)]);
            }
        }
        s.push('\n');
    }
    s
}

/// Mean of a polygon's corners.
fn centroid(p: &[Vec2]) -> Vec2 {
    p.iter().fold(Vec2::zeros(), |a, b| a + b) / p.len().max(1) as Real
}

/// Writes the CSVs and figures of one run, or of several on shared axes
/// (a sweep), into `dir`; the per-cell files and maps only for one run.
pub fn write(dir: &Path, runs: &[Run]) -> Result<(), String> {
    let io = |e: std::io::Error| format!("writing into {}: {e}", dir.display());
    crate::output::write(dir, "cell_samples.csv", &samples_csv(runs)).map_err(io)?;
    if runs.iter().all(|(_, o)| o.track.samples.is_empty()) {
        return Ok(());
    }
    evolution(runs, &dir.join("cell_evolution.svg"))?;
    correlations(runs, &dir.join("cell_correlations.svg"))?;
    strain_fractions(runs, &dir.join("strain_fractions.svg"))?;
    contact_motion(runs, &dir.join("contact_motion.svg"))?;
    shapes_and_valences(runs, &dir.join("cell_shapes.svg"))?;
    if runs.len() == 1 {
        let o = runs[0].1;
        let t = &o.track;
        if let Some(d) = &t.initial {
            crate::output::write(dir, "cells_initial.csv", &cells_csv(d)).map_err(io)?;
            area_map(d, &runs[0].0, &dir.join("cells_map.svg"))?;
        }
        if let Some(d) = &t.last {
            crate::output::write(dir, "cells_final.csv", &cells_csv(d)).map_err(io)?;
        }
        if let Some(d) = &t.map {
            crate::output::write(dir, "cells_window.csv", &cells_csv(d)).map_err(io)?;
            strain_maps(d, &runs[0].0, t.window, &dir.join("strain_maps.svg"))?;
            strain_density(d, &runs[0].0, t.window, &dir.join("strain_density.svg"))?;
            roller_bearings(d, &runs[0].0, t.window, &dir.join("roller_bearings.svg"))?;
        }
    }
    Ok(())
}

const EPS_Q: &str = "eps_q at the window's start (%)";

/// One panel of `y(sample)` against eps_q for every run.
fn along(runs: &[Run], title: &str, y: &str, f: &dyn Fn(&CellSample) -> Real) -> Panel {
    let mut p = Panel::new(title, Axis::lin(EPS_Q), Axis::lin(y));
    for (k, (label, o)) in runs.iter().enumerate() {
        let pts = windows(o).map(|s| (100.0 * s.eps_q, f(s))).collect();
        p.series.push(Series::line(label, colour(k), pts));
    }
    p
}

/// Figs. 9, 10, 12 and 14 along the shearing.
fn evolution(runs: &[Run], path: &Path) -> Result<(), String> {
    let panels = vec![
        along(
            runs,
            "Void ratio from the cells, eq. 12 (Fig. 12a)",
            "e",
            &|s| s.stats.void_ratio(),
        ),
        along(
            runs,
            "Mean cell over mean disk area (Fig. 12b)",
            "A^v / A^p (all disks)",
            &|s| s.area_ratio_all(),
        ),
        along(
            runs,
            "Particle coordination without rattlers (Fig. 12c)",
            "omega^p",
            &|s| s.coordination_kept(),
        ),
        along(runs, "Cell coordination (Fig. 12d)", "omega^v", &|s| {
            s.stats.cell_coordination()
        }),
        along(runs, "Cell orientation anisotropy (Fig. 9)", "d^s", &|s| {
            s.fabric.orientation_anisotropy.magnitude
        }),
        along(runs, "Anisotropy of F^s, eq. 10 (Fig. 10)", "d^F", &|s| {
            s.fabric.anisotropy.magnitude
        }),
        along(
            runs,
            "Directional mean void vector length (Fig. 14)",
            "v0 (m)",
            &|s| s.voids.fit.scale,
        ),
        along(
            runs,
            "Void vector direction anisotropy (eq. 21)",
            "d^v",
            &|s| s.voids.density.magnitude,
        ),
        along(
            runs,
            "Void vector length anisotropy (eq. 22)",
            "B^v",
            &|s| s.voids.fit.anisotropy.magnitude,
        ),
        along(
            runs,
            "Stress-force-fabric error of eq. 2",
            "|eq. 2 - sigma| / p",
            &|s| s.sff_error.0,
        ),
        along(
            runs,
            "Stress-force-fabric error of eq. 7",
            "|eq. 7 - sigma| / p",
            &|s| s.sff_error.1,
        ),
    ];
    figure(
        path,
        "Void cells along the shearing (Li et al.); one point per window",
        &panels,
        2,
        640,
        400,
    )
}

/// Fig. 15 (v0 against the mean cell area) and Fig. 16 (d^F against the
/// other anisotropies), every window of every run.
fn correlations(runs: &[Run], path: &Path) -> Result<(), String> {
    let scatter = |title: &str, x: &str, y: &str, f: &dyn Fn(&CellSample, Real) -> (Real, Real)| {
        let mut p = Panel::new(title, Axis::lin(x), Axis::lin(y));
        for (k, (label, o)) in runs.iter().enumerate() {
            // d^c comes from the shearing record nearest the window start.
            let pts = windows(o)
                .map(|s| {
                    let dc = o
                        .series
                        .iter()
                        .find(|r| r.eps_q >= s.eps_q)
                        .map(|r| r.contact_anisotropy.0)
                        .unwrap_or(Real::NAN);
                    f(s, dc)
                })
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .collect();
            p.series.push(Series::points(
                label,
                colour(k),
                pts,
                crate::study::plot::Marker::Dot,
            ));
        }
        p
    };
    let panels = vec![
        scatter(
            "Fig. 15: size descriptors",
            "mean cell area A^v (m^2)",
            "v0 (m)",
            &|s, _| (s.stats.mean_cell_area(), s.voids.fit.scale),
        ),
        scatter(
            "Fig. 16a: d^F against d^c",
            "d^c (contact normals)",
            "d^F",
            &|s, dc| (dc, s.fabric.anisotropy.magnitude),
        ),
        scatter(
            "Fig. 16b: d^F against d^s",
            "d^s (cell orientations)",
            "d^F",
            &|s, _| {
                (
                    s.fabric.orientation_anisotropy.magnitude,
                    s.fabric.anisotropy.magnitude,
                )
            },
        ),
        scatter(
            "Fig. 16c: d^F against d^v",
            "d^v (void vector directions)",
            "d^F",
            &|s, _| (s.voids.density.magnitude, s.fabric.anisotropy.magnitude),
        ),
        scatter(
            "Fig. 16d: d^F against B^v",
            "B^v (void vector lengths)",
            "d^F",
            &|s, _| {
                (
                    s.voids.fit.anisotropy.magnitude,
                    s.fabric.anisotropy.magnitude,
                )
            },
        ),
    ];
    figure(
        path,
        "Correlations of the cell fabrics (Li et al., Figs. 15-16)",
        &panels,
        2,
        600,
        420,
    )
}

/// Fig. 19: the area fractions of positive e22 and negative e11, and the
/// mean magnitudes of the components, window by window.
fn strain_fractions(runs: &[Run], path: &Path) -> Result<(), String> {
    let get = |f: fn(&crate::walled_cells::StrainSplit) -> Real| {
        move |s: &CellSample| s.strain.as_ref().map(f).unwrap_or(Real::NAN)
    };
    let panels = vec![
        along(
            runs,
            "Area fraction with e22 > 0 (compression)",
            "fraction",
            &get(|e| e.positive_fraction[(1, 1)]),
        ),
        along(
            runs,
            "Area fraction with e11 < 0 (extension)",
            "fraction",
            &get(|e| 1.0 - e.positive_fraction[(0, 0)]),
        ),
        along(
            runs,
            "Mean positive e22 and mean |negative e11|",
            "strain over the window",
            &get(|e| 0.5 * (e.positive_mean[(1, 1)] - e.negative_mean[(0, 0)])),
        ),
        along(
            runs,
            "Mean positive e12, e21 (shear)",
            "strain over the window",
            &get(|e| 0.5 * (e.positive_mean[(0, 1)] + e.positive_mean[(1, 0)])),
        ),
    ];
    figure(
        path,
        "Void-cell strains per window (Li et al., Fig. 19; e = -grad u, compression positive)",
        &panels,
        2,
        640,
        400,
    )
}

/// The rolling-to-sliding ratio and the counter-rotating fraction of the
/// load-bearing contacts, and the sliding fraction of the shearing
/// records.
fn contact_motion(runs: &[Run], path: &Path) -> Result<(), String> {
    let get = |f: fn(&crate::walled_cells::ContactMotion) -> Real| {
        move |s: &CellSample| s.contact_motion.as_ref().map(f).unwrap_or(Real::NAN)
    };
    let mut sliding = Panel::new(
        "Sliding contacts, |f_t| = mu f_n (every increment)",
        Axis::lin("eps_q (%)"),
        Axis::lin("fraction of touching contacts"),
    );
    for (k, (label, o)) in runs.iter().enumerate() {
        let pts = o
            .series
            .iter()
            .map(|r| (100.0 * r.eps_q, r.sliding_fraction))
            .collect();
        let mut s = Series::line(label, colour(k), pts);
        s.marker = crate::study::plot::Marker::None;
        sliding.series.push(s);
    }
    let panels = vec![
        along(
            runs,
            "Rolling over sliding (Kuhn and Bagi)",
            "mean |rolling| / mean |sliding|",
            &get(|m| m.mean_rolling / m.mean_sliding),
        ),
        along(
            runs,
            "Counter-rotating neighbours (roller bearings)",
            "fraction of bearing contacts",
            &get(|m| m.counter_rotating),
        ),
        sliding,
    ];
    figure(
        path,
        "Contact kinematics over each window",
        &panels,
        3,
        560,
        400,
    )
}

/// Figs. 7, 8 and 13: `pi sqrt(det Z)` against the area, the density of
/// the shape index before and after shearing, and the cells by valence.
fn shapes_and_valences(runs: &[Run], path: &Path) -> Result<(), String> {
    let mut ellipse = Panel::new(
        "Fig. 7: pi sqrt(det Z) against the cell area (before shearing)",
        Axis::lin("A^v / mean A^p"),
        Axis::lin("pi sqrt(det Z) / mean A^p"),
    );
    let mut pdf = [
        Panel::new(
            "Fig. 8a: shape index, before shearing",
            Axis::lin("Delta^v"),
            Axis::lin("dP / dDelta^v"),
        ),
        Panel::new(
            "Fig. 8b: shape index, end of shearing",
            Axis::lin("Delta^v"),
            Axis::lin("dP / dDelta^v"),
        ),
    ];
    let mut prob = Panel::new(
        "Fig. 13: probability by valence",
        Axis::lin("valence"),
        Axis::lin("fraction of cells"),
    );
    let mut mean = Panel::new(
        "Fig. 13: mean area by valence (solid: before, points: end)",
        Axis::lin("valence"),
        Axis::lin("mean A^v / mean A^p"),
    );
    let mut top = 0.0f64;
    for (k, (label, o)) in runs.iter().enumerate() {
        let details = [o.track.initial.as_ref(), o.track.last.as_ref()];
        let ap = o.cells[0].mean_particle_area();
        if let Some(d) = details[0] {
            let pts: Vec<(f64, f64)> = d
                .area
                .iter()
                .zip(&d.ellipse_area)
                .map(|(a, z)| (a / ap, z / ap))
                .collect();
            top = pts.iter().fold(top, |t, p| t.max(p.0));
            ellipse.series.push(Series::points(
                label,
                colour(k),
                pts,
                crate::study::plot::Marker::Dot,
            ));
        }
        for (t, d) in details.iter().enumerate() {
            let Some(d) = d else { continue };
            pdf[t].series.push(Series::line(
                label,
                colour(k),
                weighted_density(&d.shape, None, 0.0, 1.0, 20),
            ));
            let vmax = d.valence.iter().copied().max().unwrap_or(3).min(16) as usize;
            let (mut count, mut area) = (vec![0u64; vmax + 1], vec![0.0; vmax + 1]);
            dem2d::fabric::valence_histogram(&d.valence, &d.area, &mut count, &mut area)
                .map_err(|e| format!("valence histogram: {}", e.as_str()))?;
            let n = d.area.len() as f64;
            let ap = if t == 0 {
                ap
            } else {
                o.cells[1].mean_particle_area()
            };
            let p: Vec<(f64, f64)> = (3..=vmax)
                .map(|v| (v as f64, count[v] as f64 / n))
                .collect();
            let m: Vec<(f64, f64)> = (3..=vmax)
                .filter(|&v| count[v] > 0)
                .map(|v| (v as f64, area[v] / count[v] as f64 / ap))
                .collect();
            let name = if t == 0 { label.clone() } else { String::new() };
            if t == 0 {
                prob.series.push(Series::line(&name, colour(k), p));
                mean.series.push(Series::line(&name, colour(k), m));
            } else {
                prob.series.push(Series::points(
                    &name,
                    colour(k),
                    p,
                    crate::study::plot::Marker::Ring,
                ));
                mean.series.push(Series::points(
                    &name,
                    colour(k),
                    m,
                    crate::study::plot::Marker::Ring,
                ));
            }
        }
    }
    ellipse.series.push(Series {
        marker: crate::study::plot::Marker::None,
        ..Series::line(
            "y = x",
            plotters::style::RGBColor(0, 0, 0),
            vec![(0.0, 0.0), (top, top)],
        )
    });
    let [a, b] = pdf;
    figure(
        path,
        "Void-cell shapes and valences (Li et al., Figs. 7, 8, 13)",
        &[ellipse, a, b, prob, mean],
        2,
        620,
        420,
    )
}

/// Fig. 18: the area-fraction densities `W` of the four components over
/// the map window (eq. 24).
fn strain_density(d: &CellDetail, label: &str, window: Real, path: &Path) -> Result<(), String> {
    let mut panels = vec![
        Panel::new(
            "Normal components",
            Axis::lin("e over the window"),
            Axis::lin("W (area fraction density)"),
        ),
        Panel::new(
            "Shear components",
            Axis::lin("e over the window"),
            Axis::lin("W (area fraction density)"),
        ),
    ];
    let mut csv = String::from("component,e,W\n");
    let span = 8.0 * window;
    for (k, (i, j, n)) in COMPONENTS.iter().enumerate() {
        let v: Vec<Real> = d.strain.iter().map(|e| e[(*i, *j)]).collect();
        let w = weighted_density(&v, Some(&d.area), -span, span, 64);
        for (x, y) in &w {
            let _ = writeln!(csv, "{n},{x},{y}");
        }
        let p = if i == j { 0 } else { 1 };
        let mut s = Series::line(n, colour(k), w);
        s.marker = crate::study::plot::Marker::None;
        panels[p].series.push(s);
        panels[p]
            .notes
            .push(format!("{n}: walls {:.4}", d.walls[(*i, *j)]));
    }
    crate::output::write_atomic(&path.with_extension("csv"), &csv)?;
    figure(
        path,
        &format!(
            "Area-fraction densities of the cell strains, eps_q {:.1} % to {:.1} % ({label}; Li et al., Fig. 18)",
            100.0 * d.eps_q,
            100.0 * (d.eps_q + window)
        ),
        &panels,
        2,
        640,
        420,
    )
}

fn points(p: &[Vec2], map: &dyn Fn(Vec2) -> (f64, f64)) -> String {
    p.iter()
        .map(|v| {
            let (x, y) = map(*v);
            format!("{x:.1},{y:.1}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `v` in [-1, 1] as blue (negative) through white to red (positive).
fn diverging(v: f64) -> String {
    let v = v.clamp(-1.0, 1.0);
    let (r, g, b) = if v >= 0.0 {
        (255.0, 255.0 * (1.0 - v), 255.0 * (1.0 - v))
    } else {
        (255.0 * (1.0 + v), 255.0 * (1.0 + v), 255.0)
    };
    format!("rgb({r:.0},{g:.0},{b:.0})")
}

/// The 95th percentile of `|v|` (at least `floor`).
fn scale_of(v: &[Real], floor: Real) -> Real {
    let mut a: Vec<Real> = v
        .iter()
        .map(|x| x.abs())
        .filter(|x| x.is_finite())
        .collect();
    a.sort_by(|x, y| x.total_cmp(y));
    a.get(((a.len() as f64 * 0.95) as usize).min(a.len().saturating_sub(1)))
        .copied()
        .unwrap_or(floor)
        .max(floor)
}

/// Fig. 6: the cells before shearing, shaded by area.
fn area_map(d: &CellDetail, label: &str, path: &Path) -> Result<(), String> {
    let (map, h, _) = frame(&d.polygon, 860.0);
    let top = scale_of(&d.area, Real::MIN_POSITIVE);
    let mut s = svg_open(900.0, h + 70.0);
    let _ = writeln!(
        s,
        "<text x=\"20\" y=\"26\" font-family=\"sans-serif\" font-size=\"18\">Void cells before shearing, {label}: {} cells, darker is larger (saturating at {top:.3e} m^2) (Li et al., Fig. 6)</text>\n<g transform=\"translate(20,45)\">",
        d.area.len()
    );
    for (poly, a) in d.polygons.iter().zip(&d.area) {
        let g = (235.0 * (1.0 - (a / top).min(1.0))) as u8 + 20;
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"rgb({g},{g},{g})\" stroke=\"#b0b0b0\" stroke-width=\"0.3\"/>",
            points(poly, &map)
        );
    }
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n</g>\n</svg>",
        points(&d.polygon, &map)
    );
    crate::output::write_atomic(path, &s)
}

/// Fig. 17: the four non-affine strain components of every cell over the
/// map window, red positive, blue negative, saturating at the 95th
/// percentile of each component's magnitude.
fn strain_maps(d: &CellDetail, label: &str, window: Real, path: &Path) -> Result<(), String> {
    let w = 560.0;
    let (map, h, _) = frame(&d.polygon, w);
    let mut s = svg_open(2.0 * w + 60.0, 2.0 * (h + 40.0) + 50.0);
    let _ = writeln!(
        s,
        "<text x=\"20\" y=\"26\" font-family=\"sans-serif\" font-size=\"18\">Non-affine cell strains, eps_q {:.1} % to {:.1} %, {label} (Li et al., Fig. 17; red positive, blue negative)</text>",
        100.0 * d.eps_q,
        100.0 * (d.eps_q + window)
    );
    for (k, (i, j, n)) in COMPONENTS.iter().enumerate() {
        let v: Vec<Real> = d
            .strain
            .iter()
            .map(|e| e[(*i, *j)] - d.walls[(*i, *j)])
            .collect();
        let top = scale_of(&v, 1e-12);
        let (ox, oy) = (
            20.0 + (k % 2) as f64 * (w + 20.0),
            45.0 + (k / 2) as f64 * (h + 40.0),
        );
        let _ = writeln!(
            s,
            "<g transform=\"translate({ox:.0},{oy:.0})\">\n<text x=\"0\" y=\"14\" font-family=\"sans-serif\" font-size=\"15\">{n} - walls' {n} (colour scale +-{top:.2e})</text>\n<g transform=\"translate(0,22)\">"
        );
        for (poly, x) in d.polygons.iter().zip(&v) {
            let _ = writeln!(
                s,
                "<polygon points=\"{}\" fill=\"{}\" stroke=\"none\"/>",
                points(poly, &map),
                diverging(x / top)
            );
        }
        let _ = writeln!(
            s,
            "<polygon points=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"1.5\"/>\n</g>\n</g>",
            points(&d.polygon, &map)
        );
    }
    s += "</svg>\n";
    crate::output::write_atomic(path, &s)
}

/// The roller-bearing map: the disks, and the load-bearing contacts whose
/// disks turned fast in opposite senses over the map window.
fn roller_bearings(d: &CellDetail, label: &str, window: Real, path: &Path) -> Result<(), String> {
    let (map, h, scale) = frame(&d.polygon, 860.0);
    let mut s = svg_open(900.0, h + 70.0);
    let _ = writeln!(
        s,
        "<text x=\"20\" y=\"26\" font-family=\"sans-serif\" font-size=\"15\">Roller bearings, eps_q {:.1} % to {:.1} %, {label}: {} fast counter-rotating contacts (red)</text>\n<g transform=\"translate(20,45)\">",
        100.0 * d.eps_q,
        100.0 * (d.eps_q + window),
        d.counter_rotating.len()
    );
    for (x, r) in &d.disks {
        let (cx, cy) = map(*x);
        let _ = writeln!(
            s,
            "<circle cx=\"{cx:.1}\" cy=\"{cy:.1}\" r=\"{:.2}\" fill=\"none\" stroke=\"#c8c8c8\" stroke-width=\"0.5\"/>",
            r * scale
        );
    }
    for (a, b) in &d.counter_rotating {
        let ((x1, y1), (x2, y2)) = (map(*a), map(*b));
        let _ = writeln!(
            s,
            "<line x1=\"{x1:.1}\" y1=\"{y1:.1}\" x2=\"{x2:.1}\" y2=\"{y2:.1}\" stroke=\"#d62728\" stroke-width=\"1.5\"/>"
        );
    }
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>\n</g>\n</svg>",
        points(&d.polygon, &map)
    );
    crate::output::write_atomic(path, &s)
}

/// Fig. 11: the structure before shearing against the friction, with and
/// without rattlers (the first sample of each run).
pub fn against_friction(runs: &[(f64, &WalledOutcome)], path: &Path) -> Result<(), String> {
    let first = |o: &WalledOutcome| o.track.samples.first().copied();
    let pts = |f: &dyn Fn(&CellSample) -> Real| -> Vec<(f64, f64)> {
        runs.iter()
            .filter(|(mu, _)| *mu <= 1.0)
            .filter_map(|(mu, o)| first(o).map(|s| (*mu, f(&s))))
            .collect()
    };
    let mut a = Panel::new(
        "Fig. 11a: coordination before shearing",
        Axis::lin("mu (mu = 10 left out, as in the paper)"),
        Axis::lin("coordination"),
    );
    a.series.push(Series::line(
        "omega^p, all disks",
        colour(0),
        pts(&|s| s.coordination_all()),
    ));
    a.series.push(Series::line(
        "omega^p, without rattlers",
        colour(1),
        pts(&|s| s.coordination_kept()),
    ));
    a.series.push(Series::line(
        "omega^v",
        colour(2),
        pts(&|s| s.stats.cell_coordination()),
    ));
    let mut b = Panel::new(
        "Fig. 11b: cell characteristics",
        Axis::lin("mu"),
        Axis::lin("ratio"),
    );
    b.series.push(Series::line(
        "A^v / A^p, all disks",
        colour(0),
        pts(&|s| s.area_ratio_all()),
    ));
    b.series.push(Series::line(
        "A^v / A^p, without rattlers",
        colour(1),
        pts(&|s| s.area_ratio_kept()),
    ));
    b.series.push(Series::line(
        "omega^v / omega^p (without rattlers)",
        colour(2),
        pts(&|s| s.stats.cell_coordination() / s.coordination_kept()),
    ));
    figure(
        path,
        "The internal structure before shearing (Li et al., Fig. 11)",
        &[a, b],
        2,
        640,
        440,
    )
}

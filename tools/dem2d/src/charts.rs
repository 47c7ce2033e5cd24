//! Figures: the stress-strain chart (Kuhn (slip structures) Fig. 2a, Kuhn (particle rotations) Fig. 1b)
//! and the maps of void cells and particles (Kuhn (slip structures) Fig. 3, Kuhn (particle rotations)
//! Figs. 2 and 3), drawn with plotters into SVG.

use crate::experiment::Loading;
use crate::scene_file::SceneFile;
use crate::snapshot::Analysis;
use plotters::prelude::*;
use std::path::Path;

type DrawResult = Result<(), String>;

fn e<E: std::fmt::Debug>(x: E) -> String {
    format!("chart: {x:?}")
}

/// `(sigma22 - sigma11) / p0` and the volumetric strain against the
/// vertical strain (in %), with the snapshot strains marked.
pub fn stress_strain(o: &Loading, sf: &SceneFile, path: &Path) -> DrawResult {
    let root = SVGBackend::new(path, (900, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, bottom) = root.split_vertically(560);
    let mut pts: Vec<(f64, f64)> = Vec::new();
    let mut vol: Vec<(f64, f64)> = Vec::new();
    for r in &o.series {
        let s = r.stress;
        pts.push((
            100.0 * r.strain_vertical,
            (s[(0, 0)] - s[(1, 1)]) / o.run.p0,
        ));
        vol.push((100.0 * r.strain_vertical, 100.0 * r.strain_volumetric));
    }
    let xmax = pts.iter().map(|p| p.0).fold(1e-6, f64::max);
    let ymax = pts.iter().map(|p| p.1).fold(1e-6, f64::max) * 1.1;
    let ymin = pts.iter().map(|p| p.1).fold(0.0, f64::min);
    let mut c = ChartBuilder::on(&top)
        .caption(
            "Biaxial compression at constant lateral stress",
            ("sans-serif", 24),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..xmax, ymin..ymax)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("vertical strain -e22 (%)")
        .y_desc("(sigma22 - sigma11) / p0")
        .draw()
        .map_err(e)?;
    c.draw_series(LineSeries::new(pts.iter().cloned(), BLUE.stroke_width(2)))
        .map_err(e)?
        .label("deviator stress")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE));
    for s in &sf.snapshots.strains {
        let x = 100.0 * s;
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x, ymin), (x, ymax)],
            RED.mix(0.6),
        )))
        .map_err(e)?;
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    let vmin = vol.iter().map(|p| p.1).fold(0.0, f64::min);
    let vmax = vol.iter().map(|p| p.1).fold(0.0, f64::max);
    let pad = 0.05 * (vmax - vmin).max(1e-6);
    let mut c = ChartBuilder::on(&bottom)
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..xmax, (vmin - pad)..(vmax + pad))
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("vertical strain -e22 (%)")
        .y_desc("volumetric strain (%, dilation +)")
        .draw()
        .map_err(e)?;
    c.draw_series(LineSeries::new(vol, BLACK.stroke_width(2)))
        .map_err(e)?;
    root.present().map_err(e)
}

/// A grey level for `t` in `[0, 1]` (0 white, 1 black).
fn grey(t: f64) -> RGBColor {
    let g = (255.0 * (1.0 - t.clamp(0.0, 1.0))) as u8;
    RGBColor(g, g, g)
}

/// The `q`-quantile of the positive values of `v` (1 when none).
fn positive_quantile(v: &[f64], q: f64) -> f64 {
    let mut p: Vec<f64> = v.iter().cloned().filter(|x| *x > 0.0).collect();
    if p.is_empty() {
        return 1.0;
    }
    p.sort_by(f64::total_cmp);
    p[((q * (p.len() - 1) as f64) as usize).min(p.len() - 1)]
}

/// The void cells shaded by `value` (positive values only, darker is
/// larger, saturating at the 95th percentile).
pub fn cell_map(
    a: &Analysis,
    value: &dyn Fn(usize) -> f64,
    title: &str,
    path: &Path,
) -> DrawResult {
    let h = a.start.h;
    let (w, hh) = (h[(0, 0)], h[(1, 1)]);
    let px = 900u32;
    let py = ((px as f64) * hh / w) as u32 + 60;
    let root = SVGBackend::new(path, (px, py)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut c = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(10)
        .build_cartesian_2d(0.0..w, 0.0..hh)
        .map_err(e)?;
    let vals: Vec<f64> = (0..a.cells.len()).map(value).collect();
    let top = positive_quantile(&vals, 0.95);
    c.draw_series(a.cells.iter().zip(&vals).map(|(cell, v)| {
        let pts: Vec<(f64, f64)> = cell.polygon.iter().map(|p| (p.x, p.y)).collect();
        Polygon::new(pts, grey(v / top).filled())
    }))
    .map_err(e)?;
    c.draw_series(a.cells.iter().map(|cell| {
        let mut pts: Vec<(f64, f64)> = cell.polygon.iter().map(|p| (p.x, p.y)).collect();
        pts.push(pts[0]);
        PathElement::new(pts, RGBColor(170, 170, 170).stroke_width(1))
    }))
    .map_err(e)?;
    root.present().map_err(e)
}

/// The particles, filled dark where they rotate counter-clockwise over the
/// interval (Kuhn (particle rotations) Fig. 3), outlined in red where they are among the
/// most rapidly rotating; rattlers in light grey.
pub fn spin_map(a: &Analysis, path: &Path) -> DrawResult {
    let st = &a.start;
    let (w, hh) = (st.h[(0, 0)], st.h[(1, 1)]);
    let px = 900u32;
    let py = ((px as f64) * hh / w) as u32 + 60;
    let root = SVGBackend::new(path, (px, py)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut c = ChartBuilder::on(&root)
        .caption(
            "Particles rotating counter-clockwise (dark); fastest outlined red",
            ("sans-serif", 20),
        )
        .margin(10)
        .build_cartesian_2d(0.0..w, 0.0..hh)
        .map_err(e)?;
    let scale = (c.plotting_area().dim_in_pixel().0 as f64) / w;
    c.draw_series((0..st.x.len()).map(|i| {
        let r = (st.r[i] * scale).max(1.0) as i32;
        let fill = if !a.load_bearing[i] {
            RGBColor(230, 230, 230)
        } else if a.rotation[i] > 0.0 {
            RGBColor(60, 60, 60)
        } else {
            WHITE
        };
        Circle::new((st.x[i].x, st.x[i].y), r, fill.filled())
    }))
    .map_err(e)?;
    c.draw_series((0..st.x.len()).map(|i| {
        let r = (st.r[i] * scale).max(1.0) as i32;
        let style = if a.fastest[i] {
            RED.stroke_width(2)
        } else {
            RGBColor(120, 120, 120).stroke_width(1)
        };
        Circle::new((st.x[i].x, st.x[i].y), r, style)
    }))
    .map_err(e)?;
    root.present().map_err(e)
}

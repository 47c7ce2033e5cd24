//! Figures of the walled experiment: the stress ratio and the volumetric
//! strain against the deviatoric strain (Li et al., Fig. 2) and the force
//! chains with line widths proportional to the contact force (Fig. 3).

use crate::walled::{Network, WalledOutcome};
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

fn e<E: std::fmt::Debug>(x: E) -> String {
    format!("chart: {x:?}")
}

/// Curves `(label, points)` on one chart of `title` into `area`.
fn curves(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    curves_against(
        area,
        title,
        "deviatoric strain eps_q = eps1 - eps2 (%)",
        y_desc,
        series,
    )
}

/// Curves `(label, points)` against `x_desc` on one chart.
fn curves_against(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[(String, Vec<(f64, f64)>)],
) -> Result<(), String> {
    let all = series.iter().flat_map(|(_, p)| p.iter());
    let xmax = all.clone().map(|p| p.0).fold(1e-6, f64::max);
    let ymin = all.clone().map(|p| p.1).fold(0.0, f64::min);
    let ymax = all.map(|p| p.1).fold(1e-6, f64::max);
    let pad = 0.05 * (ymax - ymin).max(1e-9);
    let mut c = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..xmax, (ymin - pad)..(ymax + pad))
        .map_err(e)?;
    c.configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(e)?;
    for (k, (label, pts)) in series.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        c.draw_series(LineSeries::new(pts.iter().cloned(), colour.stroke_width(2)))
            .map_err(e)?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour));
    }
    if series.len() > 1 || !series[0].0.is_empty() {
        c.configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    Ok(())
}

/// Li et al. Fig. 2: `eta = q / p` and `eps_v` (compression positive)
/// against `eps_q`, one curve per run.
pub fn response(runs: &[(String, &WalledOutcome)], path: &Path) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, bottom) = root.split_vertically(520);
    let eta: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|(l, o)| {
            let p = o
                .series
                .iter()
                .map(|r| (100.0 * r.eps_q, r.measures.eta))
                .collect();
            (l.clone(), p)
        })
        .collect();
    curves(
        &top,
        "Shearing at constant mean pressure",
        "stress ratio eta = q / p",
        &eta,
    )?;
    let vol: Vec<(String, Vec<(f64, f64)>)> = runs
        .iter()
        .map(|(l, o)| {
            let p = o
                .series
                .iter()
                .map(|r| (100.0 * r.eps_q, 100.0 * r.eps_v))
                .collect();
            (l.clone(), p)
        })
        .collect();
    curves(
        &bottom,
        "",
        "volumetric strain eps_v (%, contraction +)",
        &vol,
    )?;
    root.present().map_err(e)
}

/// Li et al. Fig. 3: every disk-disk contact as a line between the centres
/// and every wall contact as a line from the centre to the contact point,
/// its width proportional to the normal force (the largest force 6 px
/// wide); disks in light outline, the polygon in black.
pub fn force_chains(n: &Network, title: &str, path: &Path) -> Result<(), String> {
    let px = 900.0;
    let (to_box, py, scale) = frame(&n.polygon, px);
    let pad = 20.0;
    let map = |v: dem2d::geom::Vec2| {
        let (x, y) = to_box(v);
        (pad + x, pad + 30.0 + y)
    };
    let fmax = n
        .contacts
        .iter()
        .map(|c| c.2)
        .chain(n.wall_contacts.iter().map(|c| c.2))
        .fold(0.0, f64::max)
        .max(f64::MIN_POSITIVE);
    let mut s = svg_open(px + 2.0 * pad, py + 2.0 * pad + 30.0);
    let _ = writeln!(
        s,
        "<text x=\"{pad}\" y=\"24\" font-family=\"sans-serif\" font-size=\"18\">{title} (line width proportional to the normal force; largest {fmax:.3e} N)</text>"
    );
    for (x, r) in n.x.iter().zip(&n.r) {
        let (cx, cy) = map(*x);
        let _ = writeln!(
            s,
            "<circle cx=\"{cx:.2}\" cy=\"{cy:.2}\" r=\"{:.2}\" fill=\"none\" stroke=\"#d0d0d0\" stroke-width=\"0.5\"/>",
            r * scale
        );
    }
    let mut line = |a: dem2d::geom::Vec2, b: dem2d::geom::Vec2, f: f64| {
        let (x1, y1) = map(a);
        let (x2, y2) = map(b);
        let _ = writeln!(
            s,
            "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"black\" stroke-width=\"{:.3}\"/>",
            6.0 * f / fmax
        );
    };
    for &(i, j, f) in &n.contacts {
        line(n.x[i], n.x[j], f);
    }
    for &(i, p, f) in &n.wall_contacts {
        line(n.x[i], p, f);
    }
    let pts: Vec<String> = n
        .polygon
        .iter()
        .map(|v| {
            let (x, y) = map(*v);
            format!("{x:.2},{y:.2}")
        })
        .collect();
    let _ = writeln!(
        s,
        "<polygon points=\"{}\" fill=\"none\" stroke=\"black\" stroke-width=\"2\"/>",
        pts.join(" ")
    );
    s += "</svg>\n";
    crate::output::write_atomic(path, &s)
}

/// A map of a polygon's bounding box into a box `w` wide, y up: the point
/// map (origin at the box's upper left), the box's height and the scale
/// (pixels per unit length).
pub(crate) fn frame(
    polygon: &[dem2d::geom::Vec2],
    w: f64,
) -> (impl Fn(dem2d::geom::Vec2) -> (f64, f64), f64, f64) {
    let (mut lo, mut hi) = (polygon[0], polygon[0]);
    for p in polygon {
        lo = dem2d::geom::Vec2::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = dem2d::geom::Vec2::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let scale = w / (hi.x - lo.x);
    let h = (hi.y - lo.y) * scale;
    (
        move |v: dem2d::geom::Vec2| ((v.x - lo.x) * scale, (hi.y - v.y) * scale),
        h,
        scale,
    )
}

/// The opening of an SVG file `w` x `h` with a white background.
pub(crate) fn svg_open(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    )
}

/// Li et al. Fig. 1: the void ratio before shearing against the friction
/// coefficient (`(mu, e)` pairs; a logarithmic axis would hide mu = 0, so
/// mu above 1 is drawn at its place on a linear axis clipped at 1.2 and
/// labelled).
pub fn void_ratio_against_friction(points: &[(f64, f64)], path: &Path) -> Result<(), String> {
    let root = SVGBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let shown: Vec<(f64, f64)> = points.iter().map(|&(m, v)| (m.min(1.2), v)).collect();
    let ymin = shown.iter().map(|p| p.1).fold(f64::MAX, f64::min);
    let ymax = shown.iter().map(|p| p.1).fold(f64::MIN, f64::max);
    let pad = 0.1 * (ymax - ymin).max(1e-3);
    let mut c = ChartBuilder::on(&root)
        .caption("Void ratio before shearing", ("sans-serif", 22))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.05..1.25, (ymin - pad)..(ymax + pad))
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("particle friction coefficient mu (mu > 1 drawn at 1.2)")
        .y_desc("void ratio e")
        .draw()
        .map_err(e)?;
    let mut sorted = shown.clone();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    c.draw_series(LineSeries::new(
        sorted.iter().cloned(),
        BLUE.stroke_width(2),
    ))
    .map_err(e)?;
    c.draw_series(points.iter().zip(&shown).map(|(&(m, _), &(x, y))| {
        EmptyElement::at((x, y))
            + Circle::new((0, 0), 5, BLUE.filled())
            + Text::new(format!("mu = {m}"), (8, -14), ("sans-serif", 14))
    }))
    .map_err(e)?;
    root.present().map_err(e)
}

/// Li et al. Figs. 4 and 5: the contact-normal anisotropy `d^c` and the
/// force anisotropy `B^f` against `eps_q`, and `B^f` against `d^c` with the
/// line of equality.
pub fn anisotropy(runs: &[(String, &WalledOutcome)], path: &Path) -> Result<(), String> {
    let root = SVGBackend::new(path, (900, 1400)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let parts = root.split_evenly((3, 1));
    let pick = |f: &dyn Fn(&dem2d::protocol::walled::ShearRecord) -> (f64, f64)| {
        runs.iter()
            .map(|(l, o)| {
                let p: Vec<(f64, f64)> = o
                    .series
                    .iter()
                    .map(f)
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                (l.clone(), p)
            })
            .collect::<Vec<_>>()
    };
    curves(
        &parts[0],
        "Contact-normal anisotropy",
        "d^c",
        &pick(&|r| (100.0 * r.eps_q, r.contact_anisotropy.0)),
    )?;
    curves(
        &parts[1],
        "Contact-force anisotropy",
        "B^f",
        &pick(&|r| (100.0 * r.eps_q, r.force_anisotropy.0)),
    )?;
    let mut both = pick(&|r| (r.contact_anisotropy.0, r.force_anisotropy.0));
    let top = both
        .iter()
        .flat_map(|(_, p)| p.iter().map(|q| q.0.max(q.1)))
        .fold(1e-3, f64::max);
    both.push(("B^f = d^c".into(), vec![(0.0, 0.0), (top, top)]));
    curves_against(
        &parts[2],
        "Force against fabric anisotropy",
        "d^c",
        "B^f",
        &both,
    )?;
    root.present().map_err(e)
}

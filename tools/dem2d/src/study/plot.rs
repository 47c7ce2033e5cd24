//! Small chart helpers over plotters: panels of point and line series on
//! linear or logarithmic axes (log axes are drawn as log10 coordinates with
//! decade labels), reference lines and notes.

use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn e<E: std::fmt::Debug>(x: E) -> String {
    format!("chart: {x:?}")
}

/// The study's colours, one per integrator or sweep.
pub const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(90, 90, 90),
];

/// How a series marks its points.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Marker {
    /// Filled circle.
    Dot,
    /// A cross (unstable or failed points).
    Cross,
    /// Open circle.
    Ring,
    /// No marker (line only).
    None,
}

/// One series of a panel.
#[derive(Clone, Debug)]
pub struct Series {
    /// Legend text (empty: no legend entry).
    pub name: String,
    /// Colour.
    pub color: RGBColor,
    /// Points in data coordinates.
    pub pts: Vec<(f64, f64)>,
    /// Join the points with a line.
    pub line: bool,
    /// Point marker.
    pub marker: Marker,
}

impl Series {
    /// Points joined by a line, with dots.
    pub fn line(name: &str, color: RGBColor, pts: Vec<(f64, f64)>) -> Series {
        Series {
            name: name.into(),
            color,
            pts,
            line: true,
            marker: Marker::Dot,
        }
    }

    /// Points only.
    pub fn points(name: &str, color: RGBColor, pts: Vec<(f64, f64)>, marker: Marker) -> Series {
        Series {
            name: name.into(),
            color,
            pts,
            line: false,
            marker,
        }
    }
}

/// One axis.
#[derive(Clone, Debug)]
pub struct Axis {
    /// Label.
    pub desc: String,
    /// Logarithmic.
    pub log: bool,
    /// Range in data coordinates (None: from the data).
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis.
    pub fn lin(desc: &str) -> Axis {
        Axis {
            desc: desc.into(),
            log: false,
            range: None,
        }
    }

    /// A logarithmic axis.
    pub fn log(desc: &str) -> Axis {
        Axis {
            desc: desc.into(),
            log: true,
            range: None,
        }
    }

    /// With a fixed range.
    pub fn range(mut self, lo: f64, hi: f64) -> Axis {
        self.range = Some((lo, hi));
        self
    }

    fn map(&self, v: f64) -> f64 {
        if self.log {
            v.max(1e-300).log10()
        } else {
            v
        }
    }
}

/// One panel of a figure.
#[derive(Clone, Debug)]
pub struct Panel {
    /// Caption.
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// The series.
    pub series: Vec<Series>,
    /// Vertical reference lines (data x, label).
    pub vlines: Vec<(f64, String)>,
    /// Horizontal reference lines (data y, label).
    pub hlines: Vec<(f64, String)>,
    /// Lines of text in the upper left of the plot.
    pub notes: Vec<String>,
    /// Legend in the lower right instead of the upper right.
    pub legend_low: bool,
    /// Legend on the left instead of the right.
    pub legend_left: bool,
}

impl Panel {
    /// An empty panel.
    pub fn new(title: &str, x: Axis, y: Axis) -> Panel {
        Panel {
            title: title.into(),
            x,
            y,
            series: Vec::new(),
            vlines: Vec::new(),
            hlines: Vec::new(),
            notes: Vec::new(),
            legend_low: false,
            legend_left: false,
        }
    }
}

/// Compact number text: `0.05`, `20`, `1e-4`, `3e5`.
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 {
        return "0".into();
    }
    if !(1e-3..1e5).contains(&a) {
        // Three significant digits, trailing zeros of the mantissa dropped.
        let s = format!("{v:.2e}");
        let (m, x) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{x}");
    }
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

fn label(log: bool, v: f64) -> String {
    if log {
        let x = 10f64.powf(v);
        if !(1e-3..1e5).contains(&x) {
            return num(x);
        }
        // Two significant digits.
        let digits = (1 - x.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        num(v)
    }
}

fn span(axis: &Axis, vals: impl Iterator<Item = f64>) -> (f64, f64) {
    if let Some((a, b)) = axis.range {
        return (axis.map(a), axis.map(b));
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals {
        if v.is_finite() && (!axis.log || v > 0.0) {
            let m = axis.map(v);
            lo = lo.min(m);
            hi = hi.max(m);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = if axis.log {
        0.15
    } else {
        0.05 * (hi - lo).max(1e-12 * hi.abs().max(1.0))
    };
    if hi - lo < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    (lo - pad, hi + pad)
}

fn draw_panel(area: &DrawingArea<SVGBackend, Shift>, p: &Panel) -> Result<(), String> {
    let xr = span(
        &p.x,
        p.series
            .iter()
            .flat_map(|s| s.pts.iter().map(|q| q.0))
            .chain(p.vlines.iter().map(|v| v.0)),
    );
    let yr = span(
        &p.y,
        p.series
            .iter()
            .flat_map(|s| s.pts.iter().map(|q| q.1))
            .chain(p.hlines.iter().map(|v| v.0)),
    );
    let mut c = ChartBuilder::on(area)
        .caption(&p.title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)
        .map_err(e)?;
    let (xl, yl) = (p.x.log, p.y.log);
    let xf = move |v: &f64| label(xl, *v);
    let yf = move |v: &f64| label(yl, *v);
    c.configure_mesh()
        .x_desc(&p.x.desc)
        .y_desc(&p.y.desc)
        .x_label_formatter(&xf)
        .y_label_formatter(&yf)
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(e)?;
    let clip = |q: (f64, f64)| -> Option<(f64, f64)> {
        let (x, y) = (p.x.map(q.0), p.y.map(q.1));
        if !(x.is_finite() && y.is_finite()) {
            return None;
        }
        Some((x.clamp(xr.0, xr.1), y.clamp(yr.0, yr.1)))
    };
    for (v, text) in &p.vlines {
        let x = p.x.map(*v);
        if x < xr.0 || x > xr.1 {
            continue;
        }
        c.draw_series(std::iter::once(PathElement::new(
            vec![(x, yr.0), (x, yr.1)],
            RGBColor(120, 120, 120).stroke_width(1),
        )))
        .map_err(e)?;
        c.draw_series(std::iter::once(Text::new(
            text.clone(),
            (x, yr.0 + 0.08 * (yr.1 - yr.0)),
            ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 90)),
        )))
        .map_err(e)?;
    }
    for (v, text) in &p.hlines {
        let y = p.y.map(*v);
        if y < yr.0 || y > yr.1 {
            continue;
        }
        c.draw_series(std::iter::once(PathElement::new(
            vec![(xr.0, y), (xr.1, y)],
            RGBColor(120, 120, 120).stroke_width(1),
        )))
        .map_err(e)?;
        c.draw_series(std::iter::once(Text::new(
            text.clone(),
            (xr.0 + 0.02 * (xr.1 - xr.0), y),
            ("sans-serif", 13).into_font().color(&RGBColor(90, 90, 90)),
        )))
        .map_err(e)?;
    }
    for s in &p.series {
        let pts: Vec<(f64, f64)> = s.pts.iter().filter_map(|q| clip(*q)).collect();
        if pts.is_empty() {
            continue;
        }
        let color = s.color;
        let mut labelled = false;
        if s.line {
            let a = c
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(e)?;
            if !s.name.is_empty() {
                a.label(s.name.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2))
                });
                labelled = true;
            }
        }
        let marker = s.marker;
        let a = match marker {
            Marker::Dot => c
                .draw_series(pts.iter().map(|q| Circle::new(*q, 4, color.filled())))
                .map_err(e)?,
            Marker::Ring => c
                .draw_series(
                    pts.iter()
                        .map(|q| Circle::new(*q, 5, color.stroke_width(2))),
                )
                .map_err(e)?,
            Marker::Cross => c
                .draw_series(pts.iter().map(|q| {
                    EmptyElement::at(*q)
                        + PathElement::new(vec![(-5, -5), (5, 5)], color.stroke_width(2))
                        + PathElement::new(vec![(-5, 5), (5, -5)], color.stroke_width(2))
                }))
                .map_err(e)?,
            Marker::None => continue,
        };
        if !labelled && !s.name.is_empty() {
            a.label(s.name.clone()).legend(move |(x, y)| match marker {
                Marker::Cross => {
                    EmptyElement::at((x + 9, y))
                        + PathElement::new(vec![(-5, -5), (5, 5)], color.stroke_width(2))
                        + PathElement::new(vec![(-5, 5), (5, -5)], color.stroke_width(2))
                }
                _ => {
                    EmptyElement::at((x + 9, y))
                        + PathElement::new(vec![(-4, 0), (4, 0)], color.stroke_width(6))
                        + PathElement::new(vec![(0, 0), (0, 0)], color.stroke_width(1))
                }
            });
        }
    }
    if p.series.iter().any(|s| !s.name.is_empty()) {
        c.configure_series_labels()
            .position(match (p.legend_low, p.legend_left) {
                (true, false) => SeriesLabelPosition::LowerRight,
                (true, true) => SeriesLabelPosition::LowerLeft,
                (false, true) => SeriesLabelPosition::UpperLeft,
                (false, false) => SeriesLabelPosition::UpperRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font(("sans-serif", 13))
            .draw()
            .map_err(e)?;
    }
    for (k, t) in p.notes.iter().enumerate() {
        c.draw_series(std::iter::once(Text::new(
            t.clone(),
            (
                xr.0 + 0.03 * (xr.1 - xr.0),
                yr.1 - (0.05 + 0.055 * k as f64) * (yr.1 - yr.0),
            ),
            ("sans-serif", 13).into_font().color(&BLACK),
        )))
        .map_err(e)?;
    }
    Ok(())
}

/// Draws `panels` on a grid of `cols` columns into an SVG file, each panel
/// `w x h` pixels, under an overall `title`.
pub fn figure(
    path: &Path,
    title: &str,
    panels: &[Panel],
    cols: usize,
    w: u32,
    h: u32,
) -> Result<(), String> {
    let cols = cols.max(1);
    let rows = panels.len().div_ceil(cols);
    let head = 36u32;
    let root = SVGBackend::new(path, (w * cols as u32, h * rows as u32 + head)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let (top, body) = root.split_vertically(head);
    top.titled(title, ("sans-serif", 22)).map_err(e)?;
    let areas = body.split_evenly((rows, cols));
    for (a, p) in areas.iter().zip(panels) {
        draw_panel(a, p)?;
    }
    root.present().map_err(e)
}

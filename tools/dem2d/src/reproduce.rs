//! `dem2d reproduce`: the experiments of the three papers from their
//! built-in scenes, and a report that puts every stated number and claim
//! beside dem2d's, with a verdict per row.
//!
//! Each verdict compares against a band fixed here, in the code, before
//! any run. A claim that hangs on a threshold the paper does not give is
//! shown at several thresholds. Nothing is tuned to match.

use crate::correlation::{first_zero, peak_after, Correlation};
use crate::experiment::Loading;
use crate::scene_file::SceneFile;
use crate::snapshot::Analysis;
use crate::walled::WalledOutcome;
use crate::walled_file::WalledFile;
use dem2d::geom::{Real, Vec2};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A verdict on one claim.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// Within the band stated for the row.
    Agrees,
    /// The direction of the effect is the paper's, the size is not.
    SameTrend,
    /// Outside the band, or the opposite trend.
    Differs,
    /// The data cannot decide it.
    NotMeasurable,
}

impl Verdict {
    fn text(self) -> &'static str {
        match self {
            Verdict::Agrees => "agrees",
            Verdict::SameTrend => "same trend",
            Verdict::Differs => "differs",
            Verdict::NotMeasurable => "not measurable",
        }
    }
}

/// One row of a report table.
pub struct Row {
    /// The claim, with the paper's section or figure.
    pub claim: String,
    /// What the paper states.
    pub paper: String,
    /// What dem2d gives.
    pub dem2d: String,
    /// The verdict.
    pub verdict: Verdict,
    /// The band used, or why the verdict is what it is.
    pub why: String,
}

fn row(claim: &str, paper: &str, dem2d: String, verdict: Verdict, why: String) -> Row {
    Row {
        claim: claim.into(),
        paper: paper.into(),
        dem2d,
        verdict,
        why,
    }
}

/// `Agrees` when `value` is within `band` (relative) of `target`.
fn within(value: Real, target: Real, band: Real) -> Verdict {
    if (value - target).abs() <= band * target.abs() {
        Verdict::Agrees
    } else {
        Verdict::Differs
    }
}

fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| claim | paper | dem2d | verdict | why |\n| --- | --- | --- | --- | --- |\n",
    );
    // A bar inside a cell would end it.
    let cell = |t: &str| t.replace('|', "\\|");
    for r in rows {
        let _ = writeln!(
            s,
            "| {} | {} | {} | **{}** | {} |",
            cell(&r.claim),
            cell(&r.paper),
            cell(&r.dem2d),
            r.verdict.text(),
            cell(&r.why)
        );
    }
    s
}

fn structure(a: &Analysis, name: &str) -> Real {
    a.structures
        .iter()
        .find(|(k, _)| k == name)
        .map(|p| p.1)
        .unwrap_or(Real::NAN)
}

/// The displacement snapshot starting at `strain` (else the velocity one).
fn snapshot_at(snaps: &[Analysis], strain: Real) -> Option<&Analysis> {
    let near = |a: &&Analysis| (a.start.strain - strain).abs() < 0.25 * strain;
    snaps
        .iter()
        .filter(near)
        .find(|a| !a.velocities)
        .or_else(|| snaps.iter().find(near))
}

/// Band measures of a cell field: trend (degrees from the x axis),
/// thickness (first zero across the trend) and spacing (the largest
/// correlation beyond it, with its value), in D50.
struct Bands {
    trend_deg: Real,
    thickness: Option<Real>,
    spacing: Option<(Real, Real)>,
}

/// The area-weighted correlation of a cell field, distances in D50.
fn cell_correlation(
    a: &Analysis,
    value: &dyn Fn(usize) -> Real,
    d50: Real,
    r_max: Real,
    n_theta: usize,
) -> Correlation {
    let pts: Vec<Vec2> = a.cells.iter().map(|c| c.centroid / d50).collect();
    let v: Vec<Real> = (0..a.cells.len()).map(value).collect();
    let w: Vec<Real> = a.cells.iter().map(|c| c.area).collect();
    let h = a.start.periodic.then(|| a.start.h / d50);
    Correlation::of(&pts, &v, &w, h, 0.5, r_max, n_theta)
}

fn bands(a: &Analysis, value: &dyn Fn(usize) -> Real, d50: Real) -> Bands {
    let c = cell_correlation(a, value, d50, 16.0, 36);
    let trend = c.trend(2.0, 8.0);
    let across = c.along(trend + core::f64::consts::FRAC_PI_2, 0.1);
    let thickness = first_zero(&across);
    let spacing = thickness.and_then(|z| peak_after(&across, z + 1.0));
    Bands {
        trend_deg: trend.to_degrees(),
        thickness,
        spacing,
    }
}

/// The isotropic correlation length (first zero of the radial
/// correlation, D50) of a cell field.
fn width(a: &Analysis, value: &dyn Fn(usize) -> Real, d50: Real) -> Option<Real> {
    first_zero(&cell_correlation(a, value, d50, 20.0, 18).radial())
}

fn fmt_opt(v: Option<Real>) -> String {
    v.map(|x| format!("{x:.1}"))
        .unwrap_or_else(|| "none".into())
}

/// The rows of Kuhn, "Slip deformation structures in granular materials".
fn slip_rows(o: &Loading, snaps: &[Analysis], sf: &SceneFile) -> Vec<Row> {
    let mut rows = Vec::new();
    let Some(a) = snapshot_at(snaps, 2e-4) else {
        rows.push(row(
            "microbands at 0.02 %",
            "thin oblique bands",
            "no snapshot at 0.02 %".into(),
            Verdict::NotMeasurable,
            "the scene has no snapshot there".into(),
        ));
        return rows;
    };
    let [nodes, edges, cells, _] = a.counts;
    rows.push(row(
        "void cells of the 4 008-disk assembly at 0.02 % (Fig. 3)",
        "3 869",
        format!("{cells} ({} disks)", sf.particles.count),
        if sf.particles.count == 4008 {
            within(cells as Real, 3869.0, 0.05)
        } else {
            Verdict::NotMeasurable
        },
        "band 5 %; a smaller scene (--quick) cannot be compared".into(),
    ));
    let euler = nodes as i64 - edges as i64 + cells as i64;
    let (wp, wv) = (
        2.0 * edges as Real / nodes as Real,
        2.0 * edges as Real / cells as Real,
    );
    rows.push(row(
        "the particle graph on the torus: V - E + F = 0, so the mean valence is 2 omega^p / (omega^p - 2) (Satake)",
        "Euler's relation",
        format!(
            "V - E + F = {euler}; omega^p = {wp:.3}, valence {wv:.3} against {:.3}",
            2.0 * wp / (wp - 2.0)
        ),
        if euler == 0 && (wv - 2.0 * wp / (wp - 2.0)).abs() < 1e-9 {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        "exact identity".into(),
    ));
    let d50 = structure(a, "d50");
    let slip: Vec<Real> = a.cells.iter().map(|c| c.slip[1]).collect();
    let above = slip.iter().filter(|s| **s > 0.8).count();
    rows.push(row(
        "the darkest cells' right slip exceeds 80 % of |L| (Fig. 3)",
        "> 0.8",
        format!(
            "largest {:.2}; {} cells ({:.1} %) above 0.8, beta- = {} deg",
            slip.iter().fold(Real::MIN, |m, v| m.max(*v)),
            above,
            100.0 * above as Real / slip.len() as Real,
            sf.snapshots.beta_degrees
        ),
        if above > 0 {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        "some cells above 0.8".into(),
    ));
    let b = bands(a, &|c| a.cells[c].slip[1], d50);
    rows.push(row(
        "microbands of right slip trend obliquely (Fig. 3)",
        "oblique",
        format!("correlation trend {:.0} deg from the x axis", b.trend_deg),
        {
            let t = b.trend_deg.rem_euclid(90.0);
            if (15.0..=75.0).contains(&t) {
                Verdict::Agrees
            } else {
                Verdict::Differs
            }
        },
        "oblique: 15-75 deg from a principal axis".into(),
    ));
    rows.push(row(
        "microband thickness (Fig. 3)",
        "1-4 D50",
        format!(
            "{} D50 (first zero of the slip-field correlation across the trend)",
            fmt_opt(b.thickness)
        ),
        match b.thickness {
            Some(t) if (1.0..=4.0).contains(&t) => Verdict::Agrees,
            Some(_) => Verdict::Differs,
            None => Verdict::NotMeasurable,
        },
        "band 1-4 D50; the first zero is the thickness of a top-hat band".into(),
    ));
    rows.push(row(
        "microband spacing (Fig. 3)",
        "not stated (some bands cross the whole assembly)",
        match b.spacing {
            Some((r, c)) => format!("next correlation peak at {r:.1} D50 (C = {c:.2})"),
            None => "no peak".into(),
        },
        Verdict::NotMeasurable,
        "the paper gives no number".into(),
    ));
    if let (Some(t0), Some(t)) = (o.initial_tangent(), o.tangent(2e-4)) {
        rows.push(row(
            "the response at 0.02 % is primarily elastic",
            "primarily elastic",
            format!("tangent stiffness {:.2} of the initial one", t / t0),
            if t / t0 > 0.6 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "elastic: above 0.6 of the initial tangent".into(),
        ));
    }
    rows
}

/// The rows of Kuhn, "Particle rotations in granular materials".
fn rotation_rows(o: &Loading, snaps: &[Analysis], sf: &SceneFile) -> Vec<Row> {
    let mut rows = Vec::new();
    rows.push(row(
        "void ratio after compaction",
        "0.1803",
        format!("{:.4}", o.held.void_ratio),
        within(o.held.void_ratio, 0.1803, 0.01),
        if sf.compaction.target == "void-ratio" {
            "band 1 %; the compaction's target, so this checks the servo".into()
        } else {
            format!(
                "band 1 %; compacted to p0 = {:.3e} kn, the void ratio is an outcome",
                sf.compaction.pressure / sf.contact.kn
            )
        },
    ));
    let Some(a) = snapshot_at(snaps, 5e-3) else {
        return rows;
    };
    let d50 = structure(a, "d50");
    let (lo, hi) = (
        structure(a, "valence_least_deforming"),
        structure(a, "valence_most_deforming"),
    );
    rows.push(row(
        "mean valence of the 10 % least deforming cells at 0.5 %",
        "3.61",
        format!("{lo:.2}"),
        within(lo, 3.61, 0.05),
        "band 5 %".into(),
    ));
    rows.push(row(
        "mean valence of the 10 % most deforming cells at 0.5 %",
        "5.40",
        format!("{hi:.2}"),
        within(hi, 5.40, 0.05),
        "band 5 %".into(),
    ));
    // Width of the nearly rigid regions at three thresholds.
    let mut ratio: Vec<Real> = a.cells.iter().map(|c| c.d_ratio).collect();
    ratio.sort_by(|x, y| x.total_cmp(y));
    let mut widths = Vec::new();
    for frac in [0.1, 0.2, 0.3] {
        let cut = ratio[((frac * ratio.len() as Real) as usize).min(ratio.len() - 1)];
        let w = width(a, &|c| Real::from(u8::from(a.cells[c].d_ratio <= cut)), d50);
        widths.push((frac, cut, w));
    }
    let text = widths
        .iter()
        .map(|(f, c, w)| format!("{} % (|D_i|/|D| <= {c:.2}): {} D50", 100.0 * f, fmt_opt(*w)))
        .collect::<Vec<_>>()
        .join("; ");
    let w20 = widths[1].2;
    rows.push(row(
        "nearly rigid regions are about 7-8 D50 wide",
        "7-8 D50",
        format!("correlation length of the rigid-cell indicator: {text}"),
        match w20 {
            Some(w) if (5.0..=10.0).contains(&w) => Verdict::Agrees,
            Some(w) if w > 2.0 => Verdict::SameTrend,
            Some(_) => Verdict::Differs,
            None => Verdict::NotMeasurable,
        },
        "the paper gives no threshold: three shown; verdict on 20 %, band 5-10 D50, same trend above 2 D50".into(),
    ));
    let (clusters, uniform, matched) = (
        structure(a, "clusters"),
        structure(a, "uniform_spin_clusters"),
        structure(a, "spin_match_fraction"),
    );
    rows.push(row(
        "each nearly rigid region rotates entirely one way",
        "each region",
        format!(
            "{uniform:.0} of {clusters:.0} clusters ({:.0} %)",
            100.0 * uniform / clusters
        ),
        if uniform / clusters >= 0.8 {
            Verdict::Agrees
        } else if uniform / clusters > 0.5 {
            Verdict::SameTrend
        } else {
            Verdict::Differs
        },
        format!(
            "at least 80 % of the clusters of the {} % least deforming cells",
            100.0 * sf.snapshots.rigid_fraction
        ),
    ));
    rows.push(row(
        "inside the clusters particles turn with their region",
        "same direction",
        format!("{:.0} % of the particles", 100.0 * matched),
        if matched >= 0.7 {
            Verdict::Agrees
        } else if matched > 0.5 {
            Verdict::SameTrend
        } else {
            Verdict::Differs
        },
        "agrees above 70 %, same trend above 50 % (chance)".into(),
    ));
    // Rotation chains: the fastest rotating particles' trend.
    let st = &a.start;
    let fast: Vec<Vec2> = (0..st.x.len())
        .filter(|&i| a.fastest.get(i).copied().unwrap_or(false))
        .map(|i| st.x[i] / d50)
        .collect();
    if fast.len() > 20 {
        let all: Vec<Vec2> = st.x.iter().map(|x| x / d50).collect();
        let ind: Vec<Real> = (0..st.x.len())
            .map(|i| Real::from(u8::from(a.fastest.get(i).copied().unwrap_or(false))))
            .collect();
        let h = st.periodic.then(|| st.h / d50);
        let c = Correlation::of(&all, &ind, &vec![1.0; all.len()], h, 0.5, 10.0, 36);
        let trend = c.trend(2.0, 6.0).to_degrees();
        let t = trend.rem_euclid(90.0);
        rows.push(row(
            "rotation chains are oblique to the principal directions (Fig. 3)",
            "oblique",
            format!(
                "trend of the fastest {} % of particles: {trend:.0} deg",
                100.0 * sf.snapshots.fast_fraction
            ),
            if (15.0..=75.0).contains(&t) {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "oblique: 15-75 deg from a principal axis".into(),
        ));
    }
    if let (Some(t0), Some(t)) = (o.initial_tangent(), o.tangent(5e-3)) {
        rows.push(row(
            "the response at 0.5 % is largely plastic",
            "largely plastic",
            format!("tangent stiffness {:.3} of the initial one", t / t0),
            if t / t0 < 0.2 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "plastic: below 0.2 of the initial tangent".into(),
        ));
    }
    rows
}

/// The rows of Li et al., "On the internal structure quantification for
/// granular constitutive modelling".
fn li_rows(runs: &[(f64, WalledOutcome, f64)], quick: bool) -> Vec<Row> {
    let mut rows = Vec::new();
    let by = |mu: f64| runs.iter().find(|r| r.0 == mu).map(|r| &r.1);
    let angle = crate::sweep::angle;
    let m = |o: &WalledOutcome| crate::sweep::measures(o);
    let note = if quick {
        "; a quick specimen of about 360 disks to 5 %".to_string()
    } else {
        String::new()
    };
    let e: Vec<(f64, f64)> = runs.iter().map(|r| (r.0, r.1.void_ratio)).collect();
    let rising = e
        .windows(2)
        .filter(|w| w[1].0 <= 1.0)
        .all(|w| w[1].1 >= w[0].1 - 0.005);
    rows.push(row(
        "the void ratio before shearing grows with mu (Fig. 1)",
        "grows from mu = 0 to 1",
        e.iter()
            .map(|(mu, v)| format!("{mu}: {v:.3}"))
            .collect::<Vec<_>>()
            .join(", "),
        if rising {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        format!("non-decreasing within 0.005 up to mu = 1{note}"),
    ));
    if let (Some(a), Some(b)) = (by(1.0), by(10.0)) {
        rows.push(row(
            "mu = 10 has about the void ratio of mu = 1 (Fig. 1)",
            "similar",
            format!("{:.3} against {:.3}", b.void_ratio, a.void_ratio),
            within(b.void_ratio, a.void_ratio, 0.05),
            "band 5 %".into(),
        ));
    }
    if let Some(o) = by(0.0) {
        let phi = angle(m(o).eta_residual);
        rows.push(row(
            "friction angle of frictionless disks (Fig. 2a)",
            "4.6 deg",
            format!(
                "{phi:.1} deg (residual), {:.1} deg (peak)",
                angle(m(o).eta_peak)
            ),
            if (phi - 4.6).abs() <= 1.5 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            format!("band +-1.5 deg on the mean over the last fifth of eps_q{note}"),
        ));
        let ev = m(o).eps_v_end;
        rows.push(row(
            "frictionless disks: very low volume change (Fig. 2b)",
            "up to 0.2 %",
            format!("{:.2} % at the end", 100.0 * ev),
            if ev.abs() <= 0.004 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "band |eps_v| <= 0.4 %".into(),
        ));
    }
    if let Some(o) = by(0.2) {
        let phi = angle(m(o).eta_residual);
        rows.push(row(
            "friction angle at mu = 0.2 (Fig. 2a)",
            "about 14 deg",
            format!("{phi:.1} deg"),
            if (phi - 14.0).abs() <= 2.0 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            format!("band +-2 deg{note}"),
        ));
        let ev = m(o).eps_v_max;
        rows.push(row(
            "mu = 0.2 is the most contractive (Fig. 2b)",
            "contraction up to 1 %",
            format!("largest contraction {:.2} %", 100.0 * ev),
            within(ev, 0.01, 0.5),
            "band 0.5-1.5 %".into(),
        ));
        let higher: Vec<f64> = runs
            .iter()
            .filter(|r| r.0 > 0.2)
            .map(|r| angle(m(&r.1).eta_residual))
            .collect();
        if !higher.is_empty() {
            let gain = higher.iter().fold(f64::MIN, |a, b| a.max(*b)) - phi;
            rows.push(row(
                "no further gain in strength above mu = 0.2 (Fig. 2a)",
                "no gain",
                format!("largest gain {gain:.1} deg"),
                if gain <= 2.0 {
                    Verdict::Agrees
                } else if gain <= 5.0 {
                    Verdict::SameTrend
                } else {
                    Verdict::Differs
                },
                "no gain: at most 2 deg above mu = 0.2".into(),
            ));
        }
    }
    if let Some(o) = by(10.0) {
        let ev = m(o).eps_v_end;
        rows.push(row(
            "mu = 10 dilates (Fig. 2b)",
            "dilation up to 2.8 %",
            format!(
                "eps_v {:.2} % at the end (compression positive)",
                100.0 * ev
            ),
            if ev <= -0.014 {
                Verdict::Agrees
            } else if ev < 0.0 {
                Verdict::SameTrend
            } else {
                Verdict::Differs
            },
            "agrees with at least 1.4 % dilation, same trend with any".into(),
        ));
    }
    if let Some(o) = by(0.5) {
        let s = m(o);
        rows.push(row(
            "mu = 0.5 contracts slightly, then dilates (Fig. 2b)",
            "then dilative",
            format!(
                "largest contraction {:.2} %, {:.2} % at the end",
                100.0 * s.eps_v_max,
                100.0 * s.eps_v_end
            ),
            if s.eps_v_end < s.eps_v_max - 0.002 {
                Verdict::SameTrend
            } else {
                Verdict::Differs
            },
            "same trend when eps_v falls by 0.2 % after its peak".into(),
        ));
    }
    // Anisotropies at the end: d^c grows with mu; B^f of similar size.
    let dc: Vec<(f64, f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            r.1.series
                .last()
                .map(|l| (r.0, l.contact_anisotropy.0, l.force_anisotropy.0))
        })
        .collect();
    if dc.len() > 1 {
        let low = dc.first().unwrap();
        let high = dc.iter().rfind(|d| d.0 <= 1.0).unwrap();
        rows.push(row(
            "contact-normal anisotropy d^c grows with mu (Fig. 4a)",
            "grows",
            dc.iter()
                .map(|d| format!("{}: {:.3}", d.0, d.1))
                .collect::<Vec<_>>()
                .join(", "),
            if high.1 > low.1 {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "at the end of shearing".into(),
        ));
        let ratio: Vec<f64> = dc.iter().map(|d| d.2 / d.1).collect();
        let near = ratio.iter().filter(|r| (0.5..=2.0).contains(*r)).count();
        rows.push(row(
            "force anisotropy B^f is of the size of d^c (Fig. 5)",
            "near the line B^f = d^c",
            ratio
                .iter()
                .zip(&dc)
                .map(|(r, d)| format!("{}: {r:.2}", d.0))
                .collect::<Vec<_>>()
                .join(", "),
            if near == ratio.len() {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "B^f / d^c in [0.5, 2] at the end, every friction".into(),
        ));
    }
    // Cell shapes before shearing: the mode of Delta^v near 0.2 (Fig. 8a).
    let modes: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            let d = r.1.track.initial.as_ref()?;
            let h = crate::walled_cells::weighted_density(&d.shape, None, 0.0, 1.0, 20);
            h.iter()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .map(|p| (r.0, p.0))
        })
        .collect();
    if !modes.is_empty() {
        let ok = modes.iter().all(|m| (0.1..=0.3).contains(&m.1));
        rows.push(row(
            "most void cells are anisotropic, the density of Delta^v peaks near 0.2 (Fig. 8a)",
            "mode about 0.2",
            modes
                .iter()
                .map(|m| format!("{}: {:.3}", m.0, m.1))
                .collect::<Vec<_>>()
                .join(", "),
            if ok {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "mode in [0.1, 0.3] in bins of 0.05".into(),
        ));
    }
    // pi sqrt(det Z) slightly above the area (Fig. 7).
    let above: Vec<(f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            let d = r.1.track.initial.as_ref()?;
            let n = d
                .area
                .iter()
                .zip(&d.ellipse_area)
                .filter(|(a, z)| *z >= *a)
                .count();
            Some((r.0, n as f64 / d.area.len() as f64))
        })
        .collect();
    if !above.is_empty() {
        rows.push(row(
            "pi sqrt(det Z) estimates the cell area, most points slightly above (Fig. 7)",
            "most above y = x",
            above
                .iter()
                .map(|a| format!("{}: {:.0} %", a.0, 100.0 * a.1))
                .collect::<Vec<_>>()
                .join(", "),
            if above.iter().all(|a| a.1 > 0.5) {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "more than half the cells above, every friction".into(),
        ));
    }
    // Coordination before shearing slightly below 3 (rattlers, walls).
    let wp: Vec<(f64, f64, f64)> = runs
        .iter()
        .filter_map(|r| {
            r.1.track
                .samples
                .first()
                .map(|s| (r.0, s.coordination_all(), s.coordination_kept()))
        })
        .collect();
    if !wp.is_empty() {
        rows.push(row(
            "particle coordination slightly below 3 with rattlers counted (Fig. 11a)",
            "slightly below 3",
            wp.iter()
                .map(|w| format!("{}: {:.2} ({:.2} without rattlers)", w.0, w.1, w.2))
                .collect::<Vec<_>>()
                .join(", "),
            if wp.iter().filter(|w| w.0 >= 0.2).all(|w| w.1 < 3.0) {
                Verdict::Agrees
            } else {
                Verdict::Differs
            },
            "below 3 for mu >= 0.2 (the paper's Fig. 11a)".into(),
        ));
    }
    // Fig. 19: area with e22 > 0 grows with mu; ~55 % at mu 0, ~70 % at 0.5.
    let frac = |o: &WalledOutcome| {
        let w: Vec<f64> = o
            .track
            .samples
            .iter()
            .filter_map(|s| s.strain.map(|e| e.positive_fraction[(1, 1)]))
            .collect();
        let tail = &w[(w.len() * 3 / 4).min(w.len().saturating_sub(1))..];
        (!tail.is_empty()).then(|| tail.iter().sum::<f64>() / tail.len() as f64)
    };
    for (mu, target) in [(0.0, 0.55), (0.5, 0.70)] {
        if let Some(f) = by(mu).and_then(frac) {
            rows.push(row(
                &format!("area fraction with e22 > 0 at mu = {mu} (Fig. 19)"),
                &format!("about {:.0} %", 100.0 * target),
                format!(
                    "{:.0} % (mean over the last quarter of the windows)",
                    100.0 * f
                ),
                within(f, target, 0.1),
                "band 10 % relative".into(),
            ));
        }
    }
    rows
}

/// Runs the experiments and writes the report into `out`.
pub fn run(quick: bool, out: &Path, jobs: usize, force: bool, quiet: bool) -> Result<(), String> {
    crate::prepare_output(out, force)?;
    let t0 = std::time::Instant::now();
    let mut sf = if quick {
        SceneFile::quick()
    } else {
        SceneFile::default()
    };
    let kuhn = out.join("kuhn");
    sf.output = kuhn.display().to_string();
    if !quiet {
        println!(
            "dem2d reproduce: 1/2, the biaxial test of both Kuhn papers, into {}",
            kuhn.display()
        );
    }
    let (o, snaps) = crate::run_keeping(&sf, quiet)?;
    let kuhn_secs = t0.elapsed().as_secs_f64();
    let base = if quick {
        WalledFile::quick()
    } else {
        WalledFile::default()
    };
    let li = out.join("li");
    if !quiet {
        println!(
            "dem2d reproduce: 2/2, the friction sweep of Li et al., into {}",
            li.display()
        );
    }
    let mus: &[f64] = if quick {
        &[0.0, 0.5]
    } else {
        &crate::sweep::PAPER_MU
    };
    let runs = crate::sweep::run(&base, mus, jobs, &li, force, quiet)?;
    let li_secs = t0.elapsed().as_secs_f64() - kuhn_secs;
    let report = report(&sf, &o, &snaps, &runs, quick, [kuhn_secs, li_secs]);
    crate::output::write(out, "REPRODUCTION.md", &report)
        .map_err(|e| format!("writing into {}: {e}", out.display()))?;
    if !quiet {
        println!("report: {}", out.join("REPRODUCTION.md").display());
    }
    Ok(())
}

/// The commit the command was built from (see `build.rs`).
fn commit() -> &'static str {
    env!("DEM2D_COMMIT")
}

fn verdict_counts(rows: &[Row]) -> String {
    let n = |v: Verdict| rows.iter().filter(|r| r.verdict == v).count();
    format!(
        "{} agree, {} same trend, {} differ, {} not measurable",
        n(Verdict::Agrees),
        n(Verdict::SameTrend),
        n(Verdict::Differs),
        n(Verdict::NotMeasurable)
    )
}

fn report(
    sf: &SceneFile,
    o: &Loading,
    snaps: &[Analysis],
    runs: &[(f64, WalledOutcome, f64)],
    quick: bool,
    secs: [f64; 2],
) -> String {
    let slip = slip_rows(o, snaps, sf);
    let rot = rotation_rows(o, snaps, sf);
    let li = li_rows(runs, quick);
    let mut s = String::new();
    let _ = writeln!(s, "# Reproducing the three papers\n");
    let _ = writeln!(
        s,
        "Written by `dem2d reproduce{}`, built at commit {} ({} disks in the biaxial scene, {:.0} s; the friction sweep {:.0} s). Every verdict compares with a band fixed in `tools/dem2d/src/reproduce.rs` before the runs. A claim that hangs on a threshold the paper does not give is shown at several thresholds.\n",
        if quick { " --quick" } else { "" },
        commit(),
        sf.particles.count,
        secs[0],
        secs[1]
    );
    if quick {
        let _ = writeln!(
            s,
            "**This is the quick run:** small specimens, short tests. Rows that need the papers' specimen sizes say so. The committed report is the full run.\n"
        );
    }
    let _ = writeln!(s, "**Method of the spatial measures.** A field over the void cells (the slip filter of Kuhn's eq. 2, or the indicator of the nearly rigid cells) is correlated pair by pair. The weights are the cell areas, the separations are the nearest periodic images, and the bins are 0.5 D50 by 5 deg. The trend of bands is the direction with the largest mean correlation between 2 and 8 D50. The thickness is where the correlation across the trend first falls to zero: for a band of uniform intensity, that is its thickness. The spacing is the largest correlation beyond that. A region's width is the first zero of the correlation averaged over directions.\n");
    let _ = writeln!(
        s,
        "## Kuhn, \"Slip deformation structures in granular materials\"\n"
    );
    let _ = writeln!(s, "{}\n\n{}", verdict_counts(&slip), table(&slip));
    let _ = writeln!(s, "Figures: `kuhn/stress_strain.svg`; the slip maps of the 0.02 % snapshot in `kuhn/snapshot_0.0200pct/`.\n");
    let _ = writeln!(s, "## Kuhn, \"Particle rotations in granular materials\"\n");
    let _ = writeln!(s, "{}\n\n{}", verdict_counts(&rot), table(&rot));
    let _ = writeln!(s, "Figures: the deformation, cluster and spin maps of the 0.5 % snapshot in `kuhn/snapshot_0.5000pct/`.\n");
    let _ = writeln!(
        s,
        "## Li et al., \"On the internal structure quantification for granular constitutive modelling\"\n"
    );
    let _ = writeln!(s, "{}\n\n{}", verdict_counts(&li), table(&li));
    let _ = writeln!(s, "Figures: `li/response.svg` (Fig. 2), `li/void_ratio.svg` (Fig. 1), `li/anisotropy.svg` (Figs. 4-5), `li/cell_*.svg` and `li/strain_fractions.svg` (Figs. 7-19), `li/structure_against_friction.svg` (Fig. 11), and the maps of each friction in `li/mu_<mu>/` (Figs. 3, 6, 17, 18).\n");
    s
}

/// `dem2d reproduce [--quick] [--out DIR] [--jobs N] [--force] [--quiet]`.
pub fn main(args: &[String]) -> Result<(), String> {
    let (mut quick, mut force, mut quiet) = (false, false, false);
    let mut out: Option<PathBuf> = None;
    let mut jobs = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--quick" => quick = true,
            "--force" => force = true,
            "--quiet" => quiet = true,
            "--out" => out = Some(crate::operand(it.next(), "--out needs a folder")?.into()),
            "--jobs" => jobs = crate::job_count(it.next())?,
            s => return Err(format!("reproduce: unknown argument {s}\n{}", crate::USAGE)),
        }
    }
    let dir = out.unwrap_or_else(|| default_dir(quick));
    run(quick, &dir, jobs, force, quiet)
}

/// The default output folder.
pub fn default_dir(quick: bool) -> PathBuf {
    PathBuf::from(if quick {
        "dem2d-reproduce-quick"
    } else {
        "dem2d-reproduce"
    })
}

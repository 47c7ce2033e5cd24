//! Two-point correlation of a scalar field sampled at points (cell
//! centroids or particle centres), binned in distance and direction: the
//! spatial measure behind the band thicknesses, spacings and orientations
//! and the region widths of the reproduction report.
//!
//! With `f` the field minus its weighted mean and `w` the weights (cell
//! areas, or 1), the correlation at separation bin `b` is
//! `C(b) = sum w_i w_j f_i f_j / sum w_i w_j / var`, the sums over the
//! ordered pairs `i != j` whose separation (the nearest periodic image in
//! a periodic cell) falls in `b`, and `var = sum w f^2 / sum w`. So
//! `C -> 1` at short range in a smooth field and `C ~ 0` where values are
//! unrelated. A band of thickness `t` gives a correlation across it that
//! falls to zero near `r = t` (the overlap of a band with its shifted
//! copy). Bands repeating at spacing `s` give a secondary maximum near
//! `r = s`. Along a band, the correlation persists.

use dem2d::geom::{Mat2, Real, Vec2};

/// A correlation binned by distance (`dr` wide up to `r_max`) and by
/// direction (`n_theta` bins over `[0, pi)`, a separation and its opposite
/// in the same bin).
pub struct Correlation {
    /// Width of a distance bin.
    pub dr: Real,
    /// Distance bins.
    pub n_r: usize,
    /// Direction bins over `[0, pi)`.
    pub n_theta: usize,
    /// `sum w_i w_j f_i f_j` per bin (`r` major).
    num: Vec<Real>,
    /// `sum w_i w_j` per bin.
    den: Vec<Real>,
    /// The field's weighted variance.
    var: Real,
}

impl Correlation {
    /// Correlates `values` at `points` with `weights`, in the periodic
    /// cell `h` (None: the open plane).
    pub fn of(
        points: &[Vec2],
        values: &[Real],
        weights: &[Real],
        h: Option<Mat2>,
        dr: Real,
        r_max: Real,
        n_theta: usize,
    ) -> Correlation {
        let n_r = (r_max / dr).ceil() as usize;
        let wsum: Real = weights.iter().sum();
        let mean = values.iter().zip(weights).map(|(v, w)| v * w).sum::<Real>() / wsum;
        let f: Vec<Real> = values.iter().map(|v| v - mean).collect();
        let var = f.iter().zip(weights).map(|(v, w)| w * v * v).sum::<Real>() / wsum;
        let mut c = Correlation {
            dr,
            n_r,
            n_theta,
            num: vec![0.0; n_r * n_theta],
            den: vec![0.0; n_r * n_theta],
            var,
        };
        let hinv = h.and_then(|h| h.try_inverse());
        let r2 = r_max * r_max;
        for i in 0..points.len() {
            for j in i + 1..points.len() {
                let mut d = points[j] - points[i];
                if let (Some(h), Some(hi)) = (h, hinv) {
                    let s = hi * d;
                    d = h * Vec2::new(s.x - s.x.round(), s.y - s.y.round());
                }
                let q = d.norm_squared();
                if q >= r2 {
                    continue;
                }
                let rb = ((q.sqrt() / dr) as usize).min(n_r - 1);
                let mut th = d.y.atan2(d.x);
                if th < 0.0 {
                    th += core::f64::consts::PI;
                }
                let tb = ((th / core::f64::consts::PI * n_theta as Real) as usize).min(n_theta - 1);
                let k = rb * n_theta + tb;
                let ww = weights[i] * weights[j];
                c.num[k] += ww * f[i] * f[j];
                c.den[k] += ww;
            }
        }
        c
    }

    /// The correlation against distance in the directions within
    /// `half_width` of `theta` (radians, modulo pi); bins without pairs
    /// are left out.
    pub fn along(&self, theta: Real, half_width: Real) -> Vec<(Real, Real)> {
        let pi = core::f64::consts::PI;
        let dt = pi / self.n_theta as Real;
        (0..self.n_r)
            .filter_map(|rb| {
                let (mut num, mut den) = (0.0, 0.0);
                for tb in 0..self.n_theta {
                    let centre = (tb as Real + 0.5) * dt;
                    let mut off = (centre - theta).rem_euclid(pi);
                    if off > 0.5 * pi {
                        off = pi - off;
                    }
                    if off <= half_width {
                        num += self.num[rb * self.n_theta + tb];
                        den += self.den[rb * self.n_theta + tb];
                    }
                }
                (den > 0.0 && self.var > 0.0)
                    .then(|| ((rb as Real + 0.5) * self.dr, num / den / self.var))
            })
            .collect()
    }

    /// The correlation against distance over every direction.
    pub fn radial(&self) -> Vec<(Real, Real)> {
        self.along(0.0, core::f64::consts::PI)
    }

    /// The direction (radians in `[0, pi)`) of the largest mean
    /// correlation over distances in `[r_lo, r_hi]`: the trend of bands.
    pub fn trend(&self, r_lo: Real, r_hi: Real) -> Real {
        let pi = core::f64::consts::PI;
        let dt = pi / self.n_theta as Real;
        let mut best = (Real::MIN, 0.0);
        for tb in 0..self.n_theta {
            let theta = (tb as Real + 0.5) * dt;
            let prof = self.along(theta, 0.51 * dt);
            let v: Vec<Real> = prof
                .iter()
                .filter(|(r, _)| *r >= r_lo && *r <= r_hi)
                .map(|p| p.1)
                .collect();
            if v.is_empty() {
                continue;
            }
            let m = v.iter().sum::<Real>() / v.len() as Real;
            if m > best.0 {
                best = (m, theta);
            }
        }
        best.1
    }
}

/// The first distance where a profile falls to zero (linear interpolation
/// between bins), None when it stays positive.
pub fn first_zero(profile: &[(Real, Real)]) -> Option<Real> {
    profile.windows(2).find_map(|w| {
        let ((r0, c0), (r1, c1)) = (w[0], w[1]);
        (c0 > 0.0 && c1 <= 0.0).then(|| r0 + (r1 - r0) * c0 / (c0 - c1))
    })
}

/// The largest value of a profile beyond `r_from`, with its distance.
pub fn peak_after(profile: &[(Real, Real)], r_from: Real) -> Option<(Real, Real)> {
    profile
        .iter()
        .filter(|(r, _)| *r > r_from)
        .copied()
        .max_by(|a, b| a.1.total_cmp(&b.1))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points on a fine square grid of a periodic `l x l` cell, with a
    /// field of bands: 1 where `x mod s < t`, else 0.
    fn banded(l: Real, t: Real, s: Real) -> (Vec<Vec2>, Vec<Real>) {
        let n = 80;
        let mut p = Vec::new();
        let mut v = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let x = (i as Real + 0.5) * l / n as Real;
                let y = (j as Real + 0.5) * l / n as Real;
                p.push(Vec2::new(x, y));
                v.push(if x.rem_euclid(s) < t { 1.0 } else { 0.0 });
            }
        }
        (p, v)
    }

    #[test]
    fn vertical_bands_give_their_trend_thickness_and_spacing() {
        // Bands 2 wide every 8 along x, in a 40 x 40 cell: they trend
        // along y (pi/2); across them (along x) the correlation of a
        // square wave of duty 1/4 is a triangle wave that falls to zero at
        // r = t (2 / 3 of the way to its minimum at t... exactly: the
        // autocovariance of a 0/1 square wave with duty t/s is zero at
        // r = t (1 - t/s)) and returns to 1 at r = s.
        let (l, t, s) = (40.0, 2.0, 8.0);
        let (p, v) = banded(l, t, s);
        let w = vec![1.0; p.len()];
        let h = Mat2::new(l, 0.0, 0.0, l);
        let c = Correlation::of(&p, &v, &w, Some(h), 0.5, 12.0, 36);
        let trend = c.trend(2.0, 6.0);
        assert!(
            (trend - core::f64::consts::FRAC_PI_2).abs() < 0.1,
            "trend {trend}"
        );
        let across = c.along(0.0, 0.05);
        let zero = first_zero(&across).unwrap();
        let expected = t * (1.0 - t / s);
        assert!(
            (zero - expected).abs() < 0.5,
            "zero at {zero}, expected {expected}"
        );
        let (r, peak) = peak_after(&across, zero).unwrap();
        assert!((r - s).abs() <= 0.5 && peak > 0.8, "peak {peak} at {r}");
    }

    #[test]
    fn an_uncorrelated_field_stays_near_zero() {
        let (p, _) = banded(40.0, 2.0, 8.0);
        // A deterministic pseudo-random field.
        let mut x = 0x9e3779b97f4a7c15u64;
        let v: Vec<Real> = p
            .iter()
            .map(|_| {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as Real / (1u64 << 53) as Real
            })
            .collect();
        let w = vec![1.0; p.len()];
        let c = Correlation::of(
            &p,
            &v,
            &w,
            Some(Mat2::new(40.0, 0.0, 0.0, 40.0)),
            1.0,
            10.0,
            18,
        );
        // 6 400 points: a bin's mean of ~1e4 products has a standard error
        // of about 1e-2; 0.1 is ten of them.
        for (_, r) in c.radial() {
            assert!(r.abs() < 0.1, "{r}");
        }
    }
}

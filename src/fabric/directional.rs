//! Directional statistics in two dimensions (Kanatani 1984): the direction
//! tensor of the third kind of a moment tensor, the magnitude and direction
//! of a deviator, and the least-squares fit of a vector quantity that
//! depends on direction.

use crate::geom::{atan2, inverse, outer, sqrt, Mat2, Real, Vec2};
use crate::status::{Result, Status};

/// A symmetric traceless 2x2 tensor written as Li et al. writes its direction
/// tensors, `D = d [[cos phi, sin phi], [sin phi, -cos phi]]`: eigenvalues
/// `+d` and `-d`, major principal direction `theta = phi / 2`. For a
/// density `E(n) = (1 + D : n n) / (2 pi)` this is the familiar
/// `(1 + d cos 2 (theta_n - theta)) / (2 pi)` of Rothenburg and Bathurst,
/// with `d` their `a`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Anisotropy {
    /// The tensor `D` (symmetric, traceless; dimensionless unless said).
    pub tensor: Mat2,
    /// Magnitude `d >= 0`, the major eigenvalue of `D`.
    pub magnitude: Real,
    /// Major principal direction `theta` in `(-pi/2, pi/2]`, radians
    /// counter-clockwise from the x axis; 0 when `d = 0`.
    pub direction: Real,
}

impl Anisotropy {
    /// The symmetric traceless part of `g` with its magnitude and major
    /// principal direction (a skew part of `g` is ignored).
    pub fn of_deviator(g: &Mat2) -> Anisotropy {
        let p = 0.5 * (g[(0, 0)] - g[(1, 1)]);
        let q = 0.5 * (g[(0, 1)] + g[(1, 0)]);
        let magnitude = sqrt(p * p + q * q);
        let direction = if magnitude > 0.0 {
            0.5 * atan2(q, p)
        } else {
            0.0
        };
        Anisotropy {
            tensor: Mat2::new(p, q, q, -p),
            magnitude,
            direction,
        }
    }

    /// The normalised deviator `D = 4 dev(T) / tr(T)` of a symmetric tensor
    /// with positive trace. For a moment tensor `N = <n n>` (trace 1) it is
    /// Kanatani's fabric tensor of the third kind `D = 4 (N - I/2)`; its
    /// magnitude is `d = 2 (T_1 - T_2) / (T_1 + T_2)` for principal values
    /// `T_1 >= T_2`. A zero or negative trace gives the zero anisotropy.
    pub fn of_moment(t: &Mat2) -> Anisotropy {
        let tr = t[(0, 0)] + t[(1, 1)];
        if tr > 0.0 {
            Anisotropy::of_deviator(&(t * (4.0 / tr)))
        } else {
            Anisotropy::default()
        }
    }

    /// The value `D : n n = d cos 2 (theta_n - theta)` in the direction of
    /// the unit vector `n`.
    pub fn along(&self, n: Vec2) -> Real {
        let d = &self.tensor;
        d[(0, 0)] * (n.x * n.x - n.y * n.y) + 2.0 * d[(0, 1)] * n.x * n.y
    }
}

/// The least-squares fit `x(n) ~ A n` of a vector quantity `x` sampled with
/// unit directions `n`, over the same samples as the moment tensor
/// `N = <n n>`: `A = <x n> N^-1`, written `A = x0 (I + G)` with the scale
/// `x0 = tr(A) / 2` and the traceless `G` (its symmetric part is the
/// direction tensor of the quantity, a skew part the mean tangential
/// component). The residuals `r = x - A n` satisfy `<r n> = 0` exactly,
/// which makes `<x n> = x0 (I + G) N` an identity.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct VectorFit {
    /// `A = <x n> N^-1` (units of `x`).
    pub a: Mat2,
    /// `x0 = tr(A) / 2`, the directional average of the component of `x`
    /// along `n` (units of `x`).
    pub scale: Real,
    /// `G = A / x0 - I`, traceless (dimensionless).
    pub g: Mat2,
    /// Magnitude and direction of the symmetric part of `G`.
    pub anisotropy: Anisotropy,
}

impl VectorFit {
    /// Fits from the moment `xn = <x n>` and `N = <n n>`. Errors:
    /// `InvalidArgument` when `N` is singular (all directions parallel:
    /// `det N <= 1e-12`) or the scale is zero.
    pub fn new(xn: &Mat2, moment: &Mat2) -> Result<VectorFit> {
        if moment.determinant() <= 1e-12 {
            return Err(Status::InvalidArgument);
        }
        let inv = inverse(moment).ok_or(Status::InvalidArgument)?;
        let a = xn * inv;
        let scale = 0.5 * (a[(0, 0)] + a[(1, 1)]);
        if scale == 0.0 || !scale.is_finite() {
            return Err(Status::InvalidArgument);
        }
        let g = a / scale - Mat2::identity();
        Ok(VectorFit {
            a,
            scale,
            g,
            anisotropy: Anisotropy::of_deviator(&g),
        })
    }

    /// The fitted value `A n` in direction `n`.
    pub fn at(&self, n: Vec2) -> Vec2 {
        self.a * n
    }

    /// The residual `x - A n` of a sample.
    pub fn residual(&self, x: Vec2, n: Vec2) -> Vec2 {
        x - self.a * n
    }
}

/// Running sums of `n n` and `x n` over weighted samples.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Moments {
    pub count: Real,
    pub nn: Mat2,
    pub xn: Mat2,
}

impl Moments {
    #[inline]
    pub fn add(&mut self, x: Vec2, n: Vec2) {
        self.count += 1.0;
        self.nn += outer(n, n);
        self.xn += outer(x, n);
    }

    /// `(<n n>, <x n>)`.
    pub fn means(&self) -> (Mat2, Mat2) {
        (self.nn / self.count, self.xn / self.count)
    }
}

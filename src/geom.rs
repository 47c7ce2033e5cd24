//! Scalars, 2-vectors and 2x2 tensors, and the few transcendental functions
//! the kernel uses, all routed through `libm` so that results are the same
//! on every platform and from every language.
//!
//! Tensors follow the convention of the crate: `L[(p, q)] = dv_p / dx_q`.

/// The floating-point type of the kernel.
pub type Real = f64;
/// A column 2-vector.
pub type Vec2 = nalgebra::Vector2<Real>;
/// A 2x2 tensor (row index first).
pub type Mat2 = nalgebra::Matrix2<Real>;
/// An integer periodic image shift: the image of particle `j` sits at
/// `x_j + h * shift`.
pub type Shift = [i32; 2];

/// Square root (libm).
#[inline(always)]
pub fn sqrt(x: Real) -> Real {
    libm::sqrt(x)
}

/// `(sqrt(a), sqrt(b))`, bit for bit, in one `sqrtpd` on x86-64 (two
/// correctly rounded roots at the cost of about one).
#[inline(always)]
pub fn sqrt_pair(a: Real, b: Real) -> (Real, Real) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_set_pd, _mm_sqrt_pd, _mm_unpackhi_pd};
        // SAFETY: SSE2 is part of the x86-64 baseline, so these intrinsics
        // are available on every x86-64 target; they touch no memory.
        #[allow(unused_unsafe)]
        unsafe {
            let r = _mm_sqrt_pd(_mm_set_pd(b, a));
            (_mm_cvtsd_f64(r), _mm_cvtsd_f64(_mm_unpackhi_pd(r, r)))
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        (sqrt(a), sqrt(b))
    }
}

/// `sqrt(v[0]) + sqrt(v[1]) + ...`, added in order from 0, so the result
/// has the bits of a loop of [`sqrt`] and `+=`. On x86-64 the roots are
/// taken two at a time (`sqrtpd`, correctly rounded like `sqrtsd`), which
/// halves their cost.
pub fn sum_of_roots(v: &[Real]) -> Real {
    sum_of_roots_of(v, |x| *x)
}

/// `sum |v|` over 2-vectors: [`sum_of_roots`] of their squared norms, taken
/// the same way (the same bits).
pub fn sum_of_norms(v: &[[Real; 2]]) -> Real {
    sum_of_roots_of(v, |a| a[0] * a[0] + a[1] * a[1])
}

/// The sum of `sqrt(sq(x))` over `v`, in order, the roots two at a time.
#[inline(always)]
fn sum_of_roots_of<T>(v: &[T], sq: impl Fn(&T) -> Real) -> Real {
    let mut s = 0.0;
    let mut pairs = v.chunks_exact(2);
    for c in &mut pairs {
        let (a, b) = sqrt_pair(sq(&c[0]), sq(&c[1]));
        s += a;
        s += b;
    }
    for x in pairs.remainder() {
        s += sqrt(sq(x));
    }
    s
}

/// Sine (libm).
#[inline(always)]
pub fn sin(x: Real) -> Real {
    libm::sin(x)
}

/// Cosine (libm).
#[inline(always)]
pub fn cos(x: Real) -> Real {
    libm::cos(x)
}

/// Four-quadrant arctangent of `y / x` (libm).
#[inline(always)]
pub fn atan2(y: Real, x: Real) -> Real {
    libm::atan2(y, x)
}

/// Largest integer not greater than `x` (libm).
#[inline(always)]
pub fn floor(x: Real) -> Real {
    libm::floor(x)
}

/// Natural logarithm (libm).
#[inline(always)]
pub fn ln(x: Real) -> Real {
    libm::log(x)
}

/// Exponential (libm).
#[inline(always)]
pub fn exp(x: Real) -> Real {
    libm::exp(x)
}

/// `x` rotated by +90 degrees: `(-x.y, x.x)`.
#[inline(always)]
pub fn perp(x: Vec2) -> Vec2 {
    Vec2::new(-x.y, x.x)
}

/// The scalar (z) cross product `a.x * b.y - a.y * b.x`.
#[inline(always)]
pub fn cross(a: Vec2, b: Vec2) -> Real {
    a.x * b.y - a.y * b.x
}

/// Euclidean length of `x`, through libm.
#[inline(always)]
pub fn norm(x: Vec2) -> Real {
    sqrt(x.x * x.x + x.y * x.y)
}

/// Image shift `c` of a list, zero when the list is empty (a caller's
/// "no shifts": every pair interior).
#[inline]
pub fn shift_at(shifts: &[Shift], c: usize) -> Shift {
    if shifts.is_empty() {
        [0, 0]
    } else {
        shifts[c]
    }
}

/// `h * shift` for an integer image shift.
#[inline(always)]
pub fn shift_vec(h: &Mat2, n: Shift) -> Vec2 {
    Vec2::new(
        h[(0, 0)] * n[0] as Real + h[(0, 1)] * n[1] as Real,
        h[(1, 0)] * n[0] as Real + h[(1, 1)] * n[1] as Real,
    )
}

/// Inverse of a 2x2 matrix, or `None` when its determinant is zero or not
/// finite.
#[inline]
pub fn inverse(m: &Mat2) -> Option<Mat2> {
    let d = m.determinant();
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    Some(Mat2::new(
        m[(1, 1)] / d,
        -m[(0, 1)] / d,
        -m[(1, 0)] / d,
        m[(0, 0)] / d,
    ))
}

/// Symmetric part `(A + A^T) / 2`.
#[inline]
pub fn sym(a: &Mat2) -> Mat2 {
    (a + a.transpose()) * 0.5
}

/// Skew part `(A - A^T) / 2`.
#[inline]
pub fn skew(a: &Mat2) -> Mat2 {
    (a - a.transpose()) * 0.5
}

/// Frobenius norm `sqrt(A_jk A_jk)` (Kuhn (particle rotations), eq. 2).
#[inline]
pub fn frobenius(a: &Mat2) -> Real {
    sqrt(a.iter().map(|v| v * v).sum())
}

/// Outer product `a b^T`.
#[inline]
pub fn outer(a: Vec2, b: Vec2) -> Mat2 {
    Mat2::new(a.x * b.x, a.x * b.y, a.y * b.x, a.y * b.y)
}

/// True when every component is finite.
#[inline]
pub fn finite2(v: Vec2) -> bool {
    v.x.is_finite() && v.y.is_finite()
}

/// Largest and smallest singular values of a 2x2 matrix, in that order.
pub fn singular_values(m: &Mat2) -> (Real, Real) {
    // sigma^2 are the eigenvalues of m^T m: closed form for 2x2.
    let a = m[(0, 0)];
    let b = m[(0, 1)];
    let c = m[(1, 0)];
    let d = m[(1, 1)];
    let s1 = a * a + b * b + c * c + d * d;
    let det = (a * d - b * c).abs();
    let disc = sqrt((s1 * s1 - 4.0 * det * det).max(0.0));
    let big = sqrt(0.5 * (s1 + disc));
    let small = if big > 0.0 { det / big } else { 0.0 };
    (big, small)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sum_of_norms_is_sum_of_roots_with_zeros_between() {
        // Vectors with zero ones interleaved (the pairs apart in a pair
        // list), against the roots of the squared norms of the others.
        let mut rng = crate::protocol::SplitMix64::new(12345);
        let mut v = [[0.0; 2]; 37];
        let mut sq = [0.0; 37];
        let mut nz = 0;
        for vk in v.iter_mut() {
            if rng.uniform() < 0.75 {
                let (a, b) = (1e3 * rng.uniform(), 6e4 * (rng.uniform() - 0.5));
                *vk = [a, b];
                sq[nz] = a * a + b * b;
                nz += 1;
            }
        }
        assert!(nz > 10 && nz < v.len());
        assert_eq!(
            sum_of_norms(&v).to_bits(),
            sum_of_roots(&sq[..nz]).to_bits()
        );
    }

    #[test]
    fn sum_of_roots_matches_a_plain_loop() {
        let v: [Real; 7] = [2.0, 3.0, 0.0, 1e-300, 7.5, 1e300, 0.125];
        for len in 0..=v.len() {
            let mut s = 0.0;
            for x in &v[..len] {
                s += sqrt(*x);
            }
            assert_eq!(sum_of_roots(&v[..len]).to_bits(), s.to_bits());
        }
    }

    #[test]
    fn inverse_roundtrip() {
        let m = Mat2::new(2.0, 0.3, -0.1, 1.5);
        let inv = inverse(&m).unwrap();
        let id = m * inv;
        assert!((id - Mat2::identity()).norm() < 1e-15);
        assert!(inverse(&Mat2::zeros()).is_none());
    }

    #[test]
    fn singular_values_of_rotation_and_stretch() {
        let (c, s) = (cos(0.7), sin(0.7));
        let r = Mat2::new(c, -s, s, c);
        let m = r * Mat2::new(3.0, 0.0, 0.0, 0.5);
        let (a, b) = singular_values(&m);
        assert!((a - 3.0).abs() < 1e-14 && (b - 0.5).abs() < 1e-14);
    }

    #[test]
    fn sym_plus_skew_is_whole() {
        let m = Mat2::new(1.0, 2.0, -3.0, 4.0);
        assert_eq!(sym(&m) + skew(&m), m);
        assert_eq!(perp(Vec2::new(1.0, 0.0)), Vec2::new(0.0, 1.0));
        assert_eq!(cross(Vec2::new(1.0, 0.0), Vec2::new(0.0, 1.0)), 1.0);
    }
}

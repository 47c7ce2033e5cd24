//! Conversions between the normal damping ratio and the coefficient of
//! restitution of a linear spring-dashpot.

use crate::geom::{exp, ln, sqrt, Real};

/// Coefficient of restitution of an unclipped linear spring-dashpot with
/// damping ratio `zeta` in `[0, 1)`: `e = exp(-zeta pi / sqrt(1 - zeta^2))`.
///
/// This is the textbook value for a dashpot that may pull at the end of the
/// contact. With the no-tension clip of the laws in this crate the contact
/// ends when the force (not the overlap) returns to zero, and the actual `e`
/// is higher (see the two-disk tests for the clipped solution).
pub fn restitution_from_damping_ratio(zeta: Real) -> Real {
    if zeta <= 0.0 {
        return 1.0;
    }
    exp(-zeta * core::f64::consts::PI / sqrt(1.0 - zeta * zeta))
}

/// The damping ratio whose unclipped restitution is `e` in `(0, 1]`:
/// `zeta = -ln e / sqrt(pi^2 + ln^2 e)`.
pub fn damping_ratio_from_restitution(e: Real) -> Real {
    if e >= 1.0 {
        return 0.0;
    }
    let l = ln(e);
    -l / sqrt(core::f64::consts::PI * core::f64::consts::PI + l * l)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roundtrip() {
        for &e in &[0.1, 0.5, 0.9, 0.99] {
            let z = damping_ratio_from_restitution(e);
            assert!((restitution_from_damping_ratio(z) - e).abs() < 1e-14);
        }
        assert_eq!(damping_ratio_from_restitution(1.0), 0.0);
    }
}

//! The one math shim: every transcendental goes through `libm`, so host tests compute
//! bit for bit what the Cortex-M4F computes.

/// Square root (`libm::sqrt`).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// Four-quadrant arctangent of `y / x`, in radians (`libm::atan2`).
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// Tangent of a small angle `x` (rad): the Taylor series through x⁹ for |x| ≤ 0.03
/// (the next term, 1382 x¹¹/155925, is below 10⁻¹⁷ of the sum there, so the result is
/// within round-off of `libm::tan`), `libm::tan` beyond. Pure arithmetic: the same
/// bits on the host and the MCU.
#[inline]
pub(crate) fn tan_small(x: f64) -> f64 {
    if x.abs() > 0.03 {
        return libm::tan(x);
    }
    let x2 = x * x;
    // x + x³/3 + 2x⁵/15 + 17x⁷/315 + 62x⁹/2835, Horner in x².
    x + x * x2 * (1.0 / 3.0 + x2 * (2.0 / 15.0 + x2 * (17.0 / 315.0 + x2 * (62.0 / 2835.0))))
}

/// Arctangent, in radians (`libm::atan`).
#[inline]
pub(crate) fn atan(x: f64) -> f64 {
    libm::atan(x)
}

/// Tangent of an angle in radians (`libm::tan`).
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    libm::tan(x)
}

/// Cosine of an angle in radians (`libm::cos`).
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Sine of an angle in radians (`libm::sin`).
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// (sin x, cos x) of an angle in radians (`libm::sincos`: the same kernels and
/// argument reduction as `libm::sin` and `libm::cos`, so the same two values, bit for
/// bit, for the price of one reduction).
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Arc cosine, in radians, of `x` clamped to [−1, 1] (`libm::acos`).
#[inline]
pub(crate) fn acos_clamped(x: f64) -> f64 {
    libm::acos(x.clamp(-1.0, 1.0))
}

/// Arc sine, in radians, of `x` clamped to [−1, 1] (`libm::asin`).
#[inline]
pub(crate) fn asin_clamped(x: f64) -> f64 {
    libm::asin(x.clamp(-1.0, 1.0))
}

/// Exponential (`libm::exp`).
#[inline]
pub(crate) fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// `sqrt(x² + y²)` without undue overflow (`libm::hypot`).
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// Cube root (`libm::cbrt`).
#[inline]
pub(crate) fn cbrt(x: f64) -> f64 {
    libm::cbrt(x)
}

/// Angle wrapped to (−π, π], in radians.
#[inline]
pub(crate) fn wrap_angle(a: f64) -> f64 {
    let (s, c) = sin_cos(a); // = (sin a, cos a) to the bit, one argument reduction
    atan2(s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

    #[test]
    fn shim_matches_known_values() {
        // Exact values known by hand, independent of libm's own tests.
        assert_eq!(sqrt(9.0), 3.0);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert_eq!(cbrt(27.0), 3.0);
        assert!((atan2(1.0, 1.0) - FRAC_PI_4).abs() < 1e-15);
        assert!((atan(1.0) - FRAC_PI_4).abs() < 1e-15);
        assert!((tan(FRAC_PI_4) - 1.0).abs() < 1e-15);
        assert!((cos(PI) + 1.0).abs() < 1e-15);
        assert!(sin(0.0).abs() < 1e-300);
        assert!((acos_clamped(2.0)).abs() < 1e-300);
        assert!((asin_clamped(1.0) - FRAC_PI_2).abs() < 1e-15);
        assert!((exp(0.0) - 1.0).abs() < 1e-300);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
    }
}

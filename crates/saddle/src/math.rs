//! The one math shim: every transcendental goes through `libm` — or, for atan2, through
//! [`atan2`]'s own `+ − × ÷` — so host tests compute bit for bit what the Cortex-M4F
//! computes.

mod atan2;

/// Four-quadrant arctangent of `y / x`, in radians: inlined, one division, no branch
/// (see the `atan2` module; within 1e-15 rad of `libm::atan2`).
pub(crate) use atan2::atan2;

/// Square root (`libm::sqrt`).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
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

/// Largest integer not above `x` (`libm::floor`; `f64::floor` needs std).
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    libm::floor(x)
}

/// `sqrt(x² + y²)` without undue overflow (`libm::hypot`).
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shim_matches_known_values() {
        // Known exact values, so the shim is tested independently of libm's own tests.
        assert_eq!(sqrt(9.0), 3.0);
        assert_eq!(hypot(3.0, 4.0), 5.0);
        assert!((atan2(1.0, 1.0) - core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        assert!((cos(core::f64::consts::PI) + 1.0).abs() < 1e-15);
        assert!(sin(0.0).abs() < 1e-300);
        assert_eq!(floor(-0.5), -1.0);
    }
}

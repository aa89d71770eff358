//! The one transcendental shim: every `sin`/`cos`/`atan2`/`sqrt` of the crate goes
//! through `libm`, so host tests compute what the Cortex-M target computes.

/// Sine, rad → 1.
#[inline]
pub(crate) fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// Cosine, rad → 1.
#[inline]
pub(crate) fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// Sine and cosine together, rad → (1, 1).
#[inline]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// Four-quadrant arctangent of y/x, → rad in (−π, π].
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// Arcsine with the argument clamped to [−1, 1] (round-off past ±1 is not a NaN).
#[inline]
pub(crate) fn asin_clamped(x: f64) -> f64 {
    libm::asin(x.clamp(-1.0, 1.0))
}

/// Square root (NaN for negative input, like `f64::sqrt`).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// Wraps an angle to (−π, π], rad.
#[inline]
pub(crate) fn wrap_angle(x: f64) -> f64 {
    use core::f64::consts::PI;
    if x > -PI && x <= PI {
        return x; // the common case, without a division
    }
    let y = libm::remainder(x, 2.0 * PI);
    if y <= -PI { y + 2.0 * PI } else { y }
}

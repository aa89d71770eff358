//! The one place transcendentals come from, over `libm`, so that host tests compute what
//! the microcontroller computes.

/// √x (NaN for x < 0).
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}

/// atan2(y, x) (rad).
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// |x|.
#[inline]
pub(crate) fn abs(x: f64) -> f64 {
    libm::fabs(x)
}

/// Nearest integer, halves away from zero.
#[inline]
pub(crate) fn round(x: f64) -> f64 {
    libm::round(x)
}

//! Errors: one small `Copy` enum with hand-written `Display`.
//!
//! `Err` means the input is unusable (not finite, a length that must be positive is not,
//! an inertia that is not positive definite, a CoM at or below its pivot). "One step is
//! not enough", "the solver did not converge" are *not* errors: they are values of
//! [`crate::SfpeStatus`] and [`crate::StepRequirement`].

use core::fmt;

use serde::{Deserialize, Serialize};

/// The input quantity an error refers to (units in [`Quantity::name`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Quantity {
    /// Body mass m (kg).
    Mass,
    /// Pendulum length L, pivot to centre of gravity (m).
    PendulumLength,
    /// Central inertia tensor I (kg m²).
    Inertia,
    /// Gravity g (m/s²).
    Gravity,
    /// CoM position (m).
    ComPosition,
    /// CoM velocity (m/s).
    ComVelocity,
    /// Stance pivot position (m).
    Pivot,
    /// A pendulum angle θ, θ_z (rad).
    Angle,
    /// A pendulum rate ω, γ (rad/s).
    Rate,
    /// Maximum step length l_max (m).
    MaxStepLength,
    /// Minimum step time Δt_s (s).
    MinStepTime,
    /// Foot (support) radius r_max (m).
    SupportRadius,
    /// Maximum swing angle α_max (rad).
    MaxAlpha,
    /// Maximum swing yaw |α_z|max (rad).
    MaxAlphaZ,
    /// Heading of the body, yaw (rad).
    Heading,
    /// Solver iteration cap or tolerance.
    Solver,
    /// Integration time step dt (s).
    TimeStep,
    /// Integration horizon (s).
    Horizon,
    /// Swing-leg angles α, α_z (rad).
    SwingAngles,
    /// Push speed (m/s) or direction (rad).
    Push,
    /// Body height H (m).
    Height,
    /// A gait plan parameter (eq. 30).
    GaitPlan,
}

impl Quantity {
    /// A short human-readable name with units.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Mass => "mass m (kg)",
            Self::PendulumLength => "pendulum length L (m)",
            Self::Inertia => "central inertia I (kg m^2)",
            Self::Gravity => "gravity g (m/s^2)",
            Self::ComPosition => "CoM position (m)",
            Self::ComVelocity => "CoM velocity (m/s)",
            Self::Pivot => "stance pivot (m)",
            Self::Angle => "pendulum angle (rad)",
            Self::Rate => "pendulum rate (rad/s)",
            Self::MaxStepLength => "maximum step length l_max (m)",
            Self::MinStepTime => "minimum step time dt_s (s)",
            Self::SupportRadius => "support radius r_max (m)",
            Self::MaxAlpha => "maximum swing angle alpha_max (rad)",
            Self::MaxAlphaZ => "maximum swing yaw alpha_z_max (rad)",
            Self::Heading => "body heading (rad)",
            Self::Solver => "solver iteration cap / tolerance",
            Self::TimeStep => "time step dt (s)",
            Self::Horizon => "integration horizon (s)",
            Self::SwingAngles => "swing-leg angles alpha, alpha_z (rad)",
            Self::Push => "push speed (m/s) / direction (rad)",
            Self::Height => "body height H (m)",
            Self::GaitPlan => "gait plan (eq. 30)",
        }
    }
}

/// Why an input could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum FpeError {
    /// The quantity is NaN or infinite.
    NotFinite(Quantity),
    /// The quantity must be strictly positive (or positive definite) and is not.
    NotPositive(Quantity),
    /// The quantity is out of its admissible range (e.g. a CoM at or below its pivot,
    /// θ ≥ π/2, a swing bound above π/2).
    OutOfRange(Quantity),
}

impl fmt::Display for FpeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite(q) => write!(f, "{} is not finite", q.name()),
            Self::NotPositive(q) => write!(f, "{} must be positive", q.name()),
            Self::OutOfRange(q) => write!(f, "{} is out of range", q.name()),
        }
    }
}

impl core::error::Error for FpeError {}

/// `Ok(x)` if `x` is finite, else `NotFinite(q)`.
pub(crate) fn finite(x: f64, q: Quantity) -> Result<f64, FpeError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(FpeError::NotFinite(q))
    }
}

/// `Ok(x)` if `x` is finite and > 0.
pub(crate) fn positive(x: f64, q: Quantity) -> Result<f64, FpeError> {
    if finite(x, q)? > 0.0 {
        Ok(x)
    } else {
        Err(FpeError::NotPositive(q))
    }
}

/// `Ok(x)` if `x` is finite and ≥ 0.
pub(crate) fn non_negative(x: f64, q: Quantity) -> Result<f64, FpeError> {
    if finite(x, q)? >= 0.0 {
        Ok(x)
    } else {
        Err(FpeError::OutOfRange(q))
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use super::*;
    use alloc::string::ToString;

    #[test]
    fn display_names_the_quantity() {
        let e = FpeError::NotPositive(Quantity::Mass);
        assert_eq!(e.to_string(), "mass m (kg) must be positive");
        assert!(finite(f64::NAN, Quantity::Rate).is_err());
        assert!(positive(0.0, Quantity::Mass).is_err());
        assert!(non_negative(-1e-9, Quantity::SupportRadius).is_err());
        assert_eq!(non_negative(0.0, Quantity::SupportRadius), Ok(0.0));
    }
}

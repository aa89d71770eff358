//! Errors: small `Copy` enums with hand-written `Display`.
//!
//! `Err` means the input is unusable (not finite, non-positive where a length must be
//! positive, feet together). Conditions that are part of normal operation — a CoM out of
//! reach of one leg, a clamped swing foot — are reported as status values in the output
//! instead (see [`crate::PotentialStatus`], [`crate::SwingFoot`]).

use core::fmt;

use serde::{Deserialize, Serialize};

/// The input quantity an error refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum Quantity {
    /// Left extrapolated CoP p_L (m, ground plane).
    LeftCop,
    /// Right extrapolated CoP p_R (m, ground plane).
    RightCop,
    /// Left pendulum length h_L (m).
    LeftLegLength,
    /// Right pendulum length h_R (m).
    RightLegLength,
    /// CoM position c (m).
    ComPosition,
    /// CoM velocity v (m/s).
    ComVelocity,
    /// Body (CoM) mass M (kg).
    Mass,
    /// A point or vector handed to a frame transform (m or m/s).
    Point,
    /// Walking speed v_des (m/s).
    Speed,
    /// Step length d_SL (m).
    StepLength,
    /// Step width d_SW (m).
    StepWidth,
    /// Time t (s).
    Time,
    /// Time step dt (s).
    TimeStep,
    /// Foot angle θ_foot (rad).
    FootAngle,
    /// Body height h_body (m).
    BodyHeight,
    /// Pendulum length l used for ω0 = sqrt(g/l) (m).
    PendulumLength,
    /// Oscillator phase φ (rad).
    Phase,
}

impl Quantity {
    /// A short human-readable name with units.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::LeftCop => "left CoP p_L (m)",
            Self::RightCop => "right CoP p_R (m)",
            Self::LeftLegLength => "left leg length h_L (m)",
            Self::RightLegLength => "right leg length h_R (m)",
            Self::ComPosition => "CoM position (m)",
            Self::ComVelocity => "CoM velocity (m/s)",
            Self::Mass => "mass M (kg)",
            Self::Point => "point/vector",
            Self::Speed => "walking speed v_des (m/s)",
            Self::StepLength => "step length d_SL (m)",
            Self::StepWidth => "step width d_SW (m)",
            Self::Time => "time t (s)",
            Self::TimeStep => "time step dt (s)",
            Self::FootAngle => "foot angle theta_foot (rad)",
            Self::BodyHeight => "body height h_body (m)",
            Self::PendulumLength => "pendulum length l (m)",
            Self::Phase => "phase phi (rad)",
        }
    }
}

/// Why an input could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SaddleError {
    /// The quantity contains NaN or ±∞.
    NonFinite(Quantity),
    /// The quantity must be strictly positive (a length, a mass, a speed).
    NonPositive(Quantity),
    /// The quantity is finite and positive but outside the range the model supports.
    OutOfRange(Quantity),
    /// The two CoPs are closer than the configured epsilon: the saddle line direction
    /// (eq. A.3–A.4) is undefined. `distance` is the ground distance D (m).
    FeetTogether {
        /// Ground distance between the CoPs, D = |p_L − p_R| (m).
        distance: f64,
    },
    /// A buffer handed in by the caller is empty.
    EmptyBuffer,
}

impl fmt::Display for SaddleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite(q) => write!(f, "{} is not finite (NaN or infinite)", q.name()),
            Self::NonPositive(q) => write!(f, "{} must be strictly positive", q.name()),
            Self::OutOfRange(q) => write!(f, "{} is outside the supported range", q.name()),
            Self::FeetTogether { distance } => write!(
                f,
                "feet together: the CoPs are {distance:e} m apart, the saddle direction is undefined"
            ),
            Self::EmptyBuffer => f.write_str("the output buffer is empty"),
        }
    }
}

impl core::error::Error for SaddleError {}

/// A settings field failed `validate()`; `field` is its Rust name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub struct SettingsError {
    /// Name of the offending field, e.g. `"heel_to_cop"`.
    pub field: &'static str,
    /// What is wrong with it, e.g. `"must be finite and > 0"`.
    pub reason: &'static str,
}

impl SettingsError {
    pub(crate) const fn new(field: &'static str, reason: &'static str) -> Self {
        Self { field, reason }
    }
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "invalid setting `{}`: {}", self.field, self.reason)
    }
}

impl core::error::Error for SettingsError {}

/// Checks that `x` is finite.
pub(crate) fn finite(x: f64, q: Quantity) -> Result<f64, SaddleError> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(SaddleError::NonFinite(q))
    }
}

/// Checks that `x` is finite and strictly positive.
pub(crate) fn positive(x: f64, q: Quantity) -> Result<f64, SaddleError> {
    if !x.is_finite() {
        Err(SaddleError::NonFinite(q))
    } else if x > 0.0 {
        Ok(x)
    } else {
        Err(SaddleError::NonPositive(q))
    }
}

/// Checks a 2-vector for finiteness.
pub(crate) fn finite2(v: &nalgebra::Vector2<f64>, q: Quantity) -> Result<(), SaddleError> {
    if v.x.is_finite() && v.y.is_finite() {
        Ok(())
    } else {
        Err(SaddleError::NonFinite(q))
    }
}

/// Checks a 3-vector for finiteness.
pub(crate) fn finite3(v: &nalgebra::Vector3<f64>, q: Quantity) -> Result<(), SaddleError> {
    if v.x.is_finite() && v.y.is_finite() && v.z.is_finite() {
        Ok(())
    } else {
        Err(SaddleError::NonFinite(q))
    }
}

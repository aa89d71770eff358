//! The crate's one error enum: unusable configuration or input. Non-convergence,
//! saturation at limits and singular postures are *statuses* (see [`crate::StepStatus`]).

use core::fmt;

/// Why a configuration or an input cannot be used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum IkError {
    /// A length, mass or height is not finite or not positive; names the field.
    InvalidLength(&'static str),
    /// A weight or gain is negative or not finite; names the field.
    InvalidGain(&'static str),
    /// A joint limit has lower > upper, a non-positive velocity bound, or a NaN; names it.
    InvalidLimit(&'static str),
    /// An input (marker, vector, pose) is not finite or is degenerate; names it.
    InvalidInput(&'static str),
    /// The target is out of reach of the chain (analytic IK); names what.
    Unreachable(&'static str),
}

impl fmt::Display for IkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidLength(n) => write!(f, "invalid length `{n}`: must be finite and > 0"),
            Self::InvalidGain(n) => write!(f, "invalid weight/gain `{n}`: must be finite and ≥ 0"),
            Self::InvalidLimit(n) => write!(f, "invalid joint limit `{n}`"),
            Self::InvalidInput(n) => write!(f, "invalid input `{n}`: not finite or degenerate"),
            Self::Unreachable(n) => write!(f, "target out of reach: {n}"),
        }
    }
}

impl core::error::Error for IkError {}

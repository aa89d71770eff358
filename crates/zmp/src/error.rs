//! The crate's one error type: small, `Copy`, and naming what was wrong.

use core::fmt;

/// Why a poise-zmp call could not produce a result.
///
/// Non-convergence of an iterative solver is an error here only where no usable
/// result exists (a Riccati solution that did not settle gives no gains).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ZmpError {
    /// A settings field is out of its documented range (named).
    InvalidSetting {
        /// The offending field, as spelled in the settings struct.
        field: &'static str,
    },
    /// An input number is NaN or infinite.
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// Geometry is degenerate: fewer than three non-collinear points, zero area.
    DegenerateGeometry,
    /// The convex hull has more vertices than the polygon's capacity.
    TooManyVertices {
        /// The capacity `N` of the polygon type.
        capacity: usize,
    },
    /// An iterative solver (Riccati, sign function) did not converge.
    NotConverged {
        /// Iterations spent before giving up.
        iterations: u32,
    },
    /// A caller buffer is too small.
    BufferTooSmall {
        /// Elements needed.
        needed: usize,
        /// Elements given.
        got: usize,
    },
    /// A matrix that must be invertible is singular (named).
    Singular {
        /// Which matrix.
        what: &'static str,
    },
    /// A plan has too few footsteps or segments to mean anything.
    EmptyPlan,
    /// The quadratic-programming solver (std feature) did not reach a solution.
    SolverFailed,
}

impl fmt::Display for ZmpError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::InvalidSetting { field } => write!(f, "invalid setting `{field}`"),
            Self::NonFinite { what } => write!(f, "non-finite input `{what}`"),
            Self::DegenerateGeometry => f.write_str("degenerate geometry (no area)"),
            Self::TooManyVertices { capacity } => {
                write!(
                    f,
                    "convex hull exceeds polygon capacity of {capacity} vertices"
                )
            }
            Self::NotConverged { iterations } => {
                write!(f, "solver did not converge in {iterations} iterations")
            }
            Self::BufferTooSmall { needed, got } => {
                write!(f, "buffer too small: needed {needed}, got {got}")
            }
            Self::Singular { what } => write!(f, "singular matrix `{what}`"),
            Self::EmptyPlan => f.write_str("plan has too few footsteps or segments"),
            Self::SolverFailed => f.write_str("QP solver did not reach a solution"),
        }
    }
}

impl core::error::Error for ZmpError {}

/// `Ok(v)` if `v` is finite and strictly positive, else the named setting error.
pub(crate) fn positive(field: &'static str, v: f64) -> Result<f64, ZmpError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(ZmpError::InvalidSetting { field })
    }
}

/// `Ok(v)` if `v` is finite and non-negative, else the named setting error.
pub(crate) fn non_negative(field: &'static str, v: f64) -> Result<f64, ZmpError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(ZmpError::InvalidSetting { field })
    }
}

#[allow(dead_code)]
/// `Ok(())` if every value is finite, else `NonFinite { what }`.
pub(crate) fn finite(what: &'static str, vals: &[f64]) -> Result<(), ZmpError> {
    if vals.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(ZmpError::NonFinite { what })
    }
}

//! Errors of set-up. Per-sample problems are verdicts, never errors.

use core::fmt;

/// A setting, subject parameter or marker mapping that cannot be used: names the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SettingsError {
    /// A field must be finite and strictly positive (the field's name).
    NotPositive(&'static str),
    /// A field must be finite and ≥ 0 (the field's name).
    Negative(&'static str),
    /// A field is outside its documented range (the field's name).
    OutOfRange(&'static str),
    /// A window, lag or capacity does not fit the fixed-size buffers (the field's name).
    Capacity(&'static str),
    /// A marker role that cannot be substituted has no marker (the role's name).
    MissingRole(&'static str),
    /// The saddle-space settings were rejected by poise-saddle.
    Saddle(poise_saddle::SettingsError),
}

impl fmt::Display for SettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotPositive(n) => write!(f, "`{n}` must be finite and > 0"),
            Self::Negative(n) => write!(f, "`{n}` must be finite and >= 0"),
            Self::OutOfRange(n) => write!(f, "`{n}` is outside its allowed range"),
            Self::Capacity(n) => write!(f, "`{n}` does not fit the fixed-size buffers"),
            Self::MissingRole(n) => write!(f, "no marker for the role `{n}` and no substitute"),
            Self::Saddle(e) => write!(f, "saddle settings: {e}"),
        }
    }
}

impl core::error::Error for SettingsError {}

impl From<poise_saddle::SettingsError> for SettingsError {
    fn from(e: poise_saddle::SettingsError) -> Self {
        Self::Saddle(e)
    }
}

/// `Ok` when `v` is finite and > 0, else [`SettingsError::NotPositive`] naming `name`.
pub(crate) fn positive(v: f64, name: &'static str) -> Result<(), SettingsError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SettingsError::NotPositive(name))
    }
}

/// `Ok` when `v` is finite and ≥ 0, else [`SettingsError::Negative`] naming `name`.
pub(crate) fn non_negative(v: f64, name: &'static str) -> Result<(), SettingsError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SettingsError::Negative(name))
    }
}

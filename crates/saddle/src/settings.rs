//! Settings of the saddle space, with documented defaults and `validate()`.

use serde::{Deserialize, Serialize};

use crate::error::SettingsError;

/// Standard gravity (m/s²), the DESIGN §2 default.
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Heel-to-extrapolated-CoP distance d_h (m): 0.10 m, Tiseo 2018 eq. 8 and eq. 9 (after
/// Hof et al. 2005).
pub const DEFAULT_HEEL_TO_COP: f64 = 0.10;

/// Which pendulum length l gives Hof's ω0 = sqrt(g/l) for the XCoM.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum XcomLength {
    /// l = h_i, the pendulum (leg) length on the CoM's side of the saddle line — the
    /// leg that carries the CoM in eq. 2. Hof 2005 uses a leg length; this is it.
    SupportLeg,
    /// l = z of the CoM above the ground (m).
    ComHeight,
    /// A fixed l (m), e.g. 1.34 × trochanter height as in Hof et al. 2005.
    Fixed(f64),
}

/// Settings of [`crate::SaddleSpace`]. All fields are public; call
/// [`SaddleSettings::validate`] (or [`crate::SaddleSpace::new`], which does) after
/// editing them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SaddleSettings {
    /// Gravitational acceleration g (m/s²). Default 9.80665 (standard gravity).
    pub gravity: f64,
    /// d_h (m): half the anteroposterior extent of the BoS in SS, |x_SS| ≤ d_h (eq. 9).
    /// Default 0.10 m, Tiseo 2018 §2.1.6 after Hof et al. 2005.
    ///
    /// Under DESIGN's reading of eq. 9, the BoS spans about d_SW + 2·d_h·d_SL/D
    /// mediolaterally in TS (≈ 0.3 m for typical steps): wider than the 0.10–0.15 m the
    /// paper quotes from McAndrew Young et al. 2012. Shrink d_h to narrow it.
    pub heel_to_cop: f64,
    /// Feet-together threshold ε (m): when D = |p_L − p_R| < ε the saddle direction is
    /// undefined and [`crate::SaddleError::FeetTogether`] is returned. Default 1e-3 m
    /// (1 mm, far below any real step width yet far above rounding noise).
    pub feet_together_epsilon: f64,
    /// Pendulum length l for the XCoM's ω0 = sqrt(g/l). Default
    /// [`XcomLength::SupportLeg`].
    pub xcom_length: XcomLength,
}

impl Default for SaddleSettings {
    fn default() -> Self {
        Self {
            gravity: STANDARD_GRAVITY,
            heel_to_cop: DEFAULT_HEEL_TO_COP,
            feet_together_epsilon: 1e-3,
            xcom_length: XcomLength::SupportLeg,
        }
    }
}

impl SaddleSettings {
    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive_setting(self.gravity, "gravity")?;
        positive_setting(self.heel_to_cop, "heel_to_cop")?;
        positive_setting(self.feet_together_epsilon, "feet_together_epsilon")?;
        if let XcomLength::Fixed(l) = self.xcom_length {
            positive_setting(l, "xcom_length")?;
        }
        Ok(())
    }
}

/// Fails with the field's name unless `x` is finite and > 0.
pub(crate) fn positive_setting(x: f64, field: &'static str) -> Result<(), SettingsError> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(SettingsError::new(field, "must be finite and > 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid_and_cites_the_seed_values() {
        let s = SaddleSettings::default();
        assert_eq!(s.validate(), Ok(()));
        assert_eq!(s.gravity, 9.80665);
        assert_eq!(s.heel_to_cop, 0.10);
    }

    #[test]
    fn validate_names_the_bad_field() {
        let s = SaddleSettings {
            heel_to_cop: f64::NAN,
            ..SaddleSettings::default()
        };
        assert_eq!(s.validate().map_err(|e| e.field), Err("heel_to_cop"));
        let s = SaddleSettings {
            gravity: -1.0,
            ..SaddleSettings::default()
        };
        assert_eq!(s.validate().map_err(|e| e.field), Err("gravity"));
        let s = SaddleSettings {
            xcom_length: XcomLength::Fixed(0.0),
            ..SaddleSettings::default()
        };
        assert_eq!(s.validate().map_err(|e| e.field), Err("xcom_length"));
    }
}

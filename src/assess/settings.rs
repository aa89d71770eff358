//! Thresholds of the [`crate::Assessor`], each with its documented default.

use poise_saddle::SaddleSettings;
use serde::{Deserialize, Serialize};

use crate::error::{SettingsError, positive};

/// Settings of the [`crate::Assessor`]. Public fields; [`AssessorSettings::validate`]
/// (called by [`crate::Assessor::new`]) names the first bad one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AssessorSettings {
    /// The saddle space (gravity, d_h, XCoM pendulum length). Default
    /// [`SaddleSettings::default`] (g = 9.80665 m/s², d_h = 0.10 m, l = support leg).
    pub saddle: SaddleSettings,
    /// Marginal threshold (m): an XCoM inside the BoS by less than this is marginal.
    /// Default 0.02 m (DESIGN §7).
    pub marginal_threshold: f64,
    /// Feet-together threshold (m): extrapolated CoPs closer than this make the saddle
    /// frame undefined → invalid-input `FeetTogether`. Default 0.02 m (the CoPs of two
    /// feet side by side are ≥ one foot width, ~0.09 m, apart).
    pub feet_together: f64,
    /// Longest single step (m) that can recover balance, as a fraction of body height.
    /// Default 0.8 (a lunge step: ~1.36 m at 1.70 m). Longer required steps are
    /// unrecoverable.
    pub max_step_per_height: f64,
    /// Step width d_SW (m) for eq. 7 until one is measured in double support. Default
    /// 0.10 m (Orendurff et al. 2004: ~0.1 m at self-selected speed).
    pub default_step_width: f64,
    /// Plates loaded above this vertical force (N) count for the measured CoP. Default
    /// 20 N.
    pub plate_min_force: f64,
    /// Fastest plausible CoM speed (m/s); faster → invalid-input `OutOfRange`. Default
    /// 12 m/s (sprinting).
    pub max_speed: f64,
    /// Apply the heel-strike leg extension of eq. 8 when a foot is in heel contact and
    /// its pitch is known. Default `true`.
    pub heel_strike_extension: bool,
    /// Ask poise-fpe's foot placement estimator (SFPE, else planar FPE) for the step
    /// when the XCoM leaves the BoS; `false` → the capture point. Default `true`.
    pub use_fpe: bool,
}

impl Default for AssessorSettings {
    fn default() -> Self {
        Self {
            saddle: SaddleSettings::default(),
            marginal_threshold: 0.02,
            feet_together: 0.02,
            max_step_per_height: 0.8,
            default_step_width: 0.10,
            plate_min_force: 20.0,
            max_speed: 12.0,
            heel_strike_extension: true,
            use_fpe: true,
        }
    }
}

impl AssessorSettings {
    /// Checks every field; the error names the first bad one.
    ///
    /// # Errors
    /// The first invalid field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        self.saddle.validate()?;
        crate::error::non_negative(self.marginal_threshold, "marginal_threshold")?;
        positive(self.feet_together, "feet_together")?;
        positive(self.max_step_per_height, "max_step_per_height")?;
        positive(self.default_step_width, "default_step_width")?;
        crate::error::non_negative(self.plate_min_force, "plate_min_force")?;
        positive(self.max_speed, "max_speed")?;
        if self.max_step_per_height > 3.0 {
            return Err(SettingsError::OutOfRange("max_step_per_height"));
        }
        Ok(())
    }
}

//! The subject: body mass, height, leg lengths and foot geometry, with documented
//! defaults, filled from whatever a recording says (C3D SUBJECT/PROCESSING values passed
//! as plain numbers: the facade does no I/O).

use serde::{Deserialize, Serialize};

use crate::error::{SettingsError, non_negative, positive};

/// Fraction of body height that gives the pendulum (leg) length, h_iF0 = 0.57·h_body
/// (Tiseo 2018 §2.1.5, eq. 8).
pub const LEG_LENGTH_PER_HEIGHT: f64 = 0.57;

/// Distance from the heel to the extrapolated CoP, d_h = 0.10 m (Tiseo 2018 eq. 8–9,
/// from Hof et al. 2005).
pub const DEFAULT_HEEL_TO_COP: f64 = 0.10;

/// One subject. Lengths in metres, mass in kilograms.
///
/// The support polygon of a foot is the quadrilateral heel-medial, heel-lateral,
/// forefoot-lateral, forefoot-medial; when a foot's markers do not give it, it is built
/// from `heel_to_cop`, `cop_to_toe` and `foot_width` around the extrapolated CoP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Subject {
    /// Body mass M (kg). Default 70 kg.
    pub mass: f64,
    /// Body height h_body (m). Default 1.70 m.
    pub height: f64,
    /// Left pendulum base length h_LF0 (m). Default 0.57·height (eq. 8).
    pub leg_length_left: f64,
    /// Right pendulum base length h_RF0 (m). Default 0.57·height (eq. 8).
    pub leg_length_right: f64,
    /// Heel to extrapolated CoP, d_h (m). Default 0.10 m (eq. 8–9).
    pub heel_to_cop: f64,
    /// Extrapolated CoP to the tip of the foot (m). Default 0.15·height − d_h
    /// (a foot is about 0.15 of body height).
    pub cop_to_toe: f64,
    /// Foot width at the metatarsal heads (m). Default 0.055·height.
    pub foot_width: f64,
}

impl Default for Subject {
    /// A 70 kg, 1.70 m adult with the seed's proportions.
    fn default() -> Self {
        Self::from_height(70.0, 1.70)
    }
}

/// What a recording may say about its subject (e.g. the C3D `PROCESSING:Bodymass`,
/// `PROCESSING:Height`, `PROCESSING:LLegLength`, or `SUBJECT:VALUES`), each optional, in
/// SI units (convert mm to m before). Missing or non-finite values fall back to
/// [`Subject`]'s defaults.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SubjectRecord {
    /// Body mass (kg).
    pub mass: Option<f64>,
    /// Body height (m).
    pub height: Option<f64>,
    /// Left leg length (m), as measured ASIS–medial malleolus (Plug-in Gait `LLegLength`).
    pub leg_length_left: Option<f64>,
    /// Right leg length (m).
    pub leg_length_right: Option<f64>,
    /// Foot length heel–toe (m).
    pub foot_length: Option<f64>,
}

/// What [`Subject::from_record`] filled in from defaults (a bitset).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct SubjectDefaults {
    /// The mass was missing: 70 kg assumed.
    pub mass: bool,
    /// The height was missing: 1.70 m, or leg length / 0.53 when a leg length is known.
    pub height: bool,
    /// A leg length was missing: 0.57·height used (eq. 8).
    pub leg_length: bool,
}

fn usable(v: Option<f64>) -> Option<f64> {
    v.filter(|x| x.is_finite() && *x > 0.0)
}

impl Subject {
    /// A subject of mass `mass` (kg) and height `height` (m) with h_iF0 = 0.57·height
    /// (Tiseo 2018 eq. 8) and the default foot geometry.
    #[must_use]
    pub fn from_height(mass: f64, height: f64) -> Self {
        Self {
            mass,
            height,
            leg_length_left: LEG_LENGTH_PER_HEIGHT * height,
            leg_length_right: LEG_LENGTH_PER_HEIGHT * height,
            heel_to_cop: DEFAULT_HEEL_TO_COP,
            cop_to_toe: 0.15 * height - DEFAULT_HEEL_TO_COP,
            foot_width: 0.055 * height,
        }
    }

    /// A subject from a recording's values, with the defaults used reported.
    ///
    /// The pendulum length of eq. 8 is the CoM height over the extrapolated CoP
    /// (0.57·h_body), not the anatomical leg length: a measured leg length (ASIS to
    /// malleolus, about 0.53·h_body) is used only to infer a missing height. Foot length,
    /// when given, sets `cop_to_toe = foot_length − d_h`.
    #[must_use]
    pub fn from_record(rec: &SubjectRecord) -> (Self, SubjectDefaults) {
        let mut used = SubjectDefaults::default();
        let leg = usable(rec.leg_length_left).or(usable(rec.leg_length_right));
        let height = match (usable(rec.height), leg) {
            (Some(h), _) => h,
            (None, Some(l)) => {
                used.height = true;
                l / 0.53
            }
            (None, None) => {
                used.height = true;
                1.70
            }
        };
        let mass = usable(rec.mass).unwrap_or_else(|| {
            used.mass = true;
            70.0
        });
        let mut s = Self::from_height(mass, height);
        // Eq. 8's h_iF0 is always 0.57·h_body; the measured leg length only scales the
        // left/right asymmetry.
        match (usable(rec.leg_length_left), usable(rec.leg_length_right)) {
            (Some(l), Some(r)) => {
                let mean = 0.5 * (l + r);
                s.leg_length_left *= l / mean;
                s.leg_length_right *= r / mean;
            }
            _ => used.leg_length = true,
        }
        if let Some(fl) = usable(rec.foot_length)
            && fl > s.heel_to_cop
        {
            s.cop_to_toe = fl - s.heel_to_cop;
        }
        (s, used)
    }

    /// Pendulum base length h_iF0 (m) of `side`.
    #[must_use]
    pub fn leg_length(&self, side: crate::Side) -> f64 {
        match side {
            crate::Side::Left => self.leg_length_left,
            crate::Side::Right => self.leg_length_right,
        }
    }

    /// Checks every field; the error names the first bad one.
    ///
    /// # Errors
    /// [`SettingsError::NotPositive`] / [`SettingsError::OutOfRange`] with the field name.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive(self.mass, "subject.mass")?;
        positive(self.height, "subject.height")?;
        positive(self.leg_length_left, "subject.leg_length_left")?;
        positive(self.leg_length_right, "subject.leg_length_right")?;
        positive(self.heel_to_cop, "subject.heel_to_cop")?;
        non_negative(self.cop_to_toe, "subject.cop_to_toe")?;
        positive(self.foot_width, "subject.foot_width")?;
        if !(1.0..=500.0).contains(&self.mass) {
            return Err(SettingsError::OutOfRange("subject.mass"));
        }
        if !(0.3..=3.0).contains(&self.height) {
            return Err(SettingsError::OutOfRange("subject.height"));
        }
        for (l, name) in [
            (self.leg_length_left, "subject.leg_length_left"),
            (self.leg_length_right, "subject.leg_length_right"),
        ] {
            if l > self.height {
                return Err(SettingsError::OutOfRange(name));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_eq8() {
        let s = Subject::from_height(60.0, 1.60);
        // 0.57 × 1.60 = 0.912 m, by hand.
        assert!((s.leg_length_left - 0.912).abs() < 1e-12);
        assert_eq!(s.heel_to_cop, 0.10);
        assert!(s.validate().is_ok());
    }

    #[test]
    fn record_fills_gaps_and_reports_them() {
        let (s, used) = Subject::from_record(&SubjectRecord {
            mass: Some(55.3),
            height: None,
            leg_length_left: Some(0.90),
            leg_length_right: Some(0.90),
            foot_length: None,
        });
        assert!(used.height && !used.mass && !used.leg_length);
        // 0.90 / 0.53 = 1.6981 m; × 0.57 = 0.9679 m.
        assert!((s.height - 1.698_113).abs() < 1e-5);
        assert!((s.leg_length_left - 0.967_925).abs() < 1e-5);
        let (d, used) = Subject::from_record(&SubjectRecord {
            mass: Some(f64::NAN),
            ..SubjectRecord::default()
        });
        assert!(used.mass && used.height);
        assert_eq!(d, Subject::default());
    }

    #[test]
    fn validate_names_the_field() {
        let s = Subject {
            mass: f64::NAN,
            ..Subject::default()
        };
        assert_eq!(
            s.validate(),
            Err(SettingsError::NotPositive("subject.mass"))
        );
        let s = Subject {
            leg_length_right: 5.0,
            ..Subject::default()
        };
        assert_eq!(
            s.validate(),
            Err(SettingsError::OutOfRange("subject.leg_length_right"))
        );
    }
}

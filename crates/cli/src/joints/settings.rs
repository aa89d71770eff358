//! Settings of the JointState front end: which log names are poise's joints, the
//! body geometry, the CoM model and the contact thresholds (the `[joints]` table of a
//! `--subject` file).

use std::collections::BTreeMap;
use std::fmt;

use poise_ik::Segments;
use serde::{Deserialize, Serialize};

use super::names::JOINT_NAMES;

/// Where a poise joint's angle is in the log: a JointState name, or a name with the
/// sign and zero offset that turn the log's convention into poise-ik's
/// (`angle = sign · log_value + offset`, rad).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum JointSource {
    /// The log's name for the joint; same sign and zero as poise-ik.
    Name(String),
    /// A name with a sign and an offset.
    Mapped {
        /// The log's name for the joint.
        name: String,
        /// +1 or −1 (any finite non-zero factor is accepted): the log's positive direction
        /// in poise-ik's convention.
        #[serde(default = "one")]
        sign: f64,
        /// Added after the sign, rad: poise-ik's angle at the log's zero.
        #[serde(default)]
        offset: f64,
    },
}

fn one() -> f64 {
    1.0
}

impl JointSource {
    /// The log's name.
    #[must_use]
    pub fn name(&self) -> &str {
        match self {
            Self::Name(n) | Self::Mapped { name: n, .. } => n,
        }
    }

    /// (sign, offset).
    #[must_use]
    pub fn transform(&self) -> (f64, f64) {
        match self {
            Self::Name(_) => (1.0, 0.0),
            Self::Mapped { sign, offset, .. } => (*sign, *offset),
        }
    }
}

/// What the CoM of a JointState sample is.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ComModel {
    /// Mass-weighted whole-body CoM from Winter's segment-mass table
    /// (`poise_ik::whole_body_com`, the subject's height and mass). Default.
    #[default]
    WholeBody,
    /// The CoG frame of thesis §8.3 (the pelvis origin), for robots whose masses are not
    /// anthropometric.
    Cog,
}

/// Settings of the JointState path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointSettings {
    /// poise joint name (see [`JOINT_NAMES`]) → its source in the log. Joints not listed
    /// are looked up under poise's own name. Default: empty.
    pub names: BTreeMap<String, JointSource>,
    /// Segment lengths l1…l8 and heel, m. Default: `None`, i.e.
    /// `poise_ik::Segments::from_height` of the subject's height.
    pub segments: Option<Segments>,
    /// The CoM model. Default: whole body.
    pub com: ComModel,
    /// A foot is in contact when its lowest sole point (heel, 1st or 5th metatarsal head)
    /// is at most this high above the support foot's, m. Default 0.01.
    pub contact_height: f64,
    /// Support passes to the other foot when, with the support foot kept fixed, the other
    /// foot's lowest sole point would be lower than the support foot's by more than this,
    /// m. Default 0.001. Smaller follows exact (generated) joints more closely at the
    /// switch; larger avoids switching back and forth on noisy encoders in double support.
    pub switch_hysteresis: f64,
    /// A foot in contact with its sole pitched by more than this is on its heel (toes
    /// up) or its toe (toes down), rad. Default 0.1.
    pub heel_toe_pitch: f64,
}

impl Default for JointSettings {
    fn default() -> Self {
        Self {
            names: BTreeMap::new(),
            segments: None,
            com: ComModel::WholeBody,
            contact_height: 0.01,
            switch_hysteresis: 0.001,
            heel_toe_pitch: 0.1,
        }
    }
}

/// Why [`JointSettings`] cannot be used; names the field.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum JointSettingsError {
    /// `names` has a key that is not one of poise's joints.
    UnknownJoint(String),
    /// A mapping's sign or offset is not usable.
    BadTransform(String),
    /// A number is not finite or is negative.
    BadValue(&'static str),
    /// A segment length is invalid (poise-ik's message).
    Segments(String),
}

impl fmt::Display for JointSettingsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::UnknownJoint(n) => write!(
                f,
                "joints.names: `{n}` is not a poise joint; joints are {}",
                JOINT_NAMES.join(", ")
            ),
            Self::BadTransform(n) => write!(
                f,
                "joints.names.{n}: sign must be finite and non-zero, offset finite"
            ),
            Self::BadValue(n) => write!(f, "joints.{n} must be finite and ≥ 0"),
            Self::Segments(e) => write!(f, "joints.segments: {e}"),
        }
    }
}

impl std::error::Error for JointSettingsError {}

impl JointSettings {
    /// Checks every field, naming the first bad one.
    ///
    /// # Errors
    /// A [`JointSettingsError`].
    pub fn validate(&self) -> Result<(), JointSettingsError> {
        for (joint, source) in &self.names {
            if !JOINT_NAMES.contains(&joint.as_str()) {
                return Err(JointSettingsError::UnknownJoint(joint.clone()));
            }
            let (sign, offset) = source.transform();
            if !(sign.is_finite() && sign != 0.0 && offset.is_finite()) {
                return Err(JointSettingsError::BadTransform(joint.clone()));
            }
        }
        for (v, name) in [
            (self.contact_height, "contact_height"),
            (self.switch_hysteresis, "switch_hysteresis"),
            (self.heel_toe_pitch, "heel_toe_pitch"),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(JointSettingsError::BadValue(name));
            }
        }
        if let Some(s) = &self.segments {
            s.validate()
                .map_err(|e| JointSettingsError::Segments(e.to_string()))?;
        }
        Ok(())
    }
}

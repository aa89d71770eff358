//! The stateful JointState front end: decode, map names, place the floating-support
//! model in the world, re-base it when the support changes, and build the Assessor's
//! sample.

use std::fmt;

use nalgebra::{Matrix3, Vector3};
use poise::{Contact, FootSample, Sample};
use poise_ik::floating::{stance_index, swing_index};
use poise_ik::{FloatingState, JointVector, Pose, Side, Support, SupportPoint};

use super::fk::{BodyFk, BodyModel, FootFk};
use super::names::{JOINT_NAMES, NameMap, biped_joints};
use super::settings::JointSettings;
use crate::cdr::{self, CdrError};

/// Why a JointState message gave no sample (each becomes an invalid-input verdict whose
/// note is this message).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum JointError {
    /// The bytes are not a `sensor_msgs/msg/JointState`.
    Undecodable(CdrError),
    /// A joint is not in `name[]` (poise's name, the log name looked for).
    Missing(&'static str, String),
    /// A joint is named but `position[]` is shorter than `name[]`.
    NoPosition(&'static str),
    /// A joint's angle is NaN or infinite (poise's name, the value).
    NotFinite(&'static str, f64),
    /// The body model is unusable (settings or subject); the message says why.
    Setup(String),
}

impl fmt::Display for JointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Undecodable(e) => write!(f, "undecodable JointState: {e}"),
            Self::Missing(j, name) if j == name => write!(f, "joint `{j}` missing from name[]"),
            Self::Missing(j, name) => {
                write!(f, "joint `{j}` (log name `{name}`) missing from name[]")
            }
            Self::NoPosition(j) => write!(
                f,
                "joint `{j}` has no position (position[] shorter than name[])"
            ),
            Self::NotFinite(j, v) => write!(f, "joint `{j}` angle is {v}"),
            Self::Setup(e) => write!(f, "joint model: {e}"),
        }
    }
}

impl std::error::Error for JointError {}

/// JointState → [`Sample`] through poise-ik forward kinematics (see the module docs of
/// [`crate::joints`] for the world frame and the support rule).
#[derive(Clone, Debug)]
pub struct JointInput {
    model: Result<BodyModel, String>,
    settings: JointSettings,
    names: NameMap,
    /// The previous configuration: its support model, anchor and support rotations are
    /// kept (the support foot is the base, fixed in the world).
    state: Option<FloatingState>,
    /// The last configuration in which the other foot was not below the support foot.
    grounded: Option<FloatingState>,
}

impl JointInput {
    /// A front end for `subject`; an unusable model makes every sample a
    /// [`JointError::Setup`].
    #[must_use]
    pub fn new(settings: &JointSettings, subject: &poise::Subject) -> Self {
        Self {
            model: BodyModel::new(settings, subject),
            settings: settings.clone(),
            names: NameMap::new(settings),
            state: None,
            grounded: None,
        }
    }

    /// The body model, if usable.
    #[must_use]
    pub fn model(&self) -> Option<&BodyModel> {
        self.model.as_ref().ok()
    }

    /// The configuration of the last sample.
    #[must_use]
    pub fn state(&self) -> Option<&FloatingState> {
        self.state.as_ref()
    }

    /// Decodes one CDR `sensor_msgs/msg/JointState` logged at `log_ns` and builds the
    /// sample (time: the header stamp, or the log time when the stamp is zero).
    ///
    /// # Errors
    /// A [`JointError`] naming what is missing or bad.
    pub fn sample(&mut self, data: &[u8], log_ns: u64) -> Result<(Sample, BodyFk), JointError> {
        let mut msg = cdr::JointState::default();
        cdr::decode_joint_state(data, &mut msg).map_err(JointError::Undecodable)?;
        let stamp = if msg.stamp_ns > 0 {
            msg.stamp_ns
        } else {
            log_ns
        };
        let (q, qd) = self.angles(&msg)?;
        self.from_angles(stamp as f64 * 1e-9, &q, qd.as_ref())
    }

    /// The twelve angles (and rates, when every one is given and finite), poise-ik's
    /// convention, [`JOINT_NAMES`] order.
    fn angles(
        &mut self,
        msg: &cdr::JointState<'_>,
    ) -> Result<([f64; 12], Option<[f64; 12]>), JointError> {
        let idx = *self.names.resolve(&msg.name);
        let mut q = [0.0; 12];
        let mut qd = [0.0; 12];
        let mut rates = msg.velocity.len() == msg.name.len();
        for (k, (slot, i)) in q.iter_mut().zip(idx).enumerate() {
            let joint = JOINT_NAMES.get(k).copied().unwrap_or("?");
            let i =
                i.ok_or_else(|| JointError::Missing(joint, self.names.log_name(k).to_owned()))?;
            let raw = *msg.position.get(i).ok_or(JointError::NoPosition(joint))?;
            let v = self.names.convert(k, raw);
            if !v.is_finite() {
                return Err(JointError::NotFinite(joint, raw));
            }
            *slot = v;
            match (msg.velocity.get(i), qd.get_mut(k)) {
                (Some(r), Some(out)) if r.is_finite() => *out = self.names.convert_rate(k, *r),
                _ => rates = false,
            }
        }
        Ok((q, rates.then_some(qd)))
    }

    /// The sample from angles (rad) and optional rates (rad/s) in [`JOINT_NAMES`] order.
    ///
    /// # Errors
    /// [`JointError::Setup`] or [`JointError::NotFinite`].
    pub fn from_angles(
        &mut self,
        t: f64,
        q: &[f64; 12],
        qd: Option<&[f64; 12]>,
    ) -> Result<(Sample, BodyFk), JointError> {
        let model = *self
            .model
            .as_ref()
            .map_err(|e| JointError::Setup(e.clone()))?;
        if let Some(k) = q.iter().position(|v| !v.is_finite()) {
            return Err(JointError::NotFinite(
                JOINT_NAMES.get(k).copied().unwrap_or("?"),
                q[k.min(11)],
            ));
        }
        let joints = biped_joints(q);
        let h = self.settings.switch_hysteresis;
        let (mut state, mut fk) = match self.state {
            None => {
                let s = first_state(&model, &joints, h)?;
                (s, model.evaluate(&s, None))
            }
            Some(prev) => {
                let s = with_legs(&prev, &joints);
                (s, model.evaluate(&s, None))
            }
        };
        let (st, sw) = side_indices(state.support.side);
        let sinking = fk.feet[sw].lowest < fk.feet[st].lowest;
        if fk.feet[sw].lowest < fk.feet[st].lowest - h {
            // Keeping this base would push the other foot into the ground: that foot is
            // the one standing. It stood still since the last sample at which it was not
            // below the base; re-base there (§8.3: the new support foot's world pose is its
            // FK pose at the switch) and apply this sample's angles.
            let new = Support {
                side: state.support.side.other(),
                point: SupportPoint::Heel,
            };
            let from = self.grounded.or(self.state).unwrap_or(state);
            state = with_legs(&from.rebase(&model.biped, new), &joints);
            fk = model.evaluate(&state, None);
            self.grounded = None;
        } else if !sinking {
            self.grounded = Some(state);
        }
        if let Some(rates) = qd {
            let td = theta_rates(state.support.side, rates);
            fk.com_velocity = model.evaluate(&state, Some(&td)).com_velocity;
        }
        self.state = Some(state);
        let ground = fk.feet[side_indices(state.support.side).0].lowest;
        let feet = [Side::Left, Side::Right].map(|side| {
            let f = &fk.feet[side_indices(side).0];
            let supporting = side == state.support.side;
            self.foot_sample(f, supporting, ground)
        });
        Ok((Sample::new(t, fk.com, fk.com_velocity, feet), fk))
    }

    /// The Assessor's foot; `ground` is the support foot's lowest point (the ground level
    /// the contact height is measured from), m.
    fn foot_sample(&self, f: &FootFk, supporting: bool, ground: f64) -> FootSample {
        let s = &self.settings;
        let contact = if supporting || f.lowest - ground <= s.contact_height {
            if f.pitch > s.heel_toe_pitch {
                Contact::Heel
            } else if f.pitch < -s.heel_toe_pitch {
                Contact::Toe
            } else {
                Contact::On
            }
        } else {
            Contact::Off
        };
        FootSample {
            cop: f.cop,
            heel: Some(f.heel),
            mt1: Some(f.mt1),
            mt5: Some(f.mt5),
            toe: Some(f.toe),
            pitch: f.pitch,
            contact,
        }
    }
}

/// (index of `side`, index of the other side) in two-foot arrays.
fn side_indices(side: Side) -> (usize, usize) {
    match side {
        Side::Left => (0, 1),
        Side::Right => (1, 0),
    }
}

/// θ̇ (θ order) from the twelve rates: support rotations 0 (the base is fixed).
fn theta_rates(stance: Side, rates: &[f64; 12]) -> JointVector {
    let (st, sw) = side_indices(stance);
    let mut td = JointVector::zeros();
    for k in 0..6 {
        td[stance_index(k)] = rates[6 * st + k];
        td[swing_index(k)] = rates[6 * sw + k];
    }
    td
}

/// `prev`'s support, anchor and support rotations with new leg angles.
fn with_legs(prev: &FloatingState, joints: &poise_ik::BipedJoints) -> FloatingState {
    let mut s = *prev;
    let (st, sw) = (
        joints.leg(prev.support.side).to_array(),
        joints.leg(prev.support.side.other()).to_array(),
    );
    for k in 0..6 {
        s.theta[stance_index(k)] = st[k];
        s.theta[swing_index(k)] = sw[k];
    }
    s
}

/// The first configuration: the support foot stands flat, facing +x, its sole centre at
/// the world origin. Left is tried first; the right foot supports instead when, with the
/// left flat, the right would be below the left by more than the hysteresis.
fn first_state(
    model: &BodyModel,
    joints: &poise_ik::BipedJoints,
    hysteresis: f64,
) -> Result<FloatingState, JointError> {
    let place = |side: Side| {
        let support = Support {
            side,
            point: SupportPoint::Heel,
        };
        let meta_in_pelvis = model.biped.meta_in_pelvis(side, joints.leg(side));
        let meta = Pose {
            rotation: Matrix3::identity(),
            translation: Vector3::new(-model.sole_centre(), 0.0, 0.0),
        };
        let pelvis = meta.compose(&meta_in_pelvis.inverse());
        FloatingState::from_joints(&model.biped, support, &pelvis, joints)
            .map_err(|e| JointError::Setup(e.to_string()))
    };
    let left = place(Side::Left)?;
    let fk = model.evaluate(&left, None);
    if fk.feet[1].lowest < fk.feet[0].lowest - hysteresis {
        place(Side::Right)
    } else {
        Ok(left)
    }
}

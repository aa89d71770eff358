//! poise's joint names and their lookup in a JointState's `name[]`.

use poise_ik::{BipedJoints, LegJoints};

use super::settings::JointSettings;

/// The twelve joints the floating-support model needs, in the names of poise-ik's URDF
/// export (`poise_ik::write_urdf`): per side hip yaw, roll, pitch, knee, ankle pitch,
/// roll (chain order from the pelvis). Signs as in `poise_ik::LegJoints`. A toe joint
/// (`left_toe`, `right_toe`) may be present and is ignored: the floating-support model
/// keeps the foot rigid.
pub const JOINT_NAMES: [&str; 12] = [
    "left_hip_yaw",
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "left_ankle_roll",
    "right_hip_yaw",
    "right_hip_roll",
    "right_hip_pitch",
    "right_knee",
    "right_ankle_pitch",
    "right_ankle_roll",
];

/// The names written by `poise generate` (the twelve of [`JOINT_NAMES`] and both toes, as
/// in the URDF).
pub const URDF_JOINT_NAMES: [&str; 14] = [
    "left_hip_yaw",
    "left_hip_roll",
    "left_hip_pitch",
    "left_knee",
    "left_ankle_pitch",
    "left_ankle_roll",
    "left_toe",
    "right_hip_yaw",
    "right_hip_roll",
    "right_hip_pitch",
    "right_knee",
    "right_ankle_pitch",
    "right_ankle_roll",
    "right_toe",
];

/// The 14 URDF joint values of a biped configuration, in [`URDF_JOINT_NAMES`] order.
#[must_use]
pub fn urdf_values(j: &BipedJoints) -> [f64; 14] {
    let (l, r) = (j.left.to_array(), j.right.to_array());
    let mut out = [0.0; 14];
    out[..7].copy_from_slice(&l);
    out[7..].copy_from_slice(&r);
    out
}

/// The biped joints from the twelve values of [`JOINT_NAMES`] order (toes 0).
#[must_use]
pub fn biped_joints(q: &[f64; 12]) -> BipedJoints {
    let leg = |a: &[f64]| {
        let mut v = [0.0; 7];
        v[..6].copy_from_slice(a);
        LegJoints::from_array(v)
    };
    BipedJoints {
        left: leg(&q[..6]),
        right: leg(&q[6..]),
    }
}

/// The twelve lookups: log name, sign and offset of each of [`JOINT_NAMES`].
#[derive(Clone, Debug)]
pub struct NameMap {
    sources: [(String, f64, f64); 12],
    /// The `name[]` the indices were resolved for (a log keeps one order: reused).
    cached_names: Vec<String>,
    indices: [Option<usize>; 12],
}

impl NameMap {
    /// From the settings (unlisted joints under their own name).
    #[must_use]
    pub fn new(settings: &JointSettings) -> Self {
        let sources = JOINT_NAMES.map(|j| match settings.names.get(j) {
            Some(s) => {
                let (sign, offset) = s.transform();
                (s.name().to_owned(), sign, offset)
            }
            None => (j.to_owned(), 1.0, 0.0),
        });
        Self {
            sources,
            cached_names: Vec::new(),
            indices: [None; 12],
        }
    }

    /// The log name of joint `k`.
    #[must_use]
    pub fn log_name(&self, k: usize) -> &str {
        self.sources.get(k).map_or("", |s| s.0.as_str())
    }

    /// Index into the message arrays of each joint (None: not in `names`).
    pub fn resolve(&mut self, names: &[&str]) -> &[Option<usize>; 12] {
        let same = names.len() == self.cached_names.len()
            && names.iter().zip(&self.cached_names).all(|(a, b)| *a == b);
        if !same {
            self.cached_names = names.iter().map(|s| (*s).to_owned()).collect();
            for (slot, (name, _, _)) in self.indices.iter_mut().zip(&self.sources) {
                *slot = names.iter().position(|n| n == name);
            }
        }
        &self.indices
    }

    /// poise-ik's angle of joint `k` from the log's value.
    #[must_use]
    pub fn convert(&self, k: usize, log_value: f64) -> f64 {
        self.sources
            .get(k)
            .map_or(f64::NAN, |(_, sign, offset)| sign * log_value + offset)
    }

    /// poise-ik's rate of joint `k` from the log's rate (the offset drops out).
    #[must_use]
    pub fn convert_rate(&self, k: usize, log_rate: f64) -> f64 {
        self.sources
            .get(k)
            .map_or(f64::NAN, |(_, sign, _)| sign * log_rate)
    }
}

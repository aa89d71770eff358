//! What each input channel carries, and decoding its messages.

use std::borrow::Cow;

use serde::Deserialize;

use crate::cdr;
use crate::schema::{self, BodyState, ForceSample, GaitEventMsg, Time};

/// The role of an input channel.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ChannelKind {
    /// `poise.MarkerFrame`, JSON.
    MarkerFrameJson,
    /// `poise.BodyState`, JSON.
    BodyStateJson,
    /// `poise/msg/BodyState`, CDR.
    BodyStateCdr,
    /// `sensor_msgs/msg/JointState`, CDR: joint angles through poise-ik forward kinematics
    /// ([`crate::joints`]).
    JointState,
    /// `geometry_msgs/msg/PointStamped`, CDR: one marker, labelled by the topic's last part.
    PointStamped(String),
    /// `poise.ForcePlate`, JSON.
    ForcePlate,
    /// `poise.GaitEvent`, JSON (events marked in the recording).
    GaitEvent,
    /// `poise.Subject`, JSON.
    Subject,
    /// Known, not an input (verdicts, scenes, tables).
    Passive,
    /// Not readable by poise: the reason names the schema and encoding.
    Unsupported(String),
}

impl ChannelKind {
    /// Whether messages of this kind are samples (each gets a verdict).
    #[must_use]
    pub fn is_sample(&self) -> bool {
        matches!(
            self,
            Self::MarkerFrameJson
                | Self::BodyStateJson
                | Self::BodyStateCdr
                | Self::JointState
                | Self::PointStamped(_)
        )
    }
}

impl ChannelKind {
    /// The kind with its label or reason left empty: what the per-message dispatch needs,
    /// without copying text (no allocation).
    #[must_use]
    pub fn without_text(&self) -> Self {
        match self {
            Self::PointStamped(_) => Self::PointStamped(String::new()),
            Self::Unsupported(_) => Self::Unsupported(String::new()),
            k => k.clone(),
        }
    }
}

/// Classifies a channel by its schema name and encoding and its message encoding.
#[must_use]
pub fn classify(
    topic: &str,
    schema_name: &str,
    schema_encoding: &str,
    message_encoding: &str,
) -> ChannelKind {
    let json = message_encoding == "json";
    let cdr = message_encoding == "cdr";
    let wrong = |want: &str| {
        ChannelKind::Unsupported(format!(
            "schema `{schema_name}` must be {want}-encoded, this channel is `{message_encoding}` (schema encoding `{schema_encoding}`)"
        ))
    };
    match schema_name {
        schema::MARKER_FRAME if json => ChannelKind::MarkerFrameJson,
        schema::BODY_STATE if json => ChannelKind::BodyStateJson,
        schema::FORCE_SAMPLE if json => ChannelKind::ForcePlate,
        schema::GAIT_EVENT if json => ChannelKind::GaitEvent,
        schema::SUBJECT if json => ChannelKind::Subject,
        schema::MARKER_FRAME | schema::BODY_STATE | schema::FORCE_SAMPLE | schema::GAIT_EVENT => {
            wrong("json")
        }
        schema::ROS_BODY_STATE if cdr => ChannelKind::BodyStateCdr,
        schema::ROS_POINT_STAMPED if cdr => {
            let label = topic.rsplit('/').find(|s| !s.is_empty()).unwrap_or(topic);
            ChannelKind::PointStamped(label.to_owned())
        }
        schema::ROS_JOINT_STATE if cdr => ChannelKind::JointState,
        schema::ROS_BODY_STATE | schema::ROS_POINT_STAMPED | schema::ROS_JOINT_STATE => {
            wrong("cdr")
        }
        schema::VERDICT
        | schema::SCENE_UPDATE
        | "poise.Table"
        | "poise.WalkSample"
        | "poise.IkSample" => ChannelKind::Passive,
        s if s.starts_with("foxglove.") => ChannelKind::Passive,
        _ => ChannelKind::Unsupported(format!(
            "schema `{schema_name}` (schema encoding `{schema_encoding}`, message encoding `{message_encoding}`) is not one poise reads"
        )),
    }
}

/// A marker frame with borrowed names (decoding allocates one vector, reused).
#[derive(Deserialize, Debug, Default)]
pub struct MarkerFrameRef<'a> {
    /// Frame time.
    pub timestamp: Time,
    /// Markers.
    #[serde(borrow)]
    pub markers: Vec<NamedPointRef<'a>>,
}

/// A named point with a borrowed name.
#[derive(Deserialize, Debug)]
pub struct NamedPointRef<'a> {
    /// Label.
    #[serde(borrow)]
    pub name: Cow<'a, str>,
    /// Position, `None` when missing.
    pub position: Option<schema::Vec3>,
}

/// Decodes a JSON `poise.MarkerFrame`.
///
/// # Errors
/// The JSON error, as text.
pub fn marker_frame(data: &[u8]) -> Result<MarkerFrameRef<'_>, String> {
    serde_json::from_slice(data).map_err(|e| e.to_string())
}

/// Decodes a `poise.BodyState` in either encoding.
///
/// # Errors
/// The decoder's error, as text.
pub fn body_state(kind: &ChannelKind, data: &[u8]) -> Result<BodyState, String> {
    match kind {
        ChannelKind::BodyStateCdr => cdr::decode_body_state(data).map_err(|e| e.to_string()),
        _ => super::body_json::decode_body_state_json(data),
    }
}

/// A vector whose components may be JSON `null` (how serde_json writes NaN).
#[derive(Deserialize)]
struct NullableVec3 {
    x: Option<f64>,
    y: Option<f64>,
    z: Option<f64>,
}

/// `poise.ForcePlate` as read: the moment, which assessment does not use, may be missing
/// or hold nulls (an imported MOT without torque columns has a NaN moment, written as
/// null); force and CoP are read as strictly as before.
#[derive(Deserialize)]
struct ForceWire {
    timestamp: Time,
    plate: u32,
    force: schema::Vec3,
    #[serde(default)]
    moment: Option<NullableVec3>,
    cop: Option<schema::Vec3>,
}

/// Decodes a `poise.ForcePlate`; a missing or null moment (component) is NaN.
///
/// # Errors
/// The JSON error, as text.
pub fn force(data: &[u8]) -> Result<ForceSample, String> {
    let w: ForceWire = serde_json::from_slice(data).map_err(|e| e.to_string())?;
    let m = w.moment.unwrap_or(NullableVec3 {
        x: None,
        y: None,
        z: None,
    });
    let nan = |c: Option<f64>| c.unwrap_or(f64::NAN);
    Ok(ForceSample {
        timestamp: w.timestamp,
        plate: w.plate,
        force: w.force,
        moment: schema::Vec3::new(nan(m.x), nan(m.y), nan(m.z)),
        cop: w.cop,
    })
}

/// Decodes a `poise.GaitEvent`.
///
/// # Errors
/// The JSON error, as text.
pub fn event(data: &[u8]) -> Result<GaitEventMsg, String> {
    serde_json::from_slice(data).map_err(|e| e.to_string())
}

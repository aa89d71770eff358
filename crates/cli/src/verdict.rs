//! The verdict message: the core's [`poise::Verdict`] for one sample, plus the sample's
//! own CoM and foot CoPs (inputs, so a viewer can draw them). Every number is the core's.
//!
//! Two encodings of one message, [`VerdictMsg`]:
//! - **CDR** (default of `poise assess`): `poise/msg/Verdict`, a ROS 2 message with a
//!   `ros2msg` schema ([`VERDICT_ROS2MSG`]) that Foxglove and the Python `mcap-ros2-support`
//!   reader decode; about 400 bytes, not-computed values are NaN.
//! - **JSON**: `poise.Verdict` with a JSON Schema ([`VERDICT_SCHEMA`]); about 1 KB,
//!   not-computed values are `null`. Written by a hand-made writer ([`write_json`]) that
//!   produces exactly serde_json's bytes without its per-field machinery.
//!
//! [`decode`] reads either back into a [`VerdictMsg`].

mod cdr;
pub(crate) mod json;

pub use cdr::{VERDICT_ROS2MSG, append_verdict_cdr, decode_cdr, encode_cdr, encode_verdict_cdr};
pub use json::write_json;

use std::borrow::Cow;
use std::fmt::Write as _;

use poise::{Input, Reason, Sample, SupportPhase, Verdict, VerdictClass};
use serde::{Deserialize, Serialize};

use crate::schema::Time;

/// Snake-case name of a class, as written in JSON and CSV.
#[must_use]
pub fn class_name(c: VerdictClass) -> &'static str {
    match c {
        VerdictClass::Stable => "stable",
        VerdictClass::Marginal => "marginal",
        VerdictClass::StepRequired => "step_required",
        VerdictClass::Unrecoverable => "unrecoverable",
        VerdictClass::InvalidInput => "invalid_input",
    }
}

/// Every class, in the order of the summary table.
pub const CLASSES: [VerdictClass; 5] = [
    VerdictClass::Stable,
    VerdictClass::Marginal,
    VerdictClass::StepRequired,
    VerdictClass::Unrecoverable,
    VerdictClass::InvalidInput,
];

/// Snake-case name of a support phase.
#[must_use]
pub fn phase_name(p: SupportPhase) -> &'static str {
    match p {
        SupportPhase::Unknown => "unknown",
        SupportPhase::Double => "double",
        SupportPhase::LeftSingle => "left_single",
        SupportPhase::RightSingle => "right_single",
        SupportPhase::Flight => "flight",
    }
}

fn input_name(i: Input) -> &'static str {
    match i {
        Input::Time => "time",
        Input::ComPosition => "com_position",
        Input::ComVelocity => "com_velocity",
        Input::ComAcceleration => "com_acceleration",
        Input::LeftCop => "left_cop",
        Input::RightCop => "right_cop",
        Input::MeasuredCop => "measured_cop",
        Input::FootPoint => "foot_point",
        #[allow(unreachable_patterns)]
        _ => "input",
    }
}

/// Snake-case reason, with its detail (`missing_marker:left heel`: the role's name,
/// `not_finite:com_position`).
#[must_use]
pub fn reason_text(r: Reason) -> Cow<'static, str> {
    match r {
        Reason::XcomInside => Cow::Borrowed("xcom_inside"),
        Reason::XcomNearBorder => Cow::Borrowed("xcom_near_border"),
        Reason::ZmpOutsidePolygon => Cow::Borrowed("zmp_outside_polygon"),
        Reason::StepUnderWayCovers => Cow::Borrowed("step_under_way_covers"),
        Reason::StepNeeded => Cow::Borrowed("step_needed"),
        Reason::StepTooLong => Cow::Borrowed("step_too_long"),
        Reason::NoSingleStep => Cow::Borrowed("no_single_step"),
        Reason::MissingMarker(role) => Cow::Owned(format!("missing_marker:{}", role.name())),
        Reason::NotFinite(i) => Cow::Owned(format!("not_finite:{}", input_name(i))),
        Reason::TimeNotIncreasing => Cow::Borrowed("time_not_increasing"),
        Reason::FeetTogether => Cow::Borrowed("feet_together"),
        Reason::NoVelocity => Cow::Borrowed("no_velocity"),
        Reason::OutOfRange(i) => Cow::Owned(format!("out_of_range:{}", input_name(i))),
        #[allow(unreachable_patterns)]
        _ => Cow::Borrowed("other"),
    }
}

/// Writes the reason into `out` (cleared first), without allocating once `out` has grown:
/// the same text as [`reason_text`].
pub fn write_reason(r: Reason, out: &mut String) {
    out.clear();
    match r {
        Reason::MissingMarker(role) => {
            let _ = write!(out, "missing_marker:{}", role.name());
        }
        Reason::NotFinite(i) => {
            let _ = write!(out, "not_finite:{}", input_name(i));
        }
        Reason::OutOfRange(i) => {
            let _ = write!(out, "out_of_range:{}", input_name(i));
        }
        other => out.push_str(&reason_text(other)),
    }
}

/// The legend of a verdict's `substitutions` bit set: (bit value, what stood in for what),
/// one entry per [`poise::Substitutions`] constant, in bit order. Names use Plug-in
/// Gait-style tags for the roles (SACR sacrum, L/R PSI posterior iliac spines, MT1/MT2/MT5
/// metatarsal heads, TOE forefoot point), whatever the labels of the log; they hold no
/// comma, so a CSV cell of them joined by `;` needs no quoting.
pub const SUBSTITUTION_NAMES: [(u32, &str); 11] = [
    (poise::Substitutions::SACRUM_FOR_PSIS, "SACR for LPSI/RPSI"),
    (poise::Substitutions::LEFT_MT2_FOR_MT1, "LMT2 for LMT1"),
    (poise::Substitutions::LEFT_MT2_FOR_MT5, "LMT2 for LMT5"),
    (poise::Substitutions::LEFT_TOE_FOR_MT2, "LTOE for LMT2"),
    (poise::Substitutions::LEFT_MT2_FOR_TOE, "LMT2 for LTOE"),
    (
        poise::Substitutions::LEFT_MT_MID_FOR_TOE,
        "LMT1/LMT5 midpoint for LTOE",
    ),
    (poise::Substitutions::RIGHT_MT2_FOR_MT1, "RMT2 for RMT1"),
    (poise::Substitutions::RIGHT_MT2_FOR_MT5, "RMT2 for RMT5"),
    (poise::Substitutions::RIGHT_TOE_FOR_MT2, "RTOE for RMT2"),
    (poise::Substitutions::RIGHT_MT2_FOR_TOE, "RMT2 for RTOE"),
    (
        poise::Substitutions::RIGHT_MT_MID_FOR_TOE,
        "RMT1/RMT5 midpoint for RTOE",
    ),
];

/// Writes the names ([`SUBSTITUTION_NAMES`]) of the substitutions in `bits`, separated by
/// `;`, in bit order; nothing when `bits` is 0. A bit without a name (a newer core) is
/// written as `bit<n>` rather than dropped: a substitution is never silent. Allocates
/// nothing.
///
/// # Errors
/// The writer's error.
pub fn write_substitutions(bits: u32, w: &mut impl std::io::Write) -> std::io::Result<()> {
    let mut first = true;
    for n in 0..u32::BITS {
        let bit = 1_u32 << n;
        if bits & bit == 0 {
            continue;
        }
        if !first {
            w.write_all(b";")?;
        }
        first = false;
        match SUBSTITUTION_NAMES.iter().find(|(b, _)| *b == bit) {
            Some((_, name)) => w.write_all(name.as_bytes())?,
            None => write!(w, "bit{n}")?,
        }
    }
    Ok(())
}

/// The name of one substitution bit (`bit` a single set bit), `bit<n>` when unnamed.
#[must_use]
pub fn substitution_name(bit: u32) -> Cow<'static, str> {
    SUBSTITUTION_NAMES
        .iter()
        .find(|(b, _)| *b == bit)
        .map_or_else(
            || Cow::Owned(format!("bit{}", bit.trailing_zeros())),
            |(_, name)| Cow::Borrowed(*name),
        )
}

/// Schema name of the CDR verdict (ROS 2 `poise/msg/Verdict`).
pub const VERDICT_CDR: &str = "poise/msg/Verdict";

/// How verdicts are encoded in the output MCAP.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum VerdictEncoding {
    /// ROS 2 CDR, `poise/msg/Verdict` (compact binary; Foxglove and `mcap-ros2-support`
    /// decode it).
    #[default]
    Cdr,
    /// JSON, `poise.Verdict` (readable with any JSON parser).
    Json,
}

impl VerdictEncoding {
    /// The MCAP (schema name, schema encoding, schema text, message encoding).
    #[must_use]
    pub fn channel(self) -> (&'static str, &'static str, &'static str, &'static str) {
        match self {
            Self::Cdr => (VERDICT_CDR, "ros2msg", VERDICT_ROS2MSG, "cdr"),
            Self::Json => (crate::schema::VERDICT, "jsonschema", VERDICT_SCHEMA, "json"),
        }
    }
}

/// Why a verdict message could not be decoded.
#[derive(Debug)]
#[non_exhaustive]
pub enum DecodeError {
    /// A CDR verdict did not decode.
    Cdr(crate::cdr::CdrError),
    /// A JSON verdict did not decode.
    Json(serde_json::Error),
    /// The message encoding is neither `cdr` nor `json`.
    Encoding,
}

impl std::fmt::Display for DecodeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Cdr(e) => write!(f, "CDR verdict: {e}"),
            Self::Json(e) => write!(f, "JSON verdict: {e}"),
            Self::Encoding => f.write_str("verdicts are `cdr` or `json` encoded"),
        }
    }
}

impl std::error::Error for DecodeError {}

/// Whether a channel of this schema name carries verdicts (either encoding).
#[must_use]
pub fn is_verdict_schema(schema_name: &str) -> bool {
    schema_name == VERDICT_CDR || schema_name == crate::schema::VERDICT
}

/// Decodes one verdict message of a channel with `message_encoding` (`cdr` or `json`),
/// borrowing its strings from `data`.
///
/// # Errors
/// A [`DecodeError`] naming the encoding and what is wrong.
pub fn decode<'a>(message_encoding: &str, data: &'a [u8]) -> Result<VerdictMsg<'a>, DecodeError> {
    match message_encoding {
        "cdr" => decode_cdr(data).map_err(DecodeError::Cdr),
        "json" => serde_json::from_slice(data).map_err(DecodeError::Json),
        _ => Err(DecodeError::Encoding),
    }
}

/// The JSON message. Field meanings and units are those of [`poise::Verdict`].
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct VerdictMsg<'a> {
    /// Log time of the input sample.
    pub timestamp: Time,
    /// Topic of the input sample.
    pub source: Cow<'a, str>,
    /// Class (snake case).
    pub class: Cow<'a, str>,
    /// Reason (snake case, with detail after a colon).
    pub reason: Cow<'a, str>,
    /// Support phase.
    pub phase: Cow<'a, str>,
    /// CoM of the sample, m, TS.
    pub com: [Option<f64>; 3],
    /// Left and right extrapolated CoPs of the sample, m, TS (x, y).
    pub feet_cop: [[Option<f64>; 2]; 2],
    /// Saddle point s0, m.
    pub saddle_point: [Option<f64>; 2],
    /// Heading of x_SS, rad.
    pub saddle_heading: Option<f64>,
    /// Distance between the extrapolated CoPs, m.
    pub cop_distance: Option<f64>,
    /// CoM in SS, m.
    pub com_ss: [Option<f64>; 2],
    /// XCoM in TS, m.
    pub xcom: [Option<f64>; 2],
    /// XCoM in SS, m.
    pub xcom_ss: [Option<f64>; 2],
    /// ω0, 1/s.
    pub omega0: Option<f64>,
    /// Potential energy, J.
    pub potential_energy: Option<f64>,
    /// CoM margin to the BoS border, m (+ inside).
    pub com_margin: Option<f64>,
    /// XCoM margin to the BoS border, m (+ inside).
    pub xcom_margin: Option<f64>,
    /// Mediolateral MoS of the left and right foot, m.
    pub mos_ml: [Option<f64>; 2],
    /// Cart-table ZMP, m.
    pub zmp: [Option<f64>; 2],
    /// ZMP margin to the support polygon, m.
    pub zmp_margin: Option<f64>,
    /// Measured CoP, m.
    pub cop: [Option<f64>; 2],
    /// Measured-CoP margin to the support polygon, m.
    pub cop_margin: Option<f64>,
    /// Capture-point margin to the support polygon, m.
    pub capture_margin: Option<f64>,
    /// Required step length, m.
    pub step_length_required: Option<f64>,
    /// Required landing point, m.
    pub step_target: [Option<f64>; 2],
    /// Planned landing of the swing foot (eq. 7), m.
    pub swing_landing: [Option<f64>; 2],
    /// Whether eq. 7 was clamped.
    pub swing_clamped: bool,
    /// XCoM margin the planned landing would make, m.
    pub landing_margin: Option<f64>,
    /// Marker substitutions (bit set, see `poise::Substitutions`; names in
    /// [`SUBSTITUTION_NAMES`]).
    pub substitutions: u32,
}

fn f(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn f2(x: [f64; 2]) -> [Option<f64>; 2] {
    x.map(f)
}

impl<'a> VerdictMsg<'a> {
    /// From the core's verdict and the sample it judged (`None` when there was no usable
    /// sample). `reason_override` replaces the reason (e.g. an undecodable message).
    #[must_use]
    pub fn new(
        log_ns: u64,
        source: &'a str,
        v: &Verdict,
        sample: Option<&Sample>,
        reason_override: Option<&'a str>,
    ) -> Self {
        let com = sample.map_or([None; 3], |s| [f(s.com.x), f(s.com.y), f(s.com.z)]);
        let feet_cop = sample.map_or([[None; 2]; 2], |s| {
            s.feet.map(|ft| [f(ft.cop.x), f(ft.cop.y)])
        });
        Self {
            timestamp: Time::from_nanos(log_ns),
            source: Cow::Borrowed(source),
            class: Cow::Borrowed(class_name(v.class)),
            reason: reason_override.map_or_else(|| reason_text(v.reason), Cow::Borrowed),
            phase: Cow::Borrowed(phase_name(v.phase)),
            com,
            feet_cop,
            saddle_point: f2(v.saddle_point),
            saddle_heading: f(v.saddle_heading),
            cop_distance: f(v.cop_distance),
            com_ss: f2(v.com_ss),
            xcom: f2(v.xcom),
            xcom_ss: f2(v.xcom_ss),
            omega0: f(v.omega0),
            potential_energy: f(v.potential_energy),
            com_margin: f(v.com_margin),
            xcom_margin: f(v.xcom_margin),
            mos_ml: f2(v.mos_ml),
            zmp: f2(v.zmp),
            zmp_margin: f(v.zmp_margin),
            cop: f2(v.cop),
            cop_margin: f(v.cop_margin),
            capture_margin: f(v.capture_margin),
            step_length_required: f(v.step_length_required),
            step_target: f2(v.step_target),
            swing_landing: f2(v.swing_landing),
            swing_clamped: v.swing_clamped,
            landing_margin: f(v.landing_margin),
            substitutions: v.substitutions.0,
        }
    }
}

/// JSON Schema of `poise.Verdict`.
pub const VERDICT_SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.Verdict",
  "description": "The balance verdict of one input sample (poise::Assessor::assess). Task-space frame (x forward, y left, z up), SI units. null: not computed (see class and reason).",
  "type": "object",
  "required": ["timestamp", "source", "class", "reason", "phase"],
  "properties": {
    "timestamp": {"type": "object", "required": ["sec", "nsec"],
      "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}},
      "description": "log time of the input sample"},
    "source": {"type": "string", "description": "topic of the input sample"},
    "class": {"enum": ["stable", "marginal", "step_required", "unrecoverable", "invalid_input"]},
    "reason": {"type": "string", "description": "why, snake case; detail after a colon, e.g. missing_marker:left_heel"},
    "phase": {"enum": ["unknown", "double", "left_single", "right_single", "flight"]},
    "com": {"$ref": "#/$defs/xyz", "description": "CoM of the sample, m"},
    "feet_cop": {"type": "array", "items": {"$ref": "#/$defs/xy"}, "minItems": 2, "maxItems": 2, "description": "left, right extrapolated CoP, m"},
    "saddle_point": {"$ref": "#/$defs/xy", "description": "saddle point s0, m (Tiseo 2018 eq. A.5)"},
    "saddle_heading": {"$ref": "#/$defs/num", "description": "heading of x_SS, rad (eq. 1)"},
    "cop_distance": {"$ref": "#/$defs/num", "description": "distance between the extrapolated CoPs, m"},
    "com_ss": {"$ref": "#/$defs/xy", "description": "CoM in the saddle frame, m"},
    "xcom": {"$ref": "#/$defs/xy", "description": "extrapolated CoM c + v/omega0, m (Hof 2005)"},
    "xcom_ss": {"$ref": "#/$defs/xy", "description": "XCoM in the saddle frame, m"},
    "omega0": {"$ref": "#/$defs/num", "description": "sqrt(g/l), 1/s"},
    "potential_energy": {"$ref": "#/$defs/num", "description": "U = M g h_CoM, J (eq. 2-3)"},
    "com_margin": {"$ref": "#/$defs/num", "description": "CoM to BoS border, m, + inside (eq. 9)"},
    "xcom_margin": {"$ref": "#/$defs/num", "description": "XCoM to BoS border, m, + inside (eq. 9)"},
    "mos_ml": {"$ref": "#/$defs/xy", "description": "mediolateral MoS of the left, right foot, m (Hof 2007)"},
    "zmp": {"$ref": "#/$defs/xy", "description": "cart-table ZMP, m"},
    "zmp_margin": {"$ref": "#/$defs/num", "description": "ZMP to support polygon, m, + inside"},
    "cop": {"$ref": "#/$defs/xy", "description": "measured CoP, m"},
    "cop_margin": {"$ref": "#/$defs/num", "description": "measured CoP to support polygon, m, + inside"},
    "capture_margin": {"$ref": "#/$defs/num", "description": "capture point to support polygon, m, + inside"},
    "step_length_required": {"$ref": "#/$defs/num", "description": "m"},
    "step_target": {"$ref": "#/$defs/xy", "description": "where the step must land, m"},
    "swing_landing": {"$ref": "#/$defs/xy", "description": "planned landing of the swing foot (eq. 7), m"},
    "swing_clamped": {"type": "boolean"},
    "landing_margin": {"$ref": "#/$defs/num", "description": "XCoM margin after the planned landing, m"},
    "substitutions": {"type": "integer", "minimum": 0,
      "description": "marker substitutions behind this sample, bit set (0: none); a set bit is what stood in for what. Legend (value: meaning): 1 SACR for LPSI/RPSI (the sacrum for both posterior iliac spines, eq. B.1 with SACR twice); 2 LMT2 for LMT1; 4 LMT2 for LMT5; 8 LTOE for LMT2 (the toe marker for the 2nd metatarsal head, in the CoP or as its forefoot point); 16 LMT2 for LTOE (forefoot point); 32 LMT1/LMT5 midpoint for LTOE (forefoot point); 64 RMT2 for RMT1; 128 RMT2 for RMT5; 256 RTOE for RMT2; 512 RMT2 for RTOE; 1024 RMT1/RMT5 midpoint for RTOE. The CSV of poise assess writes the same names, ';'-separated, in its substitutions column."}
  },
  "$defs": {
    "num": {"type": ["number", "null"]},
    "xy": {"type": "array", "items": {"type": ["number", "null"]}, "minItems": 2, "maxItems": 2},
    "xyz": {"type": "array", "items": {"type": ["number", "null"]}, "minItems": 3, "maxItems": 3}
  }
}
"##;

#[cfg(test)]
mod tests;

//! JSON Schema texts, written into MCAP schema records (encoding `jsonschema`).

/// Shared definitions, spliced into each schema.
macro_rules! defs {
    () => {
        r##""$defs": {
    "time": {"type": "object", "title": "time", "required": ["sec", "nsec"],
      "properties": {"sec": {"type": "integer", "minimum": 0, "description": "seconds"},
                     "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999, "description": "nanoseconds"}}},
    "vec3": {"type": "object", "required": ["x", "y", "z"],
      "properties": {"x": {"type": "number", "description": "forward, m"},
                     "y": {"type": "number", "description": "left, m"},
                     "z": {"type": "number", "description": "up, m"}}},
    "vec3_or_null": {"oneOf": [{"$ref": "#/$defs/vec3"}, {"type": "null"}]}
  }"##
    };
}

/// `poise.MarkerFrame`.
pub const MARKER_FRAME_SCHEMA: &str = concat!(
    r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.MarkerFrame",
  "description": "Named 3-D markers of one instant, task-space frame (x forward, y left, z up), metres. A missing marker has position null.",
  "type": "object",
  "required": ["timestamp", "markers"],
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "frame_id": {"type": "string"},
    "markers": {"type": "array", "items": {"type": "object", "required": ["name", "position"],
      "properties": {"name": {"type": "string"}, "position": {"$ref": "#/$defs/vec3_or_null"}}}}
  },
  "##,
    defs!(),
    "\n}\n"
);

/// `poise.BodyState`.
pub const BODY_STATE_SCHEMA: &str = concat!(
    r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.BodyState",
  "description": "Centre of mass and feet of one instant, for robots and exoskeletons that know them. Task-space frame, SI units.",
  "type": "object",
  "required": ["timestamp", "com", "left", "right"],
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "frame_id": {"type": "string"},
    "com": {"$ref": "#/$defs/vec3_or_null", "description": "centre of mass, m"},
    "com_velocity": {"$ref": "#/$defs/vec3_or_null", "description": "CoM velocity, m/s; null: differentiate positions"},
    "left": {"$ref": "#/$defs/foot"},
    "right": {"$ref": "#/$defs/foot"}
  },
  "##,
    r##""$defs": {
    "time": {"type": "object", "required": ["sec", "nsec"],
      "properties": {"sec": {"type": "integer", "minimum": 0}, "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}},
    "vec3": {"type": "object", "required": ["x", "y", "z"],
      "properties": {"x": {"type": "number"}, "y": {"type": "number"}, "z": {"type": "number"}}},
    "vec3_or_null": {"oneOf": [{"$ref": "#/$defs/vec3"}, {"type": "null"}]},
    "foot": {"type": "object", "required": ["cop", "contact"],
      "properties": {"cop": {"$ref": "#/$defs/vec3_or_null", "description": "centre of pressure, m"},
                     "contact": {"type": "boolean"}}}
  }
}
"##
);

/// `poise.GaitEvent`.
pub const EVENT_SCHEMA: &str = concat!(
    r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.GaitEvent",
  "description": "A gait event: marked in the recording, or (on /poise/events of poise assess) detected by poise, with the detector that found it.",
  "type": "object",
  "required": ["timestamp", "label", "context"],
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "label": {"type": "string", "description": "e.g. Foot Strike, Foot Off; detected: FootStrike, FootOff, HeelRise"},
    "context": {"type": "string", "description": "Left, Right or empty"},
    "detector": {"enum": ["heel_toe", "zeni", "force"], "description": "detected events only: heel/toe state machine (seed 001 section 8.1), Zeni et al. 2008 coordinate method, or force-plate threshold; each detector reports every step, so count one"}
  },
  "##,
    defs!(),
    "\n}\n"
);

/// `poise.ForcePlate`.
pub const FORCE_SCHEMA: &str = concat!(
    r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.ForcePlate",
  "description": "One force-plate sample: ground reaction force (N) and centre of pressure (m) in the task-space frame; moment (N m) about the plate origin in plate axes, as recorded (null or absent when not recorded, e.g. a MOT without torque columns; poise uses only force and CoP).",
  "type": "object",
  "required": ["timestamp", "plate", "force", "cop"],
  "properties": {
    "timestamp": {"$ref": "#/$defs/time"},
    "plate": {"type": "integer", "minimum": 1},
    "force": {"$ref": "#/$defs/vec3"},
    "moment": {"$ref": "#/$defs/vec3_or_null"},
    "cop": {"$ref": "#/$defs/vec3_or_null"}
  },
  "##,
    defs!(),
    "\n}\n"
);

/// `poise.Subject`: the subject parameters kept from an import (free-form numbers and strings).
pub const SUBJECT_SCHEMA: &str = r##"{
  "$schema": "https://json-schema.org/draft/2020-12/schema",
  "title": "poise.Subject",
  "description": "Subject parameters as recorded (mass kg, height m, leg length m, name), plus every SUBJECT/PROCESSING parameter of the source file as strings.",
  "type": "object",
  "properties": {
    "name": {"type": "string"},
    "mass": {"type": ["number", "null"], "description": "kg"},
    "height": {"type": ["number", "null"], "description": "m"},
    "leg_length": {"type": ["number", "null"], "description": "m"},
    "source": {"type": "string"},
    "parameters": {"type": "object", "additionalProperties": {"type": "string"}}
  }
}
"##;

pub use crate::verdict::VERDICT_SCHEMA;

/// Every schema poise defines, as (name, JSON Schema text).
#[must_use]
pub fn all_schemas() -> [(&'static str, &'static str); 6] {
    [
        (super::MARKER_FRAME, MARKER_FRAME_SCHEMA),
        (super::BODY_STATE, BODY_STATE_SCHEMA),
        (super::VERDICT, VERDICT_SCHEMA),
        (super::GAIT_EVENT, EVENT_SCHEMA),
        (super::FORCE_SAMPLE, FORCE_SCHEMA),
        (super::SUBJECT, SUBJECT_SCHEMA),
    ]
}

//! `poise.Verdict`: the JSON form of the core's verdict.

/// JSON Schema of `poise.Verdict`.
pub const VERDICT_SCHEMA: &str = "{}";

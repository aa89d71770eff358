//! Fuzz entry points (the logic lives here; the targets in `fuzz/` are one line each, and
//! `tests/fuzz_smoke.rs` feeds them seeded random and mutated inputs on stable Rust).
//! Each must return without panicking on any input.

use crate::assess::{Engine, EngineSettings, Outputs, assess_stream};

/// CDR decoders: `PointStamped`, `JointState`, `poise/msg/BodyState`.
pub fn cdr(data: &[u8]) {
    let _ = crate::cdr::decode_point_stamped(data);
    let mut js = crate::cdr::JointState::default();
    let _ = crate::cdr::decode_joint_state(data, &mut js);
    let _ = crate::cdr::decode_body_state(data);
}

/// JSON decoders of the input messages.
pub fn json(data: &[u8]) {
    let _ = crate::assess::decode::marker_frame(data);
    let _ =
        crate::assess::decode::body_state(&crate::assess::decode::ChannelKind::BodyStateJson, data);
    let _ = crate::assess::decode::force(data);
    let _ = crate::assess::decode::event(data);
}

/// The whole `poise assess` pipeline on an arbitrary byte stream as an MCAP file.
pub fn mcap(data: &[u8]) {
    let settings = EngineSettings {
        preset: poise::Preset::Any,
        roles: Vec::new(),
        subject: poise::Subject::from_record(&poise::SubjectRecord::default()).0,
        frontend: poise::FrontEndSettings::default(),
        assessor: poise::AssessorSettings::default(),
        joints: Default::default(),
    };
    let (Ok(engine), Ok(outputs)) = (
        Engine::new(settings),
        Outputs::create(None, None, &crate::assess::OutputSettings::default()),
    ) else {
        return;
    };
    let _ = assess_stream(data, engine, outputs, None, true);
}

/// C3D import (c3dio behind `catch_unwind`, plus poise's own parameter reader).
pub fn c3d(data: &[u8]) {
    let _ = crate::import::c3d_params::find_param(data, "EVENT", "TIMES").map(|p| p.floats());
    let _ = crate::import::c3d_params::find_param(data, "EVENT", "LABELS").map(|p| p.strings());
    let _ = crate::import::parse_c3d(data, "fuzz.c3d");
}

/// TRC and MOT import.
pub fn trc(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    if let Ok(mut rec) = crate::import::parse_trc(&text, "fuzz.trc") {
        let _ = crate::import::parse_mot(&text, "fuzz.mot", &mut rec);
    }
    let mut rec = crate::import::Recording {
        rate: 100.0,
        frames: vec![Vec::new(); 3],
        ..Default::default()
    };
    let _ = crate::import::parse_mot(&text, "fuzz.mot", &mut rec);
}

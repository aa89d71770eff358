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

/// The JointState path: CDR decoding, name mapping and poise-ik forward kinematics with
/// the floating-support state carried between messages; the bytes are also read as twelve
/// angles (any NaN, ∞ or huge value) for the FK.
pub fn joint_state(data: &[u8]) {
    let settings = crate::joints::JointSettings::default();
    let mut input = crate::joints::JointInput::new(&settings, &poise::Subject::default());
    let _ = input.sample(data, 0);
    let _ = input.sample(data, 1);
    let mut q = [0.0; 12];
    for (v, b) in q.iter_mut().zip(data.chunks_exact(8)) {
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        *v = f64::from_le_bytes(a);
    }
    let _ = input.from_angles(0.0, &q, Some(&q));
    let _ = input.from_angles(0.01, &q, None);
}

/// JSON decoders of the input messages.
pub fn json(data: &[u8]) {
    let _ = crate::assess::decode::marker_frame(data);
    let got =
        crate::assess::decode::body_state(&crate::assess::decode::ChannelKind::BodyStateJson, data);
    // The hand-written BodyState decoder must agree with serde_json exactly: the same
    // value (bit for bit) or the same error text.
    let want: Result<crate::schema::BodyState, String> =
        serde_json::from_slice(data).map_err(|e| e.to_string());
    let same = match (&got, &want) {
        (Ok(a), Ok(b)) => format!("{a:?}") == format!("{b:?}") && body_bits(a) == body_bits(b),
        (Err(a), Err(b)) => a == b,
        _ => false,
    };
    assert!(
        same,
        "BodyState JSON decoders disagree: {got:?} vs {want:?}"
    );
    let _ = crate::assess::decode::force(data);
    let _ = crate::assess::decode::event(data);
}

/// The whole `poise assess` pipeline on an arbitrary byte stream as an MCAP file.
pub fn mcap(data: &[u8]) {
    let settings = EngineSettings::default();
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

/// The numbers of a `BodyState` as bits (so that -0.0 and 0.0 differ).
fn body_bits(b: &crate::schema::BodyState) -> Vec<u64> {
    [b.com, b.com_velocity, b.left.cop, b.right.cop]
        .iter()
        .flat_map(|v| {
            v.map_or([u64::MAX; 3], |v| {
                [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
            })
        })
        .collect()
}

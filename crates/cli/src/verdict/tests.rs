//! The two verdict encodings: CDR round trip, JSON byte-identical to serde_json, the
//! `ros2msg` schema naming the JSON fields.

use std::borrow::Cow;

use super::*;
use crate::cdr::CdrWriter;

/// A verdict message with every kind of value: finite, `None`, negative, tiny, huge,
/// integral, and strings that need escaping.
fn sample_msg(reason: &str) -> VerdictMsg<'_> {
    VerdictMsg {
        timestamp: Time {
            sec: 12,
            nsec: 345_000_678,
        },
        source: Cow::Borrowed("/body"),
        class: Cow::Borrowed("step_required"),
        reason: Cow::Borrowed(reason),
        phase: Cow::Borrowed("left_single"),
        com: [Some(0.123_456_789_012_345_67), Some(-0.03), Some(0.95)],
        feet_cop: [[Some(0.3), Some(0.1)], [None, Some(-0.1)]],
        saddle_point: [Some(1e-300), Some(-2.5e17)],
        saddle_heading: Some(std::f64::consts::PI),
        cop_distance: Some(1.0),
        com_ss: [Some(0.0), Some(-0.0)],
        xcom: [Some(1.0 / 3.0), None],
        xcom_ss: [None, None],
        omega0: Some(4.15),
        potential_energy: Some(652.3),
        com_margin: Some(0.021),
        xcom_margin: Some(-0.0074),
        mos_ml: [Some(0.05), Some(0.06)],
        zmp: [None, None],
        zmp_margin: None,
        cop: [Some(0.2), Some(0.0)],
        cop_margin: Some(5e-324),
        capture_margin: Some(-0.2094),
        step_length_required: Some(0.45),
        step_target: [Some(0.6), Some(0.1)],
        swing_landing: [Some(0.55), Some(-0.1)],
        swing_clamped: true,
        landing_margin: Some(0.01),
        substitutions: 0x8000_0001,
    }
}

#[test]
fn cdr_round_trips_every_field() {
    let m = sample_msg("undecodable: \"x\"");
    let mut w = CdrWriter::default();
    encode_cdr(&m, &mut w);
    let back = decode_cdr(w.bytes()).expect("decodes");
    assert_eq!(back, m);
    // Header, two u32, four strings (each ≤ 24 bytes padded), 37 float64, u32, bool.
    assert!(w.bytes().len() < 420, "{} bytes", w.bytes().len());
    assert_eq!(decode("cdr", w.bytes()).expect("via decode"), m);
}

#[test]
fn cdr_decoding_rejects_a_cut_message_naming_the_field() {
    let m = sample_msg("xcom_inside");
    let mut w = CdrWriter::default();
    encode_cdr(&m, &mut w);
    let cut = &w.bytes()[..w.bytes().len() - 9];
    let e = decode_cdr(cut).expect_err("cut");
    assert!(e.to_string().contains("landing_margin"), "{e}");
    assert!(decode("protobuf", w.bytes()).is_err());
}

#[test]
fn json_writer_writes_exactly_what_serde_json_writes() {
    for reason in [
        "xcom_inside",
        "quote \" backslash \\ slash /",
        "controls \u{8}\u{c}\n\r\t\u{1}\u{1f} and unicode λ ✓",
        "",
    ] {
        let m = sample_msg(reason);
        let mut mine = Vec::new();
        write_json(&m, &mut mine);
        let theirs = serde_json::to_vec(&m).expect("serde");
        assert_eq!(
            String::from_utf8_lossy(&mine),
            String::from_utf8_lossy(&theirs)
        );
        let back: VerdictMsg<'_> = serde_json::from_slice(&mine).expect("parses");
        assert_eq!(back, m);
    }
}

#[test]
fn ros2msg_schema_names_the_json_fields() {
    // Field names of the ros2msg text (before the first dependency section)...
    let main = VERDICT_ROS2MSG.split("====").next().expect("text");
    let mut ros: Vec<&str> = main
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim())
        .filter(|l| !l.is_empty())
        .filter_map(|l| l.split_whitespace().nth(1))
        .collect();
    // ... equal the keys serde gives the JSON form.
    let json = serde_json::to_value(sample_msg("x")).expect("json");
    let mut keys: Vec<&str> = json
        .as_object()
        .expect("object")
        .keys()
        .map(String::as_str)
        .collect();
    ros.sort_unstable();
    keys.sort_unstable();
    assert_eq!(ros, keys);
}

#[test]
fn write_reason_matches_reason_text() {
    use poise::{Input, Role};
    let mut s = String::new();
    for r in [
        Reason::XcomInside,
        Reason::MissingMarker(Role::ALL[0]),
        Reason::NotFinite(Input::ComVelocity),
        Reason::OutOfRange(Input::LeftCop),
        Reason::NoVelocity,
    ] {
        write_reason(r, &mut s);
        assert_eq!(s, reason_text(r));
    }
}

#[test]
fn encodings_name_their_schemas() {
    assert_eq!(VerdictEncoding::Cdr.channel().0, "poise/msg/Verdict");
    assert_eq!(VerdictEncoding::Json.channel().3, "json");
    assert!(is_verdict_schema("poise.Verdict") && is_verdict_schema("poise/msg/Verdict"));
}

#[test]
fn json_numbers_are_serde_jsons_text() {
    for x in [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-7,
        123.25,
        f64::MIN_POSITIVE,
        1e300,
    ] {
        let mut out = Vec::new();
        super::json::Json::new(&mut out).num(Some(x));
        let want = serde_json::to_string(&x).expect("serde");
        assert_eq!(String::from_utf8(out).expect("utf8"), want, "{x}");
    }
}

/// The direct CDR encoder writes the bytes of `encode_cdr(VerdictMsg::new(..))` for
/// stable, stepping and invalid samples, with and without the sample.
#[test]
fn direct_cdr_encoding_is_the_message_encoding() {
    use poise::{Assessor, AssessorSettings, Subject};

    use crate::cdr::CdrWriter;
    use crate::synth::{Scenario, body_state};

    let mut a = Assessor::new(AssessorSettings::default(), Subject::default()).expect("assessor");
    let (mut direct, mut via) = (CdrWriter::default(), CdrWriter::default());
    let mut reason = String::new();
    for i in 0..3000u64 {
        let b = body_state(i, 1000.0, Scenario::Overground);
        let mut s = crate::assess::engine::body_sample(&b);
        if i % 7 == 0 {
            s.com.x = f64::NAN;
        }
        if i % 11 == 0 {
            s.feet[1].cop.y = f64::INFINITY;
        }
        let v = a.assess(&s);
        write_reason(v.reason, &mut reason);
        let ns = b.timestamp.to_nanos() + (i % 3) * 5_000_000_000;
        for sample in [Some(&s), None] {
            super::encode_verdict_cdr(ns, "/body", &v, sample, &reason, &mut direct);
            encode_cdr(
                &VerdictMsg::new(ns, "/body", &v, sample, Some(&reason)),
                &mut via,
            );
            assert_eq!(direct.bytes(), via.bytes(), "sample {i}");
            // Appended behind other bytes (as into an MCAP chunk): the same message, its
            // alignment counted from its own start.
            let mut chunk = vec![0xAA; (i % 13) as usize];
            let before = chunk.clone();
            super::append_verdict_cdr(ns, "/body", &v, sample, &reason, &mut chunk);
            assert_eq!(chunk.get(..before.len()), Some(before.as_slice()));
            assert_eq!(chunk.get(before.len()..), Some(via.bytes()), "sample {i}");
        }
    }
}

#[test]
fn substitution_names_follow_the_bits_and_the_schema_legend() {
    let mut out = Vec::new();
    write_substitutions(0, &mut out).expect("write");
    assert!(out.is_empty(), "no substitution: an empty cell");
    write_substitutions(463, &mut out).expect("write");
    assert_eq!(
        String::from_utf8(out).expect("utf-8"),
        "SACR for LPSI/RPSI;LMT2 for LMT1;LMT2 for LMT5;LTOE for LMT2;RMT2 for RMT1;\
         RMT2 for RMT5;RTOE for RMT2"
    );
    // An unnamed bit is written, not dropped.
    let mut out = Vec::new();
    write_substitutions(1 | 1 << 20, &mut out).expect("write");
    assert_eq!(out, b"SACR for LPSI/RPSI;bit20");
    assert_eq!(substitution_name(1 << 20), "bit20");
    // One name per bit, in bit order; no comma (the CSV cell is unquoted); each in the
    // JSON Schema's legend with its value.
    let schema: serde_json::Value = serde_json::from_str(VERDICT_SCHEMA).expect("schema");
    let legend = schema["properties"]["substitutions"]["description"]
        .as_str()
        .expect("legend");
    for (n, (bit, name)) in SUBSTITUTION_NAMES.iter().enumerate() {
        assert_eq!(*bit, 1 << n);
        assert_eq!(substitution_name(*bit), *name);
        assert!(!name.contains([',', ';', '"']), "{name}");
        assert!(
            legend.contains(&format!("{bit} {name}")),
            "{name}: {legend}"
        );
    }
}

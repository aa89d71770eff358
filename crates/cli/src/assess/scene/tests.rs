//! The hand-written scene JSON is serde_json's, byte for byte, and carries the outlines;
//! the CDR scene carries the same entities.

use nalgebra::Vector3;
use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject};

use super::*;

#[test]
fn hand_written_scene_json_equals_serde_json() {
    let subject = Subject::default();
    let mut w = SceneWriter {
        encoding: VerdictEncoding::Json,
        check: Some(Vec::new()),
        ..SceneWriter::default()
    };
    let mut with_outline = 0;
    for (i, (ns, s, v)) in walk(300).into_iter().enumerate() {
        let sample = s.as_ref();
        let mut out = Vec::new();
        w.write(ns, &v, sample, &subject, &mut out).expect("scene");
        let serde = w.check.as_deref().expect("check");
        assert_eq!(
            String::from_utf8_lossy(&out),
            String::from_utf8_lossy(serde),
            "sample {i}"
        );
        let json: serde_json::Value = serde_json::from_slice(&out).expect("valid JSON");
        let bos = &json["entities"][1];
        assert_eq!(bos["id"], BOS_ENTITY);
        if sample.is_some() && v.saddle_point[0].is_finite() {
            let pts = bos["lines"][0]["points"].as_array().expect("outline");
            assert!(pts.len() > 2 * crate::assess::geometry::ARC_POINTS);
            with_outline += 1;
        }
        assert_eq!(json["entities"][2]["id"], SUPPORT_ENTITY);
    }
    assert!(with_outline > 200, "{with_outline}");
}

/// The assessed synthetic walk: (log time ns, sample, verdict), every 50th without its
/// sample (a scene of the verdict alone).
fn walk(n: u64) -> Vec<(u64, Option<Sample>, poise::Verdict)> {
    let subject = Subject::default();
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    (0..n)
        .map(|i| {
            let b = crate::synth::body_state(i, 100.0, crate::synth::Scenario::Overground);
            let v3 = |p: Option<crate::schema::Vec3>| {
                p.map(|p| Vector3::new(p.x, p.y, p.z)).expect("synthetic")
            };
            let foot = |f: &crate::schema::FootState| {
                FootSample::from_cop(
                    v3(f.cop),
                    if f.contact { Contact::On } else { Contact::Off },
                )
            };
            let s = Sample::new(
                b.timestamp.seconds(),
                v3(b.com),
                Some(v3(b.com_velocity)),
                [foot(&b.left), foot(&b.right)],
            );
            let v = a.assess(&s);
            (b.timestamp.to_nanos(), (i % 50 != 0).then_some(s), v)
        })
        .collect()
}

#[test]
fn the_cdr_scene_carries_the_json_scene_entities() {
    // The JSON scene (serde_json's bytes, checked above) parsed by serde_json against the
    // CDR scene of the same verdict through the CDR decoder: ids, frames, stamps, metadata,
    // sphere centres and line points agree (the JSON numbers are the same rounded values:
    // serde's shortest text reads back to the same f64). Python's mcap-ros2-support decodes
    // the CDR form independently in tests/e2e_data.rs.
    let subject = Subject::default();
    let mut json_w = SceneWriter {
        encoding: VerdictEncoding::Json,
        ..SceneWriter::default()
    };
    let mut cdr_w = SceneWriter::default();
    assert_eq!(cdr_w.encoding, VerdictEncoding::Cdr, "CDR is the default");
    let (mut lengths, mut points) = (std::collections::BTreeSet::new(), 0);
    for (ns, s, v) in walk(300) {
        let (mut js, mut cd) = (Vec::new(), Vec::new());
        json_w
            .write(ns, &v, s.as_ref(), &subject, &mut js)
            .expect("json");
        cdr_w
            .write(ns, &v, s.as_ref(), &subject, &mut cd)
            .expect("cdr");
        lengths.insert(cd.len());
        let json: serde_json::Value = serde_json::from_slice(&js).expect("JSON");
        let cdr = decode_cdr(&cd).expect("CDR decodes");
        let entities = json["entities"].as_array().expect("entities");
        assert_eq!(cdr.len(), entities.len());
        let xyz = |p: &serde_json::Value| ["x", "y", "z"].map(|k| p[k].as_f64().expect("number"));
        for (c, j) in cdr.iter().zip(entities) {
            assert_eq!(c.id, j["id"].as_str().expect("id"));
            assert_eq!(c.frame_id, "world");
            let stamp = &j["timestamp"];
            let sec = stamp["sec"].as_u64().expect("sec");
            let nsec = stamp["nsec"].as_u64().expect("nsec");
            assert_eq!(c.stamp_ns, sec * 1_000_000_000 + nsec);
            assert_eq!(
                c.metadata,
                vec![(
                    "class".to_owned(),
                    crate::verdict::class_name(v.class).to_owned()
                )]
            );
            let spheres: Vec<[f64; 3]> = j["spheres"]
                .as_array()
                .expect("spheres")
                .iter()
                .map(|s| xyz(&s["pose"]["position"]))
                .collect();
            assert_eq!(c.spheres, spheres, "{ns}");
            let lines: Vec<Vec<[f64; 3]>> = j["lines"]
                .as_array()
                .expect("lines")
                .iter()
                .map(|l| {
                    l["points"]
                        .as_array()
                        .expect("points")
                        .iter()
                        .map(xyz)
                        .collect()
                })
                .collect();
            points += lines.iter().map(Vec::len).sum::<usize>();
            assert_eq!(c.lines, lines, "{ns}");
        }
    }
    assert!(points > 300 * 20, "{points} line points");
    // The layout repeats: a handful of lengths (point counts), not one per message.
    assert!(lengths.len() <= 8, "{lengths:?}");
}

#[test]
fn a_truncated_cdr_scene_is_an_error_not_a_panic() {
    let (ns, s, v) = walk(2).pop().expect("one");
    let mut out = Vec::new();
    SceneWriter::default()
        .write(ns, &v, s.as_ref(), &Subject::default(), &mut out)
        .expect("cdr");
    assert!(decode_cdr(&out).is_ok());
    for cut in 0..out.len() {
        assert!(decode_cdr(&out[..cut]).is_err(), "cut at {cut}");
    }
}

fn fixed_point_text(x: f64) -> String {
    let mut out = Vec::new();
    json::num(&mut crate::verdict::json::Json::new(&mut out), x);
    String::from_utf8(out).expect("ASCII")
}

#[test]
fn fixed_point_numbers_are_serde_json_text() {
    // Edge cases: zeros of both signs, the trimming of each fraction digit, the 10^11 bound,
    // values that are not multiples of 10^-4 (the shortest-digits path), non-finite.
    for x in [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.0001,
        -0.0001,
        0.001,
        0.01,
        0.1,
        0.18,
        0.95,
        0.0316,
        -0.3162,
        12.5,
        100.0,
        123_456.789,
        99_999_999_999.999_9,
        1e11,
        -1e11,
        1e15,
        0.000_05,
        -0.000_01,
        1.0 / 3.0,
        f64::MIN_POSITIVE,
        f64::MAX,
    ] {
        let serde = serde_json::to_string(&x).expect("finite");
        assert_eq!(fixed_point_text(x), serde, "{x:e}");
    }
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(fixed_point_text(x), "null");
    }
}

proptest::proptest! {
    #[test]
    fn multiples_of_a_tenth_of_a_millimetre_are_serde_json_text(
        k in -1_000_000_000_000_000i64..1_000_000_000_000_000,
        scale in 0u32..12,
    ) {
        // k·10⁻⁴ scaled down by 10^scale, then rounded as the scene rounds: short and long
        // integer parts, every count of fraction digits.
        let x = super::r4(k as f64 / 10f64.powi(scale as i32 + 4));
        proptest::prop_assert_eq!(fixed_point_text(x), serde_json::to_string(&x).expect("finite"));
    }

    #[test]
    fn round_is_f64_round(bits in proptest::num::u64::ANY, small in -1e6..1e6f64) {
        for t in [f64::from_bits(bits), small, small.trunc() + 0.5, small.trunc() - 0.5] {
            proptest::prop_assert_eq!(super::round(t).to_bits(), t.round().to_bits(), "{:e}", t);
        }
    }

    #[test]
    fn any_number_is_serde_json_text(bits in proptest::num::u64::ANY) {
        let x = f64::from_bits(bits);
        let want = if x.is_finite() { serde_json::to_string(&x).expect("finite") } else { "null".into() };
        proptest::prop_assert_eq!(fixed_point_text(x), want);
    }
}

/// The CDR scenes of `walk`, each verdict with the spheres picked by `hide` blanked
/// (NaN), through one writer, against the full encoder's bytes of the same update.
fn cdr_scenes_match_full_encoding(n: u64, hide: impl Fn(usize, &mut poise::Verdict)) -> usize {
    let subject = Subject::default();
    let mut w = SceneWriter {
        check: Some(Vec::new()),
        ..SceneWriter::default()
    };
    let mut shapes = std::collections::BTreeSet::new();
    for (i, (ns, s, mut v)) in walk(n).into_iter().enumerate() {
        hide(i, &mut v);
        let mut out = vec![0xEE; i % 5]; // appended behind other bytes
        w.write(ns, &v, s.as_ref(), &subject, &mut out)
            .expect("cdr");
        let full = w.check.as_deref().expect("full encoding");
        assert_eq!(&out[i % 5..], full, "update {i}");
        shapes.insert(out.len() - i % 5);
    }
    shapes.len()
}

#[test]
fn cached_cdr_scenes_are_the_full_encoding() {
    // Shapes come and go: the support polygon's vertex count with the gait phase, the
    // sample-less verdicts (no CoM, feet or outlines), spheres blanked in turns.
    let shapes = cdr_scenes_match_full_encoding(1500, |i, v| {
        if i % 7 == 0 {
            v.zmp[0] = f64::NAN;
        }
        if i % 11 < 3 {
            v.step_target = [f64::NAN; 2];
        }
        if i % 13 == 0 {
            v.class = poise::VerdictClass::Marginal;
        }
    });
    assert!(
        shapes > 2 * 4,
        "{shapes} lengths: more than the cache holds"
    );
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(24))]

    #[test]
    fn cached_cdr_scenes_are_the_full_encoding_for_any_blanking(
        blank in proptest::collection::vec((0usize..200, 0u8..6), 0..60),
    ) {
        cdr_scenes_match_full_encoding(200, |i, v| {
            for &(at, what) in &blank {
                if at == i {
                    match what {
                        0 => v.xcom = [f64::NAN; 2],
                        1 => v.zmp[1] = f64::INFINITY,
                        2 => v.cop = [f64::NAN; 2],
                        3 => v.saddle_point[0] = f64::NAN,
                        4 => v.class = poise::VerdictClass::Unrecoverable,
                        _ => v.step_target[1] = f64::NEG_INFINITY,
                    }
                }
            }
        });
    }
}

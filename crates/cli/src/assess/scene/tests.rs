//! The hand-written scene JSON is serde_json's, byte for byte, and carries the outlines.

use nalgebra::Vector3;
use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject};

use super::*;

#[test]
fn hand_written_scene_json_equals_serde_json() {
    let subject = Subject::default();
    let mut a = Assessor::new(AssessorSettings::default(), subject).expect("assessor");
    let mut w = SceneWriter {
        check: Some(Vec::new()),
        ..SceneWriter::default()
    };
    let mut with_outline = 0;
    for i in 0..300 {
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
        let mut out = Vec::new();
        let sample = (i % 50 != 0).then_some(&s); // and a few without a sample
        w.write(b.timestamp.to_nanos(), &v, sample, &subject, &mut out)
            .expect("scene");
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

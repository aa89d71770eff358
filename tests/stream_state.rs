//! `Assessor::stream_state` / `resume`: an assessor resumed at any sample from the state
//! a serial run had there gives exactly the serial run's verdicts from then on — what a
//! chunked (parallel) assessment of one recording relies on at its seams.
#![allow(missing_docs)]

mod common;

use poise::{
    Assessor, AssessorSettings, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Sample,
    StreamState, Subject,
};

fn samples(t: &common::Trial) -> Vec<Sample> {
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let mut front =
        MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).expect("front end");
    let mut out = Vec::new();
    for (k, frame) in t.frames.iter().enumerate() {
        out.extend(front.push(t.times[k], frame, &t.plates[k]).sample);
    }
    while let Some(s) = front.finish() {
        out.push(s);
    }
    out
}

#[test]
fn resumed_assessors_continue_the_serial_run_exactly() {
    let files = common::all_files();
    for path in &files {
        let t = common::load(path);
        let (subject, _) = Subject::from_record(&t.subject);
        let new = || Assessor::new(AssessorSettings::default(), subject).expect("assessor");
        let s = samples(&t);
        let mut a = new();
        let mut states: Vec<StreamState> = Vec::with_capacity(s.len());
        let serial: Vec<_> = s
            .iter()
            .map(|x| {
                states.push(a.stream_state());
                a.assess(x)
            })
            .collect();
        for k in [1, s.len() / 3, s.len() / 2, s.len().saturating_sub(2)] {
            if k >= s.len() {
                continue;
            }
            let mut b = new();
            b.resume(states[k]);
            assert_eq!(b.stream_state(), states[k]);
            for (i, x) in s.iter().enumerate().skip(k) {
                // Debug text: exact for every f64 (shortest round-trip form), and NaN
                // (a field not computed) equals NaN.
                assert_eq!(
                    format!("{:?}", b.assess(x)),
                    format!("{:?}", serial[i]),
                    "{}: seam {k}, sample {i}",
                    t.name
                );
            }
            assert_eq!(b.stream_state(), a.stream_state(), "{}: seam {k}", t.name);
        }
        // A fresh assessor is not the resumed one: the first sample of a stream has no
        // previous time, so the state differs after any accepted sample.
        if s.len() > 3 {
            assert_ne!(states[2], new().stream_state(), "{}", t.name);
        }
    }
    assert!(
        files.is_empty() || files.len() >= 3,
        "expected the shipped recordings"
    );
}

/// `push_into` with one reused output equals `push` frame for frame (the sample, the
/// events and the step), delay-line filling included (its `None`s overwrite the stale
/// sample), on every recording.
#[test]
fn push_into_a_reused_output_equals_push() {
    for path in &common::all_files() {
        let t = common::load(path);
        let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
        let mut a =
            MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).expect("front end");
        let mut b = a.clone();
        // A stale sample in the reused output, as a previous recording would leave.
        let foot = poise::FootSample::from_cop(nalgebra::Vector3::zeros(), poise::Contact::On);
        let mut out = poise::FrameOutput {
            sample: Some(Sample::new(
                1.0,
                nalgebra::Vector3::zeros(),
                None,
                [foot; 2],
            )),
            ..poise::FrameOutput::default()
        };
        for (k, frame) in t.frames.iter().enumerate() {
            let expected = a.push(t.times[k], frame, &t.plates[k]);
            b.push_into(t.times[k], frame, &t.plates[k], &mut out);
            assert_eq!(
                format!("{out:?}"),
                format!("{expected:?}"),
                "{}: frame {k}",
                t.name
            );
        }
    }
}

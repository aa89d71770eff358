//! The reason written with each verdict is that verdict's: `Outputs` keeps the text of
//! the previous reason for a run of verdicts with the same one, and a note (an input
//! that did not decode) in between must neither stick nor be kept for the next verdict.

mod common;

use poise::{Assessor, AssessorSettings, Reason, Subject};
use poise_cli::assess::{OutputSettings, Outputs, Sink};
use poise_cli::synth::{Scenario, body_state};
use poise_cli::verdict::reason_text;

#[test]
fn each_verdict_carries_its_own_reason_or_note() {
    let csv = common::tmp("output-reasons").join("out.csv");
    let mut a = Assessor::new(AssessorSettings::default(), Subject::default()).expect("assessor");
    let sample =
        poise_cli::assess::engine::body_sample(&body_state(0, 1000.0, Scenario::Overground));
    let assessed = a.assess(&sample);
    let mut out = Outputs::create(None, Some(&csv), &OutputSettings::default()).expect("csv");
    let reasons = [
        Reason::XcomInside,
        Reason::XcomInside,
        Reason::NoVelocity,
        Reason::NoVelocity,
        Reason::XcomInside,
    ];
    // (reason, note): notes between runs of one reason, and repeated notes.
    let mut want = Vec::new();
    for (i, r) in reasons.iter().cycle().take(40).enumerate() {
        let note = match i % 9 {
            3 => Some("undecodable: a"),
            4 | 5 => Some("undecodable: b"),
            _ => None,
        };
        let mut v = assessed;
        v.reason = *r;
        out.verdict(1_000 + i as u64, 0, &v, None, note)
            .expect("verdict");
        want.push(note.map_or_else(|| reason_text(*r).into_owned(), str::to_owned));
    }
    out.finish().expect("finish");
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let got: Vec<String> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(4).expect("reason column").to_owned())
        .collect();
    assert_eq!(got, want);
    let _ = std::fs::remove_dir_all(csv.parent().expect("temp dir"));
}

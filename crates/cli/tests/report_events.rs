//! The summary of `poise assess` counts the gait events of each detector (heel/toe, Zeni,
//! force) on its own line, and every `/poise/events` message names its detector: the three
//! see the same steps, so their sum counted each step about three times (audit item 6).

mod common;

use std::collections::BTreeMap;

use common::*;

/// "side kind" → count, from a summary line `<what>  Left FootOff 10, Left FootStrike 10`.
fn counts(line: &str) -> BTreeMap<String, u64> {
    let list = line.split_once(')').expect("title").1.trim();
    list.split(", ")
        .map(|item| {
            let (key, n) = item.rsplit_once(' ').expect("count");
            // The file's labels have a space ("Foot Strike"), the detectors' none.
            (key.replace(' ', ""), n.parse().expect("number"))
        })
        .collect()
}

#[test]
fn each_detector_finds_about_the_annotated_events_of_the_example() {
    let dir = tmp("report-events");
    let out = dir.join("verdicts.mcap");
    let o = poise()
        .current_dir(repo())
        .args(["assess", "examples/treadmill_events.mcap", "-o"])
        .arg(&out)
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let line = |title: &str| {
        err.lines()
            .find(|l| l.starts_with(title))
            .unwrap_or_else(|| panic!("no `{title}` line: {err}"))
    };
    assert!(
        !err.contains("gait events (detected)"),
        "no summed line: {err}"
    );
    let file = counts(line("gait events (in file)"));
    // Annotated in examples/treadmill_events.mcap: 11 left and 11 right foot strikes,
    // 11 left and 10 right foot offs.
    let want: BTreeMap<String, u64> = [
        ("LeftFootOff", 11),
        ("LeftFootStrike", 11),
        ("RightFootOff", 10),
        ("RightFootStrike", 11),
    ]
    .map(|(k, n)| (k.to_owned(), n))
    .into();
    assert_eq!(file, want, "{err}");
    let mut per_detector = BTreeMap::new();
    for (title, detector) in [
        ("gait events (heel/toe)", "heel_toe"),
        ("gait events (Zeni)", "zeni"),
        ("gait events (force)", "force"),
    ] {
        let found = counts(line(title));
        // Measured: heel/toe 10/10/10/10 (and 9 + 10 heel rises), Zeni 11/11/10/11,
        // force 10/10/10/11 (left off, left strike, right off, right strike): each within
        // one event of the annotation (a step cut by the start or end of the trial).
        for (key, n) in &file {
            let got = found.get(key).copied().unwrap_or(0);
            assert!(
                got.abs_diff(*n) <= 1,
                "{title}: {key} {got}, annotated {n}: {err}"
            );
        }
        per_detector.insert(detector, found.values().sum::<u64>());
    }

    // /poise/events: every message names its detector; per detector as many as the
    // summary counts.
    let (output, _, _) = read_all(&out);
    let events = on(&output, "/poise/events");
    let mut by = BTreeMap::new();
    for m in &events {
        let j: serde_json::Value = serde_json::from_slice(&m.data).expect("event JSON");
        for key in ["timestamp", "label", "context"] {
            assert!(j.get(key).is_some(), "{key} in {j}");
        }
        let d = j["detector"].as_str().expect("detector").to_owned();
        *by.entry(d).or_insert(0_u64) += 1;
    }
    let by: BTreeMap<&str, u64> = by.iter().map(|(k, n)| (k.as_str(), *n)).collect();
    assert_eq!(by, per_detector, "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

//! Marker substitutions are reported in every output of `poise assess`, never silent
//! (issue #6): the summary has a line per substitution (what stood in for what, on how
//! many samples, from when, and whether the marker set decided it), the CSV a
//! `substitutions` column of names, the verdict its bit set, the JSON Schema the legend.

mod common;

use common::*;
use poise_cli::verdict::{SUBSTITUTION_NAMES, VERDICT_CDR, decode};

/// test_small.c3d: a marker set without PSIS, MT1, MT5 or MT2 (SACR, HEE and TOE), so
/// the sacrum stands for both PSIS and each toe for its MT2, which stands for MT1 and
/// MT5: bits 0-3 and 6-8, 463.
const TEST_SMALL_BITS: u32 = 463;
const TEST_SMALL_NAMES: &str = "SACR for LPSI/RPSI;LMT2 for LMT1;LMT2 for LMT5;LTOE for LMT2;\
RMT2 for RMT1;RMT2 for RMT5;RTOE for RMT2";

#[test]
fn test_small_reports_its_substitutions_in_summary_csv_and_verdicts() {
    let Some(data) = data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let dir = tmp("report-subs");
    let (log, out, csv) = (
        dir.join("small.mcap"),
        dir.join("small.verdicts.mcap"),
        dir.join("small.csv"),
    );
    let c3d = data.join("gaitalytics/test_small.c3d");
    let o = run(&[
        "import",
        c3d.to_str().expect("utf8"),
        "-o",
        log.to_str().expect("utf8"),
    ]);
    assert!(o.status.success(), "import: {}", stderr(&o));
    let o = run(&[
        "assess",
        log.to_str().expect("utf8"),
        "-o",
        out.to_str().expect("utf8"),
        "--csv",
        csv.to_str().expect("utf8"),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");

    // The verdicts: every one carries the bit set 463.
    let (output, _, _) = read_all(&out);
    let verdicts = on(&output, "/poise/verdict");
    let n = verdicts.len();
    assert_eq!(n, 337, "test_small has 337 frames");
    for m in &verdicts {
        assert_eq!(m.schema, VERDICT_CDR);
        let v = decode("cdr", &m.data).expect("verdict");
        assert_eq!(v.substitutions, TEST_SMALL_BITS, "at {}", m.log_time);
    }
    let first_s = verdicts[0].log_time as f64 * 1e-9;

    // The summary: one line per substitution, each on every sample from the first one,
    // each decided by the marker set (no PSIS, MT1, MT5, MT2 markers in the log).
    let lines: Vec<&str> = err
        .lines()
        .filter(|l| l.starts_with("substitution "))
        .collect();
    assert_eq!(lines.len(), 7, "{err}");
    for (line, name) in lines.iter().zip(TEST_SMALL_NAMES.split(';')) {
        assert!(line.contains(name), "{line}: want {name}");
        assert!(line.contains(&format!("{n} samples 100.0 %")), "{line}");
        assert!(line.contains(&format!("from {first_s:.3} s")), "{line}");
        let missing = name.rsplit(" for ").next().expect("for");
        assert!(
            line.ends_with(&format!("(the marker set has no {missing})")),
            "{line}"
        );
    }
    assert!(
        err.contains(
            "substitution SACR for LPSI/RPSI                337 samples 100.0 % from 2.480 s \
             (the marker set has no LPSI/RPSI)"
        ),
        "{err}"
    );

    // The CSV: a last column `substitutions` of names, `;`-separated, the same on every row.
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut rows = text.lines();
    let header: Vec<&str> = rows.next().expect("header").split(',').collect();
    assert_eq!(header.last(), Some(&"substitutions"));
    let rows: Vec<Vec<&str>> = rows.map(|r| r.split(',').collect()).collect();
    assert_eq!(rows.len(), n);
    for r in &rows {
        assert_eq!(r.len(), header.len(), "no comma inside the names");
        assert_eq!(r.last(), Some(&TEST_SMALL_NAMES));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_example_reports_forefoot_substitutions_and_none_for_the_pelvis() {
    // The shipped example has PSIS but no MT1 or toe markers: MT2 stands for MT1 and for
    // the forefoot point (bits 1, 4, 6, 9), nothing for the pelvis.
    let dir = tmp("report-subs-example");
    let csv = dir.join("example.csv");
    let o = poise()
        .current_dir(repo())
        .args(["assess", "examples/treadmill_events.mcap", "--csv"])
        .arg(&csv)
        .output()
        .expect("runs");
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("SACR for"), "{err}");
    let names = "LMT2 for LMT1;LMT2 for LTOE;RMT2 for RMT1;RMT2 for RTOE";
    for name in names.split(';') {
        assert!(
            err.contains(&format!(
                "substitution {name:<27}      1206 samples 100.0 %"
            )),
            "{name}: {err}"
        );
    }
    let text = std::fs::read_to_string(&csv).expect("csv");
    assert!(
        text.lines()
            .skip(1)
            .all(|r| r.rsplit(',').next() == Some(names))
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn verdict_schema_has_the_legend_of_every_bit() {
    let o = run(&["schema", "poise.Verdict"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8(o.stdout).expect("utf-8");
    let start = text.find('{').expect("a JSON object");
    let schema: serde_json::Value = serde_json::from_str(&text[start..]).expect("JSON Schema");
    let d = schema["properties"]["substitutions"]["description"]
        .as_str()
        .expect("substitutions description");
    for (bit, name) in SUBSTITUTION_NAMES {
        assert!(d.contains(&format!("{bit} {name}")), "{bit} {name}: {d}");
    }
}

//! Bad input, nothing lost: truncated files, corrupt chunks, unknown and wrong schemas,
//! missing markers, and outputs that never appear half-written under their final name.

mod common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use common::*;
use poise_cli::schema::{MARKER_FRAME, MARKER_FRAME_SCHEMA};

fn example() -> PathBuf {
    repo().join("examples/treadmill_events.mcap")
}

/// The example's marker frames, as (log time, JSON).
fn frames() -> Vec<(u64, serde_json::Value)> {
    let (msgs, _, _) = read_all(&example());
    on(&msgs, "/markers")
        .iter()
        .map(|m| (m.log_time, serde_json::from_slice(&m.data).expect("json")))
        .collect()
}

/// Writes `/markers` frames into an MCAP with small zstd chunks (many chunks).
fn write_log(path: &Path, schema: &str, encoding: &str, frames: &[(u64, Vec<u8>)]) {
    let f = std::io::BufWriter::new(std::fs::File::create(path).expect("create"));
    let mut w = mcap::WriteOptions::new()
        .chunk_size(Some(8 * 1024))
        .create(f)
        .expect("writer");
    let sid = w
        .add_schema(schema, "jsonschema", MARKER_FRAME_SCHEMA.as_bytes())
        .expect("schema");
    let ch = w
        .add_channel(sid, "/markers", encoding, &BTreeMap::new())
        .expect("channel");
    for (i, (t, data)) in frames.iter().enumerate() {
        let h = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: i as u32,
            log_time: *t,
            publish_time: *t,
        };
        w.write_to_known_channel(&h, data).expect("write");
    }
    w.finish().expect("finish");
}

fn csv_rows(path: &Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).expect("csv");
    text.lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn truncated_file_is_assessed_up_to_the_cut() {
    let dir = tmp("truncated");
    let bytes = std::fs::read(example()).expect("example");
    let cut = dir.join("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).expect("write");
    let out = dir.join("v.mcap");
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        cut.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert!(err.contains("file truncated at byte"), "{err}");
    assert!(
        err.contains("after the message on /"),
        "says where it stopped: {err}"
    );
    assert!(err.contains("at log time"), "{err}");
    // What was read was assessed and written, under the final names.
    let rows = csv_rows(&csv);
    assert!(
        rows.len() > 300 && rows.len() < 1206,
        "{} verdicts",
        rows.len()
    );
    let (v, end, _) = read_all(&out);
    assert!(end.is_complete(), "the output itself is a complete MCAP");
    assert_eq!(on(&v, "/poise/verdict").len(), rows.len());
    assert!(
        err.contains(&format!("assessed {} samples up to the cut", rows.len())),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn corrupt_chunk_is_skipped_and_reported() {
    let dir = tmp("corrupt");
    let frames: Vec<(u64, Vec<u8>)> = frames()
        .iter()
        .map(|(t, j)| (*t, serde_json::to_vec(j).unwrap()))
        .collect();
    let log = dir.join("log.mcap");
    write_log(&log, MARKER_FRAME, "json", &frames);
    let mut bytes = std::fs::read(&log).expect("log");
    // Walk the records (8-byte magic, then opcode u8 + length u64 + body) to the 4th chunk.
    let (mut pos, mut chunks) = (8usize, 0);
    let target = loop {
        let op = bytes[pos];
        let len = u64::from_le_bytes(bytes[pos + 1..pos + 9].try_into().unwrap()) as usize;
        if op == 0x06 {
            chunks += 1;
            if chunks == 4 {
                break pos + 9 + len / 2;
            }
        }
        pos += 9 + len;
    };
    bytes[target] ^= 0xff;
    bytes[target + 1] ^= 0x5a;
    std::fs::write(&log, &bytes).expect("write");
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(4), "{err}");
    assert!(err.contains("skipped damaged chunk at byte"), "{err}");
    assert!(err.contains("damaged chunk(s) skipped"), "{err}");
    let rows = csv_rows(&csv);
    // One chunk of ~8 KiB holds a dozen frames or so: the rest, after it too, is there.
    assert!(
        rows.len() < frames.len() && rows.len() > frames.len() - 100,
        "{} of {}",
        rows.len(),
        frames.len()
    );
    let last: u64 = rows.last().unwrap()[0].parse().unwrap();
    assert_eq!(
        last,
        frames.last().unwrap().0,
        "frames after the bad chunk are assessed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unknown_schema_names_topic_and_schema() {
    let dir = tmp("unknown");
    let log = dir.join("log.mcap");
    write_log(
        &log,
        "acme.Skeleton",
        "json",
        &[(1, b"{}".to_vec()), (2, b"{}".to_vec())],
    );
    let o = run(&["assess", log.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("topic /markers") && err.contains("acme.Skeleton"),
        "{err}"
    );
    assert!(err.contains("no topic with samples"), "{err}");
    // A poise schema in the wrong encoding is named too.
    write_log(&log, MARKER_FRAME, "cdr", &[(1, b"{}".to_vec())]);
    let o = run(&["assess", log.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("topic /markers") && err.contains("poise.MarkerFrame") && err.contains("json"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn wrong_schema_messages_get_invalid_verdicts_and_are_counted() {
    let dir = tmp("wrong");
    let mut frames: Vec<(u64, Vec<u8>)> = frames()
        .iter()
        .take(300)
        .map(|(t, j)| (*t, serde_json::to_vec(j).unwrap()))
        .collect();
    for f in &mut frames[100..110] {
        f.1 = br#"{"this": "is not a marker frame"}"#.to_vec();
    }
    let log = dir.join("log.mcap");
    write_log(&log, MARKER_FRAME, "json", &frames);
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let rows = csv_rows(&csv);
    assert_eq!(
        rows.len(),
        300,
        "one verdict per message, undecodable ones included"
    );
    for r in &rows[100..110] {
        assert_eq!(r[3], "invalid_input");
        assert!(
            r[4].contains("undecodable: topic /markers (poise.MarkerFrame)"),
            "{}",
            r[4]
        );
    }
    assert!(
        err.contains("undecodable: topic /markers (poise.MarkerFrame)"),
        "summary lists them: {err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn missing_and_nan_markers_give_counted_invalid_verdicts() {
    let dir = tmp("missing");
    let mut frames = frames();
    frames.truncate(400);
    for (_, j) in &mut frames[200..220] {
        for m in j["markers"].as_array_mut().unwrap() {
            if m["name"] == "LHEE" {
                m["position"] = serde_json::Value::Null;
            }
        }
    }
    let frames: Vec<(u64, Vec<u8>)> = frames
        .iter()
        .map(|(t, j)| (*t, serde_json::to_vec(j).unwrap()))
        .collect();
    let log = dir.join("log.mcap");
    write_log(&log, MARKER_FRAME, "json", &frames);
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let rows = csv_rows(&csv);
    assert_eq!(rows.len(), 400);
    let invalid: Vec<usize> = (0..rows.len())
        .filter(|&i| rows[i][3] == "invalid_input")
        .collect();
    assert!(
        invalid.iter().filter(|&&i| (200..220).contains(&i)).count() >= 18,
        "invalid rows {invalid:?}"
    );
    assert!(rows[200][4].contains("missing_marker"), "{}", rows[200][4]);
    assert!(err.contains("invalid samples by reason"), "{err}");
    let n_invalid = invalid.len();
    assert!(
        err.contains(&format!("invalid_input    {n_invalid:>9}")),
        "counted: {err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_failed_run_leaves_no_output_under_the_final_name() {
    let dir = tmp("atomic");
    let out = dir.join("v.mcap");
    let csv = dir.join("v.csv");
    // A directory as input: opening works, reading fails mid-run.
    let o = run(&[
        "assess",
        dir.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let left: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    assert!(left.is_empty(), "nothing left behind: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

//! `geometry_msgs/msg/PointStamped` input, one topic per marker, end to end: one verdict
//! per stamp at the stamp's log time, the same verdicts as the same frames logged as
//! `poise.MarkerFrame`, undecodable messages and late topics named; and the observable
//! effect of `--markers` (preset name, user mapping file) and `--subject` (mass, height).

mod common;

use common::*;
use poise_cli::cdr::CdrWriter;
use poise_cli::mcap_io::{Compression, McapOut};
use poise_cli::schema::{self, ForceSample, MarkerFrame, NamedPoint, Time, Vec3};

/// Marker frame rate, Hz.
const RATE: f64 = 100.0;
/// Stamp of frame 0, ns (1 s: clear of zero).
const T0_NS: u64 = 1_000_000_000;
/// Plug-in Gait names (the eight the preset reads) and one marker no role uses.
const LABELS: [&str; 9] = [
    "LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE", "RHEE", "RTOE", "LKNE",
];
/// Marker topics: `<PREFIX><label>`; the label is the topic's last part.
const PREFIX: &str = "/vicon/subject1/";

fn stamp_ns(i: usize) -> u64 {
    T0_NS + i as u64 * 10_000_000
}

/// The subject stands, both feet flat, and sways: the pelvis goes ±3 cm sideways at
/// 0.5 Hz and drifts forward at 2 cm/s, so the CoM has a velocity (XCoM ≠ CoM) and stays
/// over the feet (heels x = 0, toes x = 0.2 m, feet y = ±0.1 m). Task frame, m.
fn marker(label: &str, i: usize) -> [f64; 3] {
    let t = i as f64 / RATE;
    let (cx, cy) = (0.08 + 0.02 * t, 0.03 * (std::f64::consts::PI * t).sin());
    match label {
        "LASI" => [cx + 0.1, cy + 0.12, 0.95],
        "RASI" => [cx + 0.1, cy - 0.12, 0.95],
        "LPSI" => [cx - 0.05, cy + 0.05, 0.96],
        "RPSI" => [cx - 0.05, cy - 0.05, 0.96],
        "LHEE" => [0.0, 0.1, 0.06],
        "LTOE" => [0.2, 0.1, 0.04],
        "RHEE" => [0.0, -0.1, 0.06],
        "RTOE" => [0.2, -0.1, 0.04],
        "RKNE" => [0.1, -0.1, 0.5],
        _ => [0.1, 0.1, 0.5],
    }
}

/// One plate under both feet carrying 686 N, its CoP under the pelvis centre.
fn plate(i: usize) -> ForceSample {
    let p = marker("LASI", i);
    ForceSample {
        timestamp: Time::from_nanos(stamp_ns(i)),
        plate: 1,
        force: Vec3::new(0.0, 0.0, 686.0),
        moment: Vec3::new(0.0, 0.0, 0.0),
        cop: Some(Vec3::new(p[0] - 0.1, p[1] - 0.12, 0.0)),
    }
}

/// How a PointStamped log is damaged.
#[derive(Default)]
struct Damage {
    /// (frame, label): that message's bytes cut to 6 (it does not decode).
    bad: Vec<(usize, &'static str)>,
    /// (frame, label): a marker topic declared only from that frame on.
    late: Option<(usize, &'static str)>,
    /// The plate logged before the markers of its time (else after them).
    plate_first: bool,
}

/// A PointStamped log of `n` stamps: per stamp the nine marker messages (topic order)
/// and the plate (after them, or before with `plate_first`), all logged `latency_ns`
/// after the stamp.
fn write_points(path: &std::path::Path, n: usize, latency_ns: u64, d: &Damage) {
    let mut out = McapOut::create(path, Compression::Lz4).unwrap();
    let point_channel = |out: &mut McapOut, label: &str| {
        out.channel(
            &format!("{PREFIX}{label}"),
            schema::ROS_POINT_STAMPED,
            "ros2msg",
            schema::ROS_POINT_STAMPED_MSG.as_bytes(),
            "cdr",
        )
        .unwrap()
    };
    let mut channels: Vec<(u16, &str)> = LABELS
        .iter()
        .map(|l| (point_channel(&mut out, l), *l))
        .collect();
    let force = out
        .json_channel("/force/1", schema::FORCE_SAMPLE, schema::FORCE_SCHEMA)
        .unwrap();
    let mut w = CdrWriter::default();
    for i in 0..n {
        if let Some((at, label)) = d.late
            && at == i
        {
            channels.push((point_channel(&mut out, label), label));
        }
        let log_ns = stamp_ns(i) + latency_ns;
        let plate_msg = serde_json::to_vec(&plate(i)).unwrap();
        if d.plate_first {
            out.write(force, log_ns, &plate_msg).unwrap();
        }
        for &(ch, label) in &channels {
            w.start()
                .header(stamp_ns(i), "world")
                .vec3(marker(label, i));
            let bytes = w.bytes();
            let bytes = if d.bad.contains(&(i, label)) {
                &bytes[..6]
            } else {
                bytes
            };
            out.write(ch, log_ns, bytes).unwrap();
        }
        if !d.plate_first {
            out.write(force, log_ns, &plate_msg).unwrap();
        }
    }
    out.finish().unwrap();
}

/// The same frames as `poise.MarkerFrame` (logged at their stamps), plate after frame.
fn write_frames(path: &std::path::Path, n: usize, labels: &[&str]) {
    let mut out = McapOut::create(path, Compression::Lz4).unwrap();
    let ch = out
        .json_channel(
            "/markers",
            schema::MARKER_FRAME,
            schema::MARKER_FRAME_SCHEMA,
        )
        .unwrap();
    let force = out
        .json_channel("/force/1", schema::FORCE_SAMPLE, schema::FORCE_SCHEMA)
        .unwrap();
    for i in 0..n {
        let frame = MarkerFrame {
            timestamp: Time::from_nanos(stamp_ns(i)),
            frame_id: "world".into(),
            markers: labels
                .iter()
                .zip(LABELS)
                .map(|(name, pig)| {
                    let p = marker(pig, i);
                    NamedPoint {
                        name: (*name).to_owned(),
                        position: Some(Vec3::new(p[0], p[1], p[2])),
                    }
                })
                .collect(),
        };
        out.write(ch, stamp_ns(i), &serde_json::to_vec(&frame).unwrap())
            .unwrap();
        out.write(force, stamp_ns(i), &serde_json::to_vec(&plate(i)).unwrap())
            .unwrap();
    }
    out.finish().unwrap();
}

/// Splits one CSV line, honouring `"…"` quoting (reasons may hold commas).
fn split_csv(line: &str) -> Vec<String> {
    let mut cells = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                chars.next();
                cells.last_mut().unwrap().push('"');
            }
            '"' => quoted = !quoted,
            ',' if !quoted => cells.push(String::new()),
            c => cells.last_mut().unwrap().push(c),
        }
    }
    cells
}

/// The CSV rows (header skipped): log_time_ns, t, source, class, reason, phase, com…
fn csv_rows(path: &std::path::Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(split_csv)
        .collect()
}

/// `poise assess <log> --csv <csv> <extra…>`: exit code 0 asserted; the rows and stderr.
fn assess(
    log: &std::path::Path,
    csv: &std::path::Path,
    extra: &[&str],
) -> (Vec<Vec<String>>, String) {
    let mut args = vec![
        "assess",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let o = run(&args);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    (csv_rows(csv), err)
}

const CLASS: usize = 3;
const REASON: usize = 4;

#[test]
fn one_verdict_per_stamp_at_its_log_time_as_marker_frames_give() {
    let dir = tmp("points-count");
    // 1 and 2 stamps: the front end is built at finish / from the first interval.
    for (n, plate_first) in [(1, false), (2, false), (3, false), (10, true), (200, false)] {
        let (points, frames) = (dir.join("p.mcap"), dir.join("f.mcap"));
        // Logged 3 ms after the stamp: verdicts at the log time, `t` is the stamp.
        let latency = 3_000_000;
        let d = Damage {
            plate_first,
            ..Damage::default()
        };
        write_points(&points, n, latency, &d);
        write_frames(&frames, n, &LABELS);
        let (p, err) = assess(&points, &dir.join("p.csv"), &[]);
        assert!(
            err.contains(&format!("samples {n:>20}   verdicts {n:>9}")),
            "n = {n}: {err}"
        );
        let (f, _) = assess(&frames, &dir.join("f.csv"), &[]);
        assert_eq!(p.len(), n, "n = {n}: one verdict per stamp\n{err}");
        assert_eq!(f.len(), n, "n = {n}");
        for (i, (pr, fr)) in p.iter().zip(&f).enumerate() {
            assert_eq!(pr[0], (stamp_ns(i) + latency).to_string(), "row {i}");
            assert_eq!(pr[1], fr[1], "row {i}: t is the stamp");
            assert_eq!(fr[0], stamp_ns(i).to_string(), "row {i}");
            assert!(pr[2].starts_with(PREFIX), "source {}", pr[2]);
            // Labels from the topic names, the plate joined: everything else as with
            // the same frames in one message (class, reason, CoM, margins, CoP, …).
            assert_eq!(pr[CLASS..], fr[CLASS..], "n = {n}, row {i}");
        }
        if n >= 10 {
            // The sway moves the CoM: velocities exist (XCoM ≠ CoM), the plate is read.
            let last = &p[n - 1];
            assert_ne!(last[CLASS], "invalid_input", "{last:?}");
            let num = |s: &str| s.parse::<f64>().unwrap();
            assert!((num(&last[9]) - num(&last[6])).abs() > 1e-4, "{last:?}");
            assert!(num(&last[17]).is_finite(), "cop_x {last:?}");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn undecodable_messages_and_late_topics_are_named() {
    let dir = tmp("points-damage");
    let (log, csv) = (dir.join("p.mcap"), dir.join("p.csv"));
    let n = 50;
    // Frame 20: the first message of its stamp (LASI) does not decode; frame 30: one in
    // the middle (LHEE). RKNE's topic is declared only at frame 5.
    let d = Damage {
        bad: vec![(20, "LASI"), (30, "LHEE")],
        late: Some((5, "RKNE")),
        plate_first: false,
    };
    write_points(&log, n, 0, &d);
    let (rows, err) = assess(&log, &csv, &[]);
    assert_eq!(rows.len(), n, "{err}");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], stamp_ns(i).to_string(), "row {i}");
        let named = |label: &str| {
            r[REASON].contains(&format!("{PREFIX}{label}"))
                && r[REASON].contains("geometry_msgs/msg/PointStamped")
                && r[REASON].contains(&format!("{:.3} s", stamp_ns(i) as f64 * 1e-9))
        };
        match i {
            20 => assert!(named("LASI"), "row {i}: {r:?}"),
            30 => assert!(named("LHEE"), "row {i}: {r:?}"),
            _ => assert!(!r[REASON].contains("undecodable"), "row {i}: {r:?}"),
        }
    }
    // The late topic: named, with why its messages are not read.
    assert!(
        err.lines()
            .any(|l| l.contains(&format!("{PREFIX}RKNE")) && l.contains("declared after")),
        "{err}"
    );
    assert!(err.contains("45 messages"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Topic-derived labels that no preset knows, and the mapping that names their roles.
const OWN_LABELS: [&str; 9] = [
    "pelvis_fl",
    "pelvis_fr",
    "pelvis_bl",
    "pelvis_br",
    "heel_l",
    "toe_l",
    "heel_r",
    "toe_r",
    "knee_l",
];

#[test]
fn markers_preset_and_mapping_file_change_what_is_read() {
    let dir = tmp("points-markers");
    let (pig, own, csv) = (
        dir.join("pig.mcap"),
        dir.join("own.mcap"),
        dir.join("v.csv"),
    );
    let n = 60;
    write_frames(&pig, n, &LABELS);
    write_frames(&own, n, &OWN_LABELS);
    let (plain, _) = assess(&pig, &csv, &["--markers", "plug-in-gait"]);
    assert_eq!(plain.len(), n);
    assert!(
        plain.iter().all(|r| r[CLASS] != "invalid_input"),
        "{plain:?}"
    );
    // A preset whose names are not in the log: every frame invalid, the reason says why.
    let (isb, err) = assess(&pig, &csv, &["--markers", "isb"]);
    assert_eq!(isb.len(), n);
    assert!(
        isb.iter()
            .all(|r| r[CLASS] == "invalid_input" && r[REASON].contains("marker set (Isb)")),
        "{isb:?}"
    );
    assert!(
        err.contains("every frame is reported as invalid input"),
        "{err}"
    );
    // Own labels: unreadable by default; with the mapping file, the same verdicts as the
    // Plug-in Gait log. (Role keys are the role names, `"left ASIS"`; the `--help` text's
    // `left_heel = "LHEE"` form is refused as an unknown role.)
    let (unmapped, _) = assess(&own, &csv, &[]);
    assert!(unmapped.iter().all(|r| r[CLASS] == "invalid_input"));
    let map = dir.join("own.toml");
    let roles = [
        "left ASIS",
        "right ASIS",
        "left PSIS",
        "right PSIS",
        "left heel",
        "left toe",
        "right heel",
        "right toe",
    ];
    let mut toml = String::from("preset = \"plug-in-gait\"\n[roles]\n");
    for (role, label) in roles.iter().zip(OWN_LABELS) {
        toml += &format!("\"{role}\" = \"{label}\"\n");
    }
    std::fs::write(&map, toml).unwrap();
    let (mapped, err) = assess(&own, &csv, &["--markers", map.to_str().unwrap()]);
    assert_eq!(mapped.len(), n, "{err}");
    for (i, (m, p)) in mapped.iter().zip(&plain).enumerate() {
        assert_eq!(m[CLASS..], p[CLASS..], "row {i}");
    }
    // A mapping to a label the log does not have is named.
    std::fs::write(&map, "[roles]\n\"left heel\" = \"NOPE\"\n").unwrap();
    let (bad, _) = assess(&own, &csv, &["--markers", map.to_str().unwrap()]);
    assert!(bad[0][REASON].contains("`NOPE`"), "{:?}", bad[0]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn subject_mass_and_height_are_used() {
    let dir = tmp("points-subject");
    let (log, csv) = (dir.join("pig.mcap"), dir.join("v.csv"));
    let n = 60;
    write_frames(&log, n, &LABELS);
    let subject = |mass: f64, height: f64| {
        let p = dir.join(format!("s{mass}-{height}.toml"));
        std::fs::write(&p, format!("mass = {mass}\nheight = {height}\n")).unwrap();
        p
    };
    let with = |p: &std::path::Path| assess(&log, &csv, &["--subject", p.to_str().unwrap()]).0;
    let num = |r: &[String], c: usize| r[c].parse::<f64>().unwrap();
    // Columns: com 6-8, xcom 9-10, potential_energy 24.
    let (base, _) = assess(&log, &csv, &[]);
    let same = with(&subject(70.0, 1.7));
    assert_eq!(base, same, "no --subject and no /subject: 70 kg, 1.70 m");
    // Mass: the potential energy m·g·z scales with it (105 / 70 = 1.5), the CoM does not move.
    let heavy = with(&subject(105.0, 1.7));
    for (i, (a, b)) in base.iter().zip(&heavy).enumerate() {
        assert_eq!(a[6..9], b[6..9], "row {i}");
        let (ea, eb) = (num(a, 24), num(b, 24));
        assert!(
            ea > 0.0 && (eb / ea - 1.5).abs() < 1e-12,
            "row {i}: {ea} {eb}"
        );
    }
    // Height: the pendulum length 0.57·h sets ω0 = √(g/l), so the XCoM (CoM + v/ω0)
    // moves; the CoM does not. A taller subject's XCoM is further ahead of the CoM.
    let tall = with(&subject(70.0, 1.9));
    let mut moved = 0;
    for (i, (a, b)) in base.iter().zip(&tall).enumerate() {
        assert_eq!(a[6..9], b[6..9], "row {i}");
        let lead = |r: &[String]| (num(r, 9) - num(r, 6)).abs();
        if lead(b) > lead(a) * 1.0001 {
            moved += 1;
        }
    }
    assert!(moved > n / 2, "{moved} of {n}");
    let _ = std::fs::remove_dir_all(&dir);
}

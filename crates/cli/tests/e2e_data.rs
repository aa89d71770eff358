//! End to end on every recording in `../shared/data/`: import → assess; one verdict per
//! sample; the output opens with poise and with the Python `mcap` package (and its CDR
//! verdicts and scene decode with `mcap-ros2-support` when installed); CSV and MCAP
//! verdicts agree,
//! for CDR verdicts (the default) on every file and JSON verdicts on the first.

mod common;

use common::*;
use poise_cli::verdict::{VERDICT_CDR, VerdictMsg, decode};

/// A verdict of either encoding, by its channel's schema.
fn verdict(m: &Msg) -> VerdictMsg<'_> {
    let enc = if m.schema == VERDICT_CDR {
        "cdr"
    } else {
        "json"
    };
    decode(enc, &m.data).expect("verdict decodes")
}

/// Python script: count the verdicts and sum their finite XCoM margins, and count the
/// scene updates and sum the x of their line points, decoding CDR with mcap-ros2-support
/// (`nodecoder` when it is not installed) and JSON with `json`.
const PY_VERDICTS: &str = r#"
import sys, json, math
from mcap.reader import make_reader
try:
    from mcap_ros2.decoder import DecoderFactory
    factories = [DecoderFactory()]
except ImportError:
    factories = []
n, total, cdr, scenes, line_x = 0, 0.0, False, 0, 0.0
with open(sys.argv[1], 'rb') as f:
    r = make_reader(f, decoder_factories=factories)
    for schema, channel, message in r.iter_messages(topics=['/poise/verdict', '/poise/scene']):
        scene = channel.topic == '/poise/scene'
        n += not scene
        scenes += scene
        if channel.message_encoding == 'cdr':
            cdr = True
            if not factories:
                continue
            m = factories[0].decoder_for('cdr', schema)(message.data)
            if scene:
                line_x += sum(p.x for e in m.entities for l in e.lines for p in l.points)
                continue
            x = m.xcom_margin
        else:
            m = json.loads(message.data)
            if scene:
                line_x += sum(p['x'] for e in m['entities'] for l in e['lines'] for p in l['points'])
                continue
            x = m['xcom_margin']
        if x is not None and math.isfinite(x):
            total += x
if factories or not cdr:
    print(n, repr(total), scenes, repr(line_x))
else:
    print(n, 'nodecoder', scenes)
"#;

/// The x of every line point of the scene updates on `/poise/scene`, summed, decoded by
/// poise (CDR through its decoder, JSON through serde_json), and their count.
fn scene_line_x(output: &[Msg]) -> (usize, f64) {
    let scenes = on(output, "/poise/scene");
    let mut sum = 0.0;
    for m in &scenes {
        if m.schema == poise_cli::assess::scene::SCENE_UPDATE_CDR {
            for e in poise_cli::assess::scene::decode_cdr(&m.data).expect("CDR scene") {
                sum += e.lines.iter().flatten().map(|p| p[0]).sum::<f64>();
            }
        } else {
            let j: serde_json::Value = serde_json::from_slice(&m.data).expect("JSON scene");
            for e in j["entities"].as_array().expect("entities") {
                for l in e["lines"].as_array().expect("lines") {
                    for p in l["points"].as_array().expect("points") {
                        sum += p["x"].as_f64().expect("x");
                    }
                }
            }
        }
    }
    (scenes.len(), sum)
}

#[test]
fn every_recording_imports_and_assesses_one_verdict_per_sample() {
    let Some(data) = data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let files = c3d_files(&data);
    assert!(
        files.len() >= 16,
        "expected the 16 C3D files, found {}",
        files.len()
    );
    let dir = tmp("e2e");
    let py = python_mcap();
    if py.is_none() {
        println!(
            "SKIPPED (python part): `python3 -c \"import mcap\"` fails; CI needs `pip install mcap` (or POISE_PYTHON=<venv python>)"
        );
    }
    for (k, f) in files.iter().enumerate() {
        let stem = f.file_stem().and_then(|s| s.to_str()).expect("name");
        let encoding = if k == 0 { "json" } else { "cdr" };
        let log = dir.join(format!("{stem}.mcap"));
        let out = dir.join(format!("{stem}.verdicts.mcap"));
        let csv = dir.join(format!("{stem}.csv"));
        let o = run(&[
            "import",
            f.to_str().expect("utf8"),
            "-o",
            log.to_str().expect("utf8"),
        ]);
        assert!(o.status.success(), "import {stem}: {}", stderr(&o));
        let o = run(&[
            "assess",
            log.to_str().expect("utf8"),
            "-o",
            out.to_str().expect("utf8"),
            "--csv",
            csv.to_str().expect("utf8"),
            "--verdict-encoding",
            encoding,
        ]);
        assert_eq!(o.status.code(), Some(0), "assess {stem}: {}", stderr(&o));

        let (input, end, _) = read_all(&log);
        assert!(end.is_complete());
        let samples = on(&input, "/markers").len();
        assert!(samples >= 1, "{stem}: no samples");
        let (output, end, skipped) = read_all(&out);
        assert!(
            end.is_complete() && skipped.is_empty(),
            "{stem}: output damaged"
        );
        let verdicts = on(&output, "/poise/verdict");
        assert_eq!(verdicts.len(), samples, "{stem}: one verdict per sample");
        let want = if encoding == "cdr" {
            VERDICT_CDR
        } else {
            "poise.Verdict"
        };
        assert!(verdicts.iter().all(|m| m.schema == want), "{stem}: {want}");
        // Same log times, in order.
        for (v, s) in verdicts.iter().zip(on(&input, "/markers")) {
            assert_eq!(
                v.log_time, s.log_time,
                "{stem}: verdict at the sample's log time"
            );
        }
        assert!(
            stderr(&o).contains(&format!("verdicts {samples:>9}")),
            "{stem}: summary counts"
        );

        // CSV and MCAP agree, row by row.
        let text = std::fs::read_to_string(&csv).expect("csv");
        let rows: Vec<&str> = text.lines().skip(1).collect();
        assert_eq!(rows.len(), samples, "{stem}: CSV rows");
        for (row, m) in rows.iter().zip(&verdicts) {
            let v = verdict(m);
            let cells: Vec<&str> = row.split(',').collect();
            assert_eq!(cells[0], m.log_time.to_string());
            assert_eq!(cells[3], v.class, "{stem}: class at {}", m.log_time);
            let parse = |s: &str| {
                if s.is_empty() {
                    None
                } else {
                    s.parse::<f64>().ok()
                }
            };
            assert_eq!(
                parse(cells[12]),
                v.xcom_margin,
                "{stem}: xcom_margin at {}",
                m.log_time
            );
            for (col, field, x) in [
                (11, "com_margin", v.com_margin),
                (13, "capture_margin", v.capture_margin),
                (16, "zmp_margin", v.zmp_margin),
                (19, "cop_margin", v.cop_margin),
            ] {
                assert_eq!(parse(cells[col]), x, "{stem}: {field} at {}", m.log_time);
            }
        }
        let xcom_sum: f64 = verdicts.iter().filter_map(|m| verdict(m).xcom_margin).sum();

        if let Some(py) = &py {
            let o = std::process::Command::new(py)
                .args(["-c", PY_VERDICTS, out.to_str().expect("utf8")])
                .output()
                .expect("python");
            assert!(o.status.success(), "python mcap on {stem}: {}", stderr(&o));
            let text = String::from_utf8_lossy(&o.stdout);
            let mut words = text.split_whitespace();
            assert_eq!(
                words.next(),
                Some(samples.to_string().as_str()),
                "{stem}: python count"
            );
            match words.next() {
                Some("nodecoder") => println!(
                    "SKIPPED (python CDR decode of {stem}): `pip install mcap-ros2-support` for it"
                ),
                Some(sum) => {
                    let sum: f64 = sum.parse().expect("python sum");
                    assert!(
                        (sum - xcom_sum).abs() <= 1e-9 * xcom_sum.abs().max(1.0),
                        "{stem}: python decodes xcom margins summing to {sum}, poise {xcom_sum}"
                    );
                    // The scene (CDR foxglove_msgs/msg/SceneUpdate, or JSON), decoded
                    // by Python on its own.
                    let (scenes, line_x) = scene_line_x(&output);
                    let py_scenes: usize = words
                        .next()
                        .and_then(|w| w.parse().ok())
                        .expect("scene count");
                    let py_x: f64 = words.next().and_then(|w| w.parse().ok()).expect("line x");
                    assert_eq!(py_scenes, scenes, "{stem}: scene updates");
                    assert!(scenes > 0 && line_x != 0.0, "{stem}: scenes with outlines");
                    assert!(
                        (py_x - line_x).abs() <= 1e-9 * line_x.abs().max(1.0),
                        "{stem}: python decodes scene line x summing to {py_x}, poise {line_x}"
                    );
                }
                None => panic!("{stem}: python printed {text}"),
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn import_normalises_units_axes_events_and_plates() {
    let Some(data) = data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let rec =
        poise_cli::import::read_c3d(&data.join("gaitalytics/treadmill_events.c3d")).expect("c3d");
    // README: 12.06 s at 100 Hz, 43 events, 55.3 kg, 1.72 m, leg 0.90 m.
    assert_eq!(rec.frames.len(), 1206);
    assert_eq!(rec.events.len(), 43);
    assert!((rec.subject.mass.expect("mass") - 55.3).abs() < 0.1);
    assert!((rec.subject.height.expect("height") - 1.72).abs() < 0.01);
    assert!((rec.subject.leg_length.expect("leg") - 0.90).abs() < 0.01);
    // Metres, z up: the ASIS markers sit about 1 m above the floor; x forward means the
    // ASIS are ahead of the PSIS, y left means the left ASIS is left of the right one.
    let col = |name: &str| rec.labels.iter().position(|l| l == name).expect(name);
    let (lasi, rasi, lpsi) = (col("LASIS"), col("RASIS"), col("LPSIS"));
    let f = &rec.frames[600];
    let (la, ra, lp) = (
        f[lasi].expect("LASIS"),
        f[rasi].expect("RASIS"),
        f[lpsi].expect("LPSIS"),
    );
    assert!((0.8..1.2).contains(&la[2]), "ASIS height {} m", la[2]);
    assert!(la[0] > lp[0], "ASIS ahead of PSIS");
    assert!(la[1] > ra[1], "left is +y");
    // Force plates: in single support (the other plate unloaded; on this split belt a
    // foot may cross onto the other belt in double support) a loaded plate's CoP lies
    // under a foot (within 0.2 m of the mean of its heel and MT2 markers), and the
    // vertical force is at most a few body weights.
    let feet = [(col("LHEE"), col("LMT2")), (col("RHEE"), col("RMT2"))];
    let mut checked = 0;
    for (i, frame) in rec.frames.iter().enumerate().step_by(10) {
        for (k, plate) in rec.forces.iter().enumerate() {
            let s = &plate[i];
            if rec
                .forces
                .iter()
                .enumerate()
                .any(|(j, p)| j != k && p[i].force.z.abs() > 50.0)
            {
                continue;
            }
            let Some(cop) = s.cop else { continue };
            if s.force.z < 300.0 {
                continue;
            }
            assert!(s.force.z < 2.5 * 55.3 * 9.81, "GRF {} N", s.force.z);
            let near = feet.iter().any(|(h, t)| match (frame[*h], frame[*t]) {
                (Some(h), Some(t)) => {
                    let (mx, my) = ((h[0] + t[0]) / 2.0, (h[1] + t[1]) / 2.0);
                    ((cop.x - mx).powi(2) + (cop.y - my).powi(2)).sqrt() < 0.2
                }
                _ => false,
            });
            assert!(
                near,
                "frame {i}: CoP ({:.3}, {:.3}) under no foot",
                cop.x, cop.y
            );
            checked += 1;
        }
    }
    assert!(checked > 50, "only {checked} loaded plate samples checked");
}

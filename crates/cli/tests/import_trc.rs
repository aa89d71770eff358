//! `poise import X.trc --mot Y.mot` end to end: a small OpenSim-style recording (Y up,
//! millimetres, the subject going towards −X) comes out in the task frame (x forward =
//! progression, y left, z up) in metres, one marker frame and one sample per plate per
//! TRC frame, the MOT's other columns as a table; and `poise assess` of the result gives
//! one verdict per frame.
//!
//! Axes worked by hand: up is the axis along which the pelvis sits above the feet (+Y),
//! forward the horizontal axis of ASIS − PSIS (−X: the ASIS are 150 mm further towards
//! −X than the PSIS), left = up × forward = Y × (−X) = +Z. So task (x, y, z) =
//! (−X, +Z, +Y) / 1000 for markers; MOT forces and points (N, m) take the same signed
//! permutation without the scale.

mod common;

use common::*;
use poise_cli::schema::{ForceSample, MarkerFrame};

/// TRC frames (100 Hz, t = 0 … 0.19 s).
const N: usize = 20;
/// MOT rows (200 Hz, t = 0 … 0.2 s): two per TRC frame, one more at the end.
const MOT_ROWS: usize = 41;
const LABELS: [&str; 8] = [
    "LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE", "RHEE", "RTOE",
];

/// Source coordinates (mm; X backward, Y up, Z left) of each marker in frame `i`: the
/// pelvis centre is at X = 1000 − 2i (2 mm per frame towards −X, 0.2 m/s), feet flat on
/// the floor (heels X = 1050, toes X = 850, Z = ±100). Frame 7 has no RTOE.
fn source(label: &str, i: usize) -> Option<[f64; 3]> {
    let xp = 1000.0 - 2.0 * i as f64;
    Some(match label {
        "LASI" => [xp - 100.0, 950.0, 120.0],
        "RASI" => [xp - 100.0, 950.0, -120.0],
        "LPSI" => [xp + 50.0, 960.0, 50.0],
        "RPSI" => [xp + 50.0, 960.0, -50.0],
        "LHEE" => [1050.0, 60.0, 100.0],
        "LTOE" => [850.0, 40.0, 100.0],
        "RHEE" => [1050.0, 60.0, -100.0],
        "RTOE" if i == 7 => return None,
        "RTOE" => [850.0, 40.0, -100.0],
        _ => unreachable!(),
    })
}

/// The TRC text: the 5 header lines, then one tab-separated row per frame (an empty
/// cell is a missing coordinate).
fn trc() -> String {
    let mut s = String::from(
        "PathFileType\t4\t(X/Y/Z)\twalk.trc\n\
         DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n",
    );
    s += &format!("100\t100\t{N}\t8\tmm\t100\t1\t{N}\n");
    s += "Frame#\tTime";
    for l in LABELS {
        s += &format!("\t{l}\t\t");
    }
    s += "\n\t";
    for k in 1..=LABELS.len() {
        s += &format!("\tX{k}\tY{k}\tZ{k}");
    }
    s += "\n\n"; // OpenSim writes an empty line before the data.
    for i in 0..N {
        s += &format!("{}\t{:.2}", i + 1, i as f64 * 0.01);
        for l in LABELS {
            match source(l, i) {
                Some(p) => s += &format!("\t{}\t{}\t{}", p[0], p[1], p[2]),
                None => s += "\t\t\t",
            }
        }
        s += "\n";
    }
    s
}

/// The MOT text. Plate 1 (`ground_force_*`, under the right foot): force (10, 300 + k, 0)
/// N, point (0.95, 0, −0.1) m; plate 2 (`1_ground_force_*`, left foot): force
/// (0, 400, −5) N, point (0.95, 0, 0.1) m; torques 0; `knee_angle_r` = k degrees, row k.
fn mot() -> String {
    let mut s = String::from(
        "walk.mot\nversion=1\nnRows=41\nnColumns=20\ninDegrees=yes\nendheader\n\
         time\tground_force_vx\tground_force_vy\tground_force_vz\tground_force_px\tground_force_py\tground_force_pz\t\
         1_ground_force_vx\t1_ground_force_vy\t1_ground_force_vz\t1_ground_force_px\t1_ground_force_py\t1_ground_force_pz\t\
         ground_torque_x\tground_torque_y\tground_torque_z\t1_ground_torque_x\t1_ground_torque_y\t1_ground_torque_z\tknee_angle_r\n",
    );
    for k in 0..MOT_ROWS {
        s += &format!(
            "{:.3}\t10\t{}\t0\t0.95\t0\t-0.1\t0\t400\t-5\t0.95\t0\t0.1\t0\t0\t0\t0\t0\t0\t{k}\n",
            k as f64 * 0.005,
            300 + k
        );
    }
    s
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn trc_and_mot_import_to_the_task_frame_and_assess_one_verdict_per_frame() {
    let dir = tmp("import-trc");
    let (trc_path, mot_path, out) = (
        dir.join("walk.trc"),
        dir.join("walk.mot"),
        dir.join("walk.mcap"),
    );
    std::fs::write(&trc_path, trc()).unwrap();
    std::fs::write(&mot_path, mot()).unwrap();
    let o = run(&[
        "import",
        trc_path.to_str().unwrap(),
        "--mot",
        mot_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("20 frames at 100 Hz, 8 markers, 2 force plates")
            && err.contains("axes x=-X y=+Z z=+Y"),
        "{err}"
    );

    let (msgs, _, _) = read_all(&out);
    let frames: Vec<MarkerFrame> = on(&msgs, "/markers")
        .iter()
        .map(|m| serde_json::from_slice(&m.data).unwrap())
        .collect();
    assert_eq!(frames.len(), N);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f.timestamp.to_nanos(), i as u64 * 10_000_000, "frame {i}");
        assert_eq!(f.markers.len(), LABELS.len());
        for (m, l) in f.markers.iter().zip(LABELS) {
            assert_eq!(m.name, l);
            let got = m.position.map(|p| [p.x, p.y, p.z]);
            let want = source(l, i).map(|p| [-p[0] / 1000.0, p[2] / 1000.0, p[1] / 1000.0]);
            match (got, want) {
                (Some(g), Some(w)) => assert!(close(g, w), "frame {i} {l}: {g:?} vs {w:?}"),
                (g, w) => assert_eq!(g, w, "frame {i} {l}"),
            }
        }
    }
    // By hand, frame 0: LASI (900, 950, 120) mm -> (-0.9, 0.12, 0.95) m; LHEE (1050, 60,
    // 100) -> (-1.05, 0.1, 0.06); RTOE (850, 40, -100) -> (-0.85, -0.1, 0.04).
    let at = |i: usize, k: usize| {
        let p = frames[i].markers[k].position.unwrap();
        [p.x, p.y, p.z]
    };
    assert!(close(at(0, 0), [-0.9, 0.12, 0.95]));
    assert!(close(at(0, 4), [-1.05, 0.1, 0.06]));
    assert!(close(at(0, 7), [-0.85, -0.1, 0.04]));
    assert!(
        frames[7].markers[7].position.is_none(),
        "frame 7 RTOE is missing"
    );
    // Progression is +x: LASI x -0.9 at frame 0, -0.9 + 19 * 0.002 = -0.862 at frame 19.
    assert!(close(at(19, 0), [-0.862, 0.12, 0.95]));
    // The heel is behind the toe (x smaller) and above the floor: forward and up right.
    assert!(at(0, 4)[0] < at(0, 5)[0] && at(0, 4)[2] > 0.0);

    // Plates: one sample per TRC frame, from the MOT row nearest in time (row 2i).
    for (topic, plate) in [("/force/1", 1), ("/force/2", 2)] {
        let samples: Vec<ForceSample> = on(&msgs, topic)
            .iter()
            .map(|m| serde_json::from_slice(&m.data).unwrap())
            .collect();
        assert_eq!(samples.len(), N, "{topic}");
        for (i, s) in samples.iter().enumerate() {
            assert_eq!(s.plate, plate);
            assert_eq!(s.timestamp.to_nanos(), i as u64 * 10_000_000, "{topic} {i}");
            let f = [s.force.x, s.force.y, s.force.z];
            let cop = s
                .cop
                .map(|c| [c.x, c.y, c.z])
                .expect("loaded plate has a CoP");
            // Plate 1, frame i: source force (10, 300 + 2i, 0) N -> (-10, 0, 300 + 2i);
            // point (0.95, 0, -0.1) m -> (-0.95, -0.1, 0). Plate 2: (0, 400, -5) N ->
            // (0, -5, 400); point (0.95, 0, 0.1) m -> (-0.95, 0.1, 0).
            let (wf, wc) = if plate == 1 {
                ([-10.0, 0.0, 300.0 + 2.0 * i as f64], [-0.95, -0.1, 0.0])
            } else {
                ([0.0, -5.0, 400.0], [-0.95, 0.1, 0.0])
            };
            assert!(close(f, wf), "{topic} {i}: {f:?}");
            assert!(close(cop, wc), "{topic} {i}: {cop:?}");
        }
    }
    // Frame 3, plate 1, by hand: MOT row 6 (t = 0.030 s), vy = 306 N -> z = 306.
    let p1: ForceSample = serde_json::from_slice(&on(&msgs, "/force/1")[3].data).unwrap();
    assert!((p1.force.z - 306.0).abs() < 1e-12);
    // The other MOT column, every row, in degrees as the header says.
    let table = on(&msgs, "/mot_deg");
    assert_eq!(table.len(), MOT_ROWS);
    let row: serde_json::Value = serde_json::from_slice(&table[5].data).unwrap();
    assert_eq!(row["values"]["knee_angle_r"], 5.0, "{row}");

    // Assessed: one verdict per TRC frame, at the frame's time.
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), N, "{err}");
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r[0], (i as u64 * 10_000_000).to_string(), "row {i}");
    }
    // The plates are read: the measured CoP (cop_x, column 17) is between the feet,
    // x = -0.95 (both plates' points), in every verdict with a sample.
    let cops: Vec<f64> = rows.iter().filter_map(|r| r[17].parse().ok()).collect();
    assert!(!cops.is_empty(), "{text}");
    assert!(cops.iter().all(|x| (x + 0.95).abs() < 1e-9), "{cops:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_mot_without_torque_columns_still_gives_plates_to_assess() {
    // No `*_torque_*` columns: the imported moment is NaN, written as JSON null; assess
    // does not use the moment and must still read force and CoP (it dropped every plate
    // message as undecodable before).
    let dir = tmp("import-trc-no-torque");
    let (trc_path, mot_path, out, csv) = (
        dir.join("walk.trc"),
        dir.join("walk.mot"),
        dir.join("walk.mcap"),
        dir.join("v.csv"),
    );
    std::fs::write(&trc_path, trc()).unwrap();
    let mut mot = String::from(
        "walk.mot\nendheader\ntime\tground_force_vx\tground_force_vy\tground_force_vz\t\
         ground_force_px\tground_force_py\tground_force_pz\n",
    );
    for k in 0..MOT_ROWS {
        mot += &format!(
            "{:.3}\t10\t{}\t0\t0.95\t0\t-0.1\n",
            k as f64 * 0.005,
            300 + k
        );
    }
    std::fs::write(&mot_path, mot).unwrap();
    let o = run(&[
        "import",
        trc_path.to_str().unwrap(),
        "--mot",
        mot_path.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "assess",
        out.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(!err.contains("undecodable force-plate"), "{err}");
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<Vec<&str>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    assert_eq!(rows.len(), N);
    // One plate, its point (0.95, 0, -0.1) m -> CoP (-0.95, -0.1).
    let cops: Vec<(f64, f64)> = rows
        .iter()
        .filter_map(|r| Some((r[17].parse().ok()?, r[18].parse().ok()?)))
        .collect();
    assert!(!cops.is_empty(), "{text}");
    assert!(
        cops.iter()
            .all(|(x, y)| (x + 0.95).abs() < 1e-9 && (y + 0.1).abs() < 1e-9),
        "{cops:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

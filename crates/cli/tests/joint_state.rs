//! `sensor_msgs/msg/JointState` → poise-ik forward kinematics → verdicts.
//!
//! Known poses are described pelvis-rooted (poise-ik's 14-DOF `Biped::fk` from a fixed
//! pelvis pose, an FK path independent of the floating-support model the CLI uses), with
//! each stance leg held still while it supports, so the support foot is truly fixed and
//! the floating-support model must reproduce the same world frames, through a support
//! switch.

mod common;

use common::*;
use nalgebra::Vector3;
use poise_cli::cdr::{CdrWriter, encode_joint_state};
use poise_cli::joints::{JOINT_NAMES, JointInput, JointSettings};
use poise_cli::mcap_io::{Compression, McapOut};
use poise_cli::schema;
use poise_ik::{Biped, Pose, SegmentMasses, whole_body_com};

const RATE: f64 = 100.0;
const N: usize = 200;

/// Standing leg: knee 0.3, hip and ankle pitch −0.15 (pelvis upright, foot flat).
const STAND: [f64; 6] = [0.0, 0.0, -0.15, 0.3, -0.15, 0.0];
/// Lifted leg: hip flexed, knee bent, turned out a little (no roll, so the sole's edges
/// do not touch the ground before the whole sole does).
const LIFT: [f64; 6] = [0.05, 0.0, -0.55, 1.1, -0.3, 0.0];

/// Smooth 0 → 1 over [a, b] (cycloid), and its rate, per s.
fn blend(t: f64, a: f64, b: f64) -> (f64, f64) {
    let u = ((t - a) / (b - a)).clamp(0.0, 1.0);
    let w = std::f64::consts::TAU;
    let inside = (0.0..1.0).contains(&u) && u > 0.0;
    (
        u - (w * u).sin() / w,
        if inside {
            (1.0 - (w * u).cos()) / (b - a)
        } else {
            0.0
        },
    )
}

/// Angles and rates at `t`: phase 1 (t < 1 s) left stands, the right foot comes down from
/// lifted to standing; phase 2 the right stands, the left lifts.
fn pose(t: f64) -> ([f64; 12], [f64; 12]) {
    let (a, da) = blend(t, 0.0, 0.9);
    let (b, db) = blend(t, 1.0, 1.9);
    let mut q = [0.0; 12];
    let mut qd = [0.0; 12];
    for k in 0..6 {
        q[k] = STAND[k] + (LIFT[k] - STAND[k]) * b;
        qd[k] = (LIFT[k] - STAND[k]) * db;
        q[6 + k] = LIFT[k] + (STAND[k] - LIFT[k]) * a;
        qd[6 + k] = (STAND[k] - LIFT[k]) * da;
    }
    // The right leg's roll and yaw mirror the left's.
    for k in [0, 1, 5] {
        q[6 + k] = -q[6 + k];
        qd[6 + k] = -qd[6 + k];
    }
    (q, qd)
}

fn biped_joints(q: &[f64; 12]) -> poise_ik::BipedJoints {
    poise_cli::joints::biped_joints(q)
}

/// The fixed pelvis pose: the left foot standing flat, its sole centre at the origin
/// (the CLI's world convention for the first support foot).
fn pelvis(b: &Biped) -> Pose {
    let joints = biped_joints(&pose(0.0).0);
    let sole = 0.5 * (b.segments.l7 - b.segments.heel);
    let meta = Pose::from_translation(Vector3::new(-sole, 0.0, 0.0));
    meta.compose(
        &b.meta_in_pelvis(poise_ik::Side::Left, &joints.left)
            .inverse(),
    )
}

/// Expected CoM and (left, right) extrapolated CoPs at `t`, pelvis-rooted FK.
fn expected(b: &Biped, m: &SegmentMasses, t: f64) -> (Vector3<f64>, [Vector3<f64>; 2]) {
    let f = b.fk(&pelvis(b), &biped_joints(&pose(t).0));
    let cop = |l: &poise_ik::LegFrames| (l.heel.translation + l.toe.translation) * 0.5;
    (whole_body_com(b, m, &f), [cop(&f.left), cop(&f.right)])
}

/// The JointState of pose time `t`, stamped `stamp_ns`, each value times `scale`.
fn message(w: &mut CdrWriter, t: f64, stamp_ns: u64, names: &[&str], scale: &[f64; 12]) -> Vec<u8> {
    let (q, qd) = pose(t);
    let q: Vec<f64> = q.iter().zip(scale).map(|(v, s)| v * s).collect();
    let qd: Vec<f64> = qd.iter().zip(scale).map(|(v, s)| v * s).collect();
    encode_joint_state(w, stamp_ns, "", names, &q, &qd, &[]);
    w.bytes().to_vec()
}

/// Largest CoM/CoP error (m) over all samples and over those after the support switch,
/// and the largest CoM-velocity error (m/s), with `settings`.
fn round_trip(settings: &JointSettings) -> (f64, f64, f64) {
    let subject = poise::Subject::default();
    let mut input = JointInput::new(settings, &subject);
    let b = input.model().expect("model").biped;
    let m = SegmentMasses::winter(subject.height, subject.mass).unwrap();
    let mut w = CdrWriter::default();
    let (mut all, mut after, mut vel) = (0.0f64, 0.0f64, 0.0f64);
    for i in 0..N {
        let t = i as f64 / RATE;
        let bytes = message(
            &mut w,
            t,
            (t * 1e9).round() as u64,
            &JOINT_NAMES,
            &[1.0; 12],
        );
        let (s, _) = input.sample(&bytes, 0).expect("sample");
        assert!((s.t - t).abs() < 1e-9);
        let (com, cops) = expected(&b, &m, t);
        let mut e = (s.com - com).amax();
        for (foot, cop) in s.feet.iter().zip(cops) {
            e = e.max((foot.cop - cop).amax());
        }
        all = all.max(e);
        // CoM velocity from the rates through the CoM Jacobian against a central difference.
        let h = 1e-6;
        let fd = (expected(&b, &m, t + h).0 - expected(&b, &m, t - h).0) / (2.0 * h);
        let ev = (s.com_velocity.expect("rates given") - fd).amax();
        if input.state().expect("state").support.side == poise_ik::Side::Right {
            after = after.max(e);
            vel = vel.max(ev);
        } else if t < 1.0 {
            vel = vel.max(ev);
        }
    }
    let state = input.state().expect("state");
    assert_eq!(
        state.support.side,
        poise_ik::Side::Right,
        "support passed to the right foot"
    );
    (all, after, vel)
}

#[test]
fn joint_state_gives_the_pelvis_rooted_fk_back_through_a_support_switch() {
    // A switch threshold below the test's resolution: exact everywhere.
    let tight = JointSettings {
        switch_hysteresis: 1e-10,
        ..JointSettings::default()
    };
    let (all, _, vel) = round_trip(&tight);
    eprintln!("hysteresis 1e-10 m: max |Δ| CoM/CoP {all:.3e} m, CoM velocity {vel:.3e} m/s");
    assert!(all <= 1e-9, "position residual {all}");
    assert!(vel <= 1e-6, "velocity residual {vel}");
    // The default 1 mm: while the lifting foot is still the base (until the other would
    // sink 1 mm) the frames are off by a few mm; exact again once re-based onto the
    // standing foot's pose from before the ambiguity.
    let (all, after, vel) = round_trip(&JointSettings::default());
    eprintln!(
        "hysteresis 1 mm: max |Δ| {all:.3e} m, after the switch {after:.3e} m, velocity {vel:.3e} m/s"
    );
    assert!(
        all <= 5e-3 && after <= 1e-9 && vel <= 1e-6,
        "{all} {after} {vel}"
    );
}

fn write_log(path: &std::path::Path, names: &[&str], scale: &[f64; 12], damage: bool) {
    let mut out = McapOut::create(path, Compression::Lz4).unwrap();
    let ch = out
        .channel(
            "/joint_states",
            schema::ROS_JOINT_STATE,
            "ros2msg",
            schema::ROS_JOINT_STATE_MSG.as_bytes(),
            "cdr",
        )
        .unwrap();
    let mut w = CdrWriter::default();
    for i in 0..N {
        let t = 1.0 + i as f64 / RATE;
        let ns = (t * 1e9).round() as u64;
        let bytes = if damage && i == 50 {
            // right_knee left out
            let mut n: Vec<&str> = names.to_vec();
            n.retain(|x| *x != "right_knee");
            let (q, _) = pose(t - 1.0);
            let q: Vec<f64> = (0..12).filter(|k| *k != 9).map(|k| q[k]).collect();
            encode_joint_state(&mut w, ns, "", &n, &q, &[], &[]);
            w.bytes().to_vec()
        } else if damage && i == 80 {
            let (mut q, _) = pose(t - 1.0);
            q[1] = f64::NAN;
            encode_joint_state(&mut w, ns, "", names, &q, &[], &[]);
            w.bytes().to_vec()
        } else {
            message(&mut w, t - 1.0, ns, names, scale)
        };
        out.write(ch, ns, &bytes).unwrap();
    }
    out.finish().unwrap();
}

fn csv_rows(path: &std::path::Path) -> Vec<Vec<String>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect()
}

#[test]
fn assess_reads_joint_states_and_names_what_is_missing() {
    let dir = tmp("joint-state");
    let log = dir.join("joints.mcap");
    write_log(&log, &JOINT_NAMES, &[1.0; 12], true);
    let csv = dir.join("v.csv");
    let o = run(&[
        "assess",
        log.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let rows = csv_rows(&csv);
    assert_eq!(rows.len(), N, "one verdict per JointState");
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(
        text.contains("joint `right_knee` missing from name[]"),
        "{text}"
    );
    assert!(text.contains("joint `left_hip_roll` angle is NaN"));
    let invalid = rows.iter().filter(|r| r[3] == "invalid_input").count();
    assert_eq!(invalid, 2, "only the damaged messages are invalid");
    let err = stderr(&o);
    assert!(
        err.contains("right_knee"),
        "the summary names the joint: {err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_subject_file_maps_names_and_signs() {
    let dir = tmp("joint-map");
    let plain = dir.join("plain.mcap");
    let renamed = dir.join("renamed.mcap");
    write_log(&plain, &JOINT_NAMES, &[1.0; 12], false);
    // A robot's own names, and its left knee counted the other way round.
    let names: Vec<String> = JOINT_NAMES.iter().map(|n| format!("j_{n}")).collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    let mut scale = [1.0; 12];
    scale[3] = -1.0;
    write_log(&renamed, &names, &scale, false);
    let mut toml = String::from("[joints.names]\n");
    for n in JOINT_NAMES {
        if n == "left_knee" {
            toml += "left_knee = { name = \"j_left_knee\", sign = -1.0 }\n";
        } else {
            toml += &format!("{n} = \"j_{n}\"\n");
        }
    }
    let subject = dir.join("robot.toml");
    std::fs::write(&subject, toml).unwrap();
    let (a, b) = (dir.join("a.csv"), dir.join("b.csv"));
    let o = run(&[
        "assess",
        plain.to_str().unwrap(),
        "-q",
        "--csv",
        a.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run(&[
        "assess",
        renamed.to_str().unwrap(),
        "-q",
        "--subject",
        subject.to_str().unwrap(),
        "--csv",
        b.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let (ra, rb) = (csv_rows(&a), csv_rows(&b));
    assert_eq!(ra.len(), N);
    // Same verdicts and CoM (columns 3.. : class, reason, phase, com…); the source differs.
    for (x, y) in ra.iter().zip(&rb) {
        assert_eq!(x[3..], y[3..]);
    }
    // Without the mapping every sample names the first joint it cannot find.
    let o = run(&[
        "assess",
        renamed.to_str().unwrap(),
        "-q",
        "--csv",
        b.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(
        std::fs::read_to_string(&b)
            .unwrap()
            .contains("joint `left_hip_yaw` missing")
    );
    // An unknown joint in the mapping is refused, naming it.
    std::fs::write(&subject, "[joints.names]\nleft_elbow = \"x\"\n").unwrap();
    let o = run(&[
        "assess",
        renamed.to_str().unwrap(),
        "-q",
        "--subject",
        subject.to_str().unwrap(),
    ]);
    assert_ne!(o.status.code(), Some(0));
    assert!(stderr(&o).contains("left_elbow"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

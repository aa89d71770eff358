//! `poise generate` turns the shipped footstep plan into a walk that `poise assess` reads.

mod common;

use common::*;

#[test]
fn generated_walk_tracks_its_zmp_reference_and_assesses() {
    let dir = tmp("generate");
    let walk = dir.join("walk.mcap");
    let csv = dir.join("walk.csv");
    let plan = repo().join("examples/walk_plan.toml");
    let o = run(&[
        "generate",
        plan.to_str().unwrap(),
        "-o",
        walk.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("csv");
    // The shipped plan's biped (1.50 m, 50° ankles) reaches the 0.8 m CoM: the IK tracks
    // every sample, never stopped by a joint limit.
    let header = text.lines().next().expect("header");
    let status = col(header, "ik_status");
    let untracked = text
        .lines()
        .skip(1)
        .filter(|l| l.split(',').nth(status) != Some("tracking"))
        .count();
    assert_eq!(untracked, 0, "samples whose IK does not track the plan");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        // The IK status column is text.
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    // 2 s stand + 11 × 0.8 s of steps + 2 s stand, at 200 Hz (plan: 10 steps, SS 0.7, DS 0.1).
    assert!((2400..2450).contains(&rows.len()), "{} samples", rows.len());
    // Preview control: the model ZMP follows the reference within a few cm, and the CoM
    // ends between the last two footsteps, at 9 × 0.3 = 2.7 m and 10 × 0.3 = 3.0 m, i.e.
    // at x = 2.85 m, y = 0 (worked from the plan).
    let worst = rows
        .iter()
        .map(|r| ((r[5] - r[7]).powi(2) + (r[6] - r[8]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(worst < 0.05, "ZMP tracking error {worst} m");
    let last = rows.last().unwrap();
    assert!(
        (last[1] - 2.85).abs() < 0.02 && last[2].abs() < 0.02,
        "final CoM ({}, {})",
        last[1],
        last[2]
    );
    let o = run(&[
        "assess",
        walk.to_str().unwrap(),
        "-q",
        "--csv",
        dir.join("v.csv").to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let v = std::fs::read_to_string(dir.join("v.csv")).unwrap();
    assert_eq!(
        v.lines().count() - 1,
        rows.len(),
        "one verdict per generated sample"
    );
    assert!(
        !v.contains("invalid_input"),
        "every generated sample is assessable"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Column index by header name.
fn col(header: &str, name: &str) -> usize {
    header
        .split(',')
        .position(|c| c == name)
        .unwrap_or_else(|| panic!("column {name}"))
}

fn generate_csv(
    dir: &std::path::Path,
    plan: &std::path::Path,
    primary: &str,
) -> (String, Vec<Vec<String>>, String) {
    let walk = dir.join("walk.mcap");
    let csv = dir.join("walk.csv");
    let o = run(&[
        "generate",
        plan.to_str().unwrap(),
        "-o",
        walk.to_str().unwrap(),
        "--csv",
        csv.to_str().unwrap(),
        "--primary",
        primary,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&csv).expect("csv");
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_owned();
    let rows = lines
        .map(|l| l.split(',').map(str::to_owned).collect())
        .collect();
    (header, rows, stderr(&o))
}

#[test]
fn generated_joints_reproduce_the_plan_through_fk_within_the_limits() {
    use poise_cli::joints::{JOINT_NAMES, JointInput, JointSettings};
    let dir = tmp("generate-joints");
    // A constant-height walk within reach of the default 1.70 m biped with flat feet:
    // CoM at 0.9 m, 0.25 m steps, ankles that dorsiflex to 45° (robot-like; the human 20°
    // keeps a flat-footed CoM above ≈ 0.96 m).
    let plan = dir.join("plan.toml");
    std::fs::write(
        &plan,
        "steps = 6\nstep_length = 0.25\nstep_width = 0.2\nfirst = \"right\"\ndt = 0.005\ncom_height = 0.9\ndorsiflexion = 45.0\n[timing]\nsingle_support = 0.7\ndouble_support = 0.1\ninitial_stand = 2.0\nfinal_stand = 1.0\n",
    )
    .unwrap();
    let (header, rows, err) = generate_csv(&dir, &plan, "joints");
    assert!(err.contains("IK: max residual"), "{err}");
    let f = |r: &Vec<String>, name: &str| -> f64 { r[col(&header, name)].parse().unwrap() };
    // The joints through the CLI's own JointState FK (exact switch threshold), against the
    // plan's CoM (x, y from the preview controller, z = com_height) and sole centres.
    let settings = JointSettings {
        switch_hysteresis: 1e-10,
        ..JointSettings::default()
    };
    let mut input = JointInput::new(&settings, &poise::Subject::default());
    let mut limits = input.model().unwrap().biped.limits;
    limits.left.ankle_pitch.lower = -45f64.to_radians();
    limits.right.ankle_pitch.lower = -45f64.to_radians();
    let lim: Vec<poise_ik::JointLimit> = limits.left.to_array()[..6]
        .iter()
        .chain(&limits.right.to_array()[..6])
        .copied()
        .collect();
    let (mut worst, mut worst_ik, mut shift) = (0.0f64, 0.0f64, None);
    for r in &rows {
        let mut q = [0.0; 12];
        for (k, n) in JOINT_NAMES.iter().enumerate() {
            q[k] = f(r, n);
            assert!(
                q[k] >= lim[k].lower && q[k] <= lim[k].upper,
                "{n} = {} outside its limits",
                q[k]
            );
        }
        let (s, _) = input.from_angles(f(r, "t"), &q, None).expect("sample");
        let planned = [
            nalgebra::Vector3::new(f(r, "left_x"), f(r, "left_y"), f(r, "left_z")),
            nalgebra::Vector3::new(f(r, "right_x"), f(r, "right_y"), f(r, "right_z")),
        ];
        // The JointState world puts the first support foot's sole centre at the origin;
        // the plan's world has it at its footstep.
        let d = *shift.get_or_insert_with(|| {
            let side = usize::from(input.state().unwrap().support.side == poise_ik::Side::Right);
            planned[side] - s.feet[side].cop
        });
        let com = nalgebra::Vector3::new(f(r, "com_x"), f(r, "com_y"), 0.9);
        worst = worst.max((s.com + d - com).amax());
        for (foot, p) in s.feet.iter().zip(planned) {
            worst = worst.max((foot.cop + d - p).amax());
        }
        worst_ik = worst_ik.max(f(r, "ik_residual_m"));
    }
    eprintln!(
        "generated joints through FK vs plan: max {worst:.3e} m (IK's own residual {worst_ik:.3e} m) over {} samples",
        rows.len()
    );
    assert!(
        worst <= 1e-9,
        "FK of the generated joints misses the plan by {worst} m"
    );
    // `poise assess` through the JointState path: one verdict per sample, none invalid.
    let v = dir.join("v.csv");
    let o = run(&[
        "assess",
        dir.join("walk.mcap").to_str().unwrap(),
        "--csv",
        v.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let verdicts = std::fs::read_to_string(&v).unwrap();
    assert_eq!(
        verdicts.lines().count() - 1,
        rows.len(),
        "one verdict per sample"
    );
    assert!(
        verdicts
            .lines()
            .skip(1)
            .all(|l| l.contains("/joint_states")),
        "judged from the joints"
    );
    assert!(
        !verdicts.contains("invalid_input"),
        "every sample assessable"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn an_unreachable_plan_reports_the_ik_status_instead_of_failing() {
    let dir = tmp("generate-unreachable");
    let plan = dir.join("long.toml");
    std::fs::write(
        &plan,
        "steps = 4\nstep_length = 1.2\nstep_width = 0.2\ndt = 0.01\ncom_height = 0.8\n[timing]\nsingle_support = 0.7\ndouble_support = 0.1\ninitial_stand = 1.6\nfinal_stand = 1.0\n",
    )
    .unwrap();
    let (header, rows, err) = generate_csv(&dir, &plan, "body");
    let status = col(&header, "ik_status");
    let residual = col(&header, "ik_residual_m");
    let bad: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[residual].parse::<f64>().unwrap() > 1e-3)
        .collect();
    assert!(
        !bad.is_empty(),
        "1.2 m steps are out of reach of a 1.70 m biped"
    );
    assert!(
        bad.iter().any(|r| r[status] != "tracking"),
        "the status says why"
    );
    assert!(err.contains("samples above"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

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
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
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

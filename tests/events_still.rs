//! A subject standing still (or swaying slowly) gets no gait events from any of the three
//! detectors, through the whole marker front end: synthetic markers on two loaded
//! plates, and each Schreiber-Moissenet static trial held for 2 s (its one frame repeated
//! with marker noise).
#![allow(missing_docs)]

mod common;

use nalgebra::{Vector2, Vector3};
use poise::{
    FrontEndSettings, GaitEvent, MAX_PLATES, MarkerFrontEnd, MarkerMap, PlateSample, Preset,
};

/// A deterministic noise in [-1, 1].
fn noise(k: u64) -> f64 {
    let r = k
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1_442_695_040_888_963_407);
    (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

/// Runs `frames` frames at `rate` Hz; `frame(k)` gives the markers (m) and plates.
fn events(
    labels: &[&str],
    rate: f64,
    frames: u32,
    frame: impl Fn(u32) -> (Vec<[f64; 3]>, [Option<PlateSample>; MAX_PLATES]),
) -> Vec<GaitEvent> {
    let map = MarkerMap::resolve(Preset::Any, labels.iter().copied());
    let mut front = MarkerFrontEnd::new(FrontEndSettings::default(), map, rate).expect("front end");
    let mut all = Vec::new();
    for k in 0..frames {
        let (m, p) = frame(k);
        all.extend(
            front
                .push(f64::from(k) / rate, &m, &p)
                .events
                .iter()
                .copied(),
        );
    }
    all
}

const LABELS: [&str; 8] = [
    "LASI", "RASI", "LPSI", "RPSI", "LHEE", "LTOE", "RHEE", "RTOE",
];

/// Standing markers (m, x forward, y left, z up), the pelvis shifted by `sway` along x
/// and every coordinate by `jitter(i)` (i: coordinate index).
fn standing(sway: f64, jitter: impl Fn(u64) -> f64) -> Vec<[f64; 3]> {
    let base = [
        [0.12 + sway, 0.12, 1.00],
        [0.12 + sway, -0.12, 1.00],
        [-0.08 + sway, 0.05, 1.03],
        [-0.08 + sway, -0.05, 1.03],
        [-0.05, 0.10, 0.03],
        [0.15, 0.10, 0.03],
        [-0.05, -0.10, 0.03],
        [0.15, -0.10, 0.03],
    ];
    let mut i = 0;
    base.map(|p| {
        p.map(|x| {
            i += 1;
            x + jitter(i)
        })
    })
    .to_vec()
}

/// Both feet on their own plate, 350 N each, CoP under the foot.
fn plates(k: u32) -> [Option<PlateSample>; MAX_PLATES] {
    let mut p = [None; MAX_PLATES];
    for (i, y) in [0.10, -0.10].into_iter().enumerate() {
        p[i] = Some(PlateSample {
            force: Vector3::new(0.0, 0.0, 350.0 + 5.0 * noise(u64::from(k) * 8 + i as u64)),
            cop: Vector2::new(0.03, y),
        });
    }
    p
}

/// The pelvis's forward shift (m) at frame k.
type Sway = fn(u32) -> f64;

#[test]
fn standing_still_on_plates_gives_no_events() {
    // 2 s at 100 Hz (the still log of the audit: 24 Zeni events before the prominence
    // test), then 60 s: exact, with 2 mm of marker noise, and swaying ±3 cm every 6 s.
    let cases: [(&str, u32, Sway, f64); 4] = [
        ("exact 2 s", 200, |_| 0.0, 0.0),
        ("2 mm noise 2 s", 200, |_| 0.0, 0.002),
        ("2 mm noise 60 s", 6000, |_| 0.0, 0.002),
        (
            "sway 60 s",
            6000,
            |k| 0.03 * (2.0 * core::f64::consts::PI * f64::from(k) / 600.0).sin(),
            0.002,
        ),
    ];
    for (name, n, sway, amp) in cases {
        let ev = events(&LABELS, 100.0, n, |k| {
            let m = standing(sway(k), |i| amp * noise(u64::from(k) * 64 + i));
            (m, plates(k))
        });
        println!("{name}: {} events", ev.len());
        assert!(ev.is_empty(), "{name}: {ev:?}");
    }
}

#[test]
fn static_trials_held_for_two_seconds_give_no_events() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    for id in ["2014001", "2014007", "2015032", "2015043"] {
        let t = common::load(&d.join(format!("schreiber_moissenet_2019/{id}_ST.c3d")));
        let labels: Vec<&str> = t.labels.iter().map(String::as_str).collect();
        let ev = events(&labels, t.rate, (2.0 * t.rate) as u32, |k| {
            let m = t.frames[0]
                .iter()
                .enumerate()
                .map(|(c, p)| {
                    let mut i = 0;
                    p.map(|x| {
                        i += 1;
                        x + 0.001 * noise(u64::from(k) * 1024 + c as u64 * 3 + i)
                    })
                })
                .collect();
            (m, t.plates[0])
        });
        println!("{id}_ST held 2 s, 1 mm noise: {} events", ev.len());
        assert!(ev.is_empty(), "{id}: {ev:?}");
    }
}

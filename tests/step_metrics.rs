//! Step metrics (length, width, duration, double-support share) on every C3D in
//! `../shared/data/` with annotated gait events. Run with `--nocapture` for the per-file
//! table.
//!
//! Every step is a walking step: length 0.2–1.0 m, width 0–0.35 m, double-support share
//! 0–0.5, and, when it ends at an annotated foot strike, duration 0.3–0.9 s (a step the
//! annotations do not confirm may span a missed or extra event: counted in the table's
//! `odd` column, e.g. a 0.24 s step on 2014001_C5_01). Where at least [`MIN_MATCHED`] detected steps end within
//! [`MATCH`] of an annotated foot strike of the same foot, their durations (against the
//! interval between consecutive annotated foot strikes of alternate feet) and
//! double-support shares (previous annotated foot strike to this foot's annotated foot
//! off) are checked. The steps come from the heel/toe detector's events, so they carry
//! its errors (foot-strike median 10–40 ms on these files, tests/real_data.rs): a
//! duration is within [`DURATION`], a share within [`SHARE`], the median duration error
//! within [`MEDIAN_DURATION`].
#![allow(missing_docs)]

mod common;

use poise::{FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Side, StepMetrics};

/// A detected foot strike this close to an annotated one is the same (s).
const MATCH: f64 = 0.05;
/// Files with fewer matched steps are only range-checked.
const MIN_MATCHED: usize = 4;
/// Largest duration error (s): two events' errors, ten frames at 100 Hz (and rounding).
const DURATION: f64 = 0.1001;
/// Median duration error (s).
const MEDIAN_DURATION: f64 = 0.075;
/// Largest double-support share error (of the step's duration).
const SHARE: f64 = 0.10;

fn side_of(ctx: &str) -> Side {
    if ctx.starts_with('L') {
        Side::Left
    } else {
        Side::Right
    }
}

fn steps(t: &common::Trial) -> Vec<StepMetrics> {
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let mut front =
        MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).expect("front end");
    let mut steps = Vec::new();
    for (k, frame) in t.frames.iter().enumerate() {
        steps.extend(front.push(t.times[k], frame, &t.plates[k]).step);
    }
    steps
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn step_metrics_against_the_annotated_events() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    println!(
        "\n{:<44} {:>5} {:>7} {:>4} | {:>13} {:>13} | {:>6} {:>6} {:>6} {:>5}",
        "file",
        "steps",
        "matched",
        "odd",
        "dur err ms",
        "share err",
        "len m",
        "wid m",
        "dur s",
        "share"
    );
    let mut failures: Vec<String> = Vec::new();
    let mut checked = 0;
    for path in common::all_files() {
        let t = common::load(&path);
        let mut strikes: Vec<(Side, f64)> = t
            .events
            .iter()
            .filter(|(_, l, _)| l.starts_with("Foot Strike"))
            .map(|(c, _, te)| (side_of(c), *te))
            .collect();
        if strikes.len() < 2 {
            continue;
        }
        strikes.sort_by(|a, b| a.1.total_cmp(&b.1));
        let offs: Vec<(Side, f64)> = t
            .events
            .iter()
            .filter(|(_, l, _)| l.starts_with("Foot Off"))
            .map(|(c, _, te)| (side_of(c), *te))
            .collect();
        let name = path.strip_prefix(&d).unwrap_or(&path).display().to_string();
        let steps = steps(&t);
        let (mut de, mut se) = (Vec::new(), Vec::new());
        let (mut lens, mut wids, mut durs, mut shares) = (vec![], vec![], vec![], vec![]);
        let (mut matched, mut odd) = (0, 0);
        for s in &steps {
            let matches = strikes
                .iter()
                .position(|(side, te)| *side == s.side && (te - s.t).abs() <= MATCH);
            let walking_duration = s.duration.is_nan() || (0.3..=0.9).contains(&s.duration);
            let walking = (0.2..=1.0).contains(&s.length)
                && (0.0..=0.35).contains(&s.width)
                && (s.double_support_share.is_nan()
                    || (0.0..=0.5).contains(&s.double_support_share))
                && (walking_duration || matches.is_none());
            if !walking {
                failures.push(format!("{name}: not a walking step: {s:?}"));
            }
            odd += usize::from(!walking_duration && matches.is_none());
            lens.push(s.length);
            wids.push(s.width);
            if s.duration.is_finite() {
                durs.push(s.duration);
            }
            if s.double_support_share.is_finite() {
                shares.push(s.double_support_share);
            }
            let Some(k) = matches else {
                continue;
            };
            matched += 1;
            let te = strikes[k].1;
            // Duration: the previous annotated strike, of the other foot.
            if let Some(prev) = k.checked_sub(1).map(|j| strikes[j])
                && prev.0 != s.side
                && s.duration.is_finite()
            {
                let ann = te - prev.1;
                de.push((s.duration - ann).abs());
                if let Some(off) = offs
                    .iter()
                    .filter(|(side, to)| *side == s.side && *to > prev.1 && *to < te)
                    .map(|o| o.1)
                    .next()
                    && s.double_support_share.is_finite()
                {
                    se.push((s.double_support_share - (off - prev.1) / ann).abs());
                }
            }
        }
        let mx = |v: &[f64]| v.iter().copied().fold(f64::NAN, f64::max);
        let (dmed, dmax, smax) = (median(&mut de.clone()), mx(&de), mx(&se));
        println!(
            "{name:<44} {:>5} {:>7} {odd:>4} | {:>6.0}/{:<6.0} {:>6.3}/{:<6.3} | {:>6.3} {:>6.3} {:>6.3} {:>5.2}",
            steps.len(),
            matched,
            1000.0 * dmed,
            1000.0 * dmax,
            median(&mut se.clone()),
            smax,
            median(&mut lens),
            median(&mut wids),
            median(&mut durs),
            median(&mut shares)
        );
        if matched >= MIN_MATCHED {
            checked += 1;
            if !(dmax <= DURATION && dmed <= MEDIAN_DURATION && smax <= SHARE) {
                failures.push(format!(
                    "{name}: duration error median {dmed:.3} max {dmax:.3} s, share error max {smax:.3}"
                ));
            }
        }
    }
    println!("(median/max; len, wid, dur, share: medians of all detected steps)");
    assert!(
        checked >= 2,
        "only {checked} files with {MIN_MATCHED} matched steps"
    );
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

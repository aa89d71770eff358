//! The SFPE on a walk, for callgrind: `StepAdvisor::requirement` over consecutive walking
//! samples, and the statuses the SFPE gave.
//!
//! `cargo run -p poise-fpe --release --example sfpe_walk -- [inputs.csv] [cold|warm]`
//! (no CSV: 20 000 samples of the synthetic walk, 10 ms apart). Instructions per SFPE
//! call: `valgrind --tool=callgrind` on it and read the inclusive cost of
//! `poise_fpe::sfpe::solve` divided by its calls.

#[path = "../benches/common/walk.rs"]
mod walk;

extern crate alloc;

use alloc::collections::BTreeMap;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let csv = args.iter().skip(1).find(|a| a.ends_with(".csv"));
    let inputs = match csv {
        Some(p) => walk::from_csv(&std::fs::read_to_string(p).expect("read inputs")),
        None => walk::synthetic(20_000, 0.01),
    };
    let warm = args.iter().any(|a| a == "warm");
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut key = (f64::NAN, f64::NAN, u32::MAX);
    let mut adv = walk::advisor(70.0, 1.70);
    let mut hint = poise_fpe::SfpeHint::default();
    for w in &inputs {
        if (w.mass, w.height, w.trial) != key {
            key = (w.mass, w.height, w.trial);
            adv = walk::advisor(w.mass, w.height);
            hint.clear();
        }
        let r = if warm {
            adv.requirement_warm(&w.input, &mut hint)
        } else {
            adv.requirement(&w.input)
        };
        let k = match r {
            Ok(r) => format!("{r:?}")
                .split([' ', '{', '('])
                .next()
                .unwrap_or("")
                .to_string(),
            Err(e) => format!("Err {e}"),
        };
        *counts.entry(k).or_default() += 1;
    }
    println!("{} inputs: {counts:?}", inputs.len());
    if args.iter().any(|a| a == "compare") {
        compare(&inputs);
        compare_warm(&inputs);
    }
}

/// Warm (one hint per trial, samples in order) against cold: statuses and the largest
/// differences of the root and the landing point.
fn compare_warm(inputs: &[walk::WalkInput]) {
    use poise_fpe::*;
    let mut tally: BTreeMap<String, usize> = BTreeMap::new();
    let (mut dx, mut dl) = (0.0_f64, 0.0_f64);
    let mut hint = SfpeHint::default();
    let mut key = u32::MAX;
    for w in inputs {
        if w.trial != key {
            key = w.trial;
            hint.clear();
        }
        let adv = walk::advisor(w.mass, w.height);
        let rel = w.input.com - w.input.pivot;
        let (v, h, g) = (w.input.com_velocity, w.input.heading, STANDARD_GRAVITY);
        let Ok(f) = sip_from_cog(&adv.body, &rel, &v, h, g, true) else {
            continue;
        };
        let mut s = adv.settings.sfpe;
        s.max_step_length = adv.settings.capture.max_step_length;
        let (Ok(cold), Ok(warm)) = (
            sfpe(&f.sip, &f.state, &s),
            sfpe_warm(&f.sip, &f.state, &s, &mut hint),
        ) else {
            continue;
        };
        if cold.status != warm.status {
            let k = format!("status {:?} cold, {:?} warm", cold.status, warm.status);
            *tally.entry(k).or_default() += 1;
        } else if cold.status == SfpeStatus::OneStep {
            let d = (cold.step.landing - warm.step.landing).norm();
            *tally
                .entry(format!("OneStep, warm − cold landing {}", bucket(d)))
                .or_default() += 1;
            dl = dl.max(d);
            if d < 1e-6 {
                dx = dx.max((cold.step.alpha - warm.step.alpha).abs());
                dx = dx.max((cold.step.alpha_z - warm.step.alpha_z).abs());
            }
        }
    }
    println!("warm vs cold:");
    for (k, n) in &tally {
        println!("  {k}: {n}");
    }
    println!("  max |Δα|, |Δα_z| (same root) {dx:.2e} rad, max |Δlanding| {dl:.2e} m");
}

/// Landing-point difference bucket (m).
fn bucket(d: f64) -> &'static str {
    match d {
        d if d < 1e-9 => "< 1e-9 m",
        d if d < 1e-6 => "< 1e-6 m",
        d if d < 1e-3 => "< 1 mm",
        d if d < 1e-2 => "< 1 cm",
        _ => ">= 1 cm",
    }
}

/// Statuses and steps of the SFPE against the reference formulation (RK4 approach with
/// 20 ms steps, as sessions 1–2), and where the landing moved by ≥ 1 mm, which of the
/// two is nearer RK4 with 0.1 ms steps.
fn compare(inputs: &[walk::WalkInput]) {
    use poise_fpe::*;
    let mut tally: BTreeMap<String, usize> = BTreeMap::new();
    let mut worst_new = 0.0_f64;
    for w in inputs {
        let adv = walk::advisor(w.mass, w.height);
        let rel = w.input.com - w.input.pivot;
        let (v, h, g) = (w.input.com_velocity, w.input.heading, STANDARD_GRAVITY);
        let Ok(f) = sip_from_cog(&adv.body, &rel, &v, h, g, true) else {
            continue;
        };
        let mut s = adv.settings.sfpe;
        s.max_step_length = adv.settings.capture.max_step_length;
        let new = sfpe(&f.sip, &f.state, &s);
        let old = sfpe_reference(&f.sip, &f.state, &s, 0.02);
        let (Ok(new), Ok(old)) = (new, old) else {
            *tally.entry("error".into()).or_default() += 1;
            continue;
        };
        let fine = || sfpe_reference(&f.sip, &f.state, &s, 1e-4).ok();
        if new.status != old.status {
            let k = format!(
                "status {:?} -> {:?} (0.1 ms RK4: {:?})",
                old.status,
                new.status,
                fine().map(|r| r.status)
            );
            *tally.entry(k).or_default() += 1;
            continue;
        }
        if new.status != SfpeStatus::OneStep {
            continue;
        }
        let dl = (new.step.landing - old.step.landing).norm();
        *tally
            .entry(format!("OneStep, landing moved {}", bucket(dl)))
            .or_default() += 1;
        if dl >= 1e-3
            && let Some(fine) = fine()
        {
            let dn = (new.step.landing - fine.step.landing).norm();
            let d_old = (old.step.landing - fine.step.landing).norm();
            worst_new = worst_new.max(dn);
            let k = if dn < d_old { "new" } else { "old" };
            *tally
                .entry(format!("  moved ≥ 1 mm: {k} nearer 0.1 ms RK4"))
                .or_default() += 1;
        }
    }
    for (k, n) in &tally {
        println!("  {k}: {n}");
    }
    println!("  moved ≥ 1 mm: worst |new − 0.1 ms RK4| {worst_new:.2e} m");
}

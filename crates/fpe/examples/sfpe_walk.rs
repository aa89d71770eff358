//! The SFPE on a walk, for callgrind: `StepAdvisor::requirement` over consecutive walking
//! samples, and the statuses the SFPE gave.
//!
//! `cargo run -p poise-fpe --release --example sfpe_walk -- [inputs.csv] [cold|warm]`
//! (`verdicts`: also print each requirement, for diffing two builds)
//! (no CSV: 20 000 samples of the synthetic walk, 10 ms apart; `facade`: only those of
//! them on which the Assessor asks, as it asks — the workload of the wheel's #8
//! benchmark; `random [n]`: n seeded random CoM states). `compare`: statuses and steps against the reference formulation. Instructions per SFPE
//! call: `valgrind --tool=callgrind` on it and read the inclusive cost of
//! `poise_fpe::sfpe::solve` divided by its calls.

#[path = "../benches/common/walk.rs"]
mod walk;

extern crate alloc;

use alloc::collections::BTreeMap;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let csv = args.iter().skip(1).find(|a| a.ends_with(".csv"));
    let random = args.iter().position(|a| a == "random");
    let as_asked = args.iter().any(|a| a == "facade");
    let inputs = match (csv, random) {
        (Some(p), _) => walk::from_csv(&std::fs::read_to_string(p).expect("read inputs")),
        (None, None) if as_asked => walk::synthetic_as_the_facade_asks(20_000, 0.01),
        (None, Some(i)) => walk::random_states(
            args.get(i + 1)
                .and_then(|n| n.parse().ok())
                .unwrap_or(50_000),
        ),
        (None, None) => walk::synthetic(20_000, 0.01),
    };
    let warm = args.iter().any(|a| a == "warm");
    let verdicts = args.iter().any(|a| a == "verdicts");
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
        if verdicts {
            println!("{r:?}");
        }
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
    if args.iter().any(|a| a == "dump") {
        dump(&inputs);
    }
    if args.iter().any(|a| a == "compare") {
        compare(&inputs);
        compare_warm(&inputs);
    }
}

/// The SIP of one input as the advisor builds it, and the SFPE settings it uses (its step
/// bound from the capture settings); `None` when the state gives no pendulum.
fn sfpe_problem(w: &walk::WalkInput) -> Option<(poise_fpe::SipFromCog, poise_fpe::SfpeSettings)> {
    let adv = walk::advisor(w.mass, w.height);
    let rel = w.input.com - w.input.pivot;
    let (v, h) = (w.input.com_velocity, w.input.heading);
    let g = poise_fpe::STANDARD_GRAVITY;
    let f = poise_fpe::sip_from_cog(&adv.body, &rel, &v, h, g, true).ok()?;
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    Some((f, s))
}

/// One line per input of the cold SFPE: status, α, α_z, landing (m), full precision —
/// for diffing two builds (`dump > a.txt`, change, `dump > b.txt`).
fn dump(inputs: &[walk::WalkInput]) {
    use poise_fpe::*;
    for (n, w) in inputs.iter().enumerate() {
        let Some((f, s)) = sfpe_problem(w) else {
            continue;
        };
        match sfpe(&f.sip, &f.state, &s) {
            Ok(r) => println!(
                "{n} {:?} {:e} {:e} {:e} {:e} {}",
                r.status,
                r.step.alpha,
                r.step.alpha_z,
                r.step.landing.x,
                r.step.landing.y,
                r.iterations
            ),
            Err(e) => println!("{n} Err {e}"),
        }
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
        let Some((f, s)) = sfpe_problem(w) else {
            continue;
        };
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

/// Where the fall begins (the simulator holds the swing foot from its start): RK4 at
/// 0.1 ms until θ ω > 0, re-expressed with θ ≥ 0 past the top.
fn fall_start(f: &poise_fpe::SipFromCog) -> (poise_fpe::Sip, poise_fpe::SipState) {
    let mut st = f.state;
    for _ in 0..15_000 {
        if st.omega >= 0.0 || st.theta * st.omega > 0.0 {
            break;
        }
        st = poise_fpe::rk4(&f.sip, &st, 1e-4);
    }
    if st.theta >= 0.0 {
        return (f.sip, st);
    }
    let pi = core::f64::consts::PI;
    let sip = poise_fpe::Sip {
        inertia: poise_fpe::inertia_in_leg_frame(&f.sip.inertia, pi),
        ..f.sip
    };
    let st = poise_fpe::SipState {
        theta_z: st.theta_z + pi,
        theta: -st.theta,
        gamma: st.gamma,
        omega: -st.omega,
    };
    (sip, st)
}

/// The verdict an SFPE status leads to in the advisor: a step, not enough, no step
/// needed, or the planar FPE's (EnergyShort, MomentumUnbalanced, NoConvergence,
/// NotFalling all fall back to it).
fn group(s: poise_fpe::SfpeStatus) -> &'static str {
    use poise_fpe::SfpeStatus::*;
    match s {
        OneStep => "OneStep",
        BeyondStepBound => "BeyondStepBound",
        NoStepNeeded => "NoStepNeeded",
        _ => "planar-FPE fallback",
    }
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
        let Some((f, s)) = sfpe_problem(w) else {
            continue;
        };
        let new = sfpe(&f.sip, &f.state, &s);
        let old = sfpe_reference(&f.sip, &f.state, &s, 0.02);
        let (Ok(new), Ok(old)) = (new, old) else {
            *tally.entry("error".into()).or_default() += 1;
            continue;
        };
        let fine = || sfpe_reference(&f.sip, &f.state, &s, 1e-4).ok();
        if new.status != old.status {
            let (go, gn) = (group(old.status), group(new.status));
            if go == gn {
                *tally
                    .entry(format!("status change within {go}"))
                    .or_default() += 1;
                continue;
            }
            let fine = fine().map(|r| group(r.status));
            let side = if fine == Some(gn) {
                "new"
            } else if fine == Some(go) {
                "old"
            } else {
                "neither"
            };
            let mut k = format!(
                "verdict group {go} -> {gn} ({}; 0.1 ms RK4 agrees with {side})",
                if f.state.omega < 0.0 {
                    "approaching"
                } else {
                    "falling away"
                }
            );
            // A root the LM had missed: does the simulator (from where the fall begins) confirm it?
            if new.status == SfpeStatus::OneStep {
                let (sip, st) = fall_start(&f);
                let o = simulate_step(
                    &sip,
                    &st,
                    new.step.alpha,
                    new.step.alpha_z,
                    &SimSettings::default(),
                );
                let rest = o.map(|o| o.came_to_rest).unwrap_or(false);
                k += if rest {
                    ", simulator: comes to rest"
                } else {
                    ", simulator: does not"
                };
            }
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

//! Per-call profile of the step advisor on recorded inputs: status, iterations and
//! time of each part (capture, planar FPE, SIP state, SFPE) per call.
//!
//! `cargo run -p poise-fpe --release --example sfpe_profile -- inputs.csv [mass height]`
//! where each CSV row is `index, pivot xyz, com xyz, velocity xyz, heading[, ...]`
//! (benches/peers/py/fpe_inputs.py writes the inputs the Assessor sends to the FPE).

extern crate alloc;

use alloc::collections::BTreeMap;
use core::hash::{Hash, Hasher};
use std::time::Instant;

use nalgebra::Vector3;
use poise_fpe::*;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: sfpe_profile inputs.csv [mass_kg height_m max_step_m]");
        std::process::exit(2);
    };
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(d);
    let (mass, height) = (num(2, 70.0), num(3, 1.70));
    let mut settings = StepSettings::default();
    settings.capture.max_step_length = num(4, 0.8 * height);
    let body = Body::anthropometric(mass, height).expect("body");
    let adv = StepAdvisor::new(body, settings).expect("advisor");
    let text = std::fs::read_to_string(path).expect("read inputs");
    let inputs: Vec<StepInput> = text
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l.split(',').filter_map(|x| x.trim().parse().ok()).collect();
            (v.len() >= 11).then(|| StepInput {
                pivot: Vector3::new(v[1], v[2], v[3]),
                com: Vector3::new(v[4], v[5], v[6]),
                com_velocity: Vector3::new(v[7], v[8], v[9]),
                heading: v[10],
            })
        })
        .collect();
    let n = inputs.len();
    // Fingerprint of every answer (bit for bit), to compare two builds.
    let mut h = std::hash::DefaultHasher::new();
    for x in &inputs {
        format!("{:?}", adv.assess(x)).hash(&mut h);
    }
    println!("fingerprint of the {n} answers: {:016x}", h.finish());
    let t0 = Instant::now();
    let mut sink = 0.0;
    for x in &inputs {
        if let Ok(a) = adv.assess(x) {
            sink += a.sfpe_point.x;
        }
    }
    let total = t0.elapsed().as_secs_f64();
    // Parts: the SIP state (eq. 29) and the SFPE alone.
    let mut states = Vec::with_capacity(n);
    let t1 = Instant::now();
    for x in &inputs {
        let rel = x.com - x.pivot;
        if let Ok(s) = sip_from_cog(&body, &rel, &x.com_velocity, x.heading, 9.80665, true) {
            states.push(s);
        }
    }
    let t_state = t1.elapsed().as_secs_f64();
    let mut sf = settings.sfpe;
    sf.max_step_length = settings.capture.max_step_length;
    let mut by_status: BTreeMap<String, (usize, f64, u64)> = BTreeMap::new();
    let mut iters: BTreeMap<u32, usize> = BTreeMap::new();
    let mut approaching = 0usize;
    let t2 = Instant::now();
    for s in &states {
        let a = Instant::now();
        let r = sfpe(&s.sip, &s.state, &sf);
        let dt = a.elapsed().as_secs_f64();
        if s.state.omega < 0.0 {
            approaching += 1;
        }
        if let Ok(r) = r {
            let e = by_status
                .entry(format!("{:?}", r.status))
                .or_insert((0, 0.0, 0));
            e.0 += 1;
            e.1 += dt;
            e.2 += u64::from(r.iterations);
            *iters.entry(r.iterations).or_default() += 1;
            sink += r.step.alpha;
        }
    }
    let t_sfpe = t2.elapsed().as_secs_f64();
    println!(
        "{n} inputs: advisor.assess {:.2} µs/call",
        1e6 * total / n as f64
    );
    println!(
        "  sip_from_cog {:.3} µs/call, sfpe {:.2} µs/call (timer included), omega<0 (fly to fall first): {approaching}",
        1e6 * t_state / n as f64,
        1e6 * t_sfpe / n as f64
    );
    for (k, (c, t, it)) in &by_status {
        println!(
            "  {k:18} {c:7} ({:5.1} %)  {:.2} µs/call  {:.1} LM iterations/call",
            100.0 * *c as f64 / n as f64,
            1e6 * t / *c as f64,
            *it as f64 / *c as f64
        );
    }
    println!("  LM iterations histogram: {iters:?}");
    println!("(sink {sink:.3})");
}

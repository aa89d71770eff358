//! Distribution of SFPE solve times over seeded pushes: p50, p99, max, and iterations.
//!
//! `cargo run -p poise-fpe --release --example timing`

use std::time::Instant;

use poise_fpe::*;

#[path = "../benches/common/walk.rs"]
mod walk;

fn main() -> Result<(), FpeError> {
    let mut next = walk::uniform(0x5eed);
    let settings = SfpeSettings::default();
    let n = 2000;
    let mut times = Vec::with_capacity(n);
    let mut iters = Vec::with_capacity(n);
    let mut statuses: Vec<(SfpeStatus, usize)> = Vec::new();
    for _ in 0..n {
        let push = Push {
            direction: next() * core::f64::consts::TAU,
            speed: 0.2 + 1.8 * next(),
            detection_angle: 0.05 + 0.1 * next(),
        };
        let sc = push_scenario(&Body::default(), &push, 0.0, STANDARD_GRAVITY)?;
        // Median of 5 repeats per scenario, to keep scheduler noise out of one sample.
        let mut rep = [0.0; 5];
        let mut r = None;
        for t in &mut rep {
            let t0 = Instant::now();
            r = Some(core::hint::black_box(sfpe(
                &sc.sip,
                &sc.detected,
                &settings,
            )?));
            *t = t0.elapsed().as_secs_f64() * 1e6;
        }
        rep.sort_by(f64::total_cmp);
        times.push(rep[2]);
        let r = r.unwrap_or_else(|| unreachable!());
        iters.push(r.iterations);
        match statuses.iter_mut().find(|(s, _)| *s == r.status) {
            Some((_, c)) => *c += 1,
            None => statuses.push((r.status, 1)),
        }
    }
    times.sort_by(f64::total_cmp);
    iters.sort_unstable();
    let p = |q: f64| times[((times.len() - 1) as f64 * q) as usize];
    println!(
        "SFPE solve over {n} seeded pushes (speed 0.2–2.0 m/s, any direction, detection 0.05–0.15 rad):"
    );
    println!(
        "  p50 {:.2} us  p90 {:.2} us  p99 {:.2} us  max {:.2} us",
        p(0.5),
        p(0.9),
        p(0.99),
        p(1.0)
    );
    println!(
        "  iterations: p50 {}  p99 {}  max {}  (cap {})",
        iters[n / 2],
        iters[(n - 1) * 99 / 100],
        iters[n - 1],
        settings.lm.max_iterations
    );
    println!("  statuses: {statuses:?}");
    // The per-sample advisor on random CoM states (any direction, towards or away from
    // the pivot, so the fly-on path is included).
    let adv = StepAdvisor::new(Body::default(), StepSettings::default())?;
    let mut ta = Vec::with_capacity(n);
    for _ in 0..n {
        let a = next() * core::f64::consts::TAU;
        let b = next() * core::f64::consts::TAU;
        let (off, v) = (0.15 * next(), 1.5 * next());
        let input = StepInput {
            pivot: nalgebra::Vector3::zeros(),
            com: nalgebra::Vector3::new(off * a.cos(), off * a.sin(), 0.96),
            com_velocity: nalgebra::Vector3::new(v * b.cos(), v * b.sin(), 0.0),
            heading: 0.0,
        };
        let mut rep = [0.0; 5];
        for t in &mut rep {
            let t0 = Instant::now();
            let _ = core::hint::black_box(adv.assess(core::hint::black_box(&input)));
            *t = t0.elapsed().as_secs_f64() * 1e6;
        }
        rep.sort_by(f64::total_cmp);
        ta.push(rep[2]);
    }
    ta.sort_by(f64::total_cmp);
    let q = |x: f64| ta[((ta.len() - 1) as f64 * x) as usize];
    println!(
        "StepAdvisor::assess over {n} random CoM states: p50 {:.2} us  p99 {:.2} us  max {:.2} us",
        q(0.5),
        q(0.99),
        q(1.0)
    );
    // Capture point and regions: best of 50 batches of 10 000 calls (the minimum filters
    // out time slices lost to other processes on a shared machine).
    let cs = CaptureSettings::default();
    let com = nalgebra::Vector3::new(0.07, 0.03, 0.97);
    let vel = nalgebra::Vector3::new(0.5, 0.2, -0.04);
    let ankle = nalgebra::Vector2::zeros();
    let mut best = f64::INFINITY;
    let mut best_cp = f64::INFINITY;
    for _ in 0..50 {
        let t0 = Instant::now();
        for _ in 0..10_000 {
            let (xi, w0) = capture_point(core::hint::black_box(&com), &vel, 0.0, STANDARD_GRAVITY)?;
            core::hint::black_box(capture_regions(
                &xi,
                core::hint::black_box(&ankle),
                w0,
                &cs,
            )?);
        }
        best = best.min(t0.elapsed().as_secs_f64() * 1e9 / 1e4);
        let t0 = Instant::now();
        for _ in 0..10_000 {
            core::hint::black_box(capture_point(
                core::hint::black_box(&com),
                &vel,
                0.0,
                STANDARD_GRAVITY,
            )?);
        }
        best_cp = best_cp.min(t0.elapsed().as_secs_f64() * 1e9 / 1e4);
    }
    println!(
        "capture point: {best_cp:.1} ns; capture point + 0/1/2-step regions: {best:.1} ns (best of 50 x 10k)"
    );
    Ok(())
}

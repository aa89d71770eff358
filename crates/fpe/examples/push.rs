//! Push direction/speed → step found / not found, each answer checked by the simulator.
//!
//! `cargo run -p poise-fpe --release --example push`
//!
//! A 75 kg, 1.75 m adult (de Leva 1996 / Winter 2009 defaults) standing upright facing
//! +x is pushed; the fall is detected at θ = 0.1 rad (Menga 2021 §6); the SFPE gives the
//! step (max step length 0.9 m, α ≤ 60°); the SIP is simulated through it (RK4, 1 ms).
//! "verified" = at rest upright within 3 s when a step was found, or the best single
//! step failing when it was not.

use poise_fpe::*;

fn main() -> Result<(), FpeError> {
    let body = Body::default();
    let settings = SfpeSettings::default();
    let sim = SimSettings::default();
    println!(
        "| push dir (deg) | speed (m/s) | model | SFPE status | step (m) | landing x, y (m) | alpha, alpha_z (rad) | t impact (s) | simulator | verified |"
    );
    println!("|---:|---:|---|---|---:|---|---|---:|---|---|");
    let (mut n, mut ok) = (0, 0);
    for dir in [
        0.0, 20.0, 45.0, 90.0, 110.0, 135.0, 180.0, 225.0, 270.0, 315.0,
    ] {
        for speed in [0.25, 0.5, 1.0, 1.5, 1.8, 2.2] {
            let push = Push {
                direction: f64::to_radians(dir),
                speed,
                detection_angle: 0.1,
            };
            let sc = push_scenario(&body, &push, 0.0, STANDARD_GRAVITY)?;
            let r = sfpe(&sc.sip, &sc.detected, &settings)?;
            let o = simulate_step(&sc.sip, &sc.detected, r.step.alpha, r.step.alpha_z, &sim)?;
            let found = r.status == SfpeStatus::OneStep;
            let verified = found == o.came_to_rest;
            n += 1;
            ok += usize::from(verified);
            let outcome = if o.came_to_rest {
                format!("rest after {:.2} s", o.rest_time)
            } else if o.fell {
                "falls".to_string()
            } else {
                format!("no rest (closest {:.1})", o.closest_to_rest)
            };
            println!(
                "| {dir:.0} | {speed:.2} | {:?} | {} | {:.3} | {:.3}, {:.3} | {:.3}, {:.4} | {:.3} | {outcome} | {} |",
                sc.model,
                if found {
                    "step found".to_string()
                } else {
                    format!("not found ({:?})", r.status)
                },
                r.step.step_length,
                r.step.landing.x,
                r.step.landing.y,
                r.step.alpha,
                r.step.alpha_z,
                r.step.time_to_impact,
                if verified { "yes" } else { "NO" },
            );
        }
    }
    println!("\n{ok}/{n} answers verified by the simulator");
    Ok(())
}

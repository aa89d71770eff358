//! The step advisor's verdict path (`requirement`, the SFPE solved only for the verdict)
//! against the full answer (`assess(..).requirement`) on seeded random CoM states over
//! the range of `tests/requirement.rs` (offset ≤ 0.5 m, height 0.6–1.1 m, ≤ 2 m/s):
//! they must agree bit for bit.
//!
//! `cargo run --release -p poise-fpe --example verdict_check -- [n] [seed]`

use nalgebra::Vector3;
use poise_fpe::*;

#[path = "../benches/common/walk.rs"]
mod walk;

fn main() {
    let arg = |i: usize, d: u64| {
        std::env::args()
            .nth(i)
            .and_then(|a| a.parse().ok())
            .unwrap_or(d)
    };
    let (n, seed) = (arg(1, 200_000), arg(2, 0x1234));
    let mut s = StepSettings::default();
    s.capture.max_step_length = 0.8 * 1.70;
    let adv =
        StepAdvisor::new(Body::anthropometric(70.0, 1.70).expect("body"), s).expect("advisor");
    let mut unit = walk::uniform(seed);
    let mut next = |lo: f64, hi: f64| lo + (hi - lo) * unit();
    let mut differ = 0;
    for _ in 0..n {
        let (dx, dy, z) = (next(-0.5, 0.5), next(-0.3, 0.3), next(0.6, 1.1));
        let (vx, vy, vz, heading) = (
            next(-2.0, 2.0),
            next(-1.0, 1.0),
            next(-0.3, 0.3),
            next(-3.2, 3.2),
        );
        let input = StepInput {
            pivot: Vector3::new(0.2, -0.1, 0.0),
            com: Vector3::new(0.2 + dx, -0.1 + dy, z),
            com_velocity: Vector3::new(vx, vy, vz),
            heading,
        };
        let full = adv.assess(&input).map(|a| a.requirement);
        let verdict = adv.requirement(&input);
        if format!("{full:?}") != format!("{verdict:?}") {
            differ += 1;
            if differ <= 5 {
                println!("{input:?}\n  full    {full:?}\n  verdict {verdict:?}");
            }
        }
    }
    println!("{n} states, {differ} differ");
}

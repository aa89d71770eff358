//! §7 gait: a rectilinear walk ending in an SFPE halt, a turning walk, and the collapse
//! without energy maintenance, with the energy added per step (eq. 30).
//!
//! `cargo run -p poise-fpe --release --example sip_gait`

use poise_fpe::*;

fn show(name: &str, body: &Body, plan: &GaitPlan) -> Result<(), FpeError> {
    let start = SipState {
        theta_z: 0.0,
        theta: 0.02,
        gamma: 0.0,
        omega: 0.4,
    };
    let mut rec = [StepRecord::default(); 16];
    let s = walk(body, &start, plan, &mut rec)?;
    println!(
        "\n{name}: {} impacts, collapsed {}, at rest {}, energy added {:.2} J, {:.2} s",
        s.steps_taken, s.collapsed, s.at_rest, s.total_energy_added, s.duration
    );
    println!(
        "| step | t (s) | pivot x, y (m) | length (m) | heading (rad) | impact loss (J) | energy added (J) |"
    );
    println!("|---:|---:|---|---:|---:|---:|---:|");
    for (k, r) in rec.iter().take(s.steps_taken as usize).enumerate() {
        println!(
            "| {} | {:.3} | {:.3}, {:.3} | {:.3} | {:.3} | {:.2} | {:.2} |",
            k + 1,
            r.time,
            r.pivot.x,
            r.pivot.y,
            r.step_length,
            r.heading,
            r.energy_loss,
            r.energy_added
        );
    }
    Ok(())
}

fn main() -> Result<(), FpeError> {
    let body = Body::default();
    show("rectilinear walk + halt", &body, &GaitPlan::default())?;
    show(
        "turning walk (0.08 rad/step)",
        &body,
        &GaitPlan {
            steps: 10,
            turn_per_step: 0.08,
            halt: true,
            ..GaitPlan::default()
        },
    )?;
    show(
        "no maintenance",
        &body,
        &GaitPlan {
            maintain: false,
            halt: false,
            ..GaitPlan::default()
        },
    )?;
    Ok(())
}

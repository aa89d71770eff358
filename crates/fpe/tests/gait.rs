//! §7: a rectilinear walk ending in a halt, a turning walk, and the collapse without
//! energy maintenance (fig. 7).

use poise_fpe::*;

fn start() -> SipState {
    // Standing start "leaving the pendulum to fall forward": a small tilt and speed.
    SipState {
        theta_z: 0.0,
        theta: 0.02,
        gamma: 0.0,
        omega: 0.4,
    }
}

#[test]
fn rectilinear_walk_ends_in_a_halt() {
    let body = Body::default();
    let plan = GaitPlan::default();
    let mut rec = [StepRecord::default(); 8];
    let s = walk(&body, &start(), &plan, &mut rec).unwrap();
    for r in &rec[..7] {
        println!("{r:?}");
    }
    assert!(!s.collapsed && s.at_rest, "{s:?}");
    assert_eq!(s.steps_taken, plan.steps + 1);
    // Step length of a planar step with α = 0.5: 2 L sin(α/2) (by hand).
    let l = 2.0 * body.com_height * (0.25_f64).sin();
    for r in &rec[..plan.steps as usize] {
        assert!((r.step_length - l).abs() < 1e-6, "{}", r.step_length);
        assert!(
            r.pivot.y.abs() < 1e-9 && r.heading.abs() < 1e-9,
            "straight ahead"
        );
        assert!(r.energy_loss > 0.0);
    }
    // Steady state: from the second step on the energy added replaces the impact loss.
    for r in &rec[2..plan.steps as usize] {
        assert!(
            (r.energy_added - r.energy_loss).abs() < 0.02 * r.energy_loss,
            "{r:?}"
        );
    }
    assert!(s.final_pivot.x > 6.0 * l);
}

#[test]
fn without_maintenance_the_gait_collapses() {
    let plan = GaitPlan {
        maintain: false,
        halt: false,
        ..GaitPlan::default()
    };
    let mut rec = [StepRecord::default(); 8];
    let s = walk(&Body::default(), &start(), &plan, &mut rec).unwrap();
    assert!(s.collapsed && s.steps_taken <= 3, "{s:?}");
}

#[test]
fn turning_walk_follows_the_heading() {
    let plan = GaitPlan {
        steps: 8,
        turn_per_step: 0.08,
        halt: false,
        ..GaitPlan::default()
    };
    let mut rec = [StepRecord::default(); 10];
    let s = walk(&Body::default(), &start(), &plan, &mut rec).unwrap();
    assert!(!s.collapsed, "{s:?}");
    for r in &rec[..8] {
        println!(
            "{:.3} {:.3} {:.3} added {:.2}",
            r.pivot.x, r.pivot.y, r.heading, r.energy_added
        );
    }
    let last = rec[7];
    assert!(
        (last.heading - 0.64).abs() < 0.15,
        "heading {}",
        last.heading
    );
    assert!(last.pivot.y > 0.3, "turned left: {:?}", last.pivot);
}

#[test]
fn swaying_walk_alternates_the_feet_and_halts() {
    // α_z0 = 0.1 rad, sign alternating with the support side (eq. 30's u = ±1).
    let plan = GaitPlan {
        steps: 8,
        sway: 0.1,
        ..GaitPlan::default()
    };
    let mut rec = [StepRecord::default(); 10];
    let s = walk(&Body::default(), &start(), &plan, &mut rec).unwrap();
    assert!(!s.collapsed && s.at_rest, "{s:?}");
    for w in rec[..8].windows(2) {
        // Consecutive landing points alternate sides of the line through their midpoint.
        let (a, b) = (w[0].pivot.y, w[1].pivot.y);
        assert!((a - b).abs() > 0.02, "{a} {b}");
        assert!(w[1].energy_added > 0.0);
    }
    // More energy per step than the planar walk: the lateral impact loses more.
    let mut flat = [StepRecord::default(); 10];
    walk(
        &Body::default(),
        &start(),
        &GaitPlan {
            steps: 8,
            ..GaitPlan::default()
        },
        &mut flat,
    )
    .unwrap();
    assert!(rec[5].energy_added > flat[5].energy_added);
}

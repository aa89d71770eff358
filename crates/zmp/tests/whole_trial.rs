//! Whole-trial banded least squares (std, faer) on 60 s of walking, against Tedrake's
//! closed form with the same continuous cost (Q = 100 I, R = 0.01 I, eq. 8.26).
#![cfg(feature = "std")]

use nalgebra::{Vector2, Vector4};
use poise_zmp::plan::PolySegment;
use poise_zmp::whole_trial::{WholeTrialSettings, solve_whole_trial};
use poise_zmp::{
    ClosedFormLqr, ClosedFormSettings, FootPose, FootstepPlan, GaitTiming, SegmentSolution, Side,
    straight_walk,
};

#[test]
fn sixty_seconds_in_one_solve_agrees_with_the_closed_form() {
    // 70 steps: 2 + 70 × 0.8 + 0.1 + 2 = 60.1 s.
    let mut buf = vec![FootPose::new(0.0, 0.0, 0.0, Side::Left); 72];
    let steps = straight_walk(70, 0.3, 0.2, Side::Right, &mut buf).unwrap();
    let plan = FootstepPlan::new(steps, GaitTiming::default(), Vector2::zeros()).unwrap();
    let ws = WholeTrialSettings::default();
    let n = plan.sample_count(ws.dt).unwrap();
    let mut refs = vec![Vector2::zeros(); n];
    plan.sample_into(ws.dt, &mut refs).unwrap();
    let t0 = std::time::Instant::now();
    let trial = solve_whole_trial(&refs, refs[0], &ws).unwrap();
    eprintln!(
        "whole trial: {n} samples ({:.1} s) solved in {:?}",
        plan.duration(),
        t0.elapsed()
    );

    let lqr = ClosedFormLqr::new(&ClosedFormSettings::default()).unwrap();
    let mut segs = vec![
        PolySegment {
            t0: 0.0,
            duration: 0.0,
            coeffs: [Vector2::zeros(); 4]
        };
        plan.knot_count()
    ];
    let ns = plan.segments_into(&mut segs).unwrap();
    let mut sol = vec![SegmentSolution::default(); ns];
    let x0 = Vector4::new(refs[0].x, refs[0].y, 0.0, 0.0);
    let cf = lqr.plan(&segs[..ns], &x0, &mut sol).unwrap();
    let (mut dcom, mut zerr) = (0.0f64, 0.0f64);
    // The finite trial has a free end; compare away from the last second.
    for k in (0..n - 200).step_by(7) {
        let t = k as f64 * ws.dt;
        let c = cf.state_at(t).unwrap();
        dcom = dcom.max((Vector2::new(c[0], c[1]) - trial.com[k]).norm());
        zerr = zerr.max((trial.zmp[k] - refs[k]).norm());
    }
    eprintln!(
        "max |CoM_whole_trial − CoM_closed_form| = {:.3} mm; whole-trial max ZMP error {:.2} mm",
        dcom * 1e3,
        zerr * 1e3
    );
    assert!(
        dcom < 2e-3,
        "same cost, discretised at 5 ms: CoM agrees to 2 mm"
    );
    assert!(zerr < 0.01);
}

#[test]
fn bad_input_is_an_error() {
    let ws = WholeTrialSettings::default();
    assert!(solve_whole_trial(&[Vector2::zeros(); 2], Vector2::zeros(), &ws).is_err());
    let mut refs = vec![Vector2::zeros(); 10];
    refs[3].x = f64::NAN;
    assert!(solve_whole_trial(&refs, Vector2::zeros(), &ws).is_err());
    assert!(
        solve_whole_trial(
            &[Vector2::zeros(); 10],
            Vector2::zeros(),
            &WholeTrialSettings { q: 0.0, ..ws }
        )
        .is_err()
    );
}

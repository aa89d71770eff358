//! Constrained ZMP MPC (std): the ZMP never leaves the support polygon, including on an
//! aggressive plan where unconstrained preview control does leave it.
#![cfg(feature = "std")]

mod common;

use nalgebra::{Vector2, Vector3};
use poise_zmp::mpc::{MpcSettings, ZmpMpc};
use poise_zmp::{
    FootPose, FootstepPlan, GaitTiming, PreviewController, PreviewSettings, Side, SoleRectangle,
    SupportPolygon, straight_walk,
};

/// Runs the MPC over `plan`; returns (min signed distance of the ZMP to the polygon, m;
/// max tracking error, m).
fn run_mpc(plan: &FootstepPlan<'_>, sole: &SoleRectangle) -> (f64, f64) {
    let ms = MpcSettings::default();
    let mpc = ZmpMpc::new(&ms).unwrap();
    let p0 = plan.zmp_at(0.0);
    let mut x = [Vector3::new(p0.x, 0.0, 0.0), Vector3::new(p0.y, 0.0, 0.0)];
    let ticks = (plan.duration() / ms.dt) as usize;
    let (mut margin, mut err) = (f64::INFINITY, 0.0f64);
    for k in 0..ticks {
        let times: Vec<f64> = (1..=ms.horizon).map(|i| (k + i) as f64 * ms.dt).collect();
        let refs: Vec<_> = times.iter().map(|t| plan.zmp_at(*t)).collect();
        let polys: Vec<SupportPolygon> = times
            .iter()
            .map(|t| plan.support_polygon_at(*t, sole).unwrap())
            .collect();
        let step = mpc.solve(&x, &refs, &polys).unwrap();
        let m = mpc.model();
        for (axis, xs) in x.iter_mut().enumerate() {
            *xs = m.a * *xs + m.b * step.jerk[axis];
        }
        let zmp = Vector2::new((m.c * x[0])[0], (m.c * x[1])[0]);
        assert!(
            (zmp - step.next_zmp).norm() < 1e-9,
            "prediction matches the plant"
        );
        margin = margin.min(polys[0].signed_distance(&zmp));
        err = err.max((zmp - refs[0]).abs().max());
    }
    (margin, err)
}

/// Unconstrained preview control on the same plan: min signed distance, m.
fn run_preview(plan: &FootstepPlan<'_>, sole: &SoleRectangle) -> f64 {
    let s = PreviewSettings::default();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, plan.zmp_at(0.0)).unwrap());
    let mut stream = plan.stream(s.dt);
    ctl.prime(&mut stream);
    let mut margin = f64::INFINITY;
    for k in 0..plan.sample_count(s.dt).unwrap() {
        let o = ctl.step(stream.next().unwrap()).unwrap();
        let poly = plan.support_polygon_at(k as f64 * s.dt, sole).unwrap();
        margin = margin.min(poly.signed_distance(&o.zmp));
    }
    margin
}

#[test]
fn reference_walk_zmp_stays_inside() {
    // Full reference walk in optimised builds; 4 steps in debug builds, where
    // unoptimised clarabel costs ~0.4 s per QP.
    let mut steps = common::reference_steps();
    steps.truncate(if cfg!(debug_assertions) { 6 } else { 12 });
    let plan = common::reference_plan(&steps);
    let sole = SoleRectangle::default();
    let (margin, err) = run_mpc(&plan, &sole);
    eprintln!(
        "reference walk: MPC min margin {:.2} mm, max tracking error {:.2} mm",
        margin * 1e3,
        err * 1e3
    );
    assert!(margin >= -1e-6);
}

#[test]
fn aggressive_plan_preview_leaves_the_polygon_mpc_does_not() {
    // ZMP planned 5 mm behind the toe edge, no double support (ZMP jumps), short single
    // support: preview control overshoots past the toe; the MPC may not.
    let mut buf = [FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    let steps = straight_walk(10, 0.3, 0.2, Side::Right, &mut buf).unwrap();
    let sole = SoleRectangle::default();
    let timing = GaitTiming {
        single_support: 0.4,
        double_support: 0.0,
        initial_stand: 2.0,
        final_stand: 2.0,
    };
    let plan = FootstepPlan::new(steps, timing, Vector2::new(sole.toe - 0.005, 0.0)).unwrap();
    let preview_margin = run_preview(&plan, &sole);
    let (mpc_margin, err) = run_mpc(&plan, &sole);
    eprintln!(
        "aggressive plan: preview min margin {:.2} mm (outside when < 0); MPC min margin {:.3} mm, max error {:.1} mm",
        preview_margin * 1e3,
        mpc_margin * 1e3,
        err * 1e3
    );
    assert!(
        preview_margin < -0.001,
        "the plan must be aggressive enough to defeat preview control"
    );
    assert!(mpc_margin >= -1e-6, "the MPC keeps the ZMP inside");
}

#[test]
fn bad_input_is_an_error() {
    let mpc = ZmpMpc::new(&MpcSettings::default()).unwrap();
    let x = [Vector3::zeros(); 2];
    assert!(mpc.solve(&x, &[], &[]).is_err());
    assert!(
        ZmpMpc::new(&MpcSettings {
            horizon: 0,
            ..Default::default()
        })
        .is_err()
    );
    assert!(
        ZmpMpc::new(&MpcSettings {
            r: f64::NAN,
            ..Default::default()
        })
        .is_err()
    );
    let sole = SoleRectangle::default();
    let poly =
        poise_zmp::support_polygon(&[FootPose::new(0.0, 0.0, 0.0, Side::Left)], &sole).unwrap();
    let n = MpcSettings::default().horizon;
    let polys = vec![poly; n];
    let nan = vec![Vector2::new(f64::NAN, 0.0); n];
    assert!(mpc.solve(&x, &nan, &polys).is_err());
    // A CoM far away still has a feasible ZMP (the acceleration can place it anywhere).
    let far = [Vector3::new(5.0, 0.0, 0.0), Vector3::zeros()];
    let refs = vec![Vector2::zeros(); n];
    let step = mpc.solve(&far, &refs, &polys).unwrap();
    assert!(poly.signed_distance(&step.next_zmp) >= -1e-6);
}

//! Times poise on the reference scenario for `benches/peers/zmp/run.py` and prints one
//! JSON object: the ZMP knots (so the peers use the very same reference) and, per
//! method, set-up time, time per sample and max ZMP error.
//! `cargo run --release -p poise-zmp --features std --example peer_timing`

use std::time::Instant;

use nalgebra::{Matrix2, Vector2, Vector3, Vector4};
use poise_zmp::mpc::{MpcSettings, ZmpMpc};
use poise_zmp::plan::PolySegment;
use poise_zmp::{
    ClosedFormLqr, ClosedFormSettings, FootPose, FootstepPlan, GaitTiming, PreviewController,
    PreviewGains, PreviewSettings, SegmentSolution, Side, SoleRectangle, SupportPolygon,
    straight_walk,
};

fn main() -> Result<(), Box<dyn core::error::Error>> {
    let mut buf = [FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    let steps = straight_walk(10, 0.3, 0.2, Side::Right, &mut buf)?;
    let plan = FootstepPlan::new(steps, GaitTiming::default(), Vector2::zeros())?;
    let knots: Vec<[f64; 3]> = (0..plan.knot_count())
        .filter_map(|k| plan.knot(k))
        .map(|(t, p)| [t, p.x, p.y])
        .collect();

    // Kajita preview, N_L = 320, best of 5 for the gains.
    let s = PreviewSettings::default();
    let mut setup = f64::INFINITY;
    let mut gains = None;
    for _ in 0..5 {
        let t0 = Instant::now();
        let g = PreviewGains::<320>::solve(&s)?;
        setup = setup.min(t0.elapsed().as_secs_f64());
        gains = Some(g);
    }
    let gains = gains.ok_or("no gains")?;
    let n = plan.sample_count(s.dt)?;
    let mut refs = vec![Vector2::zeros(); n + 400];
    plan.sample_into(s.dt, &mut refs[..n])?;
    let last = refs[n - 1];
    refs[n..].iter_mut().for_each(|r| *r = last);
    let mut best_step = f64::INFINITY;
    let mut max_err = 0.0f64;
    for _ in 0..20 {
        let mut ctl = Box::new(PreviewController::with_gains(gains, refs[0])?);
        let mut it = refs.iter().copied();
        ctl.prime(&mut it);
        let t0 = Instant::now();
        let mut err = 0.0f64;
        for _ in 0..n {
            let o = ctl.step(it.next().unwrap_or(last))?;
            err = err.max((o.zmp - o.zmp_ref).abs().max());
        }
        best_step = best_step.min(t0.elapsed().as_secs_f64() / n as f64);
        max_err = err;
    }
    let preview = serde_json::json!({"setup_s": setup, "per_sample_s": best_step, "max_zmp_err_m": max_err, "samples": n});

    // Tedrake closed form, Drake's defaults for the weights are not the thesis': use
    // the thesis Q = 100 I, R = 0.01 I for both.
    let cs = ClosedFormSettings {
        q: Matrix2::identity() * 100.0,
        r: Matrix2::identity() * 0.01,
        ..Default::default()
    };
    let mut segs = vec![
        PolySegment {
            t0: 0.0,
            duration: 0.0,
            coeffs: [Vector2::zeros(); 4]
        };
        plan.knot_count()
    ];
    let nseg = plan.segments_into(&mut segs)?;
    let p0 = plan.zmp_at(0.0);
    let x0 = Vector4::new(p0.x, p0.y, 0.0, 0.0);
    let mut sol = vec![SegmentSolution::default(); nseg];
    let mut cf_setup = f64::INFINITY;
    for _ in 0..20 {
        let t0 = Instant::now();
        let lqr = ClosedFormLqr::new(&cs)?;
        let planned = lqr.plan(&segs[..nseg], &x0, &mut sol)?;
        core::hint::black_box(planned.t_final());
        cf_setup = cf_setup.min(t0.elapsed().as_secs_f64());
    }
    let lqr = ClosedFormLqr::new(&cs)?;
    let planned = lqr.plan(&segs[..nseg], &x0, &mut sol)?;
    let t0 = Instant::now();
    let mut cf_err = 0.0f64;
    for k in 0..n {
        let t = k as f64 * s.dt;
        let [_, _, _, zmp] = planned.sample_at(t)?;
        cf_err = cf_err.max((zmp - plan.zmp_at(t)).abs().max());
    }
    let cf_sample = t0.elapsed().as_secs_f64() / n as f64;
    let closed_form = serde_json::json!({"setup_s": cf_setup, "per_sample_s": cf_sample, "max_zmp_err_m": cf_err});

    // Constrained MPC, 0.05 s × 32 (1.6 s), ZMP inside the support polygons.
    let ms = MpcSettings::default();
    let t0 = Instant::now();
    let mpc = ZmpMpc::new(&ms)?;
    let mpc_setup = t0.elapsed().as_secs_f64();
    let sole = SoleRectangle::default();
    let ticks = (plan.duration() / ms.dt).floor() as usize + 1;
    let mut x = [Vector3::new(p0.x, 0.0, 0.0), Vector3::new(p0.y, 0.0, 0.0)];
    let (mut mpc_err, mut min_margin) = (0.0f64, f64::INFINITY);
    let mut refs_h = vec![Vector2::zeros(); ms.horizon];
    let mut polys: Vec<SupportPolygon> = Vec::with_capacity(ms.horizon);
    let t_mpc = Instant::now();
    for k in 0..ticks {
        polys.clear();
        for (i, r) in refs_h.iter_mut().enumerate() {
            let t = (k + i + 1) as f64 * ms.dt;
            *r = plan.zmp_at(t);
            polys.push(plan.support_polygon_at(t, &sole)?);
        }
        let step = mpc.solve(&x, &refs_h, &polys)?;
        let m = mpc.model();
        for (axis, xs) in x.iter_mut().enumerate() {
            *xs = m.a * *xs + m.b * step.jerk[axis];
        }
        let zmp = Vector2::new((m.c * x[0])[0], (m.c * x[1])[0]);
        mpc_err = mpc_err.max((zmp - refs_h[0]).abs().max());
        min_margin = min_margin.min(polys[0].signed_distance(&zmp));
    }
    let mpc_tick = t_mpc.elapsed().as_secs_f64() / ticks as f64;
    let mpc_json = serde_json::json!({"setup_s": mpc_setup, "per_sample_s": mpc_tick, "max_zmp_err_m": mpc_err,
        "min_polygon_margin_m": min_margin, "ticks": ticks, "dt": ms.dt, "horizon": ms.horizon});

    let mut polygons = Vec::new();
    for k in 0..=ticks + ms.horizon + 1 {
        let poly = plan.support_polygon_at(k as f64 * ms.dt, &sole)?;
        polygons.push(
            poly.vertices()
                .iter()
                .map(|v| [v.x, v.y])
                .collect::<Vec<_>>(),
        );
    }
    let out = serde_json::json!({
        "mpc_polygons": polygons,
        "dt": s.dt, "z_c": s.z_c, "g": s.g, "n_l": 320, "q_e": s.q_e, "r": s.r,
        "duration": plan.duration(), "knots": knots,
        "sole": {"toe": sole.toe, "heel": sole.heel, "lateral": sole.lateral, "medial": sole.medial},
        "steps": steps.iter().map(|f| [f.position.x, f.position.y, f.yaw]).collect::<Vec<_>>(),
        "preview": preview, "closed_form": closed_form, "mpc": mpc_json,
    });
    println!("{out}");
    Ok(())
}

//! Speed targets of poise-zmp (issue 3): preview `step` (two axes, N_L = 320) median
//! ≤ 200 ns; gains ≤ 2 ms; Tedrake's closed form for the whole reference walk.
#![allow(missing_docs)]

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use nalgebra::Vector4;
use poise_zmp::plan::PolySegment;
use poise_zmp::{
    ClosedFormLqr, ClosedFormSettings, FootPose, FootstepPlan, GaitTiming, PreviewController,
    PreviewGains, PreviewSettings, SegmentSolution, Side, straight_walk,
};

fn reference_steps() -> Vec<FootPose> {
    let mut buf = vec![FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    straight_walk(10, 0.3, 0.2, Side::Right, &mut buf).unwrap();
    buf
}

fn bench_preview(c: &mut Criterion) {
    let steps = reference_steps();
    let plan = FootstepPlan::new(&steps, GaitTiming::default(), Vector2::zeros()).unwrap();
    let s = PreviewSettings::default();
    let mut refs = Vec::new();
    refs.resize(plan.sample_count(s.dt).unwrap(), Vector2::zeros());
    plan.sample_into(s.dt, &mut refs).unwrap();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, refs[0]).unwrap());
    let mut stream = refs.iter().copied().cycle();
    ctl.prime(&mut stream);
    c.bench_function("preview_step_2axes_nl320", |b| {
        b.iter(|| {
            let next = stream.next().unwrap_or_default();
            black_box(ctl.step(black_box(next)))
        })
    });
    c.bench_function("preview_gains_nl320", |b| {
        b.iter(|| black_box(PreviewGains::<320>::solve(black_box(&s))))
    });
}

fn bench_closed_form(c: &mut Criterion) {
    let steps = reference_steps();
    let plan = FootstepPlan::new(&steps, GaitTiming::default(), Vector2::zeros()).unwrap();
    let mut segs = vec![
        PolySegment {
            t0: 0.0,
            duration: 0.0,
            coeffs: [Vector2::zeros(); 4]
        };
        plan.knot_count()
    ];
    let n = plan.segments_into(&mut segs).unwrap();
    let p0 = plan.zmp_at(0.0);
    let x0 = Vector4::new(p0.x, p0.y, 0.0, 0.0);
    let mut sol = vec![SegmentSolution::default(); n];
    c.bench_function("tedrake_plan_reference_walk", |b| {
        b.iter(|| {
            let lqr = ClosedFormLqr::new(&ClosedFormSettings::default()).unwrap();
            let planned = lqr
                .plan(black_box(&segs[..n]), &x0, &mut sol)
                .map(|p| p.t_final());
            black_box(planned)
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = bench_preview, bench_closed_form
}
criterion_main!(benches);

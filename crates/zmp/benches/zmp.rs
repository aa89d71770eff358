//! Speed targets of poise-zmp (issue 3): preview `step` (two axes, N_L = 320) median
//! ≤ 200 ns; gains ≤ 2 ms; Tedrake's closed form for the whole reference walk; support
//! polygons of soles (issue 6: the markerless paths must not get slower).
#![allow(missing_docs)]

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::Vector2;
use nalgebra::Vector4;
use poise_zmp::plan::PolySegment;
use poise_zmp::{
    ClosedFormLqr, ClosedFormSettings, ConvexPolygon, FootPose, FootstepPlan, GaitTiming,
    PreviewController, PreviewGains, PreviewSettings, SegmentSolution, Side, Sole, straight_walk,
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

/// Support polygons of sole rectangles (a foot without markers, e.g. the CLI's body-state
/// logs) and of marker feet, along a synthetic walk: one foot (4 corners: the outline
/// path `update_hull_ccw` against `update_hull_of_soles`), two feet (8 corners: the
/// general hull against `update_hull_of_soles`), two marker feet (10 points).
fn bench_soles(c: &mut Criterion) {
    let rect = |x: f64, y: f64| {
        let (b, f, w) = (x - 0.05, x + 0.17, 0.05);
        Sole::Quad([
            Vector2::new(b, y - w),
            Vector2::new(f, y - w),
            Vector2::new(f, y + w),
            Vector2::new(b, y + w),
        ])
    };
    let fan = |x: f64, y: f64, k: usize| {
        // MT1 wanders about the toe, as MT2 does on the treadmill trial.
        let wobble = 0.002 * (k as f64 * 0.7).sin();
        Sole::Fan {
            back_left: Vector2::new(x - 0.05, y + 0.03),
            back_right: Vector2::new(x - 0.05, y - 0.03),
            front: [
                Vector2::new(x + 0.165 + wobble, y + wobble),
                Vector2::new(x + 0.11, y + 0.04 * y.signum()),
                Vector2::new(x + 0.17, y),
            ],
        }
    };
    let walk: Vec<(f64, f64)> = (0..256)
        .map(|k| {
            let t = k as f64 / 256.0;
            (0.3 * (t * core::f64::consts::TAU).sin(), 0.6 * t)
        })
        .collect();
    let ones: Vec<Sole> = walk.iter().map(|&(l, _)| rect(l, 0.1)).collect();
    let twos: Vec<[Sole; 2]> = walk
        .iter()
        .map(|&(l, r)| [rect(l, 0.1), rect(r, -0.1)])
        .collect();
    let markers: Vec<[Sole; 2]> = walk
        .iter()
        .enumerate()
        .map(|(k, &(l, r))| [fan(l, 0.1, k), fan(r, -0.1, k)])
        .collect();
    let points = |s: &[Sole]| {
        let mut v = Vec::new();
        for s in s {
            let (p, n) = s.points();
            v.extend_from_slice(&p[..n]);
        }
        v
    };
    let one_pts: Vec<Vec<Vector2<f64>>> = ones
        .iter()
        .map(|s| points(core::slice::from_ref(s)))
        .collect();
    let two_pts: Vec<Vec<Vector2<f64>>> = twos.iter().map(|s| points(s)).collect();
    let marker_pts: Vec<Vec<Vector2<f64>>> = markers.iter().map(|s| points(s)).collect();
    let mut g = c.benchmark_group("soles");
    let mut poly = ConvexPolygon::<12>::default();
    let mut i = 0usize;
    let mut next = || {
        i = (i + 1) % 256;
        i
    };
    g.bench_function("one_rectangle_update_hull_ccw", |b| {
        b.iter(|| black_box(poly.update_hull_ccw(black_box(&one_pts[next()]))))
    });
    g.bench_function("one_rectangle_update_hull_of_soles", |b| {
        b.iter(|| {
            black_box(poly.update_hull_of_soles(black_box(core::slice::from_ref(&ones[next()]))))
        })
    });
    g.bench_function("two_rectangles_update_hull", |b| {
        b.iter(|| black_box(poly.update_hull(black_box(&two_pts[next()]))))
    });
    g.bench_function("two_rectangles_update_hull_of_soles", |b| {
        b.iter(|| black_box(poly.update_hull_of_soles(black_box(&twos[next()]))))
    });
    g.bench_function("two_marker_feet_update_hull", |b| {
        b.iter(|| black_box(poly.update_hull(black_box(&marker_pts[next()]))))
    });
    g.bench_function("two_marker_feet_update_hull_of_soles", |b| {
        b.iter(|| black_box(poly.update_hull_of_soles(black_box(&markers[next()]))))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = bench_preview, bench_closed_form, bench_soles
}
criterion_main!(benches);

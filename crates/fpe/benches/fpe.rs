//! Criterion benchmarks: SFPE solve over seeded pushes, the per-sample advisor (also over
//! a synthetic walk, cold and warm-started), capture point and capture regions. Short
//! runs (`--warm-up-time 1 --measurement-time 3`).

#[path = "common/walk.rs"]
mod walk;

use core::hint::black_box;
use core::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use nalgebra::{Vector2, Vector3};
use poise_fpe::*;

/// Seeded pushes: directions and speeds from a fixed LCG.
fn scenarios(n: usize) -> Vec<PushScenario> {
    let mut next = walk::uniform(0x5eed);
    (0..n)
        .map(|_| {
            let push = Push {
                direction: next() * core::f64::consts::TAU,
                speed: 0.2 + 1.6 * next(),
                detection_angle: 0.1,
            };
            push_scenario(&Body::default(), &push, 0.0, STANDARD_GRAVITY).unwrap()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let sc = scenarios(64);
    let settings = SfpeSettings::default();
    let mut g = c.benchmark_group("fpe");
    g.warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let mut i = 0;
    g.bench_function("sfpe_solve_seeded_pushes", |b| {
        b.iter(|| {
            i = (i + 1) % sc.len();
            black_box(sfpe(&sc[i].sip, &sc[i].detected, &settings))
        });
    });
    let paper = push_scenario(
        &Body::default(),
        &Push {
            direction: 110f64.to_radians(),
            speed: 0.5,
            detection_angle: 0.1,
        },
        0.0,
        STANDARD_GRAVITY,
    )
    .unwrap();
    g.bench_function("sfpe_solve_section6_110deg", |b| {
        b.iter(|| black_box(sfpe(&paper.sip, black_box(&paper.detected), &settings)))
    });
    let adv = StepAdvisor::new(Body::default(), StepSettings::default()).unwrap();
    let input = StepInput {
        pivot: Vector3::zeros(),
        com: Vector3::new(0.07, 0.03, 0.97),
        com_velocity: Vector3::new(0.5, 0.2, -0.04),
        heading: 0.0,
    };
    g.bench_function("step_advisor_assess", |b| {
        b.iter(|| black_box(adv.assess(black_box(&input))))
    });
    // The Assessor's walking case: the XCoM past the front foot, the CoM 0.25 m behind
    // it moving towards it (the SFPE flies it over the foot first), requirement only.
    let walking = StepInput {
        pivot: Vector3::new(0.7, -0.05, 0.0),
        com: Vector3::new(0.45, 0.02, 0.99),
        com_velocity: Vector3::new(1.2, 0.1, -0.01),
        heading: 0.05,
    };
    g.bench_function("step_advisor_requirement_walking", |b| {
        b.iter(|| black_box(adv.requirement(black_box(&walking))))
    });
    // The walk, consecutive samples 10 ms apart through the advisor: every sample cold,
    // and warm-started from the previous one (one hint along the walk).
    let walk = walk::synthetic(2000, 0.01);
    let wadv = walk::advisor(70.0, 1.70);
    let mut k = 0;
    g.bench_function("step_advisor_requirement_walk_cold", |b| {
        b.iter(|| {
            k = (k + 1) % walk.len();
            black_box(wadv.requirement(black_box(&walk[k].input)))
        });
    });
    let mut hint = SfpeHint::default();
    let mut k = 0;
    g.bench_function("step_advisor_requirement_walk_warm", |b| {
        b.iter(|| {
            k = (k + 1) % walk.len();
            if k == 0 {
                hint.clear(); // the walk restarts: a new stream
            }
            black_box(wadv.requirement_warm(black_box(&walk[k].input), &mut hint))
        });
    });
    let cs = CaptureSettings::default();
    g.bench_function("capture_point", |b| {
        b.iter(|| {
            black_box(capture_point(
                black_box(&input.com),
                black_box(&input.com_velocity),
                0.0,
                STANDARD_GRAVITY,
            ))
        })
    });
    g.bench_function("capture_point_and_regions", |b| {
        b.iter(|| {
            let (xi, w0) = capture_point(
                black_box(&input.com),
                black_box(&input.com_velocity),
                0.0,
                STANDARD_GRAVITY,
            )
            .unwrap();
            black_box(capture_regions(&xi, black_box(&Vector2::zeros()), w0, &cs))
        });
    });
    let st = PlanarState {
        x: 0.07,
        h: 0.97,
        vx: 0.5,
        vz: -0.04,
    };
    g.bench_function("fpe2d", |b| {
        b.iter(|| black_box(fpe2d(black_box(&st), 75.0, 11.8, STANDARD_GRAVITY)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

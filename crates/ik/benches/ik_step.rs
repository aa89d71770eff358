//! One IK iteration (FK + Jacobian + weighted solve + PI correction + integration),
//! 15 DOF × 17 rows. Target: median ≤ 3 µs.
#![allow(missing_docs)]

use core::hint::black_box;
use criterion::{Criterion, criterion_group, criterion_main};
use poise_ik::{
    Biped, FloatingState, IkSettings, IkSolver, Support, TaskReference, forward, jacobian, task,
};

fn scenario() -> (Biped, FloatingState, TaskReference) {
    let biped = Biped::from_height(1.75).expect("valid height");
    let state = FloatingState::standing(&biped, Support::LEFT_HEEL, 0.3);
    let mut x = forward(&biped, &state);
    x[task::COG_POSITION] += 0.02;
    x[task::COG_POSITION + 2] -= 0.01;
    x[task::F2_POSITION] += 0.05;
    x[task::F2_POSITION + 2] += 0.03;
    let mut xdot = x * 0.0;
    xdot[task::COG_POSITION] = 1.0;
    (biped, state, TaskReference { x, xdot })
}

fn bench(c: &mut Criterion) {
    let (biped, start, reference) = scenario();
    let mut group = c.benchmark_group("ik");
    group.warm_up_time(core::time::Duration::from_secs(1));
    group.measurement_time(core::time::Duration::from_secs(3));
    let mut ik = IkSolver::new(IkSettings::default()).expect("valid settings");
    group.bench_function("step_15dof_17rows", |b| {
        let mut state = start;
        b.iter(|| {
            // Re-start every 64 steps so the posture stays in the same region.
            if ik.integral()[0].abs() > 1.0 {
                ik.reset();
            }
            state = start;
            black_box(ik.step(&biped, black_box(&mut state), black_box(&reference), 0.001))
        });
    });
    group.bench_function("fk_task_vector", |b| {
        b.iter(|| black_box(forward(&biped, black_box(&start))))
    });
    group.bench_function("fk_plus_jacobian", |b| {
        b.iter(|| black_box(jacobian(&biped, black_box(&start))))
    });
    #[cfg(feature = "std")]
    {
        let mut ikq = IkSolver::new(IkSettings::default()).expect("valid settings");
        group.bench_function("step_clarabel_qp", |b| {
            b.iter(|| {
                let mut state = start;
                black_box(ikq.step_with(
                    &biped,
                    &mut state,
                    &reference,
                    0.001,
                    poise_ik::qp::clarabel_step,
                ))
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);

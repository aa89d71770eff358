//! One IK iteration (FK + Jacobian + weighted solve + PI correction + integration),
//! 15 DOF × 17 rows. Target: median ≤ 3 µs.
//!
//! Two groups: `ik` (criterion's wall clock) and `ik_cpu` (the thread's on-CPU time,
//! clock_gettime(CLOCK_THREAD_CPUTIME_ID)), because the shared 2-core build machine is
//! often loaded 5–10× and wall time then measures the neighbours.
#![allow(missing_docs)]

use core::hint::black_box;
use criterion::measurement::{Measurement, ValueFormatter};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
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

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

fn cpu_ns() -> u64 {
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; CLOCK_THREAD_CPUTIME_ID = 3 on Linux.
    let rc = unsafe { clock_gettime(3, &mut ts) };
    if rc == 0 {
        (ts.sec as u64) * 1_000_000_000 + ts.nsec as u64
    } else {
        0
    }
}

/// The thread's on-CPU time as a criterion measurement, in ns.
struct CpuTime;

struct NsFormatter;

impl ValueFormatter for NsFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        let (div, unit) = if typical < 1e3 {
            (1.0, "ns")
        } else if typical < 1e6 {
            (1e3, "µs")
        } else {
            (1e6, "ms")
        };
        for v in values.iter_mut() {
            *v /= div;
        }
        unit
    }
    fn scale_throughputs(
        &self,
        _typical: f64,
        _t: &Throughput,
        values: &mut [f64],
    ) -> &'static str {
        for v in values.iter_mut() {
            *v = 1e9 / *v;
        }
        "elem/s"
    }
    fn scale_for_machines(&self, _values: &mut [f64]) -> &'static str {
        "ns"
    }
}

impl Measurement for CpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        cpu_ns()
    }
    fn end(&self, i: u64) -> u64 {
        cpu_ns().saturating_sub(i)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NsFormatter
    }
}

fn bench_cpu(c: &mut Criterion<CpuTime>) {
    let (biped, start, reference) = scenario();
    let mut group = c.benchmark_group("ik_cpu");
    group.warm_up_time(core::time::Duration::from_secs(1));
    group.measurement_time(core::time::Duration::from_secs(3));
    let mut ik = IkSolver::new(IkSettings::default()).expect("valid settings");
    group.bench_function("step_15dof_17rows", |b| {
        b.iter(|| {
            if ik.integral()[0].abs() > 1.0 {
                ik.reset();
            }
            let mut state = start;
            black_box(ik.step(&biped, black_box(&mut state), black_box(&reference), 0.001))
        });
    });
    // The stages of one step, each on its own (on-CPU time): FK to the task vector, FK +
    // Jacobian, the normal equations (FK + Jacobian + PI correction + H, g, velocity
    // box), and the bounded solve of those normal equations.
    group.bench_function("stage_fk_task_vector", |b| {
        b.iter(|| black_box(forward(&biped, black_box(&start))))
    });
    group.bench_function("stage_fk_plus_jacobian", |b| {
        b.iter(|| black_box(jacobian(&biped, black_box(&start))))
    });
    group.bench_function("stage_normal_equations", |b| {
        b.iter(|| {
            if ik.integral()[0].abs() > 1.0 {
                ik.reset();
            }
            black_box(ik.normal_equations(&biped, black_box(&start), black_box(&reference), 0.001))
        });
    });
    let (n, ..) = ik.normal_equations(&biped, &start, &reference, 0.001);
    group.bench_function("stage_bounded_solve", |b| {
        b.iter(|| {
            let mut x = poise_ik::JointVector::zeros();
            let n = black_box(&n);
            let r = poise_ik::solve_box_qp(&n.h, &n.g, &n.lo, &n.hi, 64, &mut x);
            black_box((r, x))
        });
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    let (biped, start, reference) = scenario();
    let mut group = c.benchmark_group("ik");
    group.warm_up_time(core::time::Duration::from_secs(1));
    group.measurement_time(core::time::Duration::from_secs(3));
    let mut ik = IkSolver::new(IkSettings::default()).expect("valid settings");
    group.bench_function("step_15dof_17rows", |b| {
        b.iter(|| {
            // Every iteration steps from the same posture; the integral is bounded.
            if ik.integral()[0].abs() > 1.0 {
                ik.reset();
            }
            let mut state = start;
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
criterion_group! {
    name = cpu;
    config = Criterion::default().with_measurement(CpuTime);
    targets = bench_cpu
}
criterion_main!(benches, cpu);

//! On-CPU time of one IK step (FK + Jacobian + weighted solve + PI correction), read
//! from /proc/thread-self/schedstat so that a loaded machine does not inflate it
//! (criterion's wall-clock medians do). Linux only. Prints JSON.
#![allow(missing_docs)]

use poise_ik::*;

#[repr(C)]
struct Timespec {
    sec: i64,
    nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// Nanoseconds this thread has spent on a CPU: clock_gettime(CLOCK_THREAD_CPUTIME_ID),
/// what Python's time.thread_time_ns() reads (Linux x86-64).
fn cpu_ns() -> u64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { sec: 0, nsec: 0 };
    // SAFETY: `ts` is a valid, writable timespec; the call has no other effect.
    let rc = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    if rc == 0 {
        (ts.sec as u64) * 1_000_000_000 + ts.nsec as u64
    } else {
        0
    }
}

fn main() {
    let biped = Biped::from_height(1.75).expect("height");
    let start = FloatingState::standing(&biped, Support::LEFT_HEEL, 0.3);
    let mut x = forward(&biped, &start);
    x[task::COG_POSITION] += 0.02;
    x[task::COG_POSITION + 2] -= 0.01;
    x[task::F2_POSITION] += 0.05;
    x[task::F2_POSITION + 2] += 0.03;
    let mut xdot = TaskVector::zeros();
    xdot[task::COG_POSITION] = 1.0;
    let reference = TaskReference { x, xdot };
    let mut ik = IkSolver::new(IkSettings::default()).expect("settings");
    // Optional arguments: steps per sample, samples (e.g. `2000 3` under callgrind).
    let arg = |i: usize, d: u32| {
        std::env::args()
            .nth(i)
            .and_then(|v| v.parse().ok())
            .unwrap_or(d)
    };
    let n = arg(1, 20_000);
    let reps = arg(2, 15);
    let mut samples = Vec::new();
    let mut sink = 0.0;
    for _ in 0..reps {
        let t0 = cpu_ns();
        for _ in 0..n {
            let mut s = start;
            let r = ik.step(&biped, &mut s, &reference, 0.001);
            sink += core::hint::black_box(r.theta_dot[0]);
        }
        samples.push((cpu_ns() - t0) as f64 / 1e3 / f64::from(n));
        ik.reset();
    }
    samples.sort_by(f64::total_cmp);
    let fk = {
        let t0 = cpu_ns();
        for _ in 0..n {
            sink += core::hint::black_box(forward(&biped, core::hint::black_box(&start)))[0];
        }
        (cpu_ns() - t0) as f64 / 1e3 / f64::from(n)
    };
    println!(
        "{{\"step_cpu_us_median\": {}, \"step_cpu_us_min\": {}, \"fk_cpu_us\": {}, \"sink\": {}}}",
        samples[samples.len() / 2],
        samples[0],
        fk,
        sink.is_finite()
    );
}

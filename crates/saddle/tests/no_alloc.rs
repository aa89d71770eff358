//! Zero allocations per sample after set-up: a counting global allocator around
//! `SaddleSpace::evaluate` and the gait generator (its own test binary, so no other
//! test's allocations are counted).
#![allow(unsafe_code)] // a GlobalAlloc impl is unsafe by definition; test-only

use core::alloc::{GlobalAlloc, Layout};
use core::cell::Cell;
use core::sync::atomic::{AtomicUsize, Ordering};
use std::alloc::System;

use nalgebra::{Vector2, Vector3};
use poise_saddle::{ComTrajectory, GaitSample, GaitSettings, SaddleInput, SaddleSpace};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only this test's thread is counted: the harness's main thread allocates while it
    // waits (output capture, timing), which is not our per-sample path.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards to the system allocator; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn evaluate_and_generate_do_not_allocate() {
    // Set-up (may allocate: the test harness, settings).
    let space = SaddleSpace::default();
    let gait = ComTrajectory::new(GaitSettings::default()).expect("default gait");
    let mut buf = [gait.sample(0.0).expect("sample"); 64];
    let bad = SaddleInput {
        left: Vector2::new(f64::NAN, 0.0),
        right: Vector2::zeros(),
        h_left: 1.0,
        h_right: 1.0,
        com: Vector3::zeros(),
        com_velocity: Vector3::zeros(),
        mass: 70.0,
    };

    COUNTING.with(|c| c.set(true));
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut acc = 0.0;
    for k in 0..1000 {
        let t = k as f64 * 0.01;
        let s: GaitSample = gait.sample(t).expect("sample");
        let state = space
            .evaluate(&SaddleInput {
                left: s.left,
                right: s.right,
                h_left: 1.0,
                h_right: 1.0,
                com: s.com,
                com_velocity: s.com_velocity,
                mass: 70.0,
            })
            .expect("evaluate");
        acc += state.com_margin.distance + state.xcom_margin.distance;
        let m = space
            .margins(&SaddleInput {
                left: s.left,
                right: s.right,
                h_left: 1.0,
                h_right: 1.0,
                com: s.com,
                com_velocity: s.com_velocity,
                mass: 70.0,
            })
            .expect("margins");
        acc += m.xcom.distance;
        // Errors do not allocate either.
        acc += f64::from(u8::from(space.evaluate(&bad).is_err()));
    }
    gait.fill(0.0, 0.01, &mut buf).expect("fill");
    for s in gait.samples(0.0, 0.01, 100) {
        acc += s.map(|s| s.com.z).unwrap_or(0.0);
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(acc.is_finite());
    assert_eq!(after - before, 0, "allocations on the per-sample path");
    // The counter itself works: a Vec allocates once.
    let v = black_box_vec();
    assert!(ALLOCS.load(Ordering::SeqCst) > after && v.len() == 10);
}

fn black_box_vec() -> Vec<u8> {
    core::hint::black_box(vec![1u8; 10])
}

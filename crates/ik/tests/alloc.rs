//! Zero allocations per IK step after set-up (its own test binary: the counting global
//! allocator sees only this test).
#![allow(missing_docs)]

use core::alloc::{GlobalAlloc, Layout};
use core::sync::atomic::{AtomicUsize, Ordering};
use poise_ik::*;
use std::alloc::System;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

std::thread_local! {
    // Only this test's thread counts: the harness's own threads may allocate meanwhile.
    static COUNTING: core::cell::Cell<bool> = const { core::cell::Cell::new(false) };
}

fn count() {
    if COUNTING.with(core::cell::Cell::get) {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
    }
}

// SAFETY: forwards to the system allocator, only counting.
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
fn ik_step_fk_jacobian_rebase_and_urdf_do_not_allocate() {
    let biped = Biped::from_height(1.75).unwrap();
    let mut state = FloatingState::standing(&biped, Support::LEFT_HEEL, 0.3);
    let mut ik = IkSolver::new(IkSettings::default()).unwrap();
    let mut x = forward(&biped, &state);
    x[task::COG_POSITION] += 0.05;
    x[task::COG_POSITION + 2] += 0.5; // out of reach: bounds active
    let mut xdot = TaskVector::zeros();
    xdot[task::COG_POSITION] = 0.3;
    let reference = TaskReference { x, xdot };
    let mut sink = 0.0;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    for n in 0..1000 {
        let r = ik.step(&biped, &mut state, &reference, 0.001);
        sink += r.error[0];
        let j = jacobian(&biped, &state);
        sink += j[(0, 0)];
        if n % 250 == 0 {
            let next = if state.support.side == Side::Left {
                Support::RIGHT_TOE
            } else {
                Support::LEFT_HEEL
            };
            let old = state.support;
            state = state.rebase(&biped, next);
            ik.on_support_change(old, next);
        }
        let (res, _) = ik.solve_position(&biped, &mut state, &reference.x, 0.01, 1e-9, 2);
        sink += res.error[1];
    }
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(sink.is_finite());
    assert_eq!(after - before, 0, "allocations in the IK loop");
    // The counter does count: one Vec is one allocation.
    COUNTING.with(|c| c.set(true));
    let v = core::hint::black_box(vec![1u8; 16]);
    COUNTING.with(|c| c.set(false));
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst) - after, 1);
    drop(v);
}

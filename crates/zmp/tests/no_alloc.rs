//! Zero allocations per preview step after set-up (counting global allocator, its own
//! test binary, counting only the measuring thread).

use core::alloc::{GlobalAlloc, Layout};
use core::cell::Cell;
use core::sync::atomic::{AtomicUsize, Ordering};
use std::alloc::System;

use nalgebra::Vector2;
use poise_zmp::{
    FootPose, FootstepPlan, GaitTiming, Omega0, PreviewController, PreviewSettings, Side,
    SoleRectangle, capture_point, straight_walk,
};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the measuring thread is counted: the harness's main thread allocates while it
    // waits (output capture, the "running for over 60 seconds" notice on a loaded
    // machine), which is not the per-sample path.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

fn count() {
    if COUNTING.with(Cell::get) {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
    }
}

/// Allocations made by this thread while `f` runs.
fn allocations_in<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = ALLOCS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let out = f();
    COUNTING.with(|c| c.set(false));
    (out, ALLOCS.load(Ordering::SeqCst) - before)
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
fn preview_step_and_margins_allocate_nothing() {
    let mut buf = [FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    let steps = straight_walk(10, 0.3, 0.2, Side::Right, &mut buf).unwrap();
    let plan = FootstepPlan::new(steps, GaitTiming::default(), Vector2::zeros()).unwrap();
    let s = PreviewSettings::default();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, plan.zmp_at(0.0)).unwrap());
    let mut stream = plan.stream(s.dt);
    ctl.prime(&mut stream);
    let sole = SoleRectangle::default();
    let w = Omega0::new(s.z_c, s.g).unwrap();
    let n = plan.sample_count(s.dt).unwrap();
    let (worst, allocs) = allocations_in(|| {
        let mut worst = f64::INFINITY;
        for k in 0..n {
            let out = ctl.step(stream.next().unwrap_or_default()).unwrap();
            // What the facade does per sample: polygon, capture point, signed distances.
            let poly = plan.support_polygon_at(k as f64 * s.dt, &sole).unwrap();
            let xi = capture_point(&out.com, &out.com_velocity, w);
            worst = worst
                .min(poly.signed_distance(&out.zmp))
                .min(poly.signed_distance(&xi) + 1.0);
            if k == 100 {
                ctl.set_preview(50, Vector2::new(0.01, 0.0)).unwrap();
            }
        }
        worst
    });
    assert!(worst.is_finite());
    assert_eq!(allocs, 0, "allocations during {n} steps");
    // The counter sees this thread's allocations.
    let (v, allocs) = allocations_in(|| vec![0u8; 10]);
    assert!(allocs > 0 && v.len() == 10);
}

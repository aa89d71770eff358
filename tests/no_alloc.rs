//! Zero heap allocations per sample after set-up: a counting global allocator around
//! the front end and the assessor on a real trial (skipped, saying so, without
//! `../shared/data/`).
#![allow(missing_docs, unsafe_code)]

mod common;

use core::alloc::{GlobalAlloc, Layout};
use core::cell::Cell;
use core::sync::atomic::{AtomicUsize, Ordering};
use std::alloc::System;

use poise::{
    Assessor, AssessorSettings, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Subject,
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
static A: Counting = Counting;

#[test]
fn no_allocation_per_sample() {
    let Some(d) = common::data_dir() else {
        println!("SKIPPED: ../shared/data not found");
        return;
    };
    let t = common::load(&d.join("gaitalytics/treadmill_events.c3d"));
    let map = MarkerMap::resolve(Preset::Any, t.labels.iter().map(String::as_str));
    let (subject, _) = Subject::from_record(&t.subject);
    let mut front = MarkerFrontEnd::new(FrontEndSettings::default(), map, t.rate).unwrap();
    let mut a = Assessor::new(AssessorSettings::default(), subject).unwrap();
    let ((n, stable), allocs) = allocations_in(|| {
        let (mut n, mut stable) = (0usize, 0usize);
        for (k, frame) in t.frames.iter().enumerate() {
            if let Some(s) = front.push(t.times[k], frame, &t.plates[k]).sample {
                let v = a.assess(&s);
                n += 1;
                stable += usize::from(v.xcom_margin.is_finite());
            }
        }
        while let Some(s) = front.finish() {
            let _ = a.assess(&s);
            n += 1;
        }
        (n, stable)
    });
    assert_eq!(allocs, 0, "allocations during {n} samples");
    assert_eq!(n, t.frames.len());
    assert!(stable > 0);
    // The counter sees this thread's allocations.
    let (v, allocs) = allocations_in(|| vec![0u8; 10]);
    assert!(allocs > 0 && v.len() == 10);
}

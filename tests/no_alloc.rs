//! Zero heap allocations per sample after set-up: a counting global allocator around
//! the front end and the assessor on a real trial (skipped, saying so, without
//! `../shared/data/`).
#![allow(missing_docs, unsafe_code)]

mod common;

use core::alloc::{GlobalAlloc, Layout};
use core::sync::atomic::{AtomicUsize, Ordering};
use std::alloc::System;

use poise::{
    Assessor, AssessorSettings, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Subject,
};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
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
    let mut n = 0usize;
    let mut stable = 0usize;
    let before = ALLOCS.load(Ordering::SeqCst);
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
    let after = ALLOCS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations during {n} samples");
    assert_eq!(n, t.frames.len());
    assert!(stable > 0);
}

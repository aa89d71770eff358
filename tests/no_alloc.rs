//! Zero heap allocations per sample after set-up: a counting global allocator around
//! the front end and the assessor on a real trial (skipped, saying so, without
//! `../shared/data/`).
#![allow(missing_docs)]

mod common;

use poise::{
    Assessor, AssessorSettings, FrontEndSettings, MarkerFrontEnd, MarkerMap, Preset, Subject,
};

#[global_allocator]
static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;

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
    let ((n, stable), allocs) = poise_alloc_count::allocations_in(|| {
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
    let (v, allocs) = poise_alloc_count::allocations_in(|| vec![0u8; 10]);
    assert!(allocs > 0 && v.len() == 10);
}

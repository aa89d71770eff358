//! Zero allocations per solve: a counting global allocator around the per-sample path
//! (StepAdvisor::assess: capture point, regions, planar FPE, SFPE; the warm-started
//! requirement) and the simulator.

use core::alloc::{GlobalAlloc, Layout};
use core::sync::atomic::{AtomicUsize, Ordering};
use std::alloc::System;

use nalgebra::Vector3;
use poise_fpe::*;

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator unchanged; only counts calls.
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
fn no_allocation_per_solve() {
    let adv = StepAdvisor::new(Body::default(), StepSettings::default()).unwrap();
    let sc = push_scenario(
        &Body::default(),
        &Push {
            direction: 1.9,
            speed: 0.5,
            detection_angle: 0.1,
        },
        0.0,
        STANDARD_GRAVITY,
    )
    .unwrap();
    let mut hint = SfpeHint::default();
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut found = 0;
    for k in 0..200 {
        let a = f64::from(k) * 0.0314;
        let input = StepInput {
            pivot: Vector3::zeros(),
            com: Vector3::new(0.08 * a.cos(), 0.08 * a.sin(), 0.97),
            com_velocity: Vector3::new(0.6 * a.cos(), 0.6 * a.sin(), -0.03),
            heading: 0.0,
        };
        let _ = adv.requirement_warm(&input, &mut hint);
        if let Ok(adv) = adv.assess(&input) {
            found += usize::from(matches!(adv.requirement, StepRequirement::Step { .. }));
        }
        let _ = adv.assess(&StepInput {
            com: Vector3::new(f64::NAN, 0.0, 1.0),
            ..input
        });
    }
    let r = sfpe(&sc.sip, &sc.detected, &SfpeSettings::default()).unwrap();
    let o = simulate_step(
        &sc.sip,
        &sc.detected,
        r.step.alpha,
        r.step.alpha_z,
        &SimSettings::default(),
    )
    .unwrap();
    let after = ALLOCS.load(Ordering::SeqCst);
    assert_eq!(after - before, 0, "allocations on the per-sample path");
    assert!(found > 150 && o.came_to_rest);
}

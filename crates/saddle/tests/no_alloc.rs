//! Zero allocations per sample after set-up: a counting global allocator around
//! `SaddleSpace::evaluate` and the gait generator (its own test binary, so no other
//! test's allocations are counted; only this thread's).

use nalgebra::{Vector2, Vector3};
use poise_saddle::{ComTrajectory, GaitSample, GaitSettings, SaddleInput, SaddleSpace};

#[global_allocator]
static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;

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

    let (acc, allocs) = poise_alloc_count::allocations_in(|| {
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
        acc
    });
    assert!(acc.is_finite());
    assert_eq!(allocs, 0, "allocations on the per-sample path");
    // The counter itself works: a Vec allocates once.
    let (v, allocs) = poise_alloc_count::allocations_in(black_box_vec);
    assert!(allocs > 0 && v.len() == 10);
}

fn black_box_vec() -> Vec<u8> {
    core::hint::black_box(vec![1u8; 10])
}

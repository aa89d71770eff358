//! Zero allocations per IK step after set-up (its own test binary: the counting global
//! allocator sees only this test).
#![allow(missing_docs)]

use poise_ik::*;

#[global_allocator]
static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;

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
    let ((), allocs) = poise_alloc_count::allocations_in(|| {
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
    });
    assert!(sink.is_finite());
    assert_eq!(allocs, 0, "allocations in the IK loop");
    // The counter does count: one Vec is one allocation.
    let (v, allocs) = poise_alloc_count::allocations_in(|| core::hint::black_box(vec![1u8; 16]));
    assert_eq!(allocs, 1);
    drop(v);
}

//! Zero allocations per preview step after set-up (counting global allocator, its own
//! test binary, counting only the measuring thread).

use nalgebra::Vector2;
use poise_zmp::{
    FootPose, FootstepPlan, GaitTiming, Omega0, PreviewController, PreviewSettings, Side,
    SoleRectangle, capture_point, straight_walk,
};

#[global_allocator]
static ALLOCATOR: poise_alloc_count::CountingAllocator = poise_alloc_count::CountingAllocator;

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
    let (worst, allocs) = poise_alloc_count::allocations_in(|| {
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
    let (v, allocs) = poise_alloc_count::allocations_in(|| vec![0u8; 10]);
    assert!(allocs > 0 && v.len() == 10);
}

//! Shared test fixtures: the reference scenario of issue 3.
#![allow(dead_code, unreachable_pub)]

use nalgebra::Vector2;
use poise_zmp::{FootPose, FootstepPlan, GaitTiming, PreviewSettings, Side, straight_walk};

/// 10 footsteps, 0.3 m long, 0.2 m wide, after the initial stance.
pub fn reference_steps() -> Vec<FootPose> {
    let mut buf = vec![FootPose::new(0.0, 0.0, 0.0, Side::Left); 12];
    straight_walk(10, 0.3, 0.2, Side::Right, &mut buf).unwrap();
    buf
}

/// SS 0.7, DS 0.1, initial stand 2.0 (≥ 1.6 s preview), final stand 2.0.
pub fn reference_plan(steps: &[FootPose]) -> FootstepPlan<'_> {
    FootstepPlan::new(steps, GaitTiming::default(), Vector2::zeros()).unwrap()
}

/// T 5 ms, z_c 0.8, Q_e 1, Q_x 0, R 1e-6.
pub fn reference_settings() -> PreviewSettings {
    PreviewSettings::default()
}

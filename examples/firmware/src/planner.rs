//! The firmware's gait planner: a straight walk of footsteps (poise-zmp's footstep plan,
//! DESIGN §4 (a)), repeated, sampled for the ZMP reference the preview step needs
//! N_L + 1 samples ahead. A real exoskeleton would get its footsteps from the user
//! interface or a higher-level planner; the tick does not care where they come from.

use nalgebra::Vector2;
use poise_zmp::{FootPose, FootstepPlan, GaitTiming, Side, ZmpError, straight_walk};

/// Footsteps in the plan: the initial stance pair plus this many minus two steps.
pub const PLAN_STEPS: usize = 12;

/// A repeated straight walk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WalkPlanner {
    steps: [FootPose; PLAN_STEPS],
    timing: GaitTiming,
}

impl WalkPlanner {
    /// A walk of `step_length` (m) and `step_width` (m) with the reference timing
    /// (single support 0.7 s, double support 0.1 s).
    ///
    /// # Errors
    /// As [`straight_walk`] and [`FootstepPlan::new`].
    pub fn new(step_length: f64, step_width: f64) -> Result<Self, ZmpError> {
        let mut steps = [FootPose::new(0.0, 0.0, 0.0, Side::Left); PLAN_STEPS];
        straight_walk(
            PLAN_STEPS - 2,
            step_length,
            step_width,
            Side::Right,
            &mut steps,
        )?;
        let timing = GaitTiming::default();
        FootstepPlan::new(&steps, timing, Vector2::zeros())?;
        Ok(Self { steps, timing })
    }

    /// The reference ZMP (m) at time `t` (s), the walk repeating after its duration.
    /// Non-finite `t` gives the plan's initial ZMP (never a panic).
    #[must_use]
    pub fn zmp_at(&self, t: f64) -> Vector2<f64> {
        match FootstepPlan::new(&self.steps, self.timing, Vector2::zeros()) {
            Ok(plan) => plan.zmp_at(wrap(t, plan.duration())),
            Err(_) => Vector2::zeros(),
        }
    }
}

/// `t` wrapped into [0, period) as t − period·⌊t/period⌋. Not `libm::fmod`: its
/// integer reduction keeps a division-by-zero panic path that the optimiser cannot
/// remove (found by `scripts/check-no-panic.py`).
fn wrap(t: f64, period: f64) -> f64 {
    t - period * libm::floor(t / period)
}

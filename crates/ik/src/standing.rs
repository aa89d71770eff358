//! Reference postures.

use nalgebra::Vector3;

use crate::floating::{FloatingState, JointVector, joint};
use crate::{Biped, Support};

impl FloatingState {
    /// Standing with both feet flat, side by side, knees flexed by `knee` rad (hip and
    /// ankle pitch −knee/2 each so the pelvis stays upright), the stance support point at
    /// the world origin's ground level: anchor = (0, 0, 0) for the support point, so the
    /// stance meta sits at (±l7 or ∓heel, 0, 0). A small knee flexion (≈ 0.2 rad) keeps the
    /// posture away from the straight-knee singularity.
    #[must_use]
    pub fn standing(biped: &Biped, support: Support, knee: f64) -> Self {
        let mut theta = JointVector::zeros();
        for (k, a, h) in [
            (
                joint::STANCE_KNEE,
                joint::STANCE_ANKLE_PITCH,
                joint::STANCE_HIP_PITCH,
            ),
            (
                joint::SWING_KNEE,
                joint::SWING_ANKLE_PITCH,
                joint::SWING_HIP_PITCH,
            ),
        ] {
            theta[k] = knee;
            theta[a] = -0.5 * knee;
            theta[h] = -0.5 * knee;
        }
        let _ = biped;
        Self {
            support,
            anchor: Vector3::zeros(),
            theta,
        }
    }
}

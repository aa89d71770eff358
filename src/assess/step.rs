//! The step requirement when the XCoM leaves the BoS: the foot placement estimator when
//! available, the capture point otherwise.

use nalgebra::{Vector2, Vector3};
use poise_saddle::SaddleState;

use super::Assessor;
use crate::sample::Sample;

/// Where one step must land and whether one step can do it.
pub(super) struct Requirement {
    /// Landing point (m, TS).
    pub(super) target: Vector2<f64>,
    /// Distance from the stance CoP (m).
    pub(super) length: f64,
    /// `false` when the model says no single step suffices.
    pub(super) feasible: bool,
}

/// Capture point (Pratt 2006; ξ = c + ċ/ω0, the XCoM): the step must land on it.
pub(super) fn requirement(
    _a: &Assessor,
    _s: &Sample,
    _vel: Vector3<f64>,
    stance: Vector2<f64>,
    st: &SaddleState,
) -> Requirement {
    let target = st.xcom;
    Requirement {
        target,
        length: (target - stance).norm(),
        feasible: true,
    }
}

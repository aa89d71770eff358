//! Settings of the weighted IK: W, G, G_i of §8.4 and the damping.

use serde::{Deserialize, Serialize};

use crate::IkError;
use crate::jacobian::TASKS;

/// Settings of [`crate::IkSolver`]. Rows follow [`crate::task`]: φ_CoG(3), p_CoG(3),
/// φ_F1(3), φ_F2(3), p_F2(3), knee1, knee2; each angle triple yaw, pitch, roll.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct IkSettings {
    /// Diagonal of W (eq. 8.38), ≥ 0, in 1/(task unit)². A zero row is not tracked.
    pub weights: [f64; TASKS],
    /// Diagonal of G (eq. 8.40), proportional gain, 1/s.
    pub gain_p: [f64; TASKS],
    /// Diagonal of G_i (eq. 8.40), integral gain, 1/s².
    pub gain_i: [f64; TASKS],
    /// λ² of the damped normal equations (JᵀWJ + λ²I) θ̇ = JᵀW v, in the units of W.
    /// λ² > 0 keeps the system solvable at singular postures and bounds the unconstrained
    /// step by ‖θ̇‖ ≤ ‖JᵀW v‖/λ²; it does not move the fixed point of the iteration
    /// (θ̇ = 0 ⇔ JᵀW e = 0), so reachable targets are still met exactly.
    pub damping: f64,
    /// |∫e dt| is clamped to this per row (anti-windup of the integral of eq. 8.40),
    /// task units × s.
    pub integral_limit: f64,
    /// A Cholesky pivot of JᵀWJ + λ²I below this flags the posture as near-singular.
    pub singular_pivot: f64,
    /// Cap on the linear solves of the bounded (active-set) step.
    pub max_qp_iterations: u32,
}

/// W of thesis §8.4 (subject AB07, trial s1i0), as printed (17 entries).
pub const THESIS_W: [f64; TASKS] = [
    1e2, 1e2, 1e2, 1e3, 1e3, 1e3, 1e3, 1e3, 1e3, 1e2, 1e4, 1e4, 1e3, 1e2, 1e9, 70.0, 70.0,
];

/// G of thesis §8.4, ruled to 17 entries. The printed G has 18: (2, 3, 5, 3, 3, 1, 3,
/// 0.5, 0.8, 1, 1, 1, 1, 1, 1, 5.3, 0.6, 0.6). Ruling: one of the six repeated 1s at
/// positions 10–15 is a duplicate, so the run shrinks to five and the rest shift by one:
/// this aligns every distinctive entry with G_i and W — the lone large 5.3 falls on
/// p_F2,z, the row where G_i has its lone large 0.61 and W its 1e9, and the final pair
/// (0.6, 0.6) falls on the two knees, where G_i has (0.01, 0.01) and W (70, 70). Dropping
/// any other entry would misalign at least one of those.
pub const THESIS_G: [f64; TASKS] = [
    2.0, 3.0, 5.0, 3.0, 3.0, 1.0, 3.0, 0.5, 0.8, 1.0, 1.0, 1.0, 1.0, 1.0, 5.3, 0.6, 0.6,
];

/// G_i of thesis §8.4, as printed (17 entries).
pub const THESIS_GI: [f64; TASKS] = [
    0.1, 0.15, 0.4, 0.1, 0.1, 0.3, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.61, 0.01, 0.01,
];

impl Default for IkSettings {
    /// The thesis's W, G (ruled, see [`THESIS_G`]) and G_i; λ² = 1e-6, integral limit
    /// 1 (rad or m)·s, singular pivot 1e-3, 64 QP solves.
    fn default() -> Self {
        Self {
            weights: THESIS_W,
            gain_p: THESIS_G,
            gain_i: THESIS_GI,
            damping: 1e-6,
            integral_limit: 1.0,
            singular_pivot: 1e-3,
            max_qp_iterations: 64,
        }
    }
}

impl IkSettings {
    /// Pure Gauss–Newton position IK: G = 1/dt, G_i = 0, W = thesis W with the knee rows
    /// off (the square 15 × 15 problem). With ẋ_ref = 0 each [`crate::IkSolver::step`] is
    /// one Newton step toward x_ref.
    #[must_use]
    pub fn newton(dt: f64) -> Self {
        let mut s = Self {
            gain_p: [1.0 / dt; TASKS],
            gain_i: [0.0; TASKS],
            ..Self::default()
        };
        s.weights[crate::task::KNEE1] = 0.0;
        s.weights[crate::task::KNEE2] = 0.0;
        s
    }

    /// Checks every weight and gain (finite, ≥ 0), λ² > 0, the limits > 0.
    pub fn validate(&self) -> Result<(), IkError> {
        let ok = |a: &[f64; TASKS]| a.iter().all(|v| v.is_finite() && *v >= 0.0);
        if !ok(&self.weights) {
            return Err(IkError::InvalidGain("weights"));
        }
        if !ok(&self.gain_p) {
            return Err(IkError::InvalidGain("gain_p"));
        }
        if !ok(&self.gain_i) {
            return Err(IkError::InvalidGain("gain_i"));
        }
        if !(self.damping.is_finite() && self.damping > 0.0) {
            return Err(IkError::InvalidGain("damping"));
        }
        if self.integral_limit.is_nan() || self.integral_limit <= 0.0 {
            return Err(IkError::InvalidGain("integral_limit"));
        }
        if !(self.singular_pivot.is_finite() && self.singular_pivot >= 0.0) {
            return Err(IkError::InvalidGain("singular_pivot"));
        }
        if self.max_qp_iterations == 0 {
            return Err(IkError::InvalidGain("max_qp_iterations"));
        }
        Ok(())
    }
}

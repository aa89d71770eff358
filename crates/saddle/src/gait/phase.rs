//! Limits of the lateral phase portrait, Tiseo 2018 fig. 4.

use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, positive};
use crate::math;

/// The band of fig. 4 (both in m): the lateral excursion about the saddle point should
/// stay between the lower limit (the minimum half step, from the legs' natural
/// frequency as in the XCoM/ZMP models) and the upper limit (the maximum half step).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PhasePortraitLimits {
    /// v_walk/(2 ω_n) (m), ω_n = sqrt(g/l).
    pub lower: f64,
    /// Maximum half step (m): half the longest step reachable without jumping.
    pub upper: f64,
}

impl PhasePortraitLimits {
    /// Whether an excursion |y| (m) lies inside the band.
    #[must_use]
    pub fn contains(&self, excursion: f64) -> bool {
        let e = excursion.abs();
        e >= self.lower && e <= self.upper
    }
}

/// Fig. 4 limits for walking speed `speed` (m/s), pendulum length `leg_length` l (m),
/// `max_step_length` (m) and `gravity` (m/s²): lower v/(2 ω_n), ω_n = sqrt(g/l);
/// upper = max_step_length/2.
///
/// # Errors
/// A non-finite or non-positive argument.
pub fn phase_portrait_limits(
    speed: f64,
    leg_length: f64,
    max_step_length: f64,
    gravity: f64,
) -> Result<PhasePortraitLimits, SaddleError> {
    let v = positive(speed, Quantity::Speed)?;
    let l = positive(leg_length, Quantity::PendulumLength)?;
    let s = positive(max_step_length, Quantity::StepLength)?;
    let g = positive(gravity, Quantity::PendulumLength)?;
    let omega_n = math::sqrt(g / l);
    Ok(PhasePortraitLimits {
        lower: v / (2.0 * omega_n),
        upper: s / 2.0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_by_hand() {
        // v = 1.2 m/s, l = 1 m, g = 9.80665: ω_n = 3.1315571 1/s,
        // lower = 1.2/6.2631142 = 0.19159797 m; max step 0.9 m → upper 0.45 m.
        let p = phase_portrait_limits(1.2, 1.0, 0.9, 9.80665).unwrap();
        assert!((p.lower - 0.191_597_97).abs() < 1e-8);
        assert_eq!(p.upper, 0.45);
        assert!(p.contains(-0.3) && !p.contains(0.1) && !p.contains(0.5));
        assert!(phase_portrait_limits(1.2, 0.0, 0.9, 9.8).is_err());
    }
}

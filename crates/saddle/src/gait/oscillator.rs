//! Cadence, lateral amplitude and the lateral oscillator, Tiseo 2018 eq. 5–6.
//!
//! The paper defines ω_step = d_SL/v_des and calls it the step frequency; that ratio is a
//! step *period* (s/step). DESIGN §3 rules: the cadence is f_step = v_des/d_SL (steps/s),
//! and the lateral oscillation y(t) = A_y cos(π f_step t + φ) completes one cycle in two
//! steps, as the paper's text requires.

use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, finite, positive};
use crate::math;

/// Cadence f_step = v_des/d_SL (steps/s): the CoM advances one step length per step
/// (Tiseo 2018 §2.1.3, DESIGN §3 ruling). `speed` v_des in m/s, `step_length` in m.
///
/// # Errors
/// A non-finite or non-positive argument.
pub fn cadence(speed: f64, step_length: f64) -> Result<f64, SaddleError> {
    Ok(positive(speed, Quantity::Speed)? / positive(step_length, Quantity::StepLength)?)
}

/// Lateral CoM amplitude A_y, Tiseo 2018 **eq. 6 as printed**:
/// A_y = d_SW/(2π ω_step d_SL) with ω_step = d_SL/v_des, i.e.
/// A_y = d_SW·v_des/(2π d_SL²).
///
/// **Units problem.** As printed the right-hand side has units m·(m/s)/m² = 1/s, not m:
/// the formula only yields "metres" when its inputs are read as numbers in m and m/s.
/// It is kept as printed because that is what reproduces the paper's reported bias
/// (+1 ± 1 cm against Orendurff et al. 2004; DESIGN §3 checked the same bias on the
/// Schreiber & Moissenet trials). The result is returned as if in metres.
///
/// Worked value: d_SW = 0.1 m, v = 1.2 m/s, d_SL = 0.7 m →
/// 0.12/(2π·0.49) = 0.038977 "m".
///
/// # Errors
/// A non-finite or non-positive argument (`step_width` may be 0).
pub fn lateral_amplitude_eq6_as_printed(
    step_width: f64,
    step_length: f64,
    speed: f64,
) -> Result<f64, SaddleError> {
    let w = finite(step_width, Quantity::StepWidth)?;
    if w < 0.0 {
        return Err(SaddleError::NonPositive(Quantity::StepWidth));
    }
    let l = positive(step_length, Quantity::StepLength)?;
    let v = positive(speed, Quantity::Speed)?;
    let a = w * v / (2.0 * core::f64::consts::PI * l * l);
    if a.is_finite() {
        Ok(a)
    } else {
        Err(SaddleError::OutOfRange(Quantity::StepLength))
    }
}

/// The lateral oscillator of eq. 5: y(t) = A_y cos(π f_step t + φ).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LateralOscillator {
    amplitude: f64,
    cadence: f64,
    phase: f64,
}

impl LateralOscillator {
    /// `amplitude` A_y (m, ≥ 0), `cadence` f_step (steps/s, > 0), `phase` φ (rad).
    ///
    /// # Errors
    /// Non-finite values, a negative amplitude or a non-positive cadence.
    pub fn new(amplitude: f64, cadence: f64, phase: f64) -> Result<Self, SaddleError> {
        if finite(amplitude, Quantity::StepWidth)? < 0.0 {
            return Err(SaddleError::NonPositive(Quantity::StepWidth));
        }
        positive(cadence, Quantity::Speed)?;
        finite(phase, Quantity::Phase)?;
        Ok(Self {
            amplitude,
            cadence,
            phase,
        })
    }

    /// A_y (m).
    #[must_use]
    pub const fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// f_step (steps/s).
    #[must_use]
    pub const fn cadence(&self) -> f64 {
        self.cadence
    }

    /// φ (rad).
    #[must_use]
    pub const fn phase(&self) -> f64 {
        self.phase
    }

    /// Angular frequency ω = π f_step (rad/s): one cycle per two steps (eq. 5).
    #[must_use]
    pub const fn angular_frequency(&self) -> f64 {
        core::f64::consts::PI * self.cadence
    }

    /// Oscillator angle θ(t) = π f_step t + φ (rad) at time `t` (s).
    #[must_use]
    #[inline]
    pub fn angle(&self, t: f64) -> f64 {
        self.angular_frequency() * t + self.phase
    }

    /// y(t) = A_y cos(π f_step t + φ) (m), eq. 5.
    #[must_use]
    #[inline]
    pub fn position(&self, t: f64) -> f64 {
        self.amplitude * math::cos(self.angle(t))
    }

    /// ẏ(t) = −A_y π f_step sin(π f_step t + φ) (m/s), the derivative of eq. 5.
    #[must_use]
    #[inline]
    pub fn velocity(&self, t: f64) -> f64 {
        -self.amplitude * self.angular_frequency() * math::sin(self.angle(t))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eq6_worked_values() {
        // By hand: 0.1·1.2 / (2π·0.7²) = 0.12 / 3.0787608 = 0.03897672.
        let a = lateral_amplitude_eq6_as_printed(0.1, 0.7, 1.2).unwrap();
        assert!((a - 0.038_976_72).abs() < 1e-8);
        // Orendurff-like slow walk, v = 0.7, d_SL = 0.55, d_SW = 0.12:
        // 0.084 / (2π·0.3025) = 0.084 / 1.9006636 = 0.04419509.
        let a = lateral_amplitude_eq6_as_printed(0.12, 0.55, 0.7).unwrap();
        assert!((a - 0.044_195_09).abs() < 1e-8);
        // Second formulation: through the paper's ω_step = d_SL/v directly.
        let w_step = 0.55 / 0.7;
        assert!((a - 0.12 / (2.0 * core::f64::consts::PI * w_step * 0.55)).abs() < 1e-15);
    }

    #[test]
    fn cadence_is_speed_over_step_length() {
        // 1.2 m/s with 0.7 m steps: 1.714 steps/s = 102.9 steps/min (a normal cadence).
        assert!((cadence(1.2, 0.7).unwrap() * 60.0 - 102.857_142_857).abs() < 1e-6);
        assert!(cadence(0.0, 0.7).is_err() && cadence(1.0, f64::NAN).is_err());
    }

    #[test]
    fn oscillation_completes_one_cycle_in_two_steps() {
        let f = cadence(1.2, 0.7).unwrap();
        let o = LateralOscillator::new(0.03, f, 0.0).unwrap();
        let step = 1.0 / f;
        assert!((o.position(0.0) - 0.03).abs() < 1e-15);
        assert!((o.position(step) + 0.03).abs() < 1e-12); // one step: other side
        assert!((o.position(2.0 * step) - 0.03).abs() < 1e-12); // two steps: back
        // Velocity against a central difference.
        let (t, h) = (0.123, 1e-6);
        let fd = (o.position(t + h) - o.position(t - h)) / (2.0 * h);
        assert!((o.velocity(t) - fd).abs() < 1e-8);
    }
}

//! Pendulum lengths: the anthropometric base length and the heel-strike extension,
//! Tiseo 2018 eq. 8.

use crate::error::{Quantity, SaddleError, finite, positive};
use crate::math;

/// h_i0 / h_body = 0.57: the base pendulum length is the CoM height from body height
/// (Tiseo 2018 §2.1.5, after Virmavirta & Isolehto 2014).
pub const LEG_LENGTH_RATIO: f64 = 0.57;

/// Base pendulum length h_i0 = 0.57 h_body (m), Tiseo 2018 eq. 8. `body_height` in m.
///
/// # Errors
/// A non-finite or non-positive body height.
pub fn leg_length(body_height: f64) -> Result<f64, SaddleError> {
    Ok(LEG_LENGTH_RATIO * positive(body_height, Quantity::BodyHeight)?)
}

/// Pendulum length during heel strike, h_i = h_i0 + 2 d_h sin(θ_foot/2) (m), Tiseo
/// 2018 eq. 8: the leg extends by the chord of a circle of radius d_h (heel to
/// extrapolated CoP, default 0.10 m) swept by the foot angle θ_foot (rad, sole to
/// ground, positive toes up). Outside heel strike use h_i0 itself.
///
/// # Errors
/// Non-finite inputs, a non-positive h_i0 or d_h, or a result that is not positive
/// (a large negative θ_foot).
pub fn heel_strike_leg_length(
    base_length: f64,
    heel_to_cop: f64,
    foot_angle: f64,
) -> Result<f64, SaddleError> {
    let h0 = positive(base_length, Quantity::LeftLegLength)?;
    let dh = positive(heel_to_cop, Quantity::StepLength)?;
    let th = finite(foot_angle, Quantity::FootAngle)?;
    let h = h0 + 2.0 * dh * math::sin(th / 2.0);
    if h > 0.0 {
        Ok(h)
    } else {
        Err(SaddleError::OutOfRange(Quantity::FootAngle))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base_length_from_body_height() {
        // 1.75 m · 0.57 = 0.9975 m.
        assert!((leg_length(1.75).unwrap() - 0.9975).abs() < 1e-15);
        assert!(leg_length(-1.0).is_err());
    }

    #[test]
    fn heel_strike_extension_is_the_chord() {
        let h0 = 0.9975;
        // θ = 0: no extension.
        assert_eq!(heel_strike_leg_length(h0, 0.1, 0.0).unwrap(), h0);
        // θ = 60°: chord = 2·0.1·sin 30° = 0.1 m exactly.
        let h = heel_strike_leg_length(h0, 0.1, core::f64::consts::FRAC_PI_3).unwrap();
        assert!((h - (h0 + 0.1)).abs() < 1e-15);
        // θ = 20°: second formulation, the chord from the law of cosines,
        // c = d_h·sqrt(2 − 2 cos θ) = 0.034730 m.
        let th = 20_f64.to_radians();
        let chord = 0.1 * (2.0 - 2.0 * th.cos()).sqrt();
        assert!((heel_strike_leg_length(h0, 0.1, th).unwrap() - h0 - chord).abs() < 1e-15);
        assert!(heel_strike_leg_length(h0, 0.1, f64::NAN).is_err());
    }
}

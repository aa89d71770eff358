//! Swing-foot anteroposterior trajectory, Tiseo 2018 eq. 7.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, finite2, positive};

/// The swing foot's AP position from eq. 7, and whether the clamp acted.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SwingFoot {
    /// x of the swing CoP in TS (m).
    pub x: f64,
    /// True when |Δy| was too small for eq. 7 (the offset would exceed the maximum step
    /// length, or is undefined with Δ = 0) and the offset was clamped to ±max.
    pub clamped: bool,
}

/// Swing CoP x, Tiseo 2018 eq. 7: the swing foot stays on the line from the stance CoP
/// through the CoM, at lateral distance d_SW from the stance foot:
/// x_swing = x_stance + d_SW·Δx/|Δy|, Δ = CoM − stance CoP (m).
///
/// Eq. 7 writes d_SW/m_S// with m_S// = d_ML/d_AP; taking |Δy| puts the swing foot on
/// the far side of the CoM for either stance foot (the paper's two cases). When
/// |Δy| → 0 the offset is clamped to ±`max_step_length` (sign of Δx) and `clamped` is
/// set; with Δ = 0 the offset is 0 and `clamped` is set.
///
/// # Errors
/// Non-finite points, a negative or non-finite `step_width`, a non-positive
/// `max_step_length`.
#[inline]
pub fn swing_foot_x(
    stance: Vector2<f64>,
    com_xy: Vector2<f64>,
    step_width: f64,
    max_step_length: f64,
) -> Result<SwingFoot, SaddleError> {
    let delta = com_xy - stance;
    let (dx, ady) = (delta.x, delta.y.abs());
    // One quick test for every check below (a sum is finite only if every term is; an
    // overflow of finite terms only sends a good input to the checks): the per-sample
    // caller is then one straight block, and the errors are those of checking first.
    let sum = (stance.x + stance.y) + (com_xy.x + com_xy.y) + (step_width + max_step_length);
    let plainly_good =
        (sum + (dx + ady)).is_finite() & (step_width >= 0.0) & (max_step_length > 0.0);
    if !plainly_good {
        return swing_foot_checked(stance, com_xy, step_width, max_step_length);
    }
    Ok(swing_foot_of(
        stance.x,
        dx,
        ady,
        step_width,
        max_step_length,
    ))
}

/// Eq. 7 from checked inputs: x_stance, Δx, |Δy| (m), d_SW (m) and the maximum (m).
#[inline(always)]
fn swing_foot_of(x_stance: f64, dx: f64, ady: f64, step_width: f64, max: f64) -> SwingFoot {
    let (offset, clamped) = if dx == 0.0 {
        (0.0, ady == 0.0)
    } else if step_width * dx.abs() <= max * ady {
        (step_width * dx / ady, false)
    } else {
        (if dx > 0.0 { max } else { -max }, true)
    };
    SwingFoot {
        x: x_stance + offset,
        clamped,
    }
}

/// [`swing_foot_x`] with its checks in order, on the cold path.
#[cold]
#[inline(never)]
fn swing_foot_checked(
    stance: Vector2<f64>,
    com_xy: Vector2<f64>,
    step_width: f64,
    max_step_length: f64,
) -> Result<SwingFoot, SaddleError> {
    finite2(&stance, Quantity::LeftCop)?;
    finite2(&com_xy, Quantity::ComPosition)?;
    if !step_width.is_finite() {
        return Err(SaddleError::NonFinite(Quantity::StepWidth));
    }
    if step_width < 0.0 {
        return Err(SaddleError::NonPositive(Quantity::StepWidth));
    }
    let max = positive(max_step_length, Quantity::StepLength)?;
    let delta = com_xy - stance;
    let (dx, ady) = (delta.x, delta.y.abs());
    if !(dx.is_finite() && ady.is_finite()) {
        return Err(SaddleError::OutOfRange(Quantity::ComPosition));
    }
    Ok(swing_foot_of(stance.x, dx, ady, step_width, max))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swing_foot_on_the_line_through_the_com() {
        // Right stance at (0, −0.05), CoM at (0.1, 0.0): Δ = (0.1, 0.05), d_SW = 0.1:
        // x_L = 0 + 0.1·0.1/0.05 = 0.2 (by hand). Check collinearity as a second
        // formulation: (0.2, 0.05) − stance is parallel to Δ.
        let s = swing_foot_x(Vector2::new(0.0, -0.05), Vector2::new(0.1, 0.0), 0.1, 0.9).unwrap();
        assert!((s.x - 0.2).abs() < 1e-15 && !s.clamped);
        let a = Vector2::new(s.x, 0.05) - Vector2::new(0.0, -0.05);
        let b = Vector2::new(0.1, 0.05);
        assert!((a.x * b.y - a.y * b.x).abs() < 1e-15);
        // Left stance at (0.3, 0.05), CoM behind it at (0.2, 0.0): x_R = 0.3 − 0.2 = 0.1.
        let s = swing_foot_x(Vector2::new(0.3, 0.05), Vector2::new(0.2, 0.0), 0.1, 0.9).unwrap();
        assert!((s.x - 0.1).abs() < 1e-15 && !s.clamped);
    }

    #[test]
    fn clamp_when_the_com_is_level_with_the_stance_foot() {
        // Δy = 0: eq. 7 divides by zero; the clamp gives ±max and says so.
        let s = swing_foot_x(Vector2::new(0.0, 0.05), Vector2::new(0.1, 0.05), 0.1, 0.8).unwrap();
        assert_eq!((s.x, s.clamped), (0.8, true));
        let s = swing_foot_x(
            Vector2::new(0.0, 0.05),
            Vector2::new(-0.1, 0.0499),
            0.1,
            0.8,
        )
        .unwrap();
        assert_eq!((s.x, s.clamped), (-0.8, true));
        let s = swing_foot_x(Vector2::new(0.0, 0.05), Vector2::new(0.0, 0.05), 0.1, 0.8).unwrap();
        assert_eq!((s.x, s.clamped), (0.0, true));
        assert!(swing_foot_x(Vector2::new(0.0, f64::NAN), Vector2::zeros(), 0.1, 0.8).is_err());
    }

    #[test]
    fn quick_test_path_is_the_checked_path() {
        // The one-sum quick test must give exactly what the checks in order give: every
        // combination of ordinary, zero, negative, huge (the sum overflows) and
        // non-finite values, compared against the checked path itself.
        let vals = [
            0.0,
            -0.0,
            0.05,
            -0.3,
            1.0,
            1e308,
            -1e308,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut n = 0;
        for &a in &vals {
            for &b in &vals {
                for &c in &vals {
                    for &(w, m) in &[(0.1, 0.8), (0.0, 0.8), (-0.1, 0.8), (0.1, 0.0), (a, b)] {
                        let (stance, com) = (Vector2::new(a, 0.05), Vector2::new(b, c));
                        let fast = swing_foot_x(stance, com, w, m);
                        let slow = swing_foot_checked(stance, com, w, m);
                        match (fast, slow) {
                            (Ok(f), Ok(s)) => {
                                assert_eq!((f.x.to_bits(), f.clamped), (s.x.to_bits(), s.clamped));
                            }
                            (f, s) => assert_eq!(f, s, "{a} {b} {c} {w} {m}"),
                        }
                        n += 1;
                    }
                }
            }
        }
        assert_eq!(n, 5000);
    }
}

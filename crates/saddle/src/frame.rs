//! The saddle frame (SS) in vector form, Tiseo 2018 eq. 1 and A.2–A.5.
//!
//! The paper writes the saddle lines with slopes (m⊥, m//, C⊥, C//, eq. A.3–A.5), which
//! divide by d_ML or d_AP and blow up for feet side by side or in tandem. DESIGN §3 rules
//! the vector form instead, which is finite for every D > 0:
//!
//! ```text
//!   d  = p_L − p_R            (ground plane)          D = |d|
//!   u  = d / D                y_SS, pointing left (towards p_L)
//!   x̂  = (u_y, −u_x)          x_SS, pointing forward
//!   λ  = atan2(x̂_y, x̂_x)      angle of x_SS in TS (eq. 1), = atan2(−d_x, d_y)
//!   t  = 1/2 + (h_R² − h_L²) / (2 D²)      equal heights on p_R + t·d (eq. A.2)
//!   s0 = p_R + t·d            saddle point (eq. A.5)
//! ```

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::error::{Quantity, SaddleError, finite2, positive};
use crate::math;

/// The posture-dependent saddle frame: origin at the saddle point s0, y_SS towards the
/// left CoP, x_SS forward (Tiseo 2018 eq. 1, A.3–A.5 in vector form).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SaddleFrame {
    /// Saddle point s0 in TS (m), eq. A.5.
    pub origin: Vector2<f64>,
    /// Unit x_SS axis x̂ in TS (forward), the principal direction of eq. A.3.
    pub x_axis: Vector2<f64>,
    /// Unit y_SS axis u in TS (from p_R towards p_L), the principal direction of eq. A.4.
    pub y_axis: Vector2<f64>,
    /// λ (rad), the angle of x_SS in TS (eq. 1), in (−π, π].
    pub lambda: f64,
    /// D = |p_L − p_R| (m), the ground distance between the CoPs.
    pub cop_distance: f64,
    /// t (dimensionless): s0 = p_R + t·(p_L − p_R), t = 1/2 + (h_R² − h_L²)/(2D²)
    /// (eq. A.2). Outside [0, 1] when the legs differ by more than the feet are apart:
    /// the saddle point then lies beyond a CoP (still finite and well defined).
    pub t: f64,
}

impl SaddleFrame {
    /// Builds the frame from the left and right CoPs (m, ground plane) and the pendulum
    /// lengths h_L, h_R (m). Tiseo 2018 eq. A.2–A.5, vector form (DESIGN §3).
    ///
    /// # Errors
    /// Non-finite inputs, non-positive leg lengths, a non-positive or non-finite
    /// `feet_together_epsilon` ([`Quantity::Point`]), and D < `feet_together_epsilon`
    /// ([`SaddleError::FeetTogether`]).
    #[inline]
    pub fn new(
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
        feet_together_epsilon: f64,
    ) -> Result<Self, SaddleError> {
        Self::build(left, right, h_left, h_right, feet_together_epsilon)
    }

    /// [`SaddleFrame::new`], always inlined: the per-sample path
    /// ([`crate::SaddleSpace::margins`]) needs the frame's registers, not a call that
    /// returns it through memory and spills everything else around it.
    #[inline(always)]
    pub(crate) fn build(
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
        feet_together_epsilon: f64,
    ) -> Result<Self, SaddleError> {
        let frame = Self::unchecked(left, right, h_left, h_right);
        frame.check(left, right, h_left, h_right, feet_together_epsilon)?;
        Ok(frame)
    }

    /// The arithmetic of [`SaddleFrame::new`] without its checks: meaningful only once
    /// [`SaddleFrame::check`] passes, but it never panics (bad inputs give NaN or ∞).
    /// Checking after computing keeps the per-sample path one straight block of code,
    /// which is what lets the compiler pick values with masks instead of branches.
    #[inline(always)]
    pub(crate) fn unchecked(
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
    ) -> Self {
        let d = left - right;
        // λ from d itself (atan2 is scale-invariant: x̂ = (d_y, −d_x)/D), so it does not
        // wait for the root and the division below and runs alongside them. `+ 0.0`
        // turns atan2's −0 (feet exactly side by side) into +0.
        let lambda = math::atan2(-d.x, d.y) + 0.0;
        // sqrt(x² + y²) rather than hypot: ~3× faster, and an overflow to ∞ is caught
        // by the check.
        let cop_distance = math::sqrt(d.x * d.x + d.y * d.y);
        // One division, then products: divisions are the slow part of this function.
        // (A faster rounding of 1/D or t would move the frame by an ulp, which is enough
        // to move a CoM on the saddle line to the other side and change its XCoM.)
        let inv_d = 1.0 / cop_distance;
        let y_axis = d * inv_d;
        let x_axis = Vector2::new(y_axis.y, -y_axis.x);
        // Eq. A.2 on the segment p_R + t·d, divided through by D² (see the module doc).
        let t = 0.5 + 0.5 * (h_right * h_right - h_left * h_left) * (inv_d * inv_d);
        let origin = right + d * t;
        Self {
            origin,
            x_axis,
            y_axis,
            lambda,
            cop_distance,
            t,
        }
    }

    /// The errors of [`SaddleFrame::new`] for a frame from [`SaddleFrame::unchecked`]
    /// with the same inputs, in order: the inputs, then the geometry.
    #[inline(always)]
    pub(crate) fn check(
        &self,
        left: Vector2<f64>,
        right: Vector2<f64>,
        h_left: f64,
        h_right: f64,
        feet_together_epsilon: f64,
    ) -> Result<(), SaddleError> {
        finite2(&left, Quantity::LeftCop)?;
        finite2(&right, Quantity::RightCop)?;
        positive(h_left, Quantity::LeftLegLength)?;
        positive(h_right, Quantity::RightLegLength)?;
        let distance = self.cop_distance;
        if !distance.is_finite() {
            // Finite but huge coordinates can overflow the difference.
            return Err(SaddleError::OutOfRange(Quantity::LeftCop));
        }
        if distance < feet_together_epsilon || feet_together_epsilon.is_nan() || distance == 0.0 {
            return Err(SaddleError::FeetTogether { distance });
        }
        let (t, origin) = (self.t, self.origin);
        if !(t.is_finite() && origin.x.is_finite() && origin.y.is_finite()) {
            return Err(SaddleError::OutOfRange(Quantity::LeftLegLength));
        }
        Ok(())
    }

    /// TS point → SS coordinates: R(λ)ᵀ (p − s0) (inverse of eq. 1).
    #[must_use]
    #[inline]
    pub fn to_saddle(&self, p: Vector2<f64>) -> Vector2<f64> {
        self.to_saddle_vector(p - self.origin)
    }

    /// SS coordinates → TS point: R(λ) p_SS + s0 (eq. 1).
    #[must_use]
    #[inline]
    pub fn to_task(&self, p_ss: Vector2<f64>) -> Vector2<f64> {
        self.to_task_vector(p_ss) + self.origin
    }

    /// Rotates a TS vector (velocity, force, displacement) into SS: R(λ)ᵀ v.
    #[must_use]
    #[inline]
    pub fn to_saddle_vector(&self, v: Vector2<f64>) -> Vector2<f64> {
        Vector2::new(self.x_axis.dot(&v), self.y_axis.dot(&v))
    }

    /// Rotates an SS vector into TS: R(λ) v_SS (eq. 1 without the translation).
    #[must_use]
    #[inline]
    pub fn to_task_vector(&self, v_ss: Vector2<f64>) -> Vector2<f64> {
        self.x_axis * v_ss.x + self.y_axis * v_ss.y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EPS: f64 = 1e-3;
    const TOL: f64 = 1e-12;

    #[test]
    fn side_by_side_equal_legs_is_midpoint_with_zero_lambda() {
        // Feet at y = ±0.1, x = 0.3, equal legs: s0 = (0.3, 0), y_SS = +y, x_SS = +x.
        let f = SaddleFrame::new(
            Vector2::new(0.3, 0.1),
            Vector2::new(0.3, -0.1),
            1.0,
            1.0,
            EPS,
        )
        .unwrap();
        assert!((f.origin - Vector2::new(0.3, 0.0)).norm() < TOL);
        assert!(f.lambda.abs() < TOL);
        assert!((f.t - 0.5).abs() < TOL);
        assert!((f.x_axis - Vector2::new(1.0, 0.0)).norm() < TOL);
    }

    #[test]
    fn unequal_legs_follow_the_t_formula_and_equalise_heights() {
        // D = 0.2, h_L = 1.0, h_R = 0.95: t = 1/2 + (0.9025 − 1)/(2·0.04) = 0.5 − 1.21875
        // = −0.71875 (by hand). Second formulation: at s0 both radicands of eq. A.1 agree.
        let (pl, pr) = (Vector2::new(0.0, 0.1), Vector2::new(0.0, -0.1));
        let f = SaddleFrame::new(pl, pr, 1.0, 0.95, EPS).unwrap();
        assert!((f.t + 0.71875).abs() < TOL);
        let hl2 = 1.0 - (f.origin - pl).norm_squared();
        let hr2 = 0.95 * 0.95 - (f.origin - pr).norm_squared();
        assert!((hl2 - hr2).abs() < TOL);
    }

    #[test]
    fn slightly_unequal_legs_keep_s0_between_the_feet() {
        // D = 0.3, h_L = 0.91, h_R = 0.90: t = 0.5 + (0.81 − 0.8281)/0.18 = 0.39944… .
        let f = SaddleFrame::new(
            Vector2::new(0.0, 0.15),
            Vector2::new(0.0, -0.15),
            0.91,
            0.90,
            EPS,
        )
        .unwrap();
        assert!((f.t - (0.5 - 0.0181 / 0.18)).abs() < TOL);
        assert!((f.origin.y - (-0.15 + 0.3 * f.t)).abs() < TOL);
    }

    #[test]
    fn tandem_feet_are_finite() {
        // Left foot straight ahead of the right: d = (0.6, 0), u = +x, x̂ = (0, −1):
        // x_SS points to the TS right, λ = −π/2. The slope form would divide by d_ML = 0.
        let f = SaddleFrame::new(
            Vector2::new(0.6, 0.0),
            Vector2::new(0.0, 0.0),
            1.0,
            1.0,
            EPS,
        )
        .unwrap();
        assert!((f.lambda + core::f64::consts::FRAC_PI_2).abs() < TOL);
        assert!((f.origin - Vector2::new(0.3, 0.0)).norm() < TOL);
    }

    #[test]
    fn diagonal_step_matches_the_slope_form_of_eq_a5() {
        // Second formulation: eq. A.3–A.5 as printed, for a posture where no slope is
        // degenerate. p_L = (0.35, 0.08), p_R = (0.0, −0.07), h_L = 0.98, h_R = 1.0.
        let (xl, yl, xr, yr, hl, hr) = (0.35, 0.08, 0.0, -0.07, 0.98_f64, 1.0_f64);
        let m_perp = (xr - xl) / (yl - yr); // eq. A.3 slope of x_Saddle
        let c_perp =
            (hr * hr - hl * hl + xl * xl - xr * xr + yl * yl - yr * yr) / (2.0 * (yl - yr));
        let m_par = (yl - yr) / (xl - xr); // eq. A.4
        let c_par = (xl * yr - xr * yl) / (xl - xr);
        // Intersection of y = m⊥x + C⊥ and y = m//x + C//. (Eq. A.5 as printed omits a
        // sign; intersecting the two lines directly is the independent check.)
        let xs = (c_par - c_perp) / (m_perp - m_par);
        let ys = m_par * xs + c_par;
        let f = SaddleFrame::new(Vector2::new(xl, yl), Vector2::new(xr, yr), hl, hr, EPS).unwrap();
        assert!((f.origin - Vector2::new(xs, ys)).norm() < 1e-12);
        assert!((libm::tan(f.lambda) - m_perp).abs() < 1e-12);
    }

    #[test]
    fn feet_together_is_reported_not_nan() {
        let p = Vector2::new(0.1, 0.2);
        let r = SaddleFrame::new(p, p + Vector2::new(1e-4, 0.0), 1.0, 1.0, EPS);
        assert!(matches!(r, Err(SaddleError::FeetTogether { .. })));
        let r = SaddleFrame::new(p, p, 1.0, 1.0, EPS);
        assert!(matches!(r, Err(SaddleError::FeetTogether { distance }) if distance == 0.0));
    }

    #[test]
    fn round_trip_and_axes_are_orthonormal() {
        let f = SaddleFrame::new(
            Vector2::new(0.2, 0.3),
            Vector2::new(-0.1, -0.05),
            0.95,
            1.0,
            EPS,
        )
        .unwrap();
        let p = Vector2::new(0.7, -0.4);
        assert!((f.to_task(f.to_saddle(p)) - p).norm() < TOL);
        assert!(f.x_axis.dot(&f.y_axis).abs() < TOL);
        // x̂ × u = +1: SS is right-handed like TS (x forward, y left).
        assert!((f.x_axis.x * f.y_axis.y - f.x_axis.y * f.y_axis.x - 1.0).abs() < TOL);
        // The left CoP lies on +y_SS, the right one on −y_SS, both on x_SS = 0.
        let l = f.to_saddle(Vector2::new(0.2, 0.3));
        assert!(l.x.abs() < TOL && l.y > 0.0);
    }
}

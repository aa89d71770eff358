//! The LIPM capture point and the N-step capture regions of Koolen et al. 2012
//! (*Int. J. Robot. Res.* 31(9):1094–1113, the 3D-LIPM with a finite-sized foot, §5).
//!
//! Instantaneous capture point ξ = c + ċ/ω₀, ω₀ = √(g/z₀) (Pratt et al. 2006; Koolen
//! eq. 9). With the CoP anywhere within r_max of the ankle, a minimum step time Δt_s and
//! a maximum step length l_max, the state is N-step capturable iff |ξ − r_ankle| ≤ d_N,
//!
//! d₀ = r_max,  d_N = (l_max − r_max + d_{N−1}) e^{−ω₀ Δt_s} + r_max   (Koolen eq. 28),
//!
//! and d_∞ = lim d_N = r_max + (l_max − r_max) e^{−ω₀Δt_s}/(1 − e^{−ω₀Δt_s}). The 1-step
//! capture region (where to put the foot) is the part of the ray from the ankle through ξ
//! between the ICP at the earliest touchdown and the reach l_max, widened by r_max.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, non_negative, positive};
use crate::math::{exp, sqrt};
use crate::sip::STANDARD_GRAVITY;

/// Settings of the capture analysis, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaptureSettings {
    /// Maximum step length l_max, ankle to ankle (m), default 0.9 m.
    pub max_step_length: f64,
    /// Minimum step time Δt_s (s), default 0.3 s (a fast human step, Koolen §7).
    pub min_step_time: f64,
    /// Radius r_max of the base of support around the ankle (m), default 0.0 (point
    /// foot, as the SIP).
    pub support_radius: f64,
    /// Gravity g (m/s²), default 9.80665.
    pub gravity: f64,
}

impl Default for CaptureSettings {
    fn default() -> Self {
        Self {
            max_step_length: 0.9,
            min_step_time: 0.3,
            support_radius: 0.0,
            gravity: STANDARD_GRAVITY,
        }
    }
}

impl CaptureSettings {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        positive(self.max_step_length, Quantity::MaxStepLength)?;
        non_negative(self.min_step_time, Quantity::MinStepTime)?;
        non_negative(self.support_radius, Quantity::SupportRadius)?;
        positive(self.gravity, Quantity::Gravity)?;
        if self.support_radius >= self.max_step_length {
            return Err(FpeError::OutOfRange(Quantity::SupportRadius));
        }
        Ok(())
    }
}

/// Capture point ξ = c_xy + ċ_xy/ω₀ (m) with ω₀ = √(g / h), h = c_z − ground_z (m),
/// and ω₀ (1/s). Koolen 2012 eq. 9.
pub fn capture_point(
    com: &Vector3<f64>,
    velocity: &Vector3<f64>,
    ground_z: f64,
    gravity: f64,
) -> Result<(Vector2<f64>, f64), FpeError> {
    if com.iter().any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::ComPosition));
    }
    if velocity.iter().any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::ComVelocity));
    }
    positive(gravity, Quantity::Gravity)?;
    let h = com.z - ground_z;
    if h.is_nan() || h <= 0.0 {
        return Err(FpeError::OutOfRange(Quantity::ComPosition));
    }
    let w0 = sqrt(gravity / h);
    Ok((
        Vector2::new(com.x + velocity.x / w0, com.y + velocity.y / w0),
        w0,
    ))
}

/// N-step capturability of one ICP (Koolen 2012 §5).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CaptureRegions {
    /// |ξ − r_ankle| (m).
    pub icp_distance: f64,
    /// Capture-region radii d₀, d₁, d₂ (m): N-step capturable iff icp_distance ≤ d_N.
    pub radius: [f64; 3],
    /// d_∞ (m): beyond it no number of steps captures.
    pub radius_infinite: f64,
    /// The smallest N ∈ {0, 1, 2} that captures, if any.
    pub steps_needed: Option<u8>,
    /// 1-step capture region along the ray ankle → ξ: nearest and farthest foot
    /// positions (m, world), each widened by r_max; `None` if not 1-step capturable.
    pub one_step_segment: Option<(Vector2<f64>, Vector2<f64>)>,
    /// ω₀ (1/s) used.
    pub omega0: f64,
}

/// The 0/1/2-step capture regions for ICP `icp` and stance ankle `ankle` (ground
/// points, m) with natural frequency `omega0` (1/s). Bounded, allocation free.
pub fn capture_regions(
    icp: &Vector2<f64>,
    ankle: &Vector2<f64>,
    omega0: f64,
    s: &CaptureSettings,
) -> Result<CaptureRegions, FpeError> {
    s.validate()?;
    positive(omega0, Quantity::Gravity)?;
    if icp.iter().chain(ankle.iter()).any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::ComPosition));
    }
    let r = s.support_radius;
    let e = exp(-omega0 * s.min_step_time);
    let mut radius = [r; 3];
    for n in 1..3 {
        radius[n] = (s.max_step_length - r + radius[n - 1]) * e + r;
    }
    let radius_infinite = if e < 1.0 {
        r + (s.max_step_length - r) * e / (1.0 - e)
    } else {
        f64::INFINITY
    };
    let rel = icp - ankle;
    let d = rel.norm();
    let steps_needed = radius.iter().position(|&dn| d <= dn).map(|n| n as u8);
    let one_step_segment = (d <= radius[1]).then(|| {
        let u = if d > 0.0 { rel / d } else { Vector2::x() };
        // ICP distance at the earliest touchdown with the CoP pushing back from r_max.
        let near = ((d - r).max(0.0) / e + r.min(d)).min(s.max_step_length);
        (ankle + u * near, ankle + u * s.max_step_length)
    });
    Ok(CaptureRegions {
        icp_distance: d,
        radius,
        radius_infinite,
        steps_needed,
        one_step_segment,
        omega0,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn capture_point_by_hand() {
        // h = 0.981 m, g = 9.81 → ω₀ = √10; v = 0.5 → ξ − c = 0.5/√10 = 0.158 114 m.
        let (xi, w) = capture_point(
            &Vector3::new(0.1, 0.0, 0.981),
            &Vector3::new(0.5, 0.0, 0.0),
            0.0,
            9.81,
        )
        .unwrap();
        assert!((w - sqrt(10.0)).abs() < 1e-12);
        assert!((xi.x - 0.1 - 0.158_113_883_008_418_97).abs() < 1e-12);
        assert!(
            capture_point(&Vector3::new(0.0, 0.0, -1.0), &Vector3::zeros(), 0.0, 9.81).is_err()
        );
        assert!(
            capture_point(
                &Vector3::new(f64::NAN, 0.0, 1.0),
                &Vector3::zeros(),
                0.0,
                9.81
            )
            .is_err()
        );
    }

    #[test]
    fn regions_by_hand_point_foot() {
        // r = 0: d₁ = l e^{−ωΔt}, d₂ = (l + d₁) e^{−ωΔt}. ω = √10, Δt = 0.3, l = 0.9:
        // e = exp(−0.948 683) = 0.387 251 → d₁ = 0.348 526, d₂ = 0.483 492.
        let s = CaptureSettings::default();
        let c =
            capture_regions(&Vector2::new(0.4, 0.0), &Vector2::zeros(), sqrt(10.0), &s).unwrap();
        let e = exp(-sqrt(10.0) * 0.3);
        assert!((e - 0.387_251).abs() < 1e-6);
        assert!((c.radius[1] - 0.348_526).abs() < 1e-6 && (c.radius[2] - 0.483_492).abs() < 1e-6);
        assert!(
            (c.radius[1] - 0.9 * e).abs() < 1e-12
                && (c.radius[2] - (0.9 + 0.9 * e) * e).abs() < 1e-12
        );
        assert_eq!(c.steps_needed, Some(2));
        assert!((c.radius_infinite - 0.9 * e / (1.0 - e)).abs() < 1e-12);
        // The geometric series: d_2 < d_∞.
        assert!(c.radius[2] < c.radius_infinite);
        let c1 =
            capture_regions(&Vector2::new(0.2, 0.0), &Vector2::zeros(), sqrt(10.0), &s).unwrap();
        let (near, far) = c1.one_step_segment.unwrap();
        // ICP at touchdown: 0.2 e^{ωΔt} = 0.2 / e.
        assert!((near.x - 0.2 / e).abs() < 1e-12 && (far.x - 0.9).abs() < 1e-12);
    }
}

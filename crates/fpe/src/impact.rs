//! The inelastic, no-slip impact of the swing foot and the switch of pivot, Menga 2021
//! eq. 11–20 and 24–26, derived for this model (the crate docs give the derivation).
//!
//! In short: the body keeps its orientation through the impact (it cannot rotate in
//! zero time under a finite inertia), the foot B stops dead (eq. 26) and becomes the new
//! pivot, and after the impact the body moves as the new SIP on B — its velocity lies in
//! the span of the two post-impact partial velocities S_ω, S_γ (rotation about ŷ″ and
//! about ẑ through B). Kane's impulse–momentum relation (eq. 13) projected on those
//! partial velocities has no generalised impulse from B (v_r^B = 0, eq. 11), so
//! `P⁺ u⁺ = Sᵀ M ν⁻` with `P⁺ = Sᵀ M S` (eq. 15, 19, 20 in this basis).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::math::{acos_clamped, atan2, sin_cos, wrap_angle};
use crate::sip::{Sip, SipState, swing_leg_direction};

/// Result of one impact and pivot switch.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Impact {
    /// The new pivot B relative to the old pivot A (m, world axes).
    pub new_pivot: Vector3<f64>,
    /// The SIP state about B just after the impact (rad, rad/s), eq. 24 and 20.
    pub post: SipState,
    /// Central inertia in the new leg frame F⁺ (kg m²): the same body, kept in its
    /// orientation, seen from the new leg, I_F⁺ = R_F⁺ᵀ R_F⁻ I_F⁻ R_F⁻ᵀ R_F⁺.
    pub post_inertia: Matrix3<f64>,
    /// Impulse F^B of the ground on the foot B (N s), eq. 20: m (v_G⁺ − v_G⁻).
    pub impulse: Vector3<f64>,
    /// Kinetic energy just before (J).
    pub kinetic_before: f64,
    /// Kinetic energy just after (J), eq. 25 (TE⁺ minus the unchanged potential).
    pub kinetic_after: f64,
    /// Vertical angular momentum about B after the impact, k^γ⁺ (kg m²/s), eq. 25.
    pub vertical_momentum_after: f64,
    /// Vertical velocity of the old foot A after the impact (m/s): ≥ 0 when it lifts off.
    pub trailing_foot_vz: f64,
}

impl Impact {
    /// Energy lost in the impact KE⁻ − KE⁺ (J), ≥ 0 (Carnot).
    #[must_use]
    pub fn energy_loss(&self) -> f64 {
        self.kinetic_before - self.kinetic_after
    }

    /// Unilateral-contact checks of eq. 9–10 on the impulse: `(F_z > 0, |F_h|/F_z)`.
    #[must_use]
    pub fn contact_check(&self) -> (bool, f64) {
        let fz = self.impulse.z;
        let fh = crate::math::hypot(self.impulse.x, self.impulse.y);
        (fz > 0.0, if fz > 0.0 { fh / fz } else { f64::INFINITY })
    }
}

/// Heading and tilt of the leg from the new pivot to the COG (eq. 24), with the heading
/// chosen nearest to `theta_z_ref` (the tilt is signed accordingly).
#[must_use]
pub fn leg_angles(r: &Vector3<f64>, theta_z_ref: f64) -> (f64, f64) {
    let n = r.norm();
    let th = acos_clamped(if n > 0.0 { r.z / n } else { 1.0 });
    let tz = if r.x == 0.0 && r.y == 0.0 {
        theta_z_ref
    } else {
        atan2(r.y, r.x)
    };
    if wrap_angle(tz - theta_z_ref).abs() <= core::f64::consts::FRAC_PI_2 {
        (theta_z_ref + wrap_angle(tz - theta_z_ref), th)
    } else {
        let back = tz + core::f64::consts::PI;
        (theta_z_ref + wrap_angle(back - theta_z_ref), -th)
    }
}

/// The impact of the swing foot placed at (α, α_z) when the SIP is in state `pre`.
/// The foot is assumed to be on the ground (eq. 22); the result is `None` if the
/// post-impact momentum matrix is singular (a point mass stepping exactly under its
/// COG) or any number is not finite.
#[must_use]
pub fn impact(sip: &Sip, pre: &SipState, alpha: f64, alpha_z: f64) -> Option<Impact> {
    let d = swing_leg_direction(alpha, alpha_z);
    impact_sc(sip, pre, sin_cos(pre.theta), &d)
}

/// [`impact()`] given (sin θ, cos θ) of `pre.theta` and the swing leg's direction
/// [`swing_leg_direction`]`(α, α_z)`, for callers that have them.
pub(crate) fn impact_sc(
    sip: &Sip,
    pre: &SipState,
    (st, ct): (f64, f64),
    d: &Vector3<f64>,
) -> Option<Impact> {
    let m = sip.mass;
    let l = sip.length;
    // Each angle's sine and cosine once: F = R_z(θ_z) R_y(θ), the COG L F ẑ, the foot
    // B = COG − L F d(α, α_z) (the same placement as [`Sip::swing_foot`]).
    let (sz, cz, rf, r_ag, b) = placement(l, pre.theta_z, (st, ct), d);
    let iw = rf * sip.inertia * rf.transpose();
    let r_bg = r_ag - b;
    let y_pre = Vector3::new(-sz, cz, 0.0);
    let w_pre = Vector3::z() * pre.gamma + y_pre * pre.omega;
    let v_pre = w_pre.cross(&r_ag);

    let (tz, th) = leg_angles(&r_bg, pre.theta_z);
    let ((stz, ctz), (sth, cth)) = leg_sin_cos(&r_bg, tz, th);
    let y_post = Vector3::new(-stz, ctz, 0.0);
    // Post-impact partial velocities (v_G, Ω) for u = (ω, γ) about B.
    let s = [
        (y_post.cross(&r_bg), y_post),
        (Vector3::z().cross(&r_bg), Vector3::z()),
    ];
    let dot = |a: &(Vector3<f64>, Vector3<f64>), v: &Vector3<f64>, w: &Vector3<f64>| {
        m * a.0.dot(v) + a.1.dot(&(iw * w))
    };
    let p = Matrix2::new(
        dot(&s[0], &s[0].0, &s[0].1),
        dot(&s[0], &s[1].0, &s[1].1),
        dot(&s[1], &s[0].0, &s[0].1),
        dot(&s[1], &s[1].0, &s[1].1),
    );
    let rhs = Vector2::new(dot(&s[0], &v_pre, &w_pre), dot(&s[1], &v_pre, &w_pre));
    let u = solve2(&p, &rhs)?;
    let kinetic_after = 0.5 * u.dot(&(p * u));
    let v_post = s[0].0 * u.x + s[1].0 * u.y;
    let w_post = s[0].1 * u.x + s[1].1 * u.y;
    let rf_post = frame(stz, ctz, sth, cth);
    let post_inertia = rf_post.transpose() * iw * rf_post;
    let kinetic_before = 0.5 * m * v_pre.norm_squared() + 0.5 * w_pre.dot(&(iw * w_pre));
    let trailing = v_post + w_post.cross(&(-r_ag));
    let out = Impact {
        new_pivot: b,
        post: SipState {
            theta_z: tz,
            theta: th,
            gamma: u.y,
            omega: u.x,
        },
        post_inertia: (post_inertia + post_inertia.transpose()) * 0.5,
        impulse: (v_post - v_pre) * m,
        kinetic_before,
        kinetic_after,
        vertical_momentum_after: (p * u).y,
        trailing_foot_vz: trailing.z,
    };
    (out.post.is_finite() && out.kinetic_after.is_finite()).then_some(out)
}

/// sin, cos θ_z, the leg frame F, the COG r_AG and the new pivot B (m) of [`impact_sc`]
/// for a leg of length `l` (m) at heading `theta_z` with (sin, cos) θ and swing-leg
/// direction `d`.
#[inline(always)]
fn placement(
    l: f64,
    theta_z: f64,
    (st, ct): (f64, f64),
    d: &Vector3<f64>,
) -> (f64, f64, Matrix3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sz, cz) = sin_cos(theta_z);
    let rf = frame(sz, cz, st, ct);
    let r_ag = Vector3::new(st * cz, st * sz, ct) * l;
    let b = r_ag - rf * d * l;
    (sz, cz, rf, r_ag, b)
}

/// The new pivot B (m) of [`impact_sc`] for a leg of length `l` (m) at heading
/// `theta_z`, the same bits.
pub(crate) fn new_pivot(l: f64, theta_z: f64, sc: (f64, f64), d: &Vector3<f64>) -> Vector3<f64> {
    placement(l, theta_z, sc, d).4
}

/// (sin, cos) of the leg angles (θ_z, θ) of [`leg_angles`] for the vector `r`, from its
/// components (r_h = |r_xy|, n = |r|: cos θ = r_z/n, sin|θ| = r_h/n, and (cos, sin) θ_z
/// = ±(r_x, r_y)/r_h, the sign that of θ) rather than two more sincos; by sincos where
/// r is (nearly) vertical and the heading is the reference's.
fn leg_sin_cos(r: &Vector3<f64>, tz: f64, th: f64) -> ((f64, f64), (f64, f64)) {
    let rh = crate::math::hypot(r.x, r.y);
    let n = r.norm();
    if rh.is_nan() || rh <= 1e-9 * n {
        return (sin_cos(tz), sin_cos(th));
    }
    let sign = if th < 0.0 { -1.0 } else { 1.0 };
    let cth = (r.z / n).clamp(-1.0, 1.0);
    ((sign * r.y / rh, sign * r.x / rh), (sign * rh / n, cth))
}

/// F = R_z(θ_z) R_y(θ) from the sines and cosines (see [`crate::leg_frame`]).
fn frame(sz: f64, cz: f64, st: f64, ct: f64) -> Matrix3<f64> {
    Matrix3::new(cz * ct, -sz, cz * st, sz * ct, cz, sz * st, -st, 0.0, ct)
}

/// Solves a 2×2 system, `None` if (relatively) singular or not finite.
#[inline]
pub(crate) fn solve2(a: &Matrix2<f64>, b: &Vector2<f64>) -> Option<Vector2<f64>> {
    let (a00, a10, a01, a11) = (a.m11, a.m21, a.m12, a.m22);
    let det = a00 * a11 - a01 * a10;
    // max |a_ij| in storage order, written out (the iterator fold did not inline).
    let scale = 0.0_f64
        .max(a00.abs())
        .max(a10.abs())
        .max(a01.abs())
        .max(a11.abs());
    if !det.is_finite() || det.abs() <= 1e-14 * scale * scale {
        return None;
    }
    let (x, y) = ((a11 * b.x - a01 * b.y) / det, (a00 * b.y - a10 * b.x) / det);
    (x.is_finite() && y.is_finite()).then(|| Vector2::new(x, y))
}

/// Helper for tests and the simulator: cosine of the inter-leg angle, a check of eq. 24.
#[must_use]
pub fn inter_leg_cos(sip: &Sip, pre: &SipState, alpha: f64, alpha_z: f64) -> f64 {
    let r_ag = sip.cog(pre.theta_z, pre.theta);
    let r_bg = r_ag - sip.swing_foot(pre.theta_z, pre.theta, alpha, alpha_z);
    r_ag.dot(&r_bg) / (r_ag.norm() * r_bg.norm())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use crate::sip::{STANDARD_GRAVITY, landing_alpha, leg_frame};

    fn sip(i: Matrix3<f64>) -> Sip {
        Sip::new(70.0, 1.0, i, STANDARD_GRAVITY).unwrap()
    }

    #[test]
    fn planar_impact_matches_compass_gait_formula() {
        // By hand (planar, about B): H_B = I ω⁻ + m L² ω⁻ cos 2θ is conserved, so
        // ω⁺ = ω⁻ (I + m L² cos 2θ) / (I + m L²).
        let i = Matrix3::from_diagonal(&Vector3::new(10.0, 12.0, 1.5));
        let p = sip(i);
        let th = 0.3;
        let pre = SipState {
            theta_z: 0.0,
            theta: th,
            gamma: 0.0,
            omega: 1.2,
        };
        let imp = impact(&p, &pre, 2.0 * th, 0.0).unwrap();
        let ml2 = 70.0;
        let expect = 1.2 * (12.0 + ml2 * cos(2.0 * th)) / (12.0 + ml2);
        assert!(
            (imp.post.omega - expect).abs() < 1e-12,
            "{} vs {expect}",
            imp.post.omega
        );
        assert!((imp.post.theta + th).abs() < 1e-12 && imp.post.theta_z.abs() < 1e-12);
        assert!(imp.post.gamma.abs() < 1e-12);
        // Carnot: the loss is the kinetic energy of the velocity jump.
        let dv = (imp.impulse / 70.0).norm_squared();
        let dw = (expect - 1.2) * (expect - 1.2);
        let carnot = 0.5 * 70.0 * dv + 0.5 * 12.0 * dw;
        assert!(imp.energy_loss() >= 0.0);
        assert!(
            (imp.energy_loss() - carnot).abs() < 1e-9,
            "{} vs {carnot}",
            imp.energy_loss()
        );
        assert!(imp.contact_check().0, "the ground pushes up");
    }

    #[test]
    fn post_state_energy_uses_the_post_inertia() {
        // The A1 energy of the new SIP (with I_F⁺) equals the impact's KE⁺, and the A2
        // momentum equals k^γ⁺: two formulations of eq. 25.
        let i = Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        let p = sip(i);
        let pre = SipState {
            theta_z: 0.4,
            theta: 0.28,
            gamma: 0.35,
            omega: 1.0,
        };
        let az = 0.3;
        let imp = impact(&p, &pre, landing_alpha(0.28, az), az).unwrap();
        let post = Sip {
            inertia: imp.post_inertia,
            ..p
        };
        assert!((post.kinetic_energy(&imp.post) - imp.kinetic_after).abs() < 1e-9);
        assert!((post.vertical_momentum(&imp.post) - imp.vertical_momentum_after).abs() < 1e-9);
        assert!(imp.energy_loss() >= 0.0);
        // Carnot in 3-D: the loss is ½ Δνᵀ 𝕄 Δν, with Δv from the impulse and ΔΩ from
        // the rates before and after (about their own axes ŷ′, ŷ″ and ẑ).
        let rf = leg_frame(pre.theta_z, pre.theta);
        let iw = rf * p.inertia * rf.transpose();
        let w = |tz: f64, om: f64, ga: f64| {
            Vector3::new(-sin(tz), cos(tz), 0.0) * om + Vector3::z() * ga
        };
        let dw = w(imp.post.theta_z, imp.post.omega, imp.post.gamma)
            - w(pre.theta_z, pre.omega, pre.gamma);
        let dv = imp.impulse / p.mass;
        let carnot = 0.5 * p.mass * dv.norm_squared() + 0.5 * dw.dot(&(iw * dw));
        assert!(
            (imp.energy_loss() - carnot).abs() < 1e-9 * imp.kinetic_before,
            "{} vs {carnot}",
            imp.energy_loss()
        );
        // The COG is where the new SIP says it is, and the legs are both of length L.
        let g_from_b = post.cog(imp.post.theta_z, imp.post.theta) + imp.new_pivot;
        assert!((g_from_b - p.cog(pre.theta_z, pre.theta)).norm() < 1e-12);
        assert!(inter_leg_cos(&p, &pre, landing_alpha(0.28, az), az) < 1.0);
    }
}

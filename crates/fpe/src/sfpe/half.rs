//! Eq. 27–28 in the half-angle tangents τ = tan(α/2), σ = tan(α_z/2): the residual of
//! [`Problem::residual`] with no transcendental but square roots, for the cold solve's
//! interior search (session 5).
//!
//! With τ and σ the sines and cosines are rational (the tangent half-angle
//! substitution): sin α = 2τ/(1+τ²), cos α = (1−τ²)/(1+τ²), and the same for α_z with σ;
//! eq. 22 inverted reads tan θ⁻ = tan(α/2)/cos α_z = τ/cos α_z, so θ⁻'s sine and cosine
//! follow by one square root as before. The maps α ↦ τ, α_z ↦ σ are increasing on the
//! box (|α| < π, |α_z| < π/2), so the box 2θ₀ ≤ α ≤ α_lim, |α_z| ≤ α_z,max is the box
//! tan θ₀ ≤ τ ≤ tan(α_lim/2), |σ| ≤ tan(α_z,max/2), and a root in (τ, σ) is the root
//! (2 atan τ, 2 atan σ) in (α, α_z). Chain rule for a Jacobian:
//! ∂/∂α = ∂/∂τ · (1+τ²)/2, ∂/∂α_z = ∂/∂σ · (1+σ²)/2.

use nalgebra::Vector2;

use super::problem::Problem;
use crate::math::sqrt;

/// Sines and cosines of α (sa, ca), α_z (sz, cz) and θ⁻ (s, c) at a point (τ, σ).
#[derive(Clone, Copy, Debug)]
pub(super) struct HalfTrig {
    pub(super) sa: f64,
    pub(super) ca: f64,
    pub(super) sz: f64,
    pub(super) cz: f64,
    pub(super) s: f64,
    pub(super) c: f64,
    /// tan θ⁻ (eq. 22 inverted, floored at tan θ₀).
    pub(super) t: f64,
}

/// What the answer's finish reads at a root found in (τ, σ): the sines and cosines
/// there and the sign of ω⁺ from the residual's impact (heads for upright: ω⁺ < 0).
#[derive(Clone, Copy, Debug)]
pub(super) struct At {
    pub(super) trig: HalfTrig,
    pub(super) heads_up: bool,
}

impl HalfTrig {
    /// The rational sines and cosines at y = (τ, σ) and θ⁻ from eq. 22 (tan θ⁻ floored
    /// at tan θ₀ = `tan0`).
    pub(super) fn at(y: &Vector2<f64>, tan0: f64) -> Self {
        let (tau, sig) = (y.x, y.y);
        let (qa, qz) = (1.0 + tau * tau, 1.0 + sig * sig);
        let (sa, ca) = (2.0 * tau / qa, (1.0 - tau * tau) / qa);
        let (sz, cz) = (2.0 * sig / qz, (1.0 - sig * sig) / qz);
        Self::from_sines(sa, ca, sz, cz, (tau / cz).max(tan0))
    }

    /// From the sines and cosines of α and α_z and t = tan θ⁻: cos θ⁻ = 1/√(1+t²),
    /// sin θ⁻ = t cos θ⁻.
    #[inline(always)]
    pub(super) fn from_sines(sa: f64, ca: f64, sz: f64, cz: f64, t: f64) -> Self {
        let c = 1.0 / sqrt(1.0 + t * t);
        Self {
            sa,
            ca,
            sz,
            cz,
            s: t * c,
            c,
            t,
        }
    }
}

impl Problem<'_> {
    /// Eq. 27–28 at y = (τ, σ), dimensionless, and whether the pendulum heads for
    /// upright after the impact (ω⁺ < 0 about ŷ″ = ẑ × r̂_BG, as
    /// `finish_verdict` reads it); NaN (and `false`) where eq. 21 or the impact has no
    /// solution. The same formulas as [`Problem::residual`] from rational sines.
    pub(super) fn residual_half(&self, y: &Vector2<f64>) -> (Vector2<f64>, bool) {
        self.residual_at(&HalfTrig::at(y, self.tan0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sfpe::problem::tests::{problem_at, test_sip};

    /// Assorted falls (θ, γ, ω) (rad, rad/s): spinning, tilting, slow, at a turning point.
    const STATES: [(f64, f64, f64); 4] = [
        (0.1, 0.2, 0.7),
        (0.05, -0.6, 0.2),
        (0.3, 0.0, 1.5),
        (0.2, 0.9, 0.0),
    ];

    #[test]
    fn half_angle_residual_is_the_residual_in_angles() {
        // Two formulations of eq. 27–28: sines by the tangent half-angle substitution at
        // (tan(α/2), tan(α_z/2)) against libm's at (α, α_z), over the box; and the
        // heads-for-upright sign against the angle form's post-impact ω⁺.
        let sip = test_sip();
        let (mut finite, mut both) = (0, [false; 2]);
        for (theta, gamma, omega) in STATES {
            let p = problem_at(&sip, theta, gamma, omega);
            for a in 0..=30 {
                for z in 0..=30 {
                    let alpha = 2.0 * theta + (1.05 - 2.0 * theta) * f64::from(a) / 30.0;
                    let x = Vector2::new(alpha, -1.0 + f64::from(z) / 15.0);
                    let y = Vector2::new(libm::tan(0.5 * x.x), libm::tan(0.5 * x.y));
                    let (rh, up) = p.residual_half(&y);
                    let ra = p.residual(&x);
                    if !ra.x.is_finite() {
                        continue;
                    }
                    finite += 1;
                    assert!((rh - ra).amax() < 1e-12, "{x:?}: {rh:?} vs {ra:?}");
                    let Some((pre, _, t)) = p.eval(&x) else {
                        continue;
                    };
                    let l = sip.length;
                    let sz = libm::sin(x.y);
                    let b = (-t.sa * t.cz * l, -t.sa * sz * l, t.ca * l);
                    let (u, _) = p.post_impact(t.s, t.c, pre.omega, pre.gamma, b).unwrap();
                    if u.x.abs() > 1e-9 {
                        assert_eq!(up, u.x < 0.0, "{x:?}");
                        both[usize::from(up)] = true;
                    }
                }
            }
        }
        assert!(finite > 3000 && both == [true, true], "{finite} {both:?}");
    }
}

//! The spherical foot placement estimator, Menga 2021 §5, eq. 21–28, solved by the
//! bounded Levenberg–Marquardt of [`crate::lm`].
//!
//! Unknowns of the paper: θ_z⁻, θ_z⁺, γ⁻, θ⁻, θ⁺, ω⁻, α, α_z. Here eq. 21 and 23 are
//! solved for (ω⁻, γ⁻) in closed form at each θ⁻ ([`Sip::rates_at`]), eq. 22 gives θ⁻
//! from (α, α_z) in closed form ([`crate::landing_alpha`] inverted), eq. 24–26 are the
//! impact of [`crate::impact()`]; what is left for the solver is the square system
//! eq. 27 (TE⁺ = m g L) and eq. 28 (k^γ⁺ = 0) in x = (α, α_z), inside the box
//! 2θ₀ ≤ α ≤ α_lim, |α_z| ≤ α_z,max. All of eq. 21–28 are re-evaluated at the answer
//! (`max_equation_residual`).
//!
//! Ruling on θ_z⁻: eq. 21–28 are invariant under a rotation about z, so they leave
//! θ_z⁻ (and the landing point's direction) free. It is fixed by the free flight before
//! the impact: θ_z⁻ = θ_z0 + ∫ γ/ω dθ, and the time to impact t = ∫ dθ/ω, both by an
//! 8-point Gauss–Legendre quadrature over θ = θ₀ + (θ⁻ − θ₀) s² (regular at ω₀ = 0).

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, finite, positive};
use crate::impact::{Impact, impact};
use crate::lm::{self, LmSettings, LmStatus};
use crate::math::{asin_clamped, atan, cos, sin, sqrt, tan};
use crate::sip::{Sip, SipState, rot_z};

/// Settings of the SFPE, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SfpeSettings {
    /// Bound on the inter-leg angle α (rad), default 1.05 rad (60°, a long lunge).
    pub max_alpha: f64,
    /// Bound on |α_z| (rad), default 1.0 rad.
    pub max_alpha_z: f64,
    /// Maximum step length l_max, pivot to landing point (m), default 0.9 m (≈ 0.5 H
    /// of a 1.75 m adult). Tightens α: 2 L sin(α/2) ≤ l_max.
    pub max_step_length: f64,
    /// The solver's settings.
    pub lm: LmSettings,
}

impl Default for SfpeSettings {
    fn default() -> Self {
        Self {
            max_alpha: 1.05,
            max_alpha_z: 1.0,
            max_step_length: 0.9,
            lm: LmSettings::default(),
        }
    }
}

impl SfpeSettings {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        if positive(self.max_alpha, Quantity::MaxAlpha)? >= core::f64::consts::PI {
            return Err(FpeError::OutOfRange(Quantity::MaxAlpha));
        }
        if positive(self.max_alpha_z, Quantity::MaxAlphaZ)? >= core::f64::consts::FRAC_PI_2 {
            return Err(FpeError::OutOfRange(Quantity::MaxAlphaZ));
        }
        positive(self.max_step_length, Quantity::MaxStepLength)?;
        self.lm.validate()
    }

    /// The effective bound on α for a pendulum of length `l` (rad).
    #[must_use]
    pub fn alpha_limit(&self, l: f64) -> f64 {
        self.max_alpha
            .min(2.0 * asin_clamped(self.max_step_length / (2.0 * l)))
    }
}

/// What the SFPE found.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum SfpeStatus {
    /// One step suffices: eq. 27 and 28 hold, α within its bound, the pendulum heads
    /// for upright after the impact.
    OneStep,
    /// Upright and at rest already: no step is needed.
    NoStepNeeded,
    /// Eq. 27 unsatisfiable: even the earliest step leaves less energy than m g L
    /// (the pendulum would fall back).
    EnergyShort,
    /// α beyond its bound: even the longest allowed step leaves more than m g L
    /// (one step is not enough).
    BeyondStepBound,
    /// Eq. 28 unsatisfiable within |α_z| ≤ α_z,max (too much spin about the vertical).
    MomentumUnbalanced,
    /// The solver stopped without meeting the tolerance for another reason.
    NoConvergence,
    /// The COG still moves towards the pivot (ω < 0) after 1.5 s of flight, or the
    /// pendulum spins upright without tilting: evaluate later.
    NotFalling,
}

/// The step (the answer when the status is `OneStep`, the best attempt otherwise).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SfpeStep {
    /// Inter-leg swing angle α (rad).
    pub alpha: f64,
    /// Swing yaw α_z about the stance leg (rad).
    pub alpha_z: f64,
    /// State at the impact, before it (rad, rad/s): θ_z⁻, θ⁻, γ⁻, ω⁻.
    pub pre: SipState,
    /// State about the new pivot after it: θ_z⁺, θ⁺, γ⁺, ω⁺.
    pub post: SipState,
    /// Landing point relative to the current pivot (m, world axes, z = 0).
    pub landing: Vector3<f64>,
    /// Step length |landing| (m).
    pub step_length: f64,
    /// Time from now to the impact (s).
    pub time_to_impact: f64,
    /// Total energy after the impact TE⁺ (J), eq. 25.
    pub energy_after: f64,
    /// Energy lost in the impact (J), ≥ 0.
    pub energy_loss: f64,
    /// k^γ⁺ about the new pivot (kg m²/s), eq. 28.
    pub vertical_momentum_after: f64,
    /// Ground impulse at the landing foot (N s), eq. 20.
    pub impulse: Vector3<f64>,
}

/// The SFPE's answer: a status (never an error) and the step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SfpeResult {
    /// What was found.
    pub status: SfpeStatus,
    /// The step found, or the best attempt.
    pub step: SfpeStep,
    /// Central inertia in the new leg frame after the impact (kg m²), for simulating on.
    pub post_inertia: nalgebra::Matrix3<f64>,
    /// Largest dimensionless residual of eq. 21–23 and 27–28 at the step.
    pub max_equation_residual: f64,
    /// Solver iterations used (≤ the cap).
    pub iterations: u32,
}

/// Gauss–Legendre nodes and weights on [0, 1], 8 points.
const GL8: [(f64, f64); 8] = {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let mut t = [(0.0, 0.0); 8];
    let mut i = 0;
    while i < 4 {
        t[2 * i] = (0.5 * (1.0 - X[i]), 0.5 * W[i]);
        t[2 * i + 1] = (0.5 * (1.0 + X[i]), 0.5 * W[i]);
        i += 1;
    }
    t
};

/// The problem data shared by the residual evaluations.
struct Problem<'a> {
    sip: &'a Sip,
    t0: f64,
    k0: f64,
    theta0: f64,
    /// tan θ₀, the floor of tan θ⁻.
    tan0: f64,
    /// m L √(gL) (kg m²/s), the scale of eq. 28's residual.
    kref: f64,
}

impl Problem<'_> {
    /// θ⁻ from eq. 22 inverted: tan θ = tan(α/2) / cos α_z.
    fn theta_pre(alpha: f64, alpha_z: f64) -> f64 {
        atan(tan(0.5 * alpha) / cos(alpha_z))
    }

    /// The pre-impact state (with θ_z⁻ = 0) and the impact at x = (α, α_z).
    fn eval(&self, x: &Vector2<f64>) -> Option<(SipState, Impact)> {
        let th = Self::theta_pre(x.x, x.y).max(self.theta0);
        let (w, g) = self.sip.rates_at(th, self.t0, self.k0, 1.0)?;
        let pre = SipState {
            theta_z: 0.0,
            theta: th,
            gamma: g,
            omega: w,
        };
        Some((pre, impact(self.sip, &pre, x.x, x.y)?))
    }

    /// Residuals of eq. 27 and 28, dimensionless — the lean form of [`impact()`] in the
    /// pre-impact heading frame (θ_z⁻ = 0), four transcendentals per call:
    /// tan θ⁻ = tan(α/2)/cos α_z; k^γ⁺ = ẑ·H_B⁻ (the γ row of P⁺u⁺ = Sᵀ𝕄ν⁻);
    /// KE⁺ = ½ u⁺ᵀ (Sᵀ𝕄ν⁻). The sign of ŷ″ is immaterial to both.
    fn residual(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let nan = Vector2::repeat(f64::NAN);
        let sip = self.sip;
        let (sa, ca) = (sin(x.x), cos(x.x));
        let (sz, cz) = (sin(x.y), cos(x.y));
        let t = (sa / (1.0 + ca) / cz).max(self.tan0);
        let c = 1.0 / sqrt(1.0 + t * t);
        let s = t * c;
        let Some((w, g)) = sip.rates_at_sc(s, c, self.t0, self.k0, 1.0) else {
            return nan;
        };
        let ry = Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
        let iw = ry * sip.inertia * ry.transpose();
        let l = sip.length;
        let r_ag = Vector3::new(s * l, 0.0, c * l);
        let r_bg = ry * Vector3::new(-sa * cz, -sa * sz, ca) * l;
        let w_pre = Vector3::new(0.0, w, g);
        let v_pre = w_pre.cross(&r_ag);
        let rh = crate::math::hypot(r_bg.x, r_bg.y);
        let y2 = if rh > 0.0 {
            Vector3::new(-r_bg.y / rh, r_bg.x / rh, 0.0)
        } else {
            Vector3::y()
        };
        let z = Vector3::z();
        let m = sip.mass;
        let sv = [y2.cross(&r_bg), z.cross(&r_bg)];
        let sw = [y2, z];
        let dot = |i: usize, v: &Vector3<f64>, wv: &Vector3<f64>| {
            m * sv[i].dot(v) + sw[i].dot(&(iw * wv))
        };
        let p = Matrix2::new(
            dot(0, &sv[0], &sw[0]),
            dot(0, &sv[1], &sw[1]),
            dot(1, &sv[0], &sw[0]),
            dot(1, &sv[1], &sw[1]),
        );
        let rhs = Vector2::new(dot(0, &v_pre, &w_pre), dot(1, &v_pre, &w_pre));
        let Some(u) = crate::impact::solve2(&p, &rhs) else {
            return nan;
        };
        let e = sip.upright_energy();
        let te = 0.5 * u.dot(&rhs) + e * c;
        Vector2::new((te - e) / e, rhs.y / self.kref)
    }

    /// (θ_z⁻ − θ_z0, time to impact) by quadrature of γ/ω and 1/ω over θ.
    fn flight(&self, theta_pre: f64) -> (f64, f64) {
        let d = theta_pre - self.theta0;
        let (mut dz, mut t) = (0.0, 0.0);
        for &(s, w) in &GL8 {
            let th = self.theta0 + d * s * s;
            if let Some((om, ga)) = self.sip.rates_at(th, self.t0, self.k0, 1.0)
                && om > 0.0
            {
                dz += w * 2.0 * d * s * ga / om;
                t += w * 2.0 * d * s / om;
            }
        }
        (dz, t)
    }
}

/// Runs the SFPE from the state `now` of the SIP `sip` (θ ≥ 0, θ_z towards the COG).
/// A COG moving towards the pivot (ω < 0) is first flown on until it falls away (over
/// the top or back; RK4, 10 ms steps, at most 1.5 s); that wait is included in
/// `time_to_impact`. Errors only for unusable input; everything else is a status.
pub fn solve(sip: &Sip, now: &SipState, settings: &SfpeSettings) -> Result<SfpeResult, FpeError> {
    sip.validate()?;
    settings.validate()?;
    if !now.is_finite() {
        return Err(FpeError::NotFinite(Quantity::Angle));
    }
    if !(now.theta >= 0.0 && now.theta < 1.2) {
        return Err(FpeError::OutOfRange(Quantity::Angle));
    }
    let _ = finite(now.omega, Quantity::Rate)?;
    let mut result = SfpeResult {
        status: SfpeStatus::NotFalling,
        step: SfpeStep::default(),
        post_inertia: sip.inertia,
        max_equation_residual: 0.0,
        iterations: 0,
    };
    if now.theta == 0.0 && now.omega == 0.0 && now.gamma == 0.0 {
        result.status = SfpeStatus::NoStepNeeded;
        return Ok(result);
    }
    if now.theta == 0.0 && now.omega == 0.0 {
        return Ok(result);
    }
    if now.omega < 0.0 {
        // Moving towards the pivot: fly on (RK4, 10 ms, ≤ 1.5 s) until it falls away,
        // over the top or back, then solve from there; the wait joins time_to_impact.
        let Some((sip2, st, wait)) = advance_to_fall(sip, now) else {
            return Ok(result);
        };
        let mut r = solve_falling(&sip2, &st, settings, result)?;
        r.step.time_to_impact += wait;
        return Ok(r);
    }
    solve_falling(sip, now, settings, result)
}

/// Flies the SIP until it falls away from upright (θ ω > 0); a state with θ < 0 is
/// re-expressed with θ ≥ 0 (θ_z + π, the body inertia yawed by π with it).
fn advance_to_fall(sip: &Sip, now: &SipState) -> Option<(Sip, SipState, f64)> {
    let dt = 0.01;
    let mut st = *now;
    for n in 1..=150 {
        st = crate::simulate::rk4(sip, &st, dt);
        if !st.is_finite() || st.theta.abs() >= 1.2 {
            return None;
        }
        if st.theta * st.omega > 0.0 {
            let t = f64::from(n) * dt;
            if st.theta > 0.0 {
                return Some((*sip, st, t));
            }
            let flip = SipState {
                theta_z: st.theta_z + core::f64::consts::PI,
                theta: -st.theta,
                gamma: st.gamma,
                omega: -st.omega,
            };
            let inertia = crate::sip::inertia_in_leg_frame(&sip.inertia, core::f64::consts::PI);
            return Some((Sip { inertia, ..*sip }, flip, t));
        }
    }
    None
}

/// The SFPE for a pendulum falling away from upright (θ ≥ 0, ω ≥ 0).
fn solve_falling(
    sip: &Sip,
    now: &SipState,
    settings: &SfpeSettings,
    mut result: SfpeResult,
) -> Result<SfpeResult, FpeError> {
    let rest = SipState {
        theta_z: 0.0,
        ..*now
    };
    let p = Problem {
        sip,
        t0: sip.total_energy(&rest),
        k0: sip.vertical_momentum(&rest),
        theta0: now.theta,
        tan0: tan(now.theta),
        kref: sip.mass * sip.length * sqrt(sip.gravity * sip.length),
    };
    let a_lo = 2.0 * now.theta;
    let a_hi = settings.alpha_limit(sip.length);
    let az = settings.max_alpha_z;
    if a_lo >= a_hi {
        result.status = SfpeStatus::BeyondStepBound;
        return Ok(finish(&p, now, Vector2::new(a_hi, 0.0), result));
    }
    // Start: eq. 27 along α at α_z = 0, bracketed on [2θ₀, α_lim] and narrowed by a
    // few Illinois steps (the LM then mostly has α_z and the last digits to find).
    let r1 = |a: f64| p.residual(&Vector2::new(a, 0.0)).x;
    let (r_lo, r_hi) = (r1(a_lo), r1(a_hi));
    let a0 = if !(r_lo.is_finite() && r_hi.is_finite()) {
        0.5 * (a_lo + a_hi)
    } else if r_lo <= 0.0 {
        a_lo
    } else if r_hi >= 0.0 {
        a_hi
    } else {
        crate::fpe2d::illinois(r1, a_lo, a_hi, r_lo, r_hi, 6)
    };
    let x0 = Vector2::new(a0, 0.0);
    let out = lm::solve(
        |x| p.residual(x),
        x0,
        Vector2::new(a_lo, -az),
        Vector2::new(a_hi, az),
        &settings.lm,
    );
    result.iterations = out.iterations;
    let tol = settings.lm.tolerance;
    result.status = match out.status {
        LmStatus::Converged => SfpeStatus::OneStep,
        _ if out.x.x >= a_hi - 1e-9 && out.r.x > tol => SfpeStatus::BeyondStepBound,
        _ if out.x.x <= a_lo + 1e-9 && out.r.x < -tol => SfpeStatus::EnergyShort,
        _ if out.x.y.abs() >= az - 1e-9 => SfpeStatus::MomentumUnbalanced,
        _ => SfpeStatus::NoConvergence,
    };
    let mut r = finish(&p, now, out.x, result);
    if r.status == SfpeStatus::OneStep && r.step.post.omega * r.step.post.theta >= 0.0 {
        r.status = SfpeStatus::NoConvergence; // a root that moves away from upright
    }
    Ok(r)
}

/// Fills the step at x = (α, α_z): landing point, flight time, energies, residuals.
fn finish(p: &Problem<'_>, now: &SipState, x: Vector2<f64>, mut result: SfpeResult) -> SfpeResult {
    let Some((pre, imp)) = p.eval(&x) else {
        result.status = SfpeStatus::NoConvergence;
        return result;
    };
    let (dz, t) = p.flight(pre.theta);
    let tz = now.theta_z + dz;
    let rot = rot_z(tz);
    let landing = rot * imp.new_pivot;
    let sip = p.sip;
    let e = sip.upright_energy();
    let te = imp.kinetic_after + sip.potential_energy(pre.theta);
    let kref = sip.mass * sip.length * sqrt(sip.gravity * sip.length);
    let pre_w = SipState { theta_z: tz, ..pre };
    let res = [
        (sip.total_energy(&pre) - p.t0) / e,                     // eq. 21
        sip.swing_foot_height(pre.theta, x.x, x.y) / sip.length, // eq. 22
        (sip.vertical_momentum(&pre) - p.k0) / kref,             // eq. 23
        (te - e) / e,                                            // eq. 27
        imp.vertical_momentum_after / kref,                      // eq. 28
    ];
    result.max_equation_residual = res.iter().fold(0.0_f64, |m, r| m.max(r.abs()));
    result.post_inertia = imp.post_inertia;
    result.step = SfpeStep {
        alpha: x.x,
        alpha_z: x.y,
        pre: pre_w,
        post: SipState {
            theta_z: imp.post.theta_z + tz,
            ..imp.post
        },
        landing,
        step_length: crate::math::hypot(landing.x, landing.y),
        time_to_impact: t,
        energy_after: te,
        energy_loss: imp.energy_loss(),
        vertical_momentum_after: imp.vertical_momentum_after,
        impulse: rot * imp.impulse,
    };
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sip::STANDARD_GRAVITY;

    #[test]
    fn lean_residual_equals_the_full_impact() {
        // Two formulations of eq. 27–28: the lean heading-frame residual and the full
        // impact of `impact()` at the same (α, α_z).
        let i = nalgebra::Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        let sip = Sip::new(75.0, 0.98, i, STANDARD_GRAVITY).unwrap();
        let now = SipState {
            theta_z: 0.0,
            theta: 0.1,
            gamma: 0.2,
            omega: 0.7,
        };
        let p = Problem {
            sip: &sip,
            t0: sip.total_energy(&now),
            k0: sip.vertical_momentum(&now),
            theta0: 0.1,
            tan0: tan(0.1),
            kref: 75.0 * 0.98 * sqrt(STANDARD_GRAVITY * 0.98),
        };
        for x in [
            Vector2::new(0.3, 0.0),
            Vector2::new(0.5, 0.2),
            Vector2::new(0.7, -0.4),
        ] {
            let (pre, imp) = p.eval(&x).unwrap();
            let e = sip.upright_energy();
            let full = Vector2::new(
                (imp.kinetic_after + sip.potential_energy(pre.theta) - e) / e,
                imp.vertical_momentum_after / p.kref,
            );
            assert!(
                (p.residual(&x) - full).amax() < 1e-12,
                "{x:?}: {:?} vs {full:?}",
                p.residual(&x)
            );
        }
    }

    #[test]
    fn bad_settings_name_the_field() {
        let s = SfpeSettings {
            max_alpha_z: 2.0,
            ..SfpeSettings::default()
        };
        assert_eq!(s.validate(), Err(FpeError::OutOfRange(Quantity::MaxAlphaZ)));
        let s = SfpeSettings {
            max_step_length: f64::NAN,
            ..SfpeSettings::default()
        };
        assert_eq!(
            s.validate(),
            Err(FpeError::NotFinite(Quantity::MaxStepLength))
        );
    }
}

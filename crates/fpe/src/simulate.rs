//! Forward simulation of the SIP (fixed-step RK4) through a step: free flight on the
//! stance pivot until the held swing foot reaches the ground (eq. 22, located by
//! bisection on the step length), the impact, then free flight on the new pivot. The
//! test oracle of the SFPE and the engine of the examples.
//!
//! Equations of motion (Lagrange, from the energy A1 and V = m g L cos θ), u = (ω, γ):
//! M(θ) u̇ = −ω M′(θ) u + (½ uᵀ M′(θ) u + m g L sin θ, 0)ᵀ.
//! The impact here is computed independently of [`crate::impact()`]: conservation of the
//! angular momentum about the landing point B along the two free axes (ŷ″ and ẑ), the
//! components on which the constraint impulses do no work.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, positive};
use crate::impact::{leg_angles, solve2};
use crate::math::{cos, sin, sin_cos};
use crate::sip::{Sip, SipState, leg_frame};

/// Settings of the simulator, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SimSettings {
    /// RK4 time step (s), default 1 ms.
    pub dt: f64,
    /// Longest free flight before the impact (s), default 3 s.
    pub max_flight: f64,
    /// Simulated time after the impact (s), default 3 s.
    pub horizon: f64,
    /// "At rest upright": |θ| below this (rad), default 0.01 rad.
    pub rest_theta: f64,
    /// … and |ω| below this (rad/s), default 0.05 rad/s.
    pub rest_omega: f64,
    /// … and |γ| below this (rad/s), default 0.05 rad/s.
    pub rest_gamma: f64,
    /// "Fallen": |θ| above this (rad), default 1.0 rad.
    pub fallen_theta: f64,
    /// "Stays up": |θ| below this at the end of the horizon (rad), default 0.1 rad.
    pub stay_theta: f64,
}

impl Default for SimSettings {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            max_flight: 3.0,
            horizon: 3.0,
            rest_theta: 0.01,
            rest_omega: 0.05,
            rest_gamma: 0.05,
            fallen_theta: 1.0,
            stay_theta: 0.1,
        }
    }
}

impl SimSettings {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        positive(self.dt, Quantity::TimeStep)?;
        positive(self.max_flight, Quantity::Horizon)?;
        positive(self.horizon, Quantity::Horizon)?;
        positive(self.rest_theta, Quantity::Angle)?;
        positive(self.rest_omega, Quantity::Rate)?;
        positive(self.rest_gamma, Quantity::Rate)?;
        positive(self.fallen_theta, Quantity::Angle)?;
        positive(self.stay_theta, Quantity::Angle)?;
        Ok(())
    }
}

/// Accelerations (ω̇, γ̇) (rad/s²) of the SIP in state `st`; zero if M is singular.
#[must_use]
pub fn accelerations(sip: &Sip, st: &SipState) -> (f64, f64) {
    // sin θ and cos θ once (the same values the three θ-functions would each compute).
    let (s, c) = sin_cos(st.theta);
    let m = sip.mass_matrix_sc(s, c);
    let dm = sip.mass_matrix_dtheta_sc(s, c);
    let u = Vector2::new(st.omega, st.gamma);
    let rhs =
        -(dm * u) * st.omega + Vector2::new(0.5 * u.dot(&(dm * u)) + sip.upright_energy() * s, 0.0);
    solve2(&m, &rhs).map_or((0.0, 0.0), |a| (a.x, a.y))
}

/// One RK4 step of length `dt` (s).
#[must_use]
pub fn rk4(sip: &Sip, st: &SipState, dt: f64) -> SipState {
    let f = |s: &SipState| {
        let (dw, dg) = accelerations(sip, s);
        [s.gamma, s.omega, dg, dw]
    };
    let add = |s: &SipState, k: &[f64; 4], h: f64| SipState {
        theta_z: s.theta_z + h * k[0],
        theta: s.theta + h * k[1],
        gamma: s.gamma + h * k[2],
        omega: s.omega + h * k[3],
    };
    let k1 = f(st);
    let k2 = f(&add(st, &k1, 0.5 * dt));
    let k3 = f(&add(st, &k2, 0.5 * dt));
    let k4 = f(&add(st, &k3, dt));
    let k: [f64; 4] = core::array::from_fn(|i| (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0);
    add(st, &k, dt)
}

/// The impact by conservation of the angular momentum about B (see the module docs).
/// Returns the post-impact state about B, the post inertia in the new leg frame and B
/// relative to the old pivot (m).
#[must_use]
pub fn impact_about_b(
    sip: &Sip,
    pre: &SipState,
    alpha: f64,
    alpha_z: f64,
) -> Option<(SipState, Matrix3<f64>, Vector3<f64>)> {
    let rf = leg_frame(pre.theta_z, pre.theta);
    let iw = rf * sip.inertia * rf.transpose();
    let g = sip.cog(pre.theta_z, pre.theta);
    let b = sip.swing_foot(pre.theta_z, pre.theta, alpha, alpha_z);
    let r = g - b;
    let w_pre = Vector3::new(-sin(pre.theta_z), cos(pre.theta_z), 0.0) * pre.omega
        + Vector3::z() * pre.gamma;
    let h_b = |w: &Vector3<f64>, v: &Vector3<f64>| r.cross(v) * sip.mass + iw * w;
    let h_pre = h_b(&w_pre, &w_pre.cross(&g));
    let (tz, th) = leg_angles(&r, pre.theta_z);
    let y2 = Vector3::new(-sin(tz), cos(tz), 0.0);
    let z = Vector3::z();
    let col_w = h_b(&y2, &y2.cross(&r));
    let col_g = h_b(&z, &z.cross(&r));
    let a = Matrix2::new(y2.dot(&col_w), y2.dot(&col_g), z.dot(&col_w), z.dot(&col_g));
    let u = solve2(&a, &Vector2::new(y2.dot(&h_pre), z.dot(&h_pre)))?;
    let rf2 = leg_frame(tz, th);
    let i2 = rf2.transpose() * iw * rf2;
    Some((
        SipState {
            theta_z: tz,
            theta: th,
            gamma: u.y,
            omega: u.x,
        },
        (i2 + i2.transpose()) * 0.5,
        b,
    ))
}

/// Free flight on the stance pivot from `start` with the swing foot held at (α, α_z)
/// until B_z = 0 (eq. 22), located by bisection on the last RK4 step (50 halvings).
/// Returns the state at contact, the time (s) and whether contact happened within
/// `max_time` (s) before |θ| exceeded `give_up` (rad).
pub(crate) fn fly_until_contact(
    sip: &Sip,
    start: &SipState,
    alpha: f64,
    alpha_z: f64,
    dt: f64,
    max_time: f64,
    give_up: f64,
) -> (SipState, f64, bool) {
    let bz = |st: &SipState| sip.swing_foot_height(st.theta, alpha, alpha_z);
    let mut st = *start;
    let mut t = 0.0;
    let steps = (max_time / dt) as u64 + 1;
    let mut hit = bz(&st) <= 0.0;
    let mut n = 0;
    while !hit && n < steps {
        let next = rk4(sip, &st, dt);
        if bz(&next) <= 0.0 && next.is_finite() {
            let (mut lo, mut hi) = (0.0, dt);
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                if bz(&rk4(sip, &st, mid)) > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            st = rk4(sip, &st, hi);
            t += hi;
            hit = true;
        } else {
            st = next;
            t += dt;
        }
        n += 1;
        if !st.is_finite() || st.theta.abs() > give_up {
            break;
        }
    }
    (st, t, hit)
}

/// What happened in a simulated step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepOutcome {
    /// The swing foot reached the ground within `max_flight`.
    pub impacted: bool,
    /// Time of the impact (s).
    pub impact_time: f64,
    /// State just before the impact.
    pub pre: SipState,
    /// State about the new pivot just after.
    pub post: SipState,
    /// New pivot relative to the old (m, world).
    pub new_pivot: Vector3<f64>,
    /// The pendulum entered the rest box (|θ|, |ω|, |γ| below the tolerances) and was
    /// still within `stay_theta` of upright at the end of the horizon.
    pub came_to_rest: bool,
    /// Time after the impact when it did (s).
    pub rest_time: f64,
    /// |θ| exceeded `fallen_theta` after the impact.
    pub fell: bool,
    /// Smallest max(|θ|/tol_θ, |ω|/tol_ω, |γ|/tol_γ) after the impact (< 1 ⇔ at rest).
    pub closest_to_rest: f64,
    /// State at the end of the simulation.
    pub last: SipState,
    /// Energy and vertical momentum drift during the flight before the impact
    /// (relative to m g L and m L √(gL)): a check of the integration.
    pub flight_drift: (f64, f64),
}

/// Simulates from `start` with the swing foot held at (α, α_z): flight, impact, then
/// `horizon` seconds on the new pivot.
pub fn simulate_step(
    sip: &Sip,
    start: &SipState,
    alpha: f64,
    alpha_z: f64,
    s: &SimSettings,
) -> Result<StepOutcome, FpeError> {
    sip.validate()?;
    s.validate()?;
    if !start.is_finite() {
        return Err(FpeError::NotFinite(Quantity::Angle));
    }
    if !alpha.is_finite() || !alpha_z.is_finite() {
        return Err(FpeError::NotFinite(Quantity::SwingAngles));
    }
    let mut out = StepOutcome {
        closest_to_rest: f64::INFINITY,
        ..StepOutcome::default()
    };
    let (e0, k0) = (sip.total_energy(start), sip.vertical_momentum(start));
    let (st, t, hit) = fly_until_contact(
        sip,
        start,
        alpha,
        alpha_z,
        s.dt,
        s.max_flight,
        s.fallen_theta + 0.5,
    );
    out.pre = st;
    out.impact_time = t;
    let kref = sip.mass * sip.length * crate::math::sqrt(sip.gravity * sip.length);
    out.flight_drift = (
        (sip.total_energy(&st) - e0) / sip.upright_energy(),
        (sip.vertical_momentum(&st) - k0) / kref,
    );
    out.last = st;
    if !hit {
        return Ok(out);
    }
    let Some((post, inertia, b)) = impact_about_b(sip, &st, alpha, alpha_z) else {
        return Ok(out);
    };
    out.impacted = true;
    out.post = post;
    out.new_pivot = b;
    let sip2 = Sip { inertia, ..*sip };
    let mut st = post;
    let steps = (s.horizon / s.dt) as u64;
    for i in 0..=steps {
        let metric = (st.theta.abs() / s.rest_theta)
            .max(st.omega.abs() / s.rest_omega)
            .max(st.gamma.abs() / s.rest_gamma);
        if metric < out.closest_to_rest {
            out.closest_to_rest = metric;
        }
        if metric < 1.0 && !out.came_to_rest {
            out.came_to_rest = true;
            out.rest_time = i as f64 * s.dt;
        }
        if st.theta.abs() > s.fallen_theta || !st.is_finite() {
            out.fell = true;
            break;
        }
        st = rk4(&sip2, &st, s.dt);
    }
    out.last = st;
    out.came_to_rest &= !out.fell && st.theta.abs() < s.stay_theta;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::impact::impact;
    use crate::sip::{STANDARD_GRAVITY, landing_alpha};

    fn sip() -> Sip {
        let i = Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        Sip::new(75.0, 0.98, i, STANDARD_GRAVITY).unwrap()
    }

    #[test]
    fn flight_conserves_energy_and_vertical_momentum() {
        // Both are first integrals of the exact dynamics, so their drift measures the
        // equations of motion (a wrong EOM would not conserve them) and RK4's error.
        let p = sip();
        let st0 = SipState {
            theta_z: 0.2,
            theta: 0.05,
            gamma: 0.4,
            omega: 0.6,
        };
        let mut st = st0;
        for _ in 0..400 {
            st = rk4(&p, &st, 1e-3);
        }
        let de = (p.total_energy(&st) - p.total_energy(&st0)) / p.upright_energy();
        let dk = p.vertical_momentum(&st) - p.vertical_momentum(&st0);
        assert!(de.abs() < 1e-10 && dk.abs() < 1e-9, "{de} {dk}");
    }

    #[test]
    fn small_angle_motion_is_the_linear_pendulum() {
        // Planar point mass near upright: θ(t) = θ₀ cosh(λt), λ = √(g/L) (by hand).
        let p = Sip::new(
            1.0,
            1.0,
            Matrix3::from_diagonal(&Vector3::new(0.0, 0.0, 1e-6)),
            9.81,
        )
        .unwrap();
        let mut st = SipState {
            theta: 1e-5,
            ..SipState::default()
        };
        for _ in 0..1000 {
            st = rk4(&p, &st, 1e-3);
        }
        let expect = 1e-5 * libm::cosh(9.81_f64.sqrt());
        assert!(
            (st.theta - expect).abs() < 1e-3 * expect,
            "{} vs {expect}",
            st.theta
        );
    }

    #[test]
    fn two_impact_formulations_agree() {
        let p = sip();
        let pre = SipState {
            theta_z: -0.3,
            theta: 0.27,
            gamma: 0.3,
            omega: 1.1,
        };
        let az = -0.25;
        let a = landing_alpha(pre.theta, az);
        let (post, i2, b) = impact_about_b(&p, &pre, a, az).unwrap();
        let imp = impact(&p, &pre, a, az).unwrap();
        assert!(
            (post.omega - imp.post.omega).abs() < 1e-10
                && (post.gamma - imp.post.gamma).abs() < 1e-10
        );
        assert!((i2 - imp.post_inertia).norm() < 1e-10 && (b - imp.new_pivot).norm() < 1e-12);
    }
}

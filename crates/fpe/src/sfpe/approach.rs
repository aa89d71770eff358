//! The flight of a COG moving towards its pivot (ω < 0) until it falls away, by the
//! conserved quantities instead of a time integration (ruling of session 3: exact, and
//! RK4 with 20 ms steps stays as the fallback and the test oracle).
//!
//! With T₀ (eq. 21) and k^γ₀ (eq. 23) conserved, the Routh form of [`Sip::rates_at`] gives
//! ω² M_eff(θ) = f(θ) = 2 (T₀ − m g L cos θ) − k₀²/M_γγ(θ) in closed form. Going down from
//! θ₀ the COG either
//! - reaches a turning point θ_min > 0 with f(θ_min) = 0 (ω = 0, it falls back away from
//!   there): the largest root of f below θ₀, by safeguarded Newton (f′ from
//!   [`Sip::mass_matrix_dtheta_sc`]); or
//! - passes over the top (f(0) > 0): the flight is followed through θ = 0 to θ = −ε in the
//!   same chart (the equations hold for θ < 0) and re-expressed with θ ≥ 0 (θ_z + π, the
//!   inertia yawed by π), as the RK4 flight did.
//!
//! The time and Δθ_z follow by the quadrature `flight` uses: t = ∫ dθ/|ω|,
//! Δθ_z = ∫ γ/|ω| dθ over θ = θ_end + (θ₀ − θ_end) s², regular at the turning point.
//! Anything off the two regular cases (f negative at a node, a second turning point
//! within ε past the top, a degenerate M) returns `None` and the caller flies by RK4.

use super::problem::GL8;
use crate::math::sin_cos;
use crate::sip::{Sip, SipState, inertia_yawed_by_pi};

/// How far past the top the flight over it is followed before it counts as falling
/// (rad): small against the steps it is followed by, large against round-off.
const PAST_TOP: f64 = 1e-3;

/// Largest ratio of the time integrand's values over the interval for the quadrature.
const SMOOTH: f64 = 4.0;

/// Longest wait for the fall (s), as the RK4 flight's 75 × 20 ms.
pub(super) const MAX_WAIT: f64 = 1.5;

/// Outcome of the closed-form approach.
pub(super) enum Approach {
    /// The COG falls away from (sip, state) after `wait` seconds.
    Falls(Sip, SipState, f64),
    /// It keeps approaching for longer than [`MAX_WAIT`].
    NotFalling,
}

/// (sin θ, cos θ) at θ = 0 and at θ = −[`PAST_TOP`] as `libm::sincos` gives them
/// (tested), for the two tilts every pass over the top evaluates.
const SC_TOP: (f64, f64) = (0.0, 1.0);
const SC_PAST_TOP: (f64, f64) = (-0.000_999_999_833_333_341_7, 0.999_999_500_000_041_7);

/// tan ε = tan(−(−ε)) as `libm::tan` gives it (tested), ε = [`PAST_TOP`].
const TAN_PAST_TOP: f64 = 0.001_000_000_333_333_466_8;

/// (sin θ, cos θ) and tan θ of a fall's first tilt `theta` (rad): libm's, as constants at
/// θ = ε = [`PAST_TOP`], where every fall past the top starts (the same bits).
pub(super) fn tilt_trig(theta: f64) -> ((f64, f64), f64) {
    if theta == PAST_TOP {
        return ((-SC_PAST_TOP.0, SC_PAST_TOP.1), TAN_PAST_TOP);
    }
    (sin_cos(theta), crate::math::tan(theta))
}

/// f(θ) = ω² M_eff and f′(θ), `None` where M_γγ vanishes.
fn radicand(sip: &Sip, t0: f64, k0: f64, theta: f64) -> Option<(f64, f64)> {
    radicand_sc(sip, t0, k0, sin_cos(theta))
}

/// [`radicand`] from (sin θ, cos θ).
fn radicand_sc(sip: &Sip, t0: f64, k0: f64, (s, c): (f64, f64)) -> Option<(f64, f64)> {
    let m = sip.mass_matrix_sc(s, c);
    let dm = sip.mass_matrix_dtheta_sc(s, c);
    let mgg = m[(1, 1)];
    if mgg.is_nan() || mgg <= 1e-300 {
        return None;
    }
    let e = sip.upright_energy();
    let f = 2.0 * (t0 - e * c) - k0 * k0 / mgg;
    let df = 2.0 * e * s + k0 * k0 * dm[(1, 1)] / (mgg * mgg);
    (f.is_finite() && df.is_finite()).then_some((f, df))
}

/// The largest root of f in [0, θ₀] given f(0) ≤ 0 ≤ f(θ₀): Newton from θ₀, kept in
/// the bracket by bisection.
fn turning_point(sip: &Sip, t0: f64, k0: f64, theta0: f64) -> Option<f64> {
    let (mut lo, mut hi) = (0.0, theta0);
    let mut x = theta0;
    for _ in 0..40 {
        let (f, df) = radicand(sip, t0, k0, x)?;
        if f == 0.0 {
            return Some(x);
        }
        if f > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let newton = x - f / df;
        let next = if newton > lo && newton < hi {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if (next - x).abs() <= 1e-15 * (1.0 + x) {
            return Some(x); // converged (|f| at round-off; f > 0 at every node above it)
        }
        if hi - lo <= 1e-15 * (1.0 + hi) {
            return Some(hi);
        }
        x = next;
    }
    Some(hi)
}

/// The tilt (rad) at which the closed-form flight from `now` (θ ≥ 0, ω < 0, total
/// energy and vertical momentum `(t0, k0)`) begins its fall, without the quadrature of its time: 0 over the top,
/// else the turning point — the θ of [`approach`]'s `Falls` up to the ε past the top.
pub(super) fn fall_tilt(sip: &Sip, now: &SipState, (t0, k0): (f64, f64)) -> Option<f64> {
    if radicand_sc(sip, t0, k0, SC_TOP)?.0 > 0.0 {
        return Some(0.0);
    }
    turning_point(sip, t0, k0, now.theta)
}

/// The closed-form flight from `now` (θ ≥ 0, ω < 0) to the start of the fall; `(t0, k0)`
/// are its total energy and vertical momentum ([`Sip::energy_and_momentum`], J and
/// kg m²/s).
pub(super) fn approach(sip: &Sip, now: &SipState, (t0, k0): (f64, f64)) -> Option<Approach> {
    let (f0, _) = radicand_sc(sip, t0, k0, SC_TOP)?;
    let over_top = f0 > 0.0;
    let end = if over_top {
        if radicand_sc(sip, t0, k0, SC_PAST_TOP)?.0 <= 0.0 {
            return None; // a turning point just past the top: leave it to RK4
        }
        -PAST_TOP
    } else {
        turning_point(sip, t0, k0, now.theta)?
    };
    let d = now.theta - end;
    // The time integrand 2 d s/|ω| at s = 1 (now) and at the nodes: it must stay within
    // a factor [`SMOOTH`] of itself for the 8 nodes to resolve it; a near-circular orbit
    // (a double root of f, the integrand growing like 1/s) or a pass just over the top
    // is left to RK4.
    // Over the top ω ≠ 0 at both ends, so the integrand in θ, 2 d/|ω| = h/s, is the one
    // to keep smooth.
    let edge = 2.0 * d / -now.omega;
    let (mut lo, mut hi) = (edge, edge);
    let (mut dz, mut t) = (0.0, 0.0);
    for &(s, w) in &GL8 {
        let (om, ga) = sip.rates_at(end + d * s * s, t0, k0, -1.0)?;
        if om.is_nan() || om >= 0.0 {
            return None;
        }
        let h = 2.0 * d * s / -om;
        let g = if over_top { h / s } else { h };
        lo = lo.min(g);
        hi = hi.max(g);
        dz += w * h * ga;
        t += w * h;
    }
    if hi.is_nan() || lo.is_nan() || hi > SMOOTH * lo {
        return None;
    }
    if !(t.is_finite() && dz.is_finite()) {
        return None;
    }
    if t > MAX_WAIT {
        return Some(Approach::NotFalling);
    }
    let theta_z = now.theta_z + dz;
    if !over_top {
        let m = sip.mass_matrix(end);
        let st = SipState {
            theta_z,
            theta: end,
            gamma: k0 / m[(1, 1)],
            omega: 0.0,
        };
        return st.is_finite().then_some(Approach::Falls(*sip, st, t));
    }
    let (om, ga) = sip.rates_at_sc(SC_PAST_TOP.0, SC_PAST_TOP.1, t0, k0, -1.0)?; // end = −ε
    let flip = SipState {
        theta_z: theta_z + core::f64::consts::PI,
        theta: -end,
        gamma: ga,
        omega: -om,
    };
    let inertia = inertia_yawed_by_pi(&sip.inertia);
    Some(Approach::Falls(Sip { inertia, ..*sip }, flip, t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulate::rk4;
    use crate::sip::STANDARD_GRAVITY;
    use nalgebra::Matrix3;

    fn sip() -> Sip {
        let i = Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        Sip::new(75.0, 0.98, i, STANDARD_GRAVITY).unwrap()
    }

    /// RK4 with 0.1 ms steps for `t` seconds (the last step shortened): the oracle.
    fn fine(sip: &Sip, st: &SipState, t: f64) -> SipState {
        let dt = 1e-4;
        let n = (t / dt) as u32;
        let mut s = *st;
        for _ in 0..n {
            s = rk4(sip, &s, dt);
        }
        rk4(sip, &s, t - f64::from(n) * dt)
    }

    #[test]
    fn the_tilts_of_a_pass_over_the_top_have_libms_sines() {
        let bits = |(s, c): (f64, f64)| (s.to_bits(), c.to_bits());
        assert_eq!(bits(sin_cos(0.0)), bits(SC_TOP));
        assert_eq!(bits(sin_cos(-PAST_TOP)), bits(SC_PAST_TOP));
        let (sc, t) = tilt_trig(PAST_TOP);
        assert_eq!(bits(sc), bits(sin_cos(PAST_TOP)));
        assert_eq!(t.to_bits(), libm::tan(PAST_TOP).to_bits());
    }

    #[test]
    fn closed_form_approach_matches_fine_rk4() {
        let p = sip();
        // (θ, γ, ω): turning points (slow, spinning) and passes over the top (fast).
        let cases = [
            (0.15, 0.0, -0.3, false),
            (0.2, 0.6, -0.5, false),
            (0.1, -0.4, -0.2, false),
            (0.25, 0.05, -1.4, true),
            (0.3, -0.02, -1.2, true),
            (0.12, 0.3, -1.0, true),
        ];
        for (theta, gamma, omega, top) in cases {
            let now = SipState {
                theta_z: 0.3,
                theta,
                gamma,
                omega,
            };
            let Some(Approach::Falls(sip2, st, t)) =
                approach(&p, &now, p.energy_and_momentum(&now))
            else {
                panic!("{now:?}: no fall");
            };
            let o = fine(&p, &now, t);
            if top {
                // Past the top by ε, re-expressed: θ_z + π, θ ≥ 0, the inertia yawed.
                assert!(o.theta < 0.0 && (o.theta + PAST_TOP).abs() < 1e-7, "{o:?}");
                assert!((st.theta + o.theta).abs() < 1e-7 && (st.omega + o.omega).abs() < 1e-6);
                // Δθ_z to 1e-7 rad: the 8-point quadrature over the yaw-rate peak at the top.
                assert!((st.theta_z - core::f64::consts::PI - o.theta_z).abs() < 1e-6);
                assert!(sip2.inertia != p.inertia);
            } else {
                // At the turning point: ω = 0 there (RK4's ω crosses zero at that time).
                assert!(o.omega.abs() < 1e-5, "{now:?}: ω {} at t = {t}", o.omega);
                assert!((o.theta - st.theta).abs() < 1e-7, "{o:?} vs {st:?}");
                assert!((o.theta_z - st.theta_z).abs() < 1e-6, "{o:?} vs {st:?}");
                assert_eq!(sip2.inertia, p.inertia);
            }
            assert!((o.gamma - st.gamma).abs() < 1e-6, "{o:?} vs {st:?}");
        }
    }

    #[test]
    fn a_slow_approach_never_falls_within_the_wait() {
        // Nearly balanced upright-going motion: the turning point is reached late.
        let p = sip();
        let e = p.upright_energy();
        let theta = 0.1;
        // k₀ = 0 (γ = −M_ωγ ω / M_γγ) and the Routh energy ½ M_eff ω² a hair below
        // m g L (1 − cos θ): it creeps towards the top and turns just short of it.
        let m = p.mass_matrix(theta);
        let meff = m[(0, 0)] - m[(0, 1)] * m[(0, 1)] / m[(1, 1)];
        let omega = -libm::sqrt(2.0 * e * (1.0 - libm::cos(theta)) / meff) * (1.0 - 1e-9);
        let now = SipState {
            theta_z: 0.0,
            theta,
            gamma: -m[(0, 1)] * omega / m[(1, 1)],
            omega,
        };
        // The closed form either sees the wait exceed 1.5 s or leaves this near-double
        // root to RK4; the SFPE says "not falling" either way.
        assert!(!matches!(
            approach(&p, &now, p.energy_and_momentum(&now)),
            Some(Approach::Falls(..))
        ));
        let r = super::super::solve(&p, &now, &super::super::SfpeSettings::default()).unwrap();
        assert_eq!(r.status, super::super::SfpeStatus::NotFalling);
    }
}

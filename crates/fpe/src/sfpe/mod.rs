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

mod approach;
mod bracket;
mod finish;
mod half;
mod newton;
mod planar;
mod problem;
mod start;
mod types;

use nalgebra::Vector2;

use crate::error::{FpeError, Quantity, finite};
use crate::lm::LmStatus;
use crate::math::sqrt;
use crate::sip::{Sip, SipState};
use finish::finish;
use problem::Problem;
pub use types::{SfpeHint, SfpeResult, SfpeSettings, SfpeStatus, SfpeStep};

/// Relative margin below m g L of the total energy for the verdict's EnergyShort before
/// the flight to the fall (covers the 20 ms RK4 fallback's energy drift over ≤ 1.5 s).
const APPROACH_ENERGY_MARGIN: f64 = 1e-3;

/// Runs the SFPE from the state `now` of the SIP `sip` (θ ≥ 0, θ_z towards the COG).
/// A COG moving towards the pivot (ω < 0) is first flown on until it falls away (over
/// the top or back, at most 1.5 s; in closed form by the conserved energy and vertical
/// momentum, see `approach`); that wait is included in `time_to_impact`. Errors only
/// for unusable input; everything else is a status.
pub fn solve(sip: &Sip, now: &SipState, settings: &SfpeSettings) -> Result<SfpeResult, FpeError> {
    solve_with(sip, now, settings, Method::FAST, None)
}

/// [`solve`] warm-started from `hint`, the previous sample's root (ruling of session 3):
/// Newton–Broyden from it when its residual in the new problem is small, else the cold
/// path; the same root to the solver's tolerance, the same statuses. `hint` is updated
/// to this sample's root (or emptied when there is none). Use one hint per stream of
/// consecutive samples; [`SfpeHint::default`] starts cold.
pub fn solve_warm(
    sip: &Sip,
    now: &SipState,
    settings: &SfpeSettings,
    hint: &mut SfpeHint,
) -> Result<SfpeResult, FpeError> {
    solve_with(sip, now, settings, Method::FAST, Some(hint))
}

/// The formulation of sessions 1–2, kept as a test oracle: the approach (ω < 0) flown by
/// RK4 with steps of `rk4_step` seconds (0.02 s then) for at most 1.5 s. Not for use.
#[doc(hidden)]
pub fn solve_reference(
    sip: &Sip,
    now: &SipState,
    settings: &SfpeSettings,
    rk4_step: f64,
) -> Result<SfpeResult, FpeError> {
    let m = Method {
        rk4_step: Some(rk4_step),
        newton: false,
        verdict_only: false,
    };
    solve_with(sip, now, settings, m, None)
}

/// [`solve`] (or [`solve_warm`] with a hint) for the step advisor's verdict, which reads
/// only the status and, for `OneStep`, the landing point and step length: the same
/// status and landing point, bit for bit, without the rest of the step (energies,
/// impulse, the eq. 21–28 re-check; for any status but `OneStep` the step is left at its
/// default, and `max_equation_residual` at 0). `sip` must come from [`Sip::new`] (it is
/// not validated again).
pub(crate) fn solve_for_verdict(
    sip: &Sip,
    now: &SipState,
    settings: &SfpeSettings,
    hint: Option<&mut SfpeHint>,
) -> Result<SfpeResult, FpeError> {
    let m = Method {
        verdict_only: true,
        ..Method::FAST
    };
    solve_with(sip, now, settings, m, hint)
}

/// How to solve: the approach by RK4 (step in s) or in closed form; Newton–Broyden in
/// front of the LM or the LM alone; the whole step or what a verdict reads.
#[derive(Clone, Copy)]
struct Method {
    rk4_step: Option<f64>,
    newton: bool,
    verdict_only: bool,
}

impl Method {
    const FAST: Self = Self {
        rk4_step: None,
        newton: true,
        verdict_only: false,
    };
}

fn solve_with(
    sip: &Sip,
    now: &SipState,
    settings: &SfpeSettings,
    m: Method,
    hint: Option<&mut SfpeHint>,
) -> Result<SfpeResult, FpeError> {
    let rk4_step = m.rk4_step;
    if !m.verdict_only {
        sip.validate()?; // the verdict's SIP is `Sip::new`'s, checked just before
    }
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
        // Moving towards the pivot: fly on until it falls away, over the top or back
        // (closed form, else RK4 20 ms, ≤ 1.5 s), then solve from there; the wait joins
        // time_to_impact.
        let (t0, k0) = sip.energy_and_momentum(now);
        // The energy bound of `solve_falling` before the approach: the flight to the fall
        // conserves T₀ (to round-off in closed form; the RK4 fallback drifts, far less
        // than the margin APPROACH_ENERGY_MARGIN) and does not raise θ (it moves towards
        // the pivot until ω = 0; an RK4 step past that by ≤ ½ θ̈ (20 ms)² ≪ 0.025 rad),
        // so with 2θ a margin short of α_lim the earliest step is not beyond the bound
        // after it either: whatever the approach gives — a fall, NotFalling — the verdict
        // is the planar FPE's. Not with a hint, whose update would differ from the full
        // solve's.
        // Where 2θ is not short of α_lim, the fall starts at the turning point (or, over
        // the top, at θ ≈ 0), which the first part of the closed-form flight gives
        // without its quadrature.
        if m.verdict_only
            && hint.is_none()
            && t0 < sip.upright_energy() * (1.0 - APPROACH_ENERGY_MARGIN)
        {
            let short = settings.alpha_limit(sip.length) - 0.05;
            if 2.0 * now.theta < short
                || approach::fall_tilt(sip, now, (t0, k0)).is_some_and(|th| 2.0 * th < short)
            {
                result.status = SfpeStatus::EnergyShort;
                return Ok(result);
            }
        }
        let closed = match rk4_step {
            None => approach::approach(sip, now, (t0, k0)),
            Some(_) => None,
        };
        let fall = match closed {
            Some(approach::Approach::Falls(sip2, st, wait)) => Some((sip2, st, wait)),
            Some(approach::Approach::NotFalling) => None,
            None => advance_to_fall(sip, now, rk4_step.unwrap_or(0.02)),
        };
        let Some((sip2, st, wait)) = fall else {
            return Ok(result);
        };
        let mut r = solve_falling(&sip2, &st, settings, result, m, hint)?;
        r.step.time_to_impact += wait;
        return Ok(r);
    }
    solve_falling(sip, now, settings, result, m, hint)
}

/// Flies the SIP by RK4 (steps of `dt`, 20 ms by default, ≤ 1.5 s) until it falls away from upright
/// (θ ω > 0): the fallback of [`approach::approach`] and its test oracle. A state with
/// θ < 0 is re-expressed with θ ≥ 0 (θ_z + π, the body inertia yawed by π with it).
fn advance_to_fall(sip: &Sip, now: &SipState, dt: f64) -> Option<(Sip, SipState, f64)> {
    let steps = libm::round(approach::MAX_WAIT / dt).clamp(1.0, 1e7) as u32;
    let mut st = *now;
    for n in 1..=steps {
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
            let inertia = crate::sip::inertia_yawed_by_pi(&sip.inertia);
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
    m: Method,
    hint: Option<&mut SfpeHint>,
) -> Result<SfpeResult, FpeError> {
    let fast = m.newton;
    let rest = SipState {
        theta_z: 0.0,
        ..*now
    };
    let (sc0, tan0) = approach::tilt_trig(now.theta);
    let (t0, k0) = sip.energy_and_momentum_sc(&rest, sc0);
    let p = Problem {
        sip,
        t0,
        k0,
        theta0: now.theta,
        tan0,
        kref: sip.mass * sip.length * sqrt(sip.gravity * sip.length),
    };
    let finish = |x, at, result| finish(&p, now, x, at, result, m.verdict_only);
    let a_lo = 2.0 * now.theta;
    let a_hi = settings.alpha_limit(sip.length);
    let az = settings.max_alpha_z;
    if a_lo >= a_hi {
        result.status = SfpeStatus::BeyondStepBound;
        return Ok(finish(Vector2::new(a_hi, 0.0), None, result));
    }
    // TE⁺ = KE⁺ + m g L cos θ⁻ ≤ KE⁻ + m g L cos θ⁻ = T₀ for every step (the impact only
    // loses energy, §3; the flight conserves it), so r₂₇ ≤ (T₀ − m g L)/(m g L): below
    // −2·tol no step satisfies eq. 27 and no α is found beyond the bound (the earliest
    // step being beyond it is decided above) — the verdict is the planar FPE's whatever
    // the LM would name it. (The full answer still runs the LM
    // for the step and the status it has always given.)
    if m.verdict_only && p.t0 < sip.upright_energy() * (1.0 - 2.0 * settings.lm.tolerance) {
        result.status = SfpeStatus::EnergyShort;
        if let Some(h) = hint {
            h.clear();
        }
        return Ok(result);
    }
    let (lo, hi) = (Vector2::new(a_lo, -az), Vector2::new(a_hi, az));
    let tol = settings.lm.tolerance;
    // Warm start: the caller's previous root, Newton–Broyden from its Jacobian.
    let (mut root, mut warm_from) = (None, None);
    if fast && let Some(h) = hint.as_deref() {
        (root, warm_from) = start::warm(&p, h, lo, hi, &settings.lm);
    }
    let mut a0 = 0.5 * (a_lo + a_hi);
    let mut r_a0 = None; // r(a0, 0) when already evaluated: the LM's first residual
    if root.is_none() {
        match start::cold(&p, lo, hi, &settings.lm, fast) {
            start::Cold::Root(r) => root = Some(r),
            start::Cold::Beyond => {
                result.status = SfpeStatus::BeyondStepBound;
                if let Some(h) = hint {
                    h.clear(); // as after the LM's BeyondStepBound
                }
                return Ok(finish(Vector2::new(a_hi, 0.0), None, result));
            }
            start::Cold::Lm(a, r) => (a0, r_a0) = (a, r),
        }
    }
    if let Some(root) = root {
        result.iterations = root.iterations;
        result.status = SfpeStatus::OneStep;
        let mut r = finish(root.x, root.at.as_ref(), result);
        if !m.verdict_only && r.step.post.omega * r.step.post.theta >= 0.0 {
            r.status = SfpeStatus::NoConvergence; // a root that moves away from upright
        }
        if let Some(h) = hint {
            *h = if r.status == SfpeStatus::OneStep {
                SfpeHint::new(root.x, warm_from, Some(root.jacobian))
            } else {
                SfpeHint::default()
            };
        }
        return Ok(r);
    }
    let (out, at) = start::lm(&p, (a0, r_a0), (lo, hi), &settings.lm, fast);
    result.iterations = out.iterations;
    result.status = match out.status {
        LmStatus::Converged => SfpeStatus::OneStep,
        _ if out.x.x >= a_hi - 1e-9 && out.r.x > tol => SfpeStatus::BeyondStepBound,
        _ if out.x.x <= a_lo + 1e-9 && out.r.x < -tol => SfpeStatus::EnergyShort,
        _ if out.x.y.abs() >= az - 1e-9 => SfpeStatus::MomentumUnbalanced,
        _ => SfpeStatus::NoConvergence,
    };
    let mut r = finish(out.x, at.as_ref(), result);
    if !m.verdict_only
        && r.status == SfpeStatus::OneStep
        && r.step.post.omega * r.step.post.theta >= 0.0
    {
        r.status = SfpeStatus::NoConvergence; // a root that moves away from upright
    }
    if let Some(h) = hint {
        *h = if r.status == SfpeStatus::OneStep {
            SfpeHint::new(out.x, None, None)
        } else {
            SfpeHint::default()
        };
    }
    Ok(r)
}

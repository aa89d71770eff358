//! The answer at the solver's root (or best point): the step, the landing point in the
//! world, the flight time and the eq. 21–28 re-check — or, for the step advisor's
//! verdict, only what decides the status and the landing.

use nalgebra::{Vector2, Vector3};

use super::half::{At, HalfTrig};
use super::problem::{self, Problem};
use super::{SfpeResult, SfpeStatus, SfpeStep};
use crate::impact::new_pivot;
use crate::math::{atan, sin_cos, tan};
use crate::sip::{SipState, rot_z};

/// The sines and cosines of the step at x = (α, α_z) and θ⁻ (rad): those of the root's
/// own residual when it was found in half-angle tangents (`at`), else from the angles
/// by the formulas of [`Problem::eval`] (the same bits).
fn geometry(p: &Problem<'_>, x: &Vector2<f64>, at: Option<&At>) -> (HalfTrig, f64) {
    if let Some(at) = at {
        return (at.trig, atan(at.trig.t).max(p.theta0));
    }
    let ((sa, ca), (sz, cz)) = (sin_cos(x.x), sin_cos(x.y));
    let th = atan(tan(0.5 * x.x) / cz).max(p.theta0);
    let (s, c) = sin_cos(th);
    let t = s / c;
    (
        HalfTrig {
            sa,
            ca,
            sz,
            cz,
            s,
            c,
            t,
        },
        th,
    )
}

/// The landing point (m, world axes) of the step with sines and cosines `g`, θ⁻ = `th`
/// (rad) and θ_z⁻ − θ_z0 = `dz` (rad): the new pivot by the code of [`crate::impact()`],
/// turned to the heading at the impact. Shared by the full answer and the verdict.
fn landing(p: &Problem<'_>, now: &SipState, g: &HalfTrig, dz: f64) -> Vector3<f64> {
    let d = Vector3::new(-g.sa * g.cz, -g.sa * g.sz, g.ca);
    rot_z(now.theta_z + dz) * new_pivot(p.sip.length, 0.0, (g.s, g.c), &d)
}

/// Fills the step at x = (α, α_z): landing point, flight time, energies, residuals. With
/// `verdict_only` ([`super::solve_for_verdict`]) only what decides the status and the
/// landing. `at`: what the root's residual had computed there, if it was found in
/// half-angle tangents.
pub(super) fn finish(
    p: &Problem<'_>,
    now: &SipState,
    x: Vector2<f64>,
    at: Option<&At>,
    mut result: SfpeResult,
    verdict_only: bool,
) -> SfpeResult {
    if verdict_only {
        return finish_verdict(p, now, x, at, result);
    }
    let Some((pre, imp, problem::Trig { s, c, sa, ca, cz })) = p.eval(&x) else {
        result.status = SfpeStatus::NoConvergence;
        return result;
    };
    let (g, th) = geometry(p, &x, at);
    let (dz, t) = p.flight(th);
    let tz = now.theta_z + dz;
    let rot = rot_z(tz);
    let landing = landing(p, now, &g, dz);
    let sip = p.sip;
    let e = sip.upright_energy();
    // Eq. 21–23 re-evaluated at the answer from sin θ⁻, cos θ⁻ (the A1/A2 matrix once).
    let mm = sip.mass_matrix_sc(s, c);
    let u = Vector2::new(pre.omega, pre.gamma);
    let te = imp.kinetic_after + e * c;
    let kref = p.kref;
    let pre_w = SipState { theta_z: tz, ..pre };
    let res = [
        (0.5 * u.dot(&(mm * u)) + e * c - p.t0) / e, // eq. 21
        c * (1.0 - ca) - s * sa * cz,                // eq. 22 (B_z / L)
        ((mm * u).y - p.k0) / kref,                  // eq. 23
        (te - e) / e,                                // eq. 27
        imp.vertical_momentum_after / kref,          // eq. 28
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

/// [`finish`] for the verdict: the status (a root that moves away from upright, or an
/// answer the impact cannot be evaluated at, is `NoConvergence` as in the full answer)
/// and, for `OneStep`, the landing point — the new pivot by the same code as
/// [`crate::impact()`]'s, the sign of ω⁺ from the residual's form of the impact
/// ([`Problem::post_impact`]: ŷ″ = ẑ × r̂_BG, so ω⁺ < 0 heads for upright, the sign of
/// the full answer's ω⁺θ⁺ whatever its ŷ″).
fn finish_verdict(
    p: &Problem<'_>,
    now: &SipState,
    x: Vector2<f64>,
    at: Option<&At>,
    mut result: SfpeResult,
) -> SfpeResult {
    let one_step = result.status == SfpeStatus::OneStep;
    if !one_step && result.status != SfpeStatus::BeyondStepBound {
        return result; // a planar-FPE verdict whatever the step
    }
    let (g, th) = geometry(p, &x, at);
    let l = p.sip.length;
    let heads_up = match at {
        Some(at) => Some(at.heads_up),
        None => {
            let (s, c) = (g.s, g.c);
            let b = (-g.sa * g.cz * l, -g.sa * g.sz * l, g.ca * l);
            p.sip
                .rates_at_sc(s, c, p.t0, p.k0, 1.0)
                .and_then(|(w, gm)| p.post_impact(s, c, w, gm, b))
                .map(|(u, _)| u.x < 0.0)
        }
    };
    match heads_up {
        None => result.status = SfpeStatus::NoConvergence,
        Some(false) if one_step => result.status = SfpeStatus::NoConvergence,
        Some(_) if one_step => {
            let (dz, _) = p.flight(th);
            let landing = landing(p, now, &g, dz);
            result.step.landing = landing;
            result.step.step_length = crate::math::hypot(landing.x, landing.y);
        }
        Some(_) => {}
    }
    result
}

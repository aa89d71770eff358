//! The starts of the solve: warm (the caller's previous root) and cold (eq. 27 along α
//! at α_z = 0, bracketed on [2θ₀, α_lim] and narrowed by Illinois steps, then
//! Newton–Broyden from the last of them), each in its own frame so that their locals
//! are not on the stack under the answer's evaluation (the firmware's tick bound).

use nalgebra::{Matrix2, Vector2};

use super::problem::Problem;
use super::{SfpeHint, bracket, half, newton};
use crate::lm::LmSettings;
use crate::math::{atan, tan};

/// A warm start is tried when the previous root's residual is at most this (‖r‖∞,
/// dimensionless): the new problem is close to the previous one.
const WARM_RESIDUAL: f64 = 0.05;
/// Newton–Broyden iterations allowed from a warm start before the cold path runs.
const WARM_BUDGET: u32 = 6;
/// … and from the cold start, before the LM runs.
const COLD_BUDGET: u32 = 8;
/// Illinois steps along α before the cold Newton–Broyden start (and the LM's start, as
/// sessions 1–2). Fewer (4–5) would save ≈ 0.3k instructions a call, but Newton then
/// lands on the other root of a two-root state more often (223 of 50k random states
/// moved ≥ 1 mm against 38) and agrees less often with the reference's root.
const ILLINOIS: u32 = 6;

/// What the cold start found.
pub(super) enum Cold {
    /// A root inside the box.
    Root(newton::Root),
    /// r₂₇ > tol at α_lim for α_z = 0, ±α_z,max and where eq. 28 vanishes to first
    /// order: BeyondStepBound without the LM.
    Beyond,
    /// Neither: the LM decides, from (α, 0) with r there when already evaluated.
    Lm(f64, Option<Vector2<f64>>),
}

/// The box [lo, hi] and stopping rule for Newton–Broyden with `budget` iterations.
fn search(lo: Vector2<f64>, hi: Vector2<f64>, s: &LmSettings, budget: u32) -> newton::Search {
    newton::Search {
        lo,
        hi,
        tolerance: s.tolerance,
        budget,
    }
}

/// Newton–Broyden from the hint's start (and its Jacobian, else forward differences)
/// when its residual is small: the root and the hint's root it came from.
#[inline(never)]
pub(super) fn warm(
    p: &Problem<'_>,
    h: &SfpeHint,
    lo: Vector2<f64>,
    hi: Vector2<f64>,
    s: &LmSettings,
) -> (Option<newton::Root>, Option<Vector2<f64>>) {
    let res = |x: &Vector2<f64>| p.residual(x);
    let Some(x) = h.start() else {
        return (None, None);
    };
    let r = res(&x);
    if r.amax() <= WARM_RESIDUAL {
        let j = h.jacobian().unwrap_or_else(|| {
            Matrix2::from_columns(&[
                newton::fd_column(res, &x, &r, 0, s.fd_step, hi.x),
                newton::fd_column(res, &x, &r, 1, s.fd_step, hi.y),
            ])
        });
        let root = newton::newton(res, x, r, j, &search(lo, hi, s, WARM_BUDGET));
        return (root, root.and(h.root()));
    }
    (None, None)
}

/// The cold start on the box [lo, hi] (α from 2θ₀ to α_lim, |α_z| ≤ α_z,max); without
/// `fast` (the reference) only the bracket and the LM's start.
#[inline(never)]
pub(super) fn cold(
    p: &Problem<'_>,
    lo: Vector2<f64>,
    hi: Vector2<f64>,
    s: &LmSettings,
    fast: bool,
) -> Cold {
    let (a_lo, a_hi, az) = (lo.x, hi.x, hi.y);
    let (tol, fd) = (s.tolerance, s.fd_step);
    let res = |x: &Vector2<f64>| p.residual(x);
    let r1 = |a: f64| p.residual_planar(a);
    let (r_lo, r_hi) = (r1(a_lo), r1(a_hi));
    if !(r_lo.x.is_finite() && r_hi.x.is_finite()) {
        return Cold::Lm(0.5 * (a_lo + a_hi), None);
    }
    if r_lo.x <= 0.0 {
        return Cold::Lm(a_lo, Some(r_lo));
    }
    if r_hi.x >= 0.0 {
        let x_hi = Vector2::new(a_hi, 0.0);
        let beyond = |z: f64| res(&Vector2::new(a_hi, z.max(-az).min(az))).x > tol;
        if fast
            && r_hi.x > tol
            && beyond(-newton::fd_column(res, &x_hi, &r_hi, 1, fd, az).y.recip() * r_hi.y)
            && beyond(-az)
            && beyond(az)
        {
            return Cold::Beyond;
        }
        return Cold::Lm(a_hi, Some(r_hi));
    }
    if fast && let Some(root) = half_angle(p, (r_lo, r_hi), lo, hi, s) {
        return Cold::Root(root);
    }
    let mut b = bracket::Illinois::new((a_lo, r_lo), (a_hi, r_hi));
    b.run(r1, ILLINOIS);
    if fast {
        let ((a1, r1v), (a2, r2v)) = (b.last, b.previous);
        let x = Vector2::new(a1, 0.0);
        let col0 = (r1v - r2v) / (a1 - a2);
        let col1 = newton::fd_column(res, &x, &r1v, 1, fd, az);
        let j = Matrix2::from_columns(&[col0, col1]);
        if let Some(root) = newton::newton(res, x, r1v, j, &search(lo, hi, s, COLD_BUDGET)) {
            return Cold::Root(root);
        }
    }
    Cold::Lm(b.estimate(), None)
}

/// The cold start's interior search in the half-angle tangents (τ, σ) of `half`: the
/// same steps as the search in (α, α_z) — Illinois along the line σ = 0 (α_z = 0) from
/// the bracket's ends (their residuals `r_ends`, r₂₇ > 0 at 2θ₀ and < 0 at α_lim), then
/// Newton–Broyden from the last Illinois point — on the transcendental-free residual.
/// `None` when Newton gives up; the caller then runs the search in (α, α_z).
fn half_angle(
    p: &Problem<'_>,
    (r_lo, r_hi): (Vector2<f64>, Vector2<f64>),
    lo: Vector2<f64>,
    hi: Vector2<f64>,
    s: &LmSettings,
) -> Option<newton::Root> {
    let ybox = half_box(p, &hi);
    let res = |y: &Vector2<f64>| p.residual_half(y).0;
    let mut b = bracket::Illinois::new((ybox.0.x, r_lo), (ybox.1.x, r_hi));
    b.run(|t| p.residual_planar_half(t), ILLINOIS);
    let ((t1, r1v), (t2, r2v)) = (b.last, b.previous);
    let y = Vector2::new(t1, 0.0);
    let col0 = (r1v - r2v) / (t1 - t2);
    let col1 = newton::fd_column(res, &y, &r1v, 1, s.fd_step, ybox.1.y);
    let j = Matrix2::from_columns(&[col0, col1]);
    newton_half(p, (y, r1v, j), (lo, hi), ybox, s, COLD_BUDGET)
}

/// The box in (τ, σ): [tan θ₀, tan(α_lim/2)] × [−tan(α_z,max/2), tan(α_z,max/2)].
fn half_box(p: &Problem<'_>, hi: &Vector2<f64>) -> (Vector2<f64>, Vector2<f64>) {
    let sig = tan(0.5 * hi.y);
    (
        Vector2::new(p.tan0, -sig),
        Vector2::new(tan(0.5 * hi.x), sig),
    )
}

/// Newton–Broyden in (τ, σ) from `(y, r, j)` (point, residual, Jacobian there) inside
/// `ybox`; the root mapped back to (α, α_z), which must lie in [lo, hi], with its
/// Jacobian in angles and what the finish reads there.
fn newton_half(
    p: &Problem<'_>,
    (y, r, j): (Vector2<f64>, Vector2<f64>, Matrix2<f64>),
    (lo, hi): (Vector2<f64>, Vector2<f64>),
    (ylo, yhi): (Vector2<f64>, Vector2<f64>),
    s: &LmSettings,
    budget: u32,
) -> Option<newton::Root> {
    // The last point evaluated and its ω⁺ sign: at the root when Newton stops there.
    let last = core::cell::Cell::new((Vector2::repeat(f64::NAN), false));
    let res = |y: &Vector2<f64>| {
        let (r, up) = p.residual_half(y);
        last.set((*y, up));
        r
    };
    let root = newton::newton(res, y, r, j, &search(ylo, yhi, s, budget))?;
    let x = Vector2::new(2.0 * atan(root.x.x), 2.0 * atan(root.x.y));
    // The box in angles, as the search in (α, α_z) keeps it (atan may round past it).
    if !(x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y) {
        return None;
    }
    let (y_last, up) = last.get();
    let heads_up = if y_last == root.x {
        up
    } else {
        p.residual_half(&root.x).1 // a start that was already a root
    };
    Some(newton::Root {
        x,
        jacobian: half::jacobian_in_angles(&root.jacobian, &root.x),
        iterations: root.iterations,
        residual: root.residual,
        at: Some(half::At {
            trig: half::HalfTrig::at(&root.x, p.tan0),
            heads_up,
        }),
    })
}

/// Residual below which (‖r‖∞) the LM's iterate is handed to Newton–Broyden.
const HANDOVER: f64 = 1e-3;
/// Newton–Broyden iterations allowed from the LM's iterate before the LM goes on.
const HANDOVER_BUDGET: u32 = 6;

/// The LM's hand-over ([`crate::lm`]'s `handover`): from its iterate x strictly inside
/// the box [lo, hi] with ‖r‖∞ ≤ [`HANDOVER`] and its forward-difference Jacobian `j`
/// (in angles), Newton–Broyden in (τ, σ) to the root the LM is converging to; `None`
/// (the LM goes on as before) when it gives up.
pub(super) fn handover(
    p: &Problem<'_>,
    (x, r, j): (&Vector2<f64>, &Vector2<f64>, &Matrix2<f64>),
    (lo, hi): (Vector2<f64>, Vector2<f64>),
    s: &LmSettings,
) -> Option<newton::Root> {
    let inside = x.x > lo.x && x.x < hi.x && x.y > lo.y && x.y < hi.y;
    if !inside || r.amax() > HANDOVER {
        return None;
    }
    let y = Vector2::new(tan(0.5 * x.x), tan(0.5 * x.y));
    // ∂/∂τ = ∂/∂α · 2/(1+τ²), ∂/∂σ = ∂/∂α_z · 2/(1+σ²) (the chain rule of `half`).
    let (da, dz) = (2.0 / (1.0 + y.x * y.x), 2.0 / (1.0 + y.y * y.y));
    let jy = Matrix2::from_columns(&[j.column(0) * da, j.column(1) * dz]);
    newton_half(
        p,
        (y, *r, jy),
        (lo, hi),
        half_box(p, &hi),
        s,
        HANDOVER_BUDGET,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sfpe::problem::tests::{problem_at, test_sip};

    #[test]
    fn the_half_angle_search_finds_a_root_in_angles() {
        // The root found in (τ, σ) and mapped back to (α, α_z) satisfies eq. 27–28 in
        // the angle form (libm's sines) to the solver's tolerance, inside the box, and
        // agrees with the search in (α, α_z) where both find one (single-root falls).
        let sip = test_sip();
        let s = LmSettings::default();
        let (lo, hi) = (Vector2::new(0.0, -1.0), Vector2::new(1.05, 1.0));
        let mut found = 0;
        for (theta, gamma, omega) in [(0.1, 0.05, 0.7), (0.05, -0.1, 0.9), (0.15, 0.2, 0.5)] {
            let p = problem_at(&sip, theta, gamma, omega);
            let lo = Vector2::new(2.0 * theta, lo.y);
            let ends = (p.residual_planar(lo.x), p.residual_planar(hi.x));
            assert!(
                ends.0.x > 0.0 && ends.1.x < 0.0,
                "({theta}, {gamma}, {omega})"
            );
            let Some(root) = half_angle(&p, ends, lo, hi, &s) else {
                panic!("({theta}, {gamma}, {omega}): no root");
            };
            assert!(p.residual(&root.x).amax() < 1e-10, "{:?}", root.x);
            let mut b = bracket::Illinois::new((lo.x, ends.0), (hi.x, ends.1));
            b.run(|a| p.residual_planar(a), ILLINOIS);
            let x = Vector2::new(b.last.0, 0.0);
            let res = |x: &Vector2<f64>| p.residual(x);
            let j = Matrix2::from_columns(&[
                (b.last.1 - b.previous.1) / (b.last.0 - b.previous.0),
                newton::fd_column(res, &x, &b.last.1, 1, s.fd_step, hi.y),
            ]);
            let old = newton::newton(res, x, b.last.1, j, &search(lo, hi, &s, 20)).unwrap();
            assert!(
                (old.x - root.x).amax() < 1e-9,
                "{:?} vs {:?}",
                old.x,
                root.x
            );
            found += 1;
        }
        assert_eq!(found, 3);
    }
}

//! The starts of the solve: warm (the caller's previous root) and cold (eq. 27 along α
//! at α_z = 0, bracketed on [2θ₀, α_lim] and narrowed by Illinois steps, then
//! Newton–Broyden from the last of them), each in its own frame so that their locals
//! are not on the stack under the answer's evaluation (the firmware's tick bound).

use nalgebra::{Matrix2, Vector2};

use super::problem::Problem;
use super::{SfpeHint, bracket, half, newton};
use crate::lm::LmSettings;
use crate::math::{tan, tan_small};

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
    let mut b = bracket::Illinois::new((a_lo, r_lo), (a_hi, r_hi));
    b.run(r1, ILLINOIS);
    if fast && let Some(root) = newton_tracked(p, &b, lo, hi, s) {
        return Cold::Root(root);
    }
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

/// The residual of eq. 27–28 at a point x = (α, α_z), evaluated in the half-angle
/// tangents y = (tan(α/2), tan(α_z/2)) that are carried along from the point evaluated
/// before (tan((a + δ)/2) = (tan(a/2) + u)/(1 − tan(a/2) u), u = tan(δ/2), a short
/// series for the small steps of Newton and of a forward difference): the search keeps
/// the iterates of the search in angles, each residual without a sine or cosine.
struct Tracked<'p, 'a> {
    p: &'p Problem<'a>,
    /// The last point x, its y and whether the pendulum heads for upright there.
    last: core::cell::Cell<(Vector2<f64>, Vector2<f64>, bool)>,
}

impl<'p, 'a> Tracked<'p, 'a> {
    /// Starts at x with y = (tan(α/2), tan(α_z/2)) known.
    fn new(p: &'p Problem<'a>, x: Vector2<f64>, y: Vector2<f64>) -> Self {
        Self {
            p,
            last: core::cell::Cell::new((x, y, false)),
        }
    }

    /// r(x), dimensionless.
    fn residual(&self, x: &Vector2<f64>) -> Vector2<f64> {
        let (x0, y0, _) = self.last.get();
        let y = Vector2::new(
            tan_half_sum(y0.x, x.x - x0.x),
            tan_half_sum(y0.y, x.y - x0.y),
        );
        let (r, up) = self.p.residual_half(&y);
        self.last.set((*x, y, up));
        r
    }

    /// The root `root` with what the finish reads there (the trig and ω⁺'s sign).
    fn at_root(&self, mut root: newton::Root) -> newton::Root {
        let (x, mut y, mut heads_up) = self.last.get();
        if x != root.x {
            // A start that was already a root (the last point was a forward difference).
            y = Vector2::new(
                tan_half_sum(y.x, root.x.x - x.x),
                tan_half_sum(y.y, root.x.y - x.y),
            );
            heads_up = self.p.residual_half(&y).1;
        }
        root.at = Some(half::At {
            trig: half::HalfTrig::at(&y, self.p.tan0),
            heads_up,
        });
        root
    }
}

/// tan((a + δ)/2) from t = tan(a/2) and δ (rad), by the tangent addition formula.
fn tan_half_sum(t: f64, delta: f64) -> f64 {
    if delta == 0.0 {
        return t;
    }
    let u = tan_small(0.5 * delta);
    (t + u) / (1.0 - t * u)
}

/// The search in angles of the cold start (Newton–Broyden from the last Illinois point,
/// its Jacobian from the Illinois secant and a forward difference in α_z), its
/// residuals [`Tracked`]: the same iterates as in angles, to round-off.
fn newton_tracked(
    p: &Problem<'_>,
    b: &bracket::Illinois,
    lo: Vector2<f64>,
    hi: Vector2<f64>,
    s: &LmSettings,
) -> Option<newton::Root> {
    let ((a1, r1v), (a2, r2v)) = (b.last, b.previous);
    let x = Vector2::new(a1, 0.0);
    let tr = Tracked::new(p, x, Vector2::new(tan(0.5 * a1), 0.0));
    let res = |x: &Vector2<f64>| tr.residual(x);
    let col0 = (r1v - r2v) / (a1 - a2);
    let col1 = newton::fd_column(res, &x, &r1v, 1, s.fd_step, hi.y);
    let j = Matrix2::from_columns(&[col0, col1]);
    let root = newton::newton(res, x, r1v, j, &search(lo, hi, s, COLD_BUDGET))?;
    Some(tr.at_root(root))
}

/// The bounded LM of [`crate::lm`] from (α, 0) = (`a0`, 0) (its residual there when
/// known) on the box, handing over near its root to Newton–Broyden ([`handover`]; the
/// same root, fewer residuals) unless `fast` is off (the reference keeps the LM alone);
/// in its own frame, off the stack of the answer's evaluation. The outcome, and what
/// the finish reads at a root the hand-over found.
#[inline(never)]
pub(super) fn lm(
    p: &Problem<'_>,
    (a0, r_a0): (f64, Option<Vector2<f64>>),
    (lo, hi): (Vector2<f64>, Vector2<f64>),
    s: &LmSettings,
    fast: bool,
) -> (crate::lm::LmOutcome<2>, Option<half::At>) {
    let mut at = None;
    let over = |x: &Vector2<f64>, r: &Vector2<f64>, j: &Matrix2<f64>| {
        let root = handover(p, (x, r, j), (lo, hi), s).filter(|_| fast)?;
        at = root.at;
        Some((root.x, root.residual))
    };
    let res = |x: &Vector2<f64>| p.residual(x);
    let out = crate::lm::solve_from(res, Vector2::new(a0, 0.0), r_a0, lo, hi, s, over);
    (out, at)
}

/// Residual below which (‖r‖∞) the LM's iterate is handed to Newton–Broyden.
const HANDOVER: f64 = 1e-2;
/// Newton–Broyden iterations allowed from the LM's iterate before the LM goes on.
const HANDOVER_BUDGET: u32 = 6;

/// The LM's hand-over ([`crate::lm`]'s `handover`): from its iterate x strictly inside
/// the box [lo, hi] with ‖r‖∞ ≤ [`HANDOVER`] and its forward-difference Jacobian `j`
/// (in angles), Newton–Broyden in (τ, σ) to the root the LM is converging to; `None`
/// (the LM goes on as before) when it gives up.
#[inline(never)]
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
    let tr = Tracked::new(p, *x, Vector2::new(tan(0.5 * x.x), tan(0.5 * x.y)));
    let res = |x: &Vector2<f64>| tr.residual(x);
    let root = newton::newton(res, *x, *r, *j, &search(lo, hi, s, HANDOVER_BUDGET))?;
    Some(tr.at_root(root))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sfpe::problem::tests::{problem_at, test_sip};

    #[test]
    fn the_tracked_search_finds_the_root_of_the_search_in_angles() {
        // The search with residuals in carried half-angle tangents satisfies eq. 27–28
        // in the angle form (libm's sines) to the solver's tolerance, its tangents are
        // libm's at the root, and it finds the root of the search in angles.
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
            let mut b = bracket::Illinois::new((lo.x, ends.0), (hi.x, ends.1));
            b.run(|a| p.residual_planar(a), ILLINOIS);
            let Some(root) = newton_tracked(&p, &b, lo, hi, &s) else {
                panic!("({theta}, {gamma}, {omega}): no root");
            };
            assert!(p.residual(&root.x).amax() < 1e-10, "{:?}", root.x);
            let at = root.at.unwrap();
            let y = Vector2::new(libm::tan(0.5 * root.x.x), libm::tan(0.5 * root.x.y));
            assert!((at.trig.t - half::HalfTrig::at(&y, p.tan0).t).abs() < 1e-13);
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

    #[test]
    fn tan_half_sum_is_the_tangent_of_the_half_sum() {
        // The addition formula with the short series (and libm beyond it) against
        // libm's tan((a + δ)/2) directly, for steps from a forward difference to a
        // Newton jump.
        for k in 0..=200 {
            let a = -1.0 + 2.0 * f64::from(k) / 200.0;
            for d in [1e-7, -3e-4, 0.01, -0.059, 0.061, 0.4, -0.7] {
                let got = tan_half_sum(libm::tan(0.5 * a), d);
                let want = libm::tan(0.5 * (a + d));
                assert!((got - want).abs() <= 4e-16 * want.abs().max(1.0), "{a} {d}");
            }
        }
    }

    #[test]
    fn the_lm_hand_over_keeps_the_lm_root() {
        // The LM alone against the LM handing over to Newton–Broyden near its root, from
        // the LM's start of the cold path (mid-box), on spinning falls from rest in tilt:
        // the same outcome, and where the LM converges the same root to the solver's
        // tolerance (the Newton step is taken only from ‖r‖∞ ≤ 10⁻²).
        let sip = test_sip();
        let s = LmSettings::default();
        let (mut handed, mut converged) = (0, 0);
        for a in 0..10 {
            for g in 0..10 {
                let theta = 0.05 + 0.02 * f64::from(a);
                let p = problem_at(&sip, theta, -5.0 + f64::from(g), 0.3);
                let (lo, hi) = (Vector2::new(2.0 * theta, -1.0), Vector2::new(1.05, 1.0));
                let x0 = Vector2::new(0.5 * (lo.x + hi.x), 0.0);
                let res = |x: &Vector2<f64>| p.residual(x);
                let alone = crate::lm::solve_from(res, x0, None, lo, hi, &s, |_, _, _| None);
                let mut used = false;
                let over = |x: &Vector2<f64>, r: &Vector2<f64>, j: &Matrix2<f64>| {
                    let root = handover(&p, (x, r, j), (lo, hi), &s)?;
                    used = true;
                    Some((root.x, root.residual))
                };
                let with = crate::lm::solve_from(res, x0, None, lo, hi, &s, over);
                handed += usize::from(used);
                if alone.status == crate::lm::LmStatus::Converged {
                    converged += 1;
                    assert_eq!(with.status, alone.status);
                    assert!(
                        (with.x - alone.x).amax() < 1e-9,
                        "{:?} {:?}",
                        with.x,
                        alone.x
                    );
                    assert!(p.residual(&with.x).amax() <= 1e-10);
                }
            }
        }
        assert!(converged > 30 && handed > 30, "{converged} {handed}");
    }
}

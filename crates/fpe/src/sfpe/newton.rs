//! Newton's method with Broyden's ("good") rank-one Jacobian updates for the square
//! system eq. 27–28 in x = (α, α_z) — the fast path in front of the bounded LM of
//! [`crate::lm`]. One residual per iteration after the start; it gives up (and the
//! caller runs the LM from its usual start) as soon as an iterate leaves the box, the
//! residual does not shrink, or the budget is spent, so it never decides a status: it
//! only finds roots inside the box faster.

use nalgebra::{Matrix2, Vector2};

use crate::impact::solve2;

/// A root found by [`newton`].
#[derive(Clone, Copy, Debug)]
pub(super) struct Root {
    /// The root (rad).
    pub(super) x: Vector2<f64>,
    /// The Jacobian estimate there (Broyden-updated), for the next warm start.
    pub(super) jacobian: Matrix2<f64>,
    /// Newton iterations (residuals after the start).
    pub(super) iterations: u32,
    /// The residual there (‖·‖∞ ≤ the tolerance).
    pub(super) residual: Vector2<f64>,
    /// The sines and cosines and the sign of ω⁺ at the root, when it was found in the
    /// half-angle tangents ([`super::half`]).
    pub(super) at: Option<super::half::At>,
}

/// The box [lo, hi] and the stopping rule of the search.
#[derive(Clone, Copy, Debug)]
pub(super) struct Search {
    pub(super) lo: Vector2<f64>,
    pub(super) hi: Vector2<f64>,
    /// Converged when ‖r‖∞ ≤ this (the LM's tolerance).
    pub(super) tolerance: f64,
    /// Most residual evaluations after the start.
    pub(super) budget: u32,
}

fn inside(x: &Vector2<f64>, s: &Search) -> bool {
    x.iter().all(|v| v.is_finite())
        && x.x >= s.lo.x
        && x.x <= s.hi.x
        && x.y >= s.lo.y
        && x.y <= s.hi.y
}

/// Newton–Broyden from `x` with residual `r` = f(x) and Jacobian estimate `j`.
pub(super) fn newton(
    f: impl Fn(&Vector2<f64>) -> Vector2<f64>,
    mut x: Vector2<f64>,
    mut r: Vector2<f64>,
    mut j: Matrix2<f64>,
    s: &Search,
) -> Option<Root> {
    if !inside(&x, s) || !r.iter().all(|v| v.is_finite()) {
        return None;
    }
    let mut iterations = 0;
    while r.amax() > s.tolerance {
        if iterations >= s.budget {
            return None;
        }
        let dx = solve2(&j, &(-r))?;
        let xn = x + dx;
        if !inside(&xn, s) {
            return None;
        }
        let rn = f(&xn);
        iterations += 1;
        if !rn.iter().all(|v| v.is_finite()) || rn.amax() >= r.amax() {
            return None;
        }
        let dd = dx.norm_squared();
        if dd > 0.0 {
            j += (rn - r - j * dx) * dx.transpose() / dd;
        }
        x = xn;
        r = rn;
    }
    Some(Root {
        x,
        jacobian: j,
        iterations,
        residual: r,
        at: None,
    })
}

/// Forward-difference column ∂f/∂x_k at x (step `h`, inwards at the upper bound).
pub(super) fn fd_column(
    f: impl Fn(&Vector2<f64>) -> Vector2<f64>,
    x: &Vector2<f64>,
    r: &Vector2<f64>,
    k: usize,
    h: f64,
    hi: f64,
) -> Vector2<f64> {
    let mut h = h * x[k].abs().max(1.0);
    if x[k] + h > hi {
        h = -h;
    }
    let mut xp = *x;
    xp[k] += h;
    (f(&xp) - r) / h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_the_root_of_a_smooth_system_and_gives_up_outside_the_box() {
        // r = (x² + y − 1.2, x − y² − 0.3): a root near (0.76, 0.62) (by hand: 0.7652…).
        let f = |x: &Vector2<f64>| Vector2::new(x.x * x.x + x.y - 1.2, x.x - x.y * x.y - 0.3);
        let s = Search {
            lo: Vector2::new(0.0, 0.0),
            hi: Vector2::new(2.0, 2.0),
            tolerance: 1e-13,
            budget: 20,
        };
        let x0 = Vector2::new(0.7, 0.6);
        let j0 = Matrix2::new(1.4, 1.0, 1.0, -1.2); // the exact Jacobian at x0
        let root = newton(f, x0, f(&x0), j0, &s).unwrap();
        assert!(f(&root.x).amax() <= 1e-13);
        assert!((root.x.x * root.x.x + root.x.y - 1.2).abs() < 1e-13);
        // The same start in a box that excludes the root: no answer (the LM decides).
        let tight = Search {
            hi: Vector2::new(0.71, 2.0),
            ..s
        };
        assert!(newton(f, x0, f(&x0), j0, &tight).is_none());
    }
}

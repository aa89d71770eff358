//! A bounded Levenberg–Marquardt solver for small square systems r(x) = 0 (Levenberg
//! 1944, Marquardt 1963; Menga 2021 §5 and §8), fixed size, no allocation.
//!
//! Box bounds by projection (each trial point is clamped into the box), a forward-
//! difference Jacobian, Marquardt's diagonal scaling with Nielsen's damping update, and
//! an iteration cap, so the cost is bounded by `max_iterations · (N + 1)` residual
//! evaluations. A residual that is not finite rejects the trial step.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, positive};

/// Settings of the solver, with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LmSettings {
    /// Iteration cap (default 60): the worst-case bound on the work.
    pub max_iterations: u32,
    /// Convergence when ‖r‖∞ ≤ this (default 1e-11, residuals are dimensionless).
    pub tolerance: f64,
    /// Relative forward-difference step for the Jacobian (default 1e-7).
    pub fd_step: f64,
    /// Initial damping λ₀ relative to max diag(JᵀJ) (default 1e-3).
    pub initial_damping: f64,
}

impl Default for LmSettings {
    fn default() -> Self {
        Self {
            max_iterations: 60,
            tolerance: 1e-11,
            fd_step: 1e-7,
            initial_damping: 1e-3,
        }
    }
}

impl LmSettings {
    /// Checks every field; the error names the bad one ([`Quantity::Solver`]).
    pub fn validate(&self) -> Result<(), FpeError> {
        if self.max_iterations == 0 {
            return Err(FpeError::NotPositive(Quantity::Solver));
        }
        positive(self.tolerance, Quantity::Solver)?;
        positive(self.fd_step, Quantity::Solver)?;
        positive(self.initial_damping, Quantity::Solver)?;
        Ok(())
    }
}

/// How the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum LmStatus {
    /// ‖r‖∞ ≤ tolerance.
    Converged,
    /// The iteration cap was reached.
    MaxIterations,
    /// No step reduced the residual any more (a local minimum with r ≠ 0, often on a
    /// bound), or the residual was not finite at the start.
    Stalled,
}

/// The solver's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LmOutcome<const N: usize> {
    /// Last accepted point (inside the box).
    pub x: SVector<f64, N>,
    /// Residual at `x`.
    pub r: SVector<f64, N>,
    /// Iterations used.
    pub iterations: u32,
    /// Why it stopped.
    pub status: LmStatus,
}

/// Solves r(x) = 0 for x in the box [lo, hi] from `x0`.
pub fn solve<const N: usize, F>(
    residual: F,
    x0: SVector<f64, N>,
    lo: SVector<f64, N>,
    hi: SVector<f64, N>,
    s: &LmSettings,
) -> LmOutcome<N>
where
    F: FnMut(&SVector<f64, N>) -> SVector<f64, N>,
{
    solve_from(residual, x0, None, lo, hi, s, |_, _, _| None)
}

/// [`solve`] where the caller may already know r(x0) (`r0`, valid only when `x0` is
/// inside the box): the same iterates, one residual fewer. `handover(x, r, J)` is asked
/// at each iterate (after its Jacobian): a root (x, r) it returns ends the solve as
/// converged; `None` lets the LM go on exactly as without it.
pub(crate) fn solve_from<const N: usize, F, H>(
    mut residual: F,
    x0: SVector<f64, N>,
    r0: Option<SVector<f64, N>>,
    lo: SVector<f64, N>,
    hi: SVector<f64, N>,
    s: &LmSettings,
    mut handover: H,
) -> LmOutcome<N>
where
    F: FnMut(&SVector<f64, N>) -> SVector<f64, N>,
    H: FnMut(
        &SVector<f64, N>,
        &SVector<f64, N>,
        &SMatrix<f64, N, N>,
    ) -> Option<(SVector<f64, N>, SVector<f64, N>)>,
{
    let clamp = |x: SVector<f64, N>| x.zip_zip_map(&lo, &hi, |v, l, h| v.max(l).min(h));
    let finite = |r: &SVector<f64, N>| r.iter().all(|v| v.is_finite());
    let mut x = clamp(x0);
    let mut r = match r0 {
        Some(r0) if x == x0 => r0,
        _ => residual(&x),
    };
    let mut out = LmOutcome {
        x,
        r,
        iterations: 0,
        status: LmStatus::Stalled,
    };
    if !finite(&r) {
        return out;
    }
    let mut cost = r.norm_squared();
    let mut lambda = -1.0;
    let mut nu = 2.0;
    // Cost 8 iterations ago: LM near a root gains orders of magnitude per iteration,
    // so less than a halving over 8 iterations is a stall (a minimum with r ≠ 0).
    let mut history = [f64::INFINITY; 8];
    for it in 0..s.max_iterations {
        out.iterations = it;
        if r.amax() <= s.tolerance {
            out.status = LmStatus::Converged;
            break;
        }
        let slot = it as usize % history.len();
        if cost > 0.5 * history[slot] {
            out.status = LmStatus::Stalled;
            return LmOutcome { x, r, ..out };
        }
        history[slot] = cost;
        // Forward-difference Jacobian, stepping inwards at an upper bound.
        let mut j = SMatrix::<f64, N, N>::zeros();
        for k in 0..N {
            let mut h = s.fd_step * x[k].abs().max(1.0);
            if x[k] + h > hi[k] {
                h = -h;
            }
            let mut xp = x;
            xp[k] += h;
            let rp = residual(&xp);
            if !finite(&rp) {
                out.status = LmStatus::Stalled;
                return LmOutcome { x, r, ..out };
            }
            j.set_column(k, &((rp - r) / h));
        }
        if let Some((xr, rr)) = handover(&x, &r, &j) {
            return LmOutcome {
                x: xr,
                r: rr,
                iterations: it + 1,
                status: LmStatus::Converged,
            };
        }
        let mut jtj = j.transpose() * j;
        let mut g = j.transpose() * r;
        // Active set: a variable on a bound whose descent direction −g points out of
        // the box is held fixed, so the free ones converge at the full LM rate.
        for k in 0..N {
            let out_low = x[k] <= lo[k] && g[k] > 0.0;
            let out_high = x[k] >= hi[k] && g[k] < 0.0;
            if out_low || out_high {
                for m in 0..N {
                    jtj[(k, m)] = 0.0;
                    jtj[(m, k)] = 0.0;
                }
                jtj[(k, k)] = 1.0;
                g[k] = 0.0;
            }
        }
        if lambda < 0.0 {
            lambda = s.initial_damping * jtj.diagonal().amax().max(1e-300);
        }
        let mut accepted = false;
        for _ in 0..12 {
            let mut a = jtj;
            for k in 0..N {
                a[(k, k)] += lambda * jtj[(k, k)].max(1e-12);
            }
            let Some(step) = a.cholesky().map(|c| c.solve(&(-g))) else {
                lambda *= nu;
                nu *= 2.0;
                continue;
            };
            let xn = clamp(x + step);
            let rn = residual(&xn);
            let cn = rn.norm_squared();
            if finite(&rn) && cn < cost {
                // Progress below round-off in x, or a relative gain in the cost below 1e-8:
                // a stationary point (near a root LM gains orders of magnitude per step).
                let tiny_step = (xn - x).amax() <= 1e-14 * (1.0 + x.amax());
                let tiny_gain = cost - cn <= 1e-8 * cost;
                let predicted = cost - (r + j * (xn - x)).norm_squared();
                let rho = if predicted > 0.0 {
                    (cost - cn) / predicted
                } else {
                    0.0
                };
                let t = 2.0 * rho - 1.0;
                lambda *= (1.0_f64 / 3.0).max(1.0 - t * t * t);
                nu = 2.0;
                x = xn;
                r = rn;
                cost = cn;
                accepted = !(tiny_step || tiny_gain);
                break;
            }
            lambda *= nu;
            nu *= 2.0;
        }
        out.x = x;
        out.r = r;
        out.iterations = it + 1;
        if !accepted {
            out.status = if r.amax() <= s.tolerance {
                LmStatus::Converged
            } else {
                LmStatus::Stalled
            };
            return out;
        }
        out.status = LmStatus::MaxIterations;
    }
    if r.amax() <= s.tolerance {
        out.status = LmStatus::Converged;
    }
    out.x = x;
    out.r = r;
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2};

    #[test]
    fn solves_rosenbrock_style_system() {
        // r = (10 (y − x²), 1 − x) has its only root at (1, 1).
        let f = |x: &Vector2<f64>| Vector2::new(10.0 * (x.y - x.x * x.x), 1.0 - x.x);
        let out = solve(
            f,
            Vector2::new(-1.2, 1.0),
            Vector2::new(-5.0, -5.0),
            Vector2::new(5.0, 5.0),
            &LmSettings::default(),
        );
        assert_eq!(out.status, LmStatus::Converged);
        assert!((out.x - Vector2::new(1.0, 1.0)).norm() < 1e-9);
    }

    #[test]
    fn reports_a_root_outside_the_box() {
        // x − 3 = 0 with x ≤ 2: stops on the bound, not converged.
        let out = solve(
            |x: &Vector1<f64>| Vector1::new(x.x - 3.0),
            Vector1::new(0.0),
            Vector1::new(0.0),
            Vector1::new(2.0),
            &LmSettings::default(),
        );
        assert_ne!(out.status, LmStatus::Converged);
        assert!((out.x.x - 2.0).abs() < 1e-12);
    }

    #[test]
    fn survives_nan_residuals() {
        let out = solve(
            |_: &Vector1<f64>| Vector1::new(f64::NAN),
            Vector1::new(0.0),
            Vector1::new(-1.0),
            Vector1::new(1.0),
            &LmSettings::default(),
        );
        assert_eq!(out.status, LmStatus::Stalled);
    }
}

//! A bounded, fixed-size box-constrained QP: min ½ xᵀHx − gᵀx s.t. lo ≤ x ≤ hi, H
//! symmetric positive definite, by a primal active-set method (Nocedal & Wright 2006,
//! Algorithm 16.3, specialised to bounds) with an in-place Cholesky on the masked
//! system. No allocation; the iteration count is capped, and the iterate is feasible
//! after every iteration, so a capped run still returns a step inside the box.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Outcome of a box QP.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxQpReport {
    /// Linear solves performed.
    pub iterations: u32,
    /// Bounds active at the solution.
    pub active: u32,
    /// True when the KKT conditions hold (false: iteration cap hit, iterate still feasible).
    pub converged: bool,
    /// Smallest Cholesky pivot of the first (unconstrained) factorisation: a cheap
    /// measure of how close H is to singular.
    pub min_pivot: f64,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Bound {
    Free,
    Lower,
    Upper,
    Fixed,
}

/// Dot product of two equal-length slices, with four independent accumulators so the
/// additions do not form one serial dependency chain (the Cholesky is latency-bound).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Solves `l y = b` by Cholesky, `l` holding the lower triangle row-major on entry and
/// L on return. Returns y and the smallest pivot L_ii², or None if a pivot is not
/// positive (not positive definite, NaN).
pub(crate) fn cholesky_solve<const N: usize>(
    l: &mut [[f64; N]; N],
    b: &[f64; N],
) -> Option<([f64; N], f64)> {
    let mut min_pivot = f64::INFINITY;
    // Reciprocals of the diagonal: one division per column instead of one per entry.
    let mut inv = [0.0f64; N];
    for j in 0..N {
        let (done, rest) = l.split_at_mut(j + 1);
        let lj = done.last_mut()?;
        let d = lj[j] - dot(&lj[..j], &lj[..j]);
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        min_pivot = min_pivot.min(d);
        let ljj = crate::math::sqrt(d);
        lj[j] = ljj;
        let r = 1.0 / ljj;
        inv[j] = r;
        for li in rest.iter_mut() {
            li[j] = (li[j] - dot(&li[..j], &lj[..j])) * r;
        }
    }
    let mut y = [0.0f64; N];
    for (i, li) in l.iter().enumerate() {
        y[i] = (b[i] - dot(&li[..i], &y[..i])) * inv[i];
    }
    for i in (0..N).rev() {
        let mut s = y[i];
        for (k, lk) in l.iter().enumerate().skip(i + 1) {
            s -= lk[i] * y[k];
        }
        y[i] = s * inv[i];
    }
    Some((y, min_pivot))
}

/// Solves H y = g with the variables in `state` ≠ Free held at `x`.
fn reduced_solve<const N: usize>(
    h: &SMatrix<f64, N, N>,
    g: &SVector<f64, N>,
    x: &SVector<f64, N>,
    state: &[Bound; N],
) -> Option<(SVector<f64, N>, f64)> {
    let mut l = [[0.0f64; N]; N];
    let mut b = [0.0f64; N];
    if state.iter().all(|s| *s == Bound::Free) {
        // Fast path (no bound active): the lower triangle of H and g as they are.
        for (i, row) in l.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate().take(i + 1) {
                *v = h[(i, j)];
            }
            b[i] = g[i];
        }
        let (y, p) = cholesky_solve(&mut l, &b)?;
        return Some((SVector::from(y), p));
    }
    for i in 0..N {
        if state[i] == Bound::Free {
            let mut bi = g[i];
            for (j, v) in l[i].iter_mut().enumerate().take(i + 1) {
                if state[j] == Bound::Free {
                    *v = h[(i, j)];
                }
            }
            for j in 0..N {
                if state[j] != Bound::Free {
                    bi -= h[(i, j)] * x[j];
                }
            }
            b[i] = bi;
        } else {
            l[i][i] = 1.0;
            b[i] = x[i];
        }
    }
    let (y, p) = cholesky_solve(&mut l, &b)?;
    Some((SVector::from(y), p))
}

/// min ½ xᵀHx − gᵀx subject to lo ≤ x ≤ hi (requires lo ≤ hi; an entry with lo = hi is
/// fixed). Writes the minimiser into `x`. `max_iterations` caps the linear solves. If H
/// is not positive definite (NaN, indefinite) `x` is the clamped zero vector and
/// `converged` is false.
pub fn solve_box_qp<const N: usize>(
    h: &SMatrix<f64, N, N>,
    g: &SVector<f64, N>,
    lo: &SVector<f64, N>,
    hi: &SVector<f64, N>,
    max_iterations: u32,
    x: &mut SVector<f64, N>,
) -> BoxQpReport {
    let mut state = [Bound::Free; N];
    for i in 0..N {
        if lo[i] >= hi[i] {
            state[i] = Bound::Fixed;
        }
        x[i] = 0.0f64.clamp(lo[i], hi[i]);
    }
    let Some((y, min_pivot)) = reduced_solve(h, g, x, &state) else {
        return BoxQpReport {
            iterations: 1,
            active: 0,
            converged: false,
            min_pivot: 0.0,
        };
    };
    let inside = (0..N).all(|i| state[i] != Bound::Free || (y[i] >= lo[i] && y[i] <= hi[i]));
    if inside {
        // The unconstrained minimiser is feasible: done in one solve.
        for i in 0..N {
            if state[i] == Bound::Free {
                x[i] = y[i];
            }
        }
        let active = state.iter().filter(|s| **s != Bound::Free).count() as u32;
        return BoxQpReport {
            iterations: 1,
            active,
            converged: true,
            min_pivot,
        };
    }
    // Primal active set from the feasible point clamp(0) with an empty working set: walk
    // toward each sub-problem minimiser, adding the first bound hit; release bounds with
    // negative multipliers one at a time. The first sub-problem is the solve above.
    let scale = 1.0 + g.amax();
    let mut iterations = 1;
    let mut converged = false;
    let mut pending = Some(y);
    loop {
        let y = match pending.take() {
            Some(y) => y,
            None => {
                if iterations >= max_iterations {
                    break;
                }
                iterations += 1;
                match reduced_solve(h, g, x, &state) {
                    Some((y, _)) => y,
                    None => break,
                }
            }
        };
        // Longest feasible step toward y; the first bound hit becomes active.
        let mut alpha = 1.0;
        let mut block = None;
        for i in 0..N {
            if state[i] != Bound::Free {
                continue;
            }
            let d = y[i] - x[i];
            if y[i] < lo[i] && d < 0.0 {
                let a = (lo[i] - x[i]) / d;
                if a < alpha {
                    alpha = a;
                    block = Some((i, Bound::Lower));
                }
            } else if y[i] > hi[i] && d > 0.0 {
                let a = (hi[i] - x[i]) / d;
                if a < alpha {
                    alpha = a;
                    block = Some((i, Bound::Upper));
                }
            }
        }
        let alpha = alpha.max(0.0);
        for i in 0..N {
            if state[i] == Bound::Free {
                x[i] = (x[i] + alpha * (y[i] - x[i])).clamp(lo[i], hi[i]);
            }
        }
        if let Some((i, b)) = block {
            state[i] = b;
            x[i] = if b == Bound::Lower { lo[i] } else { hi[i] };
            continue;
        }
        // Sub-problem optimum reached: release the bound with the most negative multiplier.
        let grad = h * *x - g;
        let mut worst = -1e-10 * scale;
        let mut release = None;
        for i in 0..N {
            let mu = match state[i] {
                Bound::Lower => grad[i],
                Bound::Upper => -grad[i],
                _ => continue,
            };
            if mu < worst {
                worst = mu;
                release = Some(i);
            }
        }
        match release {
            Some(i) => state[i] = Bound::Free,
            None => {
                converged = true;
                break;
            }
        }
    }
    let active = state.iter().filter(|s| **s != Bound::Free).count() as u32;
    BoxQpReport {
        iterations,
        active,
        converged,
        min_pivot,
    }
}

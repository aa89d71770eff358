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

/// Solves A y = b for symmetric positive definite A by an in-place LDLᵀ factorisation
/// (right-looking, no square roots: Golub & Van Loan 2013, Algorithm 4.1.2). `a[j]`
/// holds column j of A on entry (only the rows i ≥ j are read) and column j of L below
/// the diagonal on return. Returns y and the smallest pivot d_j (= L_jj² of the Cholesky
/// factor), or None if a pivot is not positive (not positive definite, NaN).
pub(crate) fn ldl_solve<const N: usize>(
    a: &mut [[f64; N]; N],
    b: &[f64; N],
) -> Option<([f64; N], f64)> {
    let mut min_pivot = f64::INFINITY;
    // Reciprocals of D: one division per column.
    let mut inv = [0.0f64; N];
    for (k, r) in inv.iter_mut().enumerate() {
        let (done, rest) = a.split_at_mut(k + 1);
        let ck = done.last_mut()?;
        let (pivot, below) = ck.split_at_mut(k + 1);
        let d = *pivot.last()?;
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        min_pivot = min_pivot.min(d);
        *r = 1.0 / d;
        // A_ij −= A_ik A_jk / d_k for k < j ≤ i: each trailing column j is an axpy of
        // column k's rows i ≥ j (independent columns, so the updates overlap).
        // `below` starts at row k + 1; trailing column j (offset `j` after k) from row j on.
        for (j, (cj, &ajk)) in rest.iter_mut().zip(below.iter()).enumerate() {
            let l = ajk * *r;
            for (x, &y) in cj.iter_mut().skip(k + 1 + j).zip(below.iter().skip(j)) {
                *x -= y * l;
            }
        }
        for v in below.iter_mut() {
            *v *= *r;
        }
    }
    let mut y = *b;
    // L z = b (unit lower triangular), column by column.
    for (k, ck) in a.iter().enumerate() {
        let (head, tail) = y.split_at_mut(k + 1);
        let yk = *head.last()?;
        for (yi, &l) in tail.iter_mut().zip(ck.iter().skip(k + 1)) {
            *yi -= l * yk;
        }
    }
    for (yi, r) in y.iter_mut().zip(&inv) {
        *yi *= r;
    }
    // Lᵀ x = D⁻¹ z, from the last row up.
    for (k, ck) in a.iter().enumerate().rev() {
        let (head, tail) = y.split_at_mut(k + 1);
        let s = dot(ck.get(k + 1..)?, tail);
        *head.last_mut()? -= s;
    }
    Some((y, min_pivot))
}

/// Solves A y = b (A SPD, `a[j]` = column j) and returns y and the smallest LDLᵀ pivot:
/// the generated straight-line kernel of [`crate::ldl15`] for N = 15 (the IK step's size),
/// [`ldl_solve`] on a copy otherwise. The type test is resolved at compile time.
#[inline]
fn factor_solve<const N: usize>(a: &[[f64; N]; N], b: &[f64; N]) -> Option<([f64; N], f64)> {
    use core::any::Any;
    let a15 = (a as &dyn Any).downcast_ref::<[[f64; 15]; 15]>();
    let b15 = (b as &dyn Any).downcast_ref::<[f64; 15]>();
    if let (Some(a15), Some(b15)) = (a15, b15) {
        let (y15, p) = crate::ldl15::solve(a15, b15)?;
        let mut y = [0.0; N];
        for (o, v) in y.iter_mut().zip(y15) {
            *o = v;
        }
        return Some((y, p));
    }
    let mut l = *a;
    ldl_solve(&mut l, b)
}

/// Solves H y = g with the variables in `state` ≠ Free held at `x`.
#[inline]
fn reduced_solve<const N: usize>(
    h: &SMatrix<f64, N, N>,
    g: &SVector<f64, N>,
    x: &SVector<f64, N>,
    state: &[Bound; N],
) -> Option<(SVector<f64, N>, f64)> {
    // nalgebra stores H column-major: `h.data.0[j]` is column j, as the solvers want.
    if state.iter().all(|s| *s == Bound::Free) {
        let (y, p) = factor_solve(&h.data.0, &g.data.0[0])?;
        return Some((SVector::from(y), p));
    }
    // Held variables: their rows and columns become the identity, their value moves to
    // the right-hand side of the free rows.
    let mut a = h.data.0;
    let [mut b] = g.data.0;
    for (j, (cj, sj)) in a.iter_mut().zip(state).enumerate() {
        if *sj == Bound::Free {
            for (i, (aij, si)) in cj.iter_mut().zip(state).enumerate() {
                if *si != Bound::Free {
                    *aij = if i == j { 1.0 } else { 0.0 };
                }
            }
        } else {
            let xj = x[j];
            for (i, ((aij, si), bi)) in cj.iter_mut().zip(state).zip(b.iter_mut()).enumerate() {
                if *si == Bound::Free {
                    *bi -= *aij * xj;
                }
                *aij = if i == j { 1.0 } else { 0.0 };
            }
        }
    }
    for ((bi, si), xi) in b.iter_mut().zip(state).zip(x.iter()) {
        if *si != Bound::Free {
            *bi = *xi;
        }
    }
    let (y, p) = factor_solve(&a, &b)?;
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

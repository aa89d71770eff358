//! The joint-limited weighted IK step as a QP solved by Clarabel (std only): the same
//! objective as the no_std bounded step, min ½ θ̇ᵀHθ̇ − gᵀθ̇ with lo ≤ θ̇ ≤ hi (H = JᵀWJ + λ²I,
//! g = JᵀWv). It allocates (~once per solve) and costs ~10² µs: for offline and
//! verification use, not for the 1 kHz loop. Fixed variables (lo = hi) become equality
//! rows (zero cone) so the interior stays non-empty.

use alloc::vec::Vec;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{SMatrix, SVector};

use crate::boxqp::BoxQpReport;
use crate::solve::NormalEquations;

/// Solves the box QP with Clarabel into `x`; `converged` is true for `Solved` (or
/// `AlmostSolved`). On failure `x` is the clamped zero vector. `iterations` is
/// Clarabel's interior-point iteration count; `min_pivot` is not computed (∞).
pub fn solve_box_qp_clarabel<const N: usize>(
    h: &SMatrix<f64, N, N>,
    g: &SVector<f64, N>,
    lo: &SVector<f64, N>,
    hi: &SVector<f64, N>,
    x: &mut SVector<f64, N>,
) -> BoxQpReport {
    for i in 0..N {
        x[i] = 0.0f64.clamp(lo[i], hi[i]);
    }
    // Scale the objective so that max |H_ii| = 1 (same minimiser; W spans 1e2…1e9 and
    // Clarabel's tolerances are relative).
    let scale = (0..N).map(|i| h[(i, i)].abs()).fold(0.0f64, f64::max);
    let scale = if scale > 0.0 && scale.is_finite() {
        1.0 / scale
    } else {
        1.0
    };
    // P: upper triangle of H, column-major CSC.
    let (mut colptr, mut rowval, mut nzval) = (Vec::with_capacity(N + 1), Vec::new(), Vec::new());
    colptr.push(0);
    for c in 0..N {
        for r in 0..=c {
            rowval.push(r);
            nzval.push(0.5 * scale * (h[(r, c)] + h[(c, r)]));
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(N, N, colptr, rowval, nzval);
    let q: Vec<f64> = (0..N).map(|i| -scale * g[i]).collect();
    // Rows: equalities for fixed variables first, then x ≤ hi and −x ≤ −lo.
    let fixed: Vec<usize> = (0..N).filter(|&i| lo[i] >= hi[i]).collect();
    let free: Vec<usize> = (0..N).filter(|&i| lo[i] < hi[i]).collect();
    let (mut ri, mut ci, mut vi, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut row = 0;
    for &i in &fixed {
        ri.push(row);
        ci.push(i);
        vi.push(1.0);
        b.push(lo[i]);
        row += 1;
    }
    for &i in &free {
        for (sign, bound) in [(1.0, hi[i]), (-1.0, -lo[i])] {
            if bound.is_finite() {
                ri.push(row);
                ci.push(i);
                vi.push(sign);
                b.push(bound);
                row += 1;
            }
        }
    }
    let a = CscMatrix::new_from_triplets(row, N, ri, ci, vi);
    let mut cones = Vec::new();
    if !fixed.is_empty() {
        cones.push(SupportedConeT::ZeroConeT(fixed.len()));
    }
    if row > fixed.len() {
        cones.push(SupportedConeT::NonnegativeConeT(row - fixed.len()));
    }
    let fail = BoxQpReport {
        iterations: 0,
        active: 0,
        converged: false,
        min_pivot: f64::INFINITY,
    };
    let Ok(settings) = DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-12)
        .tol_gap_rel(1e-12)
        .tol_feas(1e-12)
        .tol_ktratio(1e-10)
        .max_iter(200)
        // H's eigenvalues span ~1e8 (W spans 1e2…1e9): the default 1e-8 static
        // regularisation would be comparable to the smallest one after scaling.
        .static_regularization_constant(1e-14)
        .iterative_refinement_reltol(1e-15)
        .iterative_refinement_abstol(1e-15)
        .build()
    else {
        return fail;
    };
    let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &b, &cones, settings) else {
        return fail;
    };
    solver.solve();
    let ok = matches!(
        solver.solution.status,
        SolverStatus::Solved | SolverStatus::AlmostSolved
    );
    if ok {
        for i in 0..N {
            x[i] = solver
                .solution
                .x
                .get(i)
                .copied()
                .unwrap_or(0.0)
                .clamp(lo[i], hi[i]);
        }
    }
    let active = (0..N)
        .filter(|&i| (x[i] - lo[i]).abs() < 1e-9 || (hi[i] - x[i]).abs() < 1e-9)
        .count() as u32;
    BoxQpReport {
        iterations: solver.info.iterations,
        active,
        converged: ok,
        min_pivot: f64::INFINITY,
    }
}

/// [`crate::IkSolver::step_with`] adapter: the Clarabel QP on the step's normal equations.
pub fn clarabel_step(
    n: &NormalEquations,
    _max_iterations: u32,
    x: &mut SVector<f64, { crate::DOF }>,
) -> BoxQpReport {
    solve_box_qp_clarabel(&n.h, &n.g, &n.lo, &n.hi, x)
}

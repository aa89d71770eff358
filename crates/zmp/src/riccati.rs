//! Fixed-size algebraic Riccati solvers, no_std: the discrete ARE by structure-preserving
//! doubling (for Kajita's augmented system, DESIGN §4) and the continuous ARE by the
//! matrix sign function (for Tedrake's closed form, seed 001 eq. 8.20–8.22).

use nalgebra::{Matrix4, SMatrix, Vector4};
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, positive};
use crate::math;

/// Iteration limits of the Riccati solvers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RiccatiSettings {
    /// Maximum doubling / sign-function iterations (> 0). Each doubling step doubles the
    /// horizon covered, so 64 covers 2⁶⁴ samples.
    pub max_iterations: u32,
    /// Relative change between iterates below which the solver stops (> 0).
    pub tolerance: f64,
    /// Largest accepted relative residual of the Riccati equation at the end (> 0).
    pub max_residual: f64,
}

impl Default for RiccatiSettings {
    /// 64 iterations, tolerance 1e-13, residual 1e-7.
    fn default() -> Self {
        Self {
            max_iterations: 64,
            tolerance: 1e-13,
            max_residual: 1e-7,
        }
    }
}

impl RiccatiSettings {
    /// Checks the fields, naming the bad one.
    pub fn validate(&self) -> Result<(), ZmpError> {
        if self.max_iterations == 0 {
            return Err(ZmpError::InvalidSetting {
                field: "max_iterations",
            });
        }
        positive("tolerance", self.tolerance)?;
        positive("max_residual", self.max_residual)?;
        Ok(())
    }
}

/// A solved Riccati equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiccatiSolution<const D: usize> {
    /// The stabilising solution P (discrete) or S (continuous).
    pub p: SMatrix<f64, D, D>,
    /// Iterations used.
    pub iterations: u32,
    /// Relative residual ‖Riccati(P)‖ / ‖P‖ at the end.
    pub residual: f64,
}

fn rel_change<const D: usize>(new: &SMatrix<f64, D, D>, old: &SMatrix<f64, D, D>) -> f64 {
    let scale = new.norm().max(f64::MIN_POSITIVE);
    (new - old).norm() / scale
}

/// Residual of the DARE P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA, single input.
pub(crate) fn dare_residual(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    p: &Matrix4<f64>,
) -> f64 {
    let pb = p * b;
    let s = r + b.dot(&pb);
    let apb = a.transpose() * pb;
    let rhs = q + a.transpose() * p * a - apb * apb.transpose() / s;
    (rhs - p).norm() / p.norm().max(f64::MIN_POSITIVE)
}

/// Stabilising solution of the discrete ARE
/// P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA for one input (R > 0 scalar), by the
/// structure-preserving doubling algorithm (Chu, Fan, Lin 2005):
/// A₀ = A, G₀ = BR⁻¹Bᵀ, H₀ = Q; W = I + G_kH_k;
/// A_{k+1} = A_kW⁻¹A_k, G_{k+1} = G_k + A_kW⁻¹G_kA_kᵀ, H_{k+1} = H_k + A_kᵀH_kW⁻¹A_k → P.
///
/// Errors: `NonFinite` input, `InvalidSetting { field: "r" }`, `Singular` when W is
/// singular, `NotConverged` when the iterates do not settle within `max_iterations` or
/// the final residual exceeds `max_residual` (e.g. an undetectable or unstabilisable pair).
pub fn solve_dare4(
    a: &Matrix4<f64>,
    b: &Vector4<f64>,
    q: &Matrix4<f64>,
    r: f64,
    settings: &RiccatiSettings,
) -> Result<RiccatiSolution<4>, ZmpError> {
    settings.validate()?;
    positive("r", r)?;
    if !(a
        .iter()
        .chain(b.iter())
        .chain(q.iter())
        .all(|v| v.is_finite()))
    {
        return Err(ZmpError::NonFinite {
            what: "riccati matrices",
        });
    }
    let mut ak = *a;
    let mut gk = b * b.transpose() / r;
    let mut hk = *q;
    let eye = Matrix4::identity();
    for it in 1..=settings.max_iterations {
        let w = eye + gk * hk;
        let lu = w.lu();
        let (Some(wa), Some(wg)) = (lu.solve(&ak), lu.solve(&(gk * ak.transpose()))) else {
            return Err(ZmpError::Singular { what: "I + G H" });
        };
        let h_next = hk + ak.transpose() * hk * wa;
        let g_next = gk + ak * wg;
        let a_next = ak * wa;
        let change = rel_change(&h_next, &hk);
        hk = (h_next + h_next.transpose()) * 0.5;
        gk = (g_next + g_next.transpose()) * 0.5;
        ak = a_next;
        if !hk.iter().all(|v| v.is_finite()) {
            return Err(ZmpError::NotConverged { iterations: it });
        }
        if change <= settings.tolerance {
            let residual = dare_residual(a, b, q, r, &hk);
            if residual <= settings.max_residual {
                return Ok(RiccatiSolution {
                    p: hk,
                    iterations: it,
                    residual,
                });
            }
            return Err(ZmpError::NotConverged { iterations: it });
        }
    }
    Err(ZmpError::NotConverged {
        iterations: settings.max_iterations,
    })
}

/// Stabilising solution S of the continuous ARE with cross term, state dimension 4,
/// input dimension 2: 0 = Q + SA + AᵀS − (SB + N) R⁻¹ (BᵀS + Nᵀ) (seed 001 eq. 8.20–8.22,
/// DESIGN §4 with Q → Q1, R → R1), by the matrix sign function of the Hamiltonian of the
/// reduced problem Ã = A − BR⁻¹Nᵀ, G = BR⁻¹Bᵀ, Q̃ = Q − NR⁻¹Nᵀ with determinant scaling
/// (Byers 1987), S from [W₁₂; W₂₂ + I] S = −[W₁₁ + I; W₂₁] in least squares.
pub fn solve_care4x2(
    a: &Matrix4<f64>,
    b: &SMatrix<f64, 4, 2>,
    q: &Matrix4<f64>,
    n: &SMatrix<f64, 4, 2>,
    r: &SMatrix<f64, 2, 2>,
    settings: &RiccatiSettings,
) -> Result<RiccatiSolution<4>, ZmpError> {
    settings.validate()?;
    let all = a
        .iter()
        .chain(b.iter())
        .chain(q.iter())
        .chain(n.iter())
        .chain(r.iter());
    if !all.clone().all(|v| v.is_finite()) {
        return Err(ZmpError::NonFinite {
            what: "riccati matrices",
        });
    }
    let r_inv = r
        .cholesky()
        .map(|c| c.inverse())
        .ok_or(ZmpError::InvalidSetting { field: "r1" })?;
    let at = a - b * r_inv * n.transpose();
    let g = b * r_inv * b.transpose();
    let qt = q - n * r_inv * n.transpose();
    let mut z = SMatrix::<f64, 8, 8>::zeros();
    z.fixed_view_mut::<4, 4>(0, 0).copy_from(&at);
    z.fixed_view_mut::<4, 4>(0, 4).copy_from(&(-g));
    z.fixed_view_mut::<4, 4>(4, 0).copy_from(&(-qt));
    z.fixed_view_mut::<4, 4>(4, 4).copy_from(&(-at.transpose()));
    let mut iterations = 0;
    loop {
        iterations += 1;
        let lu = z.lu();
        let det = lu.determinant();
        let Some(zi) = lu.try_inverse() else {
            return Err(ZmpError::Singular {
                what: "Hamiltonian (eigenvalue on the imaginary axis)",
            });
        };
        let c = if det.is_finite() && det != 0.0 && iterations < 20 {
            math::pow(math::abs(det), -1.0 / 8.0)
        } else {
            1.0
        };
        let next = (z * c + zi / c) * 0.5;
        let change = rel_change(&next, &z);
        z = next;
        if !z.iter().all(|v| v.is_finite()) {
            return Err(ZmpError::NotConverged { iterations });
        }
        if change <= settings.tolerance.max(1e-10) {
            break;
        }
        if iterations >= settings.max_iterations {
            return Err(ZmpError::NotConverged { iterations });
        }
    }
    let eye = Matrix4::<f64>::identity();
    let mut m = SMatrix::<f64, 8, 4>::zeros();
    m.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&z.fixed_view::<4, 4>(0, 4));
    m.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(z.fixed_view::<4, 4>(4, 4) + eye));
    let mut rhs = SMatrix::<f64, 8, 4>::zeros();
    rhs.fixed_view_mut::<4, 4>(0, 0)
        .copy_from(&(-(z.fixed_view::<4, 4>(0, 0) + eye)));
    rhs.fixed_view_mut::<4, 4>(4, 0)
        .copy_from(&(-z.fixed_view::<4, 4>(4, 0)));
    let mtm = m.transpose() * m;
    let s = mtm
        .cholesky()
        .map(|c| c.solve(&(m.transpose() * rhs)))
        .ok_or(ZmpError::Singular {
            what: "sign-function subspace",
        })?;
    let s = (s + s.transpose()) * 0.5;
    let nb = n.transpose() + b.transpose() * s;
    let res = q + s * a + a.transpose() * s - nb.transpose() * r_inv * nb;
    let residual = res.norm() / s.norm().max(q.norm()).max(f64::MIN_POSITIVE);
    if residual <= settings.max_residual && s.iter().all(|v| v.is_finite()) {
        Ok(RiccatiSolution {
            p: s,
            iterations,
            residual,
        })
    } else {
        Err(ZmpError::NotConverged { iterations })
    }
}

//! Whole-trial CoM tracking (std, faer): the thesis tracks a 60 s ZMP reference at once
//! (seed 001 §8.2.2); here the discretised cost of eq. 8.17–8.19,
//! Σ_k (p_k − p_ref,k)ᵀQ(p_k − p_ref,k) + c̈_kᵀ R c̈_k, over CoM positions c_{−1} … c_M
//! with p_k = c_k − (z_c/g) c̈_k and c̈_k = (c_{k+1} − 2c_k + c_{k−1}) / T², is ONE
//! banded least-squares problem per axis (bandwidth 3), solved through its pentadiagonal
//! normal equations with faer's sparse Cholesky.
//! The start state (c_{−1} = c_0 = c_init, at rest) is imposed by heavily weighted rows.

use alloc::vec;
use alloc::vec::Vec;

use faer::Mat;
use faer::linalg::solvers::Solve;
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, positive};

/// Settings of the whole-trial solve (Q, R per axis as scalars, the thesis' diagonal).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WholeTrialSettings {
    /// Sample time T, s (> 0). Default 0.005.
    pub dt: f64,
    /// CoM height, m (> 0). Default 0.8.
    pub z_c: f64,
    /// Gravity, m/s² (> 0). Default 9.80665.
    pub g: f64,
    /// ZMP-error weight Q, 1/m² (> 0). Default 100 (eq. 8.26).
    pub q: f64,
    /// Acceleration weight R, s⁴/m² (≥ 0). Default 0.01 (eq. 8.26).
    pub r: f64,
}

impl Default for WholeTrialSettings {
    fn default() -> Self {
        Self {
            dt: 0.005,
            z_c: 0.8,
            g: 9.80665,
            q: 100.0,
            r: 0.01,
        }
    }
}

impl WholeTrialSettings {
    /// Checks the fields, naming the bad one.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("dt", self.dt)?;
        positive("z_c", self.z_c)?;
        positive("g", self.g)?;
        positive("q", self.q)?;
        crate::error::non_negative("r", self.r)?;
        Ok(())
    }
}

/// The solved trial: CoM positions and model ZMP at every reference sample (m).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WholeTrial {
    /// CoM c_k, m.
    pub com: Vec<Vector2<f64>>,
    /// Model ZMP p_k = c_k − (z_c/g) c̈_k, m.
    pub zmp: Vec<Vector2<f64>>,
}

/// Solves the whole trial for `reference` (one ZMP sample per `dt`), starting at rest
/// at `com0`. Errors: `NonFinite` reference, `EmptyPlan` for fewer than 3 samples,
/// `SolverFailed` if faer's factorisation fails.
pub fn solve_whole_trial(
    reference: &[Vector2<f64>],
    com0: Vector2<f64>,
    settings: &WholeTrialSettings,
) -> Result<WholeTrial, ZmpError> {
    settings.validate()?;
    let m = reference.len();
    if m < 3 {
        return Err(ZmpError::EmptyPlan);
    }
    if !reference
        .iter()
        .chain(core::iter::once(&com0))
        .all(|p| p.x.is_finite() && p.y.is_finite())
    {
        return Err(ZmpError::NonFinite { what: "reference" });
    }
    let t2 = settings.dt * settings.dt;
    let kz = settings.z_c / settings.g;
    let (wq, wr) = (libm::sqrt(settings.q), libm::sqrt(settings.r));
    let w_start = 1e4 * wq.max(1.0);
    // Column j ↔ c_{j−1}; n = m + 2 unknowns. Each least-squares row touches three
    // consecutive columns, so the normal matrix AᵀA is pentadiagonal: accumulate its band
    // and Aᵀb, then factor it with faer's sparse Cholesky (O(n), ~1 ms per 60 s trial).
    let n = m + 2;
    let mut band = vec![[0.0f64; 3]; n]; // band[j][d] = (AᵀA)[j + d][j]
    let mut atb = Mat::<f64>::zeros(n, 2);
    let mut add_row = |lo: usize, vals: [f64; 3], rhs: Vector2<f64>| {
        for (a, va) in vals.iter().enumerate() {
            for (b, vb) in vals.iter().enumerate().skip(a) {
                band[lo + a][b - a] += va * vb;
            }
            atb[(lo + a, 0)] += va * rhs.x;
            atb[(lo + a, 1)] += va * rhs.y;
        }
    };
    for (k, p) in reference.iter().enumerate() {
        // p_k = c_k − kz (c_{k+1} − 2c_k + c_{k−1}) / T², weighted by √Q.
        let zmp_row = [-wq * kz / t2, wq * (1.0 + 2.0 * kz / t2), -wq * kz / t2];
        add_row(k, zmp_row, p * wq);
        if wr > 0.0 {
            add_row(k, [wr / t2, -2.0 * wr / t2, wr / t2], Vector2::zeros());
        }
    }
    // Start at rest: c_{−1} = c_0 = c_init, heavily weighted.
    add_row(0, [w_start, 0.0, 0.0], com0 * w_start);
    add_row(1, [w_start, 0.0, 0.0], com0 * w_start);
    let mut trip = Vec::with_capacity(3 * n);
    for (j, b) in band.iter().enumerate() {
        for (d, v) in b.iter().enumerate() {
            if j + d < n && *v != 0.0 {
                trip.push(Triplet::new(j + d, j, *v));
            }
        }
    }
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &trip)
        .map_err(|_| ZmpError::SolverFailed)?;
    let llt = a
        .sp_cholesky(faer::Side::Lower)
        .map_err(|_| ZmpError::SolverFailed)?;
    let mut rhs = atb;
    llt.solve_in_place(rhs.as_mut());
    let c = |j: usize| Vector2::new(rhs[(j, 0)], rhs[(j, 1)]);
    let com: Vec<_> = (0..m).map(|k| c(k + 1)).collect();
    let zmp: Vec<_> = (0..m)
        .map(|k| c(k + 1) - (c(k + 2) - c(k + 1) * 2.0 + c(k)) * (kz / t2))
        .collect();
    if com.iter().any(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(ZmpError::SolverFailed);
    }
    Ok(WholeTrial { com, zmp })
}

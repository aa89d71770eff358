//! Linear ZMP model-predictive control with the ZMP constrained inside the support
//! polygons (Wieber 2006), std + clarabel — the guarantee preview control cannot give.
//!
//! Per axis the cart-table with jerk input (eq. 3.27–3.33) at the MPC period T gives the
//! predicted ZMPs over N samples P = P_ps x̂ + P_pu U (Wieber 2006 eq. 7–8). Each tick
//! solves min_U ½ Q‖P − P_ref‖² + ½ R‖U‖² subject to n_iᵀ [P_x(k), P_y(k)] ≤ d_i − margin
//! for every half-plane of the support polygon at sample k (both axes at once, so
//! rotated feet are exact), and applies the first jerk.

use alloc::vec;
use alloc::vec::Vec;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::cart_table::{CartTable, DiscreteCartTable};
use crate::error::{ZmpError, non_negative, positive};
use crate::foot::SupportPolygon;

/// Settings of the MPC.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcSettings {
    /// MPC sample time T, s (> 0). Default 0.05 (32 samples over 1.6 s).
    pub dt: f64,
    /// Number of horizon samples N (≥ 1). Default 32 (1.6 s at 0.05 s).
    pub horizon: usize,
    /// CoM height, m (> 0). Default 0.8.
    pub z_c: f64,
    /// Gravity, m/s² (> 0). Default 9.80665.
    pub g: f64,
    /// ZMP-tracking weight Q, 1/m² (> 0). Default 1.
    pub q: f64,
    /// Jerk weight R, s⁶/m² (> 0). Default 1e-6.
    pub r: f64,
    /// Safety margin inside the polygon border, m (≥ 0). Default 0.
    pub margin: f64,
}

impl Default for MpcSettings {
    fn default() -> Self {
        Self {
            dt: 0.05,
            horizon: 32,
            z_c: 0.8,
            g: 9.80665,
            q: 1.0,
            r: 1e-6,
            margin: 0.0,
        }
    }
}

impl MpcSettings {
    /// Checks the fields, naming the bad one.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("dt", self.dt)?;
        if self.horizon == 0 || self.horizon > 10_000 {
            return Err(ZmpError::InvalidSetting { field: "horizon" });
        }
        positive("z_c", self.z_c)?;
        positive("g", self.g)?;
        positive("q", self.q)?;
        positive("r", self.r)?;
        non_negative("margin", self.margin)?;
        Ok(())
    }
}

/// One MPC tick's result.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MpcStep {
    /// Jerk to apply over the next period, m/s³.
    pub jerk: Vector2<f64>,
    /// Predicted ZMP at the next sample, m.
    pub next_zmp: Vector2<f64>,
}

/// The MPC: prediction matrices built once; one QP per tick.
#[derive(Clone, Debug)]
pub struct ZmpMpc {
    settings: MpcSettings,
    model: DiscreteCartTable,
    /// P_ps rows (N × 3) and P_pu (N × N, lower triangular), row-major.
    pps: Vec<[f64; 3]>,
    ppu: Vec<f64>,
    hessian: CscMatrix<f64>,
}

impl ZmpMpc {
    /// Builds the prediction matrices and the constant Hessian.
    pub fn new(settings: &MpcSettings) -> Result<Self, ZmpError> {
        settings.validate()?;
        let model = CartTable {
            z_c: settings.z_c,
            g: settings.g,
        }
        .discrete(settings.dt)?;
        let n = settings.horizon;
        let (t, kz) = (settings.dt, settings.z_c / settings.g);
        // Wieber 2006 eq. 8: Z_{k+1..k+N}, rows i = 1..N.
        let mut pps = Vec::with_capacity(n);
        let mut ppu = vec![0.0; n * n];
        for i in 1..=n {
            let fi = i as f64;
            pps.push([1.0, fi * t, fi * fi * t * t / 2.0 - kz]);
            for j in 1..=i {
                let d = (i - j) as f64;
                ppu[(i - 1) * n + (j - 1)] =
                    (1.0 + 3.0 * d + 3.0 * d * d) * t * t * t / 6.0 - t * kz;
            }
        }
        // H = Q P_puᵀP_pu + R I per axis (block diagonal), upper triangle in CSC.
        let (mut ri, mut ci, mut vi) = (Vec::new(), Vec::new(), Vec::new());
        for a in 0..n {
            for b in a..n {
                let mut h: f64 =
                    (b..n).map(|k| ppu[k * n + a] * ppu[k * n + b]).sum::<f64>() * settings.q;
                if a == b {
                    h += settings.r;
                }
                for axis in 0..2 {
                    ri.push(axis * n + a);
                    ci.push(axis * n + b);
                    vi.push(h);
                }
            }
        }
        let hessian = CscMatrix::new_from_triplets(2 * n, 2 * n, ri, ci, vi);
        Ok(Self {
            settings: *settings,
            model,
            pps,
            ppu,
            hessian,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &MpcSettings {
        &self.settings
    }

    /// The discrete model the MPC predicts with (advance your plant with it).
    #[must_use]
    pub fn model(&self) -> &DiscreteCartTable {
        &self.model
    }

    /// One tick: state `x` = [[c, ċ, c̈] for x, for y], references p_ref(k+1 … k+N) and
    /// the support polygon at each of those samples. `SolverFailed` when the QP is
    /// infeasible (e.g. a reference polygon the ZMP cannot reach in time).
    pub fn solve(
        &self,
        x: &[Vector3<f64>; 2],
        refs: &[Vector2<f64>],
        polygons: &[SupportPolygon],
    ) -> Result<MpcStep, ZmpError> {
        let n = self.settings.horizon;
        if refs.len() < n || polygons.len() < n {
            return Err(ZmpError::BufferTooSmall {
                needed: n,
                got: refs.len().min(polygons.len()),
            });
        }
        if !x.iter().flat_map(|v| v.iter()).all(|v| v.is_finite())
            || !refs.iter().all(|p| p.x.is_finite() && p.y.is_finite())
        {
            return Err(ZmpError::NonFinite { what: "mpc input" });
        }
        // Free response f = P_ps x̂ per axis.
        let free: Vec<Vector2<f64>> = self
            .pps
            .iter()
            .map(|r| {
                Vector2::new(
                    r[0] * x[0][0] + r[1] * x[0][1] + r[2] * x[0][2],
                    r[0] * x[1][0] + r[1] * x[1][1] + r[2] * x[1][2],
                )
            })
            .collect();
        // Gradient Q P_puᵀ (f − P_ref).
        let mut q = vec![0.0; 2 * n];
        for j in 0..n {
            for k in j..n {
                let w = self.ppu[k * n + j] * self.settings.q;
                q[j] += w * (free[k].x - refs[k].x);
                q[n + j] += w * (free[k].y - refs[k].y);
            }
        }
        // Constraints n·(f_k + P_pu,k U) ≤ d − margin.
        let (mut ri, mut ci, mut vi, mut b) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut planes = [(Vector2::zeros(), 0.0); 8];
        for (k, poly) in polygons.iter().take(n).enumerate() {
            let m = poly.half_planes(&mut planes)?;
            for (normal, d) in planes.iter().take(m) {
                let row = b.len();
                for j in 0..=k {
                    let p = self.ppu[k * n + j];
                    ri.push(row);
                    ci.push(j);
                    vi.push(normal.x * p);
                    ri.push(row);
                    ci.push(n + j);
                    vi.push(normal.y * p);
                }
                b.push(d - self.settings.margin - normal.dot(&free[k]));
            }
        }
        let a = CscMatrix::new_from_triplets(b.len(), 2 * n, ri, ci, vi);
        let cones = [SupportedConeT::NonnegativeConeT(b.len())];
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .build()
            .map_err(|_| ZmpError::SolverFailed)?;
        let mut solver = DefaultSolver::new(&self.hessian, &q, &a, &b, &cones, settings)
            .map_err(|_| ZmpError::SolverFailed)?;
        solver.solve();
        if !matches!(
            solver.solution.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            return Err(ZmpError::SolverFailed);
        }
        let u = &solver.solution.x;
        let (ux, uy) = (
            u.first().copied().unwrap_or(0.0),
            u.get(n).copied().unwrap_or(0.0),
        );
        let p0 = self.ppu.first().copied().unwrap_or(0.0);
        let f0 = free.first().copied().unwrap_or_default();
        Ok(MpcStep {
            jerk: Vector2::new(ux, uy),
            next_zmp: f0 + Vector2::new(ux, uy) * p0,
        })
    }
}

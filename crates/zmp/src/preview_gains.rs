//! Gains of Kajita's preview controller (seed 001 eq. 3.27–3.35; Kajita 2003,
//! Katayama 1985), from the augmented incremental system written out in DESIGN §4.

use nalgebra::{Matrix3, Matrix4, RowVector3, Vector4};
use serde::{Deserialize, Serialize};

use crate::cart_table::{CartTable, DiscreteCartTable};
use crate::error::{ZmpError, positive};
use crate::riccati::{RiccatiSettings, solve_dare4};

/// Settings of the preview controller. Defaults are the reference scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PreviewSettings {
    /// Sample time T, s (> 0). Default 0.005.
    pub dt: f64,
    /// CoM height z_c, m (> 0). Default 0.8 (Kajita 2003 used 0.814).
    pub z_c: f64,
    /// Gravity g, m/s² (> 0). Default 9.80665.
    pub g: f64,
    /// Weight Q_e on the ZMP error, 1/m² (> 0, eq. 3.34). Default 1.
    pub q_e: f64,
    /// Weight Q_x on the incremental state Δx (symmetric, ≥ 0, eq. 3.34). Default 0.
    pub q_x: Matrix3<f64>,
    /// Weight R on the jerk increment Δu (> 0, eq. 3.34). Default 1e-6.
    pub r: f64,
    /// Riccati solver limits.
    pub riccati: RiccatiSettings,
}

impl Default for PreviewSettings {
    fn default() -> Self {
        Self {
            dt: 0.005,
            z_c: 0.8,
            g: 9.80665,
            q_e: 1.0,
            q_x: Matrix3::zeros(),
            r: 1e-6,
            riccati: RiccatiSettings::default(),
        }
    }
}

impl PreviewSettings {
    /// Checks every field, naming the bad one (`q_x` must be symmetric with
    /// non-negative eigenvalues).
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("dt", self.dt)?;
        positive("z_c", self.z_c)?;
        positive("g", self.g)?;
        positive("q_e", self.q_e)?;
        positive("r", self.r)?;
        let qx = &self.q_x;
        let scale = qx.norm();
        if !qx.iter().all(|v| v.is_finite())
            || (qx - qx.transpose()).norm() > 1e-12 * scale.max(1.0)
            || qx.symmetric_eigenvalues().min() < -1e-12 * scale.max(1.0)
        {
            return Err(ZmpError::InvalidSetting { field: "q_x" });
        }
        self.riccati.validate()
    }

    /// The cart-table model these settings describe, discretised (eq. 3.27–3.33).
    pub fn model(&self) -> Result<DiscreteCartTable, ZmpError> {
        CartTable {
            z_c: self.z_c,
            g: self.g,
        }
        .discrete(self.dt)
    }
}

/// State-feedback part of the preview gains, eq. 3.35.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeedbackGains {
    /// Integral gain G_i on Σe, 1/(m·s³)·m = 1/s³.
    pub gi: f64,
    /// State gain G_x on [x, ẋ, ẍ].
    pub gx: RowVector3<f64>,
    /// Doubling iterations the DARE took.
    pub iterations: u32,
}

/// The augmented system of DESIGN §4: Ã = [[1, CA], [0, A]], B̃ = [CB; B],
/// Ĩ = [1, 0, 0, 0]ᵀ, F̃ = [CA; A] (4×3), Q̃ = diag(Q_e, Q_x).
pub(crate) struct Augmented {
    pub(crate) a: Matrix4<f64>,
    pub(crate) b: Vector4<f64>,
    pub(crate) f: nalgebra::Matrix4x3<f64>,
    pub(crate) q: Matrix4<f64>,
}

pub(crate) fn augmented(m: &DiscreteCartTable, q_e: f64, q_x: &Matrix3<f64>) -> Augmented {
    let ca = m.c * m.a;
    let mut a = Matrix4::zeros();
    a[(0, 0)] = 1.0;
    a.fixed_view_mut::<1, 3>(0, 1).copy_from(&ca);
    a.fixed_view_mut::<3, 3>(1, 1).copy_from(&m.a);
    let b = Vector4::new((m.c * m.b)[0], m.b[0], m.b[1], m.b[2]);
    let mut f = nalgebra::Matrix4x3::zeros();
    f.fixed_view_mut::<1, 3>(0, 0).copy_from(&ca);
    f.fixed_view_mut::<3, 3>(1, 0).copy_from(&m.a);
    let mut q = Matrix4::zeros();
    q[(0, 0)] = q_e;
    q.fixed_view_mut::<3, 3>(1, 1).copy_from(q_x);
    Augmented { a, b, f, q }
}

/// Solves the gains for `settings` and writes the preview gains G_p(1..N_L) into `gp`
/// (N_L = `gp.len()`); returns G_i and G_x.
///
/// DESIGN §4: P from the DARE of (Ã, B̃, Q̃, R); S = (R + B̃ᵀPB̃)⁻¹; G_i = S B̃ᵀPĨ;
/// G_x = S B̃ᵀPF̃; A_c = Ã − B̃ S B̃ᵀPÃ; X_1 = −A_cᵀPĨ, G_p(1) = −G_i,
/// G_p(j) = S B̃ᵀX_{j−1}, X_j = A_cᵀX_{j−1}. Off the hot path: O(N_L) after the DARE.
pub fn solve_gains(settings: &PreviewSettings, gp: &mut [f64]) -> Result<FeedbackGains, ZmpError> {
    settings.validate()?;
    let model = settings.model()?;
    let aug = augmented(&model, settings.q_e, &settings.q_x);
    let sol = solve_dare4(&aug.a, &aug.b, &aug.q, settings.r, &settings.riccati)?;
    let p = sol.p;
    let pb = p * aug.b;
    let s = 1.0 / (settings.r + aug.b.dot(&pb));
    let bp = pb.transpose(); // B̃ᵀP (P symmetric)
    let gi = s * bp[0];
    let gx = (bp * aug.f) * s;
    let ac = aug.a - aug.b * ((bp * aug.a) * s);
    let act = ac.transpose();
    let mut x = -(act * p.column(0));
    for (j, g) in gp.iter_mut().enumerate() {
        if j == 0 {
            *g = -gi;
        } else {
            *g = s * aug.b.dot(&x);
            x = act * x;
        }
    }
    if !(gi.is_finite() && gx.iter().all(|v| v.is_finite()) && gp.iter().all(|v| v.is_finite())) {
        return Err(ZmpError::NotConverged {
            iterations: sol.iterations,
        });
    }
    Ok(FeedbackGains {
        gi,
        gx,
        iterations: sol.iterations,
    })
}

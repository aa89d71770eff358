//! Tedrake's closed-form continuous ZMP LQR (Tedrake et al. 2015; seed 001 eq.
//! 8.13–8.25, written out in DESIGN §4 because the seed's copy is garbled).
//!
//! State x = [c_x, c_y, ċ_x, ċ_y] (eq. 8.15), input u = c̈, ZMP y = Cx + Du with
//! D = −(z_c/g) I (eq. 8.14 with constant height). For a piecewise-polynomial reference
//! y_d on [t_0, t_f], held at y_d(t_f) afterwards, the optimal controller is
//! u* = K1 x̄ + k2(t) (eq. 8.23) with x̄ = x − [y_d(t_f); 0].
//!
//! Requirements (checked, each an error naming the field): z_c > 0, g > 0, Q symmetric
//! positive definite, R symmetric positive **semi**definite, and R1 = R + DᵀQD positive
//! definite — which holds for any R ≥ 0 because D is invertible, so R = 0 and tiny R
//! work (the cost then penalises only ZMP error).

use nalgebra::{Matrix2, Matrix4, SMatrix, SVector, Vector2, Vector4};
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, positive};
use crate::expm::expm;
use crate::plan::PolySegment;
use crate::riccati::{RiccatiSettings, solve_care4x2};

type M42 = SMatrix<f64, 4, 2>;
type M24 = SMatrix<f64, 2, 4>;
type M8 = SMatrix<f64, 8, 8>;
type M82 = SMatrix<f64, 8, 2>;
/// The stacked state z = [x̄; s2] of the closed form (8 entries).
pub type Vector8 = SVector<f64, 8>;

/// Settings of the closed-form LQR. Defaults: the thesis gains (eq. 8.26).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedFormSettings {
    /// CoM height z_c, m (> 0). Default 0.8.
    pub z_c: f64,
    /// Gravity g, m/s² (> 0). Default 9.80665.
    pub g: f64,
    /// ZMP-error weight Q, 1/m² (2×2, symmetric positive definite). Default 100 I.
    pub q: Matrix2<f64>,
    /// Acceleration weight R, s⁴/m² (2×2, symmetric ≥ 0). Default 0.01 I.
    pub r: Matrix2<f64>,
    /// Limits of the CARE solver.
    pub riccati: RiccatiSettings,
}

impl Default for ClosedFormSettings {
    fn default() -> Self {
        Self {
            z_c: 0.8,
            g: 9.80665,
            q: Matrix2::identity() * 100.0,
            r: Matrix2::identity() * 0.01,
            riccati: RiccatiSettings::default(),
        }
    }
}

fn symmetric(m: &Matrix2<f64>) -> bool {
    m.iter().all(|v| v.is_finite()) && (m[(0, 1)] - m[(1, 0)]).abs() <= 1e-12 * m.norm().max(1.0)
}

impl ClosedFormSettings {
    /// Checks the requirements listed in the module docs, naming the bad field.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("z_c", self.z_c)?;
        positive("g", self.g)?;
        if !symmetric(&self.q) || self.q.cholesky().is_none() {
            return Err(ZmpError::InvalidSetting { field: "q" });
        }
        if !symmetric(&self.r)
            || self.r.symmetric_eigenvalues().min() < -1e-12 * self.r.norm().max(1.0)
        {
            return Err(ZmpError::InvalidSetting { field: "r" });
        }
        self.riccati.validate()
    }
}

/// The solved LQR: S1, K1 and the stacked system of DESIGN §4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedFormLqr {
    settings: ClosedFormSettings,
    /// S1, the CARE solution (eq. 8.20).
    pub s1: Matrix4<f64>,
    /// K1 = −R1⁻¹ N_B (eq. 8.23), 2×4.
    pub k1: M24,
    b: M42,
    d: Matrix2<f64>,
    r1_inv: Matrix2<f64>,
    /// A_cl = A + B K1.
    a_cl: Matrix4<f64>,
    az: M8,
    az_inv: M8,
    bz: M82,
}

/// Coefficients of one segment: z(τ) = e^{A_z τ} a + Σ_i b_i τ^i (eq. 8.25).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
pub struct SegmentSolution {
    /// Segment start t_j, s.
    pub t0: f64,
    /// Segment duration, s.
    pub duration: f64,
    /// a_j = [x̄(t_j) − b_0^x; α_j].
    pub a: Vector8,
    /// b_{j,0…3}.
    pub b: [Vector8; 4],
    /// ȳ coefficients c_{j,0…3} (reference minus y_d(t_f)), m/s^i.
    pub ybar: [Vector2<f64>; 4],
}

impl ClosedFormLqr {
    /// Solves S1 from the CARE 0 = Q1 + S1A + AᵀS1 − N_BᵀR1⁻¹N_B and builds K1, A2, B2
    /// and the stacked system (DESIGN §4).
    pub fn new(settings: &ClosedFormSettings) -> Result<Self, ZmpError> {
        settings.validate()?;
        let (q, r) = (settings.q, settings.r);
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        let mut b = M42::zeros();
        b[(2, 0)] = 1.0;
        b[(3, 1)] = 1.0;
        let mut c = M24::zeros();
        c[(0, 0)] = 1.0;
        c[(1, 1)] = 1.0;
        let d = Matrix2::identity() * (-settings.z_c / settings.g);
        let q1 = c.transpose() * q * c;
        let n = c.transpose() * q * d;
        let r1 = r + d.transpose() * q * d;
        let r1_inv = r1
            .cholesky()
            .map(|ch| ch.inverse())
            .ok_or(ZmpError::InvalidSetting { field: "r1" })?;
        let s1 = solve_care4x2(&a, &b, &q1, &n, &r1, &settings.riccati)?.p;
        let nb = n.transpose() + b.transpose() * s1;
        let k1 = -(r1_inv * nb);
        let a_cl = a + b * k1;
        let a2 = -a_cl.transpose();
        let b2 = (c.transpose() * q - nb.transpose() * r1_inv * d.transpose() * q) * 2.0;
        let mut az = M8::zeros();
        az.fixed_view_mut::<4, 4>(0, 0).copy_from(&a_cl);
        az.fixed_view_mut::<4, 4>(0, 4)
            .copy_from(&(b * r1_inv * b.transpose() * -0.5));
        az.fixed_view_mut::<4, 4>(4, 4).copy_from(&a2);
        let mut bz = M82::zeros();
        bz.fixed_view_mut::<4, 2>(0, 0)
            .copy_from(&(b * r1_inv * d.transpose() * q));
        bz.fixed_view_mut::<4, 2>(4, 0).copy_from(&b2);
        let az_inv = az.try_inverse().ok_or(ZmpError::Singular { what: "A_z" })?;
        Ok(Self {
            settings: *settings,
            s1,
            k1,
            b,
            d,
            r1_inv,
            a_cl,
            az,
            az_inv,
            bz,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &ClosedFormSettings {
        &self.settings
    }

    /// The stacked system matrices (A_z, B_z) of ż = A_z z + B_z ȳ, z = [x̄; s2].
    #[must_use]
    pub fn stacked(&self) -> (M8, M82) {
        (self.az, self.bz)
    }

    /// k2 = −R1⁻¹(½ Bᵀ s2 − DᵀQ ȳ) (eq. 8.24).
    #[must_use]
    pub fn k2(&self, s2: &Vector4<f64>, ybar: &Vector2<f64>) -> Vector2<f64> {
        -(self.r1_inv
            * (self.b.transpose() * s2 * 0.5 - self.d.transpose() * self.settings.q * ybar))
    }

    /// Solves the closed form for the contiguous `segments` of y_d and the initial state
    /// `x0` = [c_x, c_y, ċ_x, ċ_y] (m, m/s), writing one [`SegmentSolution`] per segment
    /// into `out`. Backwards from t_f for α_j (s2 = 0 for t ≥ t_f), then forwards for
    /// the CoM (DESIGN §4).
    pub fn plan<'a>(
        &'a self,
        segments: &[PolySegment],
        x0: &Vector4<f64>,
        out: &'a mut [SegmentSolution],
    ) -> Result<ClosedFormPlan<'a>, ZmpError> {
        let n = segments.len();
        let (Some(first), Some(last)) = (segments.first(), segments.last()) else {
            return Err(ZmpError::EmptyPlan);
        };
        let got = out.len();
        let out = out
            .get_mut(..n)
            .ok_or(ZmpError::BufferTooSmall { needed: n, got })?;
        if !x0.iter().all(|v| v.is_finite()) {
            return Err(ZmpError::NonFinite { what: "x0" });
        }
        let mut t_expect = first.t0;
        for s in segments {
            let ok = s.t0.is_finite()
                && s.duration.is_finite()
                && s.duration >= 0.0
                && s.coeffs.iter().all(|c| c.x.is_finite() && c.y.is_finite());
            if !ok {
                return Err(ZmpError::NonFinite { what: "segment" });
            }
            if (s.t0 - t_expect).abs() > 1e-9 * (1.0 + t_expect.abs()) {
                return Err(ZmpError::InvalidSetting {
                    field: "segments (not contiguous)",
                });
            }
            t_expect = s.t0 + s.duration;
        }
        let y_final = last.eval(last.duration);
        // Backward pass: polynomial parts b and α_j.
        let mut s2_end = Vector4::zeros();
        for (seg, sol) in segments.iter().zip(out.iter_mut()).rev() {
            let mut ybar = seg.coeffs;
            ybar[0] -= y_final;
            let mut b = [Vector8::zeros(); 4];
            b[3] = -(self.az_inv * (self.bz * ybar[3]));
            for i in (0..3).rev() {
                b[i] = self.az_inv * (b[i + 1] * (i as f64 + 1.0) - self.bz * ybar[i]);
            }
            let h = seg.duration;
            let mut poly_end = Vector4::zeros();
            let mut hp = 1.0;
            for bi in &b {
                poly_end += bi.fixed_rows::<4>(4) * hp;
                hp *= h;
            }
            // s2(h) = e^{A2 h} α + Σβ_i h^i = s2_end  ⇒  α = e^{−A2 h}(s2_end − Σβ_i h^i);
            // −A2 = A_clᵀ is stable, so this is the well-conditioned direction.
            let alpha = expm(&(self.a_cl.transpose() * h))? * (s2_end - poly_end);
            let mut a = Vector8::zeros();
            a.fixed_rows_mut::<4>(4).copy_from(&alpha);
            *sol = SegmentSolution {
                t0: seg.t0,
                duration: h,
                a,
                b,
                ybar,
            };
            s2_end = alpha + b[0].fixed_rows::<4>(4);
        }
        // Forward pass: x̄(t_j) and a_j.
        let mut shift = Vector4::zeros();
        shift.fixed_rows_mut::<2>(0).copy_from(&y_final);
        let mut xbar = x0 - shift;
        for sol in out.iter_mut() {
            let xa = xbar - sol.b[0].fixed_rows::<4>(0);
            sol.a.fixed_rows_mut::<4>(0).copy_from(&xa);
            let z = eval_segment(&self.az, sol, sol.duration)?;
            xbar = z.fixed_rows::<4>(0).into_owned();
        }
        Ok(ClosedFormPlan {
            lqr: self,
            solution: out,
            y_final,
            x_final: xbar,
        })
    }
}

fn eval_segment(az: &M8, sol: &SegmentSolution, tau: f64) -> Result<Vector8, ZmpError> {
    let mut z = expm(&(az * tau))? * sol.a;
    let mut tp = 1.0;
    for bi in &sol.b {
        z += bi * tp;
        tp *= tau;
    }
    Ok(z)
}

/// A solved walk: evaluate the nominal CoM, s2, k2 and the feedback at any time.
#[derive(Debug)]
pub struct ClosedFormPlan<'a> {
    lqr: &'a ClosedFormLqr,
    solution: &'a [SegmentSolution],
    y_final: Vector2<f64>,
    x_final: Vector4<f64>,
}

impl ClosedFormPlan<'_> {
    /// Segment coefficients.
    #[must_use]
    pub fn segments(&self) -> &[SegmentSolution] {
        self.solution
    }

    /// y_d(t_f), m.
    #[must_use]
    pub fn y_final(&self) -> Vector2<f64> {
        self.y_final
    }

    /// End time t_f, s.
    #[must_use]
    pub fn t_final(&self) -> f64 {
        self.solution.last().map_or(0.0, |s| s.t0 + s.duration)
    }

    /// Stacked z = [x̄; s2] at time `t` (s); after t_f, s2 = 0 and x̄ decays freely.
    pub fn stacked_at(&self, t: f64) -> Result<Vector8, ZmpError> {
        if !t.is_finite() {
            return Err(ZmpError::NonFinite { what: "t" });
        }
        let t_f = self.t_final();
        if t >= t_f {
            let mut z = Vector8::zeros();
            let x = expm(&(self.lqr.a_cl * (t - t_f)))? * self.x_final;
            z.fixed_rows_mut::<4>(0).copy_from(&x);
            return Ok(z);
        }
        let idx = self
            .solution
            .partition_point(|s| s.t0 <= t)
            .saturating_sub(1);
        let sol = self.solution.get(idx).ok_or(ZmpError::EmptyPlan)?;
        eval_segment(&self.lqr.az, sol, (t - sol.t0).max(0.0))
    }

    /// Nominal CoM state x(t) = x̄(t) + [y_d(t_f); 0] = [c_x, c_y, ċ_x, ċ_y] (m, m/s).
    pub fn state_at(&self, t: f64) -> Result<Vector4<f64>, ZmpError> {
        let z = self.stacked_at(t)?;
        let mut x: Vector4<f64> = z.fixed_rows::<4>(0).into_owned();
        x[0] += self.y_final.x;
        x[1] += self.y_final.y;
        Ok(x)
    }

    /// s2(t) (eq. 8.20).
    pub fn s2_at(&self, t: f64) -> Result<Vector4<f64>, ZmpError> {
        Ok(self.stacked_at(t)?.fixed_rows::<4>(4).into_owned())
    }

    fn ybar_at(&self, t: f64) -> Vector2<f64> {
        if t >= self.t_final() {
            return Vector2::zeros();
        }
        let idx = self
            .solution
            .partition_point(|s| s.t0 <= t)
            .saturating_sub(1);
        self.solution.get(idx).map_or(Vector2::zeros(), |s| {
            let tau = (t - s.t0).max(0.0);
            let [c0, c1, c2, c3] = s.ybar;
            c0 + (c1 + (c2 + c3 * tau) * tau) * tau
        })
    }

    /// k2(t) (eq. 8.24), m/s².
    pub fn k2_at(&self, t: f64) -> Result<Vector2<f64>, ZmpError> {
        Ok(self.lqr.k2(&self.s2_at(t)?, &self.ybar_at(t)))
    }

    /// Feedback u = K1 x̄ + k2(t) (eq. 8.23) for a measured state `x` (m, m/s), m/s².
    pub fn control(&self, t: f64, x: &Vector4<f64>) -> Result<Vector2<f64>, ZmpError> {
        let mut xbar = *x;
        xbar[0] -= self.y_final.x;
        xbar[1] -= self.y_final.y;
        Ok(self.lqr.k1 * xbar + self.k2_at(t)?)
    }

    /// Nominal CoM position, velocity, acceleration and ZMP y = Cx + Du at time `t`.
    pub fn sample_at(&self, t: f64) -> Result<[Vector2<f64>; 4], ZmpError> {
        let x = self.state_at(t)?;
        let u = self.control(t, &x)?;
        let c = Vector2::new(x[0], x[1]);
        Ok([c, Vector2::new(x[2], x[3]), u, c + self.lqr.d * u])
    }
}

//! The cart-table model (Kajita 2003; seed 001 eq. 3.22–3.33), one horizontal axis.

use nalgebra::{Matrix3, RowVector3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, positive};

/// Cart-table parameters: constant CoM height `z_c` (m) and gravity `g` (m/s²).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CartTable {
    /// CoM height above the ground, m (> 0).
    pub z_c: f64,
    /// Gravitational acceleration, m/s² (> 0).
    pub g: f64,
}

impl Default for CartTable {
    /// z_c = 0.8 m (the reference scenario; Kajita 2003 used 0.814 m), g = 9.80665 m/s².
    fn default() -> Self {
        Self {
            z_c: 0.8,
            g: 9.80665,
        }
    }
}

/// The discretised cart-table with jerk input (eq. 3.27–3.33), sample time `dt`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiscreteCartTable {
    /// A = [[1, T, T²/2], [0, 1, T], [0, 0, 1]] (eq. 3.32).
    pub a: Matrix3<f64>,
    /// B = [T³/6, T²/2, T]ᵀ (exact zero-order-hold discretisation of eq. 3.25).
    pub b: Vector3<f64>,
    /// C = [1, 0, −z_c/g] (eq. 3.33).
    pub c: RowVector3<f64>,
    /// Sample time T, s.
    pub dt: f64,
}

impl CartTable {
    /// Checks `z_c > 0` and `g > 0` (finite), naming the bad field.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("z_c", self.z_c)?;
        positive("g", self.g)?;
        Ok(())
    }

    /// ZMP of one axis, p = x − (z_c/g) ẍ (eq. 3.22 / 3.23), m; `x` in m, `xdd` in m/s².
    #[must_use]
    pub fn zmp(&self, x: f64, xdd: f64) -> f64 {
        x - self.z_c / self.g * xdd
    }

    /// ZMP of both axes (eq. 3.22–3.23), m.
    #[must_use]
    pub fn zmp2(&self, com: &Vector2<f64>, com_acc: &Vector2<f64>) -> Vector2<f64> {
        com - com_acc * (self.z_c / self.g)
    }

    /// Moment about the ZMP of the cart of mass `m` (kg), τ = m g (x − p) − m ẍ z_c
    /// (eq. 3.24), N·m; zero when `p` is the ZMP.
    #[must_use]
    pub fn zmp_torque(&self, m: f64, x: f64, p: f64, xdd: f64) -> f64 {
        m * self.g * (x - p) - m * xdd * self.z_c
    }

    /// Continuous state-space form with jerk input (eq. 3.25–3.26): returns
    /// (A, B, C) for state [x, ẋ, ẍ]. The seed prints C = [1, 0, +z_c/g] in eq. 3.26;
    /// eq. 3.22 and 3.33 fix the sign as −z_c/g, which is what this returns.
    #[must_use]
    pub fn continuous(&self) -> (Matrix3<f64>, Vector3<f64>, RowVector3<f64>) {
        let a = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        (
            a,
            Vector3::new(0.0, 0.0, 1.0),
            RowVector3::new(1.0, 0.0, -self.z_c / self.g),
        )
    }

    /// Exact discretisation with sample time `dt` (s, > 0) (eq. 3.27–3.33).
    pub fn discrete(&self, dt: f64) -> Result<DiscreteCartTable, ZmpError> {
        self.validate()?;
        let t = positive("dt", dt)?;
        Ok(DiscreteCartTable {
            a: Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0),
            b: Vector3::new(t * t * t / 6.0, t * t / 2.0, t),
            c: RowVector3::new(1.0, 0.0, -self.z_c / self.g),
            dt: t,
        })
    }
}

//! Capture point / divergent component of motion of the linear inverted pendulum.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, positive};
use crate::math;

/// Natural frequency ω0 = √(g / z_c) of the linear inverted pendulum, 1/s (validated:
/// finite and > 0).
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
pub struct Omega0(f64);

impl Omega0 {
    /// ω0 = √(g / z_c) from CoM height `z_c` (m) and gravity `g` (m/s²), both > 0.
    /// The thesis' ω_n of eq. 8.12.
    pub fn new(z_c: f64, g: f64) -> Result<Self, ZmpError> {
        let z = positive("z_c", z_c)?;
        let g = positive("g", g)?;
        Ok(Self(math::sqrt(g / z)))
    }

    /// An ω0 given directly, 1/s (> 0).
    pub fn from_value(omega0: f64) -> Result<Self, ZmpError> {
        positive("omega0", omega0).map(Self)
    }

    /// The value, 1/s.
    #[must_use]
    pub fn get(self) -> f64 {
        self.0
    }
}

/// Capture point (DCM, extrapolated CoM) ξ = c + ċ / ω0, metres, ground plane.
/// `com` in m, `com_velocity` in m/s. NaN in, NaN out.
#[must_use]
pub fn capture_point(
    com: &Vector2<f64>,
    com_velocity: &Vector2<f64>,
    omega0: Omega0,
) -> Vector2<f64> {
    com + com_velocity / omega0.0
}

/// DCM dynamics of the LIPM, ξ̇ = ω0 (ξ − p), m/s, for ZMP `zmp` (m). Follows from
/// c̈ = ω0² (c − p) (eq. 3.20–3.23 with z_c / g = 1/ω0²).
#[must_use]
pub fn capture_point_velocity(
    xi: &Vector2<f64>,
    zmp: &Vector2<f64>,
    omega0: Omega0,
) -> Vector2<f64> {
    (xi - zmp) * omega0.0
}

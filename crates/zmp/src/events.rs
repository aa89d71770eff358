//! ZMP reference from detected gait events, seed 001 eq. 8.10–8.12, implemented **as
//! printed**, in local time τ = t − t_i measured from the flat-foot event t_i that opens
//! the step (DESIGN §4 "ZMP plans" (b)).
//!
//! Units problem of eq. 8.12: K_y = Δy ω_n tanh(ω_n t_to) / (1 + Δy ω_n tanh(ω_n t_to))
//! adds the dimensionless 1 to Δy·ω_n, which is a velocity (m/s), and K_y is then used
//! as a lateral position (m) in eq. 8.11. The formula is only consistent if Δy is read
//! as a number of metres per second of ω_n, i.e. it silently fixes a unit. We keep it
//! as printed (Δy in m, ω_n in 1/s, K_y reported in "m") so results reproduce the
//! thesis; do not expect it to transform correctly under a change of units.

use serde::{Deserialize, Serialize};

use crate::capture::Omega0;
use crate::error::{ZmpError, non_negative, positive};
use crate::math;

/// One step between two flat-foot events, from the detected gait events (seed 001
/// §8.2.1). Times s, distances m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventStep {
    /// t_ff: heel-strike to flat-foot of the support foot, s (> 0).
    pub t_ff: f64,
    /// t_to: flat-foot to toe-off of the support foot, s (> 0).
    pub t_to: f64,
    /// t_f − t_i: local time of the closing flat-foot event, s (≥ t_ff).
    pub duration: f64,
    /// Δx_step: longitudinal distance between the metas at the flat-foot event, m.
    pub dx_step: f64,
    /// Δy_step: lateral distance between the metas at the flat-foot event, m.
    pub dy_step: f64,
    /// l_f: meta-to-toe longitudinal distance of the support foot, m (≥ 0).
    pub l_f: f64,
    /// l_b: meta-to-heel longitudinal distance of the support foot, m (≥ 0).
    pub l_b: f64,
    /// ZMP_x(t_i), the longitudinal ZMP at the opening flat-foot event, m.
    pub zmp_x_start: f64,
}

impl EventStep {
    /// Checks the fields, naming the bad one.
    pub fn validate(&self) -> Result<(), ZmpError> {
        positive("t_ff", self.t_ff)?;
        positive("t_to", self.t_to)?;
        positive("duration", self.duration)?;
        if self.duration < self.t_ff {
            return Err(ZmpError::InvalidSetting { field: "duration" });
        }
        non_negative("l_f", self.l_f)?;
        non_negative("l_b", self.l_b)?;
        for (field, v) in [
            ("dx_step", self.dx_step),
            ("dy_step", self.dy_step),
            ("zmp_x_start", self.zmp_x_start),
        ] {
            if !v.is_finite() {
                return Err(ZmpError::InvalidSetting { field });
            }
        }
        Ok(())
    }

    /// K_y of eq. 8.12 (as printed; see the module docs on units).
    #[must_use]
    pub fn k_y(&self, omega_n: Omega0) -> f64 {
        let w = omega_n.get();
        let a = self.dy_step * w * math::tanh(w * self.t_to);
        a / (1.0 + a)
    }

    /// Longitudinal ZMP, eq. 8.10, at local time τ ∈ (0, duration], m:
    /// ZMP_x(t_i) + (l_f/t_ff) τ for τ ≤ t_ff, else ZMP_x(t_i) + (l_b/t_to) τ − l_b + Δx_step.
    #[must_use]
    pub fn zmp_x(&self, tau: f64) -> f64 {
        if tau <= self.t_ff {
            self.zmp_x_start + self.l_f / self.t_ff * tau
        } else {
            self.zmp_x_start + self.l_b / self.t_to * tau - self.l_b + self.dx_step
        }
    }

    /// Lateral ZMP, eq. 8.11, at local time τ, m: Δy_step for τ ≤ t_ff, else
    /// (K_f − K_y) τ / t_to − K_f, with K_y from this step and `k_f` = K_y of the next step.
    #[must_use]
    pub fn zmp_y(&self, tau: f64, k_f: f64, omega_n: Omega0) -> f64 {
        if tau <= self.t_ff {
            self.dy_step
        } else {
            (k_f - self.k_y(omega_n)) * tau / self.t_to - k_f
        }
    }
}

/// Samples eq. 8.10–8.11 over a sequence of event steps into `out` (x, y pairs, m) at
/// period `dt` (s), step after step, each in its own local time; K_f of the last step
/// is its own K_y. Returns the number of samples written.
pub fn sample_event_steps(
    steps: &[EventStep],
    omega_n: Omega0,
    dt: f64,
    out: &mut [[f64; 2]],
) -> Result<usize, ZmpError> {
    let dt = positive("dt", dt)?;
    if steps.is_empty() {
        return Err(ZmpError::EmptyPlan);
    }
    let mut written = 0;
    for (i, st) in steps.iter().enumerate() {
        st.validate()?;
        let k_f = steps.get(i + 1).map_or(st.k_y(omega_n), |n| n.k_y(omega_n));
        let n = math::floor(st.duration / dt + 1e-9) as usize;
        for m in 1..=n {
            let tau = m as f64 * dt;
            let got = out.len();
            let slot = out.get_mut(written).ok_or(ZmpError::BufferTooSmall {
                needed: written + 1,
                got,
            })?;
            *slot = [st.zmp_x(tau), st.zmp_y(tau, k_f, omega_n)];
            written += 1;
        }
    }
    Ok(written)
}

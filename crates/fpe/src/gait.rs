//! Walking with the SIP (Menga 2021 §7, eq. 30): each step ends when the swing foot,
//! held at (α(k), α_z(k)), reaches the ground; the impact (eq. 20) gives the new
//! motion variables; the step's control adds δ_ω (cadence, through an energy target)
//! and δ_γ (direction) right after the impact. The energy added per step is the
//! difference of the kinetic energies after and before that control (§7), including
//! the re-attachment of the torso to the new stance leg (the SIP's body is fixed to its
//! stance leg, so its inertia in the leg frame is the same at every step).
//! A walk can end with a halt: the SFPE (eq. 21–28) picks the last step.
//!
//! Eq. 30 as used here: α(k) = α₀ (+δ_α = 0); α_z(k) = α_z0·u(k) with u = ±1 by
//! support side; ω(k) = ω⁺ + δ_ω with δ_ω such that TE = m g L + ½ (I₂₂ + mL²)(v/L)²
//! (v the COG speed at upright, the cadence setting); γ(k) = γ⁺ + δ_γ with
//! δ_γ = k_ψ·(ψ_target(k) − θ_z⁺) − γ⁺ (a proportional heading controller).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::body::Body;
use crate::error::{FpeError, Quantity, finite, positive};
use crate::impact::impact;
use crate::math::{sqrt, wrap_angle};
use crate::sfpe::{self, SfpeSettings, SfpeStatus};
use crate::simulate::{SimSettings, fly_until_contact, rk4, simulate_step};
use crate::sip::{Sip, SipState};

/// A walk (eq. 30 settings), with documented defaults.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitPlan {
    /// Walking steps before the halt (default 6).
    pub steps: u32,
    /// Inter-leg angle at contact α₀ (rad), default 0.5 rad (≈ 0.48 m steps for L ≈ 1 m).
    pub alpha: f64,
    /// Lateral swing α_z0 (rad), alternating with the support side; default 0.
    pub sway: f64,
    /// COG speed when passing upright (m/s), the cadence setting; default 0.6 m/s.
    pub speed_at_upright: f64,
    /// Heading change per step (rad), 0 for a rectilinear walk (default 0).
    pub turn_per_step: f64,
    /// Heading gain k_ψ (1/s), default 0.5: a heading error e sets γ = k_ψ e; the tilt plane turns by ≈ 1.5–2 s × γ over a step (γ grows near upright where M_γγ is small), so k_ψ ≈ 0.5 corrects most of e in one step without overshoot.
    pub heading_gain: f64,
    /// Add energy after each impact (δ_ω, δ_γ); without it the gait collapses (fig. 7).
    pub maintain: bool,
    /// End with an SFPE halt.
    pub halt: bool,
    /// Integration settings.
    pub sim: SimSettings,
    /// SFPE settings for the halt.
    pub sfpe: SfpeSettings,
}

impl Default for GaitPlan {
    fn default() -> Self {
        Self {
            steps: 6,
            alpha: 0.5,
            sway: 0.0,
            speed_at_upright: 0.6,
            turn_per_step: 0.0,
            heading_gain: 0.5,
            maintain: true,
            halt: true,
            sim: SimSettings::default(),
            sfpe: SfpeSettings::default(),
        }
    }
}

impl GaitPlan {
    /// Checks every field; the error names the bad one.
    pub fn validate(&self) -> Result<(), FpeError> {
        positive(self.alpha, Quantity::GaitPlan)?;
        finite(self.sway, Quantity::GaitPlan)?;
        positive(self.speed_at_upright, Quantity::GaitPlan)?;
        finite(self.turn_per_step, Quantity::GaitPlan)?;
        finite(self.heading_gain, Quantity::GaitPlan)?;
        self.sim.validate()?;
        self.sfpe.validate()
    }
}

/// One step of the walk.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StepRecord {
    /// Landing point = new pivot (m, world).
    pub pivot: Vector3<f64>,
    /// Time of the impact since the start (s).
    pub time: f64,
    /// Step length (m).
    pub step_length: f64,
    /// α, α_z used (rad).
    pub alpha: f64,
    /// α_z used (rad).
    pub alpha_z: f64,
    /// Walking direction θ_z after the impact (rad).
    pub heading: f64,
    /// Energy lost in the impact (J).
    pub energy_loss: f64,
    /// Energy added by the step's control (J), §7.
    pub energy_added: f64,
    /// δ_ω (rad/s) and δ_γ (rad/s) of eq. 30.
    pub delta_omega: f64,
    /// δ_γ (rad/s).
    pub delta_gamma: f64,
}

/// How the walk ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct GaitSummary {
    /// Impacts that happened (walking steps plus the halt step).
    pub steps_taken: u32,
    /// The walk collapsed: a step did not reach the ground (fell back or over).
    pub collapsed: bool,
    /// The halt step was found by the SFPE and the simulator came to rest on it.
    pub at_rest: bool,
    /// Sum of the energy added (J).
    pub total_energy_added: f64,
    /// Last pivot (m, world).
    pub final_pivot: Vector3<f64>,
    /// Duration until the last impact (s).
    pub duration: f64,
}

/// Walks from `start` (on a pivot at the world origin) following `plan`; the steps go
/// into `records` (caller-owned; steps beyond its length are counted, not stored).
pub fn walk(
    body: &Body,
    start: &SipState,
    plan: &GaitPlan,
    records: &mut [StepRecord],
) -> Result<GaitSummary, FpeError> {
    body.validate()?;
    plan.validate()?;
    if !start.is_finite() {
        return Err(FpeError::NotFinite(Quantity::Angle));
    }
    let sip = Sip::new(
        body.mass,
        body.com_height,
        body.inertia,
        crate::sip::STANDARD_GRAVITY,
    )?;
    let e_target = sip.upright_energy()
        + 0.5
            * sip.mass_matrix(0.0)[(0, 0)]
            * (plan.speed_at_upright / sip.length)
            * (plan.speed_at_upright / sip.length);
    let mut out = GaitSummary::default();
    let mut st = *start;
    let mut pivot = Vector3::zeros();
    let mut t = 0.0;
    let mut side = 1.0;
    for k in 0..plan.steps {
        let az = plan.sway * side;
        let (pre, dt, hit) = fly_until_contact(
            &sip,
            &st,
            plan.alpha,
            az,
            plan.sim.dt,
            plan.sim.max_flight,
            plan.sim.fallen_theta,
        );
        t += dt;
        let Some(imp) = hit.then(|| impact(&sip, &pre, plan.alpha, az)).flatten() else {
            out.collapsed = true;
            out.duration = t;
            return Ok(out);
        };
        pivot += imp.new_pivot;
        let mut next = imp.post;
        let (mut d_w, mut d_g) = (0.0, 0.0);
        if plan.maintain {
            let target = start.theta_z + plan.turn_per_step * f64::from(k + 1);
            let gamma = plan.heading_gain * wrap_angle(target - next.theta_z);
            let m = sip.mass_matrix(next.theta);
            let (a, b) = (0.5 * m[(0, 0)], m[(0, 1)] * gamma);
            let c = 0.5 * m[(1, 1)] * gamma * gamma + sip.potential_energy(next.theta) - e_target;
            let disc = b * b - 4.0 * a * c;
            if disc >= 0.0 {
                let omega = (-b + sqrt(disc)) / (2.0 * a);
                d_w = omega - next.omega;
                d_g = gamma - next.gamma;
                next.omega = omega;
                next.gamma = gamma;
            }
        }
        // Energy added: re-attached torso with the control, minus the physical post-impact KE.
        let added = sip.kinetic_energy(&next) - imp.kinetic_after;
        out.total_energy_added += added;
        if let Some(r) = records.get_mut(k as usize) {
            *r = StepRecord {
                pivot,
                time: t,
                step_length: crate::math::hypot(imp.new_pivot.x, imp.new_pivot.y),
                alpha: plan.alpha,
                alpha_z: az,
                heading: next.theta_z,
                energy_loss: imp.energy_loss(),
                energy_added: added,
                delta_omega: d_w,
                delta_gamma: d_g,
            };
        }
        out.steps_taken = k + 1;
        st = next;
        side = -side;
    }
    out.final_pivot = pivot;
    out.duration = t;
    if !plan.halt {
        return Ok(out);
    }
    // Halt: fly on until the COG has passed upright and tilts ahead, then the SFPE.
    let mut n = 0;
    while (st.theta < 0.05 || st.omega <= 0.0) && n < 3000 {
        st = rk4(&sip, &st, plan.sim.dt);
        t += plan.sim.dt;
        n += 1;
        if st.theta.abs() > plan.sim.fallen_theta || (st.theta < 0.0 && st.omega < 0.0) {
            out.collapsed = true;
            return Ok(out);
        }
    }
    let r = sfpe::solve(&sip, &st, &plan.sfpe)?;
    if r.status != SfpeStatus::OneStep {
        return Ok(out);
    }
    let o = simulate_step(&sip, &st, r.step.alpha, r.step.alpha_z, &plan.sim)?;
    pivot += o.new_pivot;
    out.at_rest = o.came_to_rest;
    out.steps_taken += 1;
    out.final_pivot = pivot;
    out.duration = t + o.impact_time;
    if let Some(rec) = records.get_mut(plan.steps as usize) {
        *rec = StepRecord {
            pivot,
            time: out.duration,
            step_length: r.step.step_length,
            alpha: r.step.alpha,
            alpha_z: r.step.alpha_z,
            heading: r.step.post.theta_z,
            energy_loss: r.step.energy_loss,
            energy_added: 0.0,
            delta_omega: 0.0,
            delta_gamma: 0.0,
        };
    }
    Ok(out)
}

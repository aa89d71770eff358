//! Joint trajectories of a footstep plan (`poise generate`): the feet the plan implies
//! (planted footsteps, cycloid swings), and poise-ik's weighted IK per sample,
//! warm-started from the previous sample, for the whole-body CoM and both feet.

use std::f64::consts::{PI, TAU};

use nalgebra::Vector3;
use poise::zmp::{FootPose, FootstepPlan, Phase, Side as PlanSide};
use poise_ik::floating::{stance_index, swing_index};
use poise_ik::{
    FloatingState, IkSettings, IkSolver, JointVector, Side, StepStatus, Support, SupportPoint,
    TaskReference, TaskVector, forward, task, task_error,
};

use super::fk::{BodyFk, BodyModel};

/// Cycloid swing profile, τ ∈ [0, 1] the fraction of single support: forward progress
/// S(τ) = τ − sin(2πτ)/(2π) and height Z(τ) = (1 − cos 2πτ)/2 (× the clearance), both
/// with zero velocity at lift-off and touch-down (the cycloid foot trajectory common in
/// biped gait generation, e.g. Sakka & Yokoi 2005). Returns (S, dS/dτ, Z, dZ/dτ).
#[must_use]
pub fn cycloid(tau: f64) -> (f64, f64, f64, f64) {
    let tau = tau.clamp(0.0, 1.0);
    let (s, c) = (TAU * tau).sin_cos();
    (tau - s / TAU, 1.0 - c, 0.5 * (1.0 - c), PI * s)
}

/// Where one foot should be: its sole centre (the CoP point of a flat foot) and yaw,
/// with their rates. World frame, m, rad, m/s, rad/s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootTarget {
    /// Sole centre, m (z = 0 on the ground).
    pub cop: Vector3<f64>,
    /// Yaw of the foot's x axis, rad.
    pub yaw: f64,
    /// Sole-centre velocity, m/s.
    pub velocity: Vector3<f64>,
    /// Yaw rate, rad/s.
    pub yaw_rate: f64,
}

impl FootTarget {
    fn planted(f: &FootPose) -> Self {
        Self {
            cop: Vector3::new(f.position.x, f.position.y, 0.0),
            yaw: f.yaw,
            velocity: Vector3::zeros(),
            yaw_rate: 0.0,
        }
    }

    /// The meta (sole point below the ankle) `sole` m behind the sole centre, and its
    /// velocity.
    #[must_use]
    pub fn meta(&self, sole: f64) -> (Vector3<f64>, Vector3<f64>) {
        let (s, c) = self.yaw.sin_cos();
        let p = self.cop - Vector3::new(c, s, 0.0) * sole;
        let v = self.velocity - Vector3::new(-s, c, 0.0) * (sole * self.yaw_rate);
        (p, v)
    }
}

/// Both feet at one time and the side that supports (the foot that last landed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feet {
    /// Left, right.
    pub targets: [FootTarget; 2],
    /// The support side of the floating-support model.
    pub support: Side,
}

fn ik_side(s: PlanSide) -> Side {
    match s {
        PlanSide::Left => Side::Left,
        PlanSide::Right => Side::Right,
    }
}

fn slot(s: PlanSide) -> usize {
    usize::from(s == PlanSide::Right)
}

/// The feet the plan implies at `t` (s): footsteps planted, the swing foot on a cycloid
/// from its previous footstep to its next one over single support, `clearance` m high.
/// Support: the footstep that receives the ZMP (in double support: the one that just
/// landed); in the initial stand footstep 1, in the final stand the last footstep.
#[must_use]
pub fn feet_at(plan: &FootstepPlan<'_>, t: f64, clearance: f64) -> Feet {
    let steps = plan.steps();
    let n = steps.len();
    let get = |i: usize| {
        steps
            .get(i)
            .copied()
            .unwrap_or(FootPose::new(0.0, 0.0, 0.0, PlanSide::Left))
    };
    let (contacts, _) = plan.contacts_at(t);
    let mut targets = [FootTarget::planted(&get(0)); 2];
    for f in &contacts {
        targets[slot(f.side)] = FootTarget::planted(f);
    }
    let tm = plan.timing();
    let support = match plan.phase_at(t) {
        Phase::SingleSupport { support } => {
            let (from, to) = (get(support.saturating_sub(1)), get(support + 1));
            let start = tm.initial_stand
                + (support.saturating_sub(1)) as f64 * (tm.single_support + tm.double_support)
                + tm.double_support;
            let tau = (t - start) / tm.single_support;
            let (s, ds, z, dz) = cycloid(tau);
            let d = Vector3::new(
                to.position.x - from.position.x,
                to.position.y - from.position.y,
                0.0,
            );
            let dyaw = (to.yaw - from.yaw + PI).rem_euclid(TAU) - PI;
            let rate = 1.0 / tm.single_support;
            let inside = (0.0..=1.0).contains(&tau);
            targets[slot(from.side)] = FootTarget {
                cop: Vector3::new(from.position.x, from.position.y, 0.0)
                    + d * s
                    + Vector3::z() * (clearance * z),
                yaw: from.yaw + dyaw * s,
                velocity: if inside {
                    (d * ds + Vector3::z() * (clearance * dz)) * rate
                } else {
                    Vector3::zeros()
                },
                yaw_rate: if inside { dyaw * ds * rate } else { 0.0 },
            };
            get(support).side
        }
        Phase::DoubleSupport { to } => get(to).side,
        Phase::Stand if t >= tm.initial_stand => get(n.saturating_sub(1)).side,
        Phase::Stand => get(1).side,
    };
    Feet {
        targets,
        support: ik_side(support),
    }
}

/// One sample of the IK walk.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkSample {
    /// The configuration after the solve.
    pub state: FloatingState,
    /// Joint rates from the reference velocities, θ order, rad/s.
    pub theta_dot: JointVector,
    /// FK of the solution (CoM and feet).
    pub fk: BodyFk,
    /// Status of the last IK step.
    pub status: StepStatus,
    /// IK iterations (Newton steps) spent on this sample.
    pub iterations: u32,
    /// Largest position error of CoM, stance foot and swing foot against the plan, m.
    pub residual_m: f64,
    /// Largest angle error of the pelvis and foot orientations, rad.
    pub residual_rad: f64,
}

/// Position tolerance of a converged sample, m (and rad).
pub const CONVERGED: f64 = 1e-9;

/// The IK walker: the floating-support state carried from sample to sample.
#[derive(Clone, Debug)]
pub struct WalkIk {
    model: BodyModel,
    ik: IkSolver,
    rates: IkSolver,
    state: FloatingState,
    dt: f64,
    first: bool,
}

impl WalkIk {
    /// Starts standing (knees 0.3 rad) on the support foot of `feet`, placed at its
    /// target; `dt` is the sample period (s), which bounds each Newton step by the joint
    /// speed limits.
    ///
    /// # Errors
    /// When `dt` is not a usable period.
    pub fn new(model: BodyModel, feet: &Feet, dt: f64) -> anyhow::Result<Self> {
        let newton = IkSettings::newton(dt);
        let ik = IkSolver::new(newton).map_err(|e| anyhow::anyhow!("IK settings: {e}"))?;
        let rates = IkSolver::new(IkSettings {
            gain_p: [0.0; poise_ik::TASKS],
            ..newton
        })
        .map_err(|e| anyhow::anyhow!("IK settings: {e}"))?;
        let support = Support {
            side: feet.support,
            point: SupportPoint::Heel,
        };
        let state = FloatingState::standing(&model.biped, support, 0.3);
        let mut walker = Self {
            model,
            ik,
            rates,
            state,
            dt,
            first: true,
        };
        walker.place_base(&feet.targets[usize::from(feet.support == Side::Right)]);
        Ok(walker)
    }

    /// Puts the support foot flat on its target: the heel support point at the target's
    /// heel, support rotations (yaw, 0, 0).
    fn place_base(&mut self, target: &FootTarget) {
        let (meta, _) = target.meta(self.model.sole_centre());
        let (s, c) = target.yaw.sin_cos();
        self.state.anchor = meta - Vector3::new(c, s, 0.0) * self.model.biped.segments.heel;
        self.state.theta[poise_ik::joint::SUPPORT_YAW] = target.yaw;
        self.state.theta[poise_ik::joint::SUPPORT_PITCH] = 0.0;
        self.state.theta[poise_ik::joint::SUPPORT_ROLL] = 0.0;
    }

    /// The reference x of the tasks: pelvis upright at `cog`, yawed half-way between the
    /// feet; stance foot flat; swing meta at its target.
    fn reference(&self, cog: &Vector3<f64>, feet: &Feet) -> (TaskVector, TaskVector) {
        let (st, sw) = match self.state.support.side {
            Side::Left => (feet.targets[0], feet.targets[1]),
            Side::Right => (feet.targets[1], feet.targets[0]),
        };
        let sole = self.model.sole_centre();
        let (meta, meta_v) = sw.meta(sole);
        let yaw = (st.yaw.sin() + sw.yaw.sin()).atan2(st.yaw.cos() + sw.yaw.cos());
        let mut x = TaskVector::zeros();
        let mut xd = TaskVector::zeros();
        x[task::COG_ANGLES] = yaw;
        xd[task::COG_ANGLES] = 0.5 * (st.yaw_rate + sw.yaw_rate);
        x.fixed_rows_mut::<3>(task::COG_POSITION).copy_from(cog);
        x[task::F1_ANGLES] = st.yaw;
        x[task::F2_ANGLES] = sw.yaw;
        xd[task::F2_ANGLES] = sw.yaw_rate;
        x.fixed_rows_mut::<3>(task::F2_POSITION).copy_from(&meta);
        xd.fixed_rows_mut::<3>(task::F2_POSITION).copy_from(&meta_v);
        (x, xd)
    }

    /// Solves one sample: the whole-body CoM at `com` (m) moving at `com_velocity` (m/s),
    /// the feet at `feet`. The pelvis target is corrected until the FK CoM meets `com`
    /// (the CoM is not a task of the floating-support model; the pelvis is). Never fails:
    /// an unreachable sample returns the best bounded posture and its status.
    pub fn step(
        &mut self,
        com: &Vector3<f64>,
        com_velocity: &Vector3<f64>,
        feet: &Feet,
    ) -> IkSample {
        if feet.support != self.state.support.side {
            let old = self.state.support;
            let new = Support {
                side: feet.support,
                point: SupportPoint::Heel,
            };
            self.state = self.state.rebase(&self.model.biped, new);
            // The plan says where the new support foot stands: put the base there (a
            // landing that missed by the previous samples' residual must not carry that
            // error through the whole next step).
            let target = feet.targets[usize::from(feet.support == Side::Right)];
            self.place_base(&target);
            self.ik.on_support_change(old, new);
            self.rates.on_support_change(old, new);
        }
        let b = self.model.biped;
        let start = self.model.evaluate(&self.state, None);
        let mut cog = com + (start.kinematics.cog.translation - start.com);
        let max_it = if self.first { 400 } else { 10 };
        self.first = false;
        let mut iterations = 0;
        let mut status = StepStatus::Tracking;
        let mut fk = start;
        for _ in 0..12 {
            let (x, _) = self.reference(&cog, feet);
            let (report, n) =
                self.ik
                    .solve_position(&b, &mut self.state, &x, self.dt, 1e-12, max_it);
            iterations += n;
            status = report.status;
            fk = self.model.evaluate(&self.state, None);
            let err = com - fk.com;
            // The knee rows are not tracked (weight 0 in the Newton settings).
            let tracked = task_error(&x, &forward(&b, &self.state))
                .rows(0, task::KNEE1)
                .amax();
            if err.amax() <= 1e-12 || tracked > CONVERGED {
                break;
            }
            cog += err;
        }
        // Joint rates from the reference velocities (eq. 8.39 with ẋ_ref and no
        // correction), the pelvis velocity corrected like its position.
        let mut v_cog = *com_velocity;
        let mut theta_dot = JointVector::zeros();
        for _ in 0..4 {
            let (_, mut xd) = self.reference(&cog, feet);
            xd.fixed_rows_mut::<3>(task::COG_POSITION).copy_from(&v_cog);
            let mut probe = self.state;
            let reference = TaskReference {
                x: forward(&b, &self.state),
                xdot: xd,
            };
            theta_dot = self
                .rates
                .step(&b, &mut probe, &reference, self.dt)
                .theta_dot;
            let v = self
                .model
                .evaluate(&self.state, Some(&theta_dot))
                .com_velocity;
            match v {
                Some(v) if (com_velocity - v).amax() > 1e-12 => v_cog += com_velocity - v,
                _ => break,
            }
        }
        self.rates.reset();
        let (residual_m, residual_rad) = self.residual(com, feet, &fk);
        IkSample {
            state: self.state,
            theta_dot,
            fk,
            status,
            iterations,
            residual_m,
            residual_rad,
        }
    }

    /// Largest errors of the solution against the plan: CoM and both metas (m), pelvis
    /// and foot angles (rad).
    fn residual(&self, com: &Vector3<f64>, feet: &Feet, fk: &BodyFk) -> (f64, f64) {
        let sole = self.model.sole_centre();
        let mut pos = (com - fk.com).amax();
        let mut ang: f64 = 0.0;
        for (target, foot) in feet.targets.iter().zip(&fk.feet) {
            let (meta, _) = target.meta(sole);
            pos = pos.max((meta - foot.meta.translation).amax());
            let a = poise_ik::zyx_from_rotation(&foot.meta.rotation);
            let dyaw = (a.yaw - target.yaw + PI).rem_euclid(TAU) - PI;
            ang = ang.max(dyaw.abs()).max(a.pitch.abs()).max(a.roll.abs());
        }
        let p = poise_ik::zyx_from_rotation(&fk.kinematics.cog.rotation);
        ang = ang.max(p.pitch.abs()).max(p.roll.abs());
        (pos, ang)
    }
}

/// The twelve joint rates (rad/s) in [`super::JOINT_NAMES`] order from θ̇.
#[must_use]
pub fn leg_rates(support: Side, theta_dot: &JointVector) -> [f64; 12] {
    let (st, sw) = match support {
        Side::Left => (0, 1),
        Side::Right => (1, 0),
    };
    let mut out = [0.0; 12];
    for k in 0..6 {
        out[6 * st + k] = theta_dot[stance_index(k)];
        out[6 * sw + k] = theta_dot[swing_index(k)];
    }
    out
}

/// Status name for CSV and the `/ik` topic.
#[must_use]
pub fn status_name(s: StepStatus) -> &'static str {
    match s {
        StepStatus::Tracking => "tracking",
        StepStatus::LimitsActive => "limits_active",
        StepStatus::NearSingular => "near_singular",
        StepStatus::GimbalLock => "gimbal_lock",
        StepStatus::OutsideLimits => "outside_limits",
        StepStatus::IterationLimit => "iteration_limit",
        StepStatus::InvalidInput => "invalid_input",
        _ => "other",
    }
}

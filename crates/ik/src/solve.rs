//! The weighted least-squares IK step (eq. 8.38–8.39) with the PI correction of the
//! reference velocities (eq. 8.40), joint position/velocity bounds, and the integration
//! of θ̇.
//!
//! Per call, in this order:
//! 1. x = K(θ) and J_A(θ) ([`crate::forward`], [`crate::jacobian_into`]; the step does
//!    not form the dense J but assembles H = JᵀWJ + λ²I and g = JᵀWv from its blocks,
//!    see the private `normal` module, tested against the dense products);
//! 2. e = x_ref − x, ∫e += e·dt (clamped), v = ẋ_ref + G e + G_i ∫e (eq. 8.40; ruling:
//!    the correction is added to the sample's feed-forward ẋ_ref, not accumulated into
//!    ẋ_ref(s+1) recursively as the printed form reads, which would turn the P term into
//!    an integral and the I term into a double integral);
//! 3. θ̇ = argmin ‖W^½(J θ̇ − v)‖² + λ²‖θ̇‖² subject to the velocity box that keeps θ + θ̇ dt
//!    inside the position limits and |θ̇| ≤ v_max (eq. 8.39 when no bound is active and
//!    λ² → 0), solved by [`crate::solve_box_qp`] (LDLᵀ: a generated straight-line kernel
//!    for the 15 × 15 case, `scripts/gen_ldl15.py`);
//! 4. θ ← θ + θ̇ dt.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::boxqp::{BoxQpReport, solve_box_qp};
use crate::floating::{DOF, FloatingState, JointVector, leg_joint_of};
use crate::jacobian::{TaskVector, task, task_error};
use crate::status::{StepFlags, StepReport, StepStatus};
use crate::{Biped, IkError, IkSettings, JointLimit, Support};

/// The reference of one sample: x_ref and ẋ_ref (eq. 8.40), in [`task`] order.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskReference {
    /// x_ref: angles rad, positions m.
    pub x: TaskVector,
    /// ẋ_ref: rad/s, m/s.
    pub xdot: TaskVector,
}

impl TaskReference {
    /// A fixed target (ẋ_ref = 0).
    #[must_use]
    pub fn hold(x: TaskVector) -> Self {
        Self {
            x,
            xdot: TaskVector::zeros(),
        }
    }
}

/// The limit of θ index `j` in the current support model.
#[must_use]
pub fn limit_of(biped: &Biped, support: Support, j: usize) -> JointLimit {
    match leg_joint_of(support, j) {
        Some((side, k)) => biped.limits.leg(side).to_array()[k.min(6)],
        None => biped.limits.support[j.min(2)],
    }
}

/// The limits of every θ index in the current support model.
#[must_use]
#[inline]
pub fn limits_of(biped: &Biped, support: Support) -> [JointLimit; DOF] {
    let st = biped.limits.leg(support.side).to_array();
    let sw = biped.limits.leg(support.side.other()).to_array();
    let mut out = [biped.limits.support[0]; DOF];
    out[1] = biped.limits.support[1];
    out[2] = biped.limits.support[2];
    for k in 0..6 {
        out[crate::floating::stance_index(k)] = st[k];
        out[crate::floating::swing_index(k)] = sw[k];
    }
    out
}

/// The weighted IK with PI correction; holds the settings, the integral of the error and
/// the normal equations' buffer (no allocation, ~2.5 KB).
#[derive(Clone, Debug)]
pub struct IkSolver {
    /// Settings (validated in [`IkSolver::new`]).
    settings: IkSettings,
    /// ∫ e dt, task units × s.
    integral: TaskVector,
    /// The normal equations of the last step (a work buffer: every entry is rewritten by
    /// each step, so it is neither zeroed nor returned by value).
    work: NormalEquations,
}

/// The normal equations of one step: H = JᵀWJ + λ²I, g = JᵀW v, and the velocity box.
#[derive(Clone, Copy, Debug)]
pub struct NormalEquations {
    /// H, 15 × 15.
    pub h: SMatrix<f64, DOF, DOF>,
    /// g, 15.
    pub g: SVector<f64, DOF>,
    /// Lower velocity bounds, rad/s.
    pub lo: SVector<f64, DOF>,
    /// Upper velocity bounds, rad/s.
    pub hi: SVector<f64, DOF>,
}

impl NormalEquations {
    /// All zeros (a buffer for [`crate::normal::build`] to fill).
    #[inline]
    fn zeros() -> Self {
        Self {
            h: SMatrix::zeros(),
            g: SVector::zeros(),
            lo: SVector::zeros(),
            hi: SVector::zeros(),
        }
    }
}

impl IkSolver {
    /// A solver with validated settings and a zero integral.
    pub fn new(settings: IkSettings) -> Result<Self, IkError> {
        settings.validate()?;
        Ok(Self {
            settings,
            integral: TaskVector::zeros(),
            work: NormalEquations::zeros(),
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &IkSettings {
        &self.settings
    }

    /// The integral ∫e dt of eq. 8.40.
    #[must_use]
    pub fn integral(&self) -> &TaskVector {
        &self.integral
    }

    /// Zeroes the integral.
    pub fn reset(&mut self) {
        self.integral = TaskVector::zeros();
    }

    /// Call after [`FloatingState::rebase`] when the stance leg swapped: the F1/F2 angle
    /// integrals and the knee integrals swap with the legs; the new swing-foot position
    /// integral starts at zero (the stance foot had no position row).
    pub fn on_support_change(&mut self, old: Support, new: Support) {
        if old.side == new.side {
            return;
        }
        let i = &mut self.integral;
        for r in 0..3 {
            i.swap_rows(task::F1_ANGLES + r, task::F2_ANGLES + r);
            i[task::F2_POSITION + r] = 0.0;
        }
        i.swap_rows(task::KNEE1, task::KNEE2);
    }

    /// Builds the normal equations and the PI-corrected velocity (steps 1–2 and the
    /// set-up of step 3 of the module docs); updates the integral. Returns the error,
    /// gimbal flag and outside-limits flag.
    pub fn normal_equations(
        &mut self,
        biped: &Biped,
        state: &FloatingState,
        reference: &TaskReference,
        dt: f64,
    ) -> (NormalEquations, TaskVector, bool, bool) {
        let limits = limits_of(biped, state.support);
        let mut n = NormalEquations::zeros();
        let (e, gimbal, outside) = crate::normal::build(
            &self.settings,
            &mut self.integral,
            biped,
            state,
            reference,
            dt,
            &limits,
            &mut n,
        );
        (n, e, gimbal, outside)
    }

    /// One IK step of length `dt` (s), updating `state.theta` in place. Never fails: bad
    /// input gives [`StepStatus::InvalidInput`] and no motion; unreachable targets,
    /// singular postures and a start outside the limits give the best bounded step and
    /// a status. Position limits: a joint inside its limits stays inside; one outside
    /// moves toward them at its speed bound.
    pub fn step(
        &mut self,
        biped: &Biped,
        state: &mut FloatingState,
        reference: &TaskReference,
        dt: f64,
    ) -> StepReport {
        self.step_with(biped, state, reference, dt, |n, max_it, x| {
            solve_box_qp(&n.h, &n.g, &n.lo, &n.hi, max_it, x)
        })
    }

    /// [`Self::step`] with another bounded solver for step 3 (e.g. the clarabel QP).
    pub fn step_with(
        &mut self,
        biped: &Biped,
        state: &mut FloatingState,
        reference: &TaskReference,
        dt: f64,
        solve: impl FnOnce(&NormalEquations, u32, &mut JointVector) -> BoxQpReport,
    ) -> StepReport {
        // Branch-free over the 50 inputs (`&` of the flags, not a short-circuit `all`).
        let all_finite = |v: &[f64]| v.iter().fold(true, |ok, x| ok & x.is_finite());
        let finite = all_finite(reference.x.as_slice())
            & all_finite(reference.xdot.as_slice())
            & all_finite(state.theta.as_slice())
            & all_finite(state.anchor.as_slice())
            && dt.is_finite()
            && dt > 0.0;
        let zero_qp = BoxQpReport {
            iterations: 0,
            active: 0,
            converged: false,
            min_pivot: 0.0,
        };
        if !finite {
            return StepReport {
                status: StepStatus::InvalidInput,
                flags: StepFlags::default(),
                error: TaskVector::zeros(),
                theta_dot: JointVector::zeros(),
                qp: zero_qp,
            };
        }
        // Written in place into the solver's buffer (no 2 KB zero fill or return copy).
        let limits = limits_of(biped, state.support);
        let (error, gimbal, outside) = crate::normal::build(
            &self.settings,
            &mut self.integral,
            biped,
            state,
            reference,
            dt,
            &limits,
            &mut self.work,
        );
        let n = &self.work;
        if !error.iter().all(|v| v.is_finite()) {
            // Unusable model (e.g. NaN segment lengths): report it, do not move.
            return StepReport {
                status: StepStatus::InvalidInput,
                flags: StepFlags {
                    outside_limits: outside,
                    gimbal_lock: gimbal,
                    ..StepFlags::default()
                },
                error,
                theta_dot: JointVector::zeros(),
                qp: zero_qp,
            };
        }
        let mut theta_dot = JointVector::zeros();
        let qp = solve(n, self.settings.max_qp_iterations, &mut theta_dot);
        let mut flags = StepFlags {
            limits_active: qp.active > 0,
            near_singular: qp.min_pivot < self.settings.singular_pivot,
            gimbal_lock: gimbal,
            outside_limits: outside,
            iteration_limit: !qp.converged,
        };
        if theta_dot.iter().any(|v| !v.is_finite()) {
            theta_dot = JointVector::zeros();
            flags.iteration_limit = true;
        }
        for (j, l) in limits.iter().enumerate() {
            let q = state.theta[j];
            let v = theta_dot[j].clamp(n.lo[j], n.hi[j]);
            theta_dot[j] = v;
            let next = q + v * dt;
            // Round-off must not carry a joint that was inside its range outside it.
            state.theta[j] = if q >= l.lower && q <= l.upper {
                next.clamp(l.lower, l.upper)
            } else {
                next
            };
        }
        let status = if flags.outside_limits {
            StepStatus::OutsideLimits
        } else if flags.iteration_limit {
            StepStatus::IterationLimit
        } else if flags.gimbal_lock {
            StepStatus::GimbalLock
        } else if flags.near_singular {
            StepStatus::NearSingular
        } else if flags.limits_active {
            StepStatus::LimitsActive
        } else {
            StepStatus::Tracking
        };
        StepReport {
            status,
            flags,
            error,
            theta_dot,
            qp,
        }
    }

    /// Position IK by repeated steps toward a fixed `target` (ẋ_ref = 0) until every
    /// weighted row's |error| ≤ `tolerance` or `max_iterations` steps; returns the last
    /// report and the number of steps. With [`IkSettings::newton`] each step is one
    /// (damped, bounded) Gauss–Newton step.
    pub fn solve_position(
        &mut self,
        biped: &Biped,
        state: &mut FloatingState,
        target: &TaskVector,
        dt: f64,
        tolerance: f64,
        max_iterations: u32,
    ) -> (StepReport, u32) {
        let reference = TaskReference::hold(*target);
        let mut last = self.step(biped, state, &reference, dt);
        let mut n = 1;
        while n < max_iterations {
            let x = crate::forward(biped, state);
            let e = task_error(target, &x);
            let done = e
                .iter()
                .zip(self.settings.weights)
                .all(|(e, w)| w == 0.0 || e.abs() <= tolerance);
            if done || last.status == StepStatus::InvalidInput {
                break;
            }
            last = self.step(biped, state, &reference, dt);
            n += 1;
        }
        (last, n)
    }
}

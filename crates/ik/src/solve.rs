//! The weighted least-squares IK step (eq. 8.38–8.39) with the PI correction of the
//! reference velocities (eq. 8.40), joint position/velocity bounds, and the integration
//! of θ̇.
//!
//! Per call, in this order:
//! 1. x = K(θ) and J_A(θ) ([`crate::forward`], [`crate::jacobian_into`]);
//! 2. e = x_ref − x, ∫e += e·dt (clamped), v = ẋ_ref + G e + G_i ∫e (eq. 8.40; ruling:
//!    the correction is added to the sample's feed-forward ẋ_ref, not accumulated into
//!    ẋ_ref(s+1) recursively as the printed form reads, which would turn the P term into
//!    an integral and the I term into a double integral);
//! 3. θ̇ = argmin ‖W^½(J θ̇ − v)‖² + λ²‖θ̇‖² subject to the velocity box that keeps θ + θ̇ dt
//!    inside the position limits and |θ̇| ≤ v_max (eq. 8.39 when no bound is active and
//!    λ² → 0), solved by [`crate::solve_box_qp`];
//! 4. θ ← θ + θ̇ dt.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

use crate::boxqp::{BoxQpReport, solve_box_qp};
use crate::floating::joint;
use crate::floating::{DOF, FloatingState, JointVector, leg_joint_of};
use crate::jacobian::{
    Jacobian, TASKS, TaskVector, jacobian_into, row_support, task, task_error, task_vector,
};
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

/// The weighted IK with PI correction; holds the integral of the error and the work
/// matrices (no allocation, ~3 KB).
#[derive(Clone, Debug)]
pub struct IkSolver {
    /// Settings (validated in [`IkSolver::new`]).
    settings: IkSettings,
    /// ∫ e dt, task units × s.
    integral: TaskVector,
    jac: Jacobian,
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

impl IkSolver {
    /// A solver with validated settings and a zero integral.
    pub fn new(settings: IkSettings) -> Result<Self, IkError> {
        settings.validate()?;
        Ok(Self {
            settings,
            integral: TaskVector::zeros(),
            jac: Jacobian::zeros(),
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
        let k = state.kinematics(biped);
        let (x, gimbal) = task_vector(state, &k);
        jacobian_into(&k, &mut self.jac);
        let e = task_error(&reference.x, &x);
        let s = &self.settings;
        let mut v = reference.xdot;
        // A non-finite error (NaN geometry) must not poison the integral for good.
        let integrate = e.iter().all(|v| v.is_finite());
        for r in 0..TASKS {
            let lim = s.integral_limit;
            if integrate {
                self.integral[r] = (self.integral[r] + e[r] * dt).clamp(-lim, lim);
            }
            v[r] += s.gain_p[r] * e[r] + s.gain_i[r] * self.integral[r];
        }
        // H = Jᵀ W J + λ² I and g = Jᵀ W v as a sum of weighted row outer products over each
        // row's non-zero columns (J's block structure, see `row_support`), lower triangle
        // only, then mirrored: ~4× fewer flops than the dense product.
        let mut hl = [[0.0f64; DOF]; DOF];
        let mut gl = [0.0f64; DOF];
        for r in 0..TASKS {
            let w = s.weights[r];
            let n = row_support(r);
            if w == 0.0 || n == 0 {
                continue;
            }
            let mut row = [0.0f64; DOF];
            for (c, v) in row.iter_mut().enumerate().take(n) {
                *v = self.jac[(r, c)];
            }
            for i in 0..n {
                let wi = w * row[i];
                gl[i] += wi * v[r];
                // Plain slices of equal length: no bounds checks, vectorisable.
                for (hij, rj) in hl[i][..=i].iter_mut().zip(&row[..=i]) {
                    *hij += wi * rj;
                }
            }
        }
        for (r, c) in [
            (task::KNEE1, joint::STANCE_KNEE),
            (task::KNEE2, joint::SWING_KNEE),
        ] {
            hl[c][c] += s.weights[r];
            gl[c] += s.weights[r] * v[r];
        }
        for (i, row) in hl.iter_mut().enumerate() {
            row[i] += s.damping;
        }
        let h = SMatrix::<f64, DOF, DOF>::from_fn(|i, j| if j <= i { hl[i][j] } else { hl[j][i] });
        let g = SVector::<f64, DOF>::from(gl);
        let mut lo = SVector::<f64, DOF>::zeros();
        let mut hi = SVector::<f64, DOF>::zeros();
        let mut outside = false;
        let limits = limits_of(biped, state.support);
        for (j, l) in limits.iter().enumerate() {
            let q = state.theta[j];
            outside |= q < l.lower || q > l.upper;
            let (a, b) = l.velocity_box(q, dt);
            lo[j] = a;
            hi[j] = b;
        }
        (NormalEquations { h, g, lo, hi }, e, gimbal, outside)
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
        let finite = reference
            .x
            .iter()
            .chain(reference.xdot.iter())
            .chain(state.theta.iter())
            .all(|v| v.is_finite())
            && state.anchor.iter().all(|v| v.is_finite())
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
        let (n, error, gimbal, outside) = self.normal_equations(biped, state, reference, dt);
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
        let qp = solve(&n, self.settings.max_qp_iterations, &mut theta_dot);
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
        let limits = limits_of(biped, state.support);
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

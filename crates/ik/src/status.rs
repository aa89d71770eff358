//! What a step reports: status, flags and the step itself. Statuses are values, not
//! errors (see the crate's conventions).

use serde::{Deserialize, Serialize};

use crate::IkSettings;
use crate::boxqp::BoxQpReport;
use crate::floating::JointVector;
use crate::jacobian::TaskVector;

/// The most important thing that happened in a step (see [`StepReport::flags`] for all).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum StepStatus {
    /// Unconstrained weighted LS step, no bound active.
    Tracking,
    /// One or more joint bounds shaped the step (target beyond reach or too fast).
    LimitsActive,
    /// The posture is near-singular: the damping dominates some direction.
    NearSingular,
    /// A tracked frame is at the ZYX gimbal lock (pitch ±90°); rates are clamped.
    GimbalLock,
    /// Some joint started outside its position limits; it is driven back at full speed.
    OutsideLimits,
    /// The bounded QP hit its iteration cap; the step is feasible but not optimal.
    IterationLimit,
    /// Non-finite reference, state or dt: no step was taken.
    InvalidInput,
}

/// Every condition seen in a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct StepFlags {
    /// Some bound was active.
    pub limits_active: bool,
    /// Near-singular posture.
    pub near_singular: bool,
    /// Gimbal lock of a tracked frame.
    pub gimbal_lock: bool,
    /// Some joint was outside its position limits at the start of the step.
    pub outside_limits: bool,
    /// QP iteration cap hit.
    pub iteration_limit: bool,
}

/// Result of one IK step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepReport {
    /// The main status.
    pub status: StepStatus,
    /// All conditions.
    pub flags: StepFlags,
    /// Tracking error e = x_ref − x *before* the step (angles wrapped), task units.
    pub error: TaskVector,
    /// The joint velocity applied, rad/s.
    pub theta_dot: JointVector,
    /// The bounded QP's report.
    pub qp: BoxQpReport,
}

impl StepReport {
    /// Largest |e_i| over the rows with non-zero weight, task units.
    #[must_use]
    pub fn max_error(&self, settings: &IkSettings) -> f64 {
        self.error
            .iter()
            .zip(settings.weights)
            .filter(|(_, w)| *w > 0.0)
            .fold(0.0, |m, (e, _)| m.max(e.abs()))
    }
}

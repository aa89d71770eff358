//! poise-ik: the biped of Rosati (2022, seed 001) ch. 6 and §8.1–8.4 in Rust —
//! Denavit–Hartenberg chains, the 14-DOF biped, the 15-DOF floating-support model with
//! its four support models, analytic Jacobians with ZYX-angle rates, weighted
//! least-squares IK with the PI correction of eq. 8.40 and joint limits, analytic leg
//! IK (§6.2), segment angles (eq. 8.5–8.9, Algorithm 1), Newington–Gage hip joint
//! centres (eq. 8.1–8.4) and URDF export.
//!
//! ```text
//!  Segments (l1…l8) ─┐                  ┌─ FloatingState { support, anchor, θ[15] }
//!  JointLimits ──────┴─ Biped ─ fk ─────┤      │ kinematics → T(0→CoG), T(0→F1), T(0→F2)
//!                        │              │      │ task_vector x[17], jacobian J_A[17×15]
//!                        └─ urdf        │      ▼
//!                                       └─ IkSolver::step(x_ref, ẋ_ref, dt)
//!                                           e = x_ref − x; v = ẋ_ref + G e + G_i ∫e
//!                                           θ̇ = argmin ‖W½(Jθ̇ − v)‖² + λ²‖θ̇‖², lo ≤ θ̇ ≤ hi
//!                                           θ ← θ + θ̇ dt  → StepReport { status, … }
//! ```
//!
//! ```
//! use poise_ik::{Biped, FloatingState, IkSettings, IkSolver, Support, TaskReference};
//! let biped = Biped::from_height(1.75).unwrap();
//! let mut state = FloatingState::standing(&biped, Support::LEFT_HEEL, 0.2);
//! let mut target = poise_ik::forward(&biped, &state);
//! target[poise_ik::task::COG_POSITION + 2] -= 0.01; // lower the CoG by 1 cm
//! let mut ik = IkSolver::new(IkSettings::newton(0.01)).unwrap();
//! let (_, n) = ik.solve_position(&biped, &mut state, &target, 0.01, 1e-9, 10);
//! assert!(n <= 10);
//! ```
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate alloc;

mod math;

pub mod analytic;
pub mod angles;
pub mod biped;
pub mod boxqp;
pub mod com;
pub mod dh;
mod error;
pub mod floating;
pub mod hjc;
pub mod jacobian;
#[rustfmt::skip]
mod ldl15;
pub mod limits;
mod normal;
pub mod pose;
#[cfg(feature = "std")]
pub mod qp;
pub mod segments;
pub mod settings;
pub mod solve;
mod standing;
pub mod status;
pub mod urdf;

pub use analytic::{Analytic, SagittalAngles, frontal_ik, leg_ik, sagittal_ik};
pub use angles::{Zyx, rotation_between, zyx_branches, zyx_from_rotation};
pub use biped::{
    Biped, BipedFrames, BipedJoints, LegFrames, LegJoints, Side, Support, SupportPoint,
};
pub use boxqp::{BoxQpReport, solve_box_qp};
pub use com::{SegmentMasses, whole_body_com};
pub use dh::{DhChain, DhRow, thesis_leg};
pub use error::IkError;
pub use floating::{DOF, FloatingState, JointVector, Kinematics, joint};
pub use hjc::{HipJointCentres, HjcSubject, PelvisMarkers, hip_joint_centres};
pub use jacobian::{
    Jacobian, TASKS, TaskVector, forward, jacobian, jacobian_into, task, task_error, task_vector,
};
pub use limits::{JointLimit, JointLimits, LegLimits};
pub use pose::{Axis, Pose, rotation_zyx};
pub use segments::Segments;
pub use settings::IkSettings;
pub use solve::{IkSolver, TaskReference};
pub use status::{StepFlags, StepReport, StepStatus};
pub use urdf::{UrdfOptions, write_urdf};

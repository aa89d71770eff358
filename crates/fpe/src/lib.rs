//! poise-fpe: will one step save it? The LIPM capture point and capture regions
//! (Koolen et al. 2012), the planar foot placement estimator (Wight 2008) and the
//! spherical-inverted-pendulum foot placement estimator, SFPE (Menga 2021, *Appl. Sci.*
//! 11:1588), in bounded time and without a heap.
//!
//! ```text
//!  pivot, CoM c, ċ, heading ─► StepAdvisor::assess ─┬─► capture point ξ, 0/1/2-step regions
//!                                                   ├─► planar FPE (impact now)
//!                                                   └─► 45° rule → model (a)/(b) → SIP state
//!                                                       (eq. 29) → SFPE (eq. 21–28, LM)
//!                                                   ══► StepRequirement: none / step at p / not enough
//!  SIP + (α, α_z) ─► simulate (RK4 → impact → RK4): the test oracle
//!  gait plan (eq. 30) ─► walk: steps, impacts, energy added per step, halt by the SFPE
//! ```
//!
//! ```
//! use nalgebra::Vector3;
//! use poise_fpe::{Body, StepAdvisor, StepInput, StepRequirement, StepSettings};
//!
//! let advisor = StepAdvisor::new(Body::default(), StepSettings::default())?;
//! let advice = advisor.assess(&StepInput {
//!     pivot: Vector3::zeros(),
//!     com: Vector3::new(0.05, 0.02, 0.97),
//!     com_velocity: Vector3::new(0.45, 0.15, -0.02),
//!     heading: 0.0,
//! })?;
//! assert!(matches!(advice.requirement, StepRequirement::Step { .. }));
//! # Ok::<(), poise_fpe::FpeError>(())
//! ```
//!
#![doc = include_str!("../DERIVATION.md")]
#![no_std]
#![forbid(unsafe_code)]

mod anthropometry;
mod body;
mod capture;
mod error;
mod fpe2d;
mod gait;
mod impact;
pub mod lm;
mod math;
mod recovery;
mod sfpe;
mod simulate;
mod sip;
mod step;

pub use body::Body;
pub use capture::{CaptureRegions, CaptureSettings, capture_point, capture_regions};
pub use error::{FpeError, Quantity};
pub use fpe2d::{Fpe2d, PlanarState, fpe2d, point_mass_closed_form};
pub use gait::{GaitPlan, GaitSummary, StepRecord, walk};
pub use impact::{Impact, impact, inter_leg_cos, leg_angles};
pub use lm::{LmSettings, LmStatus};
pub use recovery::{Push, PushScenario, RecoveryModel, SipFromCog, push_scenario, sip_from_cog};
pub use sfpe::{
    SfpeHint, SfpeResult, SfpeSettings, SfpeStatus, SfpeStep, solve as sfpe,
    solve_reference as sfpe_reference, solve_warm as sfpe_warm,
};
pub use simulate::{SimSettings, StepOutcome, accelerations, impact_about_b, rk4, simulate_step};
pub use sip::{
    STANDARD_GRAVITY, Sip, SipState, inertia_in_leg_frame, landing_alpha, leg_frame, rot_y, rot_z,
    swing_leg_direction,
};
pub use step::{StepAdvice, StepAdvisor, StepInput, StepRequirement, StepSettings, StepSource};

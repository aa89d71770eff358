//! poise-saddle: the bipedal saddle space (Tiseo, Veluvolu & Ang 2018, *Bioinspir.
//! Biomim.* 14 015001).
//!
//! Two inverted pendula — the legs, of lengths h_L and h_R, pivoting on the extrapolated
//! CoPs p_L and p_R — carry one mass. Their hemispheres meet along a line (the saddle
//! line); the saddle frame (SS) puts y_SS along p_R → p_L and x_SS along that line, with
//! its origin at the saddle point s0.
//!
//! ```text
//!  p_L, p_R, h_L, h_R ──► SaddleFrame (eq. 1, A.2–A.5) ──► s0, λ, TS ↔ SS
//!          CoM c, v ──┬─► potential (eq. 2–4): h_CoM, U, F   (or out of reach)
//!                     ├─► CoM in SS ──────────┐
//!                     └─► XCoM c + v/ω0 ──────┴─► BoS / MoS (eq. 9): inside?, margin
//!
//!  v_des, d_SL, d_SW ──► gait: cadence, A_y (eq. 5–6), swing foot (eq. 7),
//!                        heel strike (eq. 8), phase-portrait limits (fig. 4)
//! ```
//!
//! ```
//! use nalgebra::{Vector2, Vector3};
//! use poise_saddle::{SaddleInput, SaddleSpace};
//!
//! let space = SaddleSpace::default();
//! let state = space.evaluate(&SaddleInput {
//!     left: Vector2::new(0.0, 0.1),
//!     right: Vector2::new(0.0, -0.1),
//!     h_left: 1.0,
//!     h_right: 1.0,
//!     com: Vector3::new(0.02, 0.0, 0.99),
//!     com_velocity: Vector3::new(1.0, 0.0, 0.0),
//!     mass: 80.0,
//! })?;
//! assert!(state.frame.lambda.abs() < 1e-12);
//! assert!(state.com_margin.inside && !state.xcom_margin.inside);
//! # Ok::<(), poise_saddle::SaddleError>(())
//! ```
//!
//! Entry points: [`SaddleSpace::evaluate`] (everything above, per sample) and
//! [`SaddleSpace::margins`] (frame and both margins only, for tight loops); the pieces
//! ([`SaddleFrame`], [`potential`], [`BaseOfSupport`], [`gait`]) are public too.
//!
//! `no_std`, no allocation, no panics on bad numbers: inputs that cannot be evaluated
//! return [`SaddleError`]; conditions of normal operation are status values.
#![no_std]
#![forbid(unsafe_code)]

mod error;
mod frame;
pub mod gait;
mod math;
mod potential;
mod settings;
mod space;
mod support;

pub use error::{Quantity, SaddleError, SettingsError};
pub use frame::SaddleFrame;
pub use gait::{
    ComTrajectory, GaitSample, GaitSettings, LateralAmplitude, LateralOscillator,
    PhasePortraitLimits, SwingFoot, cadence, heel_strike_leg_length,
    lateral_amplitude_eq6_as_printed, leg_length, phase_portrait_limits, swing_foot_x,
};
pub use potential::{LegHeight, Legs, Potential, PotentialStatus, Side, leg_height, potential};
pub use settings::{DEFAULT_HEEL_TO_COP, STANDARD_GRAVITY, SaddleSettings, XcomLength};
pub use space::{Margins, SaddleInput, SaddleSpace, SaddleState, SaddleSummary};
pub use support::{BaseOfSupport, Margin, natural_frequency, xcom};

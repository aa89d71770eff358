//! poise: balance assessment from what a gait lab, a humanoid or an exoskeleton records
//! — samples in, verdicts out, one per sample, streaming.
//!
//! ```text
//!  C3D / MCAP / CSV (adapters: poise-cli, poise-py; no I/O here)
//!      │ frames of named markers (m, TS)           │ or: CoM state + foot contacts
//!      ▼                                           │
//!  MarkerMap (names → roles, presets, substitutions)│
//!      ▼                                           │
//!  MarkerFrontEnd: CoM (eq. B.1), CoPs (eq. B.2),   │
//!    causal filters, gait events (§8.1, Zeni,       │
//!    force threshold), step metrics                 │
//!      ▼                                           ▼
//!                       Sample ──► Assessor::assess ──► Verdict
//!                                  (poise-saddle: frame, U, BoS/MoS, XCoM;
//!                                   poise-zmp: support polygon, ZMP, capture point)
//! ```
//!
//! # Call order
//! 1. Set-up (may fail, returns [`SettingsError`] naming the bad field):
//!    [`Subject`] (or [`Subject::from_record`] with a recording's values),
//!    [`MarkerMap::resolve`] with the recording's labels and a [`Preset`],
//!    [`MarkerFrontEnd::new`] with the frame rate, [`Assessor::new`].
//! 2. Per frame: [`MarkerFrontEnd::push`] → `Option<Sample>` (delayed by
//!    [`MarkerFrontEnd::lag`] frames) + gait events; [`Assessor::assess`] on each sample →
//!    [`Verdict`]. Never panics, never allocates.
//! 3. End of recording: [`MarkerFrontEnd::finish`] until `None`, assessing each sample.
//!
//! Callers that already have a CoM state and foot contacts (an exoskeleton) build
//! [`Sample`]s themselves and skip the front end.
//!
//! ```
//! use nalgebra::Vector3;
//! use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject, VerdictClass};
//!
//! let mut a = Assessor::new(AssessorSettings::default(), Subject::default())?;
//! let feet = [
//!     FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
//!     FootSample::from_cop(Vector3::new(0.0, -0.1, 0.0), Contact::On),
//! ];
//! let s = Sample::new(0.0, Vector3::new(0.0, 0.0, 0.95), Some(Vector3::zeros()), feet);
//! let v = a.assess(&s);
//! assert_eq!(v.class, VerdictClass::Stable);
//! # Ok::<(), poise::SettingsError>(())
//! ```
#![no_std]
#![forbid(unsafe_code)]

pub mod appendix_b;
mod assess;
mod error;
pub mod events;
pub mod filter;
mod frontend;
pub mod markers;
mod math;
mod sample;
mod subject;
mod verdict;

pub use poise_fpe as fpe;
pub use poise_saddle as saddle;
pub use poise_saddle::Side;
pub use poise_zmp as zmp;

pub use assess::{Assessor, AssessorSettings, StreamState, SupportPolygon, support_polygon};
pub use error::SettingsError;
pub use events::{Detector, EventBuffer, EventKind, GaitEvent, StepMetrics};
pub use frontend::{ContactSource, FrameOutput, FrontEndSettings, MarkerFrontEnd};
pub use markers::{MarkerMap, Missing, Preset, Role, Substitutions};
pub use sample::{Contact, FootSample, MAX_PLATES, PlateSample, Sample, SupportPhase, side_index};
pub use subject::{
    DEFAULT_HEEL_TO_COP, LEG_LENGTH_PER_HEIGHT, Subject, SubjectDefaults, SubjectRecord,
};
pub use verdict::{Input, Reason, Verdict, VerdictClass};

//! The control tick of the poise exoskeleton firmware, shared by the Cortex-M4F binary
//! (`src/main.rs`) and its host twin (`tests/`, `examples/`), so both run the same code.
//!
//! ```text
//!  joint encoders + IMU + foot switches           a Sample from elsewhere
//!   (JointReading, f32 from the sensor buffer)     (e.g. markers, host twin)
//!        │ fk::FootKinematics::sample                    │
//!        │  (poise-ik FK: CoM, heel, meta, toe; leg       │
//!        │   odometry anchors the stance foot)            │
//!        ▼                                                ▼
//!      Sample ─────────────► Controller::tick ◄──── ZMP reference N_L + 1 ahead
//!                              ├─ poise::Assessor::assess  (every tick, 1 kHz)
//!                              └─ poise_zmp::PreviewController::step
//!                                  (every PREVIEW_DECIMATION-th tick, 200 Hz)
//!                              ▼
//!                          TickOutput ──► record::encode ──► [u32; RECORD_WORDS]
//!                                          (the static output buffer on the MCU)
//! ```
//!
//! No allocation, no panics: every fallible call returns a status that lands in the
//! output record. `#![forbid(unsafe_code)]`.
#![no_std]
#![forbid(unsafe_code)]

pub mod fk;
pub mod planner;
pub mod record;
pub mod tick;

pub use fk::{FootKinematics, JointReading};
pub use planner::WalkPlanner;
pub use record::{RECORD_WORDS, decode, encode};
pub use tick::{Controller, PREVIEW_DECIMATION, PREVIEW_HORIZON, TickInput, TickOutput};

//! poise-zmp: ZMP reference plans, CoM generation by Kajita's preview control and by
//! Tedrake's closed-form LQR, capture point and support polygons (seed 001, Rosati
//! 2022, §3.5–3.6 and §8.2; DESIGN §4).
//!
//! ```text
//! footsteps ──► plan::FootstepPlan ──► ZMP reference p_ref(t) (piecewise linear)
//!                   │                        │
//!                   │ support polygons       ├──► preview::PreviewController::step  (no_std, per sample)
//!                   ▼                        ├──► closed_form::ClosedFormLqr::plan   (no_std, whole walk)
//!     foot::support_polygon ──┐              └──► [std] whole_trial / mpc (faer / clarabel)
//!                             ▼
//!     polygon::ConvexPolygon::signed_distance(ZMP, CoP, capture::capture_point(c, ċ, ω0))
//! ```
//!
//! The core is `#![no_std]`, allocates nothing and never panics on bad numbers: calls
//! return `Result<_, ZmpError>`. Units are SI; the ground frame is TS (x forward,
//! y left, z up).
//!
//! ```
//! use nalgebra::Vector2;
//! use poise_zmp::{FootPose, Side, SoleRectangle, support_polygon, capture_point, Omega0};
//! let feet = [FootPose::new(0.0, 0.1, 0.0, Side::Left), FootPose::new(0.0, -0.1, 0.0, Side::Right)];
//! let poly = support_polygon(&feet, &SoleRectangle::default()).unwrap();
//! let xi = capture_point(&Vector2::new(0.0, 0.0), &Vector2::new(0.3, 0.0), Omega0::new(0.8, 9.81).unwrap());
//! assert!(poly.signed_distance(&xi) > 0.0); // ξ = 0.0857 m ahead: still inside the toes
//! ```
#![no_std]
#![forbid(unsafe_code)]

#[cfg(feature = "std")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod capture;
pub mod cart_table;
pub mod closed_form;
pub mod error;
pub mod events;
pub mod expm;
pub mod foot;
mod hull;
mod math;
#[cfg(feature = "std")]
pub mod mpc;
pub mod plan;
pub mod polygon;
pub mod preview;
pub mod preview_gains;
pub mod riccati;
#[cfg(feature = "std")]
pub mod whole_trial;

pub use capture::{Omega0, capture_point, capture_point_velocity};
pub use cart_table::{CartTable, DiscreteCartTable};
pub use closed_form::{ClosedFormLqr, ClosedFormPlan, ClosedFormSettings, SegmentSolution};
pub use error::ZmpError;
pub use events::{EventStep, sample_event_steps};
pub use foot::{FootPose, Side, SoleRectangle, SupportPolygon, support_polygon};
pub use plan::{FootstepPlan, GaitTiming, Phase, PolySegment, straight_walk};
pub use polygon::ConvexPolygon;
pub use preview::{PreviewController, PreviewGains, PreviewOutput};
pub use preview_gains::{FeedbackGains, PreviewSettings, solve_gains};
pub use riccati::RiccatiSettings;

//! Gait generation from the saddle space: the lateral oscillator and CoM trajectory
//! (eq. 5–6), the swing-foot AP trajectory (eq. 7), the heel-strike leg length (eq. 8)
//! and the phase-portrait limits of fig. 4.

mod heel;
mod oscillator;
mod phase;
mod swing;
mod trajectory;

pub use heel::{LEG_LENGTH_RATIO, heel_strike_leg_length, leg_length};
pub use oscillator::{LateralOscillator, cadence, lateral_amplitude_eq6_as_printed};
pub use phase::{PhasePortraitLimits, phase_portrait_limits};
pub use swing::{SwingFoot, swing_foot_x};
pub use trajectory::{ComTrajectory, GaitSample, GaitSettings, LateralAmplitude};

//! Rust forms of the JSON messages (serde), shared by import, assess and plot.

use serde::{Deserialize, Serialize};

/// A Foxglove/ROS time: whole seconds and nanoseconds (`{sec, nsec}`).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Eq, Default, PartialOrd, Ord)]
pub struct Time {
    /// Whole seconds since the recording's epoch, s.
    pub sec: u32,
    /// Nanoseconds within the second, ns (< 10⁹).
    pub nsec: u32,
}

impl Time {
    /// From nanoseconds (an MCAP log time); saturates past year 2106.
    #[must_use]
    pub fn from_nanos(ns: u64) -> Self {
        let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
        // The remainder is < 10⁹ and so fits a u32.
        let nsec = u32::try_from(ns % 1_000_000_000).unwrap_or(0);
        Self { sec, nsec }
    }

    /// To nanoseconds.
    #[must_use]
    pub fn to_nanos(self) -> u64 {
        u64::from(self.sec) * 1_000_000_000 + u64::from(self.nsec)
    }

    /// From seconds (negative or non-finite values clamp to 0), rounded to the nanosecond.
    #[must_use]
    pub fn from_seconds(s: f64) -> Self {
        if !(s.is_finite() && s > 0.0) {
            return Self::default();
        }
        // Rounded, saturating conversion is what `as` does for floats; 1e9·s < 2⁶⁴ here.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let ns = (s * 1e9).round() as u64;
        Self::from_nanos(ns)
    }

    /// To seconds.
    #[must_use]
    pub fn seconds(self) -> f64 {
        f64::from(self.sec) + f64::from(self.nsec) * 1e-9
    }
}

/// A 3-D point or vector, m (or m/s for velocities).
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct Vec3 {
    /// Forward, m.
    pub x: f64,
    /// Left, m.
    pub y: f64,
    /// Up, m.
    pub z: f64,
}

impl Vec3 {
    /// From an array.
    #[must_use]
    pub const fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    /// Whether all three components are finite.
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

/// One named marker; `position` is `None` (JSON `null`) when the marker was not seen.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct NamedPoint {
    /// Marker label, as in the recording (e.g. `LASI`).
    pub name: String,
    /// Position, m, task-space frame; `null` when missing.
    pub position: Option<Vec3>,
}

/// `poise.MarkerFrame`: every marker of one instant.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct MarkerFrame {
    /// Time of the frame.
    pub timestamp: Time,
    /// Coordinate frame of the positions (`world`: task space, x forward, y left, z up).
    pub frame_id: String,
    /// The markers.
    pub markers: Vec<NamedPoint>,
}

/// State of one foot in a [`BodyState`].
#[derive(Serialize, Deserialize, Clone, Copy, Debug, PartialEq, Default)]
pub struct FootState {
    /// Centre of pressure (or extrapolated CoP) of that foot on the ground, m.
    pub cop: Option<Vec3>,
    /// Whether the foot is in contact with the ground.
    pub contact: bool,
}

/// `poise.BodyState`: what a robot or exoskeleton knows about itself at one instant.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct BodyState {
    /// Time of the state.
    pub timestamp: Time,
    /// Coordinate frame (`world`).
    pub frame_id: String,
    /// Centre of mass, m.
    pub com: Option<Vec3>,
    /// Centre-of-mass velocity, m/s; `null` to let poise differentiate positions.
    pub com_velocity: Option<Vec3>,
    /// Left foot.
    pub left: FootState,
    /// Right foot.
    pub right: FootState,
}

/// `poise.GaitEvent`: an event marked in the recording (heel strike, toe off...), or
/// one `poise assess` detected.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct GaitEventMsg {
    /// Time of the event.
    pub timestamp: Time,
    /// Label as recorded (`Foot Strike`, `Foot Off`, ...).
    pub label: String,
    /// Side as recorded (`Left`, `Right`, or empty).
    pub context: String,
    /// The detector that found it (`heel_toe`, `zeni` or `force`); absent for an event
    /// marked in the recording (each detector reports every step, so a reader keeps one).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detector: Option<String>,
}

/// `poise.ForcePlate`: one force-plate sample, task-space frame.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq, Default)]
pub struct ForceSample {
    /// Time of the sample.
    pub timestamp: Time,
    /// Plate number, from 1.
    pub plate: u32,
    /// Ground reaction force on the body, N.
    pub force: Vec3,
    /// Moment about the plate's origin as recorded, N·m, plate axes.
    pub moment: Vec3,
    /// Centre of pressure on the ground, m; `null` when the plate is unloaded.
    pub cop: Option<Vec3>,
}

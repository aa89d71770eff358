//! One instant of input to the [`crate::Assessor`].

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::Side;
use crate::markers::{Missing, Substitutions};

/// Most force plates a [`Sample`] carries.
pub const MAX_PLATES: usize = 4;

/// Index of `side` in two-element per-foot arrays: left 0, right 1.
#[must_use]
pub const fn side_index(side: Side) -> usize {
    match side {
        Side::Left => 0,
        Side::Right => 1,
    }
}

/// What a foot is doing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Contact {
    /// Not known (no detector has decided yet).
    #[default]
    Unknown,
    /// In the air (swing).
    Off,
    /// On the ground, support point not known (e.g. from a force plate).
    On,
    /// On the ground on its heel (seed 001 §8.1 "heel support").
    Heel,
    /// On the ground on its forefoot (seed 001 §8.1 "tip support").
    Toe,
}

impl Contact {
    /// `Some(true)` on the ground, `Some(false)` in the air, `None` unknown.
    #[must_use]
    pub const fn loaded(self) -> Option<bool> {
        match self {
            Contact::Unknown => None,
            Contact::Off => Some(false),
            Contact::On | Contact::Heel | Contact::Toe => Some(true),
        }
    }
}

/// One foot at one instant (TS: x forward, y left, z up, origin on the ground; m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootSample {
    /// Extrapolated CoP (Tiseo 2018 eq. B.2), z above the ground (m). The pivot of the
    /// foot's pendulum; only x, y enter the saddle space.
    pub cop: Vector3<f64>,
    /// Heel point (m), if known: with `mt1`, `mt5` and `toe` it gives the support polygon.
    pub heel: Option<Vector3<f64>>,
    /// 1st metatarsal head (m), if known.
    pub mt1: Option<Vector3<f64>>,
    /// 5th metatarsal head (m), if known.
    pub mt5: Option<Vector3<f64>>,
    /// Most distal forefoot point (toe marker, or its substitute), if known (m).
    pub toe: Option<Vector3<f64>>,
    /// Foot pitch θ_foot (rad, sole to ground, toes up positive) for eq. 8; NaN if
    /// unknown (no heel-strike extension then).
    pub pitch: f64,
    /// Ground contact.
    pub contact: Contact,
}

impl FootSample {
    /// A foot known only by its extrapolated CoP (m) and contact.
    #[must_use]
    pub fn from_cop(cop: Vector3<f64>, contact: Contact) -> Self {
        Self {
            cop,
            heel: None,
            mt1: None,
            mt5: None,
            toe: None,
            pitch: f64::NAN,
            contact,
        }
    }
}

/// One force plate reading in TS.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlateSample {
    /// Ground reaction force on the body (N), z up positive when loaded.
    pub force: Vector3<f64>,
    /// CoP on the ground (m); meaningless (may be NaN) when unloaded.
    pub cop: Vector2<f64>,
}

/// Support phase, from the contacts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum SupportPhase {
    /// Contacts not known.
    #[default]
    Unknown,
    /// Both feet on the ground.
    Double,
    /// Only the left foot on the ground.
    LeftSingle,
    /// Only the right foot on the ground.
    RightSingle,
    /// No foot on the ground.
    Flight,
}

impl SupportPhase {
    /// The phase from two contacts (left, right).
    #[must_use]
    pub const fn from_contacts(left: Contact, right: Contact) -> Self {
        match (left.loaded(), right.loaded()) {
            (Some(true), Some(true)) => SupportPhase::Double,
            (Some(true), Some(false)) => SupportPhase::LeftSingle,
            (Some(false), Some(true)) => SupportPhase::RightSingle,
            (Some(false), Some(false)) => SupportPhase::Flight,
            _ => SupportPhase::Unknown,
        }
    }

    /// The stance side in single support.
    #[must_use]
    pub const fn stance(self) -> Option<Side> {
        match self {
            SupportPhase::LeftSingle => Some(Side::Left),
            SupportPhase::RightSingle => Some(Side::Right),
            _ => None,
        }
    }
}

/// One instant of input: what the [`crate::Assessor`] needs, whoever measured it.
///
/// TS frame (x forward, y left, z up, origin on the ground), SI units. Build it by hand
/// (exoskeleton: CoM estimate + foot contacts), or from markers with
/// [`crate::MarkerFrontEnd`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Time (s), strictly increasing from sample to sample.
    pub t: f64,
    /// CoM position (m), z above the ground.
    pub com: Vector3<f64>,
    /// CoM velocity (m/s); `None` → the assessor differentiates successive samples.
    pub com_velocity: Option<Vector3<f64>>,
    /// CoM acceleration (m/s²); `None` → no cart-table ZMP.
    pub com_acceleration: Option<Vector3<f64>>,
    /// Left and right foot ([`side_index`]).
    pub feet: [FootSample; 2],
    /// Measured CoP (m, ground), e.g. from force plates; `None` → from `plates`.
    pub cop: Option<Vector2<f64>>,
    /// Force plates (TS); unused slots `None`.
    pub plates: [Option<PlateSample>; MAX_PLATES],
    /// Marker substitutions made to build this sample (reported, never silent).
    pub substitutions: Substitutions,
    /// Required marker roles missing in this sample: non-empty → invalid-input verdict.
    pub missing: Missing,
}

impl Sample {
    /// A sample from a CoM state and two feet; no plates, no measured CoP.
    #[must_use]
    pub fn new(
        t: f64,
        com: Vector3<f64>,
        com_velocity: Option<Vector3<f64>>,
        feet: [FootSample; 2],
    ) -> Self {
        Self {
            t,
            com,
            com_velocity,
            com_acceleration: None,
            feet,
            cop: None,
            plates: [None; MAX_PLATES],
            substitutions: Substitutions::default(),
            missing: Missing::default(),
        }
    }

    /// The support phase from the feet's contacts.
    #[must_use]
    pub fn phase(&self) -> SupportPhase {
        SupportPhase::from_contacts(self.feet[0].contact, self.feet[1].contact)
    }

    /// The measured CoP: `cop` if given, else the Fz-weighted mean of the plate CoPs
    /// loaded above `min_force` (N), else `None`.
    #[must_use]
    pub fn measured_cop(&self, min_force: f64) -> Option<Vector2<f64>> {
        if let Some(c) = self.cop {
            return Some(c);
        }
        let mut sum = Vector2::zeros();
        let mut fz = 0.0;
        // Over the slots rather than `iter().flatten()`: a loop of known length over an
        // array unrolls; the flattening adapter's loop does not.
        for p in &self.plates {
            if let Some(p) = p
                && p.force.z > min_force
                && p.cop.x.is_finite()
                && p.cop.y.is_finite()
            {
                sum += p.cop * p.force.z;
                fz += p.force.z;
            }
        }
        (fz > 0.0).then(|| sum / fz)
    }
}

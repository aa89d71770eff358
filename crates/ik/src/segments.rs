//! Segment lengths l1…l8 of the thesis biped (ch. 6, fig. 6.1), with defaults from an
//! anthropometric table.

use serde::{Deserialize, Serialize};

use crate::IkError;

/// Segment lengths of the biped, m. The names follow the thesis (ch. 6 DH table and
/// §6.2), with this geometric meaning in poise's model (all joint angles zero = upright,
/// legs vertical, feet flat; x forward, y left, z up):
///
/// ```text
///   CoG/pelvis frame P ──l1 (lateral)── hip yaw axis
///        │ l2 (down)                      │ l3 (down, hip axis offset, 0 for a human)
///                                       hip roll + pitch (hip joint centre, HJC)
///                                         │ l4 thigh
///                                       knee (pitch)
///                                         │ l5 shank
///                                       ankle pitch
///                                         │ l6 (down, ankle axis offset, 0 for a human)
///                                       ankle roll
///                                         │ l8 ankle height
///              heel ── heel ── meta (sole below the ankle) ── l7 ── toe joint (MTP)
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segments {
    /// Lateral distance CoG frame → hip joint centre (half the hip-joint separation), m.
    pub l1: f64,
    /// Vertical distance CoG frame → hip yaw axis, m.
    pub l2: f64,
    /// Vertical offset hip yaw axis → hip roll/pitch axes, m (≥ 0; 0 for a spherical hip).
    pub l3: f64,
    /// Thigh: hip joint centre → knee, m.
    pub l4: f64,
    /// Shank: knee → ankle pitch axis, m.
    pub l5: f64,
    /// Vertical offset ankle pitch → ankle roll axis, m (≥ 0; 0 for a human ankle).
    pub l6: f64,
    /// Foot: meta (sole point below the ankle) → toe joint (MTP), forward, m.
    pub l7: f64,
    /// Ankle height: ankle roll axis → sole, m.
    pub l8: f64,
    /// Heel: meta → heel contact point, backward, m.
    pub heel: f64,
}

/// Segment-length fractions of body height H (Drillis & Contini 1966, as drawn in
/// Winter, *Biomechanics and Motor Control of Human Movement*, 4th ed. 2009, fig. 4.1).
pub mod winter {
    /// Height of the hip joint (greater trochanter) above the floor, × H.
    pub const HIP_HEIGHT: f64 = 0.530;
    /// Height of the knee joint, × H.
    pub const KNEE_HEIGHT: f64 = 0.285;
    /// Height of the ankle joint (malleolus), × H.
    pub const ANKLE_HEIGHT: f64 = 0.039;
    /// Foot length, × H.
    pub const FOOT_LENGTH: f64 = 0.152;
    /// Hip width (bi-trochanteric breadth), × H. About twice the hip-joint-centre
    /// separation, so not used for l1 (see [`HJC_SEPARATION`]).
    pub const HIP_WIDTH: f64 = 0.191;
    /// Hip-joint-centre separation, × H: poise's Newington–Gage HJCs on the Schreiber &
    /// Moissenet (2019) recordings give 0.150–0.173 m for H = 1.655–1.78 m, ≈ 0.092 H
    /// (`tests/real_data.rs`). Not a Winter value: Winter gives no HJC separation.
    pub const HJC_SEPARATION: f64 = 0.092;
    /// Shoulder (glenohumeral) height, × H.
    pub const SHOULDER_HEIGHT: f64 = 0.818;
    /// Whole-body centre of mass height standing, × H (≈ 55 % of height, Winter 2009 ch. 4).
    pub const COM_HEIGHT: f64 = 0.55;
}

impl Segments {
    /// Defaults for a body height `height` (m) from [`winter`]: thigh = (0.530 − 0.285) H,
    /// shank = (0.285 − 0.039) H, ankle height 0.039 H, l1 = ½ · 0.092 H (half the
    /// hip-joint-centre separation, [`winter::HJC_SEPARATION`] — pass measured values when
    /// known, e.g. from [`crate::hip_joint_centres`]), l2 = (0.55 − 0.530) H (CoG frame at
    /// the whole-body CoM height), foot length 0.152 H split ¼ behind / ¾ in front of
    /// the ankle (heel = 0.25, l7 = 0.75 of the foot length: the MTP joint lies near the
    /// front of the sole), l3 = l6 = 0 (spherical hip, intersecting ankle axes).
    pub fn from_height(height: f64) -> Result<Self, IkError> {
        if !(height.is_finite() && height > 0.0) {
            return Err(IkError::InvalidLength("height"));
        }
        use winter::*;
        let foot = FOOT_LENGTH * height;
        Ok(Self {
            l1: 0.5 * HJC_SEPARATION * height,
            l2: (COM_HEIGHT - HIP_HEIGHT) * height,
            l3: 0.0,
            l4: (HIP_HEIGHT - KNEE_HEIGHT) * height,
            l5: (KNEE_HEIGHT - ANKLE_HEIGHT) * height,
            l6: 0.0,
            l7: 0.75 * foot,
            l8: ANKLE_HEIGHT * height,
            heel: 0.25 * foot,
        })
    }

    /// Checks every length: finite; l1, l4, l5, l7, l8, heel > 0; l2, l3, l6 ≥ 0.
    pub fn validate(&self) -> Result<(), IkError> {
        let positive = [
            (self.l1, "l1"),
            (self.l4, "l4"),
            (self.l5, "l5"),
            (self.l7, "l7"),
            (self.l8, "l8"),
            (self.heel, "heel"),
        ];
        for (v, name) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(IkError::InvalidLength(name));
            }
        }
        for (v, name) in [(self.l2, "l2"), (self.l3, "l3"), (self.l6, "l6")] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(IkError::InvalidLength(name));
            }
        }
        Ok(())
    }
}

impl Default for Segments {
    /// [`Segments::from_height`] for H = 1.75 m.
    fn default() -> Self {
        let h = 1.75;
        let foot = winter::FOOT_LENGTH * h;
        Self {
            l1: 0.5 * winter::HJC_SEPARATION * h,
            l2: (winter::COM_HEIGHT - winter::HIP_HEIGHT) * h,
            l3: 0.0,
            l4: (winter::HIP_HEIGHT - winter::KNEE_HEIGHT) * h,
            l5: (winter::KNEE_HEIGHT - winter::ANKLE_HEIGHT) * h,
            l6: 0.0,
            l7: 0.75 * foot,
            l8: winter::ANKLE_HEIGHT * h,
            heel: 0.25 * foot,
        }
    }
}

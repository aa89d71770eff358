//! Joint position and velocity limits.

use serde::{Deserialize, Serialize};

use crate::IkError;

/// Bounds of one joint: position in [lower, upper] (rad), |velocity| ≤ max_velocity (rad/s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimit {
    /// Lowest angle, rad.
    pub lower: f64,
    /// Highest angle, rad.
    pub upper: f64,
    /// Largest speed, rad/s (> 0).
    pub max_velocity: f64,
}

impl JointLimit {
    /// A limit from degrees and a speed in rad/s.
    #[must_use]
    pub fn deg(lower: f64, upper: f64, max_velocity: f64) -> Self {
        Self {
            lower: lower.to_radians(),
            upper: upper.to_radians(),
            max_velocity,
        }
    }

    /// The mirror image (for the other side's roll and yaw joints): [−upper, −lower].
    #[must_use]
    pub fn mirrored(self) -> Self {
        Self {
            lower: -self.upper,
            upper: -self.lower,
            max_velocity: self.max_velocity,
        }
    }

    /// Checks lower ≤ upper, max_velocity > 0, no NaN (±∞ positions are allowed: unbounded).
    pub fn validate(&self, name: &'static str) -> Result<(), IkError> {
        let ok = !self.lower.is_nan()
            && !self.upper.is_nan()
            && self.lower <= self.upper
            && self.max_velocity.is_finite()
            && self.max_velocity > 0.0;
        if ok {
            Ok(())
        } else {
            Err(IkError::InvalidLimit(name))
        }
    }

    /// Velocity interval that keeps the joint inside its position limits over `dt` (s),
    /// rad/s. A joint already outside its limits by more than one step is driven back at
    /// full speed (the interval collapses to ±max_velocity toward the range) — the start
    /// outside the limits is a status, never an error.
    #[must_use]
    #[inline]
    pub fn velocity_box(&self, q: f64, dt: f64) -> (f64, f64) {
        self.velocity_box_rate(q, 1.0 / dt)
    }

    /// [`Self::velocity_box`] with `rate` = 1/dt (1/s) precomputed: the IK step bounds 15
    /// joints with one division instead of 30. The step clamps the integrated angle to
    /// the range, so the last-ulp difference to `/ dt` cannot carry a joint outside it.
    #[must_use]
    #[inline]
    pub(crate) fn velocity_box_rate(&self, q: f64, rate: f64) -> (f64, f64) {
        let v = self.max_velocity;
        let lo = (-v).max((self.lower - q) * rate);
        let hi = v.min((self.upper - q) * rate);
        if lo <= hi {
            (lo, hi)
        } else if q > self.upper {
            (-v, -v)
        } else {
            (v, v)
        }
    }
}

/// Limits of the seven joints of one leg.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LegLimits {
    /// Hip yaw.
    pub hip_yaw: JointLimit,
    /// Hip roll.
    pub hip_roll: JointLimit,
    /// Hip pitch.
    pub hip_pitch: JointLimit,
    /// Knee.
    pub knee: JointLimit,
    /// Ankle pitch.
    pub ankle_pitch: JointLimit,
    /// Ankle roll.
    pub ankle_roll: JointLimit,
    /// Toe.
    pub toe: JointLimit,
}

/// Default joint speed bound, rad/s: above the 5–8 rad/s peaks of the knee in running
/// gait, so it bounds steps without shaping normal motion.
pub const DEFAULT_MAX_VELOCITY: f64 = 10.0;

impl LegLimits {
    /// Normal active ranges of motion of the left leg (AAOS, Greene & Heckman 1994):
    /// hip flexion 120°, extension 30°, abduction 45°, adduction 30°, rotation ±45°;
    /// knee 0…135° (−5° hyperextension allowed); ankle dorsiflexion 20°, plantarflexion
    /// 50°, inversion 35°, eversion 20°; toe extension 70°, flexion 40°. Signs as in
    /// [`crate::LegJoints`].
    #[must_use]
    pub fn human_left() -> Self {
        let v = DEFAULT_MAX_VELOCITY;
        Self {
            hip_yaw: JointLimit::deg(-45.0, 45.0, v),
            hip_roll: JointLimit::deg(-30.0, 45.0, v),
            hip_pitch: JointLimit::deg(-120.0, 30.0, v),
            knee: JointLimit::deg(-5.0, 135.0, v),
            ankle_pitch: JointLimit::deg(-20.0, 50.0, v),
            ankle_roll: JointLimit::deg(-35.0, 20.0, v),
            toe: JointLimit::deg(-70.0, 40.0, v),
        }
    }

    /// The right-leg image of a left-leg limit set (roll and yaw mirrored).
    #[must_use]
    pub fn mirrored(&self) -> Self {
        Self {
            hip_yaw: self.hip_yaw.mirrored(),
            hip_roll: self.hip_roll.mirrored(),
            ankle_roll: self.ankle_roll.mirrored(),
            ..*self
        }
    }

    /// Limits in chain order (hip yaw, roll, pitch, knee, ankle pitch, roll, toe).
    #[must_use]
    #[inline]
    pub fn to_array(&self) -> [JointLimit; 7] {
        [
            self.hip_yaw,
            self.hip_roll,
            self.hip_pitch,
            self.knee,
            self.ankle_pitch,
            self.ankle_roll,
            self.toe,
        ]
    }
}

/// All limits of the floating-support model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Left leg.
    pub left: LegLimits,
    /// Right leg.
    pub right: LegLimits,
    /// The three rotations of the stance foot about the support point (ZYX: yaw, pitch,
    /// roll of the foot relative to the ground).
    pub support: [JointLimit; 3],
}

impl Default for JointLimits {
    /// [`LegLimits::human_left`] and its mirror; stance foot yaw ±180°, pitch ±80°
    /// (heel-off/toe-off tilt), roll ±45°.
    fn default() -> Self {
        let left = LegLimits::human_left();
        let v = DEFAULT_MAX_VELOCITY;
        Self {
            left,
            right: left.mirrored(),
            support: [
                JointLimit::deg(-180.0, 180.0, v),
                JointLimit::deg(-80.0, 80.0, v),
                JointLimit::deg(-45.0, 45.0, v),
            ],
        }
    }
}

impl JointLimits {
    /// Unbounded positions, very high speed bound: for tests of the unconstrained solve.
    #[must_use]
    pub fn unbounded() -> Self {
        let u = JointLimit {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            max_velocity: 1e12,
        };
        let leg = LegLimits {
            hip_yaw: u,
            hip_roll: u,
            hip_pitch: u,
            knee: u,
            ankle_pitch: u,
            ankle_roll: u,
            toe: u,
        };
        Self {
            left: leg,
            right: leg,
            support: [u; 3],
        }
    }

    /// The limits of the leg of `side`.
    #[must_use]
    #[inline]
    pub fn leg(&self, side: crate::Side) -> &LegLimits {
        match side {
            crate::Side::Left => &self.left,
            crate::Side::Right => &self.right,
        }
    }

    /// Checks every limit, naming the first bad one.
    pub fn validate(&self) -> Result<(), IkError> {
        const NAMES: [&str; 7] = [
            "hip_yaw",
            "hip_roll",
            "hip_pitch",
            "knee",
            "ankle_pitch",
            "ankle_roll",
            "toe",
        ];
        for l in self.left.to_array().iter().zip(NAMES) {
            l.0.validate(l.1)?;
        }
        for l in self.right.to_array().iter().zip(NAMES) {
            l.0.validate(l.1)?;
        }
        for (l, n) in self
            .support
            .iter()
            .zip(["support_yaw", "support_pitch", "support_roll"])
        {
            l.validate(n)?;
        }
        Ok(())
    }
}

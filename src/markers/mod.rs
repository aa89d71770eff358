//! Marker sets: names → roles at set-up (over `&str`), role indices at run time.
//!
//! A [`MarkerMap`] says, for every [`Role`], which column of a frame of markers holds it.
//! It is built once from the labels of a recording with a [`Preset`] (or
//! [`Preset::Any`], which tries every preset) and optionally corrected by user mappings.
//! At run time [`MarkerMap::read`] turns one frame (`&[[f64; 3]]`, metres, NaN for a
//! missing marker) into the points appendix B needs, applying the documented
//! substitutions and reporting each one in a [`Substitutions`] bitset — never silently.
//!
//! Substitutions (checked in this order, per frame):
//! - both PSIS (or either one) missing, sacrum present → the sacrum stands for both PSIS
//!   (eq. B.1 becomes (LASIS + RASIS + 2·SACR)/4, since SACR ≈ the PSIS midpoint);
//! - MT1 missing → MT2; MT5 missing → MT2; MT2 missing too → TOE (so a heel + toe set,
//!   like Plug-in Gait, gives CoP = (2·HEE + 2·TOE)/4, the heel–toe midpoint);
//! - TOE missing → MT2 → the MT1/MT5 midpoint (the forefoot point of the gait events).
//!
//! ASIS and heel markers have no substitute: without them the frame is missing a
//! required role and its verdict is invalid-input.

mod map;
mod presets;

pub use map::{FootPoints, FrameMarkers, MarkerMap, Missing, PelvisPoints, Substitutions};
pub use presets::Preset;

use serde::{Deserialize, Serialize};

use crate::Side;

/// Number of [`Role`]s.
pub const ROLE_COUNT: usize = 15;

/// What a marker is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(u8)]
pub enum Role {
    /// Left anterior superior iliac spine.
    LeftAsis = 0,
    /// Right anterior superior iliac spine.
    RightAsis,
    /// Left posterior superior iliac spine.
    LeftPsis,
    /// Right posterior superior iliac spine.
    RightPsis,
    /// Sacrum (midway between the PSIS).
    Sacrum,
    /// Left heel (calcaneus).
    LeftHeel,
    /// Left 1st metatarsal head.
    LeftMt1,
    /// Left 2nd metatarsal head.
    LeftMt2,
    /// Left 5th metatarsal head.
    LeftMt5,
    /// Left toe (Plug-in Gait TOE sits on the 2nd metatarsal head).
    LeftToe,
    /// Right heel (calcaneus).
    RightHeel,
    /// Right 1st metatarsal head.
    RightMt1,
    /// Right 2nd metatarsal head.
    RightMt2,
    /// Right 5th metatarsal head.
    RightMt5,
    /// Right toe.
    RightToe,
}

impl Role {
    /// Every role, in index order.
    pub const ALL: [Role; ROLE_COUNT] = [
        Role::LeftAsis,
        Role::RightAsis,
        Role::LeftPsis,
        Role::RightPsis,
        Role::Sacrum,
        Role::LeftHeel,
        Role::LeftMt1,
        Role::LeftMt2,
        Role::LeftMt5,
        Role::LeftToe,
        Role::RightHeel,
        Role::RightMt1,
        Role::RightMt2,
        Role::RightMt5,
        Role::RightToe,
    ];

    /// Index of the role in [`Role::ALL`] and in a [`MarkerMap`].
    #[must_use]
    pub const fn index(self) -> usize {
        self as usize
    }

    /// A short name for messages, e.g. `"left heel"`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Role::LeftAsis => "left ASIS",
            Role::RightAsis => "right ASIS",
            Role::LeftPsis => "left PSIS",
            Role::RightPsis => "right PSIS",
            Role::Sacrum => "sacrum",
            Role::LeftHeel => "left heel",
            Role::LeftMt1 => "left MT1",
            Role::LeftMt2 => "left MT2",
            Role::LeftMt5 => "left MT5",
            Role::LeftToe => "left toe",
            Role::RightHeel => "right heel",
            Role::RightMt1 => "right MT1",
            Role::RightMt2 => "right MT2",
            Role::RightMt5 => "right MT5",
            Role::RightToe => "right toe",
        }
    }

    /// The heel role of `side`.
    #[must_use]
    pub const fn heel(side: Side) -> Role {
        match side {
            Side::Left => Role::LeftHeel,
            Side::Right => Role::RightHeel,
        }
    }

    /// The 1st-metatarsal role of `side`.
    #[must_use]
    pub const fn mt1(side: Side) -> Role {
        match side {
            Side::Left => Role::LeftMt1,
            Side::Right => Role::RightMt1,
        }
    }

    /// The 2nd-metatarsal role of `side`.
    #[must_use]
    pub const fn mt2(side: Side) -> Role {
        match side {
            Side::Left => Role::LeftMt2,
            Side::Right => Role::RightMt2,
        }
    }

    /// The 5th-metatarsal role of `side`.
    #[must_use]
    pub const fn mt5(side: Side) -> Role {
        match side {
            Side::Left => Role::LeftMt5,
            Side::Right => Role::RightMt5,
        }
    }

    /// The toe role of `side`.
    #[must_use]
    pub const fn toe(side: Side) -> Role {
        match side {
            Side::Left => Role::LeftToe,
            Side::Right => Role::RightToe,
        }
    }
}

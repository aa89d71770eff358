//! Gait events, streamed and causal with a bounded delay: the heel/toe state machine of
//! seed 001 §8.1, Zeni et al. 2008's coordinate method, and a force-threshold detector
//! for force plates; and the step metrics that follow from them.
//!
//! Every detector sees each frame once, in time order, and emits an event at most its
//! documented delay after the event happened; the event carries its own (estimated)
//! time `t` and the time it was detected, `detected_at`.

mod force;
mod heel_toe;
mod peaks;
mod steps;
mod zeni;

pub use force::{ForceDetector, ForceSettings};
pub use heel_toe::{HeelToeDetector, HeelToeSettings, SupportPoint};
pub use steps::{StepMetrics, StepTracker};
pub use zeni::{ZeniDetector, ZeniSettings};

use serde::{Deserialize, Serialize};

use crate::Side;

/// Foot strike (initial contact) or foot off (toe off).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum EventKind {
    /// Initial contact.
    FootStrike,
    /// Toe off.
    FootOff,
    /// Support point changes from heel to forefoot (heel rise, seed 001 §8.1).
    HeelRise,
}

/// Which detector found an event.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Detector {
    /// Seed 001 §8.1 heel/toe state machine.
    HeelToe,
    /// Zeni et al. 2008, heel and toe relative to the pelvis.
    Zeni,
    /// Force-plate vertical force threshold.
    Force,
}

/// One gait event.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitEvent {
    /// What happened.
    pub kind: EventKind,
    /// To which foot.
    pub side: Side,
    /// When it happened (s), estimated.
    pub t: f64,
    /// When it was detected (s): `detected_at − t` is the detector's delay.
    pub detected_at: f64,
    /// Who found it.
    pub detector: Detector,
}

/// Capacity of an [`EventBuffer`].
pub const EVENT_CAPACITY: usize = 8;

/// Events emitted by one frame: a fixed array, no heap.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EventBuffer {
    items: [Option<GaitEvent>; EVENT_CAPACITY],
}

impl EventBuffer {
    /// Appends `e`; silently full at [`EVENT_CAPACITY`] (three detectors × two feet × at
    /// most one event each per frame cannot exceed it).
    pub fn push(&mut self, e: GaitEvent) {
        if let Some(slot) = self.items.iter_mut().find(|s| s.is_none()) {
            *slot = Some(e);
        }
    }

    /// The events, in emission order.
    pub fn iter(&self) -> impl Iterator<Item = &GaitEvent> {
        self.items.iter().flatten()
    }

    /// Number of events.
    #[must_use]
    pub fn len(&self) -> usize {
        self.iter().count()
    }

    /// `true` when no event was emitted.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.items[0].is_none()
    }

    /// Clears the buffer.
    pub fn clear(&mut self) {
        self.items = [None; EVENT_CAPACITY];
    }
}

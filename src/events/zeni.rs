//! Zeni, Richards & Higginson 2008: heel strike at the maxima of the heel's
//! anteroposterior position relative to the pelvis, toe off at the minima of the toe's.
//!
//! Causal form: each signal goes through an extremum picker with hysteresis
//! (`hysteresis`, default 0.02 m) and a bounded confirmation delay (`max_delay`, default
//! 0.15 s). At walking speed the heel moves back 0.02 m relative to the pelvis within
//! ~20–40 ms of its maximum, so the usual delay is 2–4 frames at 100 Hz; the event time is
//! refined by a parabola through the extreme frame and its neighbours. The AP axis is the
//! pelvis heading (PSIS → ASIS midpoints), so treadmill and overground walking in any
//! direction work alike.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::peaks::Extremum;
use super::{Detector, EventBuffer, EventKind, GaitEvent};
use crate::Side;
use crate::error::{SettingsError, positive};

/// Settings of the [`ZeniDetector`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZeniSettings {
    /// How far (m) the signal must come back from an extremum to confirm it. Default 0.02.
    pub hysteresis: f64,
    /// Longest wait (s) for confirmation; bounds the delay. Default 0.15 s.
    pub max_delay: f64,
}

impl Default for ZeniSettings {
    fn default() -> Self {
        Self {
            hysteresis: 0.02,
            max_delay: 0.15,
        }
    }
}

impl ZeniSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// The first non-positive field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive(self.hysteresis, "zeni.hysteresis")?;
        positive(self.max_delay, "zeni.max_delay")
    }
}

/// The Zeni 2008 detector for both feet.
#[derive(Clone, Copy, Debug)]
pub struct ZeniDetector {
    settings: ZeniSettings,
    heel: [Extremum; 2],
    toe: [Extremum; 2],
}

impl ZeniDetector {
    /// A detector with `settings`.
    #[must_use]
    pub fn new(settings: ZeniSettings) -> Self {
        Self {
            settings,
            heel: [Extremum::new(true); 2],
            toe: [Extremum::new(false); 2],
        }
    }

    /// Feeds one frame: the pelvis centre (m) and heading (unit, ground plane), each
    /// foot's heel and forefoot (m, `None` if missing). Emits into `out`.
    pub fn push(
        &mut self,
        t: f64,
        pelvis: &Vector3<f64>,
        heading: [f64; 2],
        feet: [Option<(Vector3<f64>, Vector3<f64>)>; 2],
        out: &mut EventBuffer,
    ) {
        let ap = |p: &Vector3<f64>| (p.x - pelvis.x) * heading[0] + (p.y - pelvis.y) * heading[1];
        let (h, d) = (self.settings.hysteresis, self.settings.max_delay);
        for (i, (side, foot)) in [Side::Left, Side::Right].into_iter().zip(feet).enumerate() {
            let Some((heel, toe)) = foot else { continue };
            if let Some(p) = self
                .heel
                .get_mut(i)
                .and_then(|e| e.push(t, ap(&heel), h, d))
                && p.is_max
            {
                {
                    out.push(GaitEvent {
                        kind: EventKind::FootStrike,
                        side,
                        t: p.t,
                        detected_at: t,
                        detector: Detector::Zeni,
                    });
                }
            }
            if let Some(p) = self.toe.get_mut(i).and_then(|e| e.push(t, ap(&toe), h, d))
                && !p.is_max
            {
                {
                    out.push(GaitEvent {
                        kind: EventKind::FootOff,
                        side,
                        t: p.t,
                        detected_at: t,
                        detector: Detector::Zeni,
                    });
                }
            }
        }
    }
}

//! Force-threshold gait events: a plate's vertical force rising through `on_threshold`
//! is a foot strike, falling through `off_threshold` a foot off, the crossing time
//! interpolated linearly between frames. The foot is the one whose extrapolated CoP is
//! nearest the plate's CoP once the force exceeds `assign_force` (a light touch gives a
//! poor CoP). One foot per plate at a time (as on split-belt treadmills and the usual
//! one-foot-per-plate overground set-ups). Delay: the rise from `on_threshold` to
//! `assign_force` (typically 1–2 frames), bounded by `max_delay`.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{Detector, EventBuffer, EventKind, GaitEvent};
use crate::Side;
use crate::error::{SettingsError, positive};
use crate::sample::{MAX_PLATES, PlateSample};

/// Settings of the [`ForceDetector`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ForceSettings {
    /// Vertical force (N) above which a plate is loaded. Default 20 N (Vicon's default).
    pub on_threshold: f64,
    /// Vertical force (N) below which a loaded plate is unloaded. Default 20 N.
    pub off_threshold: f64,
    /// Force (N) at which the plate's CoP is trusted to pick the foot. Default 80 N.
    pub assign_force: f64,
    /// Longest wait (s) for `assign_force` before assigning anyway. Default 0.05 s.
    pub max_delay: f64,
}

impl Default for ForceSettings {
    fn default() -> Self {
        Self {
            on_threshold: 20.0,
            off_threshold: 20.0,
            assign_force: 80.0,
            max_delay: 0.05,
        }
    }
}

impl ForceSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// The first bad field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive(self.on_threshold, "force.on_threshold")?;
        positive(self.off_threshold, "force.off_threshold")?;
        positive(self.assign_force, "force.assign_force")?;
        positive(self.max_delay, "force.max_delay")?;
        if self.off_threshold > self.on_threshold {
            return Err(SettingsError::OutOfRange("force.off_threshold"));
        }
        Ok(())
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum PlateState {
    Unloaded,
    /// Loaded since `t_on`, foot not yet assigned.
    Pending {
        t_on: f64,
    },
    Loaded {
        side: Side,
    },
}

/// The force-threshold detector over up to [`MAX_PLATES`] plates.
#[derive(Clone, Copy, Debug)]
pub struct ForceDetector {
    settings: ForceSettings,
    state: [PlateState; MAX_PLATES],
    last: [(f64, f64); MAX_PLATES],
}

fn crossing(t0: f64, f0: f64, t1: f64, f1: f64, level: f64) -> f64 {
    let df = f1 - f0;
    if t0.is_finite() && f0.is_finite() && df.abs() > 1e-12 {
        (t0 + (level - f0) / df * (t1 - t0)).clamp(t0, t1)
    } else {
        t1
    }
}

impl ForceDetector {
    /// A detector with `settings`.
    #[must_use]
    pub fn new(settings: ForceSettings) -> Self {
        Self {
            settings,
            state: [PlateState::Unloaded; MAX_PLATES],
            last: [(f64::NAN, f64::NAN); MAX_PLATES],
        }
    }

    /// Which foot plate `i` is loaded by, if it is and that is known.
    #[must_use]
    pub fn loaded_by(&self, i: usize) -> Option<Side> {
        match self.state.get(i) {
            Some(PlateState::Loaded { side }) => Some(*side),
            _ => None,
        }
    }

    /// Feeds one frame of plates and the feet's extrapolated CoPs (ground, m).
    pub fn push(
        &mut self,
        t: f64,
        plates: &[Option<PlateSample>; MAX_PLATES],
        cops: [Vector2<f64>; 2],
        out: &mut EventBuffer,
    ) {
        let s = self.settings;
        for ((plate, state), last) in plates
            .iter()
            .zip(self.state.iter_mut())
            .zip(self.last.iter_mut())
        {
            let Some(p) = plate else {
                *state = PlateState::Unloaded;
                continue;
            };
            let fz = p.force.z;
            if !fz.is_finite() {
                continue;
            }
            let (t0, f0) = core::mem::replace(last, (t, fz));
            match *state {
                PlateState::Unloaded if fz > s.on_threshold => {
                    *state = PlateState::Pending {
                        t_on: crossing(t0, f0, t, fz, s.on_threshold),
                    };
                }
                PlateState::Unloaded => {}
                PlateState::Pending { .. } | PlateState::Loaded { .. } if fz < s.off_threshold => {
                    if let PlateState::Loaded { side } = *state {
                        out.push(GaitEvent {
                            kind: EventKind::FootOff,
                            side,
                            t: crossing(t0, f0, t, fz, s.off_threshold),
                            detected_at: t,
                            detector: Detector::Force,
                        });
                    }
                    *state = PlateState::Unloaded;
                }
                PlateState::Pending { t_on } => {
                    let ready = fz >= s.assign_force || t - t_on >= s.max_delay;
                    if ready && p.cop.x.is_finite() && p.cop.y.is_finite() {
                        let dl = (cops[0] - p.cop).norm_squared();
                        let dr = (cops[1] - p.cop).norm_squared();
                        let side = if dr < dl { Side::Right } else { Side::Left };
                        *state = PlateState::Loaded { side };
                        out.push(GaitEvent {
                            kind: EventKind::FootStrike,
                            side,
                            t: t_on,
                            detected_at: t,
                            detector: Detector::Force,
                        });
                    }
                }
                PlateState::Loaded { .. } => {}
            }
        }
    }
}

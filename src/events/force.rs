//! Force-threshold gait events: a plate's vertical force rising through `on_threshold`
//! is a foot strike, falling through `off_threshold` a foot off, the crossing time
//! interpolated linearly between frames. The foot is the one whose extrapolated CoP is
//! nearest the plate's CoP once the force exceeds `assign_force` (a light touch gives a
//! poor CoP). One foot per plate at a time (as on split-belt treadmills and the usual
//! one-foot-per-plate overground set-ups). Delay: the rise from `on_threshold` to
//! `assign_force` (typically 1–2 frames), bounded by `max_delay` plus one frame period
//! (checked at each frame); foot off has one frame's delay. A plate already loaded at
//! its first frame, or at its first frame after a gap, gives no foot strike (the
//! crossing was not seen, so there is no time to report; a subject standing on the
//! plates gets no events), but its foot off is reported.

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
    /// Loaded since `t_on`, foot not yet assigned; `seen`: the rise through
    /// `on_threshold` was seen (the frame before was unloaded), so a strike is emitted.
    Pending {
        t_on: f64,
        seen: bool,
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
                // The next frame's force is not a continuation of this one's.
                *last = (f64::NAN, f64::NAN);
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
                        seen: f0.is_finite(),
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
                PlateState::Pending { t_on, seen } => {
                    let ready = fz >= s.assign_force || t - t_on >= s.max_delay;
                    if ready && p.cop.x.is_finite() && p.cop.y.is_finite() {
                        let dl = (cops[0] - p.cop).norm_squared();
                        let dr = (cops[1] - p.cop).norm_squared();
                        let side = if dr < dl { Side::Right } else { Side::Left };
                        *state = PlateState::Loaded { side };
                        if seen {
                            out.push(GaitEvent {
                                kind: EventKind::FootStrike,
                                side,
                                t: t_on,
                                detected_at: t,
                                detector: Detector::Force,
                            });
                        }
                    }
                }
                PlateState::Loaded { .. } => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use alloc::vec::Vec;

    use super::*;

    /// Feeds plate 0 the vertical forces `fz` at 100 Hz from t = 1.00 s, CoP at
    /// (0.5, 0.1) (under the left foot's CoP; the right's is at (0.5, −0.1)).
    fn run(fz: &[f64]) -> Vec<GaitEvent> {
        let mut d = ForceDetector::new(ForceSettings::default());
        let mut all = Vec::new();
        let cops = [Vector2::new(0.5, 0.12), Vector2::new(0.5, -0.1)];
        for (k, f) in (100u32..).zip(fz) {
            let mut plates = [None; MAX_PLATES];
            plates[0] = Some(PlateSample {
                force: nalgebra::Vector3::new(0.0, 0.0, *f),
                cop: Vector2::new(0.5, 0.1),
            });
            let mut out = EventBuffer::default();
            d.push(f64::from(k) / 100.0, &plates, cops, &mut out);
            all.extend(out.iter().copied());
        }
        all
    }

    #[test]
    fn a_ramp_through_the_threshold_dates_the_strike_between_frames() {
        // Frames 1.00–1.03 s: 0, 15, 45, 90 N. The rise through 20 N lies between 1.01
        // (15 N) and 1.02 (45 N), 5/30 of the way: t = 1.011667 s; the foot is assigned
        // at 1.03 s, the first frame ≥ 80 N, to the left foot (CoP 2 cm away, right
        // 20 cm). Unloading 600, 300, 50, 10 N from 1.10 s: through 20 N between 1.12
        // (50 N) and 1.13 (10 N), 30/40 of the way: t = 1.1275 s, seen at 1.13 s.
        let mut fz = [600.0; 14];
        fz[..4].copy_from_slice(&[0.0, 15.0, 45.0, 90.0]);
        fz[10..].copy_from_slice(&[600.0, 300.0, 50.0, 10.0]);
        let got = run(&fz);
        assert_eq!(got.len(), 2, "{got:?}");
        let (s, o) = (got[0], got[1]);
        assert_eq!(
            (s.kind, s.side, s.detector),
            (EventKind::FootStrike, Side::Left, Detector::Force)
        );
        assert!((s.t - (1.01 + 0.01 / 6.0)).abs() < 1e-9, "{s:?}");
        assert!((s.detected_at - 1.03).abs() < 1e-9, "{s:?}");
        assert_eq!((o.kind, o.side), (EventKind::FootOff, Side::Left));
        assert!(
            (o.t - 1.1275).abs() < 1e-9 && (o.detected_at - 1.13).abs() < 1e-9,
            "{o:?}"
        );
    }

    #[test]
    fn a_light_touch_is_assigned_after_max_delay() {
        // 0, 30, 40, 40, … N: through 20 N at 1.00 + 20/30 × 0.01 = 1.006667 s, never
        // 80 N; assigned at the first frame ≥ 0.05 s later (1.056667 s): 1.06 s, a delay
        // within max_delay plus one frame.
        let mut fz = [40.0; 11];
        fz[..2].copy_from_slice(&[0.0, 30.0]);
        let got = run(&fz);
        assert_eq!(got.len(), 1, "{got:?}");
        let e = got[0];
        assert_eq!((e.kind, e.side), (EventKind::FootStrike, Side::Left));
        assert!((e.t - (1.0 + 0.02 / 3.0)).abs() < 1e-9, "{e:?}");
        assert!((e.detected_at - 1.06).abs() < 1e-9, "{e:?}");
        assert!(e.detected_at - e.t <= ForceSettings::default().max_delay + 0.01);
    }

    #[test]
    fn standing_still_or_noise_below_the_threshold_gives_no_events() {
        // Loaded from the first frame: no strike (its time was not seen), 60 s long.
        assert!(run(&[700.0; 6000]).is_empty());
        // 0–19 N of noise on an empty plate: never through 20 N.
        let noise: Vec<f64> = (0..6000u64)
            .map(|k| {
                let r = k
                    .wrapping_mul(6_364_136_223_846_793_005)
                    .wrapping_add(1_442_695_040_888_963_407);
                19.0 * ((r >> 11) as f64 / (1u64 << 53) as f64)
            })
            .collect();
        assert!(run(&noise).is_empty());
        // Loaded from the start then stepped off: the foot off is still reported.
        let got = run(&[700.0, 700.0, 700.0, 10.0]);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!((got[0].kind, got[0].side), (EventKind::FootOff, Side::Left));
    }
}

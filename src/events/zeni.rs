//! Zeni, Richards & Higginson 2008: heel strike at the maxima of the heel's
//! anteroposterior position relative to the pelvis, toe off at the minima of the toe's.
//!
//! The paper picks the extrema offline, over the whole trial. Causal form: each signal
//! goes through an extremum picker with a prominence test. An extremum is confirmed once
//! the signal has come back `hysteresis` (default 0.02 m) from it (so each lies that far
//! beyond the one of the opposite kind before it); one not confirmed within `max_delay`
//! (default 0.15 s) is dropped rather than emitted late. So a standing
//! or slowly swaying subject, whose heel and toe stay within a centimetre or two of the
//! pelvis, gives no events, and the delay stays bounded by `max_delay`. At walking speed
//! the heel moves back 0.02 m relative to the pelvis within ~20–40 ms of its maximum, so
//! the usual delay is 2–4 frames at 100 Hz; the event time is refined by a parabola
//! through the extreme frame and its neighbours. The AP axis is the pelvis heading
//! (PSIS → ASIS midpoints), so treadmill and overground walking in any direction work
//! alike.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::peaks::Extremum;
use super::{Detector, EventBuffer, EventKind, GaitEvent};
use crate::Side;
use crate::error::{SettingsError, positive};

/// Settings of the [`ZeniDetector`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZeniSettings {
    /// How far (m) the signal must come back from an extremum to confirm it. Default
    /// 0.02 m.
    pub hysteresis: f64,
    /// Longest delay (s) from an event to its detection: an extremum confirmed later is
    /// dropped. Default 0.15 s.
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
            heel: [Extremum::new(); 2],
            toe: [Extremum::new(); 2],
        }
    }

    /// Feeds one frame at time `t` (s): the pelvis centre (m) and heading (unit, ground
    /// plane), each foot's heel and forefoot (m, `None` if missing). Emits into `out` the
    /// events confirmed at this frame, each at most `max_delay` old.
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

#[cfg(test)]
mod tests {
    extern crate alloc;
    use alloc::vec::Vec;

    use super::*;

    const T: f64 = 1.1;
    const A: f64 = 0.25;

    fn cos_at(t: f64, t_event: f64) -> f64 {
        libm::cos(2.0 * core::f64::consts::PI * (t - t_event) / T)
    }

    /// Runs 100 Hz frames `0..n`; `feet(t)` gives each foot's (heel, toe) AP offsets
    /// from the pelvis (m), which walks at 1.2 m/s along x at 1 m height.
    fn run(n: u32, feet: impl Fn(f64, u64) -> [(f64, f64); 2]) -> Vec<GaitEvent> {
        let mut d = ZeniDetector::new(ZeniSettings::default());
        let mut all = Vec::new();
        for k in 0..n {
            let t = f64::from(k) / 100.0;
            let pelvis = Vector3::new(1.2 * t, 0.3, 1.0);
            let at = |dx: f64, y: f64| Vector3::new(pelvis.x + dx, y, 0.05);
            let f = feet(t, u64::from(k));
            let mut out = EventBuffer::default();
            d.push(
                t,
                &pelvis,
                [1.0, 0.0],
                [
                    Some((at(f[0].0, 0.4), at(f[0].1, 0.4))),
                    Some((at(f[1].0, 0.2), at(f[1].1, 0.2))),
                ],
                &mut out,
            );
            all.extend(out.iter().copied());
        }
        all
    }

    #[test]
    fn a_sinusoidal_gait_gives_every_strike_and_toe_off() {
        // Heel offset A cos(2π (t − t_s)/T) peaks at the strikes t_s; toe offset
        // −A cos(2π (t − t_o)/T) bottoms at the toe offs t_o. Left: strikes 0.303 + kT,
        // toe offs 0.903 + kT; right half a cycle later (0.853 + kT, 0.353 + kT). Over
        // 0–3 s, by hand (the last must be confirmed by 3 s):
        let sig = |t: f64, _| {
            [
                (A * cos_at(t, 0.303), -A * cos_at(t, 0.903)),
                (A * cos_at(t, 0.853), -A * cos_at(t, 0.353)),
            ]
        };
        let mut want = [
            (EventKind::FootStrike, Side::Left, 0.303_f64),
            (EventKind::FootOff, Side::Right, 0.353),
            (EventKind::FootStrike, Side::Right, 0.853),
            (EventKind::FootOff, Side::Left, 0.903),
            (EventKind::FootStrike, Side::Left, 1.403),
            (EventKind::FootOff, Side::Right, 1.453),
            (EventKind::FootStrike, Side::Right, 1.953),
            (EventKind::FootOff, Side::Left, 2.003),
            (EventKind::FootStrike, Side::Left, 2.503),
            (EventKind::FootOff, Side::Right, 2.553),
        ];
        want.sort_by(|a, b| a.2.total_cmp(&b.2));
        let got = run(300, sig);
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (e, (kind, side, t)) in got.iter().zip(want) {
            assert_eq!((e.kind, e.side, e.detector), (kind, side, Detector::Zeni));
            assert!((e.t - t).abs() < 1e-3, "{e:?} vs {t}");
            // Confirmed when 0.02 m back: A (1 − cos(2π τ/T)) = 0.02 gives
            // τ = T acos(0.92) / 2π = 70.5 ms, so the first frame at or after t + 70.5 ms.
            let delay = e.detected_at - e.t;
            assert!((0.0705..0.0805).contains(&delay), "{e:?}");
        }
    }

    #[test]
    fn a_still_subject_gives_no_events() {
        // Feet fixed under a fixed pelvis for 60 s, exactly and with 9 mm of noise (below
        // the 0.02 m hysteresis) on every offset: no events (the timeout confirmation
        // this replaced gave one per signal every 0.15 s).
        let mut d = ZeniDetector::new(ZeniSettings::default());
        let noise = |k: u64| {
            let r = k
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
        };
        for k in 0..6000u32 {
            let t = f64::from(k) / 100.0;
            let n = |i: u64| 0.009 * noise(4 * u64::from(k) + i);
            let pelvis = Vector3::new(0.0, 0.0, 1.0);
            let p = |x: f64, y: f64| Vector3::new(x, y, 0.05);
            let mut out = EventBuffer::default();
            d.push(
                t,
                &pelvis,
                [1.0, 0.0],
                [
                    Some((p(-0.05 + n(0), 0.1), p(0.15 + n(1), 0.1))),
                    Some((p(-0.05 + n(2), -0.1), p(0.15 + n(3), -0.1))),
                ],
                &mut out,
            );
            assert!(out.is_empty(), "t = {t}: {out:?}");
        }
        // The same on a treadmill-free walkway: feet carried along with the pelvis.
        assert!(run(6000, |_, _| [(-0.05, 0.15), (-0.05, 0.15)]).is_empty());
    }

    #[test]
    fn a_slow_sway_gives_no_events() {
        // Weight shifts of ±0.04 m every 8 s: the offsets come back 0.02 m only
        // acos(0.5) / 2π × 8 s = 1.33 s after each extremum, past the 0.15 s bound.
        let sway = |t: f64, _| {
            let s = 0.04 * libm::sin(2.0 * core::f64::consts::PI * t / 8.0);
            [(-0.05 + s, 0.15 + s), (-0.05 - s, 0.15 - s)]
        };
        assert!(run(6000, sway).is_empty());
    }
}

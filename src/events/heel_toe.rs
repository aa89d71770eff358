//! The heel/toe state machine of seed 001 §8.1 (Rosati 2022, fig. 8.1), streaming.
//!
//! Two state variables: the stance leg (left/right) and its support point (heel/tip).
//! - **Heel → tip** of the stance foot when its heel rises above its forefoot. The
//!   thesis prints "Z_stancefootT ≥ Z_stancefootH"; with z up and each marker measured
//!   from its own ground level (so a flat foot reads 0/0) the heel *rise* is
//!   `heel − forefoot ≥ rise_hysteresis` — the physical event the text describes.
//! - **Change of support leg** at a local minimum of the swinging foot's heel height: its
//!   heel strike. Causally the minimum is confirmed when the heel has risen `confirm_rise`
//!   above it or not gone lower for `confirm_time` (default 0.10 s), checked at each
//!   frame: the strike is detected at most `confirm_time` plus one frame period after
//!   the minimum (the first frame at or past `confirm_time`; 110 ms at 100 Hz when ten
//!   frame periods sum to a hair under 0.10 s in floating point). A 0.03 s wait fires on
//!   the slow terminal-swing descent, ~70 ms early on the recordings in `shared/data`. The thesis waits for tip support of the stance foot first; poise also accepts
//!   heel support when the swinging foot has cleared the ground (its heel rose above
//!   `swing_clearance`), so that a missed heel rise does not lose a step.
//! - **Foot off** (an addition: §8.1 gives double support as the heel-support time, which
//!   misses the trailing foot's toe off): the trailing foot is off when heel and forefoot
//!   are both above `lift_height`; the event time is the last frame its forefoot was within
//!   `off_height` of the ground, at most `confirm_time` back (so its delay is at most
//!   `confirm_time`). Heel rise is dated at the frame it is seen (no delay).
//! - **Initial state** from the lowest foot point, as the thesis does.
//!
//! Ground levels are the running minima of the heel and forefoot heights over both feet.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::{Detector, EventBuffer, EventKind, GaitEvent};
use crate::Side;
use crate::error::{SettingsError, positive};
use crate::sample::Contact;

/// The stance foot's support point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum SupportPoint {
    /// Heel support.
    Heel,
    /// Tip (forefoot) support.
    Toe,
}

/// Settings of the [`HeelToeDetector`] (heights in m above each marker's ground level).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeelToeSettings {
    /// Heel above forefoot by this much → tip support. Default 0.01 m.
    pub rise_hysteresis: f64,
    /// A heel minimum counts as a strike only below this height. Default 0.04 m.
    pub strike_band: f64,
    /// Rise above the minimum that confirms it. Default 0.002 m.
    pub confirm_rise: f64,
    /// Time without a lower heel that confirms the minimum (s). Default 0.10 s. Bounds
    /// the delays: foot strike at most this plus one frame period, foot off at most this.
    pub confirm_time: f64,
    /// A swinging heel must have risen above this. Default 0.05 m.
    pub swing_clearance: f64,
    /// Heel and forefoot above this → the foot is off. Default 0.02 m.
    pub lift_height: f64,
    /// Forefoot within this of the ground still touches it. Default 0.01 m.
    pub off_height: f64,
}

impl Default for HeelToeSettings {
    fn default() -> Self {
        Self {
            rise_hysteresis: 0.01,
            strike_band: 0.04,
            confirm_rise: 0.002,
            confirm_time: 0.10,
            swing_clearance: 0.05,
            lift_height: 0.02,
            off_height: 0.01,
        }
    }
}

impl HeelToeSettings {
    /// Checks every field.
    ///
    /// # Errors
    /// The first non-positive field.
    pub fn validate(&self) -> Result<(), SettingsError> {
        positive(self.rise_hysteresis, "heel_toe.rise_hysteresis")?;
        positive(self.strike_band, "heel_toe.strike_band")?;
        positive(self.confirm_rise, "heel_toe.confirm_rise")?;
        positive(self.confirm_time, "heel_toe.confirm_time")?;
        positive(self.swing_clearance, "heel_toe.swing_clearance")?;
        positive(self.lift_height, "heel_toe.lift_height")?;
        positive(self.off_height, "heel_toe.off_height")
    }
}

#[derive(Clone, Copy, Debug)]
struct FootTrack {
    contact: Contact,
    cleared: bool,
    min: f64,
    t_min: f64,
    t_grounded: f64,
}

impl FootTrack {
    const fn new() -> Self {
        Self {
            contact: Contact::Unknown,
            cleared: false,
            min: f64::INFINITY,
            t_min: f64::NAN,
            t_grounded: f64::NAN,
        }
    }
}

/// The §8.1 state machine for both feet.
#[derive(Clone, Copy, Debug)]
pub struct HeelToeDetector {
    settings: HeelToeSettings,
    state: Option<(Side, SupportPoint)>,
    heel_ground: f64,
    fore_ground: f64,
    feet: [FootTrack; 2],
}

fn other(s: Side) -> Side {
    match s {
        Side::Left => Side::Right,
        Side::Right => Side::Left,
    }
}

fn idx(s: Side) -> usize {
    crate::sample::side_index(s)
}

impl HeelToeDetector {
    /// A detector with `settings`.
    #[must_use]
    pub fn new(settings: HeelToeSettings) -> Self {
        Self {
            settings,
            state: None,
            heel_ground: f64::INFINITY,
            fore_ground: f64::INFINITY,
            feet: [FootTrack::new(); 2],
        }
    }

    /// Stance leg and support point, once known.
    #[must_use]
    pub fn state(&self) -> Option<(Side, SupportPoint)> {
        self.state
    }

    /// Contact of `side` as the machine sees it.
    #[must_use]
    pub fn contact(&self, side: Side) -> Contact {
        self.feet
            .get(idx(side))
            .map_or(Contact::Unknown, |f| f.contact)
    }

    /// Feeds one frame: each foot's heel and forefoot (m, `None` if missing).
    pub fn push(
        &mut self,
        t: f64,
        feet: [Option<(Vector3<f64>, Vector3<f64>)>; 2],
        out: &mut EventBuffer,
    ) {
        let [Some(l), Some(r)] = feet else { return };
        if !t.is_finite() {
            return;
        }
        self.heel_ground = self.heel_ground.min(l.0.z).min(r.0.z);
        self.fore_ground = self.fore_ground.min(l.1.z).min(r.1.z);
        let rel =
            |p: &(Vector3<f64>, Vector3<f64>)| (p.0.z - self.heel_ground, p.1.z - self.fore_ground);
        let h = [rel(&l), rel(&r)];
        let Some((stance, point)) = self.state else {
            self.initialise(h);
            return;
        };
        let st = self.settings;
        let emit = |out: &mut EventBuffer, kind, side, te| {
            out.push(GaitEvent {
                kind,
                side,
                t: te,
                detected_at: t,
                detector: Detector::HeelToe,
            });
        };
        // Heel → tip of the stance foot.
        let (sh, sf) = h[idx(stance)];
        if point == SupportPoint::Heel && sh - sf >= st.rise_hysteresis {
            self.state = Some((stance, SupportPoint::Toe));
            if let Some(f) = self.feet.get_mut(idx(stance)) {
                f.contact = Contact::Toe;
            }
            emit(out, EventKind::HeelRise, stance, t);
        }
        // The other foot: foot off, then swing, then heel strike.
        let o = other(stance);
        let (oh, of) = h[idx(o)];
        let Some(f) = self.feet.get_mut(idx(o)) else {
            return;
        };
        if f.contact != Contact::Off {
            if of <= st.off_height {
                f.t_grounded = t;
            }
            if oh > st.lift_height && of > st.lift_height {
                f.contact = Contact::Off;
                f.cleared = false;
                f.min = f64::INFINITY;
                // Dated at most `confirm_time` back: the delay stays bounded.
                let te = if f.t_grounded.is_finite() {
                    f.t_grounded.max(t - st.confirm_time)
                } else {
                    t
                };
                emit(out, EventKind::FootOff, o, te);
            }
            return;
        }
        if !f.cleared {
            f.cleared = oh > st.swing_clearance;
            return;
        }
        if oh < f.min {
            f.min = oh;
            f.t_min = t;
            return;
        }
        let confirmed = oh >= f.min + st.confirm_rise || t - f.t_min >= st.confirm_time;
        if confirmed && f.min < st.strike_band {
            f.contact = Contact::Heel;
            f.t_grounded = t;
            let te = f.t_min;
            if let Some(s) = self.feet.get_mut(idx(stance))
                && s.contact == Contact::Unknown
            {
                s.contact = Contact::On;
            }
            self.state = Some((o, SupportPoint::Heel));
            emit(out, EventKind::FootStrike, o, te);
        } else if confirmed {
            // A local minimum in mid-air: keep looking from here.
            f.min = oh;
            f.t_min = t;
        }
    }

    fn initialise(&mut self, h: [(f64, f64); 2]) {
        let low = |p: (f64, f64)| p.0.min(p.1);
        let stance = if low(h[0]) <= low(h[1]) {
            Side::Left
        } else {
            Side::Right
        };
        let (sh, sf) = h[idx(stance)];
        let point = if sh <= sf {
            SupportPoint::Heel
        } else {
            SupportPoint::Toe
        };
        self.state = Some((stance, point));
        for (f, hh) in self.feet.iter_mut().zip(h) {
            let grounded = low(hh) < self.settings.lift_height;
            f.contact = if grounded {
                if hh.0 <= hh.1 {
                    Contact::Heel
                } else {
                    Contact::Toe
                }
            } else {
                Contact::Off
            };
            f.cleared = !grounded && hh.0 > self.settings.swing_clearance;
        }
    }
}

impl HeelToeDetector {
    /// Ground levels (heel, forefoot) in use (m): running minima over both feet.
    #[must_use]
    pub fn ground(&self) -> (f64, f64) {
        (self.heel_ground, self.fore_ground)
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use alloc::vec::Vec;

    use super::*;

    /// One foot's (heel, forefoot) heights (m) at phase `p` frames of a 100-frame cycle,
    /// strike at 0: flat until 45, heel rising 0.8 m/s (0.12 m at 60), forefoot off the
    /// ground at 60 rising 0.45 m/s to 0.09 m at 80, then both coming down, the heel
    /// reaching the ground exactly at 100, the forefoot 10 frames later.
    fn foot(p: i64) -> (f64, f64) {
        let q = p.rem_euclid(100);
        let s = |k: i64| k as f64 / 100.0; // frames → s
        let heel = match q {
            0..45 => 0.0,
            45..60 => 0.8 * s(q - 45),
            _ => 0.12 * s(100 - q) / 0.40,
        };
        let fore = match q {
            0..10 => 0.03 * s(10 - q) / 0.10,
            10..60 => 0.0,
            60..80 => 0.45 * s(q - 60),
            _ => 0.09 - 0.06 * s(q - 80) / 0.20,
        };
        (heel, fore)
    }

    fn run(frames: core::ops::Range<i64>, feet: impl Fn(i64) -> [(f64, f64); 2]) -> Vec<GaitEvent> {
        let mut d = HeelToeDetector::new(HeelToeSettings::default());
        let mut all = Vec::new();
        for k in frames {
            let t = k as f64 / 100.0;
            let f = feet(k);
            let p = |(h, fo): (f64, f64), y: f64| {
                // 5 cm of marker height above the floor: the detector subtracts the
                // running minima, so only changes matter.
                (
                    Vector3::new(0.0, y, h + 0.05),
                    Vector3::new(0.2, y, fo + 0.03),
                )
            };
            let mut out = EventBuffer::default();
            d.push(t, [Some(p(f[0], 0.1)), Some(p(f[1], -0.1))], &mut out);
            all.extend(out.iter().copied());
        }
        all
    }

    #[test]
    fn a_clean_gait_gives_every_event_at_its_frame() {
        // Left strikes at frame 0 + 100 k, right at 50 + 100 k; from frame 20 (left flat
        // in stance, right in swing, heel 0.09 m) to 313. By hand, per the module rules:
        // - right strike at 50 (heel minimum), confirmed 10 frames later (0.10 s, or 11
        //   frames when ten 0.01 s periods sum under 0.10 in floating point);
        // - left heel rise at 47 (heel 0.016 m, the first ≥ 0.01 m above the forefoot);
        // - left foot off: the forefoot passes 0.02 m (lift) at 65 (0.0225 m); the last
        //   frame within 0.01 m (off_height) of the ground is 62 (0.009 m);
        // and the same every half cycle, the feet swapped.
        let got = run(20..314, |k| [foot(k), foot(k - 50)]);
        let (l, r) = (Side::Left, Side::Right);
        let (fs, fo, hr) = (
            EventKind::FootStrike,
            EventKind::FootOff,
            EventKind::HeelRise,
        );
        let want = [
            (hr, l, 47),
            (fs, r, 50),
            (fo, l, 62),
            (hr, r, 97),
            (fs, l, 100),
            (fo, r, 112),
            (hr, l, 147),
            (fs, r, 150),
            (fo, l, 162),
            (hr, r, 197),
            (fs, l, 200),
            (fo, r, 212),
            (hr, l, 247),
            (fs, r, 250),
            (fo, l, 262),
            (hr, r, 297),
            (fs, l, 300),
        ];
        let mut got_sorted = got.clone();
        got_sorted.sort_by(|a, b| a.t.total_cmp(&b.t));
        assert_eq!(got_sorted.len(), want.len(), "{got_sorted:?}");
        let st = HeelToeSettings::default();
        for (e, (kind, side, frame)) in got_sorted.iter().zip(want) {
            assert_eq!(
                (e.kind, e.side, e.detector),
                (kind, side, Detector::HeelToe)
            );
            assert!(
                (e.t - frame as f64 / 100.0).abs() < 1e-9,
                "{e:?} vs frame {frame}"
            );
            let delay = e.detected_at - e.t;
            let bound = match kind {
                // The documented bound: confirm_time plus one frame period.
                EventKind::FootStrike => st.confirm_time + 0.01 + 1e-9,
                EventKind::FootOff => st.confirm_time + 1e-9,
                EventKind::HeelRise => 0.0,
            };
            assert!((0.0..=bound).contains(&delay), "{e:?}: delay {delay}");
            if kind == EventKind::FootStrike {
                // Heel on the ground after the minimum: confirmed by time, not by rise.
                assert!(delay >= st.confirm_time - 1e-9, "{e:?}");
            }
            if kind == EventKind::FootOff {
                // Seen at the lift frame, 3 frames after the dated one.
                assert!((delay - 0.03).abs() < 1e-9, "{e:?}");
            }
        }
    }

    #[test]
    fn the_strike_delay_bound_is_one_frame_over_confirm_time_at_worst() {
        // At 100 Hz, frame times k / 100: whether ten periods reach 0.10 s in floating
        // point depends on k, so some strikes are confirmed after 11 frames, 110 ms, the
        // maximum found on the recordings, and never more.
        let mut max = 0.0f64;
        for off in 0..100 {
            for e in run(20..1020, |k| [foot(k - off), foot(k - off - 50)]) {
                if e.kind == EventKind::FootStrike {
                    max = max.max(e.detected_at - e.t);
                }
            }
        }
        assert!(max > 0.10 + 1e-9 && max <= 0.11 + 1e-9, "max delay {max}");
    }

    #[test]
    fn a_still_subject_gives_no_events() {
        // Both feet flat for 60 s, exactly and with 4 mm of noise on every marker
        // (under the 1 cm heel-rise hysteresis and the 2 cm lift height): no events.
        assert!(run(0..6000, |_| [(0.0, 0.0), (0.0, 0.0)]).is_empty());
        let noise = |k: i64, i: u64| {
            let r = (k as u64 * 4 + i)
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            0.002 * ((r >> 11) as f64 / (1u64 << 52) as f64)
        };
        let still = run(0..6000, |k| {
            [(noise(k, 0), noise(k, 1)), (noise(k, 2), noise(k, 3))]
        });
        assert!(still.is_empty(), "{still:?}");
    }
}

//! The heel/toe state machine of seed 001 §8.1 (Rosati 2022, fig. 8.1), streaming.
//!
//! Two state variables: the stance leg (left/right) and its support point (heel/tip).
//! - **Heel → tip** of the stance foot when its heel rises above its forefoot. The
//!   thesis prints "Z_stancefootT ≥ Z_stancefootH"; with z up and each marker measured
//!   from its own ground level (so a flat foot reads 0/0) the heel *rise* is
//!   `heel − forefoot ≥ rise_hysteresis` — the physical event the text describes.
//! - **Change of support leg** at a local minimum of the swinging foot's heel height: its
//!   heel strike. Causally the minimum is confirmed when the heel has risen `confirm_rise`
//!   above it or not gone lower for `confirm_time` (default 0.10 s): that is the bounded
//!   delay (a 0.03 s wait fires on the slow terminal-swing descent, ~70 ms early on the
//!   recordings in `shared/data`). The thesis waits for tip support of the stance foot first; poise also accepts
//!   heel support when the swinging foot has cleared the ground (its heel rose above
//!   `swing_clearance`), so that a missed heel rise does not lose a step.
//! - **Foot off** (an addition: §8.1 gives double support as the heel-support time, which
//!   misses the trailing foot's toe off): the trailing foot is off when heel and forefoot
//!   are both above `lift_height`; the event time is the last frame its forefoot was within
//!   `off_height` of the ground, at most `confirm_time` back.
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
    /// Time without a lower heel that confirms the minimum (s): the bounded delay.
    /// Default 0.10 s.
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

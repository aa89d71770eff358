//! Step metrics from foot strikes and foot offs: length, width, duration and the share
//! of double support, one record per step (foot strike to the next contralateral one).

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{EventKind, GaitEvent};
use crate::Side;
use crate::sample::side_index;

/// One completed step, ending at the foot strike of `side`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StepMetrics {
    /// The foot that struck, ending the step.
    pub side: Side,
    /// Time of that foot strike (s).
    pub t: f64,
    /// Step length (m): AP distance between the two extrapolated CoPs along the heading.
    pub length: f64,
    /// Step width (m): ML distance between them, across the heading.
    pub width: f64,
    /// Duration (s) since the previous (contralateral) foot strike; NaN for the first.
    pub duration: f64,
    /// Share of `duration` in double support (from the previous foot strike to this
    /// foot's foot off), 0–1; NaN when the foot off was not seen.
    pub double_support_share: f64,
}

/// Builds [`StepMetrics`] from a stream of events of one detector.
#[derive(Clone, Copy, Debug, Default)]
pub struct StepTracker {
    last_strike: Option<(Side, f64)>,
    last_off: [Option<f64>; 2],
}

impl StepTracker {
    /// A tracker with no history.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            last_strike: None,
            last_off: [None; 2],
        }
    }

    /// Feeds one event with the feet's extrapolated CoPs (ground, m) and the walking
    /// heading (unit, ground); returns the step a foot strike completes.
    pub fn push(
        &mut self,
        e: &GaitEvent,
        cops: [Vector2<f64>; 2],
        heading: [f64; 2],
    ) -> Option<StepMetrics> {
        match e.kind {
            EventKind::FootOff => {
                if let Some(s) = self.last_off.get_mut(side_index(e.side)) {
                    *s = Some(e.t);
                }
                None
            }
            EventKind::HeelRise => None,
            EventKind::FootStrike => {
                let i = side_index(e.side);
                let d = cops[i] - cops[1 - i];
                let fwd = Vector2::new(heading[0], heading[1]);
                let length = d.dot(&fwd);
                let width = (d.x * fwd.y - d.y * fwd.x).abs();
                let (duration, ds) = match self.last_strike {
                    Some((prev_side, t0)) if prev_side != e.side && e.t > t0 => {
                        let dur = e.t - t0;
                        let ds = match self.last_off.get(i).copied().flatten() {
                            Some(off) if off >= t0 && off <= e.t => (off - t0) / dur,
                            _ => f64::NAN,
                        };
                        (dur, ds)
                    }
                    _ => (f64::NAN, f64::NAN),
                };
                self.last_strike = Some((e.side, e.t));
                Some(StepMetrics {
                    side: e.side,
                    t: e.t,
                    length,
                    width,
                    duration,
                    double_support_share: ds,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::events::Detector;

    fn ev(kind: EventKind, side: Side, t: f64) -> GaitEvent {
        GaitEvent {
            kind,
            side,
            t,
            detected_at: t,
            detector: Detector::Force,
        }
    }

    #[test]
    fn a_step_by_hand() {
        let mut s = StepTracker::new();
        let cops = [Vector2::new(0.0, 0.1), Vector2::new(0.6, -0.1)];
        assert!(
            s.push(
                &ev(EventKind::FootStrike, Side::Left, 1.0),
                cops,
                [1.0, 0.0]
            )
            .is_some()
        );
        assert!(
            s.push(&ev(EventKind::FootOff, Side::Right, 1.1), cops, [1.0, 0.0])
                .is_none()
        );
        let m = s
            .push(
                &ev(EventKind::FootStrike, Side::Right, 1.5),
                cops,
                [1.0, 0.0],
            )
            .unwrap();
        // Right CoP 0.6 m ahead, 0.2 m apart; 0.5 s step; DS 0.1/0.5 = 0.2.
        assert!((m.length - 0.6).abs() < 1e-12 && (m.width - 0.2).abs() < 1e-12);
        assert!((m.duration - 0.5).abs() < 1e-12 && (m.double_support_share - 0.2).abs() < 1e-12);
    }
}

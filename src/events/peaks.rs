//! A causal extremum picker with hysteresis and a bounded confirmation delay.

/// Looks for alternating maxima and minima of a signal.
///
/// The rule is a prominence test: an extremum is confirmed only once the signal has
/// moved `hysteresis` back from it. The opposite kind's search starts there, so each
/// extremum after the first also lies `hysteresis` beyond the one before it; the first
/// must be a local extremum (not the first sample, which has nothing before it). A signal
/// that never moves `hysteresis` (a still subject, noise below it) therefore gives no
/// extremum, however long it lasts. The delay is bounded by dropping, not by guessing:
/// an extremum whose confirmation comes more than `max_delay` after its (refined) time
/// is not returned, but the search still flips to the opposite kind, so a slow drift
/// gives no extremum either and the alternation holds. The time is refined by a
/// parabola through the extreme sample and its neighbours.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Extremum {
    /// `None` until the first extremum is confirmed: which kind comes first is not
    /// known before that, so both candidates are followed.
    seek_max: Option<bool>,
    max: Candidate,
    min: Candidate,
    prev: Option<(f64, f64)>,
}

/// The extreme sample so far of one kind, with its neighbours for the refinement.
#[derive(Clone, Copy, Debug)]
struct Candidate {
    best: f64,
    best_t: f64,
    before: (f64, f64),
    after: Option<(f64, f64)>,
}

/// A confirmed extremum: time (s) and value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Peak {
    pub(crate) t: f64,
    pub(crate) value: f64,
    pub(crate) is_max: bool,
}

impl Candidate {
    const NONE: Self = Self {
        best: f64::NAN,
        best_t: f64::NAN,
        before: (f64::NAN, f64::NAN),
        after: None,
    };

    /// Starts from the sample (t, x), `prev` the one before it.
    fn start(&mut self, t: f64, x: f64, prev: Option<(f64, f64)>) {
        *self = Self {
            best: x,
            best_t: t,
            before: prev.unwrap_or((f64::NAN, f64::NAN)),
            after: None,
        };
    }

    /// Takes the sample (t, x) in; how far it lies back from the best (≥ 0, 0 when it
    /// is the new best).
    fn update(&mut self, is_max: bool, t: f64, x: f64, prev: Option<(f64, f64)>) -> f64 {
        let back = if is_max { self.best - x } else { x - self.best };
        // Also while the best is still NaN. Ties keep the first sample: a plateau dates
        // at its start.
        if back < 0.0 || back.is_nan() {
            self.start(t, x, prev);
            return 0.0;
        }
        if self.after.is_none() {
            self.after = Some((t, x));
        }
        back
    }

    /// Vertex of the parabola through (before, best, after), clamped to the neighbours.
    fn refine(&self) -> f64 {
        let (t0, x0) = self.before;
        let Some((t2, x2)) = self.after else {
            return self.best_t;
        };
        let (t1, x1) = (self.best_t, self.best);
        if !(t0.is_finite() && x0.is_finite()) {
            return t1;
        }
        // Parabola through three points with uneven spacing.
        let d0 = (x1 - x0) / (t1 - t0);
        let d1 = (x2 - x1) / (t2 - t1);
        let a = (d1 - d0) / (t2 - t0);
        if a.abs() < 1e-300 || !a.is_finite() {
            return t1;
        }
        let tv = 0.5 * (t0 + t1) - d0 / (2.0 * a);
        if tv.is_finite() { tv.clamp(t0, t2) } else { t1 }
    }
}

impl Extremum {
    pub(crate) const fn new() -> Self {
        Self {
            seek_max: None,
            max: Candidate::NONE,
            min: Candidate::NONE,
            prev: None,
        }
    }

    /// Feeds one sample; returns a confirmed extremum.
    pub(crate) fn push(&mut self, t: f64, x: f64, hysteresis: f64, max_delay: f64) -> Option<Peak> {
        if !(t.is_finite() && x.is_finite()) {
            return None;
        }
        let prev = self.prev.replace((t, x));
        let is_max = match self.seek_max {
            Some(is_max) => {
                let c = if is_max { &mut self.max } else { &mut self.min };
                if c.update(is_max, t, x, prev) < hysteresis {
                    return None;
                }
                is_max
            }
            None => {
                let up = self.max.update(true, t, x, prev);
                let down = self.min.update(false, t, x, prev);
                if up >= hysteresis {
                    true
                } else if down >= hysteresis {
                    false
                } else {
                    return None;
                }
            }
        };
        let (c, other) = if is_max {
            (self.max, &mut self.min)
        } else {
            (self.min, &mut self.max)
        };
        // The opposite kind starts here, `hysteresis` from this one.
        other.start(t, x, prev);
        self.seek_max = Some(!is_max);
        let peak = Peak {
            t: c.refine(),
            value: c.best,
            is_max,
        };
        // The first sample is no local extremum: nothing before it.
        let local = c.before.0.is_finite();
        (local && t - peak.t <= max_delay).then_some(peak)
    }
}

#[cfg(test)]
mod tests {
    extern crate alloc;
    use alloc::vec::Vec;

    use super::*;

    /// Feeds `x(t)` at 100 Hz for `n` frames (t = k / 100 + `t0`); the confirmed peaks.
    fn run(n: u32, t0: f64, h: f64, d: f64, x: impl Fn(f64) -> f64) -> Vec<Peak> {
        let mut e = Extremum::new();
        (0..n)
            .filter_map(|k| {
                let t = f64::from(k) / 100.0 + t0;
                e.push(t, x(t), h, d)
            })
            .collect()
    }

    /// A deterministic noise in [-1, 1] (a linear congruential generator).
    fn noise(k: u64) -> f64 {
        let r = k
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    #[test]
    fn finds_alternating_extrema_of_a_sine() {
        // sin(2π t) from t = 0.003 rises first: maxima at 0.25 + k, minima at 0.75 + k
        // (by hand), each confirmed when it has come back 0.05 (acos(0.95) / 2π = 51 ms
        // later), well inside the 1 s bound.
        let peaks = run(200, 0.003, 0.05, 1.0, |t| {
            libm::sin(2.0 * core::f64::consts::PI * t)
        });
        assert_eq!(peaks.len(), 4, "{peaks:?}");
        for (p, want) in peaks.iter().zip([0.25, 0.75, 1.25, 1.75]) {
            assert!((p.t - want).abs() < 1e-3, "{} vs {want}", p.t);
        }
        assert!(peaks[0].is_max && !peaks[1].is_max && peaks[2].is_max);
        assert!((peaks[0].value - 1.0).abs() < 1e-3);
    }

    #[test]
    fn the_first_sample_is_no_extremum() {
        // cos(2π t) from t = 0 falls first: its start is the highest sample but not a
        // maximum; the first extremum is the minimum at 0.5.
        let peaks = run(150, 0.0, 0.05, 1.0, |t| {
            libm::cos(2.0 * core::f64::consts::PI * t)
        });
        assert_eq!(peaks.len(), 2, "{peaks:?}");
        assert!(
            !peaks[0].is_max && (peaks[0].t - 0.5).abs() < 1e-3,
            "{peaks:?}"
        );
        assert!(
            peaks[1].is_max && (peaks[1].t - 1.0).abs() < 1e-3,
            "{peaks:?}"
        );
    }

    #[test]
    fn a_still_signal_gives_nothing() {
        // 60 s of a constant, then of noise 0.009 peak (0.018 peak to peak) under a 0.02
        // hysteresis: nothing ever moves 0.02, so nothing is confirmed (the picker used
        // to confirm on every 0.15 s timeout).
        assert!(run(6000, 0.0, 0.02, 0.15, |_| 0.3).is_empty());
        let mut e = Extremum::new();
        for k in 0..6000u32 {
            let x = 0.3 + 0.009 * noise(u64::from(k));
            assert_eq!(e.push(f64::from(k) / 100.0, x, 0.02, 0.15), None, "k = {k}");
        }
    }

    #[test]
    fn a_slow_drift_gives_nothing() {
        // 0.05 sin(2π t / 20): extrema at 5 s and 15 s, but the signal comes back 0.02
        // from them only acos(0.6) / 2π × 20 = 2.95 s later, far past the 0.15 s bound:
        // dropped, not emitted late.
        assert!(
            run(4000, 0.0, 0.02, 0.15, |t| 0.05
                * libm::sin(2.0 * core::f64::consts::PI * t / 20.0))
            .is_empty()
        );
    }

    #[test]
    fn a_late_extremum_is_dropped_and_the_next_one_found() {
        // Rises to 1 at t = 1, holds 1 s, falls to 0 at 3 s and rises again. The maximum
        // (t = 1.0, first frame of the plateau) has come back 0.1 only at 2.1 s, 1.1 s
        // after it and past the 0.5 s bound: dropped. The minimum at 3 s has come back
        // 0.1 by 3.1 s: emitted.
        let x = |t: f64| {
            if t < 1.0 {
                t
            } else if t < 2.0 {
                1.0
            } else {
                (t - 3.0).abs()
            }
        };
        let peaks = run(400, 0.0, 0.1, 0.5, x);
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        assert!(
            !peaks[0].is_max && (peaks[0].t - 3.0).abs() < 0.01,
            "{peaks:?}"
        );
    }

    #[test]
    fn bad_numbers_are_skipped() {
        // Non-finite samples among a sine's change nothing: the same four extrema.
        let mut e = Extremum::new();
        let mut peaks = Vec::new();
        for k in 0..200u32 {
            let t = f64::from(k) / 100.0 + 0.003;
            for (tb, xb) in [(t, f64::NAN), (f64::NAN, 1.0), (f64::INFINITY, 0.0)] {
                assert_eq!(e.push(tb, xb, 0.05, 1.0), None);
            }
            peaks.extend(e.push(t, libm::sin(2.0 * core::f64::consts::PI * t), 0.05, 1.0));
        }
        assert_eq!(peaks.len(), 4, "{peaks:?}");
        assert!((peaks[0].t - 0.25).abs() < 1e-3);
    }
}

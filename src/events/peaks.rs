//! A causal extremum picker with hysteresis and a bounded confirmation delay.

/// Looks for alternating maxima and minima of a signal. An extremum is confirmed when
/// the signal has moved `hysteresis` back from it, or when `max_delay` seconds passed
/// without a new extremum; its time is refined by a parabola through the extreme sample
/// and its neighbours.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Extremum {
    seek_max: bool,
    best: f64,
    best_t: f64,
    before: (f64, f64),
    after: Option<(f64, f64)>,
    prev: Option<(f64, f64)>,
    started: bool,
}

/// A confirmed extremum: time (s) and value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Peak {
    pub(crate) t: f64,
    pub(crate) value: f64,
    pub(crate) is_max: bool,
}

impl Extremum {
    pub(crate) const fn new(seek_max: bool) -> Self {
        Self {
            seek_max,
            best: f64::NAN,
            best_t: f64::NAN,
            before: (f64::NAN, f64::NAN),
            after: None,
            prev: None,
            started: false,
        }
    }

    fn better(&self, x: f64) -> bool {
        if self.seek_max {
            x > self.best
        } else {
            x < self.best
        }
    }

    /// Feeds one sample; returns a confirmed extremum.
    pub(crate) fn push(&mut self, t: f64, x: f64, hysteresis: f64, max_delay: f64) -> Option<Peak> {
        if !(t.is_finite() && x.is_finite()) {
            return None;
        }
        let prev = self.prev.replace((t, x));
        if !self.started || self.better(x) {
            self.started = true;
            self.best = x;
            self.best_t = t;
            self.before = prev.unwrap_or((f64::NAN, f64::NAN));
            self.after = None;
            return None;
        }
        if self.after.is_none() {
            self.after = Some((t, x));
        }
        let back = if self.seek_max {
            self.best - x
        } else {
            x - self.best
        };
        if back >= hysteresis || t - self.best_t >= max_delay {
            let peak = Peak {
                t: self.refine(),
                value: self.best,
                is_max: self.seek_max,
            };
            self.seek_max = !self.seek_max;
            self.best = x;
            self.best_t = t;
            self.before = prev.unwrap_or((f64::NAN, f64::NAN));
            self.after = None;
            return Some(peak);
        }
        None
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_alternating_extrema_of_a_sine() {
        // sin(2π t): maxima at 0.25 + k, minima at 0.75 + k (by hand).
        let mut e = Extremum::new(true);
        let mut peaks = [Peak {
            t: 0.0,
            value: 0.0,
            is_max: false,
        }; 4];
        let mut n = 0;
        for k in 0..200 {
            let t = f64::from(k) * 0.01 + 0.003;
            let x = libm::sin(2.0 * core::f64::consts::PI * t);
            if let Some(p) = e.push(t, x, 0.05, 1.0)
                && let Some(s) = peaks.get_mut(n)
            {
                *s = p;
                n += 1;
            }
        }
        assert_eq!(n, 4);
        for (p, want) in peaks.iter().zip([0.25, 0.75, 1.25, 1.75]) {
            assert!((p.t - want).abs() < 1e-3, "{} vs {want}", p.t);
        }
        assert!(peaks[0].is_max && !peaks[1].is_max);
    }
}

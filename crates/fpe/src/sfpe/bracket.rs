//! The cold start along α at α_z = 0: eq. 27 bracketed on [2θ₀, α_lim] and narrowed by
//! Illinois steps — the same iterates as [`crate::fpe2d`]'s `illinois` (so the LM
//! fallback starts where it always did), keeping the whole residual vectors of the last
//! two points for the Newton–Broyden start.

use nalgebra::Vector2;

/// Illinois on r(α).x between `lo` (r.x > 0) and `hi` (r.x < 0).
pub(super) struct Illinois {
    lo: (f64, Vector2<f64>),
    hi: (f64, Vector2<f64>),
    flo: f64,
    fhi: f64,
    side: i8,
    /// Steps taken.
    steps: u32,
    /// Set once r.x = 0 was hit or the bracket shrank to round-off.
    done: Option<f64>,
    /// The last evaluated point (α, r(α, 0)).
    pub(super) last: (f64, Vector2<f64>),
    /// The one before it (a bracket end at first).
    pub(super) previous: (f64, Vector2<f64>),
}

impl Illinois {
    /// The bracket `lo` (r.x > 0), `hi` (r.x < 0), no step taken.
    pub(super) fn new(lo: (f64, Vector2<f64>), hi: (f64, Vector2<f64>)) -> Self {
        Self {
            lo,
            hi,
            flo: lo.1.x,
            fhi: hi.1.x,
            side: 0,
            steps: 0,
            done: None,
            last: hi,
            previous: lo,
        }
    }

    /// Takes steps until `cap` steps in all (or the end: a zero, a round-off bracket).
    pub(super) fn run(&mut self, r: impl Fn(f64) -> Vector2<f64>, cap: u32) {
        while self.steps < cap && self.done.is_none() {
            self.steps += 1;
            let (lo, hi) = (self.lo.0, self.hi.0);
            let x = (lo * self.fhi - hi * self.flo) / (self.fhi - self.flo);
            let x = if x.is_finite() && x > lo && x < hi {
                x
            } else {
                0.5 * (lo + hi)
            };
            let fx = r(x);
            self.previous = self.last;
            self.last = (x, fx);
            if fx.x == 0.0 || (hi - lo) <= 1e-15 * hi.abs().max(1.0) {
                self.done = Some(x);
                return;
            }
            if fx.x > 0.0 {
                self.lo = self.last;
                self.flo = fx.x;
                if self.side == -1 {
                    self.fhi *= 0.5;
                }
                self.side = -1;
            } else {
                self.hi = self.last;
                self.fhi = fx.x;
                if self.side == 1 {
                    self.flo *= 0.5;
                }
                self.side = 1;
            }
        }
    }

    /// The estimate the LM starts from (the Illinois answer so far).
    pub(super) fn estimate(&self) -> f64 {
        self.done.unwrap_or(0.5 * (self.lo.0 + self.hi.0))
    }
}

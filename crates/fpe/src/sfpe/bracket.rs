//! The cold start along α at α_z = 0: eq. 27 bracketed on [2θ₀, α_lim] and narrowed by
//! Illinois steps — the same iterates as [`crate::fpe2d`]'s `illinois` (so the LM
//! fallback starts where it always did), keeping the whole residual vectors of the last
//! two points for the Newton–Broyden start.

use nalgebra::Vector2;

/// What the bracketing found.
pub(super) struct Bracketed {
    /// The estimate the LM starts from (the Illinois answer).
    pub(super) estimate: f64,
    /// The last evaluated point (α, r(α, 0)).
    pub(super) last: (f64, Vector2<f64>),
    /// The one before it (a bracket end at first).
    pub(super) previous: (f64, Vector2<f64>),
}

/// Illinois on r(α).x between `lo` (r.x > 0) and `hi` (r.x < 0), at most `cap` steps.
pub(super) fn illinois(
    r: impl Fn(f64) -> Vector2<f64>,
    lo: (f64, Vector2<f64>),
    hi: (f64, Vector2<f64>),
    cap: u32,
) -> Bracketed {
    let (mut lo, mut hi) = (lo, hi);
    let (mut flo, mut fhi) = (lo.1.x, hi.1.x);
    let mut last = hi;
    let mut previous = lo;
    let mut side = 0;
    for _ in 0..cap {
        let x = (lo.0 * fhi - hi.0 * flo) / (fhi - flo);
        let x = if x.is_finite() && x > lo.0 && x < hi.0 {
            x
        } else {
            0.5 * (lo.0 + hi.0)
        };
        let fx = r(x);
        previous = last;
        last = (x, fx);
        if fx.x == 0.0 || (hi.0 - lo.0) <= 1e-15 * hi.0.abs().max(1.0) {
            return Bracketed {
                estimate: x,
                last,
                previous,
            };
        }
        if fx.x > 0.0 {
            lo = last;
            flo = fx.x;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = last;
            fhi = fx.x;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    Bracketed {
        estimate: 0.5 * (lo.0 + hi.0),
        last,
        previous,
    }
}

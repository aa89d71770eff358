//! The BoS border of eq. 9 as pieces, and the nearest border point to an SS point.
//!
//! Written for a stream of postures, where the piece that wins changes from sample to
//! sample and a mispredicted branch costs more than a few extra multiplications: every
//! candidate is computed, the distance is a running minimum and the point is fetched by
//! an index into the candidates. What keeps LLVM from turning this back into branches
//! on x86: each `f64` select has a comparison of its own (two selects on one
//! comparison, a select whose comparison is also used elsewhere, or one comparing a
//! value loaded through an index, become a branch), a piece that does not exist is a
//! candidate at +∞ rather than a flag, and the point's half is picked by bit masks from
//! the sign of q.y (five selects on one comparison would be a branch).

use nalgebra::Vector2;

use super::BaseOfSupport;
use crate::math;

/// The border pieces of a BoS, computed once per posture.
pub(crate) struct Border {
    /// Left half (y_SS ≥ 0), right half (y_SS < 0).
    halves: [Half; 2],
    /// The stretch lo ≤ |x| ≤ hi of y = 0 where one half sticks out past the other (m);
    /// lo = +∞ when the halves are equally wide (no stretch).
    lo: f64,
    hi: f64,
}

/// One half of the BoS on x ≥ 0: the arc from its apex (0, ±r) to its rim end (w, rim)
/// and, when r > d_h, the side segment x = d_h between y = 0 and the rim.
#[derive(Clone, Copy)]
struct Half {
    /// Radius r (m).
    r: f64,
    /// Half-width at the rim, min(r, d_h) (m).
    w: f64,
    /// x of the side segment: d_h when r > d_h, else +∞ (no side segment) (m).
    side_x: f64,
    /// The side segment's y range (m): [0, rim] on the left, [rim, 0] on the right.
    side_lo: f64,
    side_hi: f64,
}

impl Half {
    /// The half of radius r (m), r² given too (m²): see [`Border::with_squares`].
    #[inline(always)]
    fn new(r: f64, r2: f64, sign: f64, dh: f64) -> Self {
        let w = if r < dh { r } else { dh };
        // r² − w² with w = min(r, d_h), written so that no second select hangs on r < d_h:
        // r² − d_h² where r ≥ d_h, else 0 (the same numbers; a NaN passes through).
        let e = r2 - dh * dh;
        let rim = math::sqrt(if e < 0.0 { 0.0 } else { e }) * sign;
        let (side_lo, side_hi) = if sign > 0.0 { (0.0, rim) } else { (rim, 0.0) };
        Self {
            r,
            w,
            side_x: if r > dh { dh } else { f64::INFINITY },
            side_lo,
            side_hi,
        }
    }
}

impl Border {
    #[inline(always)]
    pub(super) fn of(b: &BaseOfSupport) -> Self {
        Self::with_squares(b, b.r_left * b.r_left, b.r_right * b.r_right)
    }

    /// [`Border::of`] with r_L², r_R² (m²) given: the per-sample path has them from D²
    /// and t without waiting for the root D (then the rims' roots run alongside it).
    #[inline(always)]
    pub(super) fn with_squares(b: &BaseOfSupport, r2_left: f64, r2_right: f64) -> Self {
        let dh = b.heel_to_cop;
        let (l, r) = (
            Half::new(b.r_left, r2_left, 1.0, dh),
            Half::new(b.r_right, r2_right, -1.0, dh),
        );
        let lo = if l.w < r.w { l.w } else { r.w };
        let hi = if l.w > r.w { l.w } else { r.w };
        // No stretch when the widths agree: lo = +∞ puts it at +∞ (clamp(x, ∞, hi) = ∞).
        let lo = if hi > lo { lo } else { f64::INFINITY };
        Self {
            halves: [l, r],
            lo,
            hi,
        }
    }

    /// The half a point with SS ordinate `y` is on (the right one for y < 0), picked
    /// by masks from y's sign bit: a select would be a branch, mispredicted on random
    /// postures. y + 0 turns −0 into +0, so the sign bit says exactly y < 0 (a NaN
    /// picks by its sign; the point is then meaningless anyway).
    #[inline(always)]
    fn half_of(&self, y: f64) -> Half {
        let m = sign_mask(y + 0.0);
        let [l, r] = self.halves;
        Half {
            r: pick(m, r.r, l.r),
            w: pick(m, r.w, l.w),
            side_x: pick(m, r.side_x, l.side_x),
            side_lo: pick(m, r.side_lo, l.side_lo),
            side_hi: pick(m, r.side_hi, l.side_hi),
        }
    }

    /// Nearest point of the border and its (unsigned) distance (m).
    ///
    /// The border is symmetric in x_SS, so the search runs on q = (|x|, y) and the sign
    /// is put back at the end. Only the half on q's side of y = 0 needs searching: for
    /// q.y ≥ 0, every point of the lower pieces is at least as far as their top end
    /// (w_R, 0) (the lower arc's nearest point to an upper q is an end of it, and a side
    /// segment's is its top), and (w_R, 0) lies on the stretch or on the upper half's
    /// end. The brute-force property test checks it.
    ///
    /// Candidates, first minimum wins: the arc (q's radial projection r·q/|q| when it
    /// falls on the arc; the apex for q = 0, where every arc point is at distance r),
    /// the side segment, the stretch. When the projection misses the arc, the arc's
    /// nearest point is its rim end (w, rim) — but then r·q.x > w·|q| ≥ w·q.x, so
    /// r > d_h = w, and the rim end is the top of the side segment, whose clamped
    /// candidate is never farther (a tie is the same point). So the rim end need not be
    /// a candidate, the best of side and stretch does not depend on |q|, and its root
    /// runs alongside the root of |q|² instead of after it: the roots are what this
    /// costs (≈ 40 cycles of latency each on the machines we measure).
    ///
    /// Also says whether p is in the BoS ([`BaseOfSupport::contains`]: |x| ≤ d_h and
    /// |p|² ≤ r² on p's half), from the same |q|² and r (`dh` is d_h, m).
    #[inline(always)]
    pub(super) fn nearest(&self, p: Vector2<f64>, dh: f64) -> (Vector2<f64>, f64, bool) {
        let c = self.candidates(p, dh);
        // [x, y, distance] per candidate, fetched by index: selecting three values on
        // one comparison would compile to a branch. The arc's distance is |n − r|, or
        // +∞ when it is out (arc_d2 − (n − r)² is then +∞, else exactly 0).
        let k = c.h.r / (c.n + (c.dir_y - c.qy));
        let candidates = [
            [c.qx * k, c.dir_y * k, c.arc_dist],
            [0.0, 0.0, 0.0],
            [c.h.side_x, c.side_y, c.pieces_dist],
            [c.stretch_x, 0.0, c.pieces_dist],
        ];
        let i = if c.pieces_wins { c.pieces } else { 0 };
        let [x, y, distance] = candidates[i & 3];
        let x = if p.x < 0.0 { -x } else { x };
        (Vector2::new(x, y), distance, c.inside)
    }

    /// [`Border::nearest`] without the point: the (unsigned) distance (m) and whether p
    /// is in the BoS — the same numbers, bit for bit, for callers that read no point
    /// (the point's candidates and its division then are not computed at all).
    #[inline(always)]
    pub(super) fn distance(&self, p: Vector2<f64>, dh: f64) -> (f64, bool) {
        let c = self.candidates(p, dh);
        // The first minimum, as in `nearest`: a tie goes to the arc (whose distance is
        // then the pieces' too).
        let distance = if c.pieces_wins {
            c.pieces_dist
        } else {
            c.arc_dist
        };
        (distance, c.inside)
    }

    /// What [`Border::nearest`] and [`Border::distance`] share: every candidate's
    /// distance, and the pieces' points.
    #[inline(always)]
    fn candidates(&self, p: Vector2<f64>, dh: f64) -> Candidates {
        let (qx, qy) = (p.x.abs(), p.y);
        let h = self.half_of(qy);

        // The side segment and the stretch of y = 0, each at +∞ when absent; the first
        // of the two wins a tie.
        let side_y = clamp(qy, h.side_lo, h.side_hi);
        let side_d2 = (qx - h.side_x) * (qx - h.side_x) + (qy - side_y) * (qy - side_y);
        let stretch_x = clamp(qx, self.lo, self.hi);
        let stretch_d2 = (qx - stretch_x) * (qx - stretch_x) + qy * qy;
        let pieces = if stretch_d2 < side_d2 { 3 } else { 2 };
        let pieces_d2 = if stretch_d2 < side_d2 {
            stretch_d2
        } else {
            side_d2
        };

        // The arc, at distance |n − r| (= sqrt((n − r)²) exactly) when the projection
        // falls on it (r·q.x ≤ w·|q|), else out of the running (+∞). A NaN fails the
        // test and propagates.
        let n2 = qx * qx + qy * qy;
        let n = math::sqrt(n2);
        let arc_d2 = (n - h.r) * (n - h.r);
        let arc_d2 = if h.r * qx <= h.w * n {
            arc_d2
        } else {
            f64::INFINITY
        };
        // q = 0: the point is the apex (0, r) — q is then on the left half. Projecting
        // the direction (0, 1) instead of q gives it without a select on the point:
        // dir_y − q.y is 1 at q = 0 and exactly 0 elsewhere.
        let dir_y = if n == 0.0 { 1.0 } else { qy };
        let arc_dist = (n - h.r).abs() + (arc_d2 - (n - h.r) * (n - h.r));
        // |q|² = |p|² exactly (squares ignore the sign); h.r is `radius(p.y)` but for a
        // NaN y, where both tests fail anyway (qx ≤ d_h or |q|² ≤ r² is then false).
        let inside = (qx <= dh) & (n2 <= h.r * h.r);
        Candidates {
            h,
            qx,
            qy,
            n,
            dir_y,
            arc_dist,
            side_y,
            stretch_x,
            pieces,
            pieces_dist: math::sqrt(pieces_d2),
            pieces_wins: pieces_d2 < arc_d2,
            inside,
        }
    }
}

/// The candidates of one point (see [`Border::nearest`]), for the point or the distance.
struct Candidates {
    h: Half,
    qx: f64,
    qy: f64,
    /// |q| (m).
    n: f64,
    /// The direction projected on the arc: q.y, or 1 at q = 0.
    dir_y: f64,
    /// The arc's distance, +∞ when the projection misses it (m).
    arc_dist: f64,
    /// The side segment's nearest y and the stretch's nearest x (m).
    side_y: f64,
    stretch_x: f64,
    /// Index of the nearer of side (2) and stretch (3), and its distance (m).
    pieces: usize,
    pieces_dist: f64,
    /// The nearer piece is strictly nearer than the arc.
    pieces_wins: bool,
    inside: bool,
}

/// `x` limited to [lo, hi] (lo ≤ hi); a NaN maps to `lo` (`f64::clamp` passes NaN on).
#[inline(always)]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let below_hi = if x < hi { x } else { hi };
    if x > lo { below_hi } else { lo }
}

/// All ones when `x`'s sign bit is set (x < 0, −0, or a NaN with the sign set), else 0.
#[inline(always)]
fn sign_mask(x: f64) -> u64 {
    ((x.to_bits() as i64) >> 63) as u64
}

/// `a` where `m` is all ones, `b` where it is 0, by bits: no branch, whatever LLVM
/// thinks of the prediction.
#[inline(always)]
fn pick(m: u64, a: f64, b: f64) -> f64 {
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_mask_after_adding_zero_is_exactly_less_than_zero() {
        // −0 + 0 = +0 (round to nearest), so −0 is not "negative" — as `y < 0.0` says.
        for y in [-0.0, 0.0, 1e-310, 2.5, f64::INFINITY] {
            assert_eq!(sign_mask(y + 0.0), 0, "{y}");
        }
        for y in [-1e-310, -2.5, f64::NEG_INFINITY, -f64::MIN_POSITIVE] {
            assert_eq!(sign_mask(y + 0.0), u64::MAX, "{y}");
        }
        // pick keeps every bit, −0 and NaN payloads included.
        let nan = f64::from_bits(0x7ff8_0000_0000_1234);
        assert_eq!(pick(u64::MAX, -0.0, nan).to_bits(), (-0.0_f64).to_bits());
        assert_eq!(pick(0, -0.0, nan).to_bits(), nan.to_bits());
    }
}

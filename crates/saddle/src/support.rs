//! Base of support and margins of stability, Tiseo 2018 eq. 9 (DESIGN §3 ruling).
//!
//! In SS the BoS is the union of two halves:
//!
//! ```text
//!   left  (y_SS ≥ 0):  |x_SS| ≤ d_h  and  x_SS² + y_SS² ≤ r_L²,   r_L = |p_L − s0|
//!   right (y_SS < 0):  |x_SS| ≤ d_h  and  x_SS² + y_SS² ≤ r_R²,   r_R = |p_R − s0|
//! ```
//!
//! Its border is the MoS. Each half is convex but the union is not when r_L ≠ r_R (a step
//! along y_SS = 0), so the signed distance is computed from the border pieces themselves:
//! two circular arcs, up to four segments x_SS = ±d_h, and the two stretches of
//! y_SS = 0 where one half sticks out beyond the other.
//!
//! Under this reading the BoS's mediolateral extent in TS is about d_SW + 2·d_h·d_SL/D
//! (≈ 0.3 m for typical steps, DESIGN §3): wider than the 0.10–0.15 m Tiseo et al. quote
//! from McAndrew Young et al. 2012. The trend of the paper's fig. 9 cannot be checked
//! without the figure; `d_h` is a setting so users can narrow it.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::frame::SaddleFrame;
use crate::math;

/// The BoS of eq. 9 in SS: half-width d_h along x_SS and the radii r_L, r_R.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaseOfSupport {
    /// d_h (m): |x_SS| ≤ d_h.
    pub heel_to_cop: f64,
    /// r_L = |p_L − s0| (m): radius of the left half.
    pub r_left: f64,
    /// r_R = |p_R − s0| (m): radius of the right half.
    pub r_right: f64,
}

/// A point's relation to the BoS border (the MoS), in SS and in TS.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Margin {
    /// Whether the point is in the BoS (eq. 9; the border counts as inside).
    pub inside: bool,
    /// Signed distance to the border (m): positive inside, negative outside. Distances
    /// are the same in SS and TS (eq. 1 is a rigid motion).
    pub distance: f64,
    /// Nearest border point in SS (m).
    pub nearest_ss: Vector2<f64>,
    /// Nearest border point in TS (m), mapped back with eq. 1.
    pub nearest_ts: Vector2<f64>,
}

impl BaseOfSupport {
    /// The BoS of a frame: r_i = |p_i − s0| (eq. 9). With the frame built from p_L, p_R,
    /// r_L = (1 − t)·D and r_R = |t|·D, so no CoP is needed again.
    #[must_use]
    #[inline]
    pub fn new(frame: &SaddleFrame, heel_to_cop: f64) -> Self {
        let d = frame.cop_distance;
        Self {
            heel_to_cop,
            r_left: ((1.0 - frame.t) * d).abs(),
            r_right: (frame.t * d).abs(),
        }
    }

    /// Radius of the half on `y_ss`'s side (left for y_SS ≥ 0).
    #[inline]
    fn radius(&self, y_ss: f64) -> f64 {
        if y_ss >= 0.0 {
            self.r_left
        } else {
            self.r_right
        }
    }

    /// Membership of an SS point (m) in the BoS, eq. 9.
    #[must_use]
    #[inline]
    pub fn contains(&self, p_ss: Vector2<f64>) -> bool {
        let r = self.radius(p_ss.y);
        p_ss.x.abs() <= self.heel_to_cop && p_ss.x * p_ss.x + p_ss.y * p_ss.y <= r * r
    }

    /// Signed distance (m, positive inside) of an SS point to the BoS border and the
    /// nearest border point, in SS and mapped back to TS through `frame` (eq. 1, 9).
    #[must_use]
    #[inline]
    pub fn margin(&self, frame: &SaddleFrame, p_ss: Vector2<f64>) -> Margin {
        self.margin_on(&Border::of(self), frame, p_ss)
    }

    /// [`BaseOfSupport::margin`] for two points (e.g. CoM and XCoM), sharing the border
    /// geometry between them.
    #[must_use]
    #[inline(always)]
    pub fn margins(
        &self,
        frame: &SaddleFrame,
        a_ss: Vector2<f64>,
        b_ss: Vector2<f64>,
    ) -> [Margin; 2] {
        let border = Border::of(self);
        [
            self.margin_on(&border, frame, a_ss),
            self.margin_on(&border, frame, b_ss),
        ]
    }

    #[inline(always)]
    fn margin_on(&self, border: &Border, frame: &SaddleFrame, p_ss: Vector2<f64>) -> Margin {
        let (nearest_ss, dist) = border.nearest(p_ss);
        let inside = self.contains(p_ss);
        Margin {
            inside,
            distance: if inside { dist } else { -dist },
            nearest_ss,
            nearest_ts: frame.to_task(nearest_ss),
        }
    }
}

/// The border pieces of a BoS, computed once per posture.
struct Border {
    dh: f64,
    /// Per half (left, right): radius, sign of y, half-width along x at the rim, y of
    /// the rim (where the arc meets |x| = d_h, or y = 0 when r ≤ d_h).
    halves: [(f64, f64, f64, f64); 2],
    /// The stretch lo < |x| ≤ hi of y = 0 where one half sticks out past the other.
    lo: f64,
    hi: f64,
}

impl Border {
    #[inline(always)]
    fn of(b: &BaseOfSupport) -> Self {
        let dh = b.heel_to_cop;
        let half = |r: f64, sign: f64| {
            let w = if r < dh { r } else { dh };
            (r, sign, w, math::sqrt(r * r - w * w) * sign)
        };
        let (l, r) = (half(b.r_left, 1.0), half(b.r_right, -1.0));
        let (lo, hi) = if l.2 < r.2 { (l.2, r.2) } else { (r.2, l.2) };
        Self {
            dh,
            halves: [l, r],
            lo,
            hi,
        }
    }

    /// Nearest point of the border and its (unsigned) distance.
    ///
    /// The border is symmetric in x_SS, so the search runs on |x| and the sign is put
    /// back at the end. On x ≥ 0 the pieces are: per half, the arc from its apex
    /// (0, ±r) to its rim end (w, rim) and, when r > d_h, the side segment x = d_h from
    /// y = 0 to the rim; plus the stretch of y = 0 between the halves' widths. Only the
    /// half on q's side of y = 0 needs searching: for q.y ≥ 0, every point of the lower
    /// pieces is at least as far as their top end (w_R, 0) (the lower arc's nearest point
    /// to an upper q is an end of it, and a side segment's is its top), and (w_R, 0) lies
    /// on the stretch or on the upper half's end. The brute-force property test checks it.
    #[inline(always)]
    fn nearest(&self, p: Vector2<f64>) -> (Vector2<f64>, f64) {
        let q = Vector2::new(p.x.abs(), p.y);
        let (r, sign, half_width, rim) = self.halves[usize::from(q.y < 0.0)];
        let n = math::sqrt(q.x * q.x + q.y * q.y);
        // The arc: q's radial projection r·q/|q| when it falls on the arc (same side of
        // y = 0 — guaranteed by the choice of half — and r·q.x ≤ w·|q|), at distance
        // |n − r|; else its rim end (w, rim). The point itself is only divided out if
        // the arc wins.
        let radial = n > 0.0 && r * q.x <= half_width * n;
        let mut best = if radial {
            Nearest {
                point: Vector2::zeros(),
                dist2: (n - r) * (n - r),
                radial: true,
            }
        } else if n == 0.0 {
            // q = 0: every arc point is at distance r. Take the apex.
            Nearest {
                point: Vector2::new(0.0, r * sign),
                dist2: r * r,
                radial: false,
            }
        } else {
            // Outside the arc's range (or NaN, which then propagates to the distance).
            let end = Vector2::new(half_width, rim);
            Nearest {
                point: end,
                dist2: (q - end).norm_squared(),
                radial: false,
            }
        };
        if r > self.dh {
            let (y0, y1) = if sign > 0.0 { (0.0, rim) } else { (rim, 0.0) };
            best.offer(q, Vector2::new(self.dh, clamp(q.y, y0, y1)));
        }
        if self.hi > self.lo {
            best.offer(q, Vector2::new(clamp(q.x, self.lo, self.hi), 0.0));
        }
        let point = if best.radial { q * (r / n) } else { best.point };
        let x = if p.x < 0.0 { -point.x } else { point.x };
        (Vector2::new(x, point.y), math::sqrt(best.dist2))
    }
}

/// Running minimum over candidate border points.
struct Nearest {
    point: Vector2<f64>,
    dist2: f64,
    /// The best so far is the arc's radial projection (its point not yet computed).
    radial: bool,
}

impl Nearest {
    #[inline]
    fn offer(&mut self, p: Vector2<f64>, q: Vector2<f64>) {
        let d2 = (p - q).norm_squared();
        // A NaN candidate never wins.
        if d2 < self.dist2 {
            self.point = q;
            self.dist2 = d2;
            self.radial = false;
        }
    }
}

/// `x` limited to [lo, hi] (lo ≤ hi); a NaN maps to `lo` (`f64::clamp` passes NaN on).
#[inline]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x > lo {
        if x < hi { x } else { hi }
    } else {
        lo
    }
}

/// Hof's extrapolated CoM, XCoM = c + v/ω0 with ω0 = sqrt(g/l) (Hof et al. 2005), on the
/// ground plane. `com_xy` (m), `vel_xy` (m/s), `omega0` (1/s).
#[must_use]
#[inline]
pub fn xcom(com_xy: Vector2<f64>, vel_xy: Vector2<f64>, omega0: f64) -> Vector2<f64> {
    com_xy + vel_xy * (1.0 / omega0)
}

/// ω0 = sqrt(g/l) (1/s) for a pendulum of length l (m) under gravity g (m/s²).
#[must_use]
#[inline]
pub fn natural_frequency(gravity: f64, length: f64) -> f64 {
    math::sqrt(gravity / length)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fig1() -> (SaddleFrame, BaseOfSupport) {
        let f = SaddleFrame::new(
            Vector2::new(0.0, 0.1),
            Vector2::new(0.0, -0.1),
            1.0,
            1.0,
            1e-3,
        )
        .unwrap();
        (f, BaseOfSupport::new(&f, 0.1))
    }

    #[test]
    fn fig1_bos_is_a_disc_of_radius_0_1() {
        // r_L = r_R = 0.1 = d_h: the BoS is the disc of radius 0.1 about s0.
        let (f, b) = fig1();
        assert!((b.r_left - 0.1).abs() < 1e-15 && (b.r_right - 0.1).abs() < 1e-15);
        let m = b.margin(&f, Vector2::zeros());
        assert!(m.inside && (m.distance - 0.1).abs() < 1e-15);
        let m = b.margin(&f, Vector2::new(0.0, 0.13));
        assert!(!m.inside && (m.distance + 0.03).abs() < 1e-12);
        assert!((m.nearest_ts - Vector2::new(0.0, 0.1)).norm() < 1e-12);
        let m = b.margin(&f, Vector2::new(0.06, -0.08)); // on the rim: |p| = 0.1
        assert!(m.distance.abs() < 1e-12);
    }

    #[test]
    fn wide_stance_bos_has_flat_sides_at_d_h() {
        // Feet 0.6 m apart, d_h = 0.1: r = 0.3 > d_h, the border in front is x = 0.1.
        let f = SaddleFrame::new(
            Vector2::new(0.0, 0.3),
            Vector2::new(0.0, -0.3),
            1.0,
            1.0,
            1e-3,
        )
        .unwrap();
        let b = BaseOfSupport::new(&f, 0.1);
        let m = b.margin(&f, Vector2::new(0.04, 0.05));
        assert!(m.inside && (m.distance - 0.06).abs() < 1e-12);
        assert!((m.nearest_ss - Vector2::new(0.1, 0.05)).norm() < 1e-12);
        // Beyond the corner (0.1, sqrt(0.09 − 0.01) = 0.28284…): distance to the corner.
        let corner = Vector2::new(0.1, 0.08_f64.sqrt());
        let p = Vector2::new(0.2, 0.4);
        let m = b.margin(&f, p);
        assert!(!m.inside);
        assert!((m.distance + (p - corner).norm()).abs() < 1e-12);
    }

    #[test]
    fn unequal_radii_step_at_the_saddle_line() {
        // r_L = 0.05, r_R = 0.2, d_h = 0.1 (taken directly): the right half sticks out
        // along y = 0 for 0.05 < |x| ≤ 0.1. A point just below that stretch is inside,
        // at distance = its depth (to y=0? no: the stretch is not border from below).
        let f = SaddleFrame::new(
            Vector2::new(0.0, 0.05),
            Vector2::new(0.0, -0.2),
            1.0,
            1.0,
            1e-3,
        )
        .unwrap();
        let b = BaseOfSupport {
            heel_to_cop: 0.1,
            r_left: 0.05,
            r_right: 0.2,
        };
        // (0.08, −0.01): inside the right half. Nearest border: the stretch y = 0 at
        // distance 0.01 (it is border: just above is outside the left half).
        let m = b.margin(&f, Vector2::new(0.08, -0.01));
        assert!(m.inside && (m.distance - 0.01).abs() < 1e-12);
        // (0.08, 0.01): outside (left half is only 0.05 wide), 0.01 from the stretch.
        let m = b.margin(&f, Vector2::new(0.08, 0.01));
        assert!(!m.inside && (m.distance + 0.01).abs() < 1e-12);
    }

    #[test]
    fn xcom_by_hand() {
        // l = 1 m, g = 9.80665: ω0 = 3.13155… 1/s; v = 0.5 m/s → offset 0.15966… m.
        let w = natural_frequency(9.80665, 1.0);
        assert!((w - 3.131_557_121).abs() < 1e-8);
        let x = xcom(Vector2::new(1.0, 0.0), Vector2::new(0.0, 0.5), w);
        assert!((x.y - 0.5 / 3.131_557_121).abs() < 1e-9);
    }
}

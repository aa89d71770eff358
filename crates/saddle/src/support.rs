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

mod border;

use border::Border;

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
        // `&`, not `&&`: both sides are cheap, and a branch on the first would be
        // mispredicted on a stream of postures.
        (p_ss.x.abs() <= self.heel_to_cop) & (p_ss.x * p_ss.x + p_ss.y * p_ss.y <= r * r)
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

    /// [`BaseOfSupport::margins`] for a BoS made by [`BaseOfSupport::new`] from the frame
    /// of CoPs p_L, p_R and legs h_L, h_R, in the form `M` (a full [`Margin`], or its
    /// signed distance only). The rims need r² − d_h²; r_R² = t²·D² with
    /// t = 1/2 + (h_R² − h_L²)/(2D²) (eq. A.2) is worked out here from D² directly, so
    /// the rims' roots run alongside the root D instead of after it (and after the
    /// division for 1/D). It differs from r_R·r_R in the last bits only.
    #[inline(always)]
    pub(crate) fn margins_of_frame<M: MarginForm>(
        &self,
        frame: &SaddleFrame,
        legs: (Vector2<f64>, Vector2<f64>, f64, f64),
        a_ss: Vector2<f64>,
        b_ss: Vector2<f64>,
    ) -> [M; 2] {
        let (left, right, h_left, h_right) = legs;
        let d = left - right;
        let d2 = d.x * d.x + d.y * d.y;
        let t = 0.5 + 0.5 * (h_right * h_right - h_left * h_left) / d2;
        let s = 1.0 - t;
        let border = Border::with_squares(self, s * s * d2, t * t * d2);
        [
            M::of(self, &border, frame, a_ss),
            M::of(self, &border, frame, b_ss),
        ]
    }

    #[inline(always)]
    fn margin_on(&self, border: &Border, frame: &SaddleFrame, p_ss: Vector2<f64>) -> Margin {
        let (nearest_ss, dist, inside) = border.nearest(p_ss, self.heel_to_cop);
        Margin {
            inside,
            distance: signed(dist, inside),
            nearest_ss,
            nearest_ts: frame.to_task(nearest_ss),
        }
    }
}

/// −dist outside by flipping the sign bit: a select on `inside` (a combination of two
/// comparisons) would be a branch.
#[inline(always)]
fn signed(dist: f64, inside: bool) -> f64 {
    let outside_sign = u64::from(!inside) << 63;
    f64::from_bits(dist.to_bits() ^ outside_sign)
}

/// The form a margin is worked out in: a full [`Margin`], or only its signed distance
/// (`f64`, m, [`Margin::distance`] bit for bit) for callers that read no nearest point.
pub(crate) trait MarginForm: Copy {
    /// The margin of the SS point `p_ss` (m) to `bos`, whose border is `border`.
    fn of(bos: &BaseOfSupport, border: &Border, frame: &SaddleFrame, p_ss: Vector2<f64>) -> Self;
}

impl MarginForm for Margin {
    #[inline(always)]
    fn of(bos: &BaseOfSupport, border: &Border, frame: &SaddleFrame, p_ss: Vector2<f64>) -> Self {
        bos.margin_on(border, frame, p_ss)
    }
}

impl MarginForm for f64 {
    #[inline(always)]
    fn of(bos: &BaseOfSupport, border: &Border, _: &SaddleFrame, p_ss: Vector2<f64>) -> Self {
        let (dist, inside) = border.distance(p_ss, bos.heel_to_cop);
        signed(dist, inside)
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

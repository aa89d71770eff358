//! Potential energy and gravitational force of the bipedal saddle, Tiseo 2018 eq. 2–4.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use crate::frame::SaddleFrame;
use crate::math;

/// A side of the body / of the saddle line.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// Left: y_SS ≥ 0 (eq. 2 and eq. 9 put y_SS = 0 on the left).
    Left,
    /// Right: y_SS < 0.
    Right,
}

impl Side {
    /// The side of the saddle line a point with SS ordinate `y_ss` (m) is on: left for
    /// y_SS ≥ 0, right otherwise (eq. 2).
    #[must_use]
    #[inline]
    pub fn of_y_ss(y_ss: f64) -> Self {
        if y_ss >= 0.0 { Self::Left } else { Self::Right }
    }

    /// The other side.
    #[must_use]
    pub const fn other(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }

    /// "left" or "right".
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Left => "left",
            Self::Right => "right",
        }
    }
}

/// h_CoM,i of eq. 3 (or its absence): height of the CoM on leg i's hemisphere.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum LegHeight {
    /// The CoM is within reach: h_CoM,i = sqrt(h_i² − |c_xy − p_i|²) > 0 (m).
    Within(f64),
    /// |c_xy − p_i| ≥ h_i: the radicand of eq. 3 is not positive. `overshoot` =
    /// |c_xy − p_i| − h_i ≥ 0 (m).
    OutOfReach {
        /// How far (m) the CoM's ground projection lies beyond the leg's reach.
        overshoot: f64,
    },
}

/// h_CoM,i = sqrt(h_i² − |c_xy − p_i|²), Tiseo 2018 eq. 3 (and A.1). `cop` and `com_xy`
/// in m (ground plane), `leg_length` h_i in m.
#[must_use]
#[inline]
pub fn leg_height(cop: Vector2<f64>, leg_length: f64, com_xy: Vector2<f64>) -> LegHeight {
    let r = com_xy - cop;
    let rho2 = r.x * r.x + r.y * r.y;
    let radicand = leg_length * leg_length - rho2;
    if radicand > 0.0 && radicand.is_finite() {
        LegHeight::Within(math::sqrt(radicand))
    } else {
        let overshoot = math::sqrt(rho2) - leg_length;
        LegHeight::OutOfReach {
            overshoot: if overshoot > 0.0 { overshoot } else { 0.0 },
        }
    }
}

/// Potential energy and force on the supporting side (eq. 2–4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Potential {
    /// The supporting side: the side of the saddle line the CoM is on (eq. 2).
    pub side: Side,
    /// h_CoM (m) on that side, eq. 3.
    pub h_com: f64,
    /// U = M g h_CoM (J), eq. 2.
    pub energy: f64,
    /// Horizontal gravitational force F = −∇U = M g (c_xy − p_i)/h_CoM,i (N, TS), eq. 4.
    pub force: Vector2<f64>,
}

/// The potential of eq. 2–4, or why there is none.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum PotentialStatus {
    /// The supporting leg reaches the CoM.
    Supported(Potential),
    /// The CoM is out of reach of the supporting leg (negative radicand in eq. 3).
    OutOfReach {
        /// The supporting side (the CoM's side of the saddle line).
        side: Side,
        /// |c_xy − p_i| − h_i ≥ 0 (m).
        overshoot: f64,
    },
}

impl PotentialStatus {
    /// The potential if the CoM is supported.
    #[must_use]
    pub const fn supported(&self) -> Option<&Potential> {
        match self {
            Self::Supported(p) => Some(p),
            Self::OutOfReach { .. } => None,
        }
    }
}

/// The two legs of a posture: CoPs (m, ground plane) and pendulum lengths (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Legs {
    /// Left extrapolated CoP p_L (m).
    pub left: Vector2<f64>,
    /// Right extrapolated CoP p_R (m).
    pub right: Vector2<f64>,
    /// Left pendulum length h_L (m).
    pub h_left: f64,
    /// Right pendulum length h_R (m).
    pub h_right: f64,
}

impl Legs {
    /// CoP and pendulum length of one side.
    #[must_use]
    #[inline]
    pub const fn of(&self, side: Side) -> (Vector2<f64>, f64) {
        match side {
            Side::Left => (self.left, self.h_left),
            Side::Right => (self.right, self.h_right),
        }
    }
}

/// U, h_CoM and F on the side of the saddle line the CoM is on, Tiseo 2018 eq. 2–4.
/// `com_xy` in m (TS ground plane), `mass` in kg, `gravity` in m/s². The inputs are
/// taken as validated (see [`crate::SaddleSpace::evaluate`], which checks them).
#[must_use]
#[inline]
pub fn potential(
    frame: &SaddleFrame,
    legs: &Legs,
    com_xy: Vector2<f64>,
    mass: f64,
    gravity: f64,
) -> PotentialStatus {
    let side = Side::of_y_ss(frame.to_saddle(com_xy).y);
    let (cop, h) = legs.of(side);
    potential_on(side, cop, h, com_xy, mass * gravity)
}

/// [`potential_on`] for a stream: the usual case (the leg reaches the CoM, finite F and
/// U) is worked out without a branch and vouched for by one test; anything else takes
/// [`potential_on`] itself on a cold path — so the result is always exactly its result.
/// (Branches here cost `SaddleSpace::evaluate` ~14 ns per sample on the Zen 1 we measure,
/// even when predicted: they split the per-sample block and its registers.)
#[inline(always)]
pub(crate) fn potential_streamed(
    side: Side,
    cop: Vector2<f64>,
    h: f64,
    com_xy: Vector2<f64>,
    mg: f64,
) -> PotentialStatus {
    let r = com_xy - cop;
    let radicand = h * h - (r.x * r.x + r.y * r.y);
    // NaN for a radicand ≤ 0, and then the test fails.
    let h_com = math::sqrt(radicand);
    let force = r * (mg / h_com);
    let energy = mg * h_com;
    // A sum is finite only if every term is (it may overflow for finite terms: then the
    // cold path decides, exactly).
    let finite = (radicand + energy + (force.x + force.y)).is_finite();
    if finite & (radicand > 0.0) {
        PotentialStatus::Supported(Potential {
            side,
            h_com,
            energy,
            force,
        })
    } else {
        potential_cold(side, cop, h, com_xy, mg)
    }
}

/// [`potential_on`], out of line.
#[cold]
#[inline(never)]
fn potential_cold(
    side: Side,
    cop: Vector2<f64>,
    h: f64,
    com_xy: Vector2<f64>,
    mg: f64,
) -> PotentialStatus {
    potential_on(side, cop, h, com_xy, mg)
}

/// [`potential`] once the side is known: its CoP `cop` (m), leg length `h` (m), the CoM
/// `com_xy` (m) and M g (N). Eq. 2–4.
#[inline]
pub(crate) fn potential_on(
    side: Side,
    cop: Vector2<f64>,
    h: f64,
    com_xy: Vector2<f64>,
    mg: f64,
) -> PotentialStatus {
    match leg_height(cop, h, com_xy) {
        LegHeight::Within(h_com) => {
            let force = (com_xy - cop) * (mg / h_com);
            let energy = mg * h_com;
            if force.x.is_finite() && force.y.is_finite() && energy.is_finite() {
                PotentialStatus::Supported(Potential {
                    side,
                    h_com,
                    energy,
                    force,
                })
            } else {
                // h_CoM so small that F overflows: the CoM sits on the rim.
                PotentialStatus::OutOfReach {
                    side,
                    overshoot: 0.0,
                }
            }
        }
        LegHeight::OutOfReach { overshoot } => PotentialStatus::OutOfReach { side, overshoot },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.80665;

    fn fig1() -> (SaddleFrame, Legs) {
        // Fig. 1(b): 80 kg, h_L = h_R = 1 m, CoPs 0.2 m apart, side by side.
        let legs = Legs {
            left: Vector2::new(0.0, 0.1),
            right: Vector2::new(0.0, -0.1),
            h_left: 1.0,
            h_right: 1.0,
        };
        let f = SaddleFrame::new(legs.left, legs.right, 1.0, 1.0, 1e-3).unwrap();
        (f, legs)
    }

    #[test]
    fn fig1_posture_at_the_saddle_point_and_above_a_cop() {
        let (f, legs) = fig1();
        // At s0 = (0,0): h_CoM = sqrt(1 − 0.01) = 0.994987… ; U = 80·g·h = 780.59948… J.
        let p = potential(&f, &legs, Vector2::zeros(), 80.0, G);
        let p = p.supported().copied().unwrap();
        assert_eq!(p.side, Side::Left); // y_SS = 0 counts as left (eq. 2)
        assert!((p.h_com - 0.99_f64.sqrt()).abs() < 1e-12);
        assert!((p.energy - 780.599_484_008).abs() < 1e-8);
        // Above the left CoP, U is the maximum M g h = 784.532 J and F = 0.
        let p = potential(&f, &legs, Vector2::new(0.0, 0.1), 80.0, G);
        let p = p.supported().copied().unwrap();
        assert!((p.energy - 784.532).abs() < 1e-9);
        assert!(p.force.norm() < 1e-12);
    }

    #[test]
    fn force_is_minus_the_gradient_of_u() {
        // Second formulation: central finite differences of U on the supporting side.
        let (f, legs) = fig1();
        let c = Vector2::new(0.07, 0.04);
        let u = |c: Vector2<f64>| potential(&f, &legs, c, 80.0, G).supported().unwrap().energy;
        let h = 1e-6;
        let gx = (u(c + Vector2::new(h, 0.0)) - u(c - Vector2::new(h, 0.0))) / (2.0 * h);
        let gy = (u(c + Vector2::new(0.0, h)) - u(c - Vector2::new(0.0, h))) / (2.0 * h);
        let fc = potential(&f, &legs, c, 80.0, G).supported().unwrap().force;
        assert!((fc.x + gx).abs() < 1e-5 && (fc.y + gy).abs() < 1e-5);
    }

    #[test]
    fn force_points_to_the_saddle_line_between_the_feet_and_away_along_x_ss() {
        let (f, legs) = fig1();
        // Left half, between the feet: F_y < 0 (towards s0); x_SS > 0: F_x > 0 (away).
        let fl = potential(&f, &legs, Vector2::new(0.05, 0.03), 80.0, G)
            .supported()
            .unwrap()
            .force;
        assert!(fl.y < 0.0 && fl.x > 0.0);
        // Right half: F_y > 0 (towards s0); x_SS < 0: F_x < 0.
        let fr = potential(&f, &legs, Vector2::new(-0.05, -0.03), 80.0, G)
            .supported()
            .unwrap()
            .force;
        assert!(fr.y > 0.0 && fr.x < 0.0);
        // Outside the feet (y > p_L,y) the force pushes outward: unstable along y_Saddle.
        let fo = potential(&f, &legs, Vector2::new(0.0, 0.15), 80.0, G)
            .supported()
            .unwrap()
            .force;
        assert!(fo.y > 0.0);
        // Magnitude by hand at (0, 0.03) on the left: |c − p_L| = 0.07,
        // h = sqrt(1 − 0.0049) = 0.997547…, F_y = −80·g·0.07/h = −55.05228… N.
        let f0 = potential(&f, &legs, Vector2::new(0.0, 0.03), 80.0, G)
            .supported()
            .unwrap()
            .force;
        assert!((f0.y + 55.052_283_727).abs() < 1e-8);
    }

    #[test]
    fn out_of_reach_is_reported() {
        let (f, legs) = fig1();
        let s = potential(&f, &legs, Vector2::new(1.5, 0.1), 80.0, G);
        match s {
            PotentialStatus::OutOfReach { side, overshoot } => {
                assert_eq!(side, Side::Left);
                assert!((overshoot - 0.5).abs() < 1e-12);
            }
            PotentialStatus::Supported(_) => panic!("expected out of reach"),
        }
        // Exactly on the rim (radicand 0) is out of reach too, never an infinite force.
        assert!(matches!(
            leg_height(Vector2::zeros(), 1.0, Vector2::new(1.0, 0.0)),
            LegHeight::OutOfReach { .. }
        ));
    }
}

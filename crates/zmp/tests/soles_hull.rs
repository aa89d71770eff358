//! `update_hull_of_soles` (each sole's hull from its shape, then two soles joined by
//! their bridges) against the general `update_hull` of the same points: the same
//! vertices, bit for bit, and the same errors, over random feet with markers (either
//! side, any heading and placement, front points anywhere including behind the heel
//! and next to each other down to coincidence), sole rectangles, one or two feet,
//! overlapping feet, and points with NaN or ∞.

use core::f64::consts::PI;

use nalgebra::Vector2;
use poise_zmp::{ConvexPolygon, Sole};
use proptest::prelude::*;

type Poly = ConvexPolygon<12>;

/// A hull's vertices as bits, or its error's message.
type Outcome = Result<Vec<[u64; 2]>, String>;

fn outcome(p: &Poly, r: Result<(), poise_zmp::ZmpError>) -> Outcome {
    r.map(|()| {
        p.vertices()
            .iter()
            .map(|v| [v.x.to_bits(), v.y.to_bits()])
            .collect()
    })
    .map_err(|e| e.to_string())
}

/// Both ways: (soles, general hull of all their points in order).
fn both(soles: &[Sole]) -> (Outcome, Outcome) {
    let mut fast = Poly::default();
    let got = fast.update_hull_of_soles(soles);
    let mut pts = Vec::new();
    for s in soles {
        let (p, n) = s.points();
        pts.extend_from_slice(&p[..n]);
    }
    let mut general = Poly::default();
    let want = general.update_hull(&pts);
    (outcome(&fast, got), outcome(&general, want))
}

/// Where a foot is and how it is built.
#[derive(Clone, Copy, Debug)]
struct Foot {
    at: (f64, f64),
    yaw: f64,
    left: bool,
    length: f64,
    width: f64,
    /// MT1 and MT5 as (fraction of the length, lateral offset as a fraction of the
    /// width); the lateral sign is medial for MT1, lateral for MT5.
    mt1: (f64, f64),
    mt5: (f64, f64),
    /// MT1 pulled towards the toe: 0 = not, else to within 10^-k m (k = 1..14) or onto it.
    near_toe: u8,
    /// The direction MT1 is moved off the toe (rad).
    near_dir: f64,
    rectangle: bool,
}

fn foot(spread: f64) -> impl Strategy<Value = Foot> {
    (
        (-spread..spread, -spread..spread),
        -PI..PI,
        any::<bool>(),
        (0.1..0.32f64, 0.04..0.13f64),
        ((-0.3..1.2f64, -0.6..0.9f64), (-0.3..1.2f64, -0.6..0.9f64)),
        (0u8..17, -PI..PI),
        prop::bool::weighted(0.2),
    )
        .prop_map(
            |(at, yaw, left, (length, width), (mt1, mt5), (near_toe, near_dir), rectangle)| Foot {
                at,
                yaw,
                left,
                length,
                width,
                mt1,
                mt5,
                near_toe,
                near_dir,
                rectangle,
            },
        )
}

impl Foot {
    /// The sole as the facade forms it: heel ± 0.3·width across the axis, MT1, MT5,
    /// toe on the axis; or the rectangle's corners counter-clockwise.
    fn sole(&self) -> Sole {
        let (c, s) = (self.yaw.cos(), self.yaw.sin());
        let axis = Vector2::new(c, s);
        let lat = Vector2::new(-s, c);
        let heel = Vector2::new(self.at.0, self.at.1);
        if self.rectangle {
            let back = heel;
            let front = heel + axis * self.length;
            let w = lat * (0.5 * self.width);
            return Sole::Quad([back - w, front - w, front + w, back + w]);
        }
        let toe = heel + axis * self.length;
        // Medial is to the right of a left foot.
        let medial = if self.left { -1.0 } else { 1.0 };
        let at = |(u, v): (f64, f64), sign: f64| {
            heel + axis * (u * self.length) + lat * (sign * v * self.width)
        };
        let mut mt1 = at(self.mt1, medial);
        let mt5 = at(self.mt5, -medial);
        if self.near_toe > 0 {
            mt1 = if self.near_toe == 16 {
                toe
            } else {
                let d = 10f64.powi(-i32::from(self.near_toe));
                toe + Vector2::new(self.near_dir.cos(), self.near_dir.sin()) * d
            };
        }
        let hw = lat * (0.3 * self.width);
        Sole::Fan {
            back_left: heel + hw,
            back_right: heel - hw,
            front: [mt1, mt5, toe],
        }
    }
}

/// Gait-like feet: front points ahead of the heel and within the foot's width.
fn walking_foot(spread: f64) -> impl Strategy<Value = Foot> {
    (
        foot(spread),
        (0.55..0.8f64, 0.2..0.6f64),
        (0.5..0.75f64, 0.2..0.6f64),
    )
        .prop_map(|(mut f, mt1, mt5)| {
            f.mt1 = mt1;
            f.mt5 = mt5;
            f
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6000))]

    #[test]
    fn one_foot_is_the_general_hull(f in foot(2.0)) {
        let (got, want) = both(&[f.sole()]);
        prop_assert_eq!(got, want);
    }

    #[test]
    fn two_feet_are_the_general_hull(a in foot(0.4), b in foot(0.4)) {
        let (got, want) = both(&[a.sole(), b.sole()]);
        prop_assert_eq!(got, want);
    }

    #[test]
    fn walking_feet_are_the_general_hull(a in walking_foot(0.3), b in walking_foot(0.3), far in 0.0..1e4f64) {
        // Also far from the origin (the tolerance scales with the extent, not the place).
        let shift = |s: Sole| match s {
            Sole::Fan { back_left, back_right, front } => Sole::Fan {
                back_left: back_left.add_scalar(far),
                back_right: back_right.add_scalar(far),
                front: front.map(|p| p.add_scalar(far)),
            },
            Sole::Quad(c) => Sole::Quad(c.map(|p| p.add_scalar(far))),
        };
        let (got, want) = both(&[shift(a.sole()), shift(b.sole())]);
        prop_assert_eq!(got, want);
        let (got, want) = both(&[shift(a.sole())]);
        prop_assert_eq!(got, want);
    }

    #[test]
    fn any_points_give_the_general_hull(
        pts in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 9),
        bad in 0usize..12, which in 0u8..4, quad in any::<bool>(), two in any::<bool>(),
    ) {
        let mut p: Vec<Vector2<f64>> = pts.iter().map(|&(x, y)| Vector2::new(x, y)).collect();
        if let Some(v) = p.get_mut(bad) {
            v.x = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1e300][usize::from(which)];
        }
        let a = if quad { Sole::Quad([p[0], p[1], p[2], p[3]]) } else {
            Sole::Fan { back_left: p[0], back_right: p[1], front: [p[2], p[3], p[4]] }
        };
        let b = Sole::Fan { back_left: p[5], back_right: p[6], front: [p[7], p[8], p[0]] };
        let soles = if two { vec![a, b] } else { vec![a] };
        let (got, want) = both(&soles);
        prop_assert_eq!(got, want);
    }
}

#[test]
fn no_soles_three_and_four() {
    let f = |x: f64| {
        Sole::Quad([
            Vector2::new(x, 0.0),
            Vector2::new(x + 0.2, 0.0),
            Vector2::new(x + 0.2, 0.1),
            Vector2::new(x, 0.1),
        ])
    };
    for soles in [vec![], vec![f(0.0), f(0.5), f(1.0)]] {
        let (got, want) = both(&soles);
        assert_eq!(got, want);
    }
    let mut p = Poly::default();
    assert!(
        p.update_hull_of_soles(&[f(0.0), f(0.5), f(1.0), f(2.0)])
            .is_err()
    );
    assert!(p.vertices().is_empty());
}

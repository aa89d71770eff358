//! `update_hull_ccw` (an outline given counter-clockwise, no sort) against the general
//! `update_hull`: the same vertices, bit for bit, and the same errors, on convex outlines
//! of every size, scale, offset and thinness, started anywhere, reversed, with a point
//! pushed inside or onto an edge, and on arbitrary point lists.

use core::f64::consts::TAU;

use nalgebra::Vector2;
use poise_zmp::ConvexPolygon;
use proptest::prelude::*;

type Poly = ConvexPolygon<12>;

/// A hull's vertices as bits, or its error's message.
type Outcome = Result<Vec<[u64; 2]>, String>;

/// Both ways; the results must be identical (vertices to the bit, the same error).
fn both(pts: &[Vector2<f64>]) -> (Outcome, Outcome) {
    let run = |ccw: bool| {
        let mut p = Poly::default();
        let r = if ccw {
            p.update_hull_ccw(pts)
        } else {
            p.update_hull(pts)
        };
        r.map(|()| {
            p.vertices()
                .iter()
                .map(|v| [v.x.to_bits(), v.y.to_bits()])
                .collect()
        })
        .map_err(|e| e.to_string())
    };
    (run(true), run(false))
}

/// A convex polygon: `n` points on an ellipse (semi-axes `a`, `a·thin`), rotated by
/// `turn`, at `centre`, at increasing angles (counter-clockwise), from angle offsets.
fn ellipse(
    n: usize,
    gaps: &[f64],
    a: f64,
    thin: f64,
    turn: f64,
    centre: Vector2<f64>,
) -> Vec<Vector2<f64>> {
    let total: f64 = gaps.iter().take(n).sum();
    let (s, c) = turn.sin_cos();
    let mut angle = 0.0;
    (0..n)
        .map(|i| {
            angle += gaps[i] / total * TAU;
            let (x, y) = (a * angle.cos(), a * thin * angle.sin());
            centre + Vector2::new(c * x - s * y, s * x + c * y)
        })
        .collect()
}

fn outline() -> impl Strategy<Value = Vec<Vector2<f64>>> {
    (
        3usize..=12,
        proptest::collection::vec(0.05..1.0f64, 12),
        prop_oneof![Just(1e-6), Just(1.0), Just(1e3), 1e-3..10.0f64],
        prop_oneof![Just(1e-9), Just(1e-6), 1e-4..1.0f64],
        0.0..TAU,
        prop_oneof![Just(0.0), -1e4..1e4f64],
        -10.0..10.0f64,
    )
        .prop_map(|(n, gaps, a, thin, turn, cx, cy)| {
            ellipse(n, &gaps, a, thin, turn, Vector2::new(cx, cy))
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]

    #[test]
    fn convex_outline_started_anywhere(pts in outline(), start in 0usize..12) {
        let k = start % pts.len();
        let rotated: Vec<_> = pts[k..].iter().chain(&pts[..k]).copied().collect();
        let (fast, general) = both(&rotated);
        prop_assert_eq!(fast, general);
    }

    #[test]
    fn reversed_outline(pts in outline()) {
        let reversed: Vec<_> = pts.iter().rev().copied().collect();
        let (fast, general) = both(&reversed);
        prop_assert_eq!(fast, general);
    }

    #[test]
    fn outline_with_a_point_inside_or_on_an_edge(pts in outline(), at in 0usize..12, t in prop_oneof![Just(0.5), 0.0..1.0f64], inward in prop_oneof![Just(0.0), Just(1e-13), 0.0..0.5f64]) {
        // A point between neighbours i and i+1, moved towards the centroid (0: on the edge).
        let n = pts.len();
        let i = at % n;
        let (a, b) = (pts[i], pts[(i + 1) % n]);
        let centroid = pts.iter().sum::<Vector2<f64>>() / n as f64;
        let on_edge = a + (b - a) * t;
        let p = on_edge + (centroid - on_edge) * inward;
        let mut with = pts.clone();
        with.insert(i + 1, p);
        with.truncate(12);
        let (fast, general) = both(&with);
        prop_assert_eq!(fast, general);
    }

    #[test]
    fn any_points(pts in proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 0..13)) {
        let pts: Vec<_> = pts.into_iter().map(|(x, y)| Vector2::new(x, y)).collect();
        let (fast, general) = both(&pts);
        prop_assert_eq!(fast, general);
    }
}

#[test]
fn rectangle_by_hand() {
    // A 0.25 × 0.1 m sole, corners counter-clockwise from the back right: the hull starts
    // at the lowest x, then lowest y — the back right corner (0, -0.05).
    let r = [
        Vector2::new(0.0, -0.05),
        Vector2::new(0.25, -0.05),
        Vector2::new(0.25, 0.05),
        Vector2::new(0.0, 0.05),
    ];
    let mut p = Poly::default();
    p.update_hull_ccw(&r).unwrap();
    assert_eq!(p.vertices(), &r);
    // Started from the front left, the same hull.
    let from_front = [r[2], r[3], r[0], r[1]];
    p.update_hull_ccw(&from_front).unwrap();
    assert_eq!(p.vertices(), &r);
    // Non-finite and degenerate outlines give the general hull's errors.
    let nan = [r[0], r[1], Vector2::new(f64::NAN, 0.0), r[3]];
    assert!(p.update_hull_ccw(&nan).is_err());
    assert!(p.vertices().is_empty());
    let flat = [r[0], r[1], Vector2::new(0.5, -0.05)];
    assert!(p.update_hull_ccw(&flat).is_err());
}

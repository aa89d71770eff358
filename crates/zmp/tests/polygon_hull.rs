//! The convex hull and the signed distance against second formulations: the monotone
//! chain (≤ 16 points) against gift wrapping (forced by padding the input past 16
//! points with copies of one point) and against a brute-force hull (every ordered pair
//! with all other points to its left is an edge); the signed distance (cached edges)
//! against ray casting (sign) and plain point-to-segment distances (magnitude), one
//! point at a time and several in one pass.

use nalgebra::Vector2;
use poise_zmp::{ConvexPolygon, ZmpError};
use proptest::prelude::*;

fn points_strategy(max: usize) -> impl Strategy<Value = Vec<Vector2<f64>>> {
    proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 3..max)
        .prop_map(|v| v.into_iter().map(|(x, y)| Vector2::new(x, y)).collect())
}

fn cross(a: &Vector2<f64>, b: &Vector2<f64>, c: &Vector2<f64>) -> f64 {
    (b - a).perp(&(c - a))
}

/// Hull vertices by brute force: `p_i` is a vertex when some edge `i → j` has every
/// other point strictly to its left (random points: no three collinear).
fn brute_force_vertices(pts: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
    let mut out = Vec::new();
    for (i, a) in pts.iter().enumerate() {
        let is_vertex = pts.iter().enumerate().any(|(j, b)| {
            j != i
                && a != b
                && pts
                    .iter()
                    .enumerate()
                    .all(|(k, c)| k == i || k == j || cross(a, b, c) > 0.0)
        });
        if is_vertex && !out.contains(a) {
            out.push(*a);
        }
    }
    out
}

/// Crossing-number point-in-polygon test (Shimrat 1962), independent of orientation.
fn inside_by_ray_casting(v: &[Vector2<f64>], p: &Vector2<f64>) -> bool {
    let mut inside = false;
    for k in 0..v.len() {
        let (a, b) = (v[k], v[(k + 1) % v.len()]);
        if (a.y > p.y) != (b.y > p.y) {
            let x = a.x + (p.y - a.y) / (b.y - a.y) * (b.x - a.x);
            if p.x < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// Distance from `p` to segment `a b`: to an end when the foot of the perpendicular
/// falls outside, else |cross| / length.
fn segment_distance(a: &Vector2<f64>, b: &Vector2<f64>, p: &Vector2<f64>) -> f64 {
    let e = b - a;
    if (p - a).dot(&e) <= 0.0 {
        (p - a).norm()
    } else if (p - b).dot(&e) >= 0.0 {
        (p - b).norm()
    } else {
        cross(a, b, p).abs() / e.norm()
    }
}

fn brute_force_signed_distance(v: &[Vector2<f64>], p: &Vector2<f64>) -> f64 {
    let d = (0..v.len())
        .map(|k| segment_distance(&v[k], &v[(k + 1) % v.len()], p))
        .fold(f64::INFINITY, f64::min);
    if inside_by_ray_casting(v, p) { d } else { -d }
}

proptest! {
    #[test]
    fn monotone_chain_matches_gift_wrapping(pts in points_strategy(17)) {
        let chain = ConvexPolygon::<16>::hull(&pts);
        let mut padded = pts.clone();
        padded.resize(17, pts[0]);
        let wrapped = ConvexPolygon::<16>::hull(&padded);
        prop_assert_eq!(chain, wrapped);
    }

    #[test]
    fn hull_matches_brute_force(pts in points_strategy(17)) {
        let poly = ConvexPolygon::<16>::hull(&pts).unwrap();
        let v = poly.vertices();
        let mut brute = brute_force_vertices(&pts);
        prop_assert_eq!(v.len(), brute.len());
        for p in v {
            let at = brute.iter().position(|q| q == p);
            prop_assert!(at.is_some(), "vertex {:?} not in the brute-force hull", p);
            brute.swap_remove(at.unwrap());
        }
        // Starts at the lowest-x point and turns left at every vertex.
        prop_assert!(pts.iter().all(|p| (p.x, p.y) >= (v[0].x, v[0].y)));
        for k in 0..v.len() {
            prop_assert!(cross(&v[k], &v[(k + 1) % v.len()], &v[(k + 2) % v.len()]) > 0.0);
        }
    }

    #[test]
    fn signed_distance_matches_brute_force(pts in points_strategy(12), px in -2.0..2.0f64, py in -2.0..2.0f64) {
        let poly = ConvexPolygon::<16>::hull(&pts).unwrap();
        let p = Vector2::new(px, py);
        let d = poly.signed_distance(&p);
        let b = brute_force_signed_distance(poly.vertices(), &p);
        prop_assert!((d - b).abs() < 1e-12, "{d} vs {b}");
        prop_assert_eq!(poly.contains(&p), b >= 0.0 || b.abs() < 1e-12);
    }

    #[test]
    fn several_distances_in_one_pass_match_brute_force(
        pts in points_strategy(12),
        q in proptest::collection::vec((-2.0..2.0f64, -2.0..2.0f64), 3),
    ) {
        let poly = ConvexPolygon::<16>::hull(&pts).unwrap();
        // Two real points and an absent one (NaN), as the facade asks them.
        let qs = [
            Vector2::new(q[0].0, q[0].1),
            Vector2::new(q[1].0, q[1].1),
            Vector2::new(f64::NAN, q[2].1),
        ];
        let d = poly.signed_distances(&qs);
        for (k, p) in qs.iter().take(2).enumerate() {
            let b = brute_force_signed_distance(poly.vertices(), p);
            prop_assert!((d[k] - b).abs() < 1e-12, "{} vs {b}", d[k]);
            prop_assert_eq!(d[k].to_bits(), poly.signed_distance(p).to_bits());
        }
        prop_assert!(d[2].is_nan());
        // No polygon: NaN for every point.
        let none = ConvexPolygon::<16>::default().signed_distances(&qs);
        prop_assert!(none.iter().all(|x| x.is_nan()));
    }

    #[test]
    fn update_in_place_equals_hull(a in points_strategy(12), b in points_strategy(12), px in -2.0..2.0f64) {
        let mut poly = ConvexPolygon::<16>::default();
        for pts in [&a, &b, &a] {
            poly.update_hull(pts).unwrap();
            let fresh = ConvexPolygon::<16>::hull(pts).unwrap();
            prop_assert_eq!(&poly, &fresh);
            let p = Vector2::new(px, 0.3);
            prop_assert_eq!(poly.signed_distance(&p).to_bits(), fresh.signed_distance(&p).to_bits());
        }
    }
}

#[test]
fn rectangle_with_collinear_and_duplicate_points_by_hand() {
    // Corners of [0, 2] × [0, 1], edge midpoints, a duplicate corner and the centre:
    // the hull is the four corners from (0, 0) counter-clockwise.
    let pts = [
        Vector2::new(1.0, 0.5),
        Vector2::new(2.0, 1.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
        Vector2::new(2.0, 0.5),
        Vector2::new(0.0, 0.0),
        Vector2::new(2.0, 0.0),
        Vector2::new(2.0, 1.0),
        Vector2::new(0.0, 0.5),
    ];
    let corners = [
        Vector2::new(0.0, 0.0),
        Vector2::new(2.0, 0.0),
        Vector2::new(2.0, 1.0),
        Vector2::new(0.0, 1.0),
    ];
    let poly = ConvexPolygon::<8>::hull(&pts).unwrap();
    assert_eq!(poly.vertices(), &corners);
    // Inside: 0.2 from the bottom edge is the nearest. Outside the corner (2, 1) by
    // (0.3, 0.4): −0.5 (3-4-5). Outside the right edge by 0.25: −0.25.
    assert!((poly.signed_distance(&Vector2::new(1.0, 0.2)) - 0.2).abs() < 1e-15);
    assert!((poly.signed_distance(&Vector2::new(2.3, 1.4)) + 0.5).abs() < 1e-15);
    assert!((poly.signed_distance(&Vector2::new(2.25, 0.5)) + 0.25).abs() < 1e-15);
}

#[test]
fn failed_update_leaves_no_polygon_and_nan_distances() {
    let mut poly = ConvexPolygon::<8>::default();
    assert!(poly.signed_distance(&Vector2::zeros()).is_nan());
    let square = [
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(1.0, 1.0),
        Vector2::new(0.0, 1.0),
    ];
    poly.update_hull(&square).unwrap();
    assert!((poly.signed_distance(&Vector2::new(0.5, 0.5)) - 0.5).abs() < 1e-15);
    let line = [Vector2::new(0.0, 0.0), Vector2::new(1.0, 1.0)];
    assert_eq!(poly.update_hull(&line), Err(ZmpError::DegenerateGeometry));
    assert!(poly.vertices().is_empty());
    assert!(poly.signed_distance(&Vector2::new(0.5, 0.5)).is_nan());
    let nan = [
        Vector2::new(f64::NAN, 0.0),
        Vector2::new(1.0, 1.0),
        Vector2::new(0.0, 1.0),
    ];
    assert!(matches!(
        poly.update_hull(&nan),
        Err(ZmpError::NonFinite { .. })
    ));
    assert!(poly.signed_distance(&Vector2::new(0.5, 0.5)).is_nan());
}

#[test]
fn serialised_as_its_vertices() {
    let tri = [
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 0.0),
        Vector2::new(0.0, 1.0),
    ];
    let poly = ConvexPolygon::<4>::hull(&tri).unwrap();
    let json = serde_json::to_string(&poly).unwrap();
    assert_eq!(json, r#"{"vertices":[[0.0,0.0],[1.0,0.0],[0.0,1.0]]}"#);
    let back: ConvexPolygon<4> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, poly);
    // The edges are rebuilt: same distances.
    let p = Vector2::new(0.25, 0.25);
    assert_eq!(back.signed_distance(&p), poly.signed_distance(&p));
    assert!((back.signed_distance(&p) - 0.25).abs() < 1e-15);
}

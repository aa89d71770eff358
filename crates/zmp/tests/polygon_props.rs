//! Support polygons: rigid-motion invariance, convexity, continuity of the signed
//! distance across the border; capture point by hand.

use nalgebra::{Isometry2, Vector2};
use poise_zmp::{
    ConvexPolygon, FootPose, Omega0, Side, SoleRectangle, ZmpError, capture_point, support_polygon,
};
use proptest::prelude::*;

fn feet_strategy() -> impl Strategy<Value = (FootPose, FootPose)> {
    (
        -1.0..1.0f64,
        -1.0..1.0f64,
        -3.2..3.2f64,
        0.1..0.4f64,
        -0.5..0.5f64,
        -0.3..0.3f64,
    )
        .prop_map(|(x, y, yaw, width, dx, dyaw)| {
            let l = FootPose::new(x, y, yaw, Side::Left);
            let off = Vector2::new(dx, -width);
            let r_pos = l.to_world(&off);
            (l, FootPose::new(r_pos.x, r_pos.y, yaw + dyaw, Side::Right))
        })
}

fn is_convex_ccw<const N: usize>(p: &ConvexPolygon<N>) -> bool {
    let v = p.vertices();
    let n = v.len();
    (0..n).all(|i| {
        let (a, b, c) = (v[i], v[(i + 1) % n], v[(i + 2) % n]);
        (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) > 0.0
    })
}

proptest! {
    #[test]
    fn hull_is_convex_and_contains_all_corners((l, r) in feet_strategy()) {
        let sole = SoleRectangle::default();
        let poly = support_polygon(&[l, r], &sole).unwrap();
        prop_assert!(is_convex_ccw(&poly));
        for c in l.corners(&sole).iter().chain(r.corners(&sole).iter()) {
            prop_assert!(poly.signed_distance(c) > -1e-9);
        }
    }

    #[test]
    fn rigid_motion_invariance((l, r) in feet_strategy(), px in -1.5..1.5f64, py in -1.5..1.5f64,
                               tx in -5.0..5.0f64, ty in -5.0..5.0f64, th in -3.2..3.2f64) {
        let sole = SoleRectangle::default();
        let iso = Isometry2::new(Vector2::new(tx, ty), th);
        let poly = support_polygon(&[l, r], &sole).unwrap();
        let move_foot = |f: FootPose| {
            let p = iso * nalgebra::Point2::from(f.position);
            FootPose::new(p.x, p.y, f.yaw + th, f.side)
        };
        let moved = support_polygon(&[move_foot(l), move_foot(r)], &sole).unwrap();
        let p = Vector2::new(px, py);
        let pm = (iso * nalgebra::Point2::from(p)).coords;
        prop_assert!((poly.signed_distance(&p) - moved.signed_distance(&pm)).abs() < 1e-9);
        prop_assert!((poly.area() - moved.area()).abs() < 1e-9);
        // Moving the polygon directly agrees with rebuilding it from moved feet.
        let direct = poly.transformed(&iso);
        prop_assert!((direct.signed_distance(&pm) - moved.signed_distance(&pm)).abs() < 1e-9);
    }

    #[test]
    fn signed_distance_is_continuous_across_the_border((l, r) in feet_strategy(), k in 0usize..8, s in 0.0..1.0f64) {
        let sole = SoleRectangle::default();
        let poly = support_polygon(&[l, r], &sole).unwrap();
        let v = poly.vertices();
        let (a, b) = (v[k % v.len()], v[(k + 1) % v.len()]);
        let on = a + (b - a) * s;
        let e = b - a;
        let n_out = Vector2::new(e.y, -e.x).normalize();
        let h = 1e-7;
        let inside = poly.signed_distance(&(on - n_out * h));
        let outside = poly.signed_distance(&(on + n_out * h));
        prop_assert!(poly.signed_distance(&on).abs() < 1e-9);
        prop_assert!(inside > -1e-9 && inside <= h + 1e-9);
        prop_assert!(outside < 1e-9 && outside >= -h - 1e-9);
        // 1-Lipschitz: distance changes no faster than the point moves.
        prop_assert!((inside - outside).abs() <= 2.0 * h + 1e-9);
    }

    #[test]
    fn hull_of_random_points_is_convex(pts in proptest::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 3..16)) {
        let pts: Vec<_> = pts.into_iter().map(|(x, y)| Vector2::new(x, y)).collect();
        match ConvexPolygon::<16>::hull(&pts) {
            Ok(poly) => {
                prop_assert!(is_convex_ccw(&poly));
                for p in &pts { prop_assert!(poly.signed_distance(p) > -1e-9); }
            }
            Err(e) => prop_assert_eq!(e, ZmpError::DegenerateGeometry),
        }
    }
}

#[test]
fn single_support_rectangle_by_hand() {
    // Left foot at (1, 2) rotated 90°: toe points +y. Sole toe 0.19, heel 0.06,
    // lateral (+y of foot = −x of world) 0.05, medial 0.05.
    let sole = SoleRectangle::default();
    let f = FootPose::new(1.0, 2.0, core::f64::consts::FRAC_PI_2, Side::Left);
    let poly = support_polygon(&[f], &sole).unwrap();
    assert!((poly.area() - 0.25 * 0.10).abs() < 1e-12);
    // Centre of the sole: foot-frame (0.065, 0) → world (1, 2.065); 0.05 m from the sides.
    assert!((poly.signed_distance(&Vector2::new(1.0, 2.065)) - 0.05).abs() < 1e-12);
    // 0.1 m beyond the toe (world y = 2.19 + 0.1).
    assert!((poly.signed_distance(&Vector2::new(1.0, 2.29)) + 0.1).abs() < 1e-12);
    // Corner region: 0.03 beyond the toe and 0.04 beyond the side → −0.05 (3-4-5).
    assert!((poly.signed_distance(&Vector2::new(1.09, 2.22)) + 0.05).abs() < 1e-12);
}

#[test]
fn double_support_by_hand() {
    // Feet side by side 0.2 m apart: hull is 0.25 × 0.30 rectangle.
    let sole = SoleRectangle::default();
    let feet = [
        FootPose::new(0.0, 0.1, 0.0, Side::Left),
        FootPose::new(0.0, -0.1, 0.0, Side::Right),
    ];
    let poly = support_polygon(&feet, &sole).unwrap();
    assert_eq!(poly.vertices().len(), 4);
    assert!((poly.area() - 0.25 * 0.30).abs() < 1e-12);
    // Midpoint (0, 0): heel edge at −0.06 is nearest.
    assert!((poly.signed_distance(&Vector2::new(0.0, 0.0)) - 0.06).abs() < 1e-12);
}

#[test]
fn bad_geometry_is_an_error_not_a_panic() {
    let sole = SoleRectangle::default();
    let nan = FootPose::new(f64::NAN, 0.0, 0.0, Side::Left);
    assert!(matches!(
        support_polygon(&[nan], &sole),
        Err(ZmpError::NonFinite { .. })
    ));
    assert_eq!(support_polygon(&[], &sole), Err(ZmpError::EmptyPlan));
    let flat = SoleRectangle {
        lateral: 0.0,
        medial: 0.0,
        ..sole
    };
    assert!(support_polygon(&[FootPose::new(0.0, 0.0, 0.0, Side::Left)], &flat).is_err());
    let line = [
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 1.0),
        Vector2::new(2.0, 2.0),
    ];
    assert_eq!(
        ConvexPolygon::<8>::hull(&line),
        Err(ZmpError::DegenerateGeometry)
    );
    let same = [Vector2::new(1.0, 1.0); 5];
    assert_eq!(
        ConvexPolygon::<8>::hull(&same),
        Err(ZmpError::DegenerateGeometry)
    );
    let many: Vec<_> = (0..12)
        .map(|i| {
            let a = i as f64 * core::f64::consts::TAU / 12.0;
            Vector2::new(a.cos(), a.sin())
        })
        .collect();
    assert_eq!(
        ConvexPolygon::<8>::hull(&many),
        Err(ZmpError::TooManyVertices { capacity: 8 })
    );
    let poly = support_polygon(&[FootPose::new(0.0, 0.0, 0.0, Side::Left)], &sole).unwrap();
    assert!(poly.signed_distance(&Vector2::new(f64::NAN, 0.0)).is_nan());
    assert!(
        poly.signed_distance(&Vector2::new(f64::INFINITY, 0.0))
            .is_nan()
    );
}

#[test]
fn capture_point_by_hand() {
    // z_c = 0.8, g = 9.8 → ω0 = √12.25 = 3.5 1/s. c = (0.1, −0.05), ċ = (0.7, 0.35):
    // ξ = (0.1 + 0.7/3.5, −0.05 + 0.35/3.5) = (0.3, 0.05).
    let w = Omega0::new(0.8, 9.8).unwrap();
    assert!((w.get() - 3.5).abs() < 1e-12);
    let xi = capture_point(&Vector2::new(0.1, -0.05), &Vector2::new(0.7, 0.35), w);
    assert!((xi - Vector2::new(0.3, 0.05)).norm() < 1e-12);
    assert!(Omega0::new(0.0, 9.8).is_err());
    assert!(Omega0::new(0.8, f64::NAN).is_err());
    // ξ̇ = ω0 (ξ − p): p = (0.2, 0.05) → (0.35, 0).
    let v = poise_zmp::capture_point_velocity(&xi, &Vector2::new(0.2, 0.05), w);
    assert!((v - Vector2::new(0.35, 0.0)).norm() < 1e-12);
}

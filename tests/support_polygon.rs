//! The support polygon of feet without markers: the rectangle's four corners give the
//! same hull, vertex for vertex, as the corners with the CoP (which lies inside, or on
//! the front edge when `cop_to_toe` = 0), whatever the contacts and the foot geometry,
//! next to a foot with markers or not. Feet with markers: the same vertices, bit for bit,
//! as the general hull of their points heel to toe (one foot goes through the
//! counter-clockwise short cut).
#![allow(missing_docs)]

use nalgebra::{Vector2, Vector3};
use poise::zmp::ConvexPolygon;
use poise::{Contact, FootSample, Sample, Subject, SupportPolygon, support_polygon};
use proptest::prelude::*;

/// The five points of the rule before the change: corners and CoP (foot axis +x).
fn rectangle_with_cop(cop: Vector2<f64>, subject: &Subject) -> [Vector2<f64>; 5] {
    let w = 0.5 * subject.foot_width;
    let (back, front) = (cop.x - subject.heel_to_cop, cop.x + subject.cop_to_toe);
    [
        Vector2::new(back, cop.y + w),
        Vector2::new(back, cop.y - w),
        Vector2::new(front, cop.y + w),
        Vector2::new(front, cop.y - w),
        cop,
    ]
}

fn contact(k: u8) -> Contact {
    [
        Contact::Unknown,
        Contact::Off,
        Contact::On,
        Contact::Heel,
        Contact::Toe,
    ][usize::from(k % 5)]
}

/// Heel, MT1, MT5 and toe of a foot at `at` pointing along `yaw`.
fn markers(f: &mut FootSample, at: Vector2<f64>, yaw: f64) {
    let (c, s) = (yaw.cos(), yaw.sin());
    let p = |x: f64, y: f64| {
        Some(Vector3::new(
            at.x + c * x - s * y,
            at.y + s * x + c * y,
            0.0,
        ))
    };
    f.heel = p(-0.05, 0.0);
    f.mt1 = p(0.12, -0.03);
    f.mt5 = p(0.11, 0.035);
    f.toe = p(0.17, 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn corners_give_the_hull_of_corners_and_cop(
        l in (-1.0..1.0f64, -0.5..0.5f64), r in (-1.0..1.0f64, -0.5..0.5f64),
        cl in 0u8..5, cr in 0u8..5,
        heel_to_cop in 0.01..0.3f64, toe in 0.0..0.3f64, zero_toe in any::<bool>(),
        width in 0.02..0.2f64, right_markers in any::<bool>(), yaw in -3.0..3.0f64,
    ) {
        let subject = Subject {
            heel_to_cop,
            cop_to_toe: if zero_toe { 0.0 } else { toe },
            foot_width: width,
            ..Subject::default()
        };
        prop_assume!(subject.validate().is_ok());
        let (lc, rc) = (Vector2::new(l.0, l.1), Vector2::new(r.0, r.1));
        let mut right = FootSample::from_cop(Vector3::new(rc.x, rc.y, 0.0), contact(cr));
        if right_markers {
            markers(&mut right, rc, yaw);
        }
        let feet = [FootSample::from_cop(Vector3::new(lc.x, lc.y, 0.0), contact(cl)), right];
        let s = Sample::new(0.0, Vector3::new(0.0, 0.0, 0.9), None, feet);
        let mut got = SupportPolygon::default();
        support_polygon(&mut got, &s, &subject);

        // The reference: the points the rule gave before, hulled directly.
        let any_known = feet.iter().any(|f| f.contact.loaded().is_some());
        let mut pts = Vec::new();
        if feet[0].contact.loaded().unwrap_or(!any_known) {
            pts.extend(rectangle_with_cop(lc, &subject));
        }
        if feet[1].contact.loaded().unwrap_or(!any_known) {
            if right_markers {
                // The marker foot's points are unchanged: take them from a polygon of
                // that foot alone (the left foot lifted).
                let mut alone = feet;
                alone[0].contact = Contact::Off;
                alone[1].contact = Contact::On;
                let mut one = SupportPolygon::default();
                support_polygon(&mut one, &Sample::new(0.0, s.com, None, alone), &subject);
                pts.extend(one.vertices());
            } else {
                pts.extend(rectangle_with_cop(rc, &subject));
            }
        }
        let want = ConvexPolygon::<12>::hull(&pts).map(|p| p.vertices().to_vec()).unwrap_or_default();
        prop_assert_eq!(got.vertices(), &want[..]);
    }
}

/// A foot's ground points as the facade forms them (heel ± 0.3·width across the axis,
/// MT1, MT5, toe), in the same expressions.
fn marker_points(f: &FootSample, subject: &Subject) -> [Vector2<f64>; 5] {
    let (h, t) = (
        f.heel.unwrap_or_default().xy(),
        f.toe.unwrap_or_default().xy(),
    );
    let d = t - h;
    let len = d.norm();
    let axis = if len > 1e-3 { d / len } else { Vector2::x() };
    let lateral = Vector2::new(-axis.y, axis.x);
    let hw = 0.6 * (0.5 * subject.foot_width);
    [
        h + lateral * hw,
        h - lateral * hw,
        f.mt1.unwrap_or_default().xy(),
        f.mt5.unwrap_or_default().xy(),
        t,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(4000))]
    #[test]
    fn marker_feet_give_the_general_hull(
        l in (-1.0..1.0f64, -0.5..0.5f64), r in (-1.0..1.0f64, -0.5..0.5f64),
        cl in 0u8..5, cr in 0u8..5, yaw in (-3.0..3.0f64, -3.0..3.0f64),
        toe in (-0.02..0.06f64, -0.03..0.03f64), swap in any::<bool>(), width in 0.02..0.2f64,
    ) {
        let subject = Subject { foot_width: width, ..Subject::default() };
        prop_assume!(subject.validate().is_ok());
        let mut feet = [
            FootSample::from_cop(Vector3::new(l.0, l.1, 0.0), contact(cl)),
            FootSample::from_cop(Vector3::new(r.0, r.1, 0.0), contact(cr)),
        ];
        markers(&mut feet[0], Vector2::new(l.0, l.1), yaw.0);
        markers(&mut feet[1], Vector2::new(r.0, r.1), yaw.1);
        for f in &mut feet {
            // The toe marker from ahead of the MT heads to behind them, off the axis;
            // MT1 and MT5 on the wrong sides now and then.
            let (h, t) = (f.heel.unwrap_or_default(), f.toe.unwrap_or_default());
            let axis = (t - h) / (t - h).norm();
            f.toe = Some(t + axis * (toe.0 - 0.06) + Vector3::new(-axis.y, axis.x, 0.0) * toe.1);
            if swap {
                core::mem::swap(&mut f.mt1, &mut f.mt5);
            }
        }
        let s = Sample::new(0.0, Vector3::new(0.0, 0.0, 0.9), None, feet);
        let mut got = SupportPolygon::default();
        support_polygon(&mut got, &s, &subject);
        let any_known = feet.iter().any(|f| f.contact.loaded().is_some());
        let mut pts = Vec::new();
        for f in &feet {
            if f.contact.loaded().unwrap_or(!any_known) {
                pts.extend(marker_points(f, &subject));
            }
        }
        let mut want = SupportPolygon::default();
        let _ = want.update_hull(&pts);
        let bits = |p: &SupportPolygon| -> Vec<[u64; 2]> {
            p.vertices().iter().map(|v| [v.x.to_bits(), v.y.to_bits()]).collect()
        };
        prop_assert!(pts.is_empty() || got.vertices().len() >= 3);
        prop_assert_eq!(bits(&got), bits(&want));
        let q = [Vector2::new(l.0, l.1), Vector2::new(r.0 + 0.05, r.1), Vector2::new(0.3, -0.2)];
        let d = |p: &SupportPolygon| p.signed_distances(&q).map(f64::to_bits);
        prop_assert_eq!(d(&got), d(&want));
    }
}

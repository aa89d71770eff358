//! The assessor on postures worked out by hand.
#![allow(missing_docs)]

use nalgebra::Vector3;
use poise::{
    Assessor, AssessorSettings, Contact, FootSample, Reason, Sample, Subject, SupportPhase,
    VerdictClass,
};

fn assessor() -> Assessor {
    Assessor::new(
        AssessorSettings::default(),
        Subject::from_height(70.0, 1.75),
    )
    .unwrap()
}

#[test]
fn standing_still_is_stable_with_the_saddle_numbers() {
    // Feet 0.2 m apart on y, CoM above the midpoint at rest: s0 = 0, λ = 0, D = 0.2,
    // XCoM = CoM; BoS border on x at d_h = 0.10 m and the arcs of radius 0.1 m on y, so
    // the margin is 0.10 m (nearest border: the arcs at |y| = 0.1 and x = ±0.1 alike).
    let mut a = assessor();
    let feet = [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(0.0, -0.1, 0.0), Contact::On),
    ];
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::zeros()),
        feet,
    ));
    assert_eq!(
        (v.class, v.reason, v.phase),
        (
            VerdictClass::Stable,
            Reason::XcomInside,
            SupportPhase::Double
        )
    );
    assert!(v.saddle_point[0].abs() < 1e-12 && v.saddle_point[1].abs() < 1e-12);
    assert!((v.cop_distance - 0.2).abs() < 1e-12 && v.saddle_heading.abs() < 1e-12);
    assert!((v.xcom_margin - 0.10).abs() < 1e-9, "{}", v.xcom_margin);
    // U = M g h_CoM with h_CoM = sqrt(h² − 0.1²), h = 0.57·1.75 = 0.9975 m.
    let h = (0.9975f64 * 0.9975 - 0.01).sqrt();
    assert!((v.potential_energy - 70.0 * 9.80665 * h).abs() < 1e-6);
    // Hof 2007 ML MoS: left 0.1 − 0 = 0.1 m, right −(−0.1 − 0) = 0.1 m.
    assert!((v.mos_ml[0] - 0.1).abs() < 1e-12 && (v.mos_ml[1] - 0.1).abs() < 1e-12);
}

#[test]
fn single_support_step_under_way_by_hand() {
    // Left stance at (0, 0.1), right foot swinging at (−0.3, −0.1); CoM at (0.1, 0.0)
    // moving forward at 1.2 m/s. Eq. 7 with d_SW = 0.10 m (default): Δ = CoM − stance =
    // (0.1, −0.1), x_swing = 0 + 0.10·0.1/0.1 = 0.10; landing y = 0.1 − 0.10 = 0.0.
    let mut a = assessor();
    let feet = [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(-0.3, -0.1, 0.0), Contact::Off),
    ];
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.1, 0.0, 0.95),
        Some(Vector3::new(1.2, 0.0, 0.0)),
        feet,
    ));
    assert_eq!(v.phase, SupportPhase::LeftSingle);
    assert!((v.swing_landing[0] - 0.10).abs() < 1e-12 && v.swing_landing[1].abs() < 1e-12);
    // ω0 = sqrt(g/0.9975) = 3.1355 1/s; XCoM x = 0.1 + 1.2/3.1355 = 0.4827 m: far ahead
    // of both the current BoS and the one the landing at x = 0.1 makes.
    assert!((v.xcom[0] - (0.1 + 1.2 / (9.80665f64 / 0.9975).sqrt())).abs() < 1e-9);
    assert_eq!(v.class, VerdictClass::StepRequired);
    assert!(v.landing_margin < 0.0 && v.step_length_required > 0.0);
}

#[test]
fn cart_table_zmp_by_hand() {
    // p = c − (z/g)·c̈: c = (0, 0, 0.9), c̈ = (0.98, −0.49, 0) → p = (−0.09, 0.045) m
    // with g = 9.80665 (0.9/9.80665 = 0.091776).
    let mut a = assessor();
    let feet = [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(0.0, -0.1, 0.0), Contact::On),
    ];
    let mut s = Sample::new(
        0.0,
        Vector3::new(0.0, 0.0, 0.9),
        Some(Vector3::zeros()),
        feet,
    );
    s.com_acceleration = Some(Vector3::new(0.98, -0.49, 0.0));
    let v = a.assess(&s);
    let k = 0.9 / 9.80665;
    assert!((v.zmp[0] + 0.98 * k).abs() < 1e-12 && (v.zmp[1] - 0.49 * k).abs() < 1e-12);
}

#[test]
fn a_measured_cop_outranks_the_cart_table_zmp_for_the_class() {
    // Standing still as above (XCoM margin 0.10 m), with c̈_x = −5 m/s²: the cart-table
    // ZMP is at x = 0 + (0.95/9.80665)·5 = 0.484 m, far beyond the toes (feet at x = 0).
    let mut a = assessor();
    let feet = [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(0.0, -0.1, 0.0), Contact::On),
    ];
    let mut s = Sample::new(
        0.0,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::zeros()),
        feet,
    );
    s.com_acceleration = Some(Vector3::new(-5.0, 0.0, 0.0));
    let v = a.assess(&s);
    assert!(
        (v.zmp[0] - 0.95 / 9.80665 * 5.0).abs() < 1e-12 && v.zmp_margin < 0.0,
        "{v:?}"
    );
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::Marginal, Reason::ZmpOutsidePolygon)
    );
    // The plates measure the CoP between the feet: inside the polygon, so the class
    // follows the measured CoP, while the ZMP is still reported.
    s.cop = Some(nalgebra::Vector2::new(0.0, 0.0));
    s.t = 0.01;
    let v = a.assess(&s);
    assert!(v.cop_margin > 0.0 && v.zmp_margin < 0.0, "{v:?}");
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::Stable, Reason::XcomInside)
    );
}

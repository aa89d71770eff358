//! The classes and reasons that walking rarely reaches, on postures worked out by hand:
//! marginal (`XcomNearBorder`), step-required with the step under way covering it
//! (`StepUnderWayCovers`), unrecoverable (`StepTooLong`, and with the FPE).
#![allow(missing_docs)]

use nalgebra::Vector3;
use poise::{
    Assessor, AssessorSettings, Contact, FootSample, Reason, Sample, Subject, SupportPhase,
    VerdictClass,
};

/// 70 kg, 1.75 m: leg length h = 0.57·1.75 = 0.9975 m, longest step 0.8·1.75 = 1.4 m.
fn assessor(use_fpe: bool) -> Assessor {
    let settings = AssessorSettings {
        use_fpe,
        ..AssessorSettings::default()
    };
    Assessor::new(settings, Subject::from_height(70.0, 1.75)).unwrap()
}

/// ω0 = sqrt(g/h), h = 0.9975 m: 3.13552 1/s.
fn omega0() -> f64 {
    (9.80665f64 / 0.9975).sqrt()
}

fn feet_side_by_side() -> [FootSample; 2] {
    [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(0.0, -0.1, 0.0), Contact::On),
    ]
}

#[test]
fn xcom_near_the_border_is_marginal() {
    // Feet at (0, ±0.1), at rest: the BoS border on x is at d_h = 0.10 m (as in
    // assess_by_hand.rs), so a CoM at x = 0.09 m has XCoM = CoM and both margins
    // 0.10 − 0.09 = 0.01 m, under the marginal threshold of 0.02 m. No plates and no
    // acceleration: no polygon margin to outrank it.
    let mut a = assessor(true);
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.09, 0.0, 0.95),
        Some(Vector3::zeros()),
        feet_side_by_side(),
    ));
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::Marginal, Reason::XcomNearBorder)
    );
    assert!((v.xcom_margin - 0.01).abs() < 1e-9, "{}", v.xcom_margin);
    assert!((v.com_margin - 0.01).abs() < 1e-9, "{}", v.com_margin);
    // At x = 0.07 m the margin is 0.03 m: stable.
    let v = a.assess(&Sample::new(
        0.01,
        Vector3::new(0.07, 0.0, 0.95),
        Some(Vector3::zeros()),
        feet_side_by_side(),
    ));
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::Stable, Reason::XcomInside)
    );
    assert!((v.xcom_margin - 0.03).abs() < 1e-9, "{}", v.xcom_margin);
}

#[test]
fn the_step_under_way_covers_an_xcom_outside_the_bos() {
    // Left stance at p = (0, 0.1), right foot swinging at (−0.3, −0.1), CoM at rest at
    // (0.1, 0): XCoM = CoM.
    // Current BoS: saddle point (−0.15, 0), the feet's line along (0.3, 0.2)/0.3606; the
    // XCoM is 0.25·0.2/0.3606 = 0.139 m across that line, beyond d_h = 0.10: outside.
    // Eq. 7 with d_SW = 0.10 m: Δ = (0.1, −0.1), x_swing = 0 + 0.10·0.1/0.1 = 0.10,
    // landing y = 0.1 − 0.10 = 0: the landing CoP is the XCoM itself, inside the BoS it
    // makes with the stance foot. The requirement is then the capture step: onto the
    // XCoM, |(0.1, −0.1)| = 0.1414 m from the stance CoP.
    let mut a = assessor(true);
    let feet = [
        FootSample::from_cop(Vector3::new(0.0, 0.1, 0.0), Contact::On),
        FootSample::from_cop(Vector3::new(-0.3, -0.1, 0.0), Contact::Off),
    ];
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.1, 0.0, 0.95),
        Some(Vector3::zeros()),
        feet,
    ));
    assert_eq!(v.phase, SupportPhase::LeftSingle);
    assert!(v.xcom_margin < 0.0, "{}", v.xcom_margin);
    assert!((v.swing_landing[0] - 0.1).abs() < 1e-12 && v.swing_landing[1].abs() < 1e-12);
    assert!(v.landing_margin > 0.0, "{}", v.landing_margin);
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::StepRequired, Reason::StepUnderWayCovers)
    );
    assert!((v.step_target[0] - 0.1).abs() < 1e-12 && v.step_target[1].abs() < 1e-12);
    assert!((v.step_length_required - 0.02f64.sqrt()).abs() < 1e-12);
}

#[test]
fn a_step_longer_than_the_longest_is_unrecoverable() {
    // Double support at (0, ±0.1), CoM over the midpoint moving forward at 6 m/s: XCoM
    // x = 6/ω0 = 1.9136 m. Capture point only (no FPE): the nearer foot (a tie: the
    // left) steps onto the XCoM, sqrt(1.9136² + 0.1²) = 1.9162 m > 1.4 m.
    let mut a = assessor(false);
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::new(6.0, 0.0, 0.0)),
        feet_side_by_side(),
    ));
    let x = 6.0 / omega0();
    assert!((v.xcom[0] - x).abs() < 1e-9, "{:?}", v.xcom);
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::Unrecoverable, Reason::StepTooLong)
    );
    assert!((v.step_target[0] - x).abs() < 1e-9 && v.step_target[1].abs() < 1e-12);
    assert!((v.step_length_required - (x * x + 0.01).sqrt()).abs() < 1e-9);
    // At 3 m/s the capture step is sqrt(0.9568² + 0.01) = 0.962 m: one step does.
    let v = a.assess(&Sample::new(
        0.01,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::new(3.0, 0.0, 0.0)),
        feet_side_by_side(),
    ));
    assert_eq!(
        (v.class, v.reason),
        (VerdictClass::StepRequired, Reason::StepNeeded)
    );
    let x = 3.0 / omega0();
    assert!((v.step_length_required - (x * x + 0.01).sqrt()).abs() < 1e-9);
}

#[test]
fn with_the_fpe_the_fast_posture_is_unrecoverable_too() {
    // The same 6 m/s posture with the foot placement estimator: whatever it answers (no
    // single step, or a step beyond 1.4 m), the class is unrecoverable, since the capture
    // step (1.92 m) is out of reach as well.
    let mut a = assessor(true);
    let v = a.assess(&Sample::new(
        0.0,
        Vector3::new(0.0, 0.0, 0.95),
        Some(Vector3::new(6.0, 0.0, 0.0)),
        feet_side_by_side(),
    ));
    assert_eq!(v.class, VerdictClass::Unrecoverable, "{:?}", v.reason);
    assert!(
        matches!(v.reason, Reason::NoSingleStep | Reason::StepTooLong),
        "{:?}",
        v.reason
    );
    assert!(v.step_length_required > 1.4 || v.reason == Reason::NoSingleStep);
}

//! Newington–Gage hip joint centres (eq. 8.1–8.4) and the whole-body CoM, by hand.
#![allow(missing_docs)]

mod common;

use nalgebra::Vector3;
use poise_ik::hjc::{asis_troc_distance, hjc_offset};
use poise_ik::*;

#[test]
fn newington_gage_by_hand() {
    // L = 0.9 m: AsisTrocDist = 0.1288·0.9 − 0.04856 = 0.06736; C = 0.115·0.9 − 0.0153 =
    // 0.0882; marker radius 0.007 → T = 0.07436. cos 0.5 = 0.877583, sin 0.5 = 0.479426,
    // cos 0.314 = 0.951106, sin 0.314 = 0.308865.
    // X = 0.0882·0.877583·0.308865 − 0.07436·0.951106 = 0.023907 − 0.070724 = −0.046817
    // Y = 0.125 − 0.0882·0.479426 = 0.125 − 0.042285 = 0.082715  (aa = ½ · 0.25)
    // Z = −0.0882·0.877583·0.951106 − 0.07436·0.308865 = −0.073618 − 0.022967 = −0.096585
    assert!((asis_troc_distance(0.9) - 0.06736).abs() < 1e-12);
    let o = hjc_offset(0.9, 0.9, 0.25, 0.007, 1.0);
    assert!(
        (o - Vector3::new(-0.046817, 0.082715, -0.096585)).amax() < 2e-6,
        "{o:?}"
    );
    let r = hjc_offset(0.9, 0.9, 0.25, 0.007, -1.0);
    assert!((r.y + o.y).abs() < 1e-15 && r.x == o.x && r.z == o.z);
}

#[test]
fn hjc_from_markers_in_a_rotated_pelvis() {
    // Pelvis turned 90° to the left (facing +y) and lifted 1 m: pelvis x → world y,
    // pelvis y → world −x. Markers: LASI (−0.125, 0, 1), RASI (0.125, 0, 1), sacrum
    // (0, −0.15, 1). The HJC offsets above map to world (−Y, X, Z) + (0, 0, 1).
    let m = PelvisMarkers {
        lasi: Vector3::new(-0.125, 0.0, 1.0),
        rasi: Vector3::new(0.125, 0.0, 1.0),
        sacrum: Vector3::new(0.0, -0.15, 1.0),
    };
    let s = HjcSubject {
        left_leg_length: 0.9,
        right_leg_length: 0.9,
        marker_radius: 0.007,
    };
    let h = hip_joint_centres(&m, &s).unwrap();
    let o = hjc_offset(0.9, 0.9, 0.25, 0.007, 1.0);
    assert!(
        (h.left - Vector3::new(-o.y, o.x, 1.0 + o.z)).amax() < 1e-12,
        "{:?}",
        h.left
    );
    assert!((h.right - Vector3::new(o.y, o.x, 1.0 + o.z)).amax() < 1e-12);
    let bad = PelvisMarkers {
        sacrum: Vector3::new(0.0, 0.0, 1.0),
        ..m
    };
    assert!(hip_joint_centres(&bad, &s).is_err());
}

#[test]
fn whole_body_com_standing_by_hand() {
    // simple biped, straight legs, pelvis at the origin: by symmetry the CoM is on
    // y = 0. Heights (pelvis frame): HAT at −0.05 + hat_com_height; thighs at
    // −0.05 − 0.433·0.4; shanks at −0.45 − 0.433·0.4; feet at −0.85 − 0.04.
    let b = common::simple_biped();
    let m = SegmentMasses::winter(1.75, 70.0).unwrap();
    let f = b.fk(&Pose::IDENTITY, &BipedJoints::default());
    let c = whole_body_com(&b, &m, &f);
    let z = (0.678 * (-0.05 + m.hat_com_height)
        + 2.0 * 0.1 * (-0.05 - 0.1732)
        + 2.0 * 0.0465 * (-0.45 - 0.1732)
        + 2.0 * 0.0145 * (-0.89))
        / (0.678 + 2.0 * (0.1 + 0.0465 + 0.0145));
    assert!(
        c.y.abs() < 1e-15 && (c.z - z).abs() < 1e-12,
        "{c:?} vs z {z}"
    );
    // x: only the feet are off-axis, at ½(l7 − heel) = 0.05.
    let x = 2.0 * 0.0145 * 0.05 / (0.678 + 2.0 * (0.1 + 0.0465 + 0.0145));
    assert!((c.x - x).abs() < 1e-15);
}

#[test]
fn segment_defaults_from_winter() {
    // H = 1.75: thigh (0.530 − 0.285)·1.75 = 0.42875, shank (0.285 − 0.039)·1.75 = 0.4305.
    let s = Segments::from_height(1.75).unwrap();
    assert!((s.l4 - 0.42875).abs() < 1e-12 && (s.l5 - 0.4305).abs() < 1e-12);
    assert_eq!(s, Segments::default());
    assert!(s.validate().is_ok());
    assert_eq!(
        Segments::from_height(-1.0),
        Err(IkError::InvalidLength("height"))
    );
    assert_eq!(
        Segments { l4: f64::NAN, ..s }.validate(),
        Err(IkError::InvalidLength("l4"))
    );
}

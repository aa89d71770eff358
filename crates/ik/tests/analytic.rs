//! Analytic leg IK (§6.2): the corrected law of cosines by hand, and FK∘IK ≈ identity
//! over the reachable workspace.
#![allow(missing_docs)]

mod common;

use common::*;
use nalgebra::{Vector2, Vector3};
use poise_ik::analytic::{foot_pitch_from_toe, hjc_in_pelvis, knee_cosine};
use poise_ik::*;
use proptest::prelude::*;

#[test]
fn equilateral_knee_by_hand() {
    // l4 = l5 = R = 0.4: an equilateral triangle, interior knee angle 60°, flexion 120°;
    // C4 = (0.16 − 0.32)/(2·0.4·0.4) = −0.5. (The printed 2·l4²·l5² = 0.0512 would give
    // −3.125, outside [−1, 1].)
    assert!((knee_cosine(0.4, 0.4, 0.16) + 0.5).abs() < 1e-15);
    let s = sagittal_ik(0.4, 0.4, Vector2::new(0.0, 0.4), Vector2::zeros(), 0.0, 0.0).unwrap();
    assert!(s.reachable);
    assert!((s.angles.knee - 120f64.to_radians()).abs() < 1e-14);
    // The shank leans 60° forward of the vertical hip–ankle line (θa = 0, θb = 60°), the
    // ankle pitch is −60°, the hip −60°, the sum is 0 (pelvis upright).
    assert!((s.angles.ankle_pitch + 60f64.to_radians()).abs() < 1e-14);
    assert!((s.angles.hip_pitch + 60f64.to_radians()).abs() < 1e-14);
}

#[test]
fn out_of_reach_is_a_status() {
    let s = sagittal_ik(0.4, 0.4, Vector2::new(0.0, 1.0), Vector2::zeros(), 0.0, 0.0).unwrap();
    assert!(!s.reachable && s.angles.knee == 0.0);
    assert!(
        sagittal_ik(
            0.4,
            0.4,
            Vector2::new(f64::NAN, 1.0),
            Vector2::zeros(),
            0.0,
            0.0
        )
        .is_err()
    );
}

#[test]
fn frontal_by_hand() {
    // Hip 0.1 m to the left of the ankle, 0.8 m above: hip roll −atan(0.125).
    let (hip, ankle) = frontal_ik(0.1, 0.8).unwrap();
    assert!((hip + (0.125f64).atan()).abs() < 1e-15 && (ankle - (0.125f64).atan()).abs() < 1e-15);
}

#[test]
fn toe_pitch_by_hand() {
    // Heel raised by 30° about the toe joint: the ankle lies at the rest vector (−l7, l8)
    // rotated by −30° about y... i.e. foot pitch −30° (toes relatively up = heel off).
    let seg = simple_biped().segments;
    let rest = Vector2::new(-seg.l7, seg.l8);
    let a = (-30f64).to_radians();
    // Rotation about +y by a maps (x, z) to (x cos a + z sin a, −x sin a + z cos a).
    let ankle = Vector2::new(
        rest.x * a.cos() + rest.y * a.sin(),
        -rest.x * a.sin() + rest.y * a.cos(),
    );
    let p = foot_pitch_from_toe(&seg, ankle, Vector2::zeros()).unwrap();
    assert!(p.reachable && (p.angles - a).abs() < 1e-14);
}

proptest! {
    #[test]
    fn fk_of_leg_ik_is_identity(dx in -0.35f64..0.35, dy in -0.2f64..0.2, dz in 0.45f64..0.78, fp in -0.5f64..0.5, left in any::<bool>()) {
        // Reachable: |(dx, dy, dz)| ∈ (|l4 − l5|, l4 + l5) = (0, 0.8).
        let b = simple_biped();
        let d = Vector3::new(dx, dy, dz);
        prop_assume!(d.norm() < 0.799);
        let side = if left { Side::Left } else { Side::Right };
        let hjc = hjc_in_pelvis(&b, side);
        let ankle = hjc - d;
        let ik = leg_ik(&b, hjc, ankle, fp).unwrap();
        prop_assert!(ik.reachable);
        let f = b.leg_frames(side, &ik.angles);
        prop_assert!((f.joints[2].translation - hjc).amax() < 1e-12);
        prop_assert!((f.joints[4].translation - ankle).amax() < 1e-12, "{:?} vs {:?}", f.joints[4].translation, ankle);
        // Flat foot exactly when fp = 0; otherwise its pitch is fp.
        if fp == 0.0 {
            prop_assert!((f.meta.rotation - nalgebra::Matrix3::identity()).amax() < 1e-12);
        }
        let sag = sagittal_ik(0.4, 0.4, Vector2::new(dx, dz), Vector2::zeros(), 0.0, fp).unwrap();
        prop_assert!((sag.angles.hip_pitch + sag.angles.knee + sag.angles.ankle_pitch - fp).abs() < 1e-12);
    }

    #[test]
    fn planar_fk_of_sagittal_ik(dx in -0.5f64..0.5, dz in 0.1f64..0.79, pelvis in -0.4f64..0.4) {
        prop_assume!((dx * dx + dz * dz).sqrt() < 0.749);
        let s = sagittal_ik(0.4, 0.35, Vector2::new(dx, dz), Vector2::zeros(), pelvis, 0.0).unwrap();
        prop_assert!(s.reachable);
        // Planar FK from the hip with segment rotations about +y: knee→hip = l u(ρ),
        // u(ρ) = (sin ρ, cos ρ); thigh ρ = pelvis + hip, shank ρ = thigh + knee.
        let thigh = pelvis + s.angles.hip_pitch;
        let shank = thigh + s.angles.knee;
        let u = |r: f64| Vector2::new(r.sin(), r.cos());
        let hip = u(shank) * 0.35 + u(thigh) * 0.4;
        prop_assert!((hip - Vector2::new(dx, dz)).amax() < 1e-12);
        prop_assert!((shank + s.angles.ankle_pitch).abs() < 1e-12);
    }
}

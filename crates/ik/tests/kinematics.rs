//! FK against hand-computed poses, the DH chain against the thesis's printed closed form,
//! the 14-DOF FK against the floating model, Jacobians against finite differences,
//! support re-basing continuity.
#![allow(missing_docs)]

mod common;

use common::*;
use nalgebra::Vector3;
use poise_ik::*;
use proptest::prelude::*;

const TOL: f64 = 1e-12;

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) {
    assert!((a - b).amax() <= tol, "{a:?} vs {b:?}");
}

#[test]
fn zero_posture_by_hand() {
    // All angles 0, left heel on the origin: the left meta is `heel` = 0.05 in front of
    // the heel; the CoG is l8 + l5 + l4 + l2 = 0.93 above it and l1 = 0.1 to the right of
    // the left hip; the right meta 2·l1 to the right of the left one.
    let b = simple_biped();
    let s = FloatingState {
        support: Support::LEFT_HEEL,
        anchor: Vector3::zeros(),
        theta: JointVector::zeros(),
    };
    let k = s.kinematics(&b);
    close(&k.f1.translation, &Vector3::new(0.05, 0.0, 0.0), TOL);
    close(&k.cog.translation, &Vector3::new(0.05, -0.1, 0.93), TOL);
    close(&k.f2.translation, &Vector3::new(0.05, -0.2, 0.0), TOL);
    // Right toe support: the meta is l7 = 0.15 behind the toe joint.
    let s = FloatingState {
        support: Support::RIGHT_TOE,
        anchor: Vector3::new(1.0, 2.0, 0.0),
        theta: JointVector::zeros(),
    };
    let k = s.kinematics(&b);
    close(&k.f1.translation, &Vector3::new(0.85, 2.0, 0.0), TOL);
    close(&k.cog.translation, &Vector3::new(0.85, 2.1, 0.93), TOL);
    close(&k.f2.translation, &Vector3::new(0.85, 2.2, 0.0), TOL);
}

#[test]
fn bent_stance_knee_by_hand() {
    // Left heel support, foot flat, stance knee flexed by π/3, everything else 0. The
    // shank stands vertical: ankle (0.05, 0, 0.08), knee (0.05, 0, 0.48). The thigh (and
    // the pelvis with it) is pitched by −π/3, so knee → hip is 0.4·(sin(−π/3), 0, cos(π/3))
    // = (−0.2√3, 0, 0.2): HJC = (0.05 − 0.2√3, 0, 0.68). The pelvis → left-hip offset
    // (0, 0.1, −0.05) rotated by Ry(−π/3) is (0.025√3, 0.1, −0.025), so the CoG is
    // (0.05 − 0.2√3 − 0.025√3, −0.1, 0.705). The straight swing leg hangs along the
    // pelvis's −z: right hip = CoG + (0.025√3, −0.1, −0.025), its meta 0.88 further along
    // Ry(−π/3)(0, 0, −1) = (0.5√3, 0, −0.5).
    let b = simple_biped();
    let mut theta = JointVector::zeros();
    theta[joint::STANCE_KNEE] = core::f64::consts::FRAC_PI_3;
    let s = FloatingState {
        support: Support::LEFT_HEEL,
        anchor: Vector3::zeros(),
        theta,
    };
    let k = s.kinematics(&b);
    let r3 = 3f64.sqrt();
    let cog = Vector3::new(0.05 - 0.225 * r3, -0.1, 0.705);
    close(&k.cog.translation, &cog, TOL);
    let hip_r = cog + Vector3::new(0.025 * r3, -0.1, -0.025);
    close(
        &k.f2.translation,
        &(hip_r + 0.88 * Vector3::new(0.5 * r3, 0.0, -0.5)),
        TOL,
    );
    let a = zyx_from_rotation(&k.cog.rotation);
    assert!(
        (a.pitch + core::f64::consts::FRAC_PI_3).abs() < TOL
            && a.yaw.abs() < TOL
            && a.roll.abs() < TOL
    );
    // The task vector's knee rows are the knee angles.
    let x = forward(&b, &s);
    assert_eq!(x[task::KNEE1], core::f64::consts::FRAC_PI_3);
}

#[test]
fn hip_yaw_turns_swing_foot_by_hand() {
    // Swing hip yaw π/2 with straight legs: the right meta turns 90° about the vertical
    // through the right hip and stays under it: position unchanged, yaw = π/2.
    let b = simple_biped();
    let mut theta = JointVector::zeros();
    theta[joint::SWING_HIP_YAW] = core::f64::consts::FRAC_PI_2;
    let s = FloatingState {
        support: Support::LEFT_HEEL,
        anchor: Vector3::zeros(),
        theta,
    };
    let k = s.kinematics(&b);
    close(&k.f2.translation, &Vector3::new(0.05, -0.2, 0.0), TOL);
    assert!((zyx_from_rotation(&k.f2.rotation).yaw - core::f64::consts::FRAC_PI_2).abs() < TOL);
}

#[test]
fn homogeneous_roundtrip() {
    let p = Pose {
        rotation: rotation_zyx(0.3, -0.2, 0.1),
        translation: Vector3::new(1.0, 2.0, 3.0),
    };
    let q = Pose::from_homogeneous(&p.to_homogeneous());
    assert_eq!(p, q);
    let id = p.compose(&p.inverse());
    assert!(
        (id.rotation - nalgebra::Matrix3::identity()).amax() < 1e-15
            && id.translation.amax() < 1e-15
    );
}

/// The thesis's printed closed form of the ch. 6 toe position (p_x, p_y, p_z).
fn printed_toe(l: &Segments, t: &[f64; 7]) -> Vector3<f64> {
    let (c, s) = (f64::cos, f64::sin);
    let [t1, t2, t3, t4, t5, t6, t7] = *t;
    let (c1, s1, c3, s3, c7, s7) = (c(t1), s(t1), c(t3), s(t3), c(t7), s(t7));
    let (c12, s12, c4, s4) = (c(t1 + t2), s(t1 + t2), c(t4), s(t4));
    let (c45, s45, c456, s456) = (c(t4 + t5), s(t4 + t5), c(t4 + t5 + t6), s(t4 + t5 + t6));
    let (l1, l2, l3, l4, l5, l6, l7, l8) = (l.l1, l.l2, l.l3, l.l4, l.l5, l.l6, l.l7, l.l8);
    let px = l1 * c1
        + l3 * c12 * c3
        + l4 * (s4 * s12 + c3 * c4 * c12)
        + l5 * (s12 * s45 + c12 * c3 * c45)
        + l6 * (s12 * s456 + c12 * c3 * c456)
        + l7 * (-s12 * c7 * s456 - c7 * c12 * c3 * c456 + s3 * s7 * c12)
        + l8 * (s12 * c456 - c12 * c3 * s456);
    let py = l1 * s1 + l3 * c3 * s12 + l4 * (-s4 * c12 + c3 * c4 * s12)
        - l5 * (c12 * s45 - s12 * c3 * c45)
        - l6 * (c12 * s456 - s12 * c3 * c456)
        + l7 * (c7 * c12 * s456 - c7 * s12 * c3 * c456 + s3 * s7 * s12)
        - l8 * (c12 * c456 + s12 * c3 * s456);
    let pz = -l2 + l3 * s3 + l4 * c4 * s3 + l5 * s3 * c45 + l6 * s3 * c456
        - l7 * (c7 * s3 * c456 + c3 * s7)
        - l8 * s3 * s456;
    Vector3::new(px, py, pz)
}

proptest! {
    #[test]
    fn dh_chain_matches_printed_closed_form(t in prop::array::uniform7(-3.0f64..3.0)) {
        let l = offset_biped().segments;
        let p = thesis_leg(&l).forward(&t).translation;
        prop_assert!((p - printed_toe(&l, &t)).amax() < 1e-12);
    }

    #[test]
    fn biped_fk_agrees_with_floating_model(u in prop::array::uniform15(-1.0f64..1.0), which in 0usize..4) {
        let b = simple_biped();
        let s = posture(SUPPORTS[which], &u);
        let k = s.kinematics(&b);
        let frames = b.fk(&k.cog, &s.joints());
        let stance = frames.leg(s.support.side);
        let swing = frames.leg(s.support.side.other());
        prop_assert!((stance.meta.translation - k.f1.translation).amax() < 1e-12);
        prop_assert!((stance.meta.rotation - k.f1.rotation).amax() < 1e-12);
        prop_assert!((swing.meta.translation - k.f2.translation).amax() < 1e-12);
        // The support point is where the anchor says.
        let sp = match s.support.point { SupportPoint::Heel => stance.heel, SupportPoint::Toe => stance.toe };
        prop_assert!((sp.translation - s.anchor).amax() < 1e-12);
        // And back: from_joints reproduces θ and the anchor.
        let back = FloatingState::from_joints(&b, s.support, &k.cog, &s.joints()).unwrap();
        prop_assert!((back.anchor - s.anchor).amax() < 1e-12);
        prop_assert!((back.theta - s.theta).amax() < 1e-10);
    }

    #[test]
    fn jacobian_matches_finite_differences(u in prop::array::uniform15(-1.0f64..1.0), which in 0usize..4) {
        let b = offset_biped();
        let s = posture(SUPPORTS[which], &u);
        let j = jacobian(&b, &s);
        let h = 1e-6;
        for c in 0..DOF {
            let (mut p, mut m) = (s, s);
            p.theta[c] += h;
            m.theta[c] -= h;
            let d = task_error(&forward(&b, &p), &forward(&b, &m)) / (2.0 * h);
            for r in 0..TASKS {
                prop_assert!((d[r] - j[(r, c)]).abs() < 1e-7, "J[{r},{c}] = {} vs FD {}", j[(r, c)], d[r]);
            }
        }
    }

    #[test]
    fn rebasing_keeps_every_frame(u in prop::array::uniform15(-1.0f64..1.0), which in 0usize..4, to in 0usize..4) {
        let b = offset_biped();
        let s = posture(SUPPORTS[which], &u);
        let r = s.rebase(&b, SUPPORTS[to]);
        let (k0, k1) = (s.kinematics(&b), r.kinematics(&b));
        prop_assert!((k0.cog.translation - k1.cog.translation).amax() < 1e-12);
        prop_assert!((k0.cog.rotation - k1.cog.rotation).amax() < 1e-12);
        let (old_l, old_r) = if s.support.side == Side::Left { (k0.f1, k0.f2) } else { (k0.f2, k0.f1) };
        let (new_l, new_r) = if r.support.side == Side::Left { (k1.f1, k1.f2) } else { (k1.f2, k1.f1) };
        prop_assert!((old_l.translation - new_l.translation).amax() < 1e-12);
        prop_assert!((old_r.translation - new_r.translation).amax() < 1e-12);
        prop_assert!((old_l.rotation - new_l.rotation).amax() < 1e-12);
        prop_assert!((old_r.rotation - new_r.rotation).amax() < 1e-12);
        prop_assert_eq!(s.joints(), r.joints());
    }
}

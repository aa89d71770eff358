//! The FK front of the firmware tick (poise-ik FK + leg odometry), checked against
//! poise-ik's own whole-biped FK, a standing posture worked by hand, and bad numbers.
#![allow(clippy::std_instead_of_alloc, clippy::std_instead_of_core)]

use nalgebra::Vector3;
use poise::{Assessor, AssessorSettings, Subject, VerdictClass};
use poise_firmware::{FootKinematics, JointReading};
use poise_ik::{Biped, BipedJoints, LegJoints, Pose, SegmentMasses, rotation_zyx, whole_body_com};

const TOL: f64 = 1e-9;

fn reading(t: f64, left: [f32; 7], right: [f32; 7], ypr: [f32; 3]) -> JointReading {
    JointReading {
        t,
        left,
        right,
        pelvis_ypr: ypr,
        heel: [true, true],
        toe: [true, true],
    }
}

#[test]
fn com_equals_poise_ik_whole_biped_fk_in_the_level_frame() {
    let mut k = FootKinematics::new(1.75, 75.0, 0.1).unwrap();
    let left = [0.05f32, 0.04, -0.3, 0.5, -0.2, 0.03, 0.1];
    let right = [-0.02f32, -0.03, 0.2, 0.1, 0.05, -0.02, 0.0];
    let ypr = [0.3f32, 0.05, -0.04];
    let s = k.sample(&reading(0.0, left, right, ypr));
    // Second formulation: Biped::fk with the pelvis pose (R, 0), whole_body_com, then the
    // odometry offset that puts the left heel (first loaded foot) on the ground at its xy.
    let b = Biped::from_height(1.75).unwrap();
    let m = SegmentMasses::winter(1.75, 75.0).unwrap();
    let [y, p, r] = ypr.map(f64::from);
    let pelvis = Pose {
        rotation: rotation_zyx(y, p, r),
        translation: Vector3::zeros(),
    };
    let joints = BipedJoints {
        left: LegJoints::from_array(left.map(f64::from)),
        right: LegJoints::from_array(right.map(f64::from)),
    };
    let f = b.fk(&pelvis, &joints);
    let heel = f.left.heel.translation;
    let offset = Vector3::new(0.0, 0.0, -heel.z);
    let com = whole_body_com(&b, &m, &f) + offset;
    assert!((s.com - com).norm() < TOL, "{} vs {}", s.com, com);
    let lh = s.feet[0].heel.unwrap();
    assert!((lh - (heel + offset)).norm() < TOL);
    assert!(lh.z.abs() < TOL, "anchored heel on the ground");
}

#[test]
fn standing_straight_puts_the_com_between_the_feet_at_about_half_height() {
    let mut k = FootKinematics::new(1.75, 75.0, 0.1).unwrap();
    let s = k.sample(&reading(0.0, [0.0; 7], [0.0; 7], [0.0; 3]));
    let (l, r) = (s.feet[0].cop, s.feet[1].cop);
    // Symmetric posture: CoM on the midline between the CoPs (y), heels at z = 0.
    assert!((s.com.y - 0.5 * (l.y + r.y)).abs() < 1e-9);
    assert!(l.y > 0.05 && r.y < -0.05, "left foot left: {l} {r}");
    // Winter: the CoM of a standing adult is at ~0.55 of height (0.96 m at 1.75 m).
    assert!((0.85..1.05).contains(&s.com.z), "{}", s.com.z);
    // A standing subject is stable (velocity from differencing a second, equal reading).
    let mut a = Assessor::new(
        AssessorSettings::default(),
        Subject::from_height(75.0, 1.75),
    )
    .unwrap();
    let _ = a.assess(&s);
    let s2 = k.sample(&reading(0.001, [0.0; 7], [0.0; 7], [0.0; 3]));
    assert_eq!(a.assess(&s2).class, VerdictClass::Stable);
}

#[test]
fn a_nan_angle_gives_an_invalid_sample_and_leaves_the_odometry_alone() {
    let mut k = FootKinematics::new(1.75, 75.0, 0.1).unwrap();
    let good = reading(0.0, [0.0; 7], [0.0; 7], [0.0; 3]);
    let before = k.sample(&good);
    for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
        let mut r = good;
        r.left[3] = bad;
        r.pelvis_ypr[1] = bad;
        let s = k.sample(&r);
        let mut a = Assessor::new(AssessorSettings::default(), Subject::default()).unwrap();
        assert_eq!(a.assess(&s).class, VerdictClass::InvalidInput);
    }
    let after = k.sample(&good);
    assert!(
        (after.com - before.com).norm() < TOL,
        "odometry unchanged by bad readings"
    );
}

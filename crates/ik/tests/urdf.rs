//! The URDF export: structure, names, limits, and round-trip of the numbers.
#![allow(missing_docs)]

use poise_ik::*;

#[test]
fn urdf_has_every_joint_and_frame() {
    let b = Biped::from_height(1.75).unwrap();
    let mut s = String::new();
    write_urdf(&mut s, &b, &UrdfOptions::default()).unwrap();
    assert!(s.starts_with("<?xml"));
    assert!(s.trim_end().ends_with("</robot>"));
    for side in ["left", "right"] {
        for j in [
            "hip_yaw",
            "hip_roll",
            "hip_pitch",
            "knee",
            "ankle_pitch",
            "ankle_roll",
            "toe",
        ] {
            assert!(
                s.contains(&format!("<joint name=\"{side}_{j}\" type=\"revolute\">")),
                "{side}_{j}"
            );
        }
        for l in ["thigh", "shank", "foot", "meta", "heel", "toe_link"] {
            assert!(
                s.contains(&format!("<link name=\"{side}_{l}\">")),
                "{side}_{l}"
            );
        }
    }
    assert_eq!(s.matches("<joint ").count(), 2 * 9);
    assert_eq!(s.matches("<link ").count(), 1 + 2 * 9);
    // The knee offset is the thigh length, written so that it parses back exactly.
    let needle = format!("<origin xyz=\"0 0 {}\"", -b.segments.l4);
    assert!(s.contains(&needle));
    let v: f64 = format!("{}", -b.segments.l4).parse().unwrap();
    assert_eq!(v, -b.segments.l4);
    // Knee limit in rad.
    assert!(s.contains(&format!("lower=\"{}\"", (-5f64).to_radians())));
}

#[test]
fn fixed_toes_and_continuous_joints() {
    let b = Biped {
        limits: JointLimits::unbounded(),
        ..Biped::from_height(1.6).unwrap()
    };
    let mut s = String::new();
    write_urdf(
        &mut s,
        &b,
        &UrdfOptions {
            toe_joints: false,
            masses: None,
            ..UrdfOptions::default()
        },
    )
    .unwrap();
    assert!(s.contains("<joint name=\"left_toe\" type=\"fixed\">"));
    assert!(s.contains("<joint name=\"left_knee\" type=\"continuous\">"));
    assert!(!s.contains("inf"));
}

//! Property tests: the verdict's margins do not change under a rigid motion of the whole
//! scene (rotation about z and a ground translation), and mirror left/right.
#![allow(missing_docs)]

use nalgebra::{Rotation3, Vector3};
use poise::{Assessor, AssessorSettings, Contact, FootSample, Sample, Subject, VerdictClass};
use proptest::prelude::*;

fn assess(
    com: Vector3<f64>,
    vel: Vector3<f64>,
    l: Vector3<f64>,
    r: Vector3<f64>,
    c: [Contact; 2],
) -> poise::Verdict {
    let mut a = Assessor::new(AssessorSettings::default(), Subject::default()).unwrap();
    let feet = [FootSample::from_cop(l, c[0]), FootSample::from_cop(r, c[1])];
    a.assess(&Sample::new(0.0, com, Some(vel), feet))
}

fn contact(i: u8) -> Contact {
    [Contact::On, Contact::Off, Contact::Unknown][usize::from(i % 3)]
}

proptest! {
    #[test]
    fn margins_invariant_under_rigid_motion(
        lx in -0.4..0.4f64, ly in 0.03..0.25f64, rx in -0.4..0.4f64, ry in -0.25..-0.03f64,
        cx in -0.3..0.3f64, cy in -0.15..0.15f64, cz in 0.8..1.0f64,
        vx in -1.5..1.5f64, vy in -0.5..0.5f64,
        yaw in -3.1..3.1f64, tx in -5.0..5.0f64, ty in -5.0..5.0f64, ci in 0u8..9,
    ) {
        let c = [contact(ci), contact(ci / 3)];
        let (l, r) = (Vector3::new(lx, ly, 0.0), Vector3::new(rx, ry, 0.0));
        let (com, vel) = (Vector3::new(cx, cy, cz), Vector3::new(vx, vy, 0.0));
        let v0 = assess(com, vel, l, r, c);
        let rot = Rotation3::from_axis_angle(&Vector3::z_axis(), yaw);
        let t = Vector3::new(tx, ty, 0.0);
        let v1 = assess(rot * com + t, rot * vel, rot * l + t, rot * r + t, c);
        prop_assert_eq!(v0.class, v1.class);
        for (a, b) in [(v0.xcom_margin, v1.xcom_margin), (v0.com_margin, v1.com_margin), (v0.cop_distance, v1.cop_distance)] {
            prop_assert!((a - b).abs() < 1e-9 || (a.is_nan() && b.is_nan()), "{a} vs {b}");
        }
        prop_assert!((v0.potential_energy - v1.potential_energy).abs() < 1e-6 || (v0.potential_energy.is_nan() && v1.potential_energy.is_nan()));
    }

    #[test]
    fn mirror_symmetry(
        lx in -0.4..0.4f64, ly in 0.03..0.25f64, rx in -0.4..0.4f64, ry in -0.25..-0.03f64,
        cx in -0.3..0.3f64, cy in -0.15..0.15f64, vx in -1.5..1.5f64, vy in -0.5..0.5f64,
    ) {
        let m = |p: Vector3<f64>| Vector3::new(p.x, -p.y, p.z);
        let (l, r) = (Vector3::new(lx, ly, 0.0), Vector3::new(rx, ry, 0.0));
        let (com, vel) = (Vector3::new(cx, cy, 0.9), Vector3::new(vx, vy, 0.0));
        let on = [Contact::On, Contact::On];
        let v0 = assess(com, vel, l, r, on);
        // Mirrored scene: the right foot takes the mirrored left position and vice versa.
        let v1 = assess(m(com), m(vel), m(r), m(l), on);
        prop_assert!((v0.xcom_margin - v1.xcom_margin).abs() < 1e-9);
        prop_assert!((v0.mos_ml[0] - v1.mos_ml[1]).abs() < 1e-12);
        prop_assert!(v0.class == v1.class || v0.class == VerdictClass::InvalidInput);
    }
}

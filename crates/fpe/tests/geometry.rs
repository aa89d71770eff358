//! Property tests of the SIP geometry and the impact: invariance under a rotation about
//! z, left/right mirror symmetry, Carnot's energy loss, and the two impact formulations.

use nalgebra::{Matrix3, Vector3};
use poise_fpe::*;
use proptest::prelude::*;

fn body_inertia(a: f64, b: f64, c: f64, xz: f64) -> Matrix3<f64> {
    Matrix3::new(a, 0.0, xz, 0.0, b, 0.0, xz, 0.0, c)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn impact_loses_energy_and_both_formulations_agree(
        th in 0.05_f64..0.6, w in 0.1_f64..2.5, g in -0.8_f64..0.8, az in -0.8_f64..0.8, tz in -3.0_f64..3.0,
        i1 in 2.0_f64..15.0, i2 in 2.0_f64..15.0, i3 in 0.3_f64..3.0,
    ) {
        let sip = Sip::new(70.0, 1.0, body_inertia(i1, i2, i3, 0.1), STANDARD_GRAVITY).unwrap();
        let pre = SipState { theta_z: tz, theta: th, gamma: g, omega: w };
        let a = landing_alpha(th, az);
        let imp = impact(&sip, &pre, a, az).unwrap();
        prop_assert!(imp.energy_loss() >= -1e-9 * imp.kinetic_before);
        prop_assert!(imp.new_pivot.z.abs() < 1e-12, "the foot lands on the ground (eq. 22)");
        let (post, i_post, b) = impact_about_b(&sip, &pre, a, az).unwrap();
        prop_assert!((post.omega - imp.post.omega).abs() < 1e-9 && (post.gamma - imp.post.gamma).abs() < 1e-9);
        prop_assert!((i_post - imp.post_inertia).norm() < 1e-9 && (b - imp.new_pivot).norm() < 1e-12);
        // Post-impact inertia is the same body seen from another frame: same trace.
        prop_assert!((i_post.trace() - sip.inertia.trace()).abs() < 1e-9);
    }

    #[test]
    fn impact_is_invariant_under_rotation_about_z(th in 0.05_f64..0.6, w in 0.1_f64..2.0, g in -0.5_f64..0.5, az in -0.6_f64..0.6, rot in -3.0_f64..3.0) {
        let sip = Sip::new(70.0, 1.0, body_inertia(11.0, 12.0, 1.4, 0.2), STANDARD_GRAVITY).unwrap();
        let pre = SipState { theta_z: 0.0, theta: th, gamma: g, omega: w };
        let a = landing_alpha(th, az);
        let i0 = impact(&sip, &pre, a, az).unwrap();
        let i1 = impact(&sip, &SipState { theta_z: rot, ..pre }, a, az).unwrap();
        prop_assert!((i1.kinetic_after - i0.kinetic_after).abs() < 1e-9);
        prop_assert!((i1.vertical_momentum_after - i0.vertical_momentum_after).abs() < 1e-9);
        prop_assert!((i1.new_pivot - rot_z(rot) * i0.new_pivot).norm() < 1e-12);
    }

    #[test]
    fn sfpe_is_mirror_symmetric(th in 0.02_f64..0.2, w in 0.3_f64..1.5, g in 0.0_f64..0.3) {
        // Mirroring y → −y (with a left/right-symmetric body) mirrors the answer:
        // γ → −γ, α_z → −α_z, landing y → −y.
        let body = Body::default();
        let sip = Sip::new(body.mass, body.com_height, body.inertia, STANDARD_GRAVITY).unwrap();
        let s = SfpeSettings::default();
        let r = sfpe(&sip, &SipState { theta_z: 0.0, theta: th, gamma: g, omega: w }, &s).unwrap();
        let m = sfpe(&sip, &SipState { theta_z: 0.0, theta: th, gamma: -g, omega: w }, &s).unwrap();
        prop_assert_eq!(r.status, m.status);
        prop_assert!((r.step.alpha_z + m.step.alpha_z).abs() < 1e-7);
        prop_assert!((r.step.landing.y + m.step.landing.y).abs() < 1e-7 && (r.step.landing.x - m.step.landing.x).abs() < 1e-7);
    }
}

#[test]
fn advisor_combines_the_estimators() {
    let adv = StepAdvisor::new(Body::default(), StepSettings::default()).unwrap();
    let a = adv
        .assess(&StepInput {
            pivot: Vector3::new(1.0, 2.0, 0.0),
            com: Vector3::new(1.05, 2.0, 0.97),
            com_velocity: Vector3::new(0.5, 0.0, -0.02),
            heading: 0.0,
        })
        .unwrap();
    // Capture point by hand: x + v/ω₀ with ω₀ = √(g/0.97).
    let xi = 1.05 + 0.5 / (STANDARD_GRAVITY / 0.97).sqrt();
    assert!((a.capture_point.x - xi).abs() < 1e-12);
    assert_eq!(a.sfpe.status, SfpeStatus::OneStep);
    let StepRequirement::Step {
        location,
        source: StepSource::Sfpe,
    } = a.requirement
    else {
        panic!("{:?}", a.requirement)
    };
    assert!(
        (location - a.sfpe_point).norm() < 1e-12 && location.x > 1.3,
        "a step ahead of the pivot: {location:?}"
    );
    assert_eq!(a.model, RecoveryModel::Forward);
    // A push far beyond one step.
    let b = adv
        .assess(&StepInput {
            pivot: Vector3::zeros(),
            com: Vector3::new(0.1, 0.0, 0.97),
            com_velocity: Vector3::new(2.5, 0.0, 0.0),
            heading: 0.0,
        })
        .unwrap();
    assert_eq!(b.requirement, StepRequirement::NotEnough);
    assert_eq!(b.capture.steps_needed, None);
    // Unusable input is an error, never a panic.
    let bad = StepInput {
        pivot: Vector3::zeros(),
        com: Vector3::new(0.0, 0.0, -0.5),
        com_velocity: Vector3::zeros(),
        heading: 0.0,
    };
    assert_eq!(
        adv.assess(&bad).unwrap_err(),
        FpeError::OutOfRange(Quantity::ComPosition)
    );
    let bad = StepInput {
        heading: f64::NAN,
        ..bad
    };
    assert!(adv.assess(&bad).is_err());
}

//! `StepAdvisor::requirement` is `StepAdvisor::assess(..).requirement`: the same value
//! (bit for bit) and the same `Err` cases, over random CoM states — falling away,
//! approaching the pivot (the flight to the fall first), standing, and bad numbers.

use nalgebra::Vector3;
use poise_fpe::*;
use proptest::prelude::*;

fn advisor() -> StepAdvisor {
    let mut s = StepSettings::default();
    s.capture.max_step_length = 0.8 * 1.70;
    StepAdvisor::new(Body::anthropometric(70.0, 1.70).unwrap(), s).unwrap()
}

fn same(adv: &StepAdvisor, input: &StepInput) {
    let full = adv.assess(input).map(|a| a.requirement);
    let only = adv.requirement(input);
    assert_eq!(format!("{full:?}"), format!("{only:?}"), "{input:?}");
}

#[test]
fn walking_states_give_the_same_requirement() {
    // A CoM 0.1–0.4 m behind the front foot moving towards it at walking speed (the
    // Assessor's case), and one past it falling away.
    let adv = advisor();
    for (dx, vx, vy) in [
        (-0.35, 1.2, 0.1),
        (-0.1, 1.2, -0.15),
        (0.1, 1.3, 0.05),
        (0.0, 0.0, 0.0),
    ] {
        same(
            &adv,
            &StepInput {
                pivot: Vector3::new(0.7, -0.05, 0.0),
                com: Vector3::new(0.7 + dx, 0.02, 0.95),
                com_velocity: Vector3::new(vx, vy, -0.02),
                heading: 0.05,
            },
        );
    }
}

#[test]
fn bad_input_gives_the_same_error() {
    let adv = advisor();
    let ok = StepInput {
        pivot: Vector3::zeros(),
        com: Vector3::new(0.05, 0.0, 0.95),
        com_velocity: Vector3::new(0.5, 0.0, 0.0),
        heading: 0.0,
    };
    for bad in [
        StepInput {
            pivot: Vector3::new(f64::NAN, 0.0, 0.0),
            ..ok
        },
        StepInput {
            com: Vector3::new(0.0, 0.0, -1.0),
            ..ok
        },
        StepInput {
            com: Vector3::new(0.0, 0.0, 1e-300),
            ..ok
        },
        StepInput {
            com_velocity: Vector3::new(f64::INFINITY, 0.0, 0.0),
            ..ok
        },
        StepInput {
            heading: f64::NAN,
            ..ok
        },
        StepInput {
            com: Vector3::new(1e200, 1e200, 1e200),
            ..ok
        },
        StepInput {
            com: Vector3::new(3.0, 0.0, 0.5),
            ..ok
        },
    ] {
        same(&adv, &bad);
        assert!(adv.requirement(&bad).is_err(), "{bad:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn requirement_equals_assess(
        dx in -0.5..0.5f64, dy in -0.3..0.3f64, z in 0.6..1.1f64,
        vx in -2.0..2.0f64, vy in -1.0..1.0f64, vz in -0.3..0.3f64, heading in -3.2..3.2f64,
    ) {
        same(&advisor(), &StepInput {
            pivot: Vector3::new(0.2, -0.1, 0.0),
            com: Vector3::new(0.2 + dx, -0.1 + dy, z),
            com_velocity: Vector3::new(vx, vy, vz),
            heading,
        });
    }
}

//! `SaddleSpace::evaluate_summary` is `SaddleSpace::evaluate` without the nearest border
//! points: every value it returns and every error is `evaluate`'s, bit for bit — on
//! ordinary postures (the margins' distances, both signs), on postures near the BoS
//! border and the saddle line, and on arbitrary f64 (errors and all).

use nalgebra::{Vector2, Vector3};
use poise_saddle::{PotentialStatus, SaddleInput, SaddleSettings, SaddleSpace, XcomLength};
use proptest::prelude::*;

fn bits2(v: Vector2<f64>) -> [u64; 2] {
    [v.x.to_bits(), v.y.to_bits()]
}

fn bits3(v: Vector3<f64>) -> [u64; 3] {
    [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()]
}

fn potential_bits(p: &PotentialStatus) -> [u64; 5] {
    match p {
        PotentialStatus::Supported(p) => [
            0,
            p.h_com.to_bits(),
            p.energy.to_bits(),
            p.force.x.to_bits(),
            p.force.y.to_bits(),
        ],
        PotentialStatus::OutOfReach { side, overshoot } => {
            [1, *side as u64, overshoot.to_bits(), 0, 0]
        }
    }
}

/// Both entry points on `i`, compared bit for bit.
fn same(space: &SaddleSpace, i: &SaddleInput) -> Result<(), TestCaseError> {
    match (space.evaluate(i), space.evaluate_summary(i)) {
        (Ok(f), Ok(s)) => {
            prop_assert_eq!(bits2(f.frame.origin), bits2(s.frame.origin));
            prop_assert_eq!(bits2(f.frame.x_axis), bits2(s.frame.x_axis));
            prop_assert_eq!(bits2(f.frame.y_axis), bits2(s.frame.y_axis));
            prop_assert_eq!(f.frame.lambda.to_bits(), s.frame.lambda.to_bits());
            prop_assert_eq!(
                f.frame.cop_distance.to_bits(),
                s.frame.cop_distance.to_bits()
            );
            prop_assert_eq!(f.frame.t.to_bits(), s.frame.t.to_bits());
            prop_assert_eq!(f.bos.r_left.to_bits(), s.bos.r_left.to_bits());
            prop_assert_eq!(f.bos.r_right.to_bits(), s.bos.r_right.to_bits());
            prop_assert_eq!(bits3(f.com_ss), bits3(s.com_ss));
            prop_assert_eq!(bits3(f.com_velocity_ss), bits3(s.com_velocity_ss));
            prop_assert_eq!(f.side, s.side);
            prop_assert_eq!(potential_bits(&f.potential), potential_bits(&s.potential));
            prop_assert_eq!(f.omega0.to_bits(), s.omega0.to_bits());
            prop_assert_eq!(bits2(f.xcom), bits2(s.xcom));
            prop_assert_eq!(bits2(f.xcom_ss), bits2(s.xcom_ss));
            prop_assert_eq!(f.com_margin.distance.to_bits(), s.com_margin.to_bits());
            prop_assert_eq!(f.xcom_margin.distance.to_bits(), s.xcom_margin.to_bits());
        }
        (Err(a), Err(b)) => prop_assert_eq!(a, b),
        (a, b) => prop_assert!(false, "evaluate {:?}, evaluate_summary {:?}", a, b),
    }
    Ok(())
}

fn spaces() -> [SaddleSpace; 3] {
    let with = |xcom_length| {
        SaddleSpace::new(SaddleSettings {
            xcom_length,
            ..SaddleSettings::default()
        })
        .unwrap()
    };
    [
        SaddleSpace::default(),
        with(XcomLength::ComHeight),
        with(XcomLength::Fixed(0.9)),
    ]
}

/// A posture: feet 1 mm – 0.8 m apart, legs 0.5–1.2 m, CoM and velocity anywhere near.
fn posture() -> impl Strategy<Value = SaddleInput> {
    (
        (-0.5..0.5_f64, -0.5..0.5_f64),
        (
            0.001..0.8_f64,
            -core::f64::consts::PI..core::f64::consts::PI,
        ),
        (0.5..1.2_f64, 0.5..1.2_f64),
        (-0.8..0.8_f64, -0.8..0.8_f64, -0.1..1.3_f64),
        (-3.0..3.0_f64, -3.0..3.0_f64, -1.0..1.0_f64),
    )
        .prop_map(
            |((rx, ry), (dist, ang), (hl, hr), (cx, cy, cz), (vx, vy, vz))| {
                let right = Vector2::new(rx, ry);
                let left = right + Vector2::new(libm::cos(ang), libm::sin(ang)) * dist;
                SaddleInput {
                    left,
                    right,
                    h_left: hl,
                    h_right: hr,
                    com: Vector3::new(cx, cy, cz),
                    com_velocity: Vector3::new(vx, vy, vz),
                    mass: 70.0,
                }
            },
        )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn summary_is_evaluate_bit_for_bit(i in posture()) {
        for space in spaces() {
            same(&space, &i)?;
        }
    }

    /// The CoM on the saddle line (y_SS = ±0) and at s0, and the XCoM there too (zero
    /// velocity): the ties and the q = 0 apex of the border search.
    #[test]
    fn summary_on_the_saddle_line_and_at_s0(i in posture(), along in -0.3..0.3_f64) {
        for space in spaces() {
            let f = space.frame(i.left, i.right, i.h_left, i.h_right);
            if let Ok(f) = f {
                for c in [f.origin, f.to_task(Vector2::new(along, 0.0))] {
                    let j = SaddleInput {
                        com: Vector3::new(c.x, c.y, i.com.z),
                        com_velocity: Vector3::zeros(),
                        ..i
                    };
                    same(&space, &j)?;
                }
            }
        }
    }

    #[test]
    fn summary_on_arbitrary_f64(
        v in proptest::collection::vec(
            prop_oneof![
                Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(0.0),
                Just(-0.0), Just(f64::MAX), Just(f64::MIN_POSITIVE), any::<f64>(),
                -2.0..2.0_f64
            ],
            13,
        )
    ) {
        let i = SaddleInput {
            left: Vector2::new(v[0], v[1]),
            right: Vector2::new(v[2], v[3]),
            h_left: v[4],
            h_right: v[5],
            com: Vector3::new(v[6], v[7], v[8]),
            com_velocity: Vector3::new(v[9], v[10], v[11]),
            mass: v[12],
        };
        for space in spaces() {
            same(&space, &i)?;
        }
    }
}

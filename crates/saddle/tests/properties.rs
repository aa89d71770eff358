//! Property tests of the saddle space (DESIGN §9): rigid-motion invariance of the
//! margins, left/right mirror symmetry, TS → SS → TS identity, membership agreeing with
//! the margin's sign, continuity of U across the saddle line, and no panic on any f64.

use nalgebra::{Rotation2, Vector2, Vector3};
use poise_saddle::{
    ComTrajectory, GaitSettings, PotentialStatus, SaddleError, SaddleFrame, SaddleInput,
    SaddleSpace, Side, swing_foot_x,
};
use proptest::prelude::*;

/// Tolerance for geometry that goes through one rotation and back: coordinates are
/// O(1 m), so a few ulps times a few operations stay far below 1e-9 m.
const TOL: f64 = 1e-9;

fn coord() -> impl Strategy<Value = f64> {
    -1.0..1.0_f64
}

/// A posture with feet at least 5 cm apart (well clear of the 1 mm feet-together ε) and
/// legs long enough to matter.
fn posture() -> impl Strategy<Value = SaddleInput> {
    (
        (coord(), coord()),
        (0.05..0.8_f64, -core::f64::consts::PI..core::f64::consts::PI),
        (0.7..1.1_f64, 0.7..1.1_f64),
        (coord(), coord(), 0.5..1.2_f64),
        (-2.0..2.0_f64, -1.0..1.0_f64, -0.5..0.5_f64),
        40.0..120.0_f64,
    )
        .prop_map(
            |((rx, ry), (dist, ang), (hl, hr), (cx, cy, cz), (vx, vy, vz), mass)| {
                let right = Vector2::new(rx * 0.5, ry * 0.5);
                let left = right + Vector2::new(libm::cos(ang), libm::sin(ang)) * dist;
                SaddleInput {
                    left,
                    right,
                    h_left: hl,
                    h_right: hr,
                    com: Vector3::new(cx * 0.6, cy * 0.6, cz),
                    com_velocity: Vector3::new(vx, vy, vz),
                    mass,
                }
            },
        )
}

fn moved(i: &SaddleInput, angle: f64, shift: Vector2<f64>) -> SaddleInput {
    let r = Rotation2::new(angle);
    let p = |q: Vector2<f64>| r * q + shift;
    let c = p(i.com.xy());
    let v = r * i.com_velocity.xy();
    SaddleInput {
        left: p(i.left),
        right: p(i.right),
        com: Vector3::new(c.x, c.y, i.com.z),
        com_velocity: Vector3::new(v.x, v.y, i.com_velocity.z),
        ..*i
    }
}

/// Mirror y → −y, which swaps left and right.
fn mirrored(i: &SaddleInput) -> SaddleInput {
    let m = |q: Vector2<f64>| Vector2::new(q.x, -q.y);
    SaddleInput {
        left: m(i.right),
        right: m(i.left),
        h_left: i.h_right,
        h_right: i.h_left,
        com: Vector3::new(i.com.x, -i.com.y, i.com.z),
        com_velocity: Vector3::new(i.com_velocity.x, -i.com_velocity.y, i.com_velocity.z),
        ..*i
    }
}

fn energy(s: &PotentialStatus) -> Option<f64> {
    s.supported().map(|p| p.energy)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn margins_are_invariant_under_rigid_motion(
        i in posture(), angle in -3.2..3.2_f64, sx in -5.0..5.0_f64, sy in -5.0..5.0_f64
    ) {
        let space = SaddleSpace::default();
        let a = space.evaluate(&i).unwrap();
        let j = moved(&i, angle, Vector2::new(sx, sy));
        let b = space.evaluate(&j).unwrap();
        prop_assert!((a.com_margin.distance - b.com_margin.distance).abs() < TOL);
        prop_assert!((a.xcom_margin.distance - b.xcom_margin.distance).abs() < TOL);
        // SS coordinates are intrinsic, so they agree too (away from the y_SS = 0 tie).
        prop_assert!((a.com_ss - b.com_ss).norm() < TOL);
        // The nearest border point moves with the scene.
        let r = Rotation2::new(angle);
        let moved_nearest = r * a.com_margin.nearest_ts + Vector2::new(sx, sy);
        prop_assert!((moved_nearest - b.com_margin.nearest_ts).norm() < 1e-8);
        if a.com_ss.y.abs() > 1e-9 {
            prop_assert_eq!(a.com_margin.inside, b.com_margin.inside);
            prop_assert_eq!(a.side, b.side);
            if let (Some(ea), Some(eb)) = (energy(&a.potential), energy(&b.potential)) {
                prop_assert!((ea - eb).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn left_right_mirror_symmetry(i in posture()) {
        let space = SaddleSpace::default();
        let a = space.evaluate(&i).unwrap();
        let b = space.evaluate(&mirrored(&i)).unwrap();
        // Mirroring y → −y swaps the legs: s0 mirrors, t ↔ 1 − t, and with
        // u' = (−u_x, u_y), x̂' = (u_y, u_x) = mirror(x̂): x_SS keeps its value, y_SS flips.
        prop_assert!((a.frame.origin.x - b.frame.origin.x).abs() < TOL);
        prop_assert!((a.frame.origin.y + b.frame.origin.y).abs() < TOL);
        prop_assert!((a.frame.t - (1.0 - b.frame.t)).abs() < 1e-9);
        prop_assert!((a.com_ss.x - b.com_ss.x).abs() < TOL);
        prop_assert!((a.com_ss.y + b.com_ss.y).abs() < TOL);
        // Off the y_SS = 0 tie (which eq. 2 and 9 give to the left), sides swap and
        // margins agree.
        let off_tie = |y: f64| y.abs() > 1e-9;
        if off_tie(a.com_ss.y) {
            prop_assert_eq!(a.side, b.side.other());
            prop_assert!((a.com_margin.distance - b.com_margin.distance).abs() < TOL);
        }
        if off_tie(a.xcom_ss.y) {
            prop_assert!((a.xcom_margin.distance - b.xcom_margin.distance).abs() < TOL);
        }
        if !off_tie(a.com_ss.y) {
            return Ok(());
        }
        if let (Some(pa), Some(pb)) = (a.potential.supported(), b.potential.supported()) {
            prop_assert!((pa.energy - pb.energy).abs() < 1e-6);
            prop_assert!((pa.force.x - pb.force.x).abs() < 1e-6);
            prop_assert!((pa.force.y + pb.force.y).abs() < 1e-6);
        }
    }

    #[test]
    fn ts_ss_ts_is_identity(i in posture(), px in -3.0..3.0_f64, py in -3.0..3.0_f64) {
        let f = SaddleFrame::new(i.left, i.right, i.h_left, i.h_right, 1e-3).unwrap();
        let p = Vector2::new(px, py);
        prop_assert!((f.to_task(f.to_saddle(p)) - p).norm() < TOL);
        prop_assert!((f.to_saddle(f.to_task(p)) - p).norm() < TOL);
        prop_assert!((f.to_task_vector(f.to_saddle_vector(p)) - p).norm() < TOL);
        // Rotation preserves length.
        prop_assert!((f.to_saddle_vector(p).norm() - p.norm()).abs() < TOL);
    }

    #[test]
    fn membership_agrees_with_margin_sign(i in posture()) {
        let space = SaddleSpace::default();
        let s = space.evaluate(&i).unwrap();
        // The lean entry point gives the same frame and margins.
        let m = space.margins(&i).unwrap();
        prop_assert_eq!(m.frame, s.frame);
        prop_assert_eq!(m.com, s.com_margin);
        prop_assert_eq!(m.xcom, s.xcom_margin);
        for m in [s.com_margin, s.xcom_margin] {
            let agrees = if m.inside { m.distance >= 0.0 } else { m.distance <= 0.0 };
            prop_assert!(agrees, "inside {} distance {}", m.inside, m.distance);
            // The nearest border point lies on the border: distance 0 from it.
            prop_assert!(s.bos.margin(&s.frame, m.nearest_ss).distance.abs() < 1e-9);
        }
    }

    #[test]
    fn u_is_continuous_across_the_saddle_line(
        i in posture(), h in 0.7..1.1_f64, x_ss in -0.3..0.3_f64
    ) {
        // Equal legs (the case); A.2 makes the heights equal on the line for any
        // legs, which the second half checks.
        for (hl, hr) in [(h, h), (i.h_left, i.h_right)] {
            let f = SaddleFrame::new(i.left, i.right, hl, hr, 1e-3).unwrap();
            let j = SaddleInput { h_left: hl, h_right: hr, ..i };
            let e = 1e-9;
            let above = f.to_task(Vector2::new(x_ss, e));
            let below = f.to_task(Vector2::new(x_ss, -e));
            let at = |c: Vector2<f64>| SaddleInput { com: Vector3::new(c.x, c.y, 0.9), ..j };
            let space = SaddleSpace::default();
            let a = space.evaluate(&at(above)).unwrap();
            let b = space.evaluate(&at(below)).unwrap();
            prop_assert_eq!(a.side, Side::Left);
            prop_assert_eq!(b.side, Side::Right);
            if let (Some(ua), Some(ub)) = (energy(&a.potential), energy(&b.potential)) {
                // |∇U| ≤ M g ρ/h_CoM ≤ M g h/h_CoM (ρ ≤ h, the reach of the leg), so the
                // 2e-9 m step across the line changes U by at most M g h/h_CoM · 2e-9: a
                // jump is anything beyond twice that (plus rounding of U itself). With
                // h_CoM of a few cm (a saddle point far past the feet) that bound is
                // ~1e-4 J, which a flat 1e-4 J tolerance did not allow for. Near the rim
                // (h_CoM tiny) the bound is loose anyway; skip.
                let ha = a.potential.supported().map_or(0.0, |p| p.h_com);
                if ha > 1e-3 {
                    let h = hl.max(hr);
                    let bound = 2.0 * j.mass * 9.80665 * h / ha * (2.0 * e) + 1e-9 * ua.abs();
                    prop_assert!((ua - ub).abs() < bound, "U jumps {} → {} (bound {})", ua, ub, bound);
                }
            }
        }
    }

    #[test]
    fn arbitrary_f64_never_panics(
        v in proptest::collection::vec(
            prop_oneof![
                Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(0.0),
                Just(-0.0), Just(f64::MAX), Just(f64::MIN_POSITIVE), any::<f64>(), -2.0..2.0_f64
            ],
            15,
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
        match SaddleSpace::default().evaluate(&i) {
            Ok(s) => {
                // Whatever is returned is finite.
                prop_assert!(s.frame.origin.iter().all(|x| x.is_finite()));
                prop_assert!(s.frame.lambda.is_finite());
                prop_assert!(s.com_margin.distance.is_finite() && s.xcom_margin.distance.is_finite());
                prop_assert!(s.xcom.iter().all(|x| x.is_finite()));
                if let Some(p) = s.potential.supported() {
                    prop_assert!(p.energy.is_finite() && p.force.iter().all(|x| x.is_finite()));
                }
            }
            Err(e) => {
                // Every error has a message.
                let msg = e.to_string();
                prop_assert!(!msg.is_empty());
            }
        }
        let _ = swing_foot_x(Vector2::new(v[0], v[1]), Vector2::new(v[2], v[3]), v[4], v[5]);
        let _ = SaddleFrame::new(i.left, i.right, v[4], v[5], v[13]);
        let g = GaitSettings { speed: v[0], step_length: v[1], step_width: v[2], leg_length: v[3], ..GaitSettings::default() };
        if let Ok(t) = ComTrajectory::new(g) {
            let _ = t.sample(v[14]);
        }
        let _ = poise_saddle::heel_strike_leg_length(v[0], v[1], v[2]);
        let _ = poise_saddle::lateral_amplitude_eq6_as_printed(v[0], v[1], v[2]);
        let _ = poise_saddle::phase_portrait_limits(v[0], v[1], v[2], v[3]);
    }
}

/// Border points of a BoS found by brute force: points on every circle and line that
/// carries a border piece, kept when `contains` changes within 1e-7 m around them.
/// Independent of the piece enumeration in `support.rs`.
fn brute_border(b: &poise_saddle::BaseOfSupport) -> Vec<Vector2<f64>> {
    let mut cands = Vec::new();
    let steps = 4000;
    for r in [b.r_left, b.r_right] {
        for k in 0..steps {
            let a = k as f64 / steps as f64 * core::f64::consts::TAU;
            cands.push(Vector2::new(r * libm::cos(a), r * libm::sin(a)));
        }
    }
    let span = b.r_left.max(b.r_right);
    for k in 0..=steps {
        let u = -span + 2.0 * span * k as f64 / steps as f64;
        cands.push(Vector2::new(b.heel_to_cop, u));
        cands.push(Vector2::new(-b.heel_to_cop, u));
        cands.push(Vector2::new(u, 0.0));
    }
    let e = 1e-7;
    cands
        .into_iter()
        .filter(|c| {
            let ins = (0..8)
                .map(|k| {
                    let a = k as f64 * core::f64::consts::FRAC_PI_4;
                    b.contains(c + Vector2::new(libm::cos(a), libm::sin(a)) * e)
                })
                .filter(|&x| x)
                .count();
            ins > 0 && ins < 8
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn margin_distance_matches_brute_force(
        i in posture(), dh in 0.02..0.3_f64, qx in -0.6..0.6_f64, qy in -0.6..0.6_f64
    ) {
        let f = SaddleFrame::new(i.left, i.right, i.h_left, i.h_right, 1e-3).unwrap();
        let b = poise_saddle::BaseOfSupport::new(&f, dh);
        let q = Vector2::new(qx, qy);
        let m = b.margin(&f, q);
        let border = brute_border(&b);
        prop_assume!(!border.is_empty());
        let brute = border.iter().map(|c| (c - q).norm()).fold(f64::INFINITY, f64::min);
        // Sampling step ≤ 2π·0.8 m/4000 ≈ 1.3 mm on the circles: the brute-force minimum
        // overestimates by at most half a step squared over the distance, or ~0.7 mm.
        prop_assert!(
            (m.distance.abs() - brute).abs() < 1.5e-3,
            "margin {} vs brute force {}", m.distance, brute
        );
        prop_assert!(m.distance.abs() <= brute + 1e-12, "margin {} > brute {}", m.distance.abs(), brute);
    }
}

#[test]
fn feet_together_and_nan_are_errors_not_nan() {
    let p = Vector2::new(0.3, 0.1);
    let i = SaddleInput {
        left: p,
        right: p,
        h_left: 1.0,
        h_right: 1.0,
        com: Vector3::new(0.3, 0.1, 0.9),
        com_velocity: Vector3::zeros(),
        mass: 70.0,
    };
    let space = SaddleSpace::default();
    assert!(matches!(
        space.evaluate(&i),
        Err(SaddleError::FeetTogether { .. })
    ));
    let j = SaddleInput {
        right: Vector2::new(0.3, -0.1),
        mass: f64::NAN,
        ..i
    };
    assert!(matches!(space.evaluate(&j), Err(SaddleError::NonFinite(_))));
    let j = SaddleInput {
        right: Vector2::new(0.3, -0.1),
        h_left: 0.0,
        ..i
    };
    assert!(matches!(
        space.evaluate(&j),
        Err(SaddleError::NonPositive(_))
    ));
}

#[test]
fn tandem_feet_evaluate_finitely() {
    // Feet one behind the other on the x axis: the slope form of eq. A.4 divides by zero.
    let i = SaddleInput {
        left: Vector2::new(0.6, 0.0),
        right: Vector2::new(0.0, 0.0),
        h_left: 1.0,
        h_right: 1.0,
        com: Vector3::new(0.3, 0.02, 0.95),
        com_velocity: Vector3::new(1.0, 0.0, 0.0),
        mass: 70.0,
    };
    let s = SaddleSpace::default().evaluate(&i).unwrap();
    // y_SS = +x, x_SS = −y: the CoM at (0.3, 0.02) is at SS (−0.02, 0.0); on the left
    // half (y_SS = 0 counts left), r_L = 0.3 > d_h, nearest border x_SS = −0.1: margin 0.08.
    assert!((s.com_ss.x + 0.02).abs() < 1e-12 && s.com_ss.y.abs() < 1e-12);
    assert!((s.com_margin.distance - 0.08).abs() < 1e-12);
}

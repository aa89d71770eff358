//! Whole-engine tests of the SFPE against the forward simulator (the oracle): the
//! pendulum must come to rest upright through each predicted step, and fail through
//! the best step when the SFPE says one step is not enough.
//!
//! "At rest upright" = |θ| < 0.01 rad, |ω| < 0.05 rad/s, |γ| < 0.05 rad/s within 3 s of
//! the impact, and still |θ| < 0.1 rad at 3 s (SimSettings::default()), RK4 at 1 ms.

use nalgebra::{Matrix3, Vector3};
use poise_fpe::*;
use proptest::prelude::*;

fn run(body: &Body, dir_deg: f64, speed: f64) -> (PushScenario, SfpeResult, StepOutcome) {
    let push = Push {
        direction: dir_deg.to_radians(),
        speed,
        detection_angle: 0.1,
    };
    let sc = push_scenario(body, &push, 0.0, STANDARD_GRAVITY).unwrap();
    let r = sfpe(&sc.sip, &sc.detected, &SfpeSettings::default()).unwrap();
    let o = simulate_step(
        &sc.sip,
        &sc.detected,
        r.step.alpha,
        r.step.alpha_z,
        &SimSettings::default(),
    )
    .unwrap();
    (sc, r, o)
}

fn assert_recovers(sc: &PushScenario, r: &SfpeResult, o: &StepOutcome) {
    assert_eq!(r.status, SfpeStatus::OneStep);
    assert!(
        r.max_equation_residual < 1e-9,
        "eq. 21–28 residual {}",
        r.max_equation_residual
    );
    assert!(o.impacted && o.came_to_rest && !o.fell, "{o:?}");
    // The simulator lands where the SFPE said, when it said (free-flight quadrature).
    assert!(
        (o.new_pivot - r.step.landing).norm() < 1e-6,
        "{:?} vs {:?}",
        o.new_pivot,
        r.step.landing
    );
    assert!((o.impact_time - r.step.time_to_impact).abs() < 2e-3);
    assert!(r.step.energy_loss >= 0.0 && r.step.impulse.z > 0.0);
    assert!(sc.detected.theta >= 0.1 && sc.detected.theta < 0.11);
}

#[test]
fn section6_push_at_20_degrees_uses_model_a_and_recovers() {
    let (sc, r, o) = run(&Body::default(), 20.0, 0.5);
    assert_eq!(sc.model, RecoveryModel::Forward);
    assert_recovers(&sc, &r, &o);
    // Lands in the direction of the push (within a few degrees).
    let dir = r.step.landing.y.atan2(r.step.landing.x).to_degrees();
    assert!((dir - 20.0).abs() < 3.0, "{dir}");
}

#[test]
fn section6_push_at_110_degrees_uses_model_b_and_recovers() {
    let (sc, r, o) = run(&Body::default(), 110.0, 0.5);
    assert_eq!(sc.model, RecoveryModel::Left);
    assert_recovers(&sc, &r, &o);
}

#[test]
fn too_strong_a_push_is_reported_and_the_best_step_fails() {
    let (sc, r, o) = run(&Body::default(), 30.0, 2.0);
    assert_eq!(r.status, SfpeStatus::BeyondStepBound);
    assert!(
        (r.step.step_length - 0.9).abs() < 1e-9,
        "best step is the longest allowed"
    );
    // Eq. 27 fails on the high side: more than m g L is left after the longest step.
    assert!(r.step.energy_after > sc.sip.upright_energy());
    assert!(o.impacted && !o.came_to_rest && o.fell, "{o:?}");
}

#[test]
fn too_little_energy_is_reported_and_the_best_step_fails() {
    // Falling slowly from 0.1 rad: T₀ = m g L cos 0.1 + ½ M ω² < m g L, so no step of a
    // leg of length L can bring it upright (eq. 27 unsatisfiable).
    let body = Body::default();
    let sip = Sip::new(body.mass, body.com_height, body.inertia, STANDARD_GRAVITY).unwrap();
    let st = SipState {
        theta_z: 0.0,
        theta: 0.1,
        gamma: 0.0,
        omega: 0.02,
    };
    assert!(sip.total_energy(&st) < sip.upright_energy());
    let r = sfpe(&sip, &st, &SfpeSettings::default()).unwrap();
    assert_eq!(r.status, SfpeStatus::EnergyShort);
    let o = simulate_step(
        &sip,
        &st,
        r.step.alpha,
        r.step.alpha_z,
        &SimSettings::default(),
    )
    .unwrap();
    assert!(o.impacted && !o.came_to_rest, "{o:?}");
}

#[test]
fn off_diagonal_inertia_changes_the_answer_and_stays_verified() {
    // Fig. 4: fictitious I₁₂, I₂₃ ≠ 0 on the §6 model-(b) case.
    let plain = Body::default();
    let mut skew = plain;
    for (i, j, v) in [(0, 1, 1.5), (1, 2, 2.0)] {
        skew.inertia[(i, j)] = v;
        skew.inertia[(j, i)] = v;
    }
    let (sc0, r0, o0) = run(&plain, 110.0, 0.5);
    let (sc1, r1, o1) = run(&skew, 110.0, 0.5);
    assert_recovers(&sc0, &r0, &o0);
    assert_recovers(&sc1, &r1, &o1);
    assert!(
        (r1.step.alpha_z - r0.step.alpha_z).abs() > 5e-3,
        "{} vs {}",
        r1.step.alpha_z,
        r0.step.alpha_z
    );
    assert!((r1.step.landing - r0.step.landing).norm() > 5e-3);
    // γ is zero at the balance point but not right after the impact (§6, fig. 4).
    assert!(r1.step.post.gamma.abs() > 1e-3);
}

#[test]
fn capture_point_and_sfpe_agree_in_the_lipm_limit() {
    // A point mass (I = 0) at small angles: the SFPE landing point equals the LIPM
    // capture point of the pre-impact state, to a relative error below θ⁻² (the
    // small-angle terms neglected by the LIPM are of relative order θ²).
    let sip = Sip::new(75.0, 1.0, Matrix3::zeros(), 9.81).unwrap();
    for &(th, v) in &[(0.005, 0.02), (0.01, 0.05), (0.02, 0.1)] {
        let st = SipState {
            theta_z: 0.4,
            theta: th,
            gamma: 0.0,
            omega: f64::sqrt(v * v + 9.81 * th * th),
        };
        let r = sfpe(&sip, &st, &SfpeSettings::default()).unwrap();
        assert_eq!(r.status, SfpeStatus::OneStep);
        let g = sip.cog(r.step.pre.theta_z, r.step.pre.theta);
        let (xi, _) = capture_point(&g, &sip.cog_velocity(&r.step.pre), 0.0, 9.81).unwrap();
        let rel = (r.step.landing.xy() - xi).norm() / xi.norm();
        let th2 = r.step.pre.theta * r.step.pre.theta;
        assert!(
            rel < th2,
            "θ⁻ = {}: relative difference {rel}",
            r.step.pre.theta
        );
    }
}

#[test]
fn zero_velocity_upright_needs_no_step() {
    let body = Body::default();
    let sip = Sip::new(body.mass, 1.0, body.inertia, 9.81).unwrap();
    let r = sfpe(&sip, &SipState::default(), &SfpeSettings::default()).unwrap();
    assert_eq!(r.status, SfpeStatus::NoStepNeeded);
    let adv = StepAdvisor::new(body, StepSettings::default()).unwrap();
    let a = adv
        .assess(&StepInput {
            pivot: Vector3::zeros(),
            com: Vector3::new(0.0, 0.0, 0.98),
            com_velocity: Vector3::zeros(),
            heading: 0.0,
        })
        .unwrap();
    assert_eq!(a.requirement, StepRequirement::NotRequired);
}

#[test]
fn a_cog_moving_over_the_pivot_is_flown_on_then_solved() {
    // COG 0.1 m behind the ankle moving forward at 0.6 m/s (mid-stance of a walk): the
    // SFPE first flies it over the top, then places the step ahead.
    let body = Body::default();
    let cog = Vector3::new(-0.1, 0.0, 0.97);
    let v = Vector3::new(0.6, 0.0, 0.0);
    let f = sip_from_cog(&body, &cog, &v, 0.0, STANDARD_GRAVITY, true).unwrap();
    assert!(f.state.omega < 0.0);
    let r = sfpe(&f.sip, &f.state, &SfpeSettings::default()).unwrap();
    assert_eq!(r.status, SfpeStatus::OneStep);
    assert!(r.step.landing.x > 0.2, "{:?}", r.step.landing);
    // Oracle: the same configuration with a signed tilt (θ_z = 0, θ < 0), simulated.
    let flip = |i: &Matrix3<f64>| inertia_in_leg_frame(i, core::f64::consts::PI);
    let sip = Sip {
        inertia: flip(&f.sip.inertia),
        ..f.sip
    };
    let st = SipState {
        theta_z: f.state.theta_z - core::f64::consts::PI,
        theta: -f.state.theta,
        gamma: f.state.gamma,
        omega: -f.state.omega,
    };
    let o = simulate_step(
        &sip,
        &st,
        r.step.alpha,
        r.step.alpha_z,
        &SimSettings::default(),
    )
    .unwrap();
    assert!(o.came_to_rest, "{o:?}");
    assert!(
        (o.new_pivot - r.step.landing).norm() < 1e-4,
        "{:?} vs {:?}",
        o.new_pivot,
        r.step.landing
    );
    assert!((o.impact_time - r.step.time_to_impact).abs() < 0.02);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, .. ProptestConfig::default() })]

    #[test]
    fn sweep_of_push_directions_and_speeds(dir in 0.0_f64..360.0, speed in 0.15_f64..2.2) {
        let (sc, r, o) = run(&Body::default(), dir, speed);
        match r.status {
            SfpeStatus::OneStep => assert_recovers(&sc, &r, &o),
            // At the very border (energy excess after the longest step below 1e-4 mgL)
            // the best step fails too slowly for a 3 s horizon to see it.
            SfpeStatus::BeyondStepBound => {
                let excess = (r.step.energy_after - sc.sip.upright_energy()) / sc.sip.upright_energy();
                prop_assert!(excess > 0.0);
                prop_assert!(!o.came_to_rest || excess < 1e-4, "best step must fail: excess {excess}, {o:?}");
            }
            other => prop_assert!(false, "unexpected status {other:?} at {dir}° {speed} m/s"),
        }
    }

    #[test]
    fn random_cog_states_agree_with_the_simulator(a in 0.0_f64..core::f64::consts::TAU, b in 0.0_f64..core::f64::consts::TAU, off in 0.0_f64..0.15, v in 0.0_f64..1.5) {
        // Any COG state falling away from its pivot, tangential components included:
        // "one step" ⇔ the simulator comes to rest on it; otherwise its best step fails.
        let body = Body::default();
        let cog = Vector3::new(off * a.cos(), off * a.sin(), 0.96);
        let vel = Vector3::new(v * b.cos(), v * b.sin(), 0.0);
        let f = sip_from_cog(&body, &cog, &vel, 0.0, STANDARD_GRAVITY, true).unwrap();
        prop_assume!(f.state.omega >= 0.0 && f.state.theta > 0.0);
        let r = sfpe(&f.sip, &f.state, &SfpeSettings::default()).unwrap();
        let o = simulate_step(&f.sip, &f.state, r.step.alpha, r.step.alpha_z, &SimSettings::default()).unwrap();
        let excess = ((r.step.energy_after - f.sip.upright_energy()) / f.sip.upright_energy()).abs();
        prop_assert!(o.came_to_rest == (r.status == SfpeStatus::OneStep) || excess < 1e-4, "{:?} vs {o:?}", r.status);
    }

    #[test]
    fn the_advisor_never_panics(x in prop::num::f64::ANY, y in -1.0_f64..1.0, z in prop::num::f64::ANY, vx in prop::num::f64::ANY, vy in -3.0_f64..3.0) {
        let adv = StepAdvisor::new(Body::default(), StepSettings::default()).unwrap();
        let _ = adv.assess(&StepInput { pivot: Vector3::zeros(), com: Vector3::new(x, y, z), com_velocity: Vector3::new(vx, vy, 0.0), heading: 0.0 });
    }
}

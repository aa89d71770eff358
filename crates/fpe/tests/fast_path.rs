//! The session-3 solver against the formulation it replaced (`sfpe_reference`: the
//! approach flown by RK4, the bounded LM alone) on a synthetic walk, and the warm start
//! against the cold one:
//! - falling away (ω ≥ 0, no approach): Newton–Broyden and the LM find the same root to
//!   the solver's tolerance, with the same statuses — except where eq. 27–28 have two
//!   roots in the box (a spinning COG), where each may find another one: both verified;
//! - approaching (ω < 0): the closed-form flight against RK4 with 0.1 ms steps — the same
//!   statuses, landing points within 1 mm (the 20 ms RK4 of sessions 1–2 was off by up
//!   to 1 cm here);
//! - warm (one hint along the walk) against cold: the same statuses and roots.

#[path = "../benches/common/walk.rs"]
mod walk;

use poise_fpe::*;

fn sip_states(n: usize) -> Vec<(SipFromCog, SfpeSettings)> {
    let adv = walk::advisor(70.0, 1.70);
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    walk::synthetic(n, 0.01)
        .iter()
        .filter_map(|w| {
            let rel = w.input.com - w.input.pivot;
            let v = w.input.com_velocity;
            sip_from_cog(&adv.body, &rel, &v, w.input.heading, STANDARD_GRAVITY, true).ok()
        })
        .map(|f| (f, s))
        .collect()
}

/// Seeded COG states falling away from the pivot (offset ≤ 0.15 m, speed ≤ 1.5 m/s in
/// any direction), the advisor's body and settings.
fn falling_states(n: usize) -> Vec<(SipFromCog, SfpeSettings)> {
    let adv = walk::advisor(70.0, 1.70);
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    let mut next = walk::uniform(0x5eed);
    let mut out = Vec::new();
    while out.len() < n {
        let (a, b, off, v) = (next() * 6.3, next() * 6.3, 0.15 * next(), 1.5 * next());
        let cog = nalgebra::Vector3::new(off * a.cos(), off * a.sin(), 0.95);
        let vel = nalgebra::Vector3::new(v * b.cos(), v * b.sin(), 0.0);
        if let Ok(f) = sip_from_cog(&adv.body, &cog, &vel, 0.0, STANDARD_GRAVITY, true)
            && f.state.omega >= 0.0
        {
            out.push((f, s));
        }
    }
    out
}

/// Where the two solvers land on different roots (a spinning COG: eq. 27–28 then have
/// two in the box, α_z of either sign), both must be roots — the equations hold and the
/// simulator (RK4, 1 ms, from the state itself) comes to rest on each.
fn both_recover(f: &SipFromCog, a: &SfpeResult, b: &SfpeResult) {
    for r in [a, b] {
        assert!(r.max_equation_residual < 1e-9, "{:?}: {r:?}", f.state);
        let (sip, st) = signed(f);
        let o = simulate_step(
            &sip,
            &st,
            r.step.alpha,
            r.step.alpha_z,
            &SimSettings::default(),
        )
        .unwrap();
        assert!(o.came_to_rest, "{:?}: {:?} fails: {o:?}", f.state, r.step);
    }
}

/// Where the fall begins (the simulator holds the swing foot from its start, so it starts
/// there): an approaching COG (ω < 0) flown on by RK4 at 0.1 ms until θ ω > 0, then
/// re-expressed with θ ≥ 0 (θ_z + π, the inertia yawed by π) if it went over the top.
fn signed(f: &SipFromCog) -> (Sip, SipState) {
    let mut st = f.state;
    for _ in 0..15_000 {
        if st.omega >= 0.0 || st.theta * st.omega > 0.0 {
            break;
        }
        st = rk4(&f.sip, &st, 1e-4);
    }
    if st.theta >= 0.0 {
        return (f.sip, st);
    }
    let pi = core::f64::consts::PI;
    let sip = Sip {
        inertia: inertia_in_leg_frame(&f.sip.inertia, pi),
        ..f.sip
    };
    let st = SipState {
        theta_z: st.theta_z + pi,
        theta: -st.theta,
        gamma: st.gamma,
        omega: -st.omega,
    };
    (sip, st)
}

#[test]
fn newton_finds_the_lm_root_when_falling_away() {
    let (mut compared, mut two_roots) = (0, 0);
    for (f, s) in falling_states(1500) {
        let new = sfpe(&f.sip, &f.state, &s).unwrap();
        let old = sfpe_reference(&f.sip, &f.state, &s, 0.02).unwrap();
        assert_eq!(new.status, old.status, "{:?}", f.state);
        if new.status == SfpeStatus::OneStep {
            let d = (new.step.landing - old.step.landing).norm();
            if d > 1e-9 {
                two_roots += 1;
                both_recover(&f, &new, &old);
                continue;
            }
            // r ≤ 1e-11 at both, |J⁻¹| = O(1): the roots agree to ~1e-10 rad.
            assert!(
                (new.step.alpha - old.step.alpha).abs() < 1e-9,
                "{:?}",
                f.state
            );
            assert!((new.step.alpha_z - old.step.alpha_z).abs() < 1e-9);
            assert!((new.step.landing - old.step.landing).norm() < 1e-9);
            assert!(new.max_equation_residual < 1e-9);
            compared += 1;
        }
    }
    assert!(
        compared > 100 && two_roots * 50 < compared,
        "{compared} {two_roots}"
    );
}

#[test]
fn closed_form_approach_agrees_with_fine_rk4() {
    let (mut compared, mut two_roots) = (0, 0);
    // Every 7th sample of the walk that approaches its pivot (RK4 at 0.1 ms is slow).
    for (f, s) in sip_states(1500).into_iter().step_by(7) {
        if f.state.omega >= 0.0 {
            continue;
        }
        let new = sfpe(&f.sip, &f.state, &s).unwrap();
        let fine = sfpe_reference(&f.sip, &f.state, &s, 1e-4).unwrap();
        // EnergyShort and NoConvergence both hand the verdict to the planar FPE; which
        // of the two the LM reports at the border of eq. 27 is not stable under the
        // flight's last digits, so only the verdict-changing statuses must agree.
        let key = |st: SfpeStatus| match st {
            SfpeStatus::EnergyShort | SfpeStatus::NoConvergence => SfpeStatus::NoConvergence,
            st => st,
        };
        assert_eq!(key(new.status), key(fine.status), "{:?}", f.state);
        if new.status == SfpeStatus::OneStep {
            let d = (new.step.landing - fine.step.landing).norm();
            if d > 1e-3 {
                two_roots += 1;
                both_recover(&f, &new, &fine);
                continue;
            }
            assert!(d < 1e-3, "{:?}: landing off by {d} m", f.state);
            assert!((new.step.time_to_impact - fine.step.time_to_impact).abs() < 2e-4);
            compared += 1;
        }
    }
    assert!(
        compared > 20 && two_roots * 20 < compared,
        "{compared} {two_roots}"
    );
}

#[test]
fn warm_start_finds_the_cold_root() {
    let adv = walk::advisor(70.0, 1.70);
    let mut hint = SfpeHint::default();
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    let mut warm_roots = 0;
    for w in walk::synthetic(1500, 0.01) {
        let rel = w.input.com - w.input.pivot;
        let v = w.input.com_velocity;
        let Ok(f) = sip_from_cog(&adv.body, &rel, &v, w.input.heading, STANDARD_GRAVITY, true)
        else {
            continue;
        };
        let had = hint.root().is_some();
        let cold = sfpe(&f.sip, &f.state, &s).unwrap();
        let warm = sfpe_warm(&f.sip, &f.state, &s, &mut hint).unwrap();
        assert_eq!(cold.status, warm.status, "{:?}", f.state);
        if cold.status == SfpeStatus::OneStep {
            assert!((cold.step.landing - warm.step.landing).norm() < 1e-9);
            assert!((cold.step.alpha - warm.step.alpha).abs() < 1e-9);
            warm_roots += usize::from(had);
        }
        // The advisor's warm requirement is its cold one.
        let mut h2 = hint;
        let a = adv.requirement(&w.input).unwrap();
        let b = adv.requirement_warm(&w.input, &mut h2).unwrap();
        match (a, b) {
            (
                StepRequirement::Step { location: p, .. },
                StepRequirement::Step { location: q, .. },
            ) => assert!((p - q).norm() < 1e-9),
            (a, b) => assert_eq!(a, b),
        }
    }
    assert!(warm_roots > 500, "{warm_roots}");
}

#[test]
fn beyond_step_bound_from_the_bracket_agrees_with_the_lm() {
    // r₂₇(α_lim, 0) > 0 used to send the LM off from α_lim; now BeyondStepBound is read
    // off the bracket when r₂₇ > 0 also at α_z = ±α_z,max and where eq. 28 vanishes to
    // first order. These eight states (of 50 000) have r₂₇(α_lim, 0) > 0 and r₂₇ > 0 at
    // ±α_z,max, yet a root at α ≈ α_lim − 0.002, |α_z| ≈ 0.1 (the LM finds it in 4
    // iterations): they must stay OneStep.
    let adv = walk::advisor(70.0, 1.70);
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    let inputs: Vec<StepInput> = walk::random_states(48_118)
        .into_iter()
        .map(|w| w.input)
        .collect();
    let sip_of = |w: &StepInput| {
        sip_from_cog(
            &adv.body,
            &(w.com - w.pivot),
            &w.com_velocity,
            w.heading,
            STANDARD_GRAVITY,
            true,
        )
    };
    for n in [20637, 36228, 37133, 40549, 41997, 44543, 47931, 48117] {
        let f = sip_of(&inputs[n]).unwrap();
        let r = sfpe(&f.sip, &f.state, &s).unwrap();
        assert_eq!(r.status, SfpeStatus::OneStep, "state {n}");
        assert!(r.step.alpha > s.alpha_limit(f.sip.length) - 0.01 && r.step.alpha_z.abs() > 0.05);
        assert!(r.max_equation_residual < 1e-9);
    }
    // And on the first 4 000 falling away (where the reference is the LM alone): the
    // same statuses, BeyondStepBound included.
    let mut beyond = 0;
    for w in &inputs[..4000] {
        let Ok(f) = sip_of(w) else { continue };
        if f.state.omega < 0.0 {
            continue;
        }
        let new = sfpe(&f.sip, &f.state, &s).unwrap();
        let old = sfpe_reference(&f.sip, &f.state, &s, 0.02).unwrap();
        assert_eq!(new.status, old.status, "{:?}", f.state);
        beyond += usize::from(new.status == SfpeStatus::BeyondStepBound);
    }
    assert!(beyond > 100, "{beyond}");
}

#[test]
fn too_little_energy_for_any_step_is_never_one_step_or_beyond() {
    // The verdict path (`requirement`) names EnergyShort without solving when T₀ < m g L
    // (by 2·tol) and the earliest step is within the bound: no step satisfies eq. 27
    // then, so the full solve can only end in a planar-FPE status too. Checked on the random states (approaching ones included,
    // where the bound is taken before the flight to the fall), and the verdict against
    // `assess`'s, which runs the full solve.
    let adv = walk::advisor(70.0, 1.70);
    let mut s = adv.settings.sfpe;
    s.max_step_length = adv.settings.capture.max_step_length;
    let tol = s.lm.tolerance;
    let (mut short, mut approaching) = (0, 0);
    for w in walk::random_states(6000).iter().map(|r| &r.input) {
        let rel = w.com - w.pivot;
        let Ok(f) = sip_from_cog(
            &adv.body,
            &rel,
            &w.com_velocity,
            w.heading,
            STANDARD_GRAVITY,
            true,
        ) else {
            continue;
        };
        if f.sip.total_energy(&f.state) >= f.sip.upright_energy() * (1.0 - 2.0 * tol) {
            continue;
        }
        let verdict = adv.assess(w).map(|a| a.requirement);
        assert_eq!(format!("{verdict:?}"), format!("{:?}", adv.requirement(w)));
        if 2.0 * f.state.theta >= s.alpha_limit(f.sip.length) - 0.05 {
            continue; // the earliest step may be beyond the bound: BeyondStepBound
        }
        short += 1;
        approaching += usize::from(f.state.omega < 0.0);
        let full = sfpe(&f.sip, &f.state, &s).unwrap();
        assert!(
            !matches!(
                full.status,
                SfpeStatus::OneStep | SfpeStatus::BeyondStepBound
            ),
            "{:?}: {:?}",
            f.state,
            full.status
        );
    }
    assert!(short > 1000 && approaching > 300, "{short} {approaching}");
}

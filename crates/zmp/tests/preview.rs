//! Preview gains against an independent computation, and the closed-loop reference walk.

mod common;

use nalgebra::{Matrix4, RowVector4, Vector2, Vector4};
use poise_zmp::{PreviewController, PreviewSettings, ZmpError, solve_gains};

/// Independent gains: augmented matrices built here from Kajita 2003 by hand, P by
/// iterating the Riccati *difference* equation from P = Q̃ until it stops changing
/// (not doubling), preview gains by explicit powers G_p(j) = −S B̃ᵀ (A_cᵀ)^{j−1} P Ĩ.
fn reference_gains(s: &PreviewSettings, n: usize) -> (f64, [f64; 3], Vec<f64>) {
    let t = s.dt;
    let k = s.z_c / s.g;
    // CA = [1, T, T²/2 − z_c/g], CB = T³/6 − (z_c/g) T.
    let ca = [1.0, t, t * t / 2.0 - k];
    let cb = t * t * t / 6.0 - k * t;
    #[rustfmt::skip]
    let a = Matrix4::new(
        1.0, ca[0], ca[1], ca[2],
        0.0, 1.0, t, t * t / 2.0,
        0.0, 0.0, 1.0, t,
        0.0, 0.0, 0.0, 1.0,
    );
    let b = Vector4::new(cb, t * t * t / 6.0, t * t / 2.0, t);
    let mut q = Matrix4::zeros();
    q[(0, 0)] = s.q_e;
    let mut p = q;
    for it in 0..2_000_000 {
        let pb = p * b;
        let next = q + a.transpose() * p * a
            - (a.transpose() * pb) * (pb.transpose() * a) / (s.r + b.dot(&pb));
        let change = (next - p).norm() / next.norm();
        p = (next + next.transpose()) * 0.5;
        if change < 1e-15 {
            eprintln!("riccati difference equation converged after {it} iterations");
            break;
        }
    }
    let pb = p * b;
    let sc = 1.0 / (s.r + b.dot(&pb));
    let gi = sc * pb[0];
    let bp: RowVector4<f64> = pb.transpose();
    let gx4 = bp * a * sc; // F̃ = Ã's last three columns
    let gx = [gx4[1], gx4[2], gx4[3]];
    let ac = a - b * (bp * a) * sc;
    let i_vec = Vector4::new(1.0, 0.0, 0.0, 0.0);
    let mut gp = Vec::with_capacity(n);
    let mut power = Matrix4::identity(); // (A_cᵀ)^{j−1}
    for _ in 0..n {
        gp.push(-sc * (b.transpose() * power * p * i_vec)[0]);
        power *= ac.transpose();
    }
    (gi, gx, gp)
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[test]
fn gains_match_riccati_difference_iteration() {
    let s = common::reference_settings();
    let mut gp = vec![0.0; 320];
    let fb = solve_gains(&s, &mut gp).unwrap();
    let (gi, gx, gp_ref) = reference_gains(&s, 320);
    eprintln!("gi {} vs {gi}; gx {:?} vs {gx:?}", fb.gi, fb.gx);
    assert!(rel(fb.gi, gi) < 1e-6, "gi");
    for (i, (a, b)) in fb.gx.iter().zip(&gx).enumerate() {
        assert!(rel(*a, *b) < 1e-6, "gx[{i}]");
    }
    let scale = gp_ref.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for (j, (a, b)) in gp.iter().zip(&gp_ref).enumerate() {
        assert!((a - b).abs() < 1e-6 * scale, "gp[{j}] {a} vs {b}");
    }
}

#[test]
fn preview_gains_sum_towards_minus_gx0() {
    let s = common::reference_settings();
    let mut last = f64::INFINITY;
    for n in [40usize, 80, 160, 320, 640, 1280] {
        let mut gp = vec![0.0; n];
        let fb = solve_gains(&s, &mut gp).unwrap();
        let sum: f64 = gp.iter().sum();
        let gap = (sum + fb.gx[0]).abs() / fb.gx[0].abs();
        eprintln!(
            "N_L = {n}: Σ G_p = {sum}, −G_x[0] = {}, relative gap {gap:.3e}",
            -fb.gx[0]
        );
        assert!(gap <= last + 1e-12, "gap must shrink with N_L");
        last = gap;
    }
    assert!(
        last < 1e-8,
        "at N_L = 1280 the sum equals −G_x[0] to 1e-8: {last}"
    );
}

#[test]
fn settings_are_validated_by_name() {
    let bad = |f: fn(&mut PreviewSettings)| {
        let mut s = PreviewSettings::default();
        f(&mut s);
        solve_gains(&s, &mut [0.0; 4]).unwrap_err()
    };
    assert_eq!(
        bad(|s| s.dt = 0.0),
        ZmpError::InvalidSetting { field: "dt" }
    );
    assert_eq!(
        bad(|s| s.z_c = -1.0),
        ZmpError::InvalidSetting { field: "z_c" }
    );
    assert_eq!(
        bad(|s| s.g = f64::NAN),
        ZmpError::InvalidSetting { field: "g" }
    );
    assert_eq!(bad(|s| s.r = 0.0), ZmpError::InvalidSetting { field: "r" });
    assert_eq!(
        bad(|s| s.q_e = 0.0),
        ZmpError::InvalidSetting { field: "q_e" }
    );
    assert_eq!(
        bad(|s| s.q_x[(0, 1)] = 1.0),
        ZmpError::InvalidSetting { field: "q_x" }
    );
    assert_eq!(
        bad(|s| s.q_x[(0, 0)] = -1.0),
        ZmpError::InvalidSetting { field: "q_x" }
    );
    assert_eq!(
        bad(|s| s.riccati.max_iterations = 0),
        ZmpError::InvalidSetting {
            field: "max_iterations"
        }
    );
    // Too few doubling steps: an error, not garbage gains.
    assert!(matches!(
        bad(|s| s.riccati.max_iterations = 2),
        ZmpError::NotConverged { .. }
    ));
}

struct Run {
    max_err_after: [f64; 2],
    max_err_start: [f64; 2],
    com_drift_start: f64,
}

fn simulate() -> Run {
    let steps = common::reference_steps();
    let plan = common::reference_plan(&steps);
    let s = common::reference_settings();
    let start = plan.zmp_at(0.0);
    let mut ctl = Box::new(PreviewController::<320>::new(&s, start).unwrap());
    let mut stream = plan.stream(s.dt);
    assert_eq!(ctl.prime(&mut stream), 321);
    let n = plan.sample_count(s.dt).unwrap();
    let mut run = Run {
        max_err_after: [0.0; 2],
        max_err_start: [0.0; 2],
        com_drift_start: 0.0,
    };
    for k in 0..n {
        let out = ctl.step(stream.next().unwrap()).unwrap();
        let t = k as f64 * s.dt;
        let e = out.zmp - out.zmp_ref;
        if t >= 0.5 {
            run.max_err_after[0] = run.max_err_after[0].max(e.x.abs());
            run.max_err_after[1] = run.max_err_after[1].max(e.y.abs());
        } else {
            run.max_err_start[0] = run.max_err_start[0].max(e.x.abs());
            run.max_err_start[1] = run.max_err_start[1].max(e.y.abs());
        }
        if t < 0.39 {
            run.com_drift_start = run.com_drift_start.max((out.com - start).norm());
        }
    }
    run
}

#[test]
fn closed_loop_reference_walk_tracks_within_10_mm() {
    let run = simulate();
    eprintln!(
        "max |e| after 0.5 s: x {:.3} mm, y {:.3} mm; first 0.5 s: x {:.2e} m, y {:.2e} m; CoM drift first 0.3 s {:.2e} m",
        run.max_err_after[0] * 1e3,
        run.max_err_after[1] * 1e3,
        run.max_err_start[0],
        run.max_err_start[1],
        run.com_drift_start
    );
    assert!(run.max_err_after[0] <= 0.010 && run.max_err_after[1] <= 0.010);
}

#[test]
fn no_start_up_transient_when_the_stand_covers_the_preview() {
    let run = simulate();
    // The controller starts at equilibrium and sees only the stand for the first
    // 0.4 s (2.0 s stand − 1.6 s preview): nothing moves; then it starts smoothly (the ZMP
    // leans 0.6 mm away to launch the CoM), so the first 0.5 s stay within 1 mm.
    eprintln!(
        "first 0.5 s: {:?} m; CoM drift before 0.39 s {:e} m",
        run.max_err_start, run.com_drift_start
    );
    assert!(run.com_drift_start < 1e-12);
    assert!(run.max_err_start[0] < 1e-3 && run.max_err_start[1] < 1e-3);
}

#[test]
fn plan_ahead_can_change_on_any_tick_and_bad_numbers_are_refused() {
    let s = common::reference_settings();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, Vector2::zeros()).unwrap());
    // Rewrite the reference 100 samples ahead: the controller reacts this very tick.
    let quiet = ctl.clone().step(Vector2::zeros()).unwrap();
    ctl.set_preview(100, Vector2::new(0.1, 0.0)).unwrap();
    assert_eq!(ctl.preview(100), Some(Vector2::new(0.1, 0.0)));
    let moved = ctl.step(Vector2::zeros()).unwrap();
    assert!(quiet.jerk.x == 0.0 && moved.jerk.x != 0.0);
    // After one step that sample is 99 ahead.
    assert_eq!(ctl.preview(99), Some(Vector2::new(0.1, 0.0)));
    assert!(ctl.set_preview(321, Vector2::zeros()).is_err());
    assert!(ctl.preview(321).is_none());
    let before = ctl.state();
    assert!(ctl.step(Vector2::new(f64::NAN, 0.0)).is_err());
    assert!(ctl.step(Vector2::new(0.0, f64::INFINITY)).is_err());
    assert_eq!(ctl.state(), before);
    assert!(ctl.set_preview(3, Vector2::new(f64::NAN, 0.0)).is_err());
}

#[test]
fn com_height_change_re_solves_the_gains() {
    let s = common::reference_settings();
    let mut ctl = Box::new(PreviewController::<320>::new(&s, Vector2::zeros()).unwrap());
    let g_before = ctl.gains().feedback.gx;
    ctl.set_com_height(0.9).unwrap();
    assert_eq!(ctl.gains().settings.z_c, 0.9);
    assert_ne!(ctl.gains().feedback.gx, g_before);
    assert!(ctl.set_com_height(-1.0).is_err());
    assert_eq!(
        ctl.gains().settings.z_c,
        0.9,
        "failed re-solve keeps the old gains"
    );
}

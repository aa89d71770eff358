//! Cart-table, footstep plan and gait-event formulas against values worked by hand.

mod common;

use nalgebra::Vector2;
use poise_zmp::plan::Phase;
use poise_zmp::{CartTable, EventStep, Omega0, PolySegment, ZmpError, sample_event_steps};

#[test]
fn cart_table_by_hand() {
    // z_c = 0.8, g = 9.8: p = x − (0.8/9.8) ẍ; x = 0.1, ẍ = 0.49 → p = 0.1 − 0.04 = 0.06.
    let ct = CartTable { z_c: 0.8, g: 9.8 };
    assert!((ct.zmp(0.1, 0.49) - 0.06).abs() < 1e-15);
    // Eq. 3.24: the moment about the true ZMP is zero; about x itself it is −m ẍ z_c.
    assert!(ct.zmp_torque(60.0, 0.1, 0.06, 0.49).abs() < 1e-12);
    assert!((ct.zmp_torque(60.0, 0.1, 0.1, 0.49) + 60.0 * 0.49 * 0.8).abs() < 1e-12);
    // Discrete model: one step of jerk u = 6 from rest, T = 0.1: x = uT³/6 = 0.001,
    // ẋ = uT²/2 = 0.03, ẍ = uT = 0.6.
    let d = ct.discrete(0.1).unwrap();
    let x = d.a * nalgebra::Vector3::zeros() + d.b * 6.0;
    assert!((x - nalgebra::Vector3::new(0.001, 0.03, 0.6)).norm() < 1e-14);
    assert!((d.c[2] + 0.8 / 9.8).abs() < 1e-15);
    assert_eq!(
        ct.discrete(0.0).unwrap_err(),
        ZmpError::InvalidSetting { field: "dt" }
    );
    assert_eq!(
        CartTable {
            z_c: f64::NAN,
            g: 9.8
        }
        .discrete(0.1)
        .unwrap_err(),
        ZmpError::InvalidSetting { field: "z_c" }
    );
}

#[test]
fn footstep_plan_by_hand() {
    let steps = common::reference_steps();
    let plan = common::reference_plan(&steps);
    // 2.0 stand + 10 × (0.1 + 0.7) + 0.1 + 2.0 = 12.1 s.
    assert!((plan.duration() - 12.1).abs() < 1e-12);
    // Stand: midway between (0, −0.1) and (0, 0.1).
    assert_eq!(plan.zmp_at(1.0), Vector2::new(0.0, 0.0));
    assert_eq!(plan.phase_at(1.0), Phase::Stand);
    // Halfway through the first transfer (t = 2.05) onto footstep 1 at (0, 0.1).
    assert!((plan.zmp_at(2.05) - Vector2::new(0.0, 0.05)).norm() < 1e-12);
    assert_eq!(plan.phase_at(2.05), Phase::DoubleSupport { to: 1 });
    // Single support on footstep 2 = (0.3, −0.1) during [2.9, 3.6).
    assert_eq!(plan.zmp_at(3.0), Vector2::new(0.3, -0.1));
    assert_eq!(plan.phase_at(3.0), Phase::SingleSupport { support: 2 });
    assert_eq!(plan.contacts_at(3.0).1, 1);
    // Final stand midway between footsteps 10 (2.7, 0.1)... and 11 (3.0, −0.1).
    let end = plan.zmp_at(20.0);
    assert!((end - Vector2::new(2.85, 0.0)).norm() < 1e-12);
    // Knots agree with zmp_at, and segments reproduce it.
    for k in 0..plan.knot_count() {
        let (t, p) = plan.knot(k).unwrap();
        assert!((plan.zmp_at(t + 1e-12) - p).norm() < 1e-9, "knot {k}");
    }
    let mut segs = [PolySegment {
        t0: 0.0,
        duration: 0.0,
        coeffs: [Vector2::zeros(); 4],
    }; 23];
    assert_eq!(plan.segments_into(&mut segs).unwrap(), 23);
    for s in &segs {
        let mid = s.t0 + s.duration / 2.0;
        assert!((s.eval(s.duration / 2.0) - plan.zmp_at(mid)).norm() < 1e-12);
    }
    let mut small = [Vector2::zeros(); 3];
    assert!(matches!(
        plan.sample_into(0.005, &mut small),
        Err(ZmpError::BufferTooSmall { .. })
    ));
    assert_eq!(plan.sample_count(0.005).unwrap(), 2421);
}

#[test]
fn gait_event_formulas_as_printed() {
    // ω_n = 3.5 (z 0.8, g 9.8). Δy = 0.2, t_to = 0.4: a = 0.2·3.5·tanh(1.4) = 0.7·0.885352
    // = 0.6197466; K_y = a / (1 + a) = 0.3826 (mixed units, as printed in eq. 8.12).
    let w = Omega0::new(0.8, 9.8).unwrap();
    let st = EventStep {
        t_ff: 0.1,
        t_to: 0.4,
        duration: 0.6,
        dx_step: 0.3,
        dy_step: 0.2,
        l_f: 0.05,
        l_b: 0.08,
        zmp_x_start: 1.0,
    };
    let a = 0.7 * 1.4f64.tanh();
    assert!((st.k_y(w) - a / (1.0 + a)).abs() < 1e-15);
    assert!((st.k_y(w) - 0.382620).abs() < 1e-6);
    // Eq. 8.10: τ = 0.05 → 1.0 + 0.05/0.1·0.05 = 1.025; τ = 0.5 → 1.0 + 0.2·0.5 − 0.08 + 0.3 = 1.32.
    assert!((st.zmp_x(0.05) - 1.025).abs() < 1e-15);
    assert!((st.zmp_x(0.5) - 1.32).abs() < 1e-12);
    // Eq. 8.11: τ ≤ t_ff → Δy; τ = 0.2, K_f = 0.5 → (0.5 − K_y)·0.5 − 0.5.
    assert_eq!(st.zmp_y(0.05, 0.5, w), 0.2);
    assert!((st.zmp_y(0.2, 0.5, w) - ((0.5 - st.k_y(w)) * 0.5 - 0.5)).abs() < 1e-15);
    let mut out = [[0.0; 2]; 130];
    let n = sample_event_steps(&[st, st], w, 0.01, &mut out).unwrap();
    assert_eq!(n, 120);
    assert!(sample_event_steps(&[st], w, 0.01, &mut [[0.0; 2]; 3]).is_err());
    let bad = EventStep { t_to: 0.0, ..st };
    assert_eq!(
        bad.validate().unwrap_err(),
        ZmpError::InvalidSetting { field: "t_to" }
    );
}

//! Tedrake's closed form against brute-force RK4 integration of the same Riccati, s2
//! and CoM ODEs, and against the preview controller's CoM on the reference walk.

mod common;

use nalgebra::{Matrix2, Matrix4, SMatrix, Vector2, Vector4};
use poise_zmp::plan::PolySegment;
use poise_zmp::{ClosedFormLqr, ClosedFormSettings, PreviewController, SegmentSolution, ZmpError};

type M42 = SMatrix<f64, 4, 2>;
type M24 = SMatrix<f64, 2, 4>;

/// The ODE data, built here from eq. 8.13–8.19 independently of the crate.
struct Odes {
    a: Matrix4<f64>,
    b: M42,
    c: M24,
    d: Matrix2<f64>,
    q: Matrix2<f64>,
    q1: Matrix4<f64>,
    n: M42,
    r1_inv: Matrix2<f64>,
}

fn odes(s: &ClosedFormSettings) -> Odes {
    let mut a = Matrix4::zeros();
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    let mut b = M42::zeros();
    b[(2, 0)] = 1.0;
    b[(3, 1)] = 1.0;
    let mut c = M24::zeros();
    c[(0, 0)] = 1.0;
    c[(1, 1)] = 1.0;
    let d = Matrix2::identity() * (-s.z_c / s.g);
    let q1 = c.transpose() * s.q * c;
    let n = c.transpose() * s.q * d;
    let r1_inv = (s.r + d.transpose() * s.q * d).try_inverse().unwrap();
    Odes {
        a,
        b,
        c,
        d,
        q: s.q,
        q1,
        n,
        r1_inv,
    }
}

/// dS/dt = −(Q1 + SA + AᵀS − N_BᵀR1⁻¹N_B), integrated backwards from S = 0 by RK4.
fn riccati_backwards(o: &Odes, horizon: f64, h: f64) -> Matrix4<f64> {
    let f = |s: &Matrix4<f64>| {
        let nb = o.n.transpose() + o.b.transpose() * s;
        -(o.q1 + s * o.a + o.a.transpose() * s - nb.transpose() * o.r1_inv * nb)
    };
    let mut s = Matrix4::zeros();
    let steps = (horizon / h).round() as usize;
    for _ in 0..steps {
        // Backwards in time: ds/d(−t) = −f.
        let k1 = -f(&s);
        let k2 = -f(&(s + k1 * (h / 2.0)));
        let k3 = -f(&(s + k2 * (h / 2.0)));
        let k4 = -f(&(s + k3 * h));
        s += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
    }
    s
}

#[test]
fn closed_form_matches_brute_force_integration() {
    let steps = common::reference_steps();
    let plan = common::reference_plan(&steps);
    for settings in [
        ClosedFormSettings::default(),
        ClosedFormSettings {
            r: Matrix2::identity() * 1e-6,
            q: Matrix2::identity(),
            ..Default::default()
        },
    ] {
        let o = odes(&settings);
        let lqr = ClosedFormLqr::new(&settings).unwrap();
        let s_bf = riccati_backwards(&o, 30.0, 1e-3);
        let rel_s = (lqr.s1 - s_bf).norm() / s_bf.norm();
        eprintln!("S1 closed form vs RK4: relative {rel_s:.2e}");
        assert!(rel_s <= 1e-6);

        let mut segs = [PolySegment {
            t0: 0.0,
            duration: 0.0,
            coeffs: [Vector2::zeros(); 4],
        }; 24];
        let n = plan.segments_into(&mut segs).unwrap();
        let x0 = Vector4::new(plan.zmp_at(0.0).x, plan.zmp_at(0.0).y, 0.0, 0.0);
        let mut sol = [SegmentSolution::default(); 24];
        let cf = lqr.plan(&segs[..n], &x0, &mut sol).unwrap();

        // s2 backwards: ṡ2 = A2 s2 + B2 ȳ with A2, B2 from the brute-force S.
        let nb = o.n.transpose() + o.b.transpose() * s_bf;
        let a2 = -(o.a - o.b * o.r1_inv * nb).transpose();
        let b2 = (o.c.transpose() * o.q - nb.transpose() * o.r1_inv * o.d.transpose() * o.q) * 2.0;
        let yf = plan.zmp_at(plan.duration());
        let ybar = |t: f64| plan.zmp_at(t) - yf;
        let h = 5e-4;
        let t_f = plan.duration();
        let m = (t_f / h).round() as usize;
        let mut s2 = vec![Vector4::zeros(); 2 * m + 1]; // on the h/2 grid
        let g = |t: f64, s: &Vector4<f64>| a2 * s + b2 * ybar(t);
        for i in (0..m).rev() {
            let t = (i + 1) as f64 * h;
            let s = s2[2 * (i + 1)];
            let k1 = -g(t, &s);
            let k2 = -g(t - h / 2.0, &(s + k1 * (h / 2.0)));
            let k3 = -g(t - h / 2.0, &(s + k2 * (h / 2.0)));
            let k4 = -g(t - h, &(s + k3 * h));
            s2[2 * i] = s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            // Midpoint by a half step (RK4 again) for the forward CoM pass.
            let hh = h / 2.0;
            let k1 = -g(t, &s);
            let k2 = -g(t - hh / 2.0, &(s + k1 * (hh / 2.0)));
            let k3 = -g(t - hh / 2.0, &(s + k2 * (hh / 2.0)));
            let k4 = -g(t - hh, &(s + k3 * hh));
            s2[2 * i + 1] = s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (hh / 6.0);
        }
        let s2_scale = s2.iter().fold(0.0f64, |acc, v| acc.max(v.norm()));
        let mut worst_s2 = 0.0f64;
        for i in (0..=m).step_by(97) {
            let t = i as f64 * h;
            worst_s2 = worst_s2.max((cf.s2_at(t).unwrap() - s2[2 * i]).norm() / s2_scale);
        }
        eprintln!("s2 closed form vs RK4: max relative {worst_s2:.2e}");
        assert!(worst_s2 <= 1e-6);

        // CoM forwards: ẋ̄ = A x̄ + B (K1 x̄ + k2), step 2·(h/2) using the h/2-grid s2.
        let k1m = -(o.r1_inv * nb);
        let k2 = |j: usize, t: f64| {
            -(o.r1_inv * (o.b.transpose() * s2[j] * 0.5 - o.d.transpose() * o.q * ybar(t)))
        };
        let mut xbar = x0 - Vector4::new(yf.x, yf.y, 0.0, 0.0);
        let fx = |j: usize, t: f64, x: &Vector4<f64>| o.a * x + o.b * (k1m * x + k2(j, t));
        let x_scale = 0.3f64.max(yf.norm());
        let mut worst_x = 0.0f64;
        for i in 0..m {
            let t = i as f64 * h;
            if i % 97 == 0 {
                let cfx = cf.state_at(t).unwrap() - Vector4::new(yf.x, yf.y, 0.0, 0.0);
                worst_x = worst_x.max((cfx - xbar).norm() / x_scale);
            }
            let k1 = fx(2 * i, t, &xbar);
            let k2v = fx(2 * i + 1, t + h / 2.0, &(xbar + k1 * (h / 2.0)));
            let k3 = fx(2 * i + 1, t + h / 2.0, &(xbar + k2v * (h / 2.0)));
            let k4 = fx(2 * i + 2, t + h, &(xbar + k3 * h));
            xbar += (k1 + k2v * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        }
        eprintln!("CoM closed form vs RK4: max relative {worst_x:.2e}");
        assert!(worst_x <= 1e-6);
    }
}

#[test]
fn closed_form_vs_preview_controller_on_the_reference_walk() {
    let steps = common::reference_steps();
    let plan = common::reference_plan(&steps);
    let ps = common::reference_settings();
    let mut ctl = Box::new(PreviewController::<320>::new(&ps, plan.zmp_at(0.0)).unwrap());
    let mut stream = plan.stream(ps.dt);
    ctl.prime(&mut stream);
    let mut segs = [PolySegment {
        t0: 0.0,
        duration: 0.0,
        coeffs: [Vector2::zeros(); 4],
    }; 24];
    let n = plan.segments_into(&mut segs).unwrap();
    let x0 = Vector4::new(plan.zmp_at(0.0).x, plan.zmp_at(0.0).y, 0.0, 0.0);
    for (name, settings) in [
        ("thesis Q=100, R=0.01", ClosedFormSettings::default()),
        (
            "Q=1, R=1e-6",
            ClosedFormSettings {
                q: Matrix2::identity(),
                r: Matrix2::identity() * 1e-6,
                ..Default::default()
            },
        ),
    ] {
        let lqr = ClosedFormLqr::new(&settings).unwrap();
        let mut sol = [SegmentSolution::default(); 24];
        let cf = lqr.plan(&segs[..n], &x0, &mut sol).unwrap();
        let mut c = ctl.clone();
        let mut st = stream.clone();
        let (mut dmax, mut zmax) = (Vector2::<f64>::zeros(), 0.0f64);
        for k in 0..plan.sample_count(ps.dt).unwrap() {
            let t = k as f64 * ps.dt;
            let o = c.step(st.next().unwrap()).unwrap();
            let [com, _, _, zmp] = cf.sample_at(t).unwrap();
            let d = com - o.com;
            dmax = dmax.sup(&d.abs());
            zmax = zmax.max((zmp - plan.zmp_at(t)).norm());
        }
        eprintln!(
            "{name}: max |CoM_closed_form − CoM_preview| x {:.2} mm, y {:.2} mm; closed-form max ZMP error {:.2} mm",
            dmax.x * 1e3,
            dmax.y * 1e3,
            zmax * 1e3
        );
        // Same walk, different cost (acceleration vs jerk increment, infinite preview vs
        // 1.6 s): the CoM paths agree to centimetres.
        assert!(dmax.x < 0.03 && dmax.y < 0.03);
    }
}

#[test]
fn requirements_are_errors_with_names() {
    let bad = |f: fn(&mut ClosedFormSettings)| {
        let mut s = ClosedFormSettings::default();
        f(&mut s);
        ClosedFormLqr::new(&s).unwrap_err()
    };
    assert_eq!(
        bad(|s| s.q = Matrix2::zeros()),
        ZmpError::InvalidSetting { field: "q" }
    );
    assert_eq!(
        bad(|s| s.r[(0, 0)] = -1.0),
        ZmpError::InvalidSetting { field: "r" }
    );
    assert_eq!(
        bad(|s| s.z_c = 0.0),
        ZmpError::InvalidSetting { field: "z_c" }
    );
    assert_eq!(
        bad(|s| s.q[(0, 0)] = f64::NAN),
        ZmpError::InvalidSetting { field: "q" }
    );
    // R = 0 is allowed: R1 = DᵀQD stays positive definite (Drake refuses R = 0).
    let s = ClosedFormSettings {
        r: Matrix2::zeros(),
        ..Default::default()
    };
    assert!(ClosedFormLqr::new(&s).is_ok());
    let lqr = ClosedFormLqr::new(&ClosedFormSettings::default()).unwrap();
    let mut sol = [SegmentSolution::default(); 2];
    let seg = PolySegment {
        t0: 0.0,
        duration: 1.0,
        coeffs: [Vector2::zeros(); 4],
    };
    assert_eq!(
        lqr.plan(&[], &Vector4::zeros(), &mut sol).unwrap_err(),
        ZmpError::EmptyPlan
    );
    assert!(
        lqr.plan(&[seg, seg], &Vector4::zeros(), &mut sol).is_err(),
        "not contiguous"
    );
    assert!(
        lqr.plan(&[seg], &Vector4::new(f64::NAN, 0.0, 0.0, 0.0), &mut sol)
            .is_err()
    );
    let cf = lqr.plan(&[seg], &Vector4::zeros(), &mut sol).unwrap();
    assert!(cf.state_at(f64::NAN).is_err());
}

//! The step's normal equations (assembled from J_A's block structure, with the angular
//! rows folded onto the joint axes) against the dense textbook form H = JᵀWJ + λ²I,
//! g = JᵀW v computed here from the public 17 × 15 Jacobian.
#![allow(missing_docs)]

mod common;

use common::*;
use nalgebra::SMatrix;
use poise_ik::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn normal_equations_are_the_dense_weighted_products(
        u in prop::array::uniform15(-1.0f64..1.0),
        d in prop::array::uniform15(-1.0f64..1.0),
        xdot in prop::array::uniform17(-1.0f64..1.0),
        which in 0usize..4,
        offset in any::<bool>(),
    ) {
        let b = if offset { offset_biped() } else { simple_biped() };
        let s = posture(SUPPORTS[which], &u);
        let mut goal = s;
        for (g, di) in goal.theta.iter_mut().zip(d) {
            *g += 0.2 * di;
        }
        let reference = TaskReference { x: forward(&b, &goal), xdot: TaskVector::from(xdot) };
        // Thesis W (spanning 1e2…1e9), knee rows on, no integral term: v = ẋ_ref + G e.
        let settings = IkSettings { gain_i: [0.0; 17], ..IkSettings::default() };
        let mut ik = IkSolver::new(settings).unwrap();
        let (n, e, _, _) = ik.normal_equations(&b, &s, &reference, 0.01);
        let j = jacobian(&b, &s);
        let w = SMatrix::<f64, 17, 17>::from_diagonal(&TaskVector::from(settings.weights));
        let v = reference.xdot + TaskVector::from(settings.gain_p).component_mul(&e);
        let h = j.transpose() * w * j + SMatrix::<f64, 15, 15>::identity() * settings.damping;
        let g = j.transpose() * w * v;
        // Relative to the largest entry (W_p_F2,z = 1e9 dominates): round-off only.
        let tol_h = 1e-12 * h.amax();
        let tol_g = 1e-12 * (1.0 + g.amax());
        prop_assert!((n.h - h).amax() <= tol_h, "H off by {:e} (scale {:e})", (n.h - h).amax(), h.amax());
        prop_assert!((n.g - g).amax() <= tol_g, "g off by {:e} (scale {:e})", (n.g - g).amax(), g.amax());
        prop_assert!((n.h - n.h.transpose()).amax() == 0.0, "H not symmetric");
    }
}

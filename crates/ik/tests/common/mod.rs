//! Shared fixtures (included with `#[path]` by the test binaries).
#![allow(dead_code)]

use poise_ik::*;

/// Round-number segments for hand-worked poses.
pub(crate) fn simple_biped() -> Biped {
    Biped {
        segments: Segments {
            l1: 0.1,
            l2: 0.05,
            l3: 0.0,
            l4: 0.4,
            l5: 0.4,
            l6: 0.0,
            l7: 0.15,
            l8: 0.08,
            heel: 0.05,
        },
        limits: JointLimits::default(),
    }
}

/// Segments with every offset non-zero (exercises l3 and l6).
pub(crate) fn offset_biped() -> Biped {
    Biped {
        segments: Segments {
            l1: 0.09,
            l2: 0.04,
            l3: 0.03,
            l4: 0.42,
            l5: 0.41,
            l6: 0.02,
            l7: 0.16,
            l8: 0.07,
            heel: 0.06,
        },
        limits: JointLimits::unbounded(),
    }
}

pub(crate) const SUPPORTS: [Support; 4] = [
    Support::LEFT_HEEL,
    Support::LEFT_TOE,
    Support::RIGHT_HEEL,
    Support::RIGHT_TOE,
];

/// A state from 15 numbers in [−1, 1] scaled to a moderate posture (support pitch
/// kept within ±0.6 rad so no frame nears the ZYX gimbal lock).
pub(crate) fn posture(support: Support, u: &[f64; 15]) -> FloatingState {
    let mut s = FloatingState::standing(&simple_biped(), support, 0.4);
    for (i, v) in u.iter().enumerate() {
        s.theta[i] += 0.35 * v;
    }
    s.anchor = nalgebra::Vector3::new(0.3 * u[0], -0.2 * u[1], 0.0);
    s
}

pub(crate) fn max_abs(v: impl IntoIterator<Item = f64>) -> f64 {
    v.into_iter().fold(0.0, |m, x| m.max(x.abs()))
}

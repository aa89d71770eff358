//! The step requirement when the XCoM leaves the BoS: the foot placement estimator of
//! poise-fpe (SFPE, Menga 2021; planar FPE, Wight 2008) when it answers, the capture
//! point (ξ = c + ċ/ω0, the XCoM) otherwise.

use nalgebra::{Vector2, Vector3};
use poise_fpe::{StepInput, StepRequirement};
use poise_saddle::SaddleSummary;

use super::Assessor;
use crate::sample::Sample;

/// Where one step must land and whether one step can do it.
pub(super) struct Requirement {
    /// Landing point (m, TS).
    pub(super) target: Vector2<f64>,
    /// Distance from the stance CoP (m).
    pub(super) length: f64,
    /// `false` when the FPE finds no single step and the capture point is out of reach
    /// too (both must say so: the FPE alone is not trusted to call a walk unrecoverable).
    pub(super) feasible: bool,
}

/// The capture-point step: land on ξ (the XCoM).
pub(super) fn capture(stance: Vector2<f64>, st: &SaddleSummary) -> Requirement {
    Requirement {
        target: st.xcom,
        length: (st.xcom - stance).norm(),
        feasible: true,
    }
}

/// The step the FPE (else the capture point) asks for, from the stance CoP `stance`.
pub(super) fn requirement(
    a: &Assessor,
    s: &Sample,
    vel: Vector3<f64>,
    stance: Vector2<f64>,
    st: &SaddleSummary,
) -> Requirement {
    let capture = capture(stance, st);
    let Some(advisor) = a.fpe.as_ref() else {
        return capture;
    };
    let heading = if vel.x * vel.x + vel.y * vel.y > 1e-6 {
        crate::math::atan2(vel.y, vel.x)
    } else {
        0.0
    };
    let input = StepInput {
        pivot: Vector3::new(stance.x, stance.y, 0.0),
        com: s.com,
        com_velocity: vel,
        heading,
    };
    // Only the requirement: the advisor skips what the verdict does not read (the planar
    // FPE's solve unless the SFPE falls back to it); same value as `assess`'s.
    match advisor.requirement(&input) {
        Ok(StepRequirement::Step { location, .. })
            if location.x.is_finite() && location.y.is_finite() =>
        {
            Requirement {
                target: location,
                length: (location - stance).norm(),
                feasible: true,
            }
        }
        Ok(StepRequirement::NotEnough) => Requirement {
            feasible: capture.length <= a.max_step_length(),
            ..capture
        },
        _ => capture,
    }
}

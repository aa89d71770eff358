//! Analytic leg IK of thesis §6.2, sagittal and frontal, in poise's joint conventions
//! (see [`crate::LegJoints`]); and the 3-D leg IK that chains them.
//!
//! Rulings:
//! - Law of cosines: the thesis prints C4 = (R² − l4² − l5²)/(2·l4²·l5²); the triangle of
//!   sides l4, l5, R gives R² = l4² + l5² + 2·l4·l5·cos θ4, so the denominator is 2·l4·l5.
//! - Signs: the thesis's θ5 = θa + θb is the shank's absolute angle from the vertical
//!   (positive toward +x); poise's ankle pitch is the foot relative to the shank, so
//!   ankle = foot_pitch − (θa + θb), and θ3 + θ4 + θ5 = 0 (pelvis upright) becomes
//!   hip + knee + ankle = foot_pitch − pelvis_pitch.
//! - Frontal: the thesis's θ6 = π/2 + atan2(y − l_step, h), θ2 = π − θ6 measure from the
//!   DH table's horizontal zero; poise's ankle roll = θ6 − π/2 and hip roll = θ2 − π/2.
//! - Toe: the printed θ7 formula uses S4, S5 in both arguments (the z argument needs
//!   cosines) and is garbled; poise takes the foot pitch from the toe-joint → ankle
//!   vector against its rest direction (−l7, l6 + l8), whose length is the thesis's l.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::biped::{LegJoints, Side};
use crate::{Biped, IkError, Segments, math};

/// A closed-form answer; `reachable` false means the target was out of reach and the
/// angles are those of the nearest reachable posture (leg straight or fully folded,
/// pointing at the target).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Analytic<T> {
    /// The angles, rad.
    pub angles: T,
    /// Whether the target was reached exactly.
    pub reachable: bool,
}

/// Sagittal-plane angles of one leg, rad (poise conventions).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SagittalAngles {
    /// Hip pitch, rad.
    pub hip_pitch: f64,
    /// Knee flexion (≥ 0), rad.
    pub knee: f64,
    /// Ankle pitch, rad.
    pub ankle_pitch: f64,
}

/// cos θ4 from the law of cosines (corrected denominator 2·l4·l5, see module docs).
#[must_use]
pub fn knee_cosine(l4: f64, l5: f64, r2: f64) -> f64 {
    (r2 - l4 * l4 - l5 * l5) / (2.0 * l4 * l5)
}

/// Sagittal IK (§6.2): hip and ankle positions (x forward, z up; any common origin, m)
/// in the plane of the leg, the pelvis and foot pitch (rad, 0 = upright / flat) →
/// hip pitch, knee, ankle pitch. θ4 = atan2(√(1 − C4²), C4), θa = atan2(ΔX, ΔZ),
/// θb = atan2(l4 S4, l5 + l4 C4).
pub fn sagittal_ik(
    l4: f64,
    l5: f64,
    hip: Vector2<f64>,
    ankle: Vector2<f64>,
    pelvis_pitch: f64,
    foot_pitch: f64,
) -> Result<Analytic<SagittalAngles>, IkError> {
    if ![
        l4,
        l5,
        hip.x,
        hip.y,
        ankle.x,
        ankle.y,
        pelvis_pitch,
        foot_pitch,
    ]
    .iter()
    .all(|v| v.is_finite())
    {
        return Err(IkError::InvalidInput("sagittal IK input"));
    }
    if !(l4 > 0.0 && l5 > 0.0) {
        return Err(IkError::InvalidLength("l4/l5"));
    }
    let d = hip - ankle;
    let c4 = knee_cosine(l4, l5, d.norm_squared());
    let reachable = (-1.0..=1.0).contains(&c4);
    let c4 = c4.clamp(-1.0, 1.0);
    let knee = math::atan2(math::sqrt(1.0 - c4 * c4), c4);
    let theta_a = math::atan2(d.x, d.y);
    let theta_b = math::atan2(l4 * math::sin(knee), l5 + l4 * c4);
    let shank = theta_a + theta_b;
    let thigh = shank - knee;
    Ok(Analytic {
        angles: SagittalAngles {
            hip_pitch: math::wrap_angle(thigh - pelvis_pitch),
            knee,
            ankle_pitch: math::wrap_angle(foot_pitch - shank),
        },
        reachable,
    })
}

/// Frontal IK (§6.2): lateral offset of the hip over the ankle `dy` = y_hip − y_ankle (the
/// thesis's y − l_step, m) and the vertical distance `h` (m) → (hip roll, ankle roll), rad,
/// for a level pelvis and a flat foot. hip roll = −atan2(dy, h), ankle roll = −hip roll.
pub fn frontal_ik(dy: f64, h: f64) -> Result<(f64, f64), IkError> {
    if !(dy.is_finite() && h.is_finite()) || (dy == 0.0 && h == 0.0) {
        return Err(IkError::InvalidInput("frontal IK input"));
    }
    let ankle_roll = math::atan2(dy, h);
    Ok((-ankle_roll, ankle_roll))
}

/// Foot pitch (rad) from the toe joint and ankle pitch-axis positions in the sagittal
/// plane (toe support, §6.2 θ7 ruled, see module docs): the angle of toe → ankle minus
/// its rest angle atan2(−l7, l6 + l8). The toe joint angle that keeps the toes flat is
/// its negative. `reachable` is false when |ankle − toe| differs from the rest length
/// by more than 1 µm (the angle is still the best fit).
pub fn foot_pitch_from_toe(
    seg: &Segments,
    ankle: Vector2<f64>,
    toe: Vector2<f64>,
) -> Result<Analytic<f64>, IkError> {
    if !(ankle.iter().chain(toe.iter()).all(|v| v.is_finite())) {
        return Err(IkError::InvalidInput("toe IK input"));
    }
    let d = ankle - toe;
    let rest = Vector2::new(-seg.l7, seg.l6 + seg.l8);
    let pitch = math::wrap_angle(math::atan2(d.x, d.y) - math::atan2(rest.x, rest.y));
    Ok(Analytic {
        angles: pitch,
        reachable: (d.norm() - rest.norm()).abs() <= 1e-6,
    })
}

/// 3-D leg IK for a level, forward-facing pelvis and hip yaw 0: given the hip joint
/// centre and the ankle pitch point in pelvis-aligned axes (m), and the foot pitch
/// (rad), returns the six leg joints with the foot level in roll. Frontal first (hip roll
/// from the y–z projection), then sagittal in the leaning leg plane with the leg length
/// h' = √(Δy² + Δz²) (exact for l3 = 0; l6 is part of the foot below the ankle pitch).
pub fn leg_ik(
    biped: &Biped,
    hjc: Vector3<f64>,
    ankle: Vector3<f64>,
    foot_pitch: f64,
) -> Result<Analytic<LegJoints>, IkError> {
    let s = &biped.segments;
    let d = hjc - ankle;
    let (hip_roll, ankle_roll) = frontal_ik(d.y, d.z)?;
    let h = math::sqrt(d.y * d.y + d.z * d.z);
    let sag = sagittal_ik(
        s.l4,
        s.l5,
        Vector2::new(d.x, h),
        Vector2::zeros(),
        0.0,
        foot_pitch,
    )?;
    Ok(Analytic {
        angles: LegJoints {
            hip_yaw: 0.0,
            hip_roll,
            hip_pitch: sag.angles.hip_pitch,
            knee: sag.angles.knee,
            ankle_pitch: sag.angles.ankle_pitch,
            ankle_roll,
            toe: 0.0,
        },
        reachable: sag.reachable,
    })
}

/// The hip joint centre of `side` in the pelvis frame, m (where [`leg_ik`] expects it).
#[must_use]
pub fn hjc_in_pelvis(biped: &Biped, side: Side) -> Vector3<f64> {
    biped.joint_offset(side, 0) + biped.joint_offset(side, 1)
}

//! Mass-weighted whole-body centre of mass from a segment-mass table.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::biped::{BipedFrames, Side};
use crate::segments::winter;
use crate::{Biped, IkError};

/// Segment masses as fractions of body mass and CoM locations as fractions of segment
/// length from the proximal joint (Winter 2009, table 4.1, after Dempster 1955).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegmentMasses {
    /// Body mass, kg.
    pub body_mass: f64,
    /// Head–arms–trunk, rigid with the pelvis: mass fraction (0.678).
    pub hat: f64,
    /// HAT CoM above the hip joint centres' mid-point, m (0.626 of greater trochanter →
    /// glenohumeral joint, (0.818 − 0.530) H).
    pub hat_com_height: f64,
    /// Thigh mass fraction (0.100) and CoM fraction from the hip (0.433).
    pub thigh: (f64, f64),
    /// Shank mass fraction (0.0465) and CoM fraction from the knee (0.433).
    pub shank: (f64, f64),
    /// Foot mass fraction (0.0145); its CoM is taken half-way from the heel to the toe
    /// joint on the ankle–sole mid-height (Winter: 0.50 of ankle → 2nd metatarsal head).
    pub foot: f64,
}

impl SegmentMasses {
    /// Winter 2009 table 4.1 for a body of `height` (m) and `mass` (kg).
    pub fn winter(height: f64, mass: f64) -> Result<Self, IkError> {
        if !(height.is_finite() && height > 0.0) {
            return Err(IkError::InvalidLength("height"));
        }
        if !(mass.is_finite() && mass > 0.0) {
            return Err(IkError::InvalidLength("body_mass"));
        }
        Ok(Self {
            body_mass: mass,
            hat: 0.678,
            hat_com_height: 0.626 * (winter::SHOULDER_HEIGHT - winter::HIP_HEIGHT) * height,
            thigh: (0.100, 0.433),
            shank: (0.0465, 0.433),
            foot: 0.0145,
        })
    }

    /// Mass of each rigid body, kg: (HAT + pelvis, thigh, shank, foot).
    #[must_use]
    pub fn masses(&self) -> (f64, f64, f64, f64) {
        let m = self.body_mass;
        (
            self.hat * m,
            self.thigh.0 * m,
            self.shank.0 * m,
            self.foot * m,
        )
    }

    /// CoM of each body in its own link frame (pelvis, thigh at the HJC, shank at the
    /// knee, foot at the ankle roll axis), m.
    #[must_use]
    pub fn local_coms(&self, biped: &Biped, side: Side) -> [Vector3<f64>; 4] {
        let s = &biped.segments;
        let hjc = crate::analytic::hjc_in_pelvis(biped, side);
        [
            Vector3::new(0.0, 0.0, hjc.z + self.hat_com_height),
            Vector3::new(0.0, 0.0, -self.thigh.1 * s.l4),
            Vector3::new(0.0, 0.0, -self.shank.1 * s.l5),
            Vector3::new(0.5 * (s.l7 - s.heel), 0.0, -0.5 * s.l8),
        ]
    }
}

/// Mass-weighted whole-body CoM, m: Σ mᵢ cᵢ / Σ mᵢ over HAT(+pelvis), both thighs,
/// shanks and feet, with the segment frames of `frames`.
#[must_use]
pub fn whole_body_com(biped: &Biped, masses: &SegmentMasses, frames: &BipedFrames) -> Vector3<f64> {
    let (m_hat, m_thigh, m_shank, m_foot) = masses.masses();
    let mut sum = Vector3::zeros();
    let mut total = 0.0;
    for side in [Side::Left, Side::Right] {
        let leg = frames.leg(side);
        let c = masses.local_coms(biped, side);
        for (frame, (local, m)) in [leg.joints[2], leg.joints[3], leg.joints[5]].iter().zip([
            (c[1], m_thigh),
            (c[2], m_shank),
            (c[3], m_foot),
        ]) {
            sum += frame.transform_point(&local) * m;
            total += m;
        }
    }
    let hat = masses.local_coms(biped, Side::Left)[0];
    sum += frames.pelvis.transform_point(&hat) * m_hat;
    total += m_hat;
    sum / total
}

//! Feet on the ground and the support polygons they make.
//!
//! **Foot-frame convention.** Each foot has a frame on the ground: origin at the
//! vertical projection of the ankle joint centre, x axis along the foot towards the
//! toe, y axis to the foot's left, z up. A foot pose is that origin in the task-space
//! ground plane (TS: x forward, y left) plus the yaw of the foot's x axis about +z
//! (radians, counter-clockwise positive). The sole is a rectangle in the foot frame:
//! `toe` metres ahead of the origin, `heel` metres behind, `lateral` metres to the
//! outside and `medial` metres to the inside. "Outside" is +y for the left foot and −y
//! for the right foot, so one `SoleRectangle` describes both feet as mirror images.

use nalgebra::{Rotation2, Vector2};
use serde::{Deserialize, Serialize};

use crate::error::{ZmpError, non_negative};
use crate::math;
use crate::polygon::ConvexPolygon;

/// Which foot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// Left foot (lateral side is +y of the foot frame).
    Left,
    /// Right foot (lateral side is −y of the foot frame).
    Right,
}

impl Side {
    /// The other foot.
    #[must_use]
    pub fn other(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }
}

/// The sole as a rectangle in the foot frame (see the module docs), metres, all ≥ 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoleRectangle {
    /// Distance from the foot-frame origin forward to the toe edge, m.
    pub toe: f64,
    /// Distance from the foot-frame origin back to the heel edge, m.
    pub heel: f64,
    /// Distance from the origin to the lateral (outer) edge, m.
    pub lateral: f64,
    /// Distance from the origin to the medial (inner) edge, m.
    pub medial: f64,
}

impl Default for SoleRectangle {
    /// An adult-sized sole, 0.25 m × 0.10 m with the ankle 0.06 m ahead of the heel:
    /// toe 0.19, heel 0.06, lateral 0.05, medial 0.05 (m).
    fn default() -> Self {
        Self {
            toe: 0.19,
            heel: 0.06,
            lateral: 0.05,
            medial: 0.05,
        }
    }
}

impl SoleRectangle {
    /// Checks every offset is finite and ≥ 0 and the sole has area.
    pub fn validate(&self) -> Result<(), ZmpError> {
        non_negative("toe", self.toe)?;
        non_negative("heel", self.heel)?;
        non_negative("lateral", self.lateral)?;
        non_negative("medial", self.medial)?;
        if self.toe + self.heel <= 0.0 {
            return Err(ZmpError::InvalidSetting { field: "toe" });
        }
        if self.lateral + self.medial <= 0.0 {
            return Err(ZmpError::InvalidSetting { field: "lateral" });
        }
        Ok(())
    }
}

/// A foot on the ground: foot-frame origin (TS, m), yaw (rad) and side.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootPose {
    /// Foot-frame origin on the ground, TS metres.
    pub position: Vector2<f64>,
    /// Yaw of the foot's x axis about +z, rad.
    pub yaw: f64,
    /// Which foot.
    pub side: Side,
}

impl FootPose {
    /// A foot at `(x, y)` metres with yaw `yaw` radians.
    #[must_use]
    pub fn new(x: f64, y: f64, yaw: f64, side: Side) -> Self {
        Self {
            position: Vector2::new(x, y),
            yaw,
            side,
        }
    }

    /// A point given in this foot's frame, expressed in TS (m).
    #[must_use]
    pub fn to_world(&self, local: &Vector2<f64>) -> Vector2<f64> {
        let (s, c) = (math::sin(self.yaw), math::cos(self.yaw));
        self.position + Vector2::new(c * local.x - s * local.y, s * local.x + c * local.y)
    }

    /// The four sole corners in TS (m), counter-clockwise for either foot:
    /// heel-right, toe-right, toe-left, heel-left of the foot frame.
    #[must_use]
    pub fn corners(&self, sole: &SoleRectangle) -> [Vector2<f64>; 4] {
        let (left, right) = match self.side {
            Side::Left => (sole.lateral, sole.medial),
            Side::Right => (sole.medial, sole.lateral),
        };
        [
            Vector2::new(-sole.heel, -right),
            Vector2::new(sole.toe, -right),
            Vector2::new(sole.toe, left),
            Vector2::new(-sole.heel, left),
        ]
        .map(|p| self.to_world(&p))
    }

    /// The rotation of the foot frame (for callers that need the matrix).
    #[must_use]
    pub fn rotation(&self) -> Rotation2<f64> {
        Rotation2::new(self.yaw)
    }
}

/// A support polygon: the convex hull of the sole corners of up to two feet
/// (8 corners), so at most 8 vertices.
pub type SupportPolygon = ConvexPolygon<8>;

/// Support polygon of the feet in contact: one foot (single support) or two (double
/// support), each contributing the four corners of `sole`; rotated feet are fine.
///
/// Errors: `EmptyPlan` for no feet or more than two, `InvalidSetting` for a bad sole,
/// `NonFinite` for NaN poses, `DegenerateGeometry` for a zero-area result.
pub fn support_polygon(
    feet: &[FootPose],
    sole: &SoleRectangle,
) -> Result<SupportPolygon, ZmpError> {
    sole.validate()?;
    if feet.is_empty() || feet.len() > 2 {
        return Err(ZmpError::EmptyPlan);
    }
    let mut pts = [Vector2::zeros(); 8];
    let mut n = 0;
    for (foot, chunk) in feet.iter().zip(pts.chunks_exact_mut(4)) {
        if !(foot.position.x.is_finite() && foot.position.y.is_finite() && foot.yaw.is_finite()) {
            return Err(ZmpError::NonFinite { what: "foot pose" });
        }
        chunk.copy_from_slice(&foot.corners(sole));
        n += 4;
    }
    SupportPolygon::hull(pts.get(..n).unwrap_or(&[]))
}

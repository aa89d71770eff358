//! Rigid transforms as rotation matrix + translation (homogeneous transforms, thesis
//! eq. 8.28), and rotations about the canonical axes.

use nalgebra::{Matrix3, Matrix4, Vector3};
use serde::{Deserialize, Serialize};

use crate::math;

/// A rigid transform `p_parent = rotation · p_child + translation` (thesis eq. 8.28:
/// p0 = d(0→1) + R(0→1) p1). Translation in metres.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Rotation of the child frame in the parent frame (orthonormal, det +1).
    pub rotation: Matrix3<f64>,
    /// Origin of the child frame in the parent frame, m.
    pub translation: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A pure translation, m.
    #[must_use]
    pub fn from_translation(t: Vector3<f64>) -> Self {
        Self {
            rotation: Matrix3::identity(),
            translation: t,
        }
    }

    /// Composition `self ∘ other` (T(0→2) = T(0→1) T(1→2)).
    #[must_use]
    #[inline]
    pub fn compose(&self, other: &Self) -> Self {
        Self {
            rotation: self.rotation * other.rotation,
            translation: self.translation + self.rotation * other.translation,
        }
    }

    /// The inverse transform (Rᵀ, −Rᵀ t).
    #[must_use]
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.rotation.transpose();
        Self {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point from the child frame to the parent frame, m.
    #[must_use]
    #[inline]
    pub fn transform_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// The 4×4 homogeneous matrix.
    #[must_use]
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        m
    }

    /// From a 4×4 homogeneous matrix (the last row is not checked).
    #[must_use]
    pub fn from_homogeneous(m: &Matrix4<f64>) -> Self {
        Self {
            rotation: m.fixed_view::<3, 3>(0, 0).into_owned(),
            translation: m.fixed_view::<3, 1>(0, 3).into_owned(),
        }
    }

    /// True when every entry is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.rotation.iter().all(|v| v.is_finite())
            && self.translation.iter().all(|v| v.is_finite())
    }
}

/// A canonical rotation axis of a revolute joint (in the joint's own frame); `as usize`
/// is its column index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Axis {
    /// Roll, about x.
    X = 0,
    /// Pitch, about y.
    Y = 1,
    /// Yaw, about z.
    Z = 2,
}

impl Axis {
    /// The unit vector of the axis.
    #[must_use]
    #[inline]
    pub fn unit(self) -> Vector3<f64> {
        match self {
            Self::X => Vector3::x(),
            Self::Y => Vector3::y(),
            Self::Z => Vector3::z(),
        }
    }

    /// Rotation matrix by `angle` (rad, right-hand rule) about this axis.
    #[must_use]
    #[inline]
    pub fn rotation(self, angle: f64) -> Matrix3<f64> {
        let (s, c) = math::sin_cos(angle);
        match self {
            Self::X => Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c),
            Self::Y => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
            Self::Z => Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
        }
    }

    /// `m · rotation(angle)` without a general 3×3 product: only two columns change.
    #[must_use]
    #[inline]
    pub fn post_rotate(self, m: &Matrix3<f64>, angle: f64) -> Matrix3<f64> {
        let (s, c) = math::sin_cos(angle);
        self.post_rotate_sc(m, s, c)
    }

    /// [`Self::post_rotate`] from the angle's sine `s` and cosine `c` (so a caller that
    /// needs both θ and −θ, or already has them, calls `sincos` once).
    #[must_use]
    #[inline]
    pub(crate) fn post_rotate_sc(self, m: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
        // Columns destructured rather than indexed by a run-time `i`: nalgebra's
        // `column(i)` keeps a bounds-check panic path that the firmware's no-panic proof
        // (examples/firmware/scripts/check-no-panic.py) finds reachable from the tick.
        let [c0, c1, c2] = m.data.0;
        // (a, b) -> (a·c + b·s, b·c − a·s): the two columns that rotate.
        let turn = |a: [f64; 3], b: [f64; 3]| {
            (
                [
                    a[0] * c + b[0] * s,
                    a[1] * c + b[1] * s,
                    a[2] * c + b[2] * s,
                ],
                [
                    b[0] * c - a[0] * s,
                    b[1] * c - a[1] * s,
                    b[2] * c - a[2] * s,
                ],
            )
        };
        let columns = match self {
            Self::X => {
                let (a, b) = turn(c1, c2);
                [c0, a, b]
            }
            Self::Y => {
                let (a, b) = turn(c2, c0);
                [b, c1, a]
            }
            Self::Z => {
                let (a, b) = turn(c0, c1);
                [a, b, c2]
            }
        };
        Matrix3::from_data(nalgebra::ArrayStorage(columns))
    }
}

impl Axis {
    /// Column `self` of `m`: the world direction of this axis of a frame with rotation
    /// `m` (a match rather than a run-time index: no bounds-check panic path).
    #[must_use]
    #[inline]
    pub(crate) fn column_of(self, m: &Matrix3<f64>) -> Vector3<f64> {
        let [c0, c1, c2] = m.data.0;
        Vector3::from(match self {
            Self::X => c0,
            Self::Y => c1,
            Self::Z => c2,
        })
    }
}

/// ZYX (yaw–pitch–roll) rotation R = Rz(yaw) Ry(pitch) Rx(roll), angles in rad; the
/// convention of the thesis's Algorithm 1 and eq. 8.29.
#[must_use]
pub fn rotation_zyx(yaw: f64, pitch: f64, roll: f64) -> Matrix3<f64> {
    Axis::Z.rotation(yaw) * Axis::Y.rotation(pitch) * Axis::X.rotation(roll)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `post_rotate` is the general product `m · rotation(angle)`, for each axis.
    #[test]
    fn post_rotate_is_the_product_with_the_axis_rotation() {
        let m = rotation_zyx(0.7, -0.3, 1.1);
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            for angle in [-2.5, -0.4, 0.0, 0.9, 3.0] {
                let fast = axis.post_rotate(&m, angle);
                let product = m * axis.rotation(angle);
                assert!((fast - product).amax() < 1e-14, "{axis:?} {angle}");
            }
        }
    }
}

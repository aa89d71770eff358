//! Segment angles: the rotation between two segment vectors (thesis eq. 8.5–8.9) and
//! ZYX angles from a rotation matrix (Algorithm 1, fig. 8.4), with the ZYX rate map
//! used by the analytic Jacobian.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{IkError, math};

/// ZYX angles of a rotation R = Rz(yaw) Ry(pitch) Rx(roll), rad. Algorithm 1 calls them
/// ϑ (yaw), ψ (pitch) and φ (roll).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Zyx {
    /// Rotation about z, rad, in (−π, π].
    pub yaw: f64,
    /// Rotation about y, rad, in [−π/2, π/2] for the principal branch.
    pub pitch: f64,
    /// Rotation about x, rad, in (−π, π].
    pub roll: f64,
}

impl Zyx {
    /// The rotation matrix Rz(yaw) Ry(pitch) Rx(roll).
    #[must_use]
    pub fn to_rotation(&self) -> Matrix3<f64> {
        crate::rotation_zyx(self.yaw, self.pitch, self.roll)
    }
}

/// Both branches of Algorithm 1 and whether the rotation is at the gimbal lock.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ZyxBranches {
    /// The principal solution, pitch in [−π/2, π/2] (ψ1, φ1, ϑ1 of Algorithm 1).
    pub principal: Zyx,
    /// The other solution, pitch = π − pitch₁ (ψ2, φ2, ϑ2); equal to `principal` at the lock.
    pub other: Zyx,
    /// True when |R₃₁| = 1 (pitch = ±π/2): yaw and roll are not separable; yaw is set to 0.
    pub gimbal_lock: bool,
}

/// |R₃₁| at or above this counts as ±1 (Algorithm 1's exact test, made robust to round-off).
pub const GIMBAL_TOLERANCE: f64 = 1e-12;

/// ZYX angles from a rotation matrix, thesis Algorithm 1 (fig. 8.4).
///
/// Ruling: Algorithm 1 as printed returns the component-wise minimum of the two
/// solution sets (ψ = min(ψ1, ψ2), φ = min(φ1, φ2), ϑ = min(ϑ1, ϑ2)), which can pair
/// angles from different branches — e.g. R = Rx(0.3): φ1 = 0.3, φ2 = 0.3 − π, so the
/// printed min gives φ = 0.3 − π with ψ = ψ1 = 0, a different rotation. poise returns each
/// branch whole and uses the principal one (ψ1 = −asin R₃₁ ∈ [−π/2, π/2]). In the gimbal
/// cases (R₃₁ = ∓1) it follows the algorithm: ϑ = 0, ψ = ±π/2, φ = atan2(±R₁₂, ±R₁₃).
#[must_use]
pub fn zyx_branches(r: &Matrix3<f64>) -> ZyxBranches {
    let r31 = r[(2, 0)];
    if r31.abs() < 1.0 - GIMBAL_TOLERANCE {
        let p1 = -math::asin_clamped(r31);
        let p2 = core::f64::consts::PI - p1;
        let branch = |p: f64| {
            let c = math::cos(p);
            Zyx {
                yaw: math::atan2(r[(1, 0)] / c, r[(0, 0)] / c),
                pitch: math::wrap_angle(p),
                roll: math::atan2(r[(2, 1)] / c, r[(2, 2)] / c),
            }
        };
        ZyxBranches {
            principal: branch(p1),
            other: branch(p2),
            gimbal_lock: false,
        }
    } else {
        let z = if r31 < 0.0 {
            Zyx {
                yaw: 0.0,
                pitch: core::f64::consts::FRAC_PI_2,
                roll: math::atan2(r[(0, 1)], r[(0, 2)]),
            }
        } else {
            Zyx {
                yaw: 0.0,
                pitch: -core::f64::consts::FRAC_PI_2,
                roll: math::atan2(-r[(0, 1)], -r[(0, 2)]),
            }
        };
        ZyxBranches {
            principal: z,
            other: z,
            gimbal_lock: true,
        }
    }
}

/// The principal ZYX angles of `r` (see [`zyx_branches`]). On the principal branch
/// cos ψ1 > 0, so Algorithm 1's divisions by cos ψ1 do not change the atan2 results and
/// are skipped.
#[must_use]
#[inline]
pub fn zyx_from_rotation(r: &Matrix3<f64>) -> Zyx {
    let r31 = r[(2, 0)];
    if r31.abs() < 1.0 - GIMBAL_TOLERANCE {
        Zyx {
            yaw: math::atan2(r[(1, 0)], r[(0, 0)]),
            pitch: -math::asin_clamped(r31),
            roll: math::atan2(r[(2, 1)], r[(2, 2)]),
        }
    } else {
        zyx_branches(r).principal
    }
}

/// Skew-symmetric matrix \[v\]ₓ, thesis eq. 8.9.
#[must_use]
pub fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
}

/// The rotation that turns segment direction `a` onto segment direction `b`, thesis
/// eq. 8.5–8.9: R = I + \[v\]ₓ + \[v\]ₓ² (1 − c)/s², v = a × b, s = ‖v‖, c = a·b, with a, b
/// normalised first. (1 − c)/s² is evaluated as 1/(1 + c), algebraically the same since
/// s² = 1 − c², and finite at s → 0. Parallel vectors give I; antiparallel vectors have no
/// unique answer and give a rotation by π about an axis ⟂ a (the one closest to the
/// coordinate axis least aligned with a). Zero or non-finite vectors are an error.
pub fn rotation_between(a: &Vector3<f64>, b: &Vector3<f64>) -> Result<Matrix3<f64>, IkError> {
    let (na, nb) = (a.norm(), b.norm());
    if !(na.is_finite() && nb.is_finite() && na > 0.0 && nb > 0.0) {
        return Err(IkError::InvalidInput("segment vector"));
    }
    let (a, b) = (a / na, b / nb);
    let v = a.cross(&b);
    let c = a.dot(&b);
    if c > -1.0 + 1e-12 {
        let k = skew(&v);
        Ok(Matrix3::identity() + k + k * k / (1.0 + c))
    } else {
        let least = if a.x.abs() <= a.y.abs() && a.x.abs() <= a.z.abs() {
            Vector3::x()
        } else if a.y.abs() <= a.z.abs() {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let axis = a.cross(&least).normalize();
        Ok(2.0 * axis * axis.transpose() - Matrix3::identity())
    }
}

/// [`zyx_rate_matrix`] straight from the rotation matrix, without trigonometric calls:
/// sin pitch = −R₃₁, cos pitch = √(R₁₁² + R₂₁²), cos/sin yaw = R₁₁/cos pitch, R₂₁/cos pitch
/// (at the lock yaw = 0, as in Algorithm 1, and cos pitch is clamped to `min_cos`).
#[must_use]
#[inline]
pub fn zyx_rate_matrix_from_rotation(r: &Matrix3<f64>, min_cos: f64) -> Matrix3<f64> {
    let sp = -r[(2, 0)];
    let cp_true = math::sqrt(r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]);
    let (cy, sy) = if cp_true > 1e-300 {
        (r[(0, 0)] / cp_true, r[(1, 0)] / cp_true)
    } else {
        (1.0, 0.0)
    };
    let cp = cp_true.max(min_cos);
    let t = sp / cp;
    Matrix3::new(t * cy, t * sy, 1.0, -sy, cy, 0.0, cy / cp, sy / cp, 0.0)
}

/// ZYX angle rates from an angular velocity ω (world frame): φ̇ = E(φ)⁻¹ ω with
/// E = [ẑ, Rz(yaw) ŷ, Rz(yaw) Ry(pitch) x̂] (the map used in the analytic Jacobian J_A,
/// eq. 8.32–8.33). Returns (yaw rate, pitch rate, roll rate) as a matrix E⁻¹ (rad/s per
/// rad/s). Near the gimbal lock (|cos pitch| < `min_cos`) cos pitch is clamped to
/// ±`min_cos`, so the rates stay bounded; the caller reports the lock.
#[must_use]
pub fn zyx_rate_matrix(angles: &Zyx, min_cos: f64) -> Matrix3<f64> {
    let (sy, cy) = math::sin_cos(angles.yaw);
    let (sp, mut cp) = math::sin_cos(angles.pitch);
    if cp.abs() < min_cos {
        cp = if cp < 0.0 { -min_cos } else { min_cos };
    }
    let t = sp / cp;
    // Rows: yaw rate, pitch rate, roll rate.
    Matrix3::new(t * cy, t * sy, 1.0, -sy, cy, 0.0, cy / cp, sy / cp, 0.0)
}

//! Hip joint centres from pelvis markers: the Newington–Gage model as used by Vicon
//! Plug-in Gait (thesis eq. 8.1–8.4), in metres.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{IkError, math};

/// Pelvis markers, world frame, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PelvisMarkers {
    /// Left anterior superior iliac spine (LASI), m.
    pub lasi: Vector3<f64>,
    /// Right ASIS (RASI), m.
    pub rasi: Vector3<f64>,
    /// Sacrum, or the mid-point of LPSI and RPSI, m.
    pub sacrum: Vector3<f64>,
}

/// Subject measurements of the model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HjcSubject {
    /// Left leg length (ASIS → medial malleolus), m.
    pub left_leg_length: f64,
    /// Right leg length, m.
    pub right_leg_length: f64,
    /// Marker radius (mm of eq. 8.2–8.4), m. Plug-in Gait's default marker is 14 mm wide.
    pub marker_radius: f64,
}

/// Left and right hip joint centres, world frame, m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HipJointCentres {
    /// LHJC, m.
    pub left: Vector3<f64>,
    /// RHJC, m.
    pub right: Vector3<f64>,
}

/// θ of eq. 8.2–8.4, rad.
pub const NG_THETA: f64 = 0.5;
/// β of eq. 8.2–8.4, rad.
pub const NG_BETA: f64 = 0.314;

/// Asis–trochanter distance, eq. 8.1, converted from mm to m:
/// 0.1288 · L − 48.56 mm → 0.1288 · L − 0.04856 m.
#[must_use]
pub fn asis_troc_distance(leg_length: f64) -> f64 {
    0.1288 * leg_length - 0.048_56
}

/// HJC offset in the pelvis frame (x forward, y left, z up, origin mid-ASIS) for one side
/// (`sign` +1 left, −1 right), eq. 8.2–8.4: X = C cosθ sinβ − (T + r) cosβ,
/// Y = ±(aa − C sinθ), Z = −C cosθ cosβ − (T + r) sinβ, C = 0.115 L̄ − 0.0153 m.
///
/// Ruling: the thesis calls `aa` "the interAsis distance"; Plug-in Gait (the reference it
/// follows) uses *half* the inter-ASIS distance, and only that puts the HJC inside the
/// pelvis (with the full distance the HJCs land ~0.2 m from the midline, outside the
/// body). poise uses half.
#[must_use]
pub fn hjc_offset(
    leg_length: f64,
    mean_leg_length: f64,
    inter_asis: f64,
    marker_radius: f64,
    sign: f64,
) -> Vector3<f64> {
    let c = 0.115 * mean_leg_length - 0.0153;
    let t = asis_troc_distance(leg_length) + marker_radius;
    let (st, ct) = math::sin_cos(NG_THETA);
    let (sb, cb) = math::sin_cos(NG_BETA);
    let aa = 0.5 * inter_asis;
    Vector3::new(
        c * ct * sb - t * cb,
        sign * (aa - c * st),
        -c * ct * cb - t * sb,
    )
}

/// Both hip joint centres in the world from the pelvis markers (Newington–Gage, eq.
/// 8.1–8.4). The pelvis frame: origin at mid-ASIS, y from RASI to LASI, z ⟂ to the plane
/// of the three markers (up), x = y × z (forward).
pub fn hip_joint_centres(
    m: &PelvisMarkers,
    subject: &HjcSubject,
) -> Result<HipJointCentres, IkError> {
    let finite = |v: &Vector3<f64>| v.iter().all(|x| x.is_finite());
    if !(finite(&m.lasi) && finite(&m.rasi) && finite(&m.sacrum)) {
        return Err(IkError::InvalidInput("pelvis markers"));
    }
    for (v, n) in [
        (subject.left_leg_length, "left_leg_length"),
        (subject.right_leg_length, "right_leg_length"),
    ] {
        if !(v.is_finite() && v > 0.0) {
            return Err(IkError::InvalidLength(n));
        }
    }
    if !(subject.marker_radius.is_finite() && subject.marker_radius >= 0.0) {
        return Err(IkError::InvalidLength("marker_radius"));
    }
    let origin = 0.5 * (m.lasi + m.rasi);
    let yv = m.lasi - m.rasi;
    let inter_asis = yv.norm();
    let back = m.sacrum - origin;
    // Left × back points up when the sacrum is behind the ASIS line.
    let zv = yv.cross(&back);
    let (ny, nz) = (inter_asis, zv.norm());
    if !(ny > 1e-6 && nz > 1e-12) {
        return Err(IkError::InvalidInput("pelvis markers (collinear)"));
    }
    let y = yv / ny;
    let z = zv / nz;
    let x = y.cross(&z);
    let r = Matrix3::from_columns(&[x, y, z]);
    let mean = 0.5 * (subject.left_leg_length + subject.right_leg_length);
    let off = |l, s| hjc_offset(l, mean, inter_asis, subject.marker_radius, s);
    Ok(HipJointCentres {
        left: origin + r * off(subject.left_leg_length, 1.0),
        right: origin + r * off(subject.right_leg_length, -1.0),
    })
}

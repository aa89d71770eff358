//! Seed 000 appendix B: the CoM from the pelvis markers and the extrapolated CoPs from
//! the foot markers, and the ground level those CoPs are measured from.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::markers::{FootPoints, PelvisPoints};

/// CoM = mean of the four pelvis markers, Tiseo 2018 eq. B.1 (m).
///
/// Eq. B.1 gives x and y; z is the same mean (the pelvis height), which poise uses as
/// the CoM height above the ground (TS origin on the ground).
#[must_use]
pub fn pelvis_com(p: &PelvisPoints) -> Vector3<f64> {
    (p.left_asis + p.right_asis + p.left_psis + p.right_psis) * 0.25
}

/// Horizontal heading of the pelvis: the unit vector from the PSIS midpoint to the ASIS
/// midpoint projected on the ground, or `None` when the two coincide in plan view.
#[must_use]
pub fn pelvis_heading(p: &PelvisPoints) -> Option<[f64; 2]> {
    let d = (p.left_asis + p.right_asis - p.left_psis - p.right_psis) * 0.5;
    let n = crate::math::sqrt(d.x * d.x + d.y * d.y);
    (n > 1e-6 && n.is_finite()).then(|| [d.x / n, d.y / n])
}

/// Extrapolated CoP = (2·heel + MT1 + MT5)/4, Tiseo 2018 eq. B.2, before the ground
/// offset (m).
#[must_use]
pub fn extrapolated_cop_raw(f: &FootPoints) -> Vector3<f64> {
    (f.heel * 2.0 + f.mt1 + f.mt5) * 0.25
}

/// Extrapolated CoP of eq. B.2 with its height measured from the ground level
/// z_CoPg of that foot (m).
#[must_use]
pub fn extrapolated_cop(f: &FootPoints, z_copg: f64) -> Vector3<f64> {
    let mut c = extrapolated_cop_raw(f);
    c.z -= z_copg;
    c
}

/// z_CoPg per foot (eq. B.2): the height of the extrapolated CoP when the foot is flat on
/// the ground (m), index [`crate::side_index`].
///
/// From a static trial ([`GroundLevel::from_static`]) or, causally, from the running
/// minimum of each foot's CoP height ([`GroundLevel::track`]), the "heel minima" way.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroundLevel {
    /// z_CoPg of the left and right foot (m).
    pub z_copg: [f64; 2],
    /// `true` when the values came from a static trial and are not updated.
    pub fixed: bool,
}

impl Default for GroundLevel {
    /// Not yet known: tracks the minima from the first sample on.
    fn default() -> Self {
        Self {
            z_copg: [f64::INFINITY; 2],
            fixed: false,
        }
    }
}

impl GroundLevel {
    /// From one static-trial frame's feet (eq. B.2, z_CoPg).
    #[must_use]
    pub fn from_static(left: &FootPoints, right: &FootPoints) -> Self {
        Self {
            z_copg: [extrapolated_cop_raw(left).z, extrapolated_cop_raw(right).z],
            fixed: true,
        }
    }

    /// Updates the running minima with one frame (no-op when fixed or non-finite) and
    /// returns the current z_CoPg of `side_index` (the frame's own height before any
    /// minimum is known).
    pub fn track(&mut self, side_index: usize, raw_cop_z: f64) -> f64 {
        let Some(z) = self.z_copg.get_mut(side_index) else {
            return 0.0;
        };
        if !self.fixed && raw_cop_z.is_finite() && raw_cop_z < *z {
            *z = raw_cop_z;
        }
        if z.is_finite() { *z } else { 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    #[test]
    fn b1_and_b2_by_hand() {
        let p = PelvisPoints {
            left_asis: v(0.1, 0.12, 1.0),
            right_asis: v(0.1, -0.12, 1.0),
            left_psis: v(-0.1, 0.05, 1.04),
            right_psis: v(-0.1, -0.05, 1.04),
        };
        // x: (0.1+0.1-0.1-0.1)/4 = 0; y: 0; z: (1+1+1.04+1.04)/4 = 1.02.
        let c = pelvis_com(&p);
        assert!((c - v(0.0, 0.0, 1.02)).norm() < 1e-12);
        let h = pelvis_heading(&p).unwrap();
        assert!((h[0] - 1.0).abs() < 1e-12 && h[1].abs() < 1e-12);
        let f = FootPoints {
            heel: v(0.0, 0.1, 0.05),
            mt1: v(0.18, 0.08, 0.03),
            mt5: v(0.16, 0.14, 0.03),
            forefoot: v(0.2, 0.1, 0.03),
        };
        // x: (0 + 0.18 + 0.16)/4 = 0.085; y: (0.2+0.08+0.14)/4 = 0.105;
        // z: (0.1 + 0.03 + 0.03)/4 = 0.04, minus z_CoPg 0.04 → 0.
        let cop = extrapolated_cop(&f, 0.04);
        assert!((cop - v(0.085, 0.105, 0.0)).norm() < 1e-12);
        let g = GroundLevel::from_static(&f, &f);
        assert!((g.z_copg[0] - 0.04).abs() < 1e-12 && g.fixed);
    }

    #[test]
    fn ground_tracks_minimum() {
        let mut g = GroundLevel::default();
        assert_eq!(g.track(0, 0.05), 0.05);
        assert_eq!(g.track(0, 0.07), 0.05);
        assert_eq!(g.track(0, f64::NAN), 0.05);
        assert_eq!(g.track(0, 0.04), 0.04);
        assert_eq!(g.track(7, 0.04), 0.0);
    }
}

//! The body carried by the pendulum: mass and central inertia, with a documented
//! anthropometric default.
//!
//! Figure A1 of Menga 2021 (the biped's parameters) is not in the text, so the default
//! body is built from a cited anthropometric source instead: the segment table of
//! de Leva (1996, *J. Biomech.* 29(9):1223–1230, Table 4, male: mass fractions, centre of
//! mass positions and radii of gyration, segment lengths of the 1741 mm reference
//! subject) stacked in the standing posture with the joint heights of Winter (2009,
//! *Biomechanics and Motor Control of Human Movement*, 4th ed., fig. 4.1: ankle 0.039 H,
//! shoulder 0.818 H, shoulder width 0.259 H), arms hanging at the sides, summed with the
//! parallel-axis theorem. For 75 kg and 1.75 m this gives a CoM height of ≈ 0.98 m
//! (0.56 H, inside Winter's 0.55–0.57 H) and central moments of inertia of ≈ 11–12 kg m²
//! about the horizontal axes and ≈ 1.3 kg m² about the vertical axis.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, positive};

/// Mass and central inertia of the body the pendulum carries.
///
/// The inertia is expressed in the *body frame*: x forward (the way the body faces), y to
/// its left, z up when standing upright; origin at the centre of gravity (COG). Off-
/// diagonal terms are allowed and used (Menga 2021 appendix A, eq. A1–A2).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Central inertia tensor I (kg m²), symmetric positive semi-definite, body frame.
    pub inertia: Matrix3<f64>,
    /// Height of the COG above the ground when standing (m): the default pendulum
    /// length L of the push scenarios.
    pub com_height: f64,
}

impl Default for Body {
    /// A 75 kg, 1.75 m adult male from de Leva (1996) and Winter (2009), see the module
    /// docs.
    fn default() -> Self {
        Self::anthropometric(75.0, 1.75).unwrap_or(Self {
            mass: 75.0,
            inertia: Matrix3::from_diagonal(&Vector3::new(11.6, 11.0, 1.3)),
            com_height: 0.98,
        })
    }
}

impl Body {
    /// A body with the given mass (kg), central inertia (kg m², body frame) and standing
    /// COG height (m), checked: finite, m > 0, height > 0, I symmetric and positive
    /// semi-definite (a point mass, I = 0, is allowed).
    pub fn new(mass: f64, inertia: Matrix3<f64>, com_height: f64) -> Result<Self, FpeError> {
        let b = Self {
            mass,
            inertia,
            com_height,
        };
        b.validate()?;
        Ok(b)
    }

    /// Checks the invariants of [`Body::new`].
    pub fn validate(&self) -> Result<(), FpeError> {
        positive(self.mass, Quantity::Mass)?;
        positive(self.com_height, Quantity::PendulumLength)?;
        validate_inertia(&self.inertia)
    }

    /// Whole-body mass and central inertia of a standing adult of `mass` (kg) and
    /// `height` (m), from the de Leva (1996) segment table and Winter (2009) joint
    /// heights (module docs).
    pub fn anthropometric(mass: f64, height: f64) -> Result<Self, FpeError> {
        positive(mass, Quantity::Mass)?;
        positive(height, Quantity::Height)?;
        let (com, inertia) = crate::anthropometry::whole_body(mass, height);
        Self::new(mass, inertia, com.z)
    }
}

/// Symmetric (to 1e-9 relative) and positive semi-definite, every entry finite.
pub(crate) fn validate_inertia(i: &Matrix3<f64>) -> Result<(), FpeError> {
    if i.iter().any(|x| !x.is_finite()) {
        return Err(FpeError::NotFinite(Quantity::Inertia));
    }
    let scale = i.iter().fold(0.0_f64, |a, x| a.max(x.abs())).max(1e-300);
    if (i - i.transpose()).iter().any(|x| x.abs() > 1e-9 * scale) {
        return Err(FpeError::OutOfRange(Quantity::Inertia));
    }
    // Sylvester's criterion for semi-definiteness needs all principal minors ≥ 0.
    let tol = -1e-12 * scale;
    let m1 = [i[(0, 0)], i[(1, 1)], i[(2, 2)]];
    let m2 = [
        i[(0, 0)] * i[(1, 1)] - i[(0, 1)] * i[(1, 0)],
        i[(0, 0)] * i[(2, 2)] - i[(0, 2)] * i[(2, 0)],
        i[(1, 1)] * i[(2, 2)] - i[(1, 2)] * i[(2, 1)],
    ];
    if m1.iter().any(|&x| x < tol)
        || m2.iter().any(|&x| x < tol * scale)
        || i.determinant() < tol * scale * scale
    {
        return Err(FpeError::NotPositive(Quantity::Inertia));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_body_matches_published_ranges() {
        let b = Body::default();
        assert_eq!(b.mass, 75.0);
        // Winter (2009): whole-body CoM at 0.55–0.57 H of a standing adult.
        let rel = b.com_height / 1.75;
        assert!((0.53..=0.59).contains(&rel), "COG height {rel} H");
        // Horizontal moments: radius of gyration about the COG of a standing adult is
        // about 0.22 H..0.24 H (e.g. 75 kg · (0.4 m)² = 12 kg m²); vertical ≈ 1–2 kg m².
        for k in 0..2 {
            let r = crate::math::sqrt(b.inertia[(k, k)] / b.mass) / 1.75;
            assert!((0.18..0.28).contains(&r), "axis {k}: r = {r} H");
        }
        assert!(
            (0.6..3.0).contains(&b.inertia[(2, 2)]),
            "Izz {}",
            b.inertia[(2, 2)]
        );
        // Left/right symmetry: no xy or yz products of inertia.
        assert!(b.inertia[(0, 1)].abs() < 1e-12 && b.inertia[(1, 2)].abs() < 1e-12);
    }

    #[test]
    fn bad_bodies_are_rejected() {
        let i = Matrix3::identity();
        assert!(Body::new(0.0, i, 1.0).is_err());
        assert!(Body::new(1.0, -i, 1.0).is_err());
        assert!(Body::new(1.0, i, f64::NAN).is_err());
        let mut a = i;
        a[(0, 1)] = 5.0;
        assert!(Body::new(1.0, a, 1.0).is_err(), "asymmetric");
        a[(1, 0)] = 5.0;
        assert!(Body::new(1.0, a, 1.0).is_err(), "indefinite");
        assert!(Body::new(1.0, Matrix3::zeros(), 1.0).is_ok(), "point mass");
    }
}

//! The spherical inverted pendulum (SIP) of Menga 2021 §4 and appendix A.
//!
//! Configuration: the pivot (stance foot) A on the ground, the heading θ_z (rotation
//! about the vertical z) and the tilt θ (rotation about the rotated y axis ŷ′). The leg
//! frame F = R_z(θ_z) R_y(θ) carries the body rigidly; the COG is at
//! `L · (sin θ cos θ_z, sin θ sin θ_z, cos θ)` from A. Generalised speeds: γ = θ̇_z and
//! ω = θ̇, so the body's angular velocity is Ω = γ ẑ + ω ŷ′; in F components
//! Ω_F = (−γ sin θ, ω, γ cos θ). The massless swing leg (length L, hip at the COG) is
//! placed by α and α_z relative to the stance leg (fig. 2).
//!
//! Everything here is invariant under a rotation about z: θ_z enters only through the
//! positions it rotates.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::body::validate_inertia;
use crate::error::{FpeError, Quantity, finite, positive};
use crate::math::{atan, cos, sin, sin_cos, sqrt, tan};

/// Standard gravity g (m/s²), DESIGN.md §2.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Parameters of one SIP: mass, pendulum length, central inertia in the leg frame F.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sip {
    /// Mass m (kg), > 0.
    pub mass: f64,
    /// Pendulum length L, pivot to COG, also the swing-leg length (m), > 0.
    pub length: f64,
    /// Central inertia in the leg frame F (kg m²): I₁₁ about the in-plane horizontal
    /// axis (x of F), I₂₂ about the tilt axis ŷ′, I₃₃ about the leg. Appendix A's I_ij.
    pub inertia: Matrix3<f64>,
    /// Gravity g (m/s²), > 0.
    pub gravity: f64,
}

/// State of the SIP relative to its pivot (angles in rad, rates in rad/s).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SipState {
    /// Heading θ_z of the tilt plane (rad).
    pub theta_z: f64,
    /// Tilt θ from the vertical (rad); may be negative (COG behind the heading).
    pub theta: f64,
    /// Yaw rate γ = θ̇_z (rad/s).
    pub gamma: f64,
    /// Tilt rate ω = θ̇ (rad/s).
    pub omega: f64,
}

impl SipState {
    /// Every field finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.theta_z.is_finite()
            && self.theta.is_finite()
            && self.gamma.is_finite()
            && self.omega.is_finite()
    }
}

/// Rotation about z by `a` (rad).
#[must_use]
pub fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation about y by `a` (rad).
#[must_use]
pub fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(a);
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

/// The leg frame F = R_z(θ_z) R_y(θ) (world ← F).
#[must_use]
pub fn leg_frame(theta_z: f64, theta: f64) -> Matrix3<f64> {
    rot_z(theta_z) * rot_y(theta)
}

/// Body inertia (body frame, x forward) expressed in the leg frame of a body yawed by
/// `psi` (rad) about its leg relative to F: I_F = R_z(ψ) I_b R_z(ψ)ᵀ. ψ = 0 is model
/// (a) of §6 (falling forward), ψ = ±π/2 model (b) (falling sideways), ψ = π falling
/// backward.
#[must_use]
pub fn inertia_in_leg_frame(body_inertia: &Matrix3<f64>, psi: f64) -> Matrix3<f64> {
    let (s, c) = sin_cos(psi);
    yaw_inertia(body_inertia, s, c)
}

/// (sin π, cos π) as `libm::sincos(π)` gives them (sin π is the rounding of π's
/// representation error, not 0).
const SIN_COS_PI: (f64, f64) = (1.224_646_799_147_353_2e-16, -1.0);

/// [`inertia_in_leg_frame`] at ψ = π (a COG re-expressed past the top), the same values
/// without the argument reduction of sincos(π).
#[must_use]
pub(crate) fn inertia_yawed_by_pi(body_inertia: &Matrix3<f64>) -> Matrix3<f64> {
    yaw_inertia(body_inertia, SIN_COS_PI.0, SIN_COS_PI.1)
}

/// R I Rᵀ for R = R_z with sine `s` and cosine `c`, the products of the matrix product
/// `rot_z(ψ) * I * rot_z(ψ)ᵀ` in its order of summation with those by R's structural
/// zeros and ones left out (x·1 = x, x + 0·y = x: the same values; session 5).
fn yaw_inertia(i: &Matrix3<f64>, s: f64, c: f64) -> Matrix3<f64> {
    // A = R I: rows 0 and 1 mix, row 2 is I's.
    let a = |j: usize| {
        (
            c * i[(0, j)] + -s * i[(1, j)],
            s * i[(0, j)] + c * i[(1, j)],
            i[(2, j)],
        )
    };
    let (a0, a1, a2) = (a(0), a(1), a(2));
    // B = A Rᵀ: column 0 = c A₀ − s A₁, column 1 = s A₀ + c A₁, column 2 = A₂.
    let col = |x: (f64, f64, f64), y: (f64, f64, f64), p: f64, q: f64| {
        (x.0 * p + y.0 * q, x.1 * p + y.1 * q, x.2 * p + y.2 * q)
    };
    let (b0, b1) = (col(a0, a1, c, -s), col(a0, a1, s, c));
    Matrix3::new(b0.0, b1.0, a2.0, b0.1, b1.1, a2.1, b0.2, b1.2, a2.2)
}

impl Sip {
    /// Checked constructor: m, L, g > 0 and finite; I symmetric positive semi-definite.
    pub fn new(
        mass: f64,
        length: f64,
        inertia: Matrix3<f64>,
        gravity: f64,
    ) -> Result<Self, FpeError> {
        let s = Self {
            mass,
            length,
            inertia,
            gravity,
        };
        s.validate()?;
        Ok(s)
    }

    /// Checks the invariants of [`Sip::new`].
    pub fn validate(&self) -> Result<(), FpeError> {
        positive(self.mass, Quantity::Mass)?;
        positive(self.length, Quantity::PendulumLength)?;
        positive(self.gravity, Quantity::Gravity)?;
        validate_inertia(&self.inertia)
    }

    /// m L² (kg m²).
    fn ml2(&self) -> f64 {
        self.mass * self.length * self.length
    }

    /// Kinetic-energy matrix M(θ) in the order (ω, γ), so that KE = ½ uᵀ M u with
    /// u = (ω, γ) — Menga 2021 eq. A1 term by term:
    /// M_ωω = I₂₂ + mL², M_ωγ = I₂₃ cos θ − I₁₂ sin θ,
    /// M_γγ = I₃₃ cos²θ + I₁₁ sin²θ − 2 I₃₁ sin θ cos θ + mL² sin²θ.
    #[must_use]
    pub fn mass_matrix(&self, theta: f64) -> Matrix2<f64> {
        let (s, c) = sin_cos(theta);
        self.mass_matrix_sc(s, c)
    }

    /// [`Sip::mass_matrix`] from s = sin θ and c = cos θ.
    #[must_use]
    pub fn mass_matrix_sc(&self, s: f64, c: f64) -> Matrix2<f64> {
        let i = &self.inertia;
        let mww = i[(1, 1)] + self.ml2();
        let mwg = i[(1, 2)] * c - i[(0, 1)] * s;
        let mgg =
            i[(2, 2)] * c * c + i[(0, 0)] * s * s - 2.0 * i[(2, 0)] * s * c + self.ml2() * s * s;
        Matrix2::new(mww, mwg, mwg, mgg)
    }

    /// dM/dθ of [`Sip::mass_matrix`] (kg m²/rad).
    #[must_use]
    pub fn mass_matrix_dtheta(&self, theta: f64) -> Matrix2<f64> {
        let (s, c) = sin_cos(theta);
        self.mass_matrix_dtheta_sc(s, c)
    }

    /// [`Sip::mass_matrix_dtheta`] from s = sin θ and c = cos θ.
    #[must_use]
    pub fn mass_matrix_dtheta_sc(&self, s: f64, c: f64) -> Matrix2<f64> {
        let i = &self.inertia;
        let dwg = -i[(1, 2)] * s - i[(0, 1)] * c;
        let dgg =
            2.0 * (i[(0, 0)] - i[(2, 2)] + self.ml2()) * s * c - 2.0 * i[(2, 0)] * (c * c - s * s);
        Matrix2::new(0.0, dwg, dwg, dgg)
    }

    /// Kinetic energy KE (J), Menga 2021 eq. A1.
    #[must_use]
    pub fn kinetic_energy(&self, st: &SipState) -> f64 {
        let u = Vector2::new(st.omega, st.gamma);
        0.5 * u.dot(&(self.mass_matrix(st.theta) * u))
    }

    /// Potential energy m g L cos θ (J), zero at the pivot height.
    #[must_use]
    pub fn potential_energy(&self, theta: f64) -> f64 {
        self.mass * self.gravity * self.length * cos(theta)
    }

    /// Total energy T = KE + m g L cos θ (J), eq. 21.
    #[must_use]
    pub fn total_energy(&self, st: &SipState) -> f64 {
        self.kinetic_energy(st) + self.potential_energy(st.theta)
    }

    /// The energy of the upright pendulum at rest, m g L (J): the target of eq. 27.
    #[must_use]
    pub fn upright_energy(&self) -> f64 {
        self.mass * self.gravity * self.length
    }

    /// Vertical angular momentum about the pivot k^γ = ∂KE/∂γ (kg m²/s), Menga 2021
    /// eq. A2: −2 I₃₁ cos θ sin θ γ + (I₂₃ cos θ − I₁₂ sin θ) ω + I₃₃ cos²θ γ
    /// + I₁₁ sin²θ γ + m L² sin²θ γ.
    #[must_use]
    pub fn vertical_momentum(&self, st: &SipState) -> f64 {
        let m = self.mass_matrix(st.theta);
        m[(1, 0)] * st.omega + m[(1, 1)] * st.gamma
    }

    /// ([`Sip::total_energy`], [`Sip::vertical_momentum`]) of `st` (J, kg m²/s) from one
    /// sin/cos and one M(θ): the same bits as the two apart (libm's sincos is its sin and
    /// cos).
    #[must_use]
    pub(crate) fn energy_and_momentum(&self, st: &SipState) -> (f64, f64) {
        self.energy_and_momentum_sc(st, sin_cos(st.theta))
    }

    /// [`Sip::energy_and_momentum`] from (sin θ, cos θ) of the state's tilt.
    pub(crate) fn energy_and_momentum_sc(&self, st: &SipState, (s, c): (f64, f64)) -> (f64, f64) {
        let m = self.mass_matrix_sc(s, c);
        let u = Vector2::new(st.omega, st.gamma);
        let te = 0.5 * u.dot(&(m * u)) + self.mass * self.gravity * self.length * c;
        (te, m[(1, 0)] * st.omega + m[(1, 1)] * st.gamma)
    }

    /// COG relative to the pivot (m): L (sin θ cos θ_z, sin θ sin θ_z, cos θ).
    #[must_use]
    pub fn cog(&self, theta_z: f64, theta: f64) -> Vector3<f64> {
        let (s, c) = sin_cos(theta);
        Vector3::new(s * cos(theta_z), s * sin(theta_z), c) * self.length
    }

    /// COG velocity (m/s) = V^COG (ω, γ), the partial velocities of eq. 29.
    #[must_use]
    pub fn cog_velocity(&self, st: &SipState) -> Vector3<f64> {
        let (s, c) = sin_cos(st.theta);
        let (sz, cz) = sin_cos(st.theta_z);
        let l = self.length;
        Vector3::new(
            l * (c * cz * st.omega - s * sz * st.gamma),
            l * (c * sz * st.omega + s * cz * st.gamma),
            -l * s * st.omega,
        )
    }

    /// Swing foot B relative to the pivot (m) for swing angles α (inter-leg angle,
    /// positive ahead in the tilt plane) and α_z (rotation of the swing leg about the
    /// stance leg): B = COG − L R_F R_z(α_z) R_y(−α) ẑ (fig. 2a; fig. 2b is the same
    /// placement seen from a body yawed by ψ = ±π/2, see [`inertia_in_leg_frame`]).
    #[must_use]
    pub fn swing_foot(&self, theta_z: f64, theta: f64, alpha: f64, alpha_z: f64) -> Vector3<f64> {
        self.cog(theta_z, theta)
            - leg_frame(theta_z, theta) * swing_leg_direction(alpha, alpha_z) * self.length
    }

    /// Height B_z of the swing foot above the ground (m), eq. 22:
    /// B_z = L (cos θ (1 − cos α) − sin θ sin α cos α_z).
    #[must_use]
    pub fn swing_foot_height(&self, theta: f64, alpha: f64, alpha_z: f64) -> f64 {
        self.length * (cos(theta) * (1.0 - cos(alpha)) - sin(theta) * sin(alpha) * cos(alpha_z))
    }

    /// The tilt rates (ω, γ) that the conserved energy `t0` (J) and vertical momentum
    /// `k0` (kg m²/s) imply at tilt `theta` (eq. 21 and 23 solved in closed form by
    /// eliminating γ, the Routh reduction): with M = M(θ),
    /// γ = (k0 − M_ωγ ω)/M_γγ and ½ (M_ωω − M_ωγ²/M_γγ) ω² = t0 − m g L cos θ − k0²/(2 M_γγ).
    /// Returns `None` where the radicand is negative (the pendulum turns back before
    /// `theta`) or M_γγ vanishes; `omega_sign` picks the branch.
    #[must_use]
    pub fn rates_at(&self, theta: f64, t0: f64, k0: f64, omega_sign: f64) -> Option<(f64, f64)> {
        let (s, c) = sin_cos(theta);
        self.rates_at_sc(s, c, t0, k0, omega_sign)
    }

    /// [`Sip::rates_at`] from s = sin θ and c = cos θ.
    #[must_use]
    pub fn rates_at_sc(
        &self,
        s: f64,
        c: f64,
        t0: f64,
        k0: f64,
        omega_sign: f64,
    ) -> Option<(f64, f64)> {
        let m = self.mass_matrix_sc(s, c);
        let mgg = m[(1, 1)];
        if mgg <= 1e-300 {
            return None;
        }
        let meff = m[(0, 0)] - m[(0, 1)] * m[(0, 1)] / mgg;
        let rhs = 2.0 * (t0 - self.upright_energy() * c) - k0 * k0 / mgg;
        if meff <= 0.0 || rhs < 0.0 || !rhs.is_finite() {
            return None;
        }
        let omega = sqrt(rhs / meff) * if omega_sign < 0.0 { -1.0 } else { 1.0 };
        Some((omega, (k0 - m[(0, 1)] * omega) / mgg))
    }

    /// Tilt and yaw rates (ω, γ) from a COG velocity (m/s) at heading θ_z, tilt θ:
    /// the inverse of the first two rows of V^COG, eq. 29. Near θ = 0 (where γ does not
    /// move the COG) γ = 0; near θ = π/2 returns `None`.
    pub fn rates_from_cog_velocity(
        &self,
        theta_z: f64,
        theta: f64,
        v: &Vector3<f64>,
    ) -> Result<(f64, f64), FpeError> {
        finite(theta_z, Quantity::Angle)?;
        finite(theta, Quantity::Angle)?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(FpeError::NotFinite(Quantity::ComVelocity));
        }
        let (s, c) = sin_cos(theta);
        if c < 1e-6 {
            return Err(FpeError::OutOfRange(Quantity::Angle));
        }
        let (sz, cz) = sin_cos(theta_z);
        let along = v.x * cz + v.y * sz;
        let across = -v.x * sz + v.y * cz;
        let omega = along / (self.length * c);
        let gamma = if s.abs() < 1e-9 {
            0.0
        } else {
            across / (self.length * s)
        };
        Ok((omega, gamma))
    }
}

/// Direction of the swing leg from the hip to the foot, in the stance leg frame F,
/// negated: R_z(α_z) R_y(−α) ẑ = (−sin α cos α_z, −sin α sin α_z, cos α).
#[must_use]
pub fn swing_leg_direction(alpha: f64, alpha_z: f64) -> Vector3<f64> {
    // One sincos per angle (bit-identical to sin and cos apart, half the work).
    let ((sa, ca), (sz, cz)) = (sin_cos(alpha), sin_cos(alpha_z));
    Vector3::new(-sa * cz, -sa * sz, ca)
}

/// The swing angle α that puts the foot on the ground at tilt θ for a given α_z, eq. 22
/// solved in closed form: cos θ (1 − cos α) = sin θ sin α cos α_z ⇔
/// tan(α/2) = tan θ cos α_z, i.e. α = 2 atan(tan θ cos α_z).
#[must_use]
pub fn landing_alpha(theta: f64, alpha_z: f64) -> f64 {
    2.0 * atan(tan(theta) * cos(alpha_z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_of_pi_is_libms() {
        let (s, c) = libm::sincos(core::f64::consts::PI);
        assert_eq!(
            (s.to_bits(), c.to_bits()),
            (SIN_COS_PI.0.to_bits(), SIN_COS_PI.1.to_bits())
        );
        let i = Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        assert_eq!(
            inertia_yawed_by_pi(&i),
            inertia_in_leg_frame(&i, core::f64::consts::PI)
        );
    }

    #[test]
    fn yawed_inertia_is_the_matrix_product_to_the_bit() {
        // The hand-expanded R I Rᵀ against nalgebra's product rot_z(ψ) I rot_z(ψ)ᵀ
        // (a second formulation): equal values over ψ in (−2π, 2π) and full tensors.
        for k in 0..=4000 {
            let x = f64::from(k);
            let i = Matrix3::new(
                11.0 + libm::sin(x),
                0.5 * libm::cos(0.3 * x),
                0.8 * libm::sin(0.7 * x),
                0.5 * libm::cos(0.3 * x),
                12.0 + libm::cos(x),
                -0.6 * libm::sin(1.3 * x),
                0.8 * libm::sin(0.7 * x),
                -0.6 * libm::sin(1.3 * x),
                1.4,
            );
            let psi = core::f64::consts::TAU * (x / 2000.0 - 1.0);
            let r = rot_z(psi);
            let want = r * i * r.transpose();
            let got = inertia_in_leg_frame(&i, psi);
            for (a, b) in got.iter().zip(want.iter()) {
                assert!(a == b, "ψ = {psi}: {got} vs {want}");
            }
        }
    }

    #[test]
    fn energy_and_momentum_are_the_two_apart_to_the_bit() {
        let i = Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        let p = Sip::new(75.0, 0.98, i, STANDARD_GRAVITY).unwrap();
        for k in 0..=2000 {
            let x = f64::from(k);
            let st = SipState {
                theta_z: 0.0,
                theta: 1.2 * x / 2000.0,
                gamma: libm::sin(0.37 * x),
                omega: libm::cos(0.11 * x) * 2.0,
            };
            let (te, kg) = p.energy_and_momentum(&st);
            assert_eq!(te.to_bits(), p.total_energy(&st).to_bits(), "{st:?}");
            assert_eq!(kg.to_bits(), p.vertical_momentum(&st).to_bits(), "{st:?}");
        }
    }

    fn sip() -> Sip {
        let i = Matrix3::new(11.0, 0.4, 0.7, 0.4, 12.0, -0.3, 0.7, -0.3, 1.5);
        Sip::new(75.0, 1.0, i, STANDARD_GRAVITY).unwrap()
    }

    #[test]
    fn kinetic_energy_equals_rigid_body_energy() {
        // Second formulation: ½ m |v_G|² + ½ Ωᵀ I_w Ω in world coordinates.
        let p = sip();
        let st = SipState {
            theta_z: 0.7,
            theta: 0.3,
            gamma: -0.8,
            omega: 1.1,
        };
        let r = leg_frame(st.theta_z, st.theta);
        let iw = r * p.inertia * r.transpose();
        let y1 = Vector3::new(-sin(st.theta_z), cos(st.theta_z), 0.0);
        let w = Vector3::z() * st.gamma + y1 * st.omega;
        let v = w.cross(&p.cog(st.theta_z, st.theta));
        let ke = 0.5 * p.mass * v.norm_squared() + 0.5 * w.dot(&(iw * w));
        assert!((ke - p.kinetic_energy(&st)).abs() < 1e-10 * ke);
        assert!((v - p.cog_velocity(&st)).norm() < 1e-12);
        // k^γ is the z component of the angular momentum about the pivot.
        let h = p.cog(st.theta_z, st.theta).cross(&v) * p.mass + iw * w;
        assert!((h.z - p.vertical_momentum(&st)).abs() < 1e-10 * h.norm());
    }

    #[test]
    fn mass_matrix_derivative_matches_finite_difference() {
        let p = sip();
        let h = 1e-6;
        let fd = (p.mass_matrix(0.4 + h) - p.mass_matrix(0.4 - h)) / (2.0 * h);
        assert!((fd - p.mass_matrix_dtheta(0.4)).norm() < 1e-6);
    }

    #[test]
    fn landing_alpha_puts_the_foot_on_the_ground() {
        let p = sip();
        for &(th, az) in &[(0.1, 0.0), (0.3, 0.5), (0.6, -1.0)] {
            let a = landing_alpha(th, az);
            assert!(p.swing_foot_height(th, a, az).abs() < 1e-12);
            assert!(p.swing_foot(0.2, th, a, az).z.abs() < 1e-12);
            // Planar check by hand: α_z = 0 gives the mirror image, α = 2θ, step 2 L sin θ.
            if az == 0.0 {
                assert!((a - 2.0 * th).abs() < 1e-12);
                assert!((p.swing_foot(0.0, th, a, 0.0).x - 2.0 * sin(th)).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn rates_at_inverts_energy_and_momentum() {
        let p = sip();
        let st = SipState {
            theta_z: 0.0,
            theta: 0.25,
            gamma: 0.3,
            omega: 0.9,
        };
        let (w, g) = p
            .rates_at(0.25, p.total_energy(&st), p.vertical_momentum(&st), 1.0)
            .unwrap();
        assert!((w - 0.9).abs() < 1e-12 && (g - 0.3).abs() < 1e-12);
    }

    #[test]
    fn eq29_inverts_cog_velocity() {
        let p = sip();
        let st = SipState {
            theta_z: -0.4,
            theta: 0.2,
            gamma: 0.5,
            omega: 0.7,
        };
        let v = p.cog_velocity(&st);
        let (w, g) = p.rates_from_cog_velocity(st.theta_z, st.theta, &v).unwrap();
        assert!((w - 0.7).abs() < 1e-12 && (g - 0.5).abs() < 1e-12);
    }
}

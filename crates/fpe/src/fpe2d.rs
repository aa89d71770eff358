//! The planar foot placement estimator of Wight, Kubica & Wang 2008 (*J. Comput.
//! Nonlinear Dyn.* 3:011009; Wight 2008 thesis ch. 3).
//!
//! A rigid inverted pendulum of mass m and central inertia I (about the axis normal to
//! the plane) pivots on its stance foot; its COG is at height h with velocity (v_x, v_z).
//! The foot lands *now* at the ground point P, a distance d ahead of the COG, with a leg
//! that reaches the COG (L′ = √(d² + h²)). The impact is inelastic and does not slip,
//! so the angular momentum about P is conserved:
//!
//! H_P = I φ̇ + m (h v_x + d v_z),   φ̇⁺ = H_P / (I + m L′²),
//!
//! where φ̇ = (v_x h_s − v_z x_s)/|r|² is the pendulum's rate about its stance pivot.
//! The FPE is the d for which the pendulum then just reaches upright at rest:
//!
//! f(d) = H_P² / (2 (I + m L′²)) − m g (L′ − h) = 0.
//!
//! For a point mass with v_z = 0 this is the cubic 2 g L′³ − 2 g h L′² − h² v_x² = 0,
//! solved by Cardano ([`point_mass_closed_form`]).

use serde::{Deserialize, Serialize};

use crate::error::{FpeError, Quantity, finite, non_negative, positive};
use crate::math::{atan2, cbrt, sqrt};

/// Planar state of the pendulum (stance pivot at the origin of the plane).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanarState {
    /// COG horizontal offset from the stance pivot x_s (m), along the motion.
    pub x: f64,
    /// COG height above the ground h (m), > 0.
    pub h: f64,
    /// COG horizontal velocity v_x (m/s).
    pub vx: f64,
    /// COG vertical velocity v_z (m/s).
    pub vz: f64,
}

/// The FPE answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fpe2d {
    /// Landing point ahead of the COG's ground projection d (m), signed along x.
    pub distance: f64,
    /// Landing point relative to the stance pivot x_s + d (m).
    pub from_pivot: f64,
    /// Leg angle at the landing φ = atan(d / h) (rad).
    pub leg_angle: f64,
    /// Rate about the new pivot after the impact φ̇⁺ (rad/s).
    pub rate_after: f64,
    /// Kinetic energy before (J).
    pub kinetic_before: f64,
    /// Kinetic energy after (J).
    pub kinetic_after: f64,
}

impl Fpe2d {
    /// Energy lost in the impact (J).
    #[must_use]
    pub fn energy_loss(&self) -> f64 {
        self.kinetic_before - self.kinetic_after
    }
}

/// The input checks of [`fpe2d`], alone: `Ok` exactly when `fpe2d` would not refuse.
pub(crate) fn check(
    st: &PlanarState,
    mass: f64,
    inertia: f64,
    gravity: f64,
) -> Result<(), FpeError> {
    positive(mass, Quantity::Mass)?;
    non_negative(inertia, Quantity::Inertia)?;
    positive(gravity, Quantity::Gravity)?;
    finite(st.x, Quantity::ComPosition)?;
    if positive(st.h, Quantity::ComPosition).is_err() {
        return Err(FpeError::OutOfRange(Quantity::ComPosition));
    }
    finite(st.vx, Quantity::ComVelocity)?;
    finite(st.vz, Quantity::ComVelocity)?;
    Ok(())
}

/// Solves the planar FPE (bracketing then Illinois regula falsi, ≤ 64 + 100
/// evaluations). `inertia` is I about the COG (kg m²), ≥ 0.
pub fn fpe2d(st: &PlanarState, mass: f64, inertia: f64, gravity: f64) -> Result<Fpe2d, FpeError> {
    check(st, mass, inertia, gravity)?;
    let r2 = st.x * st.x + st.h * st.h;
    let rate = (st.vx * st.h - st.vz * st.x) / r2;
    let h0 = inertia * rate + mass * st.h * st.vx;
    // Mirror so that the momentum at d = 0 is ≥ 0; the FPE then lies at d ≥ 0.
    let sgn = if h0 < 0.0 { -1.0 } else { 1.0 };
    let (vx, rate_m) = (sgn * st.vx, sgn * rate);
    let f = |d: f64| {
        let l = sqrt(d * d + st.h * st.h);
        let hp = inertia * rate_m + mass * (st.h * vx + d * st.vz);
        let j = inertia + mass * l * l;
        hp * hp / (2.0 * j) - mass * gravity * (l - st.h)
    };
    let mut lo = 0.0;
    let mut hi = st.h.max(1e-3);
    let (mut flo, mut fhi) = (f(lo), f(hi));
    let mut n = 0;
    while fhi > 0.0 && n < 64 {
        lo = hi;
        flo = fhi;
        hi *= 2.0;
        fhi = f(hi);
        n += 1;
    }
    let d = if flo <= 0.0 {
        lo
    } else if fhi > 0.0 || !fhi.is_finite() {
        hi
    } else {
        illinois(f, lo, hi, flo, fhi, 100)
    };
    let l2 = d * d + st.h * st.h;
    let hp = inertia * rate_m + mass * (st.h * vx + d * st.vz);
    let rate_after = hp / (inertia + mass * l2);
    let kinetic_before = 0.5 * mass * (st.vx * st.vx + st.vz * st.vz) + 0.5 * inertia * rate * rate;
    let kinetic_after = 0.5 * (inertia + mass * l2) * rate_after * rate_after;
    Ok(Fpe2d {
        distance: sgn * d,
        from_pivot: st.x + sgn * d,
        leg_angle: atan2(sgn * d, st.h),
        rate_after: sgn * rate_after,
        kinetic_before,
        kinetic_after,
    })
}

/// Illinois regula falsi on a bracket with f(lo) > 0 ≥ f(hi), `cap` iterations at most.
pub(crate) fn illinois(
    f: impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
    mut flo: f64,
    mut fhi: f64,
    cap: u32,
) -> f64 {
    let mut side = 0;
    for _ in 0..cap {
        let x = (lo * fhi - hi * flo) / (fhi - flo);
        let x = if x.is_finite() && x > lo && x < hi {
            x
        } else {
            0.5 * (lo + hi)
        };
        let fx = f(x);
        if fx == 0.0 || (hi - lo) <= 1e-15 * hi.abs().max(1.0) {
            return x;
        }
        if fx > 0.0 {
            lo = x;
            flo = fx;
            if side == -1 {
                fhi *= 0.5;
            }
            side = -1;
        } else {
            hi = x;
            fhi = fx;
            if side == 1 {
                flo *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

/// The point-mass FPE with v_z = 0 in closed form (Cardano): the distance d ≥ 0 ahead
/// of the COG for speed |v_x| (m/s) at height h (m). L′ = t + h/3 with
/// t³ + p t + q = 0, p = −h²/3, q = −2h³/27 − h² v_x²/(2g).
#[must_use]
pub fn point_mass_closed_form(h: f64, vx: f64, gravity: f64) -> f64 {
    let c = h * h * vx * vx / (2.0 * gravity);
    let p = -h * h / 3.0;
    let q = -2.0 * h * h * h / 27.0 - c;
    let disc = (q / 2.0) * (q / 2.0) + (p / 3.0) * (p / 3.0) * (p / 3.0);
    let s = sqrt(disc.max(0.0));
    let t = cbrt(-q / 2.0 + s) + cbrt(-q / 2.0 - s);
    let l = t + h / 3.0;
    sqrt((l * l - h * h).max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: f64 = 9.81;

    #[test]
    fn point_mass_reduces_to_closed_form() {
        for &v in &[0.05, 0.3, 0.8, 1.5, -0.6] {
            let st = PlanarState {
                x: 0.0,
                h: 1.0,
                vx: v,
                vz: 0.0,
            };
            let r = fpe2d(&st, 70.0, 0.0, G).unwrap();
            let d = point_mass_closed_form(1.0, v, G);
            assert!(
                (r.distance - d.copysign(v)).abs() < 1e-9,
                "v={v}: {} vs {d}",
                r.distance
            );
        }
    }

    #[test]
    fn zero_velocity_needs_no_step() {
        let r = fpe2d(
            &PlanarState {
                x: 0.0,
                h: 1.0,
                vx: 0.0,
                vz: 0.0,
            },
            70.0,
            12.0,
            G,
        )
        .unwrap();
        assert_eq!(r.distance, 0.0);
        assert_eq!(r.energy_loss(), 0.0);
    }

    #[test]
    fn small_speed_limit_is_the_capture_point() {
        // L′ ≈ h + d²/(2h) ⇒ h² v² ≈ g h d² ⇒ d ≈ v √(h/g), the LIPM capture point.
        let v = 0.01;
        let d = fpe2d(
            &PlanarState {
                x: 0.0,
                h: 0.9,
                vx: v,
                vz: 0.0,
            },
            70.0,
            0.0,
            G,
        )
        .unwrap()
        .distance;
        let cp = v * sqrt(0.9 / G);
        assert!((d - cp).abs() < 1e-3 * cp, "{d} vs {cp}");
    }

    #[test]
    fn energy_bookkeeping_across_the_impact() {
        // Carnot: the loss equals the kinetic energy of the velocity jump,
        // ½ m |Δv|² + ½ I Δφ̇², computed from the post-impact velocity of the COG.
        let st = PlanarState {
            x: 0.12,
            h: 0.95,
            vx: 0.7,
            vz: -0.09,
        };
        let (m, i) = (70.0, 11.0);
        let r = fpe2d(&st, m, i, G).unwrap();
        let rate = (st.vx * st.h - st.vz * st.x) / (st.x * st.x + st.h * st.h);
        let d = r.distance;
        // Post-impact COG velocity: φ̇⁺ × (P → G) with P → G = (−d, h).
        let (vx1, vz1) = (r.rate_after * st.h, r.rate_after * d);
        let carnot = 0.5 * m * ((vx1 - st.vx).powi(2) + (vz1 - st.vz).powi(2))
            + 0.5 * i * (r.rate_after - rate).powi(2);
        assert!(r.energy_loss() >= 0.0);
        assert!(
            (r.energy_loss() - carnot).abs() < 1e-9 * r.kinetic_before,
            "{} vs {carnot}",
            r.energy_loss()
        );
        // And after the impact exactly m g (L′ − h) remains to climb.
        let l = (d * d + st.h * st.h).sqrt();
        assert!((r.kinetic_after - m * G * (l - st.h)).abs() < 1e-8 * r.kinetic_before);
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let st = PlanarState {
            x: 0.0,
            h: f64::NAN,
            vx: 0.0,
            vz: 0.0,
        };
        assert!(fpe2d(&st, 70.0, 0.0, G).is_err());
        let st = PlanarState {
            x: 0.0,
            h: 1.0,
            vx: f64::INFINITY,
            vz: 0.0,
        };
        assert!(fpe2d(&st, 70.0, 0.0, G).is_err());
    }
}

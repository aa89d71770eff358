//! The reduced SFPE problem: eq. 21–23 in closed form, the lean residual of eq. 27–28
//! and the free-flight quadrature that fixes θ_z⁻ and the time to impact.

use nalgebra::{Matrix2, Vector2, Vector3};

use super::half::HalfTrig;
use crate::impact::{Impact, impact_sc};
use crate::math::{atan, sin_cos, sqrt, tan};
use crate::sip::{Sip, SipState};

/// Gauss–Legendre nodes and weights on [0, 1], 8 points.
pub(super) const GL8: [(f64, f64); 8] = {
    const X: [f64; 4] = [
        0.183_434_642_495_649_8,
        0.525_532_409_916_329,
        0.796_666_477_413_626_7,
        0.960_289_856_497_536_3,
    ];
    const W: [f64; 4] = [
        0.362_683_783_378_362,
        0.313_706_645_877_887_3,
        0.222_381_034_453_374_5,
        0.101_228_536_290_376_3,
    ];
    let mut t = [(0.0, 0.0); 8];
    let mut i = 0;
    while i < 4 {
        t[2 * i] = (0.5 * (1.0 - X[i]), 0.5 * W[i]);
        t[2 * i + 1] = (0.5 * (1.0 + X[i]), 0.5 * W[i]);
        i += 1;
    }
    t
};

/// Sines and cosines of θ⁻ (s, c), α (sa, ca) and cos α_z at an [`Problem::eval`].
pub(super) struct Trig {
    pub(super) s: f64,
    pub(super) c: f64,
    pub(super) sa: f64,
    pub(super) ca: f64,
    pub(super) cz: f64,
}

/// The problem data shared by the residual evaluations.
pub(super) struct Problem<'a> {
    pub(super) sip: &'a Sip,
    pub(super) t0: f64,
    pub(super) k0: f64,
    pub(super) theta0: f64,
    /// tan θ₀, the floor of tan θ⁻.
    pub(super) tan0: f64,
    /// m L √(gL) (kg m²/s), the scale of eq. 28's residual.
    pub(super) kref: f64,
}

impl Problem<'_> {
    /// The pre-impact state (with θ_z⁻ = 0) and the impact at x = (α, α_z), with the
    /// sines and cosines it took (each once, shared by eq. 21–24 and the caller's
    /// re-check). θ⁻ from eq. 22 inverted: tan θ = tan(α/2) / cos α_z.
    pub(super) fn eval(&self, x: &Vector2<f64>) -> Option<(SipState, Impact, Trig)> {
        let ((sa, ca), (sz, cz)) = (sin_cos(x.x), sin_cos(x.y));
        let th = atan(tan(0.5 * x.x) / cz).max(self.theta0);
        let (s, c) = sin_cos(th);
        let (w, g) = self.sip.rates_at_sc(s, c, self.t0, self.k0, 1.0)?;
        let pre = SipState {
            theta_z: 0.0,
            theta: th,
            gamma: g,
            omega: w,
        };
        // swing_leg_direction(α, α_z) from the same sines and cosines.
        let d = Vector3::new(-sa * cz, -sa * sz, ca);
        let imp = impact_sc(self.sip, &pre, (s, c), &d)?;
        Some((pre, imp, Trig { s, c, sa, ca, cz }))
    }

    /// Residuals of eq. 27 and 28, dimensionless — the lean form of [`crate::impact()`] in the
    /// pre-impact heading frame (θ_z⁻ = 0), four transcendentals per call:
    /// tan θ⁻ = tan(α/2)/cos α_z; k^γ⁺ = ẑ·H_B⁻ (the γ row of P⁺u⁺ = Sᵀ𝕄ν⁻);
    /// KE⁺ = ½ u⁺ᵀ (Sᵀ𝕄ν⁻). The sign of ŷ″ is immaterial to both. The inertia terms
    /// are taken in the leg frame (aᵀ I_F b with a = R_yᵀ v), so I_W is never formed.
    pub(super) fn residual(&self, x: &Vector2<f64>) -> Vector2<f64> {
        self.residual_at(&self.trig(x)).0
    }

    /// The sines and cosines of the residual at x = (α, α_z): libm's of α and α_z, θ⁻'s
    /// from tan θ⁻ = tan(α/2)/cos α_z = sin α/(1 + cos α)/cos α_z (floored at tan θ₀).
    pub(super) fn trig(&self, x: &Vector2<f64>) -> HalfTrig {
        let (sa, ca) = sin_cos(x.x);
        let (sz, cz) = sin_cos(x.y);
        HalfTrig::from_sines(sa, ca, sz, cz, (sa / (1.0 + ca) / cz).max(self.tan0))
    }

    /// Eq. 27–28 from the sines and cosines `h` of a step, and whether the pendulum
    /// heads for upright after the impact (ω⁺ < 0 about ŷ″ = ẑ × r̂_BG, as the verdict
    /// reads it); NaN (and `false`) where eq. 21 or the impact has no solution.
    #[inline(always)]
    pub(super) fn residual_at(&self, h: &HalfTrig) -> (Vector2<f64>, bool) {
        let nan = (Vector2::repeat(f64::NAN), false);
        let sip = self.sip;
        let Some((w, g)) = sip.rates_at_sc(h.s, h.c, self.t0, self.k0, 1.0) else {
            return nan;
        };
        let l = sip.length;
        // r_BG = R_y(θ⁻) (−sin α cos α_z, −sin α sin α_z, cos α) L.
        let b = (-h.sa * h.cz * l, -h.sa * h.sz * l, h.ca * l);
        let Some((u, rhs)) = self.post_impact(h.s, h.c, w, g, b) else {
            return nan;
        };
        let e = sip.upright_energy();
        let te = 0.5 * u.dot(&rhs) + e * h.c;
        (Vector2::new((te - e) / e, rhs.y / self.kref), u.x < 0.0)
    }

    /// The post-impact rates u⁺ = (ω⁺, γ⁺) (in the heading frame, ŷ″ = ẑ × r̂_BG,h) and
    /// Sᵀ𝕄ν⁻ from sin θ⁻, cos θ⁻, the pre-impact rates and r_BG in the leg's heading-frame
    /// coordinates before R_y(θ⁻) (m); `None` where P⁺ is singular.
    #[inline(always)]
    pub(super) fn post_impact(
        &self,
        s: f64,
        c: f64,
        w: f64,
        g: f64,
        (bx, by, bz): (f64, f64, f64),
    ) -> Option<(Vector2<f64>, Vector2<f64>)> {
        let sip = self.sip;
        let l = sip.length;
        // Heading frame (θ_z⁻ = 0): R_y(θ⁻) takes leg-frame vectors to it, so with
        // a = R_yᵀ v the rotational terms vᵀ I_W w are aᵀ I_F b — no I_W to build.
        // The products with the zero components of r_AG = L (sin θ⁻, 0, cos θ⁻),
        // Ω⁻ = (0, ω, γ), ŷ″ = (ŷ″_x, ŷ″_y, 0) and ẑ are left out: the same sums to the
        // bit (x + 0 = x), a fifth fewer operations.
        let (sl, cl) = (s * l, c * l);
        let r_bg = Vector3::new(c * bx + s * bz, by, -s * bx + c * bz);
        // v⁻ = Ω⁻ × r_AG.
        let v_pre = Vector3::new(w * cl, g * sl, -(w * sl));
        let rh = sqrt(r_bg.x * r_bg.x + r_bg.y * r_bg.y);
        let (y2x, y2y) = if rh > 0.0 {
            (-r_bg.y / rh, r_bg.x / rh)
        } else {
            (0.0, 1.0)
        };
        let m = sip.mass;
        let i = &sip.inertia;
        // Post-impact partial velocities (ŷ″ × r_BG, ŷ″) and (ẑ × r_BG, ẑ).
        let sv0 = Vector3::new(y2y * r_bg.z, -(y2x * r_bg.z), y2x * r_bg.y - y2y * r_bg.x);
        let (sv1x, sv1y) = (-r_bg.y, r_bg.x);
        // Leg-frame ŷ″, ẑ and Ω⁻: (c x − s z, y, s x + c z).
        let a0 = Vector3::new(c * y2x, y2y, s * y2x);
        let a1 = Vector3::new(-s, 0.0, c);
        let b = Vector3::new(-(s * g), w, c * g);
        let (ia0, ia1) = (i * a0, i * a1);
        let dot1 = |v: &Vector3<f64>| sv1x * v.x + sv1y * v.y; // ẑ × r_BG · v
        let dot_a1 = |v: &Vector3<f64>| -s * v.x + c * v.z; // a1 · v
        let p = Matrix2::new(
            m * sv0.dot(&sv0) + a0.dot(&ia0),
            m * (sv0.x * sv1x + sv0.y * sv1y) + dot_a1(&ia0),
            m * dot1(&sv0) + a0.dot(&ia1),
            m * (sv1x * sv1x + sv1y * sv1y) + dot_a1(&ia1),
        );
        let rhs = Vector2::new(
            m * sv0.dot(&v_pre) + b.dot(&ia0),
            m * dot1(&v_pre) + b.dot(&ia1),
        );
        let u = crate::impact::solve2(&p, &rhs)?;
        Some((u, rhs))
    }

    /// (θ_z⁻ − θ_z0, time to impact) by quadrature of γ/ω and 1/ω over θ.
    pub(super) fn flight(&self, theta_pre: f64) -> (f64, f64) {
        let d = theta_pre - self.theta0;
        let (mut dz, mut t) = (0.0, 0.0);
        for &(s, w) in &GL8 {
            let th = self.theta0 + d * s * s;
            if let Some((om, ga)) = self.sip.rates_at(th, self.t0, self.k0, 1.0)
                && om > 0.0
            {
                dz += w * 2.0 * d * s * ga / om;
                t += w * 2.0 * d * s / om;
            }
        }
        (dz, t)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::error::{FpeError, Quantity};
    use crate::sfpe::SfpeSettings;
    use crate::sip::STANDARD_GRAVITY;

    /// The test SIP: 75 kg, 0.98 m, a full inertia tensor (kg m²).
    pub(in crate::sfpe) fn test_sip() -> Sip {
        let i = nalgebra::Matrix3::new(11.0, 0.5, 0.8, 0.5, 12.0, -0.6, 0.8, -0.6, 1.4);
        Sip::new(75.0, 0.98, i, STANDARD_GRAVITY).unwrap()
    }

    /// The residual's problem for a fall from (θ, γ, ω) with θ_z = 0 (rad, rad/s).
    pub(in crate::sfpe) fn problem_at(
        sip: &Sip,
        theta: f64,
        gamma: f64,
        omega: f64,
    ) -> Problem<'_> {
        let now = SipState {
            theta_z: 0.0,
            theta,
            gamma,
            omega,
        };
        Problem {
            sip,
            t0: sip.total_energy(&now),
            k0: sip.vertical_momentum(&now),
            theta0: theta,
            tan0: tan(theta),
            kref: 75.0 * 0.98 * sqrt(STANDARD_GRAVITY * 0.98),
        }
    }

    #[test]
    fn lean_residual_equals_the_full_impact() {
        // Two formulations of eq. 27–28: the lean heading-frame residual and the full
        // impact of `impact()` at the same (α, α_z).
        let sip = test_sip();
        let p = problem_at(&sip, 0.1, 0.2, 0.7);
        for x in [
            Vector2::new(0.3, 0.0),
            Vector2::new(0.5, 0.2),
            Vector2::new(0.7, -0.4),
        ] {
            let (pre, imp, _) = p.eval(&x).unwrap();
            let e = sip.upright_energy();
            let full = Vector2::new(
                (imp.kinetic_after + sip.potential_energy(pre.theta) - e) / e,
                imp.vertical_momentum_after / p.kref,
            );
            assert!(
                (p.residual(&x) - full).amax() < 1e-12,
                "{x:?}: {:?} vs {full:?}",
                p.residual(&x)
            );
        }
    }

    #[test]
    fn planar_residual_is_the_residual_at_zero_yaw_bit_for_bit() {
        // The bracket's residual leaves out the terms α_z = 0 zeroes; it must be the
        // general residual at (α, 0) exactly, over α in the box for assorted states.
        let sip = test_sip();
        let mut finite = 0;
        for (theta, gamma, omega) in [
            (0.1, 0.2, 0.7),
            (0.05, -0.6, 0.2),
            (0.3, 0.0, 1.5),
            (0.2, 0.9, 0.0),
        ] {
            let p = problem_at(&sip, theta, gamma, omega);
            for k in 0..=1000 {
                let alpha = 2.0 * theta + (1.05 - 2.0 * theta) * f64::from(k) / 1000.0;
                let (a, b) = (
                    p.residual(&Vector2::new(alpha, 0.0)),
                    p.residual_planar(alpha),
                );
                if a.x.is_nan() {
                    assert!(b.x.is_nan());
                    continue;
                }
                finite += 1;
                assert_eq!(
                    a.x.to_bits(),
                    b.x.to_bits(),
                    "({theta}, {gamma}, {omega}) at α = {alpha}"
                );
                assert_eq!(
                    a.y.to_bits(),
                    b.y.to_bits(),
                    "({theta}, {gamma}, {omega}) at α = {alpha}"
                );
            }
        }
        assert!(finite > 3500, "{finite}");
    }

    #[test]
    fn no_step_leaves_more_energy_than_the_fall_had() {
        // The bound behind the verdict's early EnergyShort: TE⁺ ≤ T₀ for every step
        // (Carnot: the impact only loses energy, §3), so r₂₇ ≤ (T₀ − mgL)/mgL. Brute
        // force over a 41 × 41 grid of the box for spinning, tilting and slow states,
        // each r₂₇ against the bound to round-off.
        let sip = test_sip();
        let e = sip.upright_energy();
        let states = [
            (0.1, 0.2, 0.7),
            (0.05, -0.6, 0.2),
            (0.2, 0.0, 0.05),
            (0.02, 1.0, 0.0),
        ];
        let mut finite_points = 0;
        for (theta, gamma, omega) in states {
            let p = problem_at(&sip, theta, gamma, omega);
            let bound = (p.t0 - e) / e;
            for a in 0..=40 {
                for z in 0..=40 {
                    let alpha = 2.0 * theta + (1.05 - 2.0 * theta) * f64::from(a) / 40.0;
                    let x = Vector2::new(alpha, -1.0 + f64::from(z) / 20.0);
                    let r = p.residual(&x);
                    if r.x.is_finite() {
                        finite_points += 1;
                        assert!(
                            r.x <= bound + 1e-13,
                            "({theta}, {gamma}, {omega}) at {x:?}: {} > {bound}",
                            r.x
                        );
                    }
                }
            }
        }
        assert!(finite_points > 4 * 1500, "{finite_points}");
    }

    #[test]
    fn heading_frame_omega_has_the_sign_of_the_full_omega_times_theta() {
        // The verdict reads "heads for upright" as ω⁺ < 0 about ŷ″ = ẑ × r̂_BG
        // (`post_impact`); the full impact signs θ⁺ and ŷ″ together. Over a grid of
        // steps, forwards, sideways and back: ω⁺(heading) ω⁺θ⁺(full) > 0 wherever both
        // are clear of zero, and the magnitudes agree.
        let sip = test_sip();
        let p = problem_at(&sip, 0.15, 0.4, 0.6);
        let (mut both_signs, mut n) = ([false; 2], 0);
        for a in 0..=20 {
            for z in 0..=20 {
                let x = Vector2::new(0.3 + 0.035 * f64::from(a), -1.0 + 0.1 * f64::from(z));
                let (pre, imp, Trig { s, c, sa, ca, cz }) = p.eval(&x).unwrap();
                let l = sip.length;
                let sz = libm::sin(x.y);
                let bxyz = (-sa * cz * l, -sa * sz * l, ca * l);
                let (u, _) = p.post_impact(s, c, pre.omega, pre.gamma, bxyz).unwrap();
                let full = imp.post.omega * imp.post.theta;
                if full.abs() > 1e-9 {
                    assert!(u.x * full > 0.0, "{x:?}: {} vs {full}", u.x);
                    assert!((u.x.abs() - imp.post.omega.abs()).abs() < 1e-9);
                    both_signs[usize::from(u.x > 0.0)] = true;
                    n += 1;
                }
            }
        }
        assert!(n > 400 && both_signs == [true, true], "{n} {both_signs:?}");
    }

    #[test]
    fn bad_settings_name_the_field() {
        let s = SfpeSettings {
            max_alpha_z: 2.0,
            ..SfpeSettings::default()
        };
        assert_eq!(s.validate(), Err(FpeError::OutOfRange(Quantity::MaxAlphaZ)));
        let s = SfpeSettings {
            max_step_length: f64::NAN,
            ..SfpeSettings::default()
        };
        assert_eq!(
            s.validate(),
            Err(FpeError::NotFinite(Quantity::MaxStepLength))
        );
    }
}

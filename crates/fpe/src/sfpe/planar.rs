//! The residual of eq. 27–28 on the bracket's line α_z = 0, the terms that α_z = 0
//! zeroes left out (fewer operations, the same bits).

use nalgebra::{Matrix2, Vector2, Vector3};

use super::problem::Problem;
use crate::math::{sin_cos, sqrt};

impl Problem<'_> {
    /// [`Problem::residual`] at (α, 0) — the bracket along α — bit for bit, with the
    /// terms that α_z = 0 makes exactly zero left out (sin α_z = 0, cos α_z = 1, so
    /// r_BG and ŷ″ have no y and no x component: x·1 = x, x·0 = ±0 and x ± 0 = x).
    pub(super) fn residual_planar(&self, alpha: f64) -> Vector2<f64> {
        let (sa, ca) = sin_cos(alpha);
        self.planar_at(sa, ca, (sa / (1.0 + ca)).max(self.tan0))
    }

    /// The planar residual from sin α, cos α and t = tan θ⁻.
    #[inline(always)]
    fn planar_at(&self, sa: f64, ca: f64, t: f64) -> Vector2<f64> {
        let nan = Vector2::repeat(f64::NAN);
        let sip = self.sip;
        let c = 1.0 / sqrt(1.0 + t * t);
        let s = t * c;
        let Some((w, g)) = sip.rates_at_sc(s, c, self.t0, self.k0, 1.0) else {
            return nan;
        };
        let l = sip.length;
        let (sl, cl) = (s * l, c * l);
        let (bx, bz) = (-sa * l, ca * l);
        let (rx, rz) = (c * bx + s * bz, -s * bx + c * bz);
        let v_pre = Vector3::new(w * cl, g * sl, -(w * sl));
        let rh = sqrt(rx * rx);
        let y2y = if rh > 0.0 { rx / rh } else { 1.0 };
        let m = sip.mass;
        let i = &sip.inertia;
        // ŷ″ = (0, y2y, 0): sv0 = (y2y r_z, 0, −y2y r_x), sv1 = (0, r_x), a0 = (0, y2y, 0).
        let (sv0x, sv0z) = (y2y * rz, -(y2y * rx));
        let a1 = Vector3::new(-s, 0.0, c);
        let b = Vector3::new(-(s * g), w, c * g);
        let ia0 = Vector3::new(i.m12 * y2y, i.m22 * y2y, i.m32 * y2y);
        let ia1 = i * a1;
        let dot_a1 = |v: &Vector3<f64>| -s * v.x + c * v.z;
        let p = Matrix2::new(
            m * (sv0x * sv0x + sv0z * sv0z) + y2y * ia0.y,
            dot_a1(&ia0),
            y2y * ia1.y,
            m * (rx * rx) + dot_a1(&ia1),
        );
        let rhs = Vector2::new(
            m * (sv0x * v_pre.x + sv0z * v_pre.z) + b.dot(&ia0),
            m * (rx * v_pre.y) + b.dot(&ia1),
        );
        let Some(u) = crate::impact::solve2(&p, &rhs) else {
            return nan;
        };
        let e = sip.upright_energy();
        let te = 0.5 * u.dot(&rhs) + e * c;
        Vector2::new((te - e) / e, rhs.y / self.kref)
    }
}

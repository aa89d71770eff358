//! Ground-plane geometry of one verdict for drawing: the BoS outline (Tiseo 2018 eq. 9,
//! DESIGN §3), built from the core's public `poise::saddle::{SaddleFrame, BaseOfSupport}`,
//! and the support polygon, the facade's own (`poise::support_polygon`). Nothing here is
//! judged: the verdict's margins are the core's; this only traces the borders they are
//! measured to, so a viewer can see them.

use nalgebra::Vector2;
use poise::saddle::{BaseOfSupport, SaddleFrame};
use poise::{Sample, Subject, SupportPolygon, Verdict};

/// Points on each circular arc of the BoS outline (per half).
pub const ARC_POINTS: usize = 12;

/// The saddle frame the core used for `v`, rebuilt from the verdict (s0, λ, D) and the
/// sample's right extrapolated CoP p_R: t = (s0 − p_R)·u / D (eq. A.2–A.5). `None` when
/// the verdict has no frame (invalid input, feet together).
#[must_use]
pub fn saddle_frame(v: &Verdict, s: &Sample) -> Option<SaddleFrame> {
    let origin = Vector2::new(v.saddle_point[0], v.saddle_point[1]);
    let (lambda, d) = (v.saddle_heading, v.cop_distance);
    if !(origin.iter().all(|c| c.is_finite()) && lambda.is_finite() && d.is_finite() && d > 0.0) {
        return None;
    }
    let x_axis = Vector2::new(lambda.cos(), lambda.sin());
    // x̂ = (u_y, −u_x)  ⇒  u = (−x̂_y, x̂_x).
    let y_axis = Vector2::new(-x_axis.y, x_axis.x);
    let right = s.feet[1].cop.xy();
    let t = (origin - right).dot(&y_axis) / d;
    t.is_finite().then_some(SaddleFrame {
        origin,
        x_axis,
        y_axis,
        lambda,
        cop_distance: d,
        t,
    })
}

/// Appends the closed BoS border of `bos` in TS (m) to `out` (first point repeated last):
/// per half (left y_SS ≥ 0, then right), the segment x_SS = ±d_h from y_SS = 0 to the rim,
/// the arc of radius r_i, the segment back to y_SS = 0; between the halves, the stretch
/// of y_SS = 0 where one half reaches further than the other (eq. 9).
pub fn bos_outline(frame: &SaddleFrame, bos: &BaseOfSupport, out: &mut Vec<Vector2<f64>>) {
    let dh = bos.heel_to_cop;
    let start = out.len();
    let mut push = |x: f64, y: f64| out.push(frame.to_task(Vector2::new(x, y)));
    for (r, sign) in [(bos.r_left, 1.0), (bos.r_right, -1.0)] {
        // Angles in SS measured from +x_SS; the left half runs 0 → π, the right π → 2π.
        let (a0, a1) = if r > dh {
            let rim = (r * r - dh * dh).sqrt();
            let a = rim.atan2(dh);
            // Up the front edge x = +d_h (left) or down the back edge x = −d_h (right).
            push(sign * dh, 0.0);
            (a, core::f64::consts::PI - a)
        } else {
            (0.0, core::f64::consts::PI)
        };
        // Equal steps by rotation: two sines and cosines per arc instead of one per
        // point (the points drift from the exact angles by ~1e-16·k, far below the
        // 0.1 mm the scene rounds to).
        let (step_sin, step_cos) = ((a1 - a0) / ARC_POINTS as f64).sin_cos();
        let (mut sin, mut cos) = a0.sin_cos();
        for _ in 0..=ARC_POINTS {
            push(sign * r * cos, sign * r * sin);
            (cos, sin) = (
                cos * step_cos - sin * step_sin,
                sin * step_cos + cos * step_sin,
            );
        }
        if r > dh {
            push(-sign * dh, 0.0);
        }
    }
    if let Some(&first) = out.get(start) {
        out.push(first);
    }
}

/// The support polygon of a sample, by the facade's own rule
/// ([`poise::support_polygon`]: the polygon `poise::Assessor` measures `zmp_margin`,
/// `cop_margin` and `capture_margin` to). `None` without area.
#[must_use]
pub fn support_polygon(s: &Sample, subject: &Subject) -> Option<SupportPolygon> {
    let mut polygon = SupportPolygon::default();
    poise::support_polygon(&mut polygon, s, subject);
    (!polygon.vertices().is_empty()).then_some(polygon)
}

#[cfg(test)]
mod tests;

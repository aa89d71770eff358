//! The support polygon: the convex hull of the loaded feet's ground points.
//!
//! Each foot gives its heel widened to ± 0.3·foot width across the foot axis (a heel
//! marker sits on the back of the calcaneus, the heel pad is about that wide), its MT1
//! and MT5 heads and its toe point, projected on the ground. A foot without markers
//! gives the rectangle of the subject's foot geometry about its extrapolated CoP
//! (d_h behind, `cop_to_toe` ahead, ± foot width/2), aligned with +x. Loaded feet only;
//! when no contact is known, both feet.
//!
//! The polygon is built in place in the caller's frame (it is a few hundred bytes:
//! moving it around in `Result`s and `Option`s cost more than building it), from the
//! feet as soles (`poise_zmp::Sole`): each sole's hull from its shape, two joined by
//! their bridges, the general hull only when a test is not clear (the same vertices,
//! bit for bit: tests/support_polygon.rs on every real trial).

use nalgebra::Vector2;
use poise_zmp::{ConvexPolygon, Sole};

use crate::sample::{FootSample, Sample};
use crate::subject::Subject;

/// Most hull vertices (two feet × five points, plus slack).
const MAX_VERTICES: usize = 12;

/// A support polygon (vertices in m, TS ground plane); no vertices when it spans no area
/// (its signed distances are NaN then).
pub type SupportPolygon = ConvexPolygon<MAX_VERTICES>;

/// Makes `support` the support polygon of the loaded feet of `s` (the rule in this
/// module's docs), the polygon [`crate::Assessor`] measures `zmp_margin`, `cop_margin` and
/// `capture_margin` to. Allocation-free; leaves no vertices when the points span no area.
pub fn support_polygon(support: &mut SupportPolygon, s: &Sample, subject: &Subject) {
    let mut soles = [Sole::Quad([Vector2::zeros(); 4]); 2];
    let mut n = 0;
    let any_known = s.feet.iter().any(|f| f.contact.loaded().is_some());
    for f in &s.feet {
        if f.contact.loaded().unwrap_or(!any_known)
            && let Some(slot) = soles.get_mut(n)
        {
            *slot = sole(f, subject);
            n += 1;
        }
    }
    // An error leaves no vertices: the margins stay NaN.
    // Each sole's hull from its shape and two joined by their bridges, without the
    // general hull's sort and chain (the same vertices; poise-zmp's `soles` module);
    // one foot's rectangle (no markers: the CLI's logs, robots) takes the outline path.
    let _ = match soles.get(..n).unwrap_or(&[]) {
        // Called here rather than through `update_hull_of_soles` (which does the same):
        // the lone rectangle's path stays as it was, and the marker path inlines better.
        [Sole::Quad(corners)] => support.update_hull_ccw(corners),
        soles => support.update_hull_of_soles(soles),
    };
}

/// The ground points of one foot: with markers a fan — the heel widened across the
/// foot axis (its back edge), then MT1, MT5 and the toe — without them the rectangle's
/// corners counter-clockwise (back right, front right, front left, back left).
fn sole(f: &FootSample, subject: &Subject) -> Sole {
    let cop = f.cop.xy();
    let toe = f.toe.map(|t| t.xy());
    let heel = f.heel.map(|h| h.xy());
    // One square root: `normalize` would take the norm again.
    let axis = match (heel, toe) {
        (Some(h), Some(t)) => {
            let d = t - h;
            let len = d.norm();
            if len > 1e-3 { d / len } else { Vector2::x() }
        }
        _ => Vector2::x(),
    };
    // To the left of the foot's axis.
    let lateral = Vector2::new(-axis.y, axis.x);
    let half_w = 0.5 * subject.foot_width;
    match (heel, f.mt1, f.mt5, toe) {
        (Some(h), Some(m1), Some(m5), Some(t)) => {
            let hw = 0.6 * half_w;
            Sole::Fan {
                back_left: h + lateral * hw,
                back_right: h - lateral * hw,
                front: [m1.xy(), m5.xy(), t],
            }
        }
        _ => {
            // The four corners only: the CoP lies inside (on the front edge when
            // cop_to_toe = 0), so it is never a hull vertex and the hull without it is
            // the same, in fewer steps (tests/support_polygon.rs).
            let back = cop - axis * subject.heel_to_cop;
            let front = cop + axis * subject.cop_to_toe;
            Sole::Quad([
                back - lateral * half_w,
                front - lateral * half_w,
                front + lateral * half_w,
                back + lateral * half_w,
            ])
        }
    }
}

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
//! moving it around in `Result`s and `Option`s cost more than building it).

use nalgebra::Vector2;
use poise_zmp::ConvexPolygon;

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
    let mut pts = [Vector2::zeros(); 10];
    let mut n = 0;
    let mut feet = 0;
    // The last loaded foot is the left one (its MT1 head is on the right of its axis).
    let mut left = false;
    let any_known = s.feet.iter().any(|f| f.contact.loaded().is_some());
    for (i, f) in s.feet.iter().enumerate() {
        if f.contact.loaded().unwrap_or(!any_known) {
            let (points, count) = foot_points(f, subject);
            // All five slots (a rectangle's fifth is overwritten or not read), as one
            // fixed-size copy (n is 0, 4 or 5 here: always in bounds).
            if let Some(slots) = pts.get_mut(n..n + 5) {
                slots.copy_from_slice(&points);
            }
            n += count;
            feet += 1;
            left = i == 0;
        }
    }
    // Two feet with markers, the second wholly behind the first (every x smaller, as in
    // half the double supports of a walk): it goes first, so that the hull's insertion
    // sort finds the points nearly in order. No point of one then equals one of the
    // other, so the sorted order, and the hull, are the same bit for bit.
    if n == 10
        && let Some((first, second)) = pts.split_at_mut_checked(5)
        && behind(second, first)
    {
        for (a, b) in first.iter_mut().zip(second) {
            core::mem::swap(a, b);
        }
    }
    let pts = pts.get(..n).unwrap_or(&[]);
    // An error leaves no vertices: the margins stay NaN. One foot: its outline
    // counter-clockwise, its hull without the sort (the same vertices, bit for bit).
    let _ = if let (1, [back_left, back_right, front_left, front_right]) = (feet, pts) {
        // The rectangle (no markers).
        support.update_hull_ccw(&[*back_right, *front_right, *front_left, *back_left])
    } else if let (1, [heel_left, heel_right, mt1, mt5, toe]) = (feet, pts) {
        // Heel right, the MT head on the right, toe, the other head, heel left. (On the
        // treadmill trial the toe or the MT1 head is inside the other four in 42 % of
        // the samples: the short cut leaves a point clearly inside out, and takes the
        // general hull for anything less clear.)
        let (right, other) = if left { (mt1, mt5) } else { (mt5, mt1) };
        let mut outline = [*heel_right, *right, *toe, *other, *heel_left];
        // The toe marker turning right: it or a head is inside (left out by the short cut),
        // or the toe comes before or after that head round the outline (swapped here; in
        // 30 % of these samples). Any order gives the same hull: this one is only faster.
        let turn =
            |[a, b, c]: [Vector2<f64>; 3]| (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if turn([outline[1], outline[2], outline[3]]) < 0.0 {
            if turn([outline[0], outline[1], outline[2]]) < 0.0 {
                outline.swap(1, 2);
            } else if turn([outline[2], outline[3], outline[4]]) < 0.0 {
                outline.swap(2, 3);
            }
        }
        support.update_hull_ccw(&outline)
    } else {
        support.update_hull(pts)
    };
}

/// Every x of the points `b` below every x of `a` (NaNs are passed over: the hull of
/// points with one is an error in any order).
fn behind(b: &[Vector2<f64>], a: &[Vector2<f64>]) -> bool {
    let (mut max_b, mut min_a) = (f64::NEG_INFINITY, f64::INFINITY);
    for p in b {
        max_b = if p.x > max_b { p.x } else { max_b };
    }
    for p in a {
        min_a = if p.x < min_a { p.x } else { min_a };
    }
    max_b < min_a
}

/// The ground points of one foot and how many there are (5 with markers, 4 without), in
/// the order heel to toe (nearly sorted along the walk: the general hull's insertion
/// sort has little to move). The rectangle's corners are back left, back right, front
/// left, front right.
fn foot_points(f: &FootSample, subject: &Subject) -> ([Vector2<f64>; 5], usize) {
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
            ([h + lateral * hw, h - lateral * hw, m1.xy(), m5.xy(), t], 5)
        }
        _ => {
            // The four corners only: the CoP lies inside (on the front edge when
            // cop_to_toe = 0), so it is never a hull vertex and the hull without it is
            // the same, in fewer steps (tests/support_polygon.rs).
            let back = cop - axis * subject.heel_to_cop;
            let front = cop + axis * subject.cop_to_toe;
            (
                [
                    back + lateral * half_w,
                    back - lateral * half_w,
                    front + lateral * half_w,
                    front - lateral * half_w,
                    Vector2::zeros(), // not a point: the count is 4
                ],
                4,
            )
        }
    }
}

//! The support polygon: the convex hull of the loaded feet's ground points.
//!
//! Each foot gives its heel widened to ± 0.3·foot width across the foot axis (a heel
//! marker sits on the back of the calcaneus, the heel pad is about that wide), its MT1
//! and MT5 heads and its toe point, projected on the ground. A foot without markers
//! gives the rectangle of the subject's foot geometry about its extrapolated CoP
//! (d_h behind, `cop_to_toe` ahead, ± foot width/2), aligned with +x. Loaded feet only;
//! when no contact is known, both feet.

use nalgebra::Vector2;
use poise_zmp::ConvexPolygon;

use crate::sample::{FootSample, Sample};
use crate::subject::Subject;

/// Most hull vertices (two feet × five points, plus slack).
const MAX_VERTICES: usize = 12;

/// The support polygon of one sample.
pub(super) struct Support(ConvexPolygon<MAX_VERTICES>);

impl Support {
    /// The polygon of the loaded feet, `None` when it spans no area.
    pub(super) fn of(s: &Sample, subject: &Subject) -> Option<Self> {
        let mut pts = [Vector2::zeros(); 10];
        let mut n = 0;
        let any_known = s.feet.iter().any(|f| f.contact.loaded().is_some());
        for f in &s.feet {
            let loaded = f.contact.loaded().unwrap_or(!any_known);
            if loaded {
                for p in foot_points(f, subject) {
                    if let Some(slot) = pts.get_mut(n) {
                        *slot = p;
                        n += 1;
                    }
                }
            }
        }
        let used = pts.get(..n)?;
        ConvexPolygon::hull(used).ok().map(Support)
    }

    /// Signed distance of `p` to the border (m, positive inside).
    pub(super) fn signed_distance(&self, p: Vector2<f64>) -> f64 {
        self.0.signed_distance(&p)
    }
}

fn foot_points(f: &FootSample, subject: &Subject) -> [Vector2<f64>; 5] {
    let cop = f.cop.xy();
    let toe = f.toe.map(|t| t.xy());
    let heel = f.heel.map(|h| h.xy());
    let axis = match (heel, toe) {
        (Some(h), Some(t)) if (t - h).norm() > 1e-3 => (t - h).normalize(),
        _ => Vector2::new(1.0, 0.0),
    };
    let lateral = Vector2::new(-axis.y, axis.x);
    let half_w = 0.5 * subject.foot_width;
    match (heel, f.mt1, f.mt5, toe) {
        (Some(h), Some(m1), Some(m5), Some(t)) => {
            let hw = 0.6 * half_w;
            [h + lateral * hw, h - lateral * hw, m1.xy(), m5.xy(), t]
        }
        _ => {
            let back = cop - axis * subject.heel_to_cop;
            let front = cop + axis * subject.cop_to_toe;
            [
                back + lateral * half_w,
                back - lateral * half_w,
                front + lateral * half_w,
                front - lateral * half_w,
                cop,
            ]
        }
    }
}

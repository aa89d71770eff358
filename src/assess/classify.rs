//! From the saddle state to a class: support-polygon margins, the step requirement and
//! the step under way (eq. 7).

use nalgebra::{Vector2, Vector3};
use poise_saddle::{BaseOfSupport, SaddleSummary};

use super::Assessor;
use crate::Side;
use crate::sample::{Sample, side_index};
use crate::verdict::{Reason, Verdict, VerdictClass};

fn arr(v: Vector2<f64>) -> [f64; 2] {
    [v.x, v.y]
}

/// Cart-table ZMP p = c − (z_c/g)·c̈ per horizontal axis (Kajita 2003; seed 001 eq.
/// 3.22–3.26), z_c the CoM height above the ground.
pub(crate) fn cart_table_zmp(com: &Vector3<f64>, acc: &Vector3<f64>, g: f64) -> Vector2<f64> {
    com.xy() - acc.xy() * (com.z / g)
}

/// Fills the margins, the step requirement and the class of `v`.
pub(super) fn finish(
    a: &Assessor,
    s: &Sample,
    st: &SaddleSummary,
    vel: Vector3<f64>,
    poly: &super::SupportPolygon,
    v: &mut Verdict,
) {
    let g = a.settings.saddle.gravity;
    let cop = s.measured_cop(a.settings.plate_min_force);
    if let Some(c) = cop {
        v.cop = arr(c);
    }
    let zmp = s
        .com_acceleration
        .map(|acc| cart_table_zmp(&s.com, &acc, g));
    if let Some(z) = zmp {
        v.zmp = arr(z);
    }
    // NaN when the polygon could not be formed (no vertices), and for an absent point
    // (a NaN query). One pass over the polygon's edges for all three.
    let nan = Vector2::new(f64::NAN, f64::NAN);
    [v.zmp_margin, v.cop_margin, v.capture_margin] =
        poly.signed_distances(&[zmp.unwrap_or(nan), cop.unwrap_or(nan), st.xcom]);
    let stance = v.phase.stance();
    if let Some(side) = stance {
        swing_landing(a, s, st, side, v);
    }

    let thr = a.settings.marginal_threshold;
    let xm = st.xcom_margin;
    if xm >= 0.0 {
        // A measured CoP (force plates) outranks the cart-table ZMP, which comes from a
        // twice-differentiated marker CoM and is the noisier of the two (~0.1 m RMS
        // from the plate CoP on the recordings in tests/real_data.rs).
        let polygon_margin = if v.cop_margin.is_nan() {
            v.zmp_margin
        } else {
            v.cop_margin
        };
        let outside = polygon_margin < 0.0;
        (v.class, v.reason) = if outside {
            (VerdictClass::Marginal, Reason::ZmpOutsidePolygon)
        } else if xm >= thr {
            (VerdictClass::Stable, Reason::XcomInside)
        } else {
            (VerdictClass::Marginal, Reason::XcomNearBorder)
        };
        return;
    }
    // XCoM outside the BoS: one step must put a foot under it.
    let stance_side = stance.unwrap_or_else(|| nearest_foot(s, st.xcom));
    let p = s.feet[side_index(stance_side)].cop.xy();
    // The step under way already covers it (normal single support): the capture point
    // says where; the foot placement estimator is only asked when it does not.
    let req = if v.landing_margin >= 0.0 {
        super::step::capture(p, st)
    } else {
        super::step::requirement(a, s, vel, p, st)
    };
    v.step_target = arr(req.target);
    v.step_length_required = req.length;
    (v.class, v.reason) = if !req.feasible {
        (VerdictClass::Unrecoverable, Reason::NoSingleStep)
    } else if req.length > a.max_step_length() {
        (VerdictClass::Unrecoverable, Reason::StepTooLong)
    } else if v.landing_margin >= 0.0 {
        (VerdictClass::StepRequired, Reason::StepUnderWayCovers)
    } else {
        (VerdictClass::StepRequired, Reason::StepNeeded)
    };
}

fn nearest_foot(s: &Sample, p: Vector2<f64>) -> Side {
    let dl = (s.feet[0].cop.xy() - p).norm_squared();
    let dr = (s.feet[1].cop.xy() - p).norm_squared();
    if dl <= dr { Side::Left } else { Side::Right }
}

/// The swing foot's planned landing (Tiseo 2018 eq. 7) and the XCoM margin to the BoS
/// it would make with the stance foot.
fn swing_landing(a: &Assessor, s: &Sample, st: &SaddleSummary, stance: Side, v: &mut Verdict) {
    let p = s.feet[side_index(stance)].cop.xy();
    let width = a.step_width();
    let Ok(sw) = poise_saddle::swing_foot_x(p, s.com.xy(), width, a.max_step_length()) else {
        return;
    };
    // The swing foot lands d_SW to the other side of the stance foot.
    let y = match stance {
        Side::Left => p.y - width,
        Side::Right => p.y + width,
    };
    let landing = Vector2::new(sw.x, y);
    v.swing_landing = arr(landing);
    v.swing_clamped = sw.clamped;
    let (left, right) = match stance {
        Side::Left => (p, landing),
        Side::Right => (landing, p),
    };
    // Only asked when the XCoM is outside the current BoS (the class needs it then).
    if st.xcom_margin >= 0.0 {
        return;
    }
    // Same CoM, same XCoM: only the frame and its BoS change (eq. 1, A.5, 9).
    let (hl, hr) = (a.subject.leg_length_left, a.subject.leg_length_right);
    if let Ok(frame) = a.space().frame(left, right, hl, hr) {
        let bos = BaseOfSupport::new(&frame, a.subject.heel_to_cop);
        v.landing_margin = bos.margin(&frame, frame.to_saddle(st.xcom)).distance;
    }
}

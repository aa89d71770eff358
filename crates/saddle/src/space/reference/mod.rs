//! Test-only oracle: the per-sample path of `SaddleSpace::evaluate` and `margins` as it
//! was before the 2026-12 speed work (commit 6fd74dc), frozen verbatim — frame (eq. 1,
//! A.2–A.5), BoS border search and margins (eq. 9), XCoM, potential (eq. 2–4) — so the
//! equivalence tests (`equivalence.rs`) can demand bit-identical results from the
//! rewritten path on the same inputs. Only `libm` and the (unchanged) `math::atan2` are
//! shared with the crate.

use nalgebra::{Vector2, Vector3};

use crate::error::{Quantity, SaddleError, finite2, finite3, positive};
use crate::frame::SaddleFrame;
use crate::math;
use crate::potential::{Legs, Side, potential};
use crate::settings::XcomLength;
use crate::space::{Margins, SaddleInput, SaddleSpace, SaddleState};
use crate::support::{BaseOfSupport, Margin};

mod border;
mod equivalence;

use border::Border;

struct Stability {
    frame: SaddleFrame,
    bos: BaseOfSupport,
    c_ss: Vector2<f64>,
    v_ss: Vector2<f64>,
    side: Side,
    inv_omega0: f64,
    xcom: Vector2<f64>,
    x_ss: Vector2<f64>,
    com_margin: Margin,
    xcom_margin: Margin,
    lengths: (f64, f64),
}

/// The old `SaddleFrame::unchecked`.
fn frame(left: Vector2<f64>, right: Vector2<f64>, h_left: f64, h_right: f64) -> SaddleFrame {
    let d = left - right;
    let lambda = math::atan2(-d.x, d.y) + 0.0;
    let cop_distance = libm::sqrt(d.x * d.x + d.y * d.y);
    let inv_d = 1.0 / cop_distance;
    let y_axis = d * inv_d;
    let x_axis = Vector2::new(y_axis.y, -y_axis.x);
    let t = 0.5 + 0.5 * (h_right * h_right - h_left * h_left) * (inv_d * inv_d);
    let origin = right + d * t;
    SaddleFrame {
        origin,
        x_axis,
        y_axis,
        lambda,
        cop_distance,
        t,
    }
}

/// The old `BaseOfSupport::new`.
fn bos(frame: &SaddleFrame, heel_to_cop: f64) -> BaseOfSupport {
    let d = frame.cop_distance;
    BaseOfSupport {
        heel_to_cop,
        r_left: ((1.0 - frame.t) * d).abs(),
        r_right: (frame.t * d).abs(),
    }
}

fn contains(b: &BaseOfSupport, p_ss: Vector2<f64>) -> bool {
    let r = if p_ss.y >= 0.0 { b.r_left } else { b.r_right };
    (p_ss.x.abs() <= b.heel_to_cop) & (p_ss.x * p_ss.x + p_ss.y * p_ss.y <= r * r)
}

fn margin_on(b: &BaseOfSupport, border: &Border, frame: &SaddleFrame, p: Vector2<f64>) -> Margin {
    let (nearest_ss, dist) = border.nearest(p);
    let inside = contains(b, p);
    let outside_sign = u64::from(!inside) << 63;
    Margin {
        inside,
        distance: f64::from_bits(dist.to_bits() ^ outside_sign),
        nearest_ss,
        nearest_ts: frame.to_task(nearest_ss),
    }
}

/// The old `BaseOfSupport::margins_of_frame`.
fn margins_of_frame(
    b: &BaseOfSupport,
    frame: &SaddleFrame,
    legs: (Vector2<f64>, Vector2<f64>, f64, f64),
    a_ss: Vector2<f64>,
    b_ss: Vector2<f64>,
) -> [Margin; 2] {
    let (left, right, h_left, h_right) = legs;
    let d = left - right;
    let d2 = d.x * d.x + d.y * d.y;
    let t = 0.5 + 0.5 * (h_right * h_right - h_left * h_left) / d2;
    let s = 1.0 - t;
    let border = Border::with_squares(b, s * s * d2, t * t * d2);
    [
        margin_on(b, &border, frame, a_ss),
        margin_on(b, &border, frame, b_ss),
    ]
}

fn unchecked(space: &SaddleSpace, input: &SaddleInput) -> Stability {
    let settings = space.settings();
    let inv_gravity = 1.0 / settings.gravity;
    let (l_left, l_right) = match settings.xcom_length {
        XcomLength::SupportLeg => (input.h_left, input.h_right),
        XcomLength::ComHeight => (input.com.z, input.com.z),
        XcomLength::Fixed(l) => (l, l),
    };
    let inv_omega0_left = libm::sqrt(l_left * inv_gravity);
    let inv_omega0_right = libm::sqrt(l_right * inv_gravity);
    let frame = frame(input.left, input.right, input.h_left, input.h_right);
    let c_ss = frame.to_saddle(input.com.xy());
    let v_ss = frame.to_saddle_vector(input.com_velocity.xy());
    let side = Side::of_y_ss(c_ss.y);
    let inv_omega0 = if c_ss.y < 0.0 {
        inv_omega0_right
    } else {
        inv_omega0_left
    };
    let x_ss = c_ss + v_ss * inv_omega0;
    let bos = bos(&frame, settings.heel_to_cop);
    let legs = (input.left, input.right, input.h_left, input.h_right);
    let [com_margin, xcom_margin] = margins_of_frame(&bos, &frame, legs, c_ss, x_ss);
    Stability {
        frame,
        bos,
        c_ss,
        v_ss,
        side,
        inv_omega0,
        xcom: frame.to_task(x_ss),
        x_ss,
        com_margin,
        xcom_margin,
        lengths: (l_left, l_right),
    }
}

/// The old documented checks, in order (the old `first_error`, checked first here).
fn first_error(space: &SaddleSpace, input: &SaddleInput, s: &Stability) -> Option<SaddleError> {
    let checks = || {
        finite3(&input.com, Quantity::ComPosition)?;
        finite3(&input.com_velocity, Quantity::ComVelocity)?;
        finite2(&input.left, Quantity::LeftCop)?;
        finite2(&input.right, Quantity::RightCop)?;
        positive(input.h_left, Quantity::LeftLegLength)?;
        positive(input.h_right, Quantity::RightLegLength)?;
        let distance = s.frame.cop_distance;
        if !distance.is_finite() {
            return Err(SaddleError::OutOfRange(Quantity::LeftCop));
        }
        let eps = space.settings().feet_together_epsilon;
        if distance < eps || eps.is_nan() || distance == 0.0 {
            return Err(SaddleError::FeetTogether { distance });
        }
        let (t, origin) = (s.frame.t, s.frame.origin);
        if !(t.is_finite() && origin.x.is_finite() && origin.y.is_finite()) {
            return Err(SaddleError::OutOfRange(Quantity::LeftLegLength));
        }
        let l = match s.side {
            Side::Left => s.lengths.0,
            Side::Right => s.lengths.1,
        };
        positive(l, Quantity::PendulumLength)?;
        let probe = (s.c_ss.x + s.c_ss.y) + (s.x_ss.x + s.x_ss.y) + (s.xcom.x + s.xcom.y);
        if probe.is_finite() {
            Ok(())
        } else {
            Err(SaddleError::OutOfRange(Quantity::ComPosition))
        }
    };
    checks().err()
}

fn stability(space: &SaddleSpace, input: &SaddleInput) -> Result<Stability, SaddleError> {
    let s = unchecked(space, input);
    match first_error(space, input, &s) {
        None => Ok(s),
        Some(e) => Err(e),
    }
}

/// The old `SaddleSpace::margins`.
pub(super) fn margins(space: &SaddleSpace, input: &SaddleInput) -> Result<Margins, SaddleError> {
    stability(space, input).map(|s| Margins {
        frame: s.frame,
        com: s.com_margin,
        xcom: s.xcom_margin,
    })
}

/// The old `SaddleSpace::evaluate`.
pub(super) fn evaluate(
    space: &SaddleSpace,
    input: &SaddleInput,
) -> Result<SaddleState, SaddleError> {
    positive(input.mass, Quantity::Mass)?;
    let s = stability(space, input)?;
    let legs = Legs {
        left: input.left,
        right: input.right,
        h_left: input.h_left,
        h_right: input.h_right,
    };
    let omega0 = 1.0 / s.inv_omega0;
    let status = potential(
        &s.frame,
        &legs,
        input.com.xy(),
        input.mass,
        space.settings().gravity,
    );
    Ok(SaddleState {
        frame: s.frame,
        bos: s.bos,
        com_ss: Vector3::new(s.c_ss.x, s.c_ss.y, input.com.z),
        com_velocity_ss: Vector3::new(s.v_ss.x, s.v_ss.y, input.com_velocity.z),
        side: s.side,
        potential: status,
        omega0,
        xcom: s.xcom,
        xcom_ss: s.x_ss,
        com_margin: s.com_margin,
        xcom_margin: s.xcom_margin,
    })
}

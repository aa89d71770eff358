//! Input checks: which required input is missing or not finite.

use nalgebra::Vector3;
use poise_saddle::{Quantity, SaddleError};

use crate::sample::{FootSample, PlateSample, Sample};
use crate::verdict::{Input, Reason};

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

fn sum3(v: &Vector3<f64>) -> f64 {
    v.x + v.y + v.z
}

fn sum3_opt(v: &Option<Vector3<f64>>) -> f64 {
    v.as_ref().map_or(0.0, sum3)
}

/// The sum of a foot's marker points: all four present is the usual case, tested at
/// once (one branch, not one per point).
#[inline(always)]
fn foot_sum(f: &FootSample) -> f64 {
    if let (Some(h), Some(m1), Some(m5), Some(t)) = (&f.heel, &f.mt1, &f.mt5, &f.toe) {
        (sum3(h) + sum3(m1)) + (sum3(m5) + sum3(t))
    } else {
        (sum3_opt(&f.heel) + sum3_opt(&f.mt1)) + (sum3_opt(&f.mt5) + sum3_opt(&f.toe))
    }
}

fn plate_sum(p: &Option<PlateSample>) -> f64 {
    p.as_ref().map_or(0.0, |p| sum3(&p.force))
}

/// Sum of every number the assessment reads: finite exactly when all of them are,
/// except for overflow of huge finite values, which the slow path then sorts out.
/// Summed in independent groups so the additions do not form one long dependency chain;
/// the plates one by one (a loop over the slots costs more than the four sums).
///
/// Out of line: inside the per-sample block its ~60 loads compete for registers with
/// everything else live there, and the sample's address and the partial sums are
/// spilled and reloaded around them; on its own it runs from registers.
#[inline(never)]
fn checksum(s: &Sample) -> f64 {
    let [l, r] = &s.feet;
    let body = sum3(&s.com) + sum3_opt(&s.com_velocity) + sum3_opt(&s.com_acceleration);
    let cops = sum3(&l.cop) + sum3(&r.cop);
    let [p0, p1, p2, p3] = &s.plates;
    let cop = s.cop.map_or(0.0, |c| c.x + c.y);
    let plates = (plate_sum(p0) + plate_sum(p1)) + (plate_sum(p2) + plate_sum(p3));
    (body + cops) + (foot_sum(l) + foot_sum(r)) + (cop + plates)
}

/// Checks the parts of `s` every assessment needs.
pub(super) fn sample(s: &Sample, max_speed: f64) -> Result<(), Reason> {
    if checksum(s).is_finite() {
        let too_fast = s
            .com_velocity
            .is_some_and(|v| v.norm_squared() > max_speed * max_speed);
        return match (s.com.z <= 0.0, too_fast) {
            (true, _) => Err(Reason::OutOfRange(Input::ComPosition)),
            (_, true) => Err(Reason::OutOfRange(Input::ComVelocity)),
            _ => Ok(()),
        };
    }
    slow(s, max_speed)
}

/// The input-by-input check, naming the first bad one.
fn slow(s: &Sample, max_speed: f64) -> Result<(), Reason> {
    if !finite3(&s.com) {
        return Err(Reason::NotFinite(Input::ComPosition));
    }
    if s.com.z <= 0.0 {
        return Err(Reason::OutOfRange(Input::ComPosition));
    }
    if let Some(v) = s.com_velocity {
        if !finite3(&v) {
            return Err(Reason::NotFinite(Input::ComVelocity));
        }
        if v.norm() > max_speed {
            return Err(Reason::OutOfRange(Input::ComVelocity));
        }
    }
    if let Some(a) = s.com_acceleration
        && !finite3(&a)
    {
        return Err(Reason::NotFinite(Input::ComAcceleration));
    }
    if !finite3(&s.feet[0].cop) {
        return Err(Reason::NotFinite(Input::LeftCop));
    }
    if !finite3(&s.feet[1].cop) {
        return Err(Reason::NotFinite(Input::RightCop));
    }
    for f in &s.feet {
        for p in [f.heel, f.mt1, f.mt5, f.toe].into_iter().flatten() {
            if !finite3(&p) {
                return Err(Reason::NotFinite(Input::FootPoint));
            }
        }
    }
    if let Some(c) = s.cop
        && !(c.x.is_finite() && c.y.is_finite())
    {
        return Err(Reason::NotFinite(Input::MeasuredCop));
    }
    for p in s.plates.iter().flatten() {
        if !finite3(&p.force) {
            return Err(Reason::NotFinite(Input::MeasuredCop));
        }
    }
    Ok(())
}

fn input_of(q: Quantity) -> Input {
    match q {
        Quantity::LeftCop => Input::LeftCop,
        Quantity::RightCop => Input::RightCop,
        Quantity::ComVelocity => Input::ComVelocity,
        _ => Input::ComPosition,
    }
}

/// The reason for a saddle-space error (the inputs were checked before, so this is
/// about ranges).
pub(super) fn saddle_reason(e: SaddleError) -> Reason {
    match e {
        SaddleError::FeetTogether { .. } => Reason::FeetTogether,
        SaddleError::NonFinite(q) => Reason::NotFinite(input_of(q)),
        SaddleError::NonPositive(q) | SaddleError::OutOfRange(q) => Reason::OutOfRange(input_of(q)),
        _ => Reason::OutOfRange(Input::ComPosition),
    }
}

//! Input checks: which required input is missing or not finite.

use nalgebra::Vector3;
use poise_saddle::{Quantity, SaddleError};

use crate::sample::Sample;
use crate::verdict::{Input, Reason};

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// The exponent bits of an `f64`: all set exactly for NaN and ±∞.
const EXPONENT: u64 = 0x7ff0_0000_0000_0000;

/// Zero when `x` is NaN or ±∞, non-zero otherwise (the exponent bits it lacks).
#[inline]
fn finite_bits(x: f64) -> u64 {
    !x.to_bits() & EXPONENT
}

#[inline]
fn finite_bits3(v: &Vector3<f64>) -> u64 {
    finite_bits(v.x).min(finite_bits(v.y)).min(finite_bits(v.z))
}

#[inline]
fn finite_bits3_opt(v: &Option<Vector3<f64>>) -> u64 {
    v.as_ref().map_or(EXPONENT, finite_bits3)
}

/// `true` when every number the assessment reads is finite. An integer minimum over
/// the exponent bits rather than a sum of the values: exact (no overflow) and
/// associative, so the compiler need not chain ~50 dependent additions.
fn all_finite(s: &Sample) -> bool {
    let [l, r] = &s.feet;
    let mut m = finite_bits3(&s.com)
        .min(finite_bits3(&l.cop))
        .min(finite_bits3(&r.cop))
        .min(finite_bits3_opt(&s.com_velocity))
        .min(finite_bits3_opt(&s.com_acceleration));
    for f in [l, r] {
        m = m
            .min(finite_bits3_opt(&f.heel))
            .min(finite_bits3_opt(&f.mt1))
            .min(finite_bits3_opt(&f.mt5))
            .min(finite_bits3_opt(&f.toe));
    }
    if let Some(c) = s.cop {
        m = m.min(finite_bits(c.x)).min(finite_bits(c.y));
    }
    for p in s.plates.iter().flatten() {
        m = m.min(finite_bits3(&p.force));
    }
    m != 0
}

/// Checks the parts of `s` every assessment needs.
pub(super) fn sample(s: &Sample, max_speed: f64) -> Result<(), Reason> {
    if all_finite(s) {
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

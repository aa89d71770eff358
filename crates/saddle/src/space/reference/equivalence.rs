//! The rewritten per-sample path against the frozen one (`super`): every output field
//! bit for bit (f64s compared by their bits, so −0 ≠ +0 and NaN payloads count), on
//! 120k seeded random postures (24k under each of five settings) with edge cases (CoM
//! on the saddle line and at s0, out of reach, t outside [0, 1], wide and narrow BoS,
//! bad numbers of every kind), on the bench postures and on 20k proptest inputs.

use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;

use super::{evaluate as old_evaluate, margins as old_margins};
use crate::potential::PotentialStatus;
use crate::settings::{SaddleSettings, XcomLength};
use crate::space::{Margins, SaddleInput, SaddleSpace, SaddleState};
use crate::support::Margin;
use crate::{SaddleError, Side};

/// Fixed-size bit dump of a value, so no allocation is needed in a `no_std` crate.
struct Bits {
    words: [u64; 64],
    len: usize,
}

impl Bits {
    fn new() -> Self {
        Self {
            words: [0; 64],
            len: 0,
        }
    }
    fn f(&mut self, x: f64) {
        self.u(x.to_bits());
    }
    fn u(&mut self, x: u64) {
        self.words[self.len] = x;
        self.len += 1;
    }
    fn v2(&mut self, v: Vector2<f64>) {
        self.f(v.x);
        self.f(v.y);
    }
    fn v3(&mut self, v: Vector3<f64>) {
        self.f(v.x);
        self.f(v.y);
        self.f(v.z);
    }
    fn margin(&mut self, m: &Margin) {
        self.u(u64::from(m.inside));
        self.f(m.distance);
        self.v2(m.nearest_ss);
        self.v2(m.nearest_ts);
    }
    fn side(&mut self, s: Side) {
        self.u(u64::from(s == Side::Left));
    }
    fn error(&mut self, e: &SaddleError) {
        // The variant (and quantity) through Debug's discriminant-free form: compare the
        // error itself, and the distance by bits.
        self.u(0xE);
        if let SaddleError::FeetTogether { distance } = e {
            self.f(*distance);
        }
    }
    fn state(s: &Result<SaddleState, SaddleError>) -> Self {
        let mut b = Self::new();
        match s {
            Err(e) => b.error(e),
            Ok(s) => {
                let f = &s.frame;
                b.v2(f.origin);
                b.v2(f.x_axis);
                b.v2(f.y_axis);
                b.f(f.lambda);
                b.f(f.cop_distance);
                b.f(f.t);
                b.f(s.bos.heel_to_cop);
                b.f(s.bos.r_left);
                b.f(s.bos.r_right);
                b.v3(s.com_ss);
                b.v3(s.com_velocity_ss);
                b.side(s.side);
                match s.potential {
                    PotentialStatus::Supported(p) => {
                        b.u(1);
                        b.side(p.side);
                        b.f(p.h_com);
                        b.f(p.energy);
                        b.v2(p.force);
                    }
                    PotentialStatus::OutOfReach { side, overshoot } => {
                        b.u(2);
                        b.side(side);
                        b.f(overshoot);
                    }
                }
                b.f(s.omega0);
                b.v2(s.xcom);
                b.v2(s.xcom_ss);
                b.margin(&s.com_margin);
                b.margin(&s.xcom_margin);
            }
        }
        b
    }
    fn margins(m: &Result<Margins, SaddleError>) -> Self {
        let mut b = Self::new();
        match m {
            Err(e) => b.error(e),
            Ok(m) => {
                b.v2(m.frame.origin);
                b.v2(m.frame.x_axis);
                b.v2(m.frame.y_axis);
                b.f(m.frame.lambda);
                b.f(m.frame.cop_distance);
                b.f(m.frame.t);
                b.margin(&m.com);
                b.margin(&m.xcom);
            }
        }
        b
    }
    fn words(&self) -> &[u64] {
        &self.words[..self.len]
    }
}

/// Both paths on one input, every field bit for bit; the errors equal too.
fn same(space: &SaddleSpace, i: &SaddleInput) -> Result<(), TestCaseError> {
    let (new, old) = (space.evaluate(i), old_evaluate(space, i));
    prop_assert_eq!(new.err(), old.err(), "evaluate error on {:?}", i);
    let (a, b) = (Bits::state(&new), Bits::state(&old));
    prop_assert_eq!(
        a.words(),
        b.words(),
        "evaluate on {:?}:\n new {:?}\n old {:?}",
        i,
        new,
        old
    );
    let (new, old) = (space.margins(i), old_margins(space, i));
    prop_assert_eq!(new.err(), old.err(), "margins error on {:?}", i);
    let (a, b) = (Bits::margins(&new), Bits::margins(&old));
    prop_assert_eq!(a.words(), b.words(), "margins on {:?}", i);
    Ok(())
}

/// xorshift64*: seeded, dependency-free.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn below(&mut self, n: u64) -> u64 {
        // n ≤ 64: the top bits are uniform enough for picking a case.
        (self.unit() * n as f64) as u64
    }
}

/// The settings the comparison runs under: default, the two other XCoM lengths, and a
/// narrow and a wide BoS.
fn spaces() -> [SaddleSpace; 5] {
    let d = SaddleSettings::default();
    let with = |s: SaddleSettings| SaddleSpace::new(s).unwrap();
    [
        SaddleSpace::default(),
        with(SaddleSettings {
            xcom_length: XcomLength::ComHeight,
            ..d
        }),
        with(SaddleSettings {
            xcom_length: XcomLength::Fixed(1.2),
            heel_to_cop: 0.02,
            ..d
        }),
        with(SaddleSettings {
            heel_to_cop: 0.6,
            gravity: 1.62,
            ..d
        }),
        with(SaddleSettings {
            feet_together_epsilon: 0.05,
            ..d
        }),
    ]
}

/// A random posture of one of several kinds: walking-like, wide-ranging, CoM on the
/// saddle line or at s0 (feet side by side, so SS is TS shifted), CoM out of reach,
/// legs far from equal (t outside [0, 1]), and bad numbers in one field.
fn posture(r: &mut Rng) -> SaddleInput {
    let right = Vector2::new(r.range(-0.5, 0.5), r.range(-0.2, 0.0));
    let ang = r.range(-3.2, 3.2);
    let dist = r.range(0.02, 0.9);
    let mut i = SaddleInput {
        left: right + Vector2::new(libm::cos(ang), libm::sin(ang)) * dist,
        right,
        h_left: r.range(0.85, 1.05),
        h_right: r.range(0.85, 1.05),
        com: Vector3::new(r.range(-0.6, 0.6), r.range(-0.4, 0.4), r.range(0.5, 1.1)),
        com_velocity: Vector3::new(r.range(-2.0, 2.0), r.range(-1.0, 1.0), r.range(-0.3, 0.3)),
        mass: r.range(40.0, 120.0),
    };
    match r.below(10) {
        0..=2 => {} // walking-like, as above
        3 => {
            // Feet side by side, equal legs: s0 is the midpoint, y_SS = 0 on its line.
            let (x0, a) = (r.range(-0.3, 0.3), r.range(0.02, 0.4));
            i.left = Vector2::new(x0, a);
            i.right = Vector2::new(x0, -a);
            i.h_right = i.h_left;
            i.com.y = 0.0;
            if r.below(2) == 0 {
                i.com.x = x0; // exactly at s0
                i.com_velocity.y = 0.0;
                if r.below(2) == 0 {
                    i.com_velocity.x = 0.0; // XCoM at s0 too
                }
            }
        }
        4 => {
            // Out of reach of the supporting leg.
            i.com.x = r.range(1.0, 3.0) * if r.below(2) == 0 { 1.0 } else { -1.0 };
        }
        5 => {
            // Legs far from equal for the step: t outside [0, 1].
            i.h_left = r.range(0.3, 1.5);
            i.h_right = r.range(0.3, 1.5);
            i.left = right + Vector2::new(libm::cos(ang), libm::sin(ang)) * r.range(0.01, 0.2);
        }
        6 => {
            // Large coordinates and velocities.
            let s = libm::pow(10.0, r.range(-3.0, 6.0));
            i.com.x *= s;
            i.com_velocity.y *= s;
        }
        7 => {
            // Each field in turn made bad.
            let bad = [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                0.0,
                -1.0,
                1e308,
                -0.0,
            ];
            let v = bad[r.below(bad.len() as u64) as usize];
            match r.below(12) {
                0 => i.left.x = v,
                1 => i.left.y = v,
                2 => i.right.x = v,
                3 => i.right.y = v,
                4 => i.h_left = v,
                5 => i.h_right = v,
                6 => i.com.x = v,
                7 => i.com.y = v,
                8 => i.com.z = v,
                9 => i.com_velocity.x = v,
                10 => i.com_velocity.z = v,
                _ => i.mass = v,
            }
        }
        8 => {
            // Feet nearly together (around the 1 mm and 5 cm thresholds).
            i.left = right + Vector2::new(libm::cos(ang), libm::sin(ang)) * r.range(0.0, 0.06);
        }
        _ => {
            // Tandem and exactly side by side headings (λ = ±π/2, 0, π).
            let k = r.below(4) as f64;
            let a = k * core::f64::consts::FRAC_PI_2;
            i.left = right + Vector2::new(libm::cos(a), libm::sin(a)) * dist;
            if r.below(2) == 0 {
                i.left = Vector2::new(right.x, right.y + dist);
            }
        }
    }
    i
}

#[test]
fn bit_identical_to_the_old_path_on_120k_postures() {
    let mut r = Rng(0x5add_1e0c_a11e_0001);
    for space in spaces() {
        for _ in 0..24_000 {
            let i = posture(&mut r);
            if let Err(e) = same(&space, &i) {
                panic!("{e}");
            }
        }
    }
}

#[test]
fn bit_identical_on_the_bench_postures() {
    // The exact generator of benches/common (the inputs the speed figures are for).
    let mut r = Rng(0x5add_1e5e_ed00_0001);
    let space = SaddleSpace::default();
    for _ in 0..4096 {
        let right = Vector2::new(r.range(-0.5, 0.5), r.range(-0.2, 0.0));
        let ang = r.range(0.0, core::f64::consts::PI);
        let dist = r.range(0.1, 0.8);
        let i = SaddleInput {
            left: right + Vector2::new(libm::cos(ang), libm::sin(ang)) * dist,
            right,
            h_left: r.range(0.85, 1.05),
            h_right: r.range(0.85, 1.05),
            com: Vector3::new(r.range(-0.4, 0.4), r.range(-0.15, 0.15), r.range(0.85, 1.0)),
            com_velocity: Vector3::new(r.range(0.5, 2.0), r.range(-0.3, 0.3), r.range(-0.1, 0.1)),
            mass: r.range(50.0, 90.0),
        };
        if let Err(e) = same(&space, &i) {
            panic!("{e}");
        }
    }
}

fn any_f64() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -2.0..2.0_f64,
        1 => proptest::num::f64::ANY,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(20_000))]

    #[test]
    fn bit_identical_on_any_numbers(
        l in (any_f64(), any_f64()), r in (any_f64(), any_f64()),
        h in (any_f64(), any_f64()), c in (any_f64(), any_f64(), any_f64()),
        v in (any_f64(), any_f64(), any_f64()), m in any_f64(), k in 0..5_usize,
    ) {
        let i = SaddleInput {
            left: Vector2::new(l.0, l.1),
            right: Vector2::new(r.0, r.1),
            h_left: h.0,
            h_right: h.1,
            com: Vector3::new(c.0, c.1, c.2),
            com_velocity: Vector3::new(v.0, v.1, v.2),
            mass: m,
        };
        same(&spaces()[k], &i)?;
    }
}

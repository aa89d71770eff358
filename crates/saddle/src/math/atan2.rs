//! Four-quadrant arctangent for the heading λ (eq. 1), without `libm::atan2`'s cost.
//!
//! `libm::atan2` divides twice (y/x, then fdlibm's argument reduction) and branches on
//! the octant, which a random stream of postures mispredicts; as a call it also makes
//! the compiler spill every live register of the per-sample path. This version reduces
//! straight from (|y|, |x|) with one division and picks the octant's constant from a
//! table, so it inlines into the frame without a branch:
//!
//! ```text
//!   mn = min(|x|, |y|), mx = max(|x|, |y|)          atan(mn/mx) ∈ [0, π/4]
//!   mn ≤ tan(π/8)·mx:  t = mn/mx                    atan(mn/mx) = atan(t)
//!   else:              t = (mn − mx)/(mn + mx)      atan(mn/mx) = π/4 + atan(t)
//!   |t| ≤ tan(π/8) = 0.4142…   atan(t) = t − t³·P(t²)   (fdlibm's minimax P, |t| ≤ 7/16)
//!   λ = C + σ·atan(t), C ∈ {0, π/4, π/2, 3π/4, π} (hi + lo), σ = ±1, then y's sign
//! ```
//!
//! Accuracy: against `libm::atan2`, |difference| ≤ 4.5e-16 rad (≤ 3 ulp) on 10⁸ points
//! (all octants, octant boundaries, tiny angles, magnitudes 1e-4…1e4); the unit tests
//! repeat this on a deterministic sweep and a proptest range with a 1e-15 rad bound.
//! Signs of zero and the ±π branch cut follow `libm::atan2` (the sign of y decides).
//! Only `+ − × ÷` are used, so host and MCU (soft-float f64) compute the same bits.

/// fdlibm's minimax coefficients (libm `atan.rs`, Sun Microsystems 1993): on |t| ≤ 7/16,
/// atan(t) = t − t³·(a0 + a1·t² + … + a10·t²⁰). As bit patterns, fdlibm's intended values
/// (its decimals in the comments).
const AT: [f64; 11] = [
    f64::from_bits(0x3FD5_5555_5555_550D), // 3.33333333333329318027e-01
    f64::from_bits(0xBFC9_9999_9998_EBC4), // -1.99999999998764832476e-01
    f64::from_bits(0x3FC2_4924_9200_83FF), // 1.42857142725034663711e-01
    f64::from_bits(0xBFBC_71C6_FE23_1671), // -1.11111104054623557880e-01
    f64::from_bits(0x3FB7_45CD_C54C_206E), // 9.09088713343650656196e-02
    f64::from_bits(0xBFB3_B0F2_AF74_9A6D), // -7.69187620504482999495e-02
    f64::from_bits(0x3FB1_0D66_A0D0_3D51), // 6.66107313738753120669e-02
    f64::from_bits(0xBFAD_DE2D_52DE_FD9A), // -5.83357013379057348645e-02
    f64::from_bits(0x3FA9_7B4B_2476_0DEB), // 4.97687799461593236017e-02
    f64::from_bits(0xBFA2_B444_2C6A_6C2F), // -3.65315727442169155270e-02
    f64::from_bits(0x3F90_AD3A_E322_DA11), // 1.62858201153657823623e-02
];

/// tan(π/8): past mn/mx = tan(π/8) the argument is shifted by π/4.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

// k·π/4 as hi + lo (hi = the nearest double, lo = the rest), worked out with mpmath at
// 200 bits; hi of π/4, π/2 and π are core's constants.
const PI_4: (f64, f64) = (core::f64::consts::FRAC_PI_4, 3.061_616_997_868_383e-17);
const PI_2: (f64, f64) = (core::f64::consts::FRAC_PI_2, 6.123_233_995_736_766e-17);
const PI_3_4: (f64, f64) = (2.356_194_490_192_345, 9.184_850_993_605_148e-17);
const PI: (f64, f64) = (core::f64::consts::PI, 1.224_646_799_147_353_2e-16);

/// (C hi, C lo, σ) with |atan2| = C + σ·atan(t), indexed by
/// `shifted | swapped << 1 | (x < 0) << 2` (swapped: |y| > |x|, shifted: t was moved by
/// π/4). E.g. swapped and x < 0: π − (π/2 − atan(t)) = π/2 + atan(t).
const OCTANT: [(f64, f64, f64); 8] = [
    (0.0, 0.0, 1.0),
    (PI_4.0, PI_4.1, 1.0),
    (PI_2.0, PI_2.1, -1.0),
    (PI_4.0, PI_4.1, -1.0),
    (PI.0, PI.1, -1.0),
    (PI_3_4.0, PI_3_4.1, -1.0),
    (PI_2.0, PI_2.1, 1.0),
    (PI_3_4.0, PI_3_4.1, 1.0),
];

/// Four-quadrant arctangent of `y / x` (rad, in [−π, π]) for finite `y`, `x`; NaN in,
/// NaN out. (Both infinite gives NaN where libm gives a multiple of π/4: not a case the
/// saddle frame can produce.)
#[inline(always)]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let swapped = ay > ax;
    let mn = if swapped { ax } else { ay };
    let mx = if swapped { ay } else { ax };
    // f = 1 past tan(π/8), else 0: num = mn − f·mx, den = mx + f·mn are then exactly
    // mn − mx, mn + mx or mn, mx — one select on the comparison instead of two (two
    // selects on one comparison compile to a branch on x86).
    let f = if mn > TAN_PI_8 * mx { 1.0 } else { 0.0 };
    let num = mn - f * mx;
    let den = mx + f * mn;
    // x = y = 0: 0/0 would be NaN; the result is then 0 or ±π by the signs alone.
    let den = if den == 0.0 { 1.0 } else { den };
    let t = num / den;
    // fdlibm's evaluation: odd and even halves in w = t⁴, two short chains in parallel.
    let z = t * t;
    let w = z * z;
    let s1 = z * (AT[0] + w * (AT[2] + w * (AT[4] + w * (AT[6] + w * (AT[8] + w * AT[10])))));
    let s2 = w * (AT[1] + w * (AT[3] + w * (AT[5] + w * (AT[7] + w * AT[9]))));
    let atan_t = t - t * (s1 + s2);
    // The shift bit from f's own bits (1.0 has bit 52 set, 0.0 none): with `f > 0.5` the
    // comparison above had a second use and its select compiled to a branch.
    let shifted = (f.to_bits() >> 52) as usize & 1;
    let octant = shifted | usize::from(swapped) << 1 | usize::from(x.is_sign_negative()) << 2;
    let (hi, lo, sigma) = OCTANT[octant & 7];
    // r ≥ +0, so y's sign bit is the result's (a select on it would be a branch).
    (hi + (sigma * atan_t + lo)).copysign(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// The bound of the brief: |atan2 − libm::atan2| ≤ 1e-15 rad.
    const TOL: f64 = 1e-15;

    #[test]
    fn exact_values_and_signed_zeros_follow_libm() {
        // Independent values: multiples of π/4 on the axes and diagonals, and IEEE's
        // signed-zero rules (atan2(±0, +x) = ±0, atan2(±0, −x) = ±π), as libm has them.
        use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
        let cases = [
            (0.0, 1.0, 0.0),
            (1.0, 1.0, FRAC_PI_4),
            (1.0, 0.0, FRAC_PI_2),
            (1.0, -1.0, 3.0 * FRAC_PI_4),
            (0.0, -1.0, PI),
            (-1.0, -1.0, -3.0 * FRAC_PI_4),
            (-1.0, 0.0, -FRAC_PI_2),
            (-1.0, 1.0, -FRAC_PI_4),
        ];
        for (y, x, want) in cases {
            assert!((atan2(y, x) - want).abs() <= 4.5e-16, "atan2({y}, {x})");
        }
        for (y, x) in [
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (-0.0, -2.0),
        ] {
            assert_eq!(
                atan2(y, x).to_bits(),
                libm::atan2(y, x).to_bits(),
                "({y}, {x})"
            );
        }
        assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
        assert_eq!(atan2(1e-310, 1.0), 1e-310);
    }

    #[test]
    fn sweep_of_the_circle_matches_libm() {
        // 2·10⁵ directions, plus each octant boundary (k·π/8) ± a few ulps of angle,
        // where the reduction switches branch.
        let mut worst = 0.0_f64;
        let mut check = |a: f64, m: f64| {
            let (y, x) = (m * libm::sin(a), m * libm::cos(a));
            worst = worst.max((atan2(y, x) - libm::atan2(y, x)).abs());
        };
        for i in 0..200_000 {
            let a = -core::f64::consts::PI + f64::from(i) * (core::f64::consts::TAU / 2e5);
            check(a, 0.37 + f64::from(i % 7));
        }
        for k in -8..=8 {
            let a = f64::from(k) * core::f64::consts::FRAC_PI_8;
            for e in -20..=20 {
                check(a + f64::from(e) * 1e-15, 1.0);
            }
        }
        assert!(worst <= TOL, "worst |atan2 − libm| = {worst:e}");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(4096))]

        #[test]
        fn matches_libm_within_1e_15(y in -1e3..1e3_f64, x in -1e3..1e3_f64) {
            let d = (atan2(y, x) - libm::atan2(y, x)).abs();
            prop_assert!(d <= TOL, "atan2({}, {}): |diff| = {:e}", y, x, d);
        }

        #[test]
        fn matches_libm_for_unit_headings(a in -4.0..4.0_f64) {
            let (y, x) = (libm::sin(a), libm::cos(a));
            let d = (atan2(y, x) - libm::atan2(y, x)).abs();
            prop_assert!(d <= TOL, "heading {}: |diff| = {:e}", a, d);
        }
    }
}

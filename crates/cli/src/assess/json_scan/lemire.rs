//! m·10^q to the nearest double by the Eisel–Lemire algorithm (Lemire, "Number parsing
//! at a gigabyte per second", Software: Practice and Experience 51(8), 2021, §5–§9; the
//! form core's `dec2flt::lemire` uses), for the exponents of everyday numbers. Within
//! −27 ≤ q ≤ 27 the algorithm never needs its fallback (paper §8–§9: the 128-bit
//! product is exact enough, and exact where a tie to even can occur), so its answer is
//! always the correctly rounded one. No division and one data-dependent branch that is
//! almost never taken: cheaper than dividing by 5^k exactly.

/// Smallest decimal exponent handled.
const Q_MIN: i64 = -27;
/// Largest decimal exponent handled.
const Q_MAX: i64 = 27;

/// 5^q normalised to 128 bits (bit 127 set), for q = [`Q_MIN`] … [`Q_MAX`], as (high,
/// low) 64-bit halves. q ≥ 0: 5^q < 2⁶⁴ shifted up, exact. q < 0: ⌊2^(z+127) / 5^−q⌋ + 1
/// with 2^z the least power of two ≥ 5^−q (the paper's table, §5).
static POW5_128: [(u64, u64); (Q_MAX - Q_MIN + 1) as usize] = {
    let mut t = [(0u64, 0u64); (Q_MAX - Q_MIN + 1) as usize];
    let mut i = 0;
    while i < t.len() {
        let p = pow5_128(Q_MIN + i as i64);
        t[i] = ((p >> 64) as u64, p as u64);
        i += 1;
    }
    t
};

const fn pow5_128(q: i64) -> u128 {
    let mut d: u128 = 1;
    let mut i = 0;
    while i < q.abs() {
        d *= 5;
        i += 1;
    }
    if q >= 0 {
        return d << d.leading_zeros();
    }
    let mut z = 0;
    while (1u128 << z) < d {
        z += 1;
    }
    // ⌊2^(z+127) / d⌋ by long division, one bit of the dividend at a time (the
    // remainder stays below d < 2⁶³; the quotient is below 2¹²⁸ since 2^(z−1) < d).
    let top = z + 127;
    let (mut rem, mut quo): (u128, u128) = (0, 0);
    let mut bit = top as i64;
    while bit >= 0 {
        rem = rem << 1 | (bit == top as i64) as u128;
        quo <<= 1;
        if rem >= d {
            rem -= d;
            quo |= 1;
        }
        bit -= 1;
    }
    quo + 1
}

/// ⌊log2(10^q)⌋ + 63, exactly, for |q| ≤ 2620 (paper §6; core's `power`).
const fn power(q: i32) -> i32 {
    (q.wrapping_mul(152_170 + 65536) >> 16) + 63
}

/// m·10^q correctly rounded to the nearest double (ties to even), for −27 ≤ q ≤ 27;
/// `None` outside that range.
pub(crate) fn exact_decimal(m: u64, q: i64) -> Option<f64> {
    if m == 0 {
        return Some(0.0);
    }
    let &(hi5, lo5) = POW5_128.get(usize::try_from(q - Q_MIN).ok()?)?;
    let lz = m.leading_zeros();
    let w = m << lz;
    // 52 explicit bits + 1 hidden + 1 rounding + 1 for a leading zero of the product:
    // the bits below those 55 decide whether the low half is needed.
    let mask = u64::MAX >> 55;
    let first = u128::from(w) * u128::from(hi5);
    let (mut lo, mut hi) = (first as u64, (first >> 64) as u64);
    if hi & mask == mask {
        let second_hi = ((u128::from(w) * u128::from(lo5)) >> 64) as u64;
        lo = lo.wrapping_add(second_hi);
        if second_hi > lo {
            hi += 1;
        }
    }
    let upperbit = (hi >> 63) as i32;
    let shift = upperbit + 64 - 52 - 3;
    let mut mantissa = hi >> shift;
    // Biased binary exponent (bias 1023).
    let mut power2 = power(q as i32) + upperbit - lz as i32 + 1023;
    if power2 <= 0 {
        return None; // subnormal: outside this range of q, never here
    }
    // Exactly halfway (only possible where 5^q is exact in the product): to even.
    if lo <= 1 && (-4..=23).contains(&q) && mantissa & 3 == 1 && (mantissa << shift) == hi {
        mantissa &= !1;
    }
    mantissa += mantissa & 1;
    mantissa >>= 1;
    if mantissa >= 2 << 52 {
        mantissa = 1 << 52;
        power2 += 1;
    }
    mantissa &= !(1 << 52);
    if power2 >= 0x7FF {
        return None;
    }
    Some(f64::from_bits((power2 as u64) << 52 | mantissa))
}

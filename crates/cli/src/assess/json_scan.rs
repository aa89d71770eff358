//! A strict, allocation-free JSON scanner for the hot message decoders
//! ([`super::body_json`]): it accepts a subset of JSON (UTF-8 text, keys and strings
//! without escapes or control characters, numbers exactly per RFC 8259 §6) and answers `None` for anything
//! else, so that its callers can hand such input to `serde_json`, which then gives the
//! exact result or error text it always gave. Whatever it accepts, it reads as
//! `serde_json` (with `float_roundtrip`) does: numbers are correctly rounded.

/// A position in one JSON text.
#[derive(Debug)]
pub(crate) struct Scan<'a> {
    /// The text (checked UTF-8 once, so strings and numbers are sliced, not re-checked).
    s: &'a str,
    b: &'a [u8],
    i: usize,
}

/// 10^0 … 10^22: the powers of ten a double holds exactly.
static POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

impl<'a> Scan<'a> {
    /// `None` when `b` is not UTF-8 (serde_json says where).
    pub(crate) fn new(b: &'a [u8]) -> Option<Self> {
        let s = core::str::from_utf8(b).ok()?;
        Some(Self {
            s,
            b: s.as_bytes(),
            i: 0,
        })
    }

    /// Skips JSON whitespace (RFC 8259 §2).
    fn ws(&mut self) {
        while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.b.get(self.i) {
            self.i += 1;
        }
    }

    /// The next byte after whitespace, not consumed.
    pub(crate) fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.b.get(self.i).copied()
    }

    /// Consumes `c` after whitespace.
    pub(crate) fn eat(&mut self, c: u8) -> Option<()> {
        (self.peek()? == c).then(|| self.i += 1)
    }

    /// Consumes the literal `lit` (`null`, `true`, `false`) after whitespace.
    fn literal(&mut self, lit: &[u8]) -> bool {
        self.ws();
        let hit = self.b.get(self.i..self.i + lit.len()) == Some(lit);
        if hit {
            self.i += lit.len();
        }
        hit
    }

    /// Consumes `lit` exactly as it stands (no whitespace skipped): the fixed parts of the
    /// compact layout that serde_json and most JSON writers produce.
    pub(crate) fn lit(&mut self, lit: &[u8]) -> Option<()> {
        let hit = self.b.get(self.i..self.i + lit.len()) == Some(lit);
        hit.then(|| self.i += lit.len())
    }

    /// Only whitespace is left.
    pub(crate) fn at_end(&mut self) -> bool {
        self.ws();
        self.i == self.b.len()
    }

    /// A string without escapes or control characters, its contents borrowed.
    pub(crate) fn string(&mut self) -> Option<&'a str> {
        self.eat(b'"')?;
        let start = self.i;
        let rest = self.b.get(start..)?;
        let mut j = 0;
        loop {
            match *rest.get(j)? {
                b'"' => break,
                // Escapes and control characters: for serde_json.
                b'\\' | 0..0x20 => return None,
                _ => j += 1,
            }
        }
        self.i = start + j + 1;
        self.s.get(start..start + j)
    }

    /// An object key and its colon.
    pub(crate) fn key(&mut self) -> Option<&'a str> {
        let k = self.string()?;
        self.eat(b':')?;
        Some(k)
    }

    /// An object: calls `field(self, key)` for each member, which must read its value.
    /// `field` answers the bit of the key (for the duplicate check) or `None` to bail.
    pub(crate) fn object(
        &mut self,
        mut field: impl FnMut(&mut Self, &'a str) -> Option<u32>,
    ) -> Option<u32> {
        self.eat(b'{')?;
        let mut seen = 0u32;
        if self.peek()? == b'}' {
            self.i += 1;
            return Some(seen);
        }
        loop {
            let k = self.key()?;
            let bit = field(self, k)?;
            if seen & bit != 0 {
                return None; // duplicate field: serde_json names it
            }
            seen |= bit;
            match self.peek()? {
                b',' => self.i += 1,
                b'}' => {
                    self.i += 1;
                    return Some(seen);
                }
                _ => return None,
            }
        }
    }

    /// `null` (`Some(None)`) or what `value` reads.
    pub(crate) fn nullable<T>(
        &mut self,
        value: impl FnOnce(&mut Self) -> Option<T>,
    ) -> Option<Option<T>> {
        if self.literal(b"null") {
            Some(None)
        } else {
            value(self).map(Some)
        }
    }

    /// `true` or `false`.
    pub(crate) fn bool(&mut self) -> Option<bool> {
        if self.literal(b"true") {
            Some(true)
        } else if self.literal(b"false") {
            Some(false)
        } else {
            None
        }
    }

    /// A number per RFC 8259 §6: `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`,
    /// in one pass: its digits accumulate into a `u64` while they fit.
    fn number(&mut self) -> Option<Number<'a>> {
        self.ws();
        let start = self.i;
        let rest = self.b.get(start..)?;
        let negative = rest.first() == Some(&b'-');
        let mut j = usize::from(negative);
        let (mut mantissa, mut exact) = (0u64, true);
        match rest.get(j) {
            Some(b'0') => j += 1,
            Some(b'1'..=b'9') => {
                (j, mantissa, exact) = digits(rest, j, mantissa, exact);
            }
            _ => return None,
        }
        let mut exp10: i64 = 0;
        let mut integer = true;
        if rest.get(j) == Some(&b'.') {
            integer = false;
            let from = j + 1;
            (j, mantissa, exact) = digits(rest, from, mantissa, exact);
            if j == from {
                return None;
            }
            exp10 = -((j - from) as i64);
        }
        if let Some(b'e' | b'E') = rest.get(j) {
            integer = false;
            j += 1;
            let negative_exp = rest.get(j) == Some(&b'-');
            if let Some(b'-' | b'+') = rest.get(j) {
                j += 1;
            }
            let mut e: i64 = 0;
            let from = j;
            while let Some(&c) = rest.get(j) {
                let d = c.wrapping_sub(b'0');
                if d > 9 {
                    break;
                }
                e = (e * 10 + i64::from(d)).min(1 << 40);
                j += 1;
            }
            if j == from {
                return None;
            }
            exp10 += if negative_exp { -e } else { e };
        }
        self.i = start + j;
        Some(Number {
            text: self.s.get(start..start + j)?,
            negative,
            integer,
            mantissa,
            exact,
            exp10,
        })
    }

    /// A number as `f64`, correctly rounded; `None` when out of range (serde_json
    /// reports that) or not a JSON number.
    pub(crate) fn f64(&mut self) -> Option<f64> {
        let n = self.number()?;
        let x = if n.exact && n.mantissa < 1 << 53 && n.exp10.abs() <= 22 {
            // Clinger's fast path: the integer and the power of ten are exact doubles,
            // so one IEEE multiplication or division is correctly rounded.
            let m = n.mantissa as f64;
            let p = POW10[n.exp10.unsigned_abs() as usize];
            let x = if n.exp10 < 0 { m / p } else { m * p };
            if n.negative { -x } else { x }
        } else if let Some(x) = n
            .exact
            .then(|| exact_decimal(n.mantissa, n.exp10))
            .flatten()
        {
            // All digits in the u64 (the 17-digit numbers of a shortest round trip):
            // rounded exactly in integer arithmetic, without parsing the text again.
            if n.negative { -x } else { x }
        } else {
            // Eisel–Lemire with a correct fallback (core's parser, correctly rounded).
            n.text.parse::<f64>().ok()?
        };
        x.is_finite().then_some(x)
    }

    /// A non-negative JSON integer that fits `u32` (what serde reads into a `u32`).
    pub(crate) fn u32(&mut self) -> Option<u32> {
        let n = self.number()?;
        if !n.integer || n.negative || !n.exact || n.exp10 != 0 {
            return None;
        }
        u32::try_from(n.mantissa).ok()
    }
}

/// Reads the digits of `rest` from `j` on into `mantissa` (`exact` turns false when they
/// overflow it); returns where they end and the new `mantissa` and `exact`. Eight digits
/// at a time where it can (SWAR: Lemire, "Number parsing at a gigabyte per second",
/// 2021, §"Parsing eight digits").
fn digits(rest: &[u8], mut j: usize, mut mantissa: u64, mut exact: bool) -> (usize, u64, bool) {
    while let Some(chunk) = rest.get(j..j + 8) {
        let mut b = [0u8; 8];
        b.copy_from_slice(chunk);
        let v = u64::from_le_bytes(b);
        let all_digits = (v.wrapping_add(0x4646_4646_4646_4646)
            | v.wrapping_sub(0x3030_3030_3030_3030))
            & 0x8080_8080_8080_8080
            == 0;
        if !all_digits || mantissa >= 100_000_000_000 {
            break;
        }
        let mut v = v - 0x3030_3030_3030_3030;
        v = v * 10 + (v >> 8);
        v = ((v & 0x0000_00FF_0000_00FF).wrapping_mul(0x000F_4240_0000_0064)
            + ((v >> 16) & 0x0000_00FF_0000_00FF).wrapping_mul(0x0000_2710_0000_0001))
            >> 32;
        mantissa = mantissa * 100_000_000 + v;
        j += 8;
    }
    while let Some(&c) = rest.get(j) {
        let d = c.wrapping_sub(b'0');
        if d > 9 {
            break;
        }
        match mantissa
            .checked_mul(10)
            .and_then(|m| m.checked_add(u64::from(d)))
        {
            Some(m) => mantissa = m,
            None => exact = false,
        }
        j += 1;
    }
    (j, mantissa, exact)
}

/// 5^0 … 5^27: the powers of five below 2⁶⁴.
static POW5: [u64; 28] = {
    let mut t = [1u64; 28];
    let mut i = 1;
    while i < 28 {
        t[i] = t[i - 1] * 5;
        i += 1;
    }
    t
};

/// m·10^exp10 correctly rounded to the nearest double (ties to even), for
/// −27 ≤ exp10 ≤ 19; `None` outside that range.
///
/// - exp10 ≥ 0: m·10^exp10 < 2⁶⁴·10¹⁹ < 2¹²⁸ is an exact `u128`, and Rust's `u128` to
///   `f64` conversion rounds to nearest, ties to even.
/// - exp10 = −k < 0: m·10⁻ᵏ = (m / 5ᵏ)·2⁻ᵏ. With d = 5ᵏ < 2⁶⁴ and m shifted left by s
///   so that the quotient q = ⌊m·2ˢ / d⌋ has at least 56 bits, q's top 53 bits are the
///   significand, the bits below them and the remainder r (a sticky bit) decide the
///   rounding exactly, and the result is that significand times a power of two (a
///   normal double: |m·10⁻ᵏ| ≥ 10⁻²⁷), so the multiplication is exact.
pub(crate) fn exact_decimal(m: u64, exp10: i64) -> Option<f64> {
    if m == 0 {
        return Some(0.0);
    }
    if (0..=19).contains(&exp10) {
        let p = 10u128.pow(exp10 as u32);
        return Some((u128::from(m) * p) as f64);
    }
    let k = usize::try_from(-exp10).ok().filter(|&k| k <= 27)?;
    let d = u128::from(*POW5.get(k)?);
    let (bm, bd) = (64 - m.leading_zeros(), 128 - d.leading_zeros());
    let s = (56 + bd).saturating_sub(bm);
    let num = u128::from(m) << s;
    let (q, r) = (num / d, num % d);
    let mut extra = (128 - q.leading_zeros()) - 53;
    let mut mant = q >> extra;
    let rem = q & ((1u128 << extra) - 1);
    let half = 1u128 << (extra - 1);
    if rem > half || (rem == half && (r != 0 || mant & 1 == 1)) {
        mant += 1;
        if mant == 1 << 53 {
            mant >>= 1;
            extra += 1;
        }
    }
    // mant·2^(extra − s − k); the exponent lies far inside the normal range.
    let e2 = i64::from(extra) - i64::from(s) - k as i64;
    let scale = f64::from_bits(((1023 + e2) as u64) << 52);
    // mant < 2⁵⁴: through u64, one conversion instruction (not the u128 routine).
    Some(mant as u64 as f64 * scale)
}

/// A scanned number.
struct Number<'a> {
    text: &'a str,
    negative: bool,
    /// No fraction and no exponent.
    integer: bool,
    mantissa: u64,
    /// All significant digits are in `mantissa`.
    exact: bool,
    /// The value is ±`mantissa`·10^`exp10` when `exact`.
    exp10: i64,
}

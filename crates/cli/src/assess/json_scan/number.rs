//! Numbers of the scanner.

use super::Scan;
use super::lemire::exact_decimal;

/// 10^0 … 10^22: the powers of ten a double holds exactly.
static POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

impl<'a> Scan<'a> {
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
            // ASCII by construction: the check is only for the type.
            text: core::str::from_utf8(self.b.get(start..start + j)?).ok()?,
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
        self.f64_short().or_else(|| self.f64_general())
    }

    /// [`Scan::f64`] of any JSON number.
    fn f64_general(&mut self) -> Option<f64> {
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

    /// The common numbers of [`Scan::f64`] in a few word operations: `-?`, an integer
    /// part of 1–7 digits, an optional fraction of 1–23 digits whose digits (with the
    /// integer's) fit a `u64`, an optional exponent of 1–3 digits. `None` for anything
    /// else, read again by the general scanner; when it answers, it consumed the same
    /// text and gives the same value as that scanner.
    fn f64_short(&mut self) -> Option<f64> {
        let b = self.b;
        let start = self.i;
        let negative = b.get(start) == Some(&b'-');
        let mut j = start + usize::from(negative);
        let (n, v) = digit_run(b, j);
        // 0 digits, 8 or more (long integers: the general path), or a leading zero.
        if !(1..8).contains(&n) || (n > 1 && b.get(j) == Some(&b'0')) {
            return None;
        }
        j += n;
        let mut mantissa = v;
        let mut exp10: i64 = 0;
        if b.get(j) == Some(&b'.') {
            j += 1;
            // Up to three runs of eight: the second and third count only when the one
            // before was full; chosen without branches (the fraction's length varies
            // from number to number, a loop exit there is mispredicted).
            let (n1, v1) = digit_run(b, j);
            if n1 == 0 {
                return None;
            }
            let (n2, v2) = if n1 == 8 { digit_run(b, j + 8) } else { (0, 0) };
            let (n3, v3) = if n2 == 8 {
                digit_run(b, j + 16)
            } else {
                (0, 0)
            };
            for (n, v) in [(n1, v1), (n2, v2), (n3, v3)] {
                mantissa = mantissa.checked_mul(POW10_U64[n])?.checked_add(v)?;
            }
            j += n1 + n2 + n3;
            exp10 = -((n1 + n2 + n3) as i64);
            if n3 == 8 {
                return None; // 24 digits or more: the general path
            }
        }
        if let Some(b'e' | b'E') = b.get(j) {
            j += 1;
            let negative_exp = b.get(j) == Some(&b'-');
            if let Some(b'-' | b'+') = b.get(j) {
                j += 1;
            }
            let mut e: i64 = 0;
            let from = j;
            while let Some(d) = b.get(j).map(|c| c.wrapping_sub(b'0')).filter(|&d| d <= 9) {
                // Saturating: a long run (refused below, for the general path) must not
                // overflow on the way.
                e = e.saturating_mul(10).saturating_add(i64::from(d));
                j += 1;
            }
            if j == from || j - from > 3 {
                return None;
            }
            exp10 += if negative_exp { -e } else { e };
        }
        let x = if mantissa < 1 << 53 && exp10.abs() <= 22 {
            // Clinger's fast path, as in `f64`.
            let m = mantissa as f64;
            let p = POW10[exp10.unsigned_abs() as usize];
            if exp10 < 0 { m / p } else { m * p }
        } else {
            exact_decimal(mantissa, exp10)?
        };
        let x = if negative { -x } else { x };
        self.i = j;
        x.is_finite().then_some(x)
    }

    /// A non-negative JSON integer that fits `u32` (what serde reads into a `u32`).
    pub(crate) fn u32(&mut self) -> Option<u32> {
        self.u32_short().or_else(|| self.u32_general())
    }

    /// [`Scan::u32`] of 1–16 plain digits without a leading zero, followed by neither a
    /// fraction nor an exponent (`{"sec":12,"nsec":345000000}`); `None` for anything
    /// else, which the general scanner reads again.
    fn u32_short(&mut self) -> Option<u32> {
        let j = self.i;
        let (n1, v1) = digit_run(self.b, j);
        let (n2, v2) = if n1 == 8 {
            digit_run(self.b, j + 8)
        } else {
            (0, 0)
        };
        let n = n1 + n2;
        let leading_zero = n > 1 && self.b.get(j) == Some(&b'0');
        let after = self.b.get(j + n).copied();
        if n == 0 || n2 == 8 || leading_zero || matches!(after, Some(b'.' | b'e' | b'E')) {
            return None;
        }
        let v = u32::try_from(v1 * POW10_U64[n2] + v2).ok()?;
        self.i = j + n;
        Some(v)
    }

    /// [`Scan::u32`] of any JSON number.
    fn u32_general(&mut self) -> Option<u32> {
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
        mantissa = mantissa * 100_000_000 + eight_digits(v - 0x3030_3030_3030_3030);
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

/// 10^0 … 10^8 as integers.
static POW10_U64: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// The run of ASCII digits at `b[j..]`, at most 8 of them: (how many, their value).
/// One 8-byte load (zero-padded past the end: NUL is not a digit). The first byte that
/// is not a digit is found by the SWAR test of [`digits`] (exact at the lowest flagged
/// byte, below which all bytes are digits, so no borrow or carry reaches it); the digits
/// before it are shifted to the top of the word, the empty low bytes reading as leading
/// zeros, and converted eight at once.
fn digit_run(b: &[u8], j: usize) -> (usize, u64) {
    let w = match b.get(j..j + 8) {
        Some(&[b0, b1, b2, b3, b4, b5, b6, b7]) => {
            u64::from_le_bytes([b0, b1, b2, b3, b4, b5, b6, b7])
        }
        _ => {
            let mut pad = [0u8; 8];
            for (p, &c) in pad.iter_mut().zip(b.get(j..).unwrap_or_default()) {
                *p = c;
            }
            u64::from_le_bytes(pad)
        }
    };
    let flags = (w.wrapping_add(0x4646_4646_4646_4646) | w.wrapping_sub(0x3030_3030_3030_3030))
        & 0x8080_8080_8080_8080;
    let n = (flags.trailing_zeros() / 8) as usize;
    if n == 0 {
        return (0, 0);
    }
    let v = w.wrapping_sub(0x3030_3030_3030_3030) << (8 * (8 - n));
    (n, eight_digits(v))
}

/// Eight digit values (0–9, one per byte, the first in the lowest byte) as one number
/// (Lemire 2021, §"Parsing eight digits").
fn eight_digits(mut v: u64) -> u64 {
    v = v.wrapping_mul(10).wrapping_add(v >> 8);
    ((v & 0x0000_00FF_0000_00FF)
        .wrapping_mul(0x000F_4240_0000_0064)
        .wrapping_add(((v >> 16) & 0x0000_00FF_0000_00FF).wrapping_mul(0x0000_2710_0000_0001)))
        >> 32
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

#[cfg(test)]
mod tests {
    use proptest::prelude::*;

    use super::Scan;

    /// What a scan reads from `text`: the value's bits and where it stopped.
    fn read(text: &str, short: bool) -> Option<(u64, usize)> {
        let mut s = Scan::new(text.as_bytes());
        let x = if short {
            s.f64_short()
        } else {
            s.f64_general()
        }?;
        Some((x.to_bits(), s.i))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        /// Wherever the short path answers, the general scanner reads the same value and
        /// stops at the same byte; numbers of the generator's shapes (17 significant
        /// digits, leading zeros, exponents) take the short path.
        #[test]
        fn short_path_reads_what_the_general_scanner_reads(
            int in "-?[0-9]{0,9}",
            frac in "(\\.[0-9]{0,26})?",
            exp in "([eE][+-]?[0-9]{0,4})?",
            after in "[,}\\]a.eE0-9 ]{0,9}",
        ) {
            let text = format!("{int}{frac}{exp}{after}");
            if let Some(short) = read(&text, true) {
                prop_assert_eq!(Some(short), read(&text, false), "{}", text);
            }
        }

        #[test]
        fn shortest_round_trips_take_the_short_path(x in any::<f64>(), after in "[,}]{8}") {
            let text = format!("{}{after}", serde_json::to_string(&x).unwrap_or_default());
            let general = read(&text, false);
            if x.is_finite() && x.abs() > 1e-7 && x.abs() < 1e7 {
                prop_assert_eq!(read(&text, true), general, "{}", text);
            } else if let Some(short) = read(&text, true) {
                prop_assert_eq!(Some(short), general, "{}", text);
            }
        }
    }

    proptest! {
        /// The short `u32` path reads what the general scanner reads, where it answers.
        #[test]
        fn short_u32_reads_what_the_general_scanner_reads(
            text in "-?[0-9]{0,18}([.eE][0-9+-]{0,3})?[,} ]{0,3}",
        ) {
            let general = {
                let mut s = Scan::new(text.as_bytes());
                s.u32_general().map(|v| (v, s.i))
            };
            let mut s = Scan::new(text.as_bytes());
            if let Some(v) = s.u32_short() {
                prop_assert_eq!(Some((v, s.i)), general, "{}", text);
            }
        }
    }

    #[test]
    fn short_u32_edge_cases() {
        for (text, want) in [
            ("0,", Some(0)),
            ("7}", Some(7)),
            ("999999999}", Some(999_999_999)),
            ("4294967295,", Some(u32::MAX)),
            ("4294967296,", None),
            ("01,", Some(0)), // "0", then the caller meets "1"
            ("1.0,", None),
            ("1e3,", None),
            ("-1,", None),
        ] {
            let mut s = Scan::new(text.as_bytes());
            assert_eq!(s.u32(), want, "{text}");
            let mut g = Scan::new(text.as_bytes());
            assert_eq!(g.u32_general(), want, "{text}");
        }
    }

    #[test]
    fn short_path_edge_cases() {
        for text in [
            "0}}}}}}}}",
            "-0}}}}}}}}",
            "0.0,}}}}}}}",
            "-0.0,}}}}}}}",
            "00.5,}}}}}}",
            "1.}}}}}}}}",
            ".5}}}}}}}}",
            "-}}}}}}}}}",
            "1e}}}}}}}}",
            "1e+}}}}}}}",
            "1e-400}}}}}}",
            "1e308}}}}}}",
            "1e309}}}}}}",
            "9999999.99999999999999}}}}}}}}",
            "12345678.5}}}}}}}",
            "0.29999407825684114,}}}}}}}}",
            "-4.898587196589413e-17,}}}}}}}}",
            "0.0002513207976670522,}}}}}}}}",
            "18446744073709551615.0}}}}}}}}",
        ] {
            if let Some(short) = read(text, true) {
                assert_eq!(Some(short), read(text, false), "{text}");
            }
        }
        // Fewer than 8 bytes to load, at the very end.
        for text in ["0.5", "-12", "1e5", "0.12345678", "3.1415926535897932"] {
            assert_eq!(read(text, true), read(text, false), "{text}");
            assert_eq!(read(text, true).map(|r| r.1), Some(text.len()), "{text}");
        }
        // The generator's shapes are read by the short path.
        for text in [
            "0.29999407825684114,}}}}}}}}",
            "-0.0002513207976670522,}}}}}}}}",
        ] {
            assert!(read(text, true).is_some(), "{text}");
        }
    }
}

//! A strict, allocation-free JSON scanner for the hot message decoders
//! ([`super::body_json`]): it accepts a subset of JSON (UTF-8 text, keys and strings
//! without escapes or control characters, numbers exactly per RFC 8259 §6) and answers
//! `None` for anything else, so that its callers can hand such input to `serde_json`, which then gives the
//! exact result or error text it always gave. Whatever it accepts, it reads as
//! `serde_json` (with `float_roundtrip`) does: numbers are correctly rounded.

/// A position in one JSON text.
#[derive(Debug)]
pub(crate) struct Scan<'a> {
    /// The text. Not checked as UTF-8 as a whole: outside strings only ASCII is ever
    /// accepted, and each string is checked as it is read, so an accepted text is UTF-8.
    b: &'a [u8],
    i: usize,
}

impl<'a> Scan<'a> {
    /// A scanner at the start of `b`.
    pub(crate) fn new(b: &'a [u8]) -> Self {
        Self { b, i: 0 }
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
        core::str::from_utf8(self.b.get(start..start + j)?).ok()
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
}

mod lemire;
mod number;
#[cfg(test)]
pub(crate) use lemire::exact_decimal;

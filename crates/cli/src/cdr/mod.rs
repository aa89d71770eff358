//! ROS 2 CDR (XCDR1, the `cdr` message encoding of MCAP): a bounds-checked reader and a
//! writer, and the few messages poise reads.
//!
//! Layout: a 4-byte encapsulation header (`00 01` little endian, `00 00` big endian, then
//! two option bytes), then the fields, each aligned to its own size counted from the end
//! of the header. Strings are a `u32` length that counts a trailing NUL, then the bytes.

mod messages;
mod writer;

pub use messages::{
    JointState, PointStamped, decode_body_state, decode_joint_state, decode_point_stamped,
    encode_joint_state,
};
pub use writer::CdrWriter;

use std::fmt;

/// Why a CDR message could not be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum CdrError {
    /// The message ended before field `field` (byte offset `at`).
    Truncated {
        /// Field being read.
        field: &'static str,
        /// Byte offset in the message.
        at: usize,
    },
    /// The encapsulation header is not plain CDR (e.g. XCDR2 or garbage).
    BadEncapsulation([u8; 2]),
    /// A string is not UTF-8 or lacks its NUL.
    BadString(&'static str),
    /// A sequence claims more elements than the message can hold.
    BadLength(&'static str),
}

impl fmt::Display for CdrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Truncated { field, at } => {
                write!(f, "message ends at byte {at}, before field `{field}`")
            }
            Self::BadEncapsulation(b) => {
                write!(
                    f,
                    "encapsulation {:02x} {:02x} is not CDR (want 00 01 or 00 00)",
                    b[0], b[1]
                )
            }
            Self::BadString(field) => write!(f, "string `{field}` is not NUL-terminated UTF-8"),
            Self::BadLength(field) => write!(f, "sequence `{field}` is longer than the message"),
        }
    }
}

impl std::error::Error for CdrError {}

/// A bounds-checked CDR reader over one message.
#[derive(Debug)]
pub struct CdrReader<'a> {
    body: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> CdrReader<'a> {
    /// Reads the encapsulation header.
    ///
    /// # Errors
    /// [`CdrError::BadEncapsulation`] or [`CdrError::Truncated`].
    pub fn new(msg: &'a [u8]) -> Result<Self, CdrError> {
        let (head, body) = msg.split_at_checked(4).ok_or(CdrError::Truncated {
            field: "encapsulation",
            at: msg.len(),
        })?;
        let little = match [head[0], head[1]] {
            [0, 1] => true,
            [0, 0] => false,
            other => return Err(CdrError::BadEncapsulation(other)),
        };
        Ok(Self {
            body,
            pos: 0,
            little,
        })
    }

    fn take<const N: usize>(&mut self, field: &'static str) -> Result<[u8; N], CdrError> {
        // Align to the primitive's size, from the start of the body.
        let aligned = self.pos.next_multiple_of(N);
        let end = aligned.checked_add(N).ok_or(CdrError::Truncated {
            field,
            at: self.pos + 4,
        })?;
        let bytes = self.body.get(aligned..end).ok_or(CdrError::Truncated {
            field,
            at: self.pos + 4,
        })?;
        self.pos = end;
        let mut out = [0u8; N];
        out.copy_from_slice(bytes);
        if !self.little {
            out.reverse();
        }
        Ok(out)
    }

    /// A `uint32`.
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn u32(&mut self, field: &'static str) -> Result<u32, CdrError> {
        self.take::<4>(field).map(u32::from_le_bytes)
    }

    /// An `int32`.
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn i32(&mut self, field: &'static str) -> Result<i32, CdrError> {
        self.take::<4>(field).map(i32::from_le_bytes)
    }

    /// A `float64`.
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn f64(&mut self, field: &'static str) -> Result<f64, CdrError> {
        self.take::<8>(field).map(f64::from_le_bytes)
    }

    /// A `bool` (any non-zero byte is true).
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn bool(&mut self, field: &'static str) -> Result<bool, CdrError> {
        self.take::<1>(field).map(|b| b[0] != 0)
    }

    /// A `string`, borrowed.
    ///
    /// # Errors
    /// [`CdrError::Truncated`], [`CdrError::BadString`].
    pub fn string(&mut self, field: &'static str) -> Result<&'a str, CdrError> {
        let text = self.string_bytes(field)?;
        std::str::from_utf8(text).map_err(|_| CdrError::BadString(field))
    }

    /// A `string` that is only checked, not kept (the `frame_id` poise ignores): the
    /// errors of [`CdrReader::string`]; ASCII text is checked without the UTF-8 decoder.
    ///
    /// # Errors
    /// [`CdrError::Truncated`], [`CdrError::BadString`].
    pub fn skip_string(&mut self, field: &'static str) -> Result<(), CdrError> {
        let text = self.string_bytes(field)?;
        if text.is_ascii() || std::str::from_utf8(text).is_ok() {
            Ok(())
        } else {
            Err(CdrError::BadString(field))
        }
    }

    /// The bytes of a `string` before its NUL.
    fn string_bytes(&mut self, field: &'static str) -> Result<&'a [u8], CdrError> {
        let len = usize::try_from(self.u32(field)?).map_err(|_| CdrError::BadLength(field))?;
        let end = self
            .pos
            .checked_add(len)
            .ok_or(CdrError::BadLength(field))?;
        let bytes = self.body.get(self.pos..end).ok_or(CdrError::Truncated {
            field,
            at: self.pos + 4,
        })?;
        self.pos = end;
        // ROS 2 writes the NUL; an empty string is length 1 ("\0"), but accept length 0 too.
        match bytes.split_last() {
            None => Ok(&[][..]),
            Some((0, rest)) => Ok(rest),
            Some(_) => Err(CdrError::BadString(field)),
        }
    }

    /// A sequence length, checked against the bytes left (each element ≥ `min_size` bytes).
    ///
    /// # Errors
    /// [`CdrError::Truncated`], [`CdrError::BadLength`].
    pub fn seq_len(&mut self, field: &'static str, min_size: usize) -> Result<usize, CdrError> {
        let n = usize::try_from(self.u32(field)?).map_err(|_| CdrError::BadLength(field))?;
        let left = self.body.len().saturating_sub(self.pos);
        if n.saturating_mul(min_size.max(1)) > left {
            return Err(CdrError::BadLength(field));
        }
        Ok(n)
    }

    /// A `builtin_interfaces/Time` as nanoseconds (negative times clamp to 0).
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn stamp(&mut self) -> Result<u64, CdrError> {
        let sec = self.i32("header.stamp.sec")?;
        let nsec = self.u32("header.stamp.nanosec")?;
        let sec = u64::try_from(sec).unwrap_or(0);
        Ok(sec * 1_000_000_000 + u64::from(nsec))
    }

    /// A point / vector of three `float64`.
    ///
    /// # Errors
    /// [`CdrError::Truncated`].
    pub fn vec3(&mut self, field: &'static str) -> Result<[f64; 3], CdrError> {
        // The three doubles lie back to back after one alignment: read them as one slice
        // (the hot path of BodyState logs); a short message takes the field-by-field
        // path, which says exactly where it stops.
        let aligned = self.pos.next_multiple_of(8);
        if let Some(b) = self
            .body
            .get(aligned..aligned.saturating_add(24))
            .and_then(|b| <&[u8; 24]>::try_from(b).ok())
        {
            // A fixed-size array: no bounds checks left, one byte-order branch.
            let word = |i: usize| {
                let mut x = [0u8; 8];
                x.copy_from_slice(b.get(i * 8..i * 8 + 8).unwrap_or(&[0; 8]));
                u64::from_le_bytes(x)
            };
            let mut v = [word(0), word(1), word(2)];
            if !self.little {
                v = v.map(u64::swap_bytes);
            }
            self.pos = aligned + 24;
            return Ok(v.map(f64::from_bits));
        }
        Ok([self.f64(field)?, self.f64(field)?, self.f64(field)?])
    }
}

#[cfg(test)]
mod tests {
    use super::{CdrError, CdrReader};

    /// `vec3` reads what three `f64` reads read, in both byte orders, after any
    /// misalignment; a short message fails where the field-by-field read fails.
    #[test]
    fn vec3_is_three_f64_reads() {
        let xs = [1.5f64, -0.0, 1e-300];
        for little in [true, false] {
            for pad in 0..8usize {
                let mut msg = vec![0, u8::from(little), 0, 0];
                msg.extend(std::iter::repeat_n(7u8, pad));
                let at = 4 + pad.next_multiple_of(8);
                msg.resize(at, 0);
                for x in xs {
                    msg.extend(if little {
                        x.to_le_bytes()
                    } else {
                        x.to_be_bytes()
                    });
                }
                let skip = |r: &mut CdrReader<'_>| {
                    for _ in 0..pad {
                        r.bool("pad").expect("pad");
                    }
                };
                let mut r = CdrReader::new(&msg).expect("header");
                skip(&mut r);
                let v = r.vec3("v").expect("vec3");
                assert_eq!(v.map(f64::to_bits), xs.map(f64::to_bits));
                for cut in 1..=24 {
                    let short = &msg[..msg.len() - cut];
                    let mut a = CdrReader::new(short).expect("header");
                    skip(&mut a);
                    let mut b = CdrReader::new(short).expect("header");
                    skip(&mut b);
                    let slow: Result<[f64; 3], CdrError> =
                        (|| Ok([b.f64("v")?, b.f64("v")?, b.f64("v")?]))();
                    assert_eq!(a.vec3("v").err(), slow.err());
                }
            }
        }
    }
}

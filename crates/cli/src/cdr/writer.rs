//! A little-endian CDR writer, for the logs poise generates and for tests.

/// Writes one CDR message into a reused buffer.
#[derive(Debug, Default)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl CdrWriter {
    /// Starts a new message (clears the buffer, writes the little-endian header).
    pub fn start(&mut self) -> &mut Self {
        self.buf.clear();
        self.buf.extend_from_slice(&[0, 1, 0, 0]);
        self
    }

    /// Pads with zeros to a multiple of `n` (a power of two, at most 8) counted from the
    /// end of the header: 8 zero bytes appended in one fixed-size store, then cut back
    /// (no variable-length fill or copy call per field).
    #[inline(always)]
    fn align(&mut self, n: usize) {
        let body = self.buf.len().wrapping_sub(4);
        let pad = body.wrapping_neg() & (n - 1);
        let keep = self.buf.len() + pad;
        self.buf.extend_from_slice(&[0u8; 8]);
        self.buf.truncate(keep);
    }

    /// A `uint32`.
    #[inline]
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// An `int32`.
    #[inline]
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `float64`.
    #[inline]
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// Consecutive `float64`s (a fixed array, or several fields in a row): aligned once,
    /// room made once, then one 8-byte store each.
    #[inline]
    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.align(8);
        self.buf.reserve(v.len() * 8);
        for x in v {
            self.buf.extend_from_slice(&x.to_le_bytes());
        }
        self
    }

    /// A `uint8`.
    #[inline]
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.buf.push(v);
        self
    }

    /// A `bool`.
    #[inline]
    pub fn bool(&mut self, v: bool) -> &mut Self {
        self.buf.push(u8::from(v));
        self
    }

    /// A `string` (length with the NUL, bytes, NUL).
    #[inline]
    pub fn string(&mut self, s: &str) -> &mut Self {
        self.u32(u32::try_from(s.len() + 1).unwrap_or(u32::MAX));
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
        self
    }

    /// A `std_msgs/Header` with the stamp in nanoseconds.
    pub fn header(&mut self, stamp_ns: u64, frame_id: &str) -> &mut Self {
        let sec = i32::try_from(stamp_ns / 1_000_000_000).unwrap_or(i32::MAX);
        let nsec = u32::try_from(stamp_ns % 1_000_000_000).unwrap_or(0);
        self.i32(sec).u32(nsec).string(frame_id)
    }

    /// Three `float64`.
    #[inline]
    pub fn vec3(&mut self, v: [f64; 3]) -> &mut Self {
        self.f64(v[0]).f64(v[1]).f64(v[2])
    }

    /// The buffer, emptied, for an encoder that writes the whole message itself
    /// (header included).
    pub fn clear(&mut self) -> &mut Vec<u8> {
        self.buf.clear();
        &mut self.buf
    }

    /// The message so far.
    #[must_use]
    pub fn bytes(&self) -> &[u8] {
        &self.buf
    }

    /// The message so far, to overwrite fields in place (its length stays).
    pub fn bytes_mut(&mut self) -> &mut [u8] {
        &mut self.buf
    }
}

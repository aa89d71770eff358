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

    fn align(&mut self, n: usize) {
        let body = self.buf.len() - 4;
        let pad = body.next_multiple_of(n) - body;
        self.buf.resize(self.buf.len() + pad, 0);
    }

    /// A `uint32`.
    pub fn u32(&mut self, v: u32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// An `int32`.
    pub fn i32(&mut self, v: i32) -> &mut Self {
        self.align(4);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// A `float64`.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.align(8);
        self.buf.extend_from_slice(&v.to_le_bytes());
        self
    }

    /// Consecutive `float64`s (a fixed array, or several fields in a row): aligned once,
    /// then written in one copy.
    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.align(8);
        let start = self.buf.len();
        self.buf.resize(start + v.len() * 8, 0);
        if let Some(out) = self.buf.get_mut(start..) {
            for (b, x) in out.chunks_exact_mut(8).zip(v) {
                b.copy_from_slice(&x.to_le_bytes());
            }
        }
        self
    }

    /// A `uint8`.
    pub fn u8(&mut self, v: u8) -> &mut Self {
        self.buf.push(v);
        self
    }

    /// A `bool`.
    pub fn bool(&mut self, v: bool) -> &mut Self {
        self.buf.push(u8::from(v));
        self
    }

    /// A `string` (length with the NUL, bytes, NUL).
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
}

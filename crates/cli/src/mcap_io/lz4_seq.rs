//! LZ4 block sequences (LZ4 block format, <https://github.com/lz4/lz4/blob/dev/doc/lz4_Block_format.md>):
//! each sequence is a token (literal length in the high 4 bits, match length − 4 in the
//! low 4 bits; 15 means "more bytes follow", each 255 adding 255 until one below 255),
//! the literals, a 2-byte little-endian offset (1–65 535) and the match length's extra
//! bytes. The last sequence of a block is literals only. A block obeys the end rules:
//! its last 5 bytes are literals and its last match starts at least 12 bytes before its
//! end, which the match finder ([`super::lz4_delta`]) guarantees through [`match_end`]
//! and [`match_start`].

/// Shortest match, bytes (LZ4 block format: "minmatch").
pub(super) const MIN_MATCH: usize = 4;

/// Largest match offset, bytes: the 2-byte offset field.
pub(super) const MAX_OFFSET: usize = 65_535;

/// A match must end this many bytes before the block's end ("the last 5 bytes are
/// always literals").
const LAST_LITERALS: usize = 5;

/// A match must start this many bytes before the block's end ("the last match must start
/// at least 12 bytes before the end of the block").
const MF_LIMIT: usize = 12;

/// Exclusive bound of match ends in a block of `n` bytes (0 if the block is too short
/// for any match).
pub(super) const fn match_end(n: usize) -> usize {
    n.saturating_sub(LAST_LITERALS)
}

/// Exclusive bound of match starts in a block of `n` bytes: a start `i` is allowed when
/// `i < match_start(n)`, i.e. `i <= n - 12`.
pub(super) const fn match_start(n: usize) -> usize {
    (n + 1).saturating_sub(MF_LIMIT)
}

/// Worst-case size of a block of `n` bytes encoded as sequences (all literals: one
/// token, `n / 255 + 1` length bytes), plus the [`SLACK`] the literal copies overrun
/// into, bytes.
pub(super) const fn bound(n: usize) -> usize {
    n + n / 255 + 16 + SLACK
}

/// Bytes a literal copy may write past its end (it moves 32-byte pieces).
const SLACK: usize = 32;

/// Most literals [`Sink::sequence`] copies as one fixed-size piece, bytes.
const SHORT: usize = 64;

/// Sequences written into a buffer sized by [`bound`]. A write that would not fit is
/// dropped and marks the sink `full` (the block is then stored raw instead), so the
/// encoder can never write out of bounds nor emit a truncated block as valid.
pub(super) struct Sink<'a> {
    buf: &'a mut [u8],
    at: usize,
    /// A write did not fit.
    pub(super) full: bool,
}

impl<'a> Sink<'a> {
    pub(super) fn new(buf: &'a mut [u8]) -> Self {
        Self {
            buf,
            at: 0,
            full: false,
        }
    }

    /// Bytes written.
    pub(super) const fn len(&self) -> usize {
        self.at
    }

    #[inline(always)]
    fn byte(&mut self, b: u8) {
        match self.buf.get_mut(self.at) {
            Some(slot) => *slot = b,
            None => self.full = true,
        }
        self.at += 1;
    }

    /// Appends `src[from..from + len]`, in 32-byte pieces when both sides have room
    /// for the overrun (the bytes past `len` are overwritten by what follows).
    #[inline(always)]
    fn copy(&mut self, src: &[u8], from: usize, len: usize) {
        let mut k = 0;
        while k < len {
            let (Some(s), Some(d)) = (
                src.get(from + k..).and_then(<[u8]>::first_chunk::<SLACK>),
                self.buf
                    .get_mut(self.at + k..)
                    .and_then(<[u8]>::first_chunk_mut::<SLACK>),
            ) else {
                break;
            };
            *d = *s;
            k += SLACK;
        }
        if k < len {
            self.copy_exact(src, from + k, self.at + k, len - k);
        }
        self.at += len;
    }

    /// The last piece of [`Sink::copy`], exactly (near the end of the block or the
    /// buffer): `src[from..from + len]` to `buf[to..]`; marks the sink `full` when it
    /// does not fit.
    #[cold]
    fn copy_exact(&mut self, src: &[u8], from: usize, to: usize, len: usize) {
        match (src.get(from..from + len), self.buf.get_mut(to..to + len)) {
            (Some(s), Some(d)) => d.copy_from_slice(s),
            _ => self.full = true,
        }
    }

    /// Appends one length's extra bytes (after a nibble of 15): 255s, then the remainder.
    fn put_len(&mut self, mut n: usize) {
        while n >= 255 {
            self.byte(255);
            n -= 255;
        }
        self.byte(n as u8);
    }

    /// Appends a sequence: the literals `src[from..to]`, then a match of `len`
    /// (≥ [`MIN_MATCH`]) bytes at `offset` (1..=[`MAX_OFFSET`]) back.
    ///
    /// The common case (at most [`SHORT`] literals, a match under 270 bytes: at most
    /// one extra length byte each) is written with fixed-size stores into a fixed
    /// window of the buffer: the token and the literal length's byte, the literals as
    /// one 64-byte copy, the offset and the match length's byte as 4 bytes; the bytes
    /// written past a field's end are overwritten by the next one (or lie past
    /// [`Sink::len`]). Longer literals take [`Sink::sequence_long`]; where the window
    /// does not fit (the end of the buffer or of `src`), the byte-exact path takes over.
    #[inline(always)]
    pub(super) fn sequence(
        &mut self,
        src: &[u8],
        from: usize,
        to: usize,
        offset: usize,
        len: usize,
    ) {
        let ll = to - from;
        let ml = len - MIN_MATCH;
        if ll > SHORT || ml >= 15 + 255 {
            return self.sequence_long(src, from, ll, offset, ml);
        }
        let (Some(out), Some(lits)) = (
            self.buf
                .get_mut(self.at..)
                .and_then(<[u8]>::first_chunk_mut::<{ SHORT + 8 }>),
            src.get(from..).and_then(<[u8]>::first_chunk::<SHORT>),
        ) else {
            return self.sequence_exact(src, from, ll, offset, ml);
        };
        let token = ((ll.min(15) as u8) << 4) | ml.min(15) as u8;
        let tail = (offset as u32 & 0xFFFF) | (ml.wrapping_sub(15) as u32 & 0xFF) << 16;
        let q = if ll < 15 {
            out[0] = token;
            if let Some(d) = out.get_mut(1..).and_then(<[u8]>::first_chunk_mut::<SHORT>) {
                *d = *lits;
            }
            1 + ll
        } else {
            out[0] = token;
            out[1] = (ll - 15) as u8;
            if let Some(d) = out.get_mut(2..).and_then(<[u8]>::first_chunk_mut::<SHORT>) {
                *d = *lits;
            }
            2 + ll
        };
        // q <= SHORT + 2: the tail's 4 bytes fit the window.
        if let Some(t) = out.get_mut(q..).and_then(<[u8]>::first_chunk_mut::<4>) {
            *t = tail.to_le_bytes();
        }
        self.at += q + 2 + usize::from(ml >= 15);
    }

    /// [`Sink::sequence`] with more than [`SHORT`] literals or a long match: the
    /// literals in 32-byte pieces into a window checked once.
    #[inline(never)]
    fn sequence_long(&mut self, src: &[u8], from: usize, ll: usize, offset: usize, ml: usize) {
        if ll >= 15 + 255 || ml >= 15 + 255 {
            return self.sequence_exact(src, from, ll, offset, ml);
        }
        let token = ((ll.min(15) as u8) << 4) | ml.min(15) as u8;
        let head = 1 + usize::from(ll >= 15);
        let pieces = ll.next_multiple_of(SLACK);
        let out = self.buf.get_mut(self.at..).unwrap_or_default();
        let Some(h) = out.first_chunk_mut::<2>() else {
            return self.sequence_exact(src, from, ll, offset, ml);
        };
        *h = [token, ll.wrapping_sub(15) as u8];
        let (Some(d), Some(s)) = (
            out.get_mut(head..head + pieces + 4),
            src.get(from..from + pieces),
        ) else {
            return self.sequence_exact(src, from, ll, offset, ml);
        };
        let (dp, _) = d.as_chunks_mut::<SLACK>();
        for (o, i) in dp.iter_mut().zip(s.as_chunks::<SLACK>().0) {
            *o = *i;
        }
        let tail = (offset as u32 & 0xFFFF) | (ml.wrapping_sub(15) as u32 & 0xFF) << 16;
        if let Some(t) = d.get_mut(ll..).and_then(<[u8]>::first_chunk_mut::<4>) {
            *t = tail.to_le_bytes();
        }
        self.at += head + ll + 2 + usize::from(ml >= 15);
    }

    /// [`Sink::sequence`] byte by byte, for any lengths (`ll` literals, match length
    /// − 4 `ml`).
    #[cold]
    fn sequence_exact(&mut self, src: &[u8], from: usize, ll: usize, offset: usize, ml: usize) {
        self.byte(((ll.min(15) as u8) << 4) | ml.min(15) as u8);
        if ll >= 15 {
            self.put_len(ll - 15);
        }
        self.copy(src, from, ll);
        let [o0, o1] = (offset as u16).to_le_bytes();
        self.byte(o0);
        self.byte(o1);
        if ml >= 15 {
            self.put_len(ml - 15);
        }
    }

    /// Appends the block's closing literals-only sequence, `src[from..]`.
    pub(super) fn last_literals(&mut self, src: &[u8], from: usize) {
        let ll = src.len().saturating_sub(from);
        self.byte((ll.min(15) as u8) << 4);
        if ll >= 15 {
            self.put_len(ll - 15);
        }
        self.copy(src, from, ll);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn decode(block: &[u8], size: usize) -> Vec<u8> {
        lz4::block::decompress(block, Some(size as i32)).expect("decodes")
    }

    #[test]
    fn long_lengths_take_extra_bytes() {
        // 300 literals, then a 300-byte match at offset 1 (a run of the last literal),
        // then 20 closing literals: both extra-length encodings (15 + 255 + 30 = 300;
        // 4 + 15 + 255 + 26 = 300).
        let mut src: Vec<u8> = (0..300u32).map(|i| (i % 251) as u8).collect();
        let last = *src.last().expect("300 literals");
        src.extend(std::iter::repeat_n(last, 300));
        src.extend_from_slice(&[7u8; 20]);
        let mut buf = vec![0; bound(src.len())];
        let mut sink = Sink::new(&mut buf);
        sink.sequence(&src, 0, 300, 1, 300);
        sink.last_literals(&src, 600);
        assert!(!sink.full);
        let n = sink.len();
        assert_eq!(buf[0], 0xFF);
        assert_eq!(decode(&buf[..n], src.len()), src);
    }

    #[test]
    fn a_full_buffer_is_reported_not_overrun() {
        let src = [1u8; 100];
        let mut buf = vec![0; 50];
        let mut sink = Sink::new(&mut buf);
        sink.last_literals(&src, 0);
        assert!(sink.full);
    }

    #[test]
    fn end_rules() {
        // A 12-byte block: the only allowed match start is 0, ending by byte 7.
        assert_eq!(match_start(12), 1);
        assert_eq!(match_end(12), 7);
        assert_eq!(match_start(11), 0);
        assert_eq!(match_end(3), 0);
    }
}

//! A record-aware LZ4 encoder for MCAP chunks: standard LZ4 frames whose matches come
//! from the previous record of the same channel instead of a hash search.
//!
//! **Format.** An LZ4 frame (magic, FLG = version 01 + independent blocks, BD = 4 MiB
//! maximum block size, header checksum), the chunk's records cut into blocks of at most
//! 4 MiB (a default 1 MiB chunk is one block), each block either LZ4 sequences
//! ([`super::lz4_seq`]) or, when that would not be smaller, stored raw (size field's
//! high bit), then the end mark. No block or content checksums: the chunk's CRC-32
//! guards the records. This is the MCAP "lz4" compression; liblz4 (`lz4::Decoder`),
//! python-lz4 (Python `mcap`) and poise's reader decode it.
//!
//! **Match rule.** The chunk is walked record by record (opcode, `u64` length, body).
//! For a message record the candidate is the latest earlier record in the block of the
//! same channel and the same length, within 65 535 bytes: consecutive messages of a
//! channel are nearly identical byte for byte at the same offsets (CDR verdicts: ~10
//! agreeing stretches per record, 60 % of its bytes). Then the record's 8-byte words
//! are compared with the candidate's, 64 at a time (fixed 64-byte pieces: eight loads,
//! XORs and tests, no bounds checks, no branches) into a bit mask, the XORs kept; each
//! run of equal words is one match at that distance, widened bytewise at both ends
//! through the kept XORs of its neighbouring words (leading/trailing zeros: no loads,
//! no loops). Consecutive records at the same distance (a channel's messages back to
//! back) are one stretch, so batches and runs cross record boundaries; a run reaching a
//! batch's end runs on word by word. Runs under [`MIN_RUN`] bytes stay literals; the
//! common sequence (≤ 64 literals) is written with fixed-size stores
//! ([`super::lz4_seq::Sink::sequence`]). A long record (over 512 bytes) without a
//! same-length candidate (a CDR scene whose outline or polygon has another point count)
//! is matched word by word against the channel's latest record all the same, as far as
//! its batches still find agreeing words (the fields before the first one that moved),
//! and hashed from there ([`Match::Shifted`]: `poise assess` of 2·10⁴ generated CDR
//! samples, callgrind, no LTO: `flush_chunk` −41 instructions per verdict, 4,688,218 →
//! 4,701,240 bytes, +0.3 %). Records without a candidate (the JSON
//! scene, whose numbers change width; a short record of a new length; a channel's first
//! message; schemas and channels) take liblz4's own method instead: a hash table (of 5
//! bytes) of earlier positions of such records (so mostly the channel's previous
//! record), matches of at least 4 bytes, misses stepping faster the longer they run.
//!
//! **Why the output is correct.** Every match is emitted only over bytes compared equal
//! at its distance, with `1 ≤ d ≤ 65 535` and its source inside the same block, so each
//! sequence copies exactly the bytes it replaces (LZ4 block format); match starts and
//! ends obey the end-of-block rules ([`super::lz4_seq::match_start`],
//! [`super::lz4_seq::match_end`]). Out-of-range reads compare as different (never as a
//! match), and the output is written through [`Sink`], which drops what does not fit
//! and then has the block stored raw; so a wrong record length can only cost ratio,
//! never correctness. `lz4_tests.rs` decodes random record streams with liblz4 (frame
//! and per block) and with a strict decoder that checks the end rules.
//!
//! **Trade, measured.** It is the writer's default LZ4 level
//! ([`super::ChunkCompressor::record_lz4`]): fewer mispredicted branches than liblz4's
//! hash search, and now fewer instructions per record. `poise assess -q small.mcap -o
//! out.mcap --no-scene` on 2·10⁴ generated CDR samples (fat-LTO release, callgrind,
//! `McapWriter::flush_chunk` inclusive): 57.6 M instructions before this word path
//! (2,880 per verdict record), 35.0 M after (1,750: the word mask ~385, finding runs
//! and their ends ~390, the sequences ~410, CRC-32 ~180, the record walk ~100); with
//! the (CDR) scene 69.8 M → 44.9 M. Bytes: 4,202,457 → 4,199,046 without the scene,
//! 4,679,269 → 4,688,218 (+0.2 %) with it; 10⁶ samples: 233.3 MB → 233.8 MB
//! (+0.2 %). `poise assess` of 10⁶ CDR samples, old and new binary interleaved, best
//! of 3 (CPU s): 1.11 → 1.05 (load 4), 2.27 → 2.15 and 2.33 → 2.11 (load 2, the host
//! at half speed).
//! `cargo bench -p poise-cli --bench chunk_lz4` (no LTO, two interleaved rounds):
//! 12.2 / 11.7 ms → 11.2 / 10.7 ms for 9.3 MB of records. What is left is per run of
//! equal words (~8.6 per verdict record, each a sequence: ~90 instructions for both),
//! and those runs are needed: leaving the verdicts' agreeing stretches of 9–13 bytes
//! (~5 per record, ~7 bytes saved each, of ~210 stored) as literals would cost ~15 %
//! more bytes.

use super::compress::{LZ4_BD_4MIB, close_block, lz4_frame_header, put};
use super::lz4_seq::{self, MAX_OFFSET, MIN_MATCH, Sink};
use super::records::op;

/// Largest block, bytes (LZ4 frame BD code 7).
pub(super) const BLOCK_MAX: usize = 4 << 20;

/// Candidates remembered per channel: the latest records of distinct lengths.
const WAYS: usize = 4;

/// Shortest match the word path emits, bytes: shorter agreeing stretches stay literals
/// (a sequence costs ~3 bytes and a branchy emit). At most a word: a run of equal words
/// that ends inside its batch is never shorter (it is not checked).
const MIN_RUN: usize = 8;
const _: () = assert!(MIN_RUN <= 8);

/// Bits of the hash table's index (4 Ki entries, 16 KiB: stays in L1).
const HASH_BITS: u32 = 12;

/// One remembered record: its start in the chunk + 1 (0: none) and its length field.
#[derive(Clone, Copy, Debug, Default)]
struct Recent {
    at: usize,
    len: u64,
}

/// A channel's latest records of distinct lengths (round robin), and its latest record.
#[derive(Clone, Copy, Debug, Default)]
struct Channel {
    ways: [Recent; WAYS],
    next: usize,
    /// Start + 1 of the channel's latest record, of any length (0: none).
    last: usize,
}

impl Channel {
    /// Remembers the record at `at` of `len` bytes; returns the start of the record it
    /// replaces, the latest remembered one of that length (its candidate), if any, else
    /// `Err` of the start of the channel's latest record of another length, if any.
    /// Records of a new length take the ways round robin.
    fn take(&mut self, at: usize, len: u64) -> Result<usize, Option<usize>> {
        let last = std::mem::replace(&mut self.last, at + 1).checked_sub(1);
        let hit = self.ways.iter().position(|r| r.at != 0 && r.len == len);
        let slot = hit.unwrap_or_else(|| {
            let k = self.next;
            self.next = (k + 1) % WAYS;
            k
        });
        let Some(r) = self.ways.get_mut(slot) else {
            return Err(last);
        };
        let before = r.at;
        *r = Recent { at: at + 1, len };
        match hit {
            Some(_) => Ok(before - 1),
            None => Err(last),
        }
    }
}

/// The encoder: per-channel candidates, reused from chunk to chunk.
#[derive(Debug, Default)]
pub(super) struct RecordLz4 {
    channels: Vec<Channel>,
    /// Hash of 4 bytes → their latest position + 1 in the block (0: none), for the
    /// records without a same-length candidate.
    table: Vec<u32>,
}

impl RecordLz4 {
    /// Writes `records` (a chunk's records) as an LZ4 frame at the start of `out`
    /// (grown as needed, never shrunk: its length is capacity, not content); returns the
    /// frame's length.
    pub(super) fn frame(&mut self, records: &[u8], out: &mut Vec<u8>) -> usize {
        self.frame_with(records, out, BLOCK_MAX)
    }

    /// [`RecordLz4::frame`] with blocks of `block_max` bytes (1 to [`BLOCK_MAX`]; tests
    /// use small ones to cross many block boundaries).
    pub(super) fn frame_with(
        &mut self,
        records: &[u8],
        out: &mut Vec<u8>,
        block_max: usize,
    ) -> usize {
        let block_max = block_max.clamp(1, BLOCK_MAX);
        let blocks = records.len().div_ceil(block_max);
        let bound = lz4_seq::bound(block_max.min(records.len()));
        let need = FRAME_HEADER.len() + blocks * (4 + bound) + 4;
        if out.len() < need {
            // Scratch (its old bytes are not needed): a fresh zeroed allocation comes from
            // the allocator's zeroed pages instead of a fill of the whole buffer.
            *out = vec![0; need];
        }
        self.table.resize(1 << HASH_BITS, 0);
        self.channels
            .iter_mut()
            .for_each(|c| *c = Channel::default());
        let mut at = 0;
        put(out, &mut at, &FRAME_HEADER);
        let mut next = 0; // start of the next record, in `records`
        let mut start = 0;
        while start < records.len() {
            let end = (start + block_max).min(records.len());
            let block = records.get(start..end).unwrap_or_default();
            self.table.iter_mut().for_each(|t| *t = 0);
            let body = at + 4;
            let mut enc = Block {
                src: block,
                anchor: 0,
                sink: Sink::new(out.get_mut(body..).unwrap_or_default()),
                table: &mut self.table,
                xs: [0; 64],
            };
            // Consecutive records matched at the same distance (a channel's messages
            // back to back) are one stretch for the word path: its batches and runs
            // then cross record boundaries without starting over.
            let mut stretch: Option<(usize, usize, usize)> = None; // (from, to, distance)
            while next < end {
                let (stop, found) = record(&mut self.channels, records, next, start);
                let (s, e) = (next - start, stop.min(end) - start);
                let d = match found {
                    Some(Match::Same(d)) => Some(d),
                    Some(Match::Shifted(d)) => {
                        if let Some((from, to, sd)) = stretch.take() {
                            enc.segment(from, to, Some(sd));
                        }
                        enc.shifted(s, e, d);
                        next = stop;
                        continue;
                    }
                    None => None,
                };
                match (stretch, d) {
                    (Some((from, to, sd)), Some(d)) if sd == d && to == s => {
                        stretch = Some((from, e, d));
                    }
                    _ => {
                        if let Some((from, to, sd)) = stretch.take() {
                            enc.segment(from, to, Some(sd));
                        }
                        match d {
                            Some(d) => stretch = Some((s, e, d)),
                            None => enc.segment(s, e, None),
                        }
                    }
                }
                next = stop;
            }
            if let Some((from, to, sd)) = stretch {
                enc.segment(from, to, Some(sd));
            }
            let (n, full) = enc.finish();
            close_block(out, &mut at, block, (!full).then_some(n));
            start = end;
        }
        put(out, &mut at, &0u32.to_le_bytes()); // end mark
        at
    }
}

/// The record at `at`: its end (clamped to the chunk) and how to match it: against the
/// channel's latest earlier record of the same length, or (long records) of another
/// length (`None`: none, or not in the block starting at `block`, or beyond
/// [`MAX_OFFSET`]).
fn record(
    channels: &mut Vec<Channel>,
    records: &[u8],
    at: usize,
    block: usize,
) -> (usize, Option<Match>) {
    let head = records.get(at..).and_then(<[u8]>::first_chunk::<11>);
    let Some(head) = head else {
        return (records.len(), None);
    };
    let [opcode, l0, l1, l2, l3, l4, l5, l6, l7, c0, c1] = *head;
    let len = u64::from_le_bytes([l0, l1, l2, l3, l4, l5, l6, l7]);
    let stop = usize::try_from(len)
        .ok()
        .and_then(|l| (at + 9).checked_add(l))
        .filter(|&s| s <= records.len());
    let Some(stop) = stop else {
        return (records.len(), None);
    };
    if opcode != op::MESSAGE || len < 2 {
        return (stop, None);
    }
    let channel = usize::from(u16::from_le_bytes([c0, c1]));
    if channels.len() <= channel {
        channels.resize(channel + 1, Channel::default());
    }
    let Some(state) = channels.get_mut(channel) else {
        return (stop, None);
    };
    let near = |from: usize| (from >= block && at - from <= MAX_OFFSET).then(|| at - from);
    let d = match state.take(at, len) {
        Ok(from) => near(from).map(Match::Same),
        // A long record of a new length (a scene with another point count) against the
        // channel's latest one: the same layout up to the first field that moved.
        Err(Some(from)) if stop - at > SHIFTED_MIN => near(from).map(Match::Shifted),
        Err(_) => None,
    };
    (stop, d)
}

/// How a record is matched against its channel's earlier record `d` bytes back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Match {
    /// Of the same length: word by word, throughout.
    Same(usize),
    /// Of another length: word by word while most batches still find agreeing words
    /// (the fields before the first that moved), then LZ4's hash search.
    Shifted(usize),
}

/// Shortest record matched as [`Match::Shifted`], bytes: one batch of 64 words; a
/// shorter record is hashed whole.
const SHIFTED_MIN: usize = 64 * 8;

/// Independent blocks of up to 4 MiB ([`BLOCK_MAX`]), no checksums.
const FRAME_HEADER: [u8; 7] = lz4_frame_header(LZ4_BD_4MIB);

/// The XOR of the 8-byte words at `a` and `b` of `src` (little-endian: byte `k` of the
/// word is bits `8k..8k+8`); all ones when either is out of range, so that an
/// out-of-range read never looks like a match.
#[inline(always)]
fn diff(src: &[u8], a: usize, b: usize) -> u64 {
    let word = |i: usize| {
        src.get(i..)
            .and_then(<[u8]>::first_chunk::<8>)
            .map(|w| u64::from_le_bytes(*w))
    };
    match (word(a), word(b)) {
        (Some(x), Some(y)) => x ^ y,
        _ => u64::MAX,
    }
}

/// The XORs of the 8-byte words of `a` and `b` (of equal lengths, at most 64 words;
/// little-endian, as [`diff`]) into `xs`, and their mask: bit `k` set when word `k`
/// agrees. Whole 64-byte pieces are compared as fixed arrays (eight loads, XORs and
/// tests, no bounds checks), the rest word by word.
#[inline(always)]
fn xor_words(a: &[u8], b: &[u8], xs: &mut [u64; 64]) -> u64 {
    let (a64, a8) = a.as_chunks::<64>();
    let (b64, b8) = b.as_chunks::<64>();
    let (x64, _) = xs.as_chunks_mut::<8>();
    let mut m = 0u64;
    let mut k = 0u32;
    for ((x, y), o) in a64.iter().zip(b64).zip(x64.iter_mut()) {
        m |= xor_words_64(x, y, o).wrapping_shl(k);
        k += 8;
    }
    let rest = xs.get_mut(k as usize..).unwrap_or_default();
    for ((x, y), o) in a8
        .as_chunks::<8>()
        .0
        .iter()
        .zip(b8.as_chunks::<8>().0)
        .zip(rest)
    {
        *o = u64::from_le_bytes(*x) ^ u64::from_le_bytes(*y);
        m |= u64::from(*o == 0).wrapping_shl(k);
        k += 1;
    }
    m
}

/// [`xor_words`] of one 64-byte piece: 8 XORs, 8 bits.
#[inline(always)]
fn xor_words_64(a: &[u8; 64], b: &[u8; 64], xs: &mut [u64; 8]) -> u64 {
    let (a, _) = a.as_chunks::<8>();
    let (b, _) = b.as_chunks::<8>();
    let mut m = 0u64;
    for (k, ((x, y), o)) in a.iter().zip(b).zip(xs).enumerate() {
        *o = u64::from_le_bytes(*x) ^ u64::from_le_bytes(*y);
        m |= u64::from(*o == 0) << k;
    }
    m
}

/// Whether bytes `a` and `b` of `src` exist and are equal.
#[inline(always)]
fn same(src: &[u8], a: usize, b: usize) -> bool {
    matches!((src.get(a), src.get(b)), (Some(x), Some(y)) if x == y)
}

/// One block being encoded: its bytes and the start of the pending literals.
struct Block<'a> {
    src: &'a [u8],
    anchor: usize,
    sink: Sink<'a>,
    table: &'a mut [u32],
    /// The word XORs of the batch [`Block::words`] is at.
    xs: [u64; 64],
}

impl Block<'_> {
    /// Encodes positions `s..e` of the block (one record, or its part in this block):
    /// matching word by word at distance `d` when there is a same-length candidate
    /// there, else through the hash table.
    fn segment(&mut self, s: usize, e: usize, d: Option<usize>) {
        match d {
            Some(d) if (1..=MAX_OFFSET).contains(&d) => self.words(s, e, d, false),
            _ => self.hashed(s, e),
        }
    }

    /// A [`Match::Shifted`] record `s..e` against the record `d` back: the word path
    /// while its batches find agreeing words, the hash search from the first batch that
    /// does not (the record's layout moved there).
    fn shifted(&mut self, s: usize, e: usize, d: usize) {
        if (1..=MAX_OFFSET).contains(&d) {
            self.words(s, e, d, true);
        } else {
            self.hashed(s, e);
        }
    }

    /// LZ4's own search, over the records without a same-length candidate (the JSON
    /// scene, whose numbers change width; a channel's first message): each position's
    /// 5 bytes are hashed, the table gives the latest earlier position with that hash
    /// (from these records only, so mostly the channel's previous record), and a match
    /// is taken when its 4 bytes agree. Misses step faster the longer they run
    /// (liblz4's acceleration).
    fn hashed(&mut self, s: usize, e: usize) {
        let src = self.src;
        let stop = e.min(lz4_seq::match_start(src.len()));
        let mut i = s.max(self.anchor);
        let mut misses = 0usize;
        while i < stop {
            let Some(w) = src.get(i..).and_then(<[u8]>::first_chunk::<8>) else {
                return;
            };
            let w = u64::from_le_bytes(*w);
            // 5 bytes hashed (liblz4's LZ4_hash5): JSON repeats 4-byte pieces (`":0.`)
            // too often for 4 to point at the right place.
            let h = ((w << 24).wrapping_mul(889_523_592_379) >> (64 - HASH_BITS)) as usize;
            let Some(slot) = self.table.get_mut(h) else {
                return;
            };
            let cand = *slot as usize;
            *slot = (i + 1) as u32; // i < BLOCK_MAX
            if cand != 0 && cand <= i && i + 1 - cand <= MAX_OFFSET {
                let d = i + 1 - cand;
                let x = src
                    .get(i - d..)
                    .and_then(<[u8]>::first_chunk::<8>)
                    .map_or(u64::MAX, |c| u64::from_le_bytes(*c) ^ w);
                if x as u32 == 0 {
                    i = self.matched(i, d, x);
                    misses = 0;
                    continue;
                }
            }
            misses += 1;
            i += 1 + (misses >> 4);
        }
    }

    /// The same-length case of [`Block::segment`]: the record's 8-byte words (from its
    /// start) against those `d` back, 64 at a time into a bit mask without branches;
    /// each run of equal words is one match, widened bytewise at both ends (the
    /// differing words' agreeing top or bottom bytes, through their XOR) and run on
    /// past the batch when it reaches its end.
    fn words(&mut self, s: usize, e: usize, d: usize, shifted: bool) {
        let src = self.src;
        let n = src.len();
        let (starts, ends) = (lz4_seq::match_start(n), lz4_seq::match_end(n));
        let hi = e.min(ends);
        let mut p = s.max(d);
        loop {
            p = p.max(self.anchor);
            let cnt = (hi.saturating_sub(p) / 8).min(64);
            if cnt == 0 {
                return;
            }
            let (Some(a), Some(b)) = (src.get(p..p + 8 * cnt), src.get(p - d..p - d + 8 * cnt))
            else {
                return;
            };
            let mut m = xor_words(a, b, &mut self.xs);
            // Shifted: a batch with under 1 word in 16 agreeing is past the moved field.
            if shifted && (m.count_ones() as usize) * 16 < cnt {
                return self.hashed(p, e);
            }
            // Whether a run of this batch may start too late for a match.
            let late = p + 8 * cnt > starts;
            while m != 0 {
                let k0 = m.trailing_zeros() as usize;
                let k1 = k0 + (!(m >> k0)).trailing_zeros() as usize;
                // Clears the lowest run of ones (to 0 when it reaches bit 63).
                m &= m.wrapping_add(m & m.wrapping_neg());
                let first = p + 8 * k0;
                let from = if k0 > 0 {
                    // The word before differs: its agreeing top bytes. They end past the
                    // anchor (at most the same word's agreeing bottom bytes, which do not
                    // overlap its top ones).
                    first - (self.xs[(k0 - 1) & 63].leading_zeros() / 8) as usize
                } else {
                    let x = diff(src, first.wrapping_sub(8), first.wrapping_sub(8 + d));
                    first - ((x.leading_zeros() / 8) as usize).min(first - self.anchor)
                };
                let to = if k1 < cnt {
                    // The word after differs: its agreeing bottom bytes (before `hi`).
                    // At least one whole word agrees: `to - from >= 8 >= MIN_RUN`.
                    p + 8 * k1 + (self.xs[k1 & 63].trailing_zeros() / 8) as usize
                } else {
                    // The run reached the batch's end: on word by word.
                    let mut to = p + 8 * k1;
                    loop {
                        let y = diff(src, to, to - d);
                        if y != 0 || to + 8 > ends {
                            to += (y.trailing_zeros() / 8) as usize;
                            break;
                        }
                        to += 8;
                    }
                    let to = to.min(ends);
                    if to < from + MIN_RUN {
                        continue;
                    }
                    to
                };
                if late && from >= starts {
                    continue;
                }
                self.sink.sequence(src, self.anchor, from, d, to - from);
                self.anchor = to;
            }
            p += 8 * cnt;
        }
    }

    /// Emits the match found at `i` (its first 4 bytes agree at distance `d`; `x` is the
    /// word difference there) with the literals before it; returns where it ends.
    #[inline(always)]
    fn matched(&mut self, i: usize, d: usize, x: u64) -> usize {
        let src = self.src;
        let limit = lz4_seq::match_end(src.len());
        let mut from = i;
        while from > self.anchor && from > d && same(src, from - 1, from - 1 - d) {
            from -= 1;
        }
        let mut to = i + (x.trailing_zeros() / 8) as usize;
        if x == 0 {
            loop {
                if to + 8 > limit {
                    while to < limit && same(src, to, to - d) {
                        to += 1;
                    }
                    break;
                }
                let y = diff(src, to, to - d);
                if y != 0 {
                    to += (y.trailing_zeros() / 8) as usize;
                    break;
                }
                to += 8;
            }
        }
        let to = to.min(limit);
        if to < from + MIN_MATCH {
            // Only near the block's end, where `limit` cut the match.
            return i + 1;
        }
        self.sink.sequence(src, self.anchor, from, d, to - from);
        self.anchor = to;
        to
    }

    /// Closes the block with its pending literals: (bytes written, whether they did
    /// not fit).
    fn finish(mut self) -> (usize, bool) {
        self.sink.last_literals(self.src, self.anchor);
        (self.sink.len(), self.sink.full)
    }
}

//! Chunk compression for the MCAP writer: one pass over a whole chunk into a reused
//! buffer. LZ4 is written as an LZ4 frame (the MCAP "lz4" compression) of independent
//! blocks, without the optional content checksum: the chunk's own CRC-32 already guards
//! the records, so hashing them a second time buys nothing. The default LZ4 level is
//! poise's record-aware encoder ([`super::lz4_delta`]); levels 1–12 are liblz4's (64 KiB
//! blocks).

use std::io;

use super::lz4_delta::RecordLz4;
use super::write::Compression;

/// Largest LZ4 frame block (block-size code 4), bytes. Below 64 KiB liblz4 indexes
/// positions with 16 bits, so its hash table holds twice the entries in the same cache
/// (the block and the table stay in L1/L2): faster, for ~0.3 % more bytes than 4 MiB
/// blocks (both at acceleration 1).
const LZ4_BLOCK_MAX: usize = 64 << 10;

/// LZ4 frame descriptor flags: version 01, independent blocks, no block checksums, no
/// content size, no content checksum, no dictionary (LZ4 frame format §"FLG byte").
const LZ4_FLG: u8 = 0b0110_0000;
/// Block maximum size 64 KiB (LZ4 frame format §"BD byte": code 4).
const LZ4_BD: u8 = 0b0100_0000;
/// Block maximum size 4 MiB (LZ4 frame format §"BD byte": code 7).
pub(super) const LZ4_BD_4MIB: u8 = 0b0111_0000;

/// xxHash32 of a short (< 16 bytes) input with seed 0 (xxHash spec, "XXH32 algorithm",
/// steps 1, 4, 5 and 6), for the frame header checksum.
const fn xxh32_short(input: &[u8]) -> u32 {
    const P1: u32 = 0x9E37_79B1;
    const P2: u32 = 0x85EB_CA77;
    const P3: u32 = 0xC2B2_AE3D;
    const P5: u32 = 0x1656_67B1;
    let mut h = P5.wrapping_add(input.len() as u32);
    let mut i = 0;
    while i < input.len() {
        h = h.wrapping_add((input[i] as u32).wrapping_mul(P5));
        h = h.rotate_left(11).wrapping_mul(P1);
        i += 1;
    }
    h ^= h >> 15;
    h = h.wrapping_mul(P2);
    h ^= h >> 13;
    h = h.wrapping_mul(P3);
    h ^= h >> 16;
    h
}

/// The frame header for block maximum size `bd` (a BD byte): magic, FLG ([`LZ4_FLG`]),
/// BD and the header checksum, the second byte of the descriptor's xxHash32 (LZ4 frame
/// format §"Header Checksum").
pub(super) const fn lz4_frame_header(bd: u8) -> [u8; 7] {
    [
        0x04,
        0x22,
        0x4D,
        0x18,
        LZ4_FLG,
        bd,
        (xxh32_short(&[LZ4_FLG, bd]) >> 8) as u8,
    ]
}

/// The header of liblz4's frames here (64 KiB blocks).
const LZ4_FRAME_HEADER: [u8; 7] = lz4_frame_header(LZ4_BD);

enum Codec {
    None,
    /// poise's record-aware LZ4 encoder ([`RecordLz4`]).
    Records(RecordLz4),
    Lz4(Option<lz4::block::CompressionMode>),
    Zstd(Box<zstd::bulk::Compressor<'static>>),
}

/// Compresses whole chunks into a buffer it keeps, as [`super::McapWriter`] does.
pub struct ChunkCompressor {
    codec: Codec,
    out: Vec<u8>,
}

impl std::fmt::Debug for ChunkCompressor {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ChunkCompressor")
            .field("compression", &self.name())
            .finish_non_exhaustive()
    }
}

impl ChunkCompressor {
    /// `level`: 0 for the default (zstd's; for LZ4 poise's record-aware encoder,
    /// [`ChunkCompressor::record_lz4`]); zstd 1–22; LZ4 1–2 liblz4's fast mode at
    /// acceleration 1 (liblz4's default), 3–12 LZ4 HC.
    ///
    /// # Errors
    /// When the zstd compressor cannot be made.
    pub fn new(compression: Compression, level: u32) -> io::Result<Self> {
        let level = i32::try_from(level).unwrap_or(i32::MAX);
        let codec = match compression {
            Compression::None => Codec::None,
            Compression::Lz4 => match level {
                0 => Codec::Records(RecordLz4::default()),
                1 | 2 => Codec::Lz4(None),
                _ => Codec::Lz4(Some(lz4::block::CompressionMode::HIGHCOMPRESSION(level))),
            },
            Compression::Zstd => Codec::Zstd(Box::new(zstd::bulk::Compressor::new(level)?)),
        };
        Ok(Self {
            codec,
            out: Vec::new(),
        })
    }

    /// MCAP "lz4" chunks from poise's record-aware encoder ([`super::lz4_delta`]):
    /// standard LZ4 frames whose matches come from each record's predecessor on its
    /// channel. The default LZ4 level of [`ChunkCompressor::new`].
    #[must_use]
    pub fn record_lz4() -> Self {
        Self {
            codec: Codec::Records(RecordLz4::default()),
            out: Vec::new(),
        }
    }

    /// MCAP "lz4" chunks from liblz4's fast mode at `acceleration` (1: liblz4's
    /// default), 64 KiB blocks: the reference the chunk bench measures the default
    /// against. Acceleration 4 (the default level before the record-aware encoder)
    /// compressed a verdict chunk (CDR verdicts and the 30 Hz scene) in ~60 % of the time
    /// of acceleration 1 with 4 MiB blocks, for ~2 % more bytes: `poise assess` of 10⁶
    /// generated CDR samples took 1.56–1.59 CPU s against 1.79–1.81 s (shared machine, 3
    /// runs each, same minute), writing 226.8 MB against 222.3 MB; acceleration 2: 1.61 s,
    /// 225.3 MB; 8: 1.59 s, 245.5 MB. The record-aware encoder then took 1.46 / 1.32 CPU s
    /// against acceleration 4's 1.53 / 1.55 (CDR in) and 2.28 / 1.99 against 2.41 / 2.03
    /// (JSON in), quiet machine, interleaved, best of 3, for 2.5 % more bytes (232.4 MB
    /// against 226.8 MB).
    #[must_use]
    pub fn liblz4_fast(acceleration: i32) -> Self {
        Self {
            codec: Codec::Lz4(Some(lz4::block::CompressionMode::FAST(acceleration))),
            out: Vec::new(),
        }
    }

    /// The MCAP compression name of the chunks written.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self.codec {
            Codec::None => "",
            Codec::Lz4(_) | Codec::Records(_) => "lz4",
            Codec::Zstd(_) => "zstd",
        }
    }

    /// The chunk's stored bytes: `records` compressed (or `records` themselves).
    ///
    /// # Errors
    /// When liblz4 or zstd fails.
    pub fn compress<'a>(&'a mut self, records: &'a [u8]) -> io::Result<&'a [u8]> {
        match &mut self.codec {
            Codec::None => Ok(records),
            Codec::Records(enc) => {
                let n = enc.frame(records, &mut self.out);
                Ok(self.out.get(..n).unwrap_or_default())
            }
            Codec::Lz4(mode) => {
                let n = lz4_frame(records, *mode, &mut self.out)?;
                Ok(self.out.get(..n).unwrap_or_default())
            }
            Codec::Zstd(z) => {
                self.out.clear();
                self.out
                    .reserve(zstd::zstd_safe::compress_bound(records.len()));
                z.compress_to_buffer(records, &mut self.out)?;
                Ok(&self.out)
            }
        }
    }
}

/// Writes `records` as an LZ4 frame into `out` (grown as needed, never shrunk, so its
/// length is capacity, not content); returns the frame's length.
fn lz4_frame(
    records: &[u8],
    mode: Option<lz4::block::CompressionMode>,
    out: &mut Vec<u8>,
) -> io::Result<usize> {
    let blocks = records.len().div_ceil(LZ4_BLOCK_MAX).max(1);
    let bound = lz4::block::compress_bound(LZ4_BLOCK_MAX.min(records.len()))?;
    let need = LZ4_FRAME_HEADER.len() + blocks * (4 + bound) + 4;
    if out.len() < need {
        out.resize(need, 0);
    }
    let mut at = 0;
    put(out, &mut at, &LZ4_FRAME_HEADER);
    for block in records.chunks(LZ4_BLOCK_MAX) {
        let body = at + 4;
        let room = out.get_mut(body..).unwrap_or_default();
        let n = lz4::block::compress_to_buffer(block, mode, false, room)?;
        close_block(out, &mut at, block, (n > 0).then_some(n));
    }
    put(out, &mut at, &0u32.to_le_bytes()); // end mark
    Ok(at)
}

/// Closes the frame block at `*at` whose body was encoded in place after its 4-byte size
/// field: `encoded` bytes when that is smaller than `block`, else (`None`, or no smaller)
/// the block stored as is, flagged by the size's high bit. Advances `at` past it.
pub(super) fn close_block(out: &mut [u8], at: &mut usize, block: &[u8], encoded: Option<usize>) {
    match encoded {
        Some(n) if n < block.len() => {
            put(out, at, &(n as u32).to_le_bytes());
            *at += n;
        }
        _ => {
            put(out, at, &(block.len() as u32 | 1 << 31).to_le_bytes());
            put(out, at, block);
        }
    }
}

/// Copies `bytes` to `out[*at..]` (sized by the caller) and advances `at`.
pub(super) fn put(out: &mut [u8], at: &mut usize, bytes: &[u8]) {
    if let Some(slot) = out.get_mut(*at..*at + bytes.len()) {
        slot.copy_from_slice(bytes);
    }
    *at += bytes.len();
}

#[cfg(test)]
mod tests {
    use std::io::Read;

    use super::*;

    fn sample_records() -> Vec<u8> {
        (0..300_000u32)
            .flat_map(|i| (i % 977).to_le_bytes())
            .collect()
    }

    #[test]
    fn lz4_frames_decode_with_the_reference_decoder() {
        // Compressible, incompressible (pseudo-random) and empty inputs; many 64 KiB
        // blocks.
        let mut noise = Vec::new();
        let mut x = 0x1234_5678u32;
        for _ in 0..1_200_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            noise.extend_from_slice(&x.to_le_bytes());
        }
        for (records, level) in [
            (sample_records(), 0),
            (sample_records(), 1),
            (sample_records(), 9),
            (noise, 0),
            (Vec::new(), 0),
        ] {
            let mut c = ChunkCompressor::new(Compression::Lz4, level).expect("lz4");
            let frame = c.compress(&records).expect("compress").to_vec();
            let mut back = Vec::new();
            lz4::Decoder::new(frame.as_slice())
                .expect("header checksum accepted")
                .read_to_end(&mut back)
                .expect("decodes");
            assert_eq!(back, records);
        }
    }

    #[test]
    fn zstd_and_none_round_trip() {
        let records = sample_records();
        let mut z = ChunkCompressor::new(Compression::Zstd, 0).expect("zstd");
        let stored = z.compress(&records).expect("compress").to_vec();
        assert!(stored.len() < records.len() / 4);
        assert_eq!(
            zstd::decode_all(stored.as_slice()).expect("decodes"),
            records
        );
        let mut n = ChunkCompressor::new(Compression::None, 0).expect("none");
        assert_eq!(n.compress(&records).expect("none"), records.as_slice());
        assert_eq!(n.name(), "");
    }

    #[test]
    fn header_checksum_matches_the_xxhash32_test_vector() {
        // XXH32("", 0) = 0x02CC5D05 (xxHash reference test vector).
        assert_eq!(xxh32_short(b""), 0x02CC_5D05);
    }
}

//! The record-aware LZ4 encoder against liblz4 and a strict decoder of its own: random
//! record streams (channels, lengths, repeated, mutated and random content, records
//! longer than 64 KiB and than a block, empty chunks, one-byte records, garbage).

use std::io::Read;

use proptest::prelude::*;

use super::lz4_delta::RecordLz4;
use super::records::{self as rec, op};

/// Decodes one LZ4 block strictly: every length and offset in range, and the
/// end-of-block rules (last match starts ≥ 12 bytes before the end and ends ≥ 5 bytes
/// before it) hold. Independent of the encoder's code: written from the block format.
fn strict_block(block: &[u8], size: usize) -> Vec<u8> {
    let mut out: Vec<u8> = Vec::with_capacity(size);
    let mut p = 0;
    let byte = |p: &mut usize| {
        let b = block[*p];
        *p += 1;
        usize::from(b)
    };
    let len = |p: &mut usize, nibble: usize| {
        let mut n = nibble;
        if nibble == 15 {
            loop {
                let b = byte(p);
                n += b;
                if b != 255 {
                    break;
                }
            }
        }
        n
    };
    loop {
        let token = byte(&mut p);
        let ll = len(&mut p, token >> 4);
        out.extend_from_slice(&block[p..p + ll]);
        p += ll;
        if p == block.len() {
            assert_eq!(token & 15, 0, "last sequence has no match");
            break;
        }
        let offset = byte(&mut p) | byte(&mut p) << 8;
        assert!((1..=out.len()).contains(&offset), "offset {offset}");
        let ml = len(&mut p, token & 15) + 4;
        let start = out.len();
        assert!(start + 12 <= size, "match starts {start} of {size}");
        assert!(
            start + ml + 5 <= size,
            "match ends {} of {size}",
            start + ml
        );
        for k in 0..ml {
            let b = out[start + k - offset];
            out.push(b);
        }
    }
    assert_eq!(out.len(), size);
    out
}

/// Splits an LZ4 frame (7-byte header, no checksums) into its blocks and decodes each
/// with `lz4::block::decompress` and [`strict_block`]; `sizes` is every block's
/// decompressed size but the last.
fn blocks(frame: &[u8], block_max: usize, total: usize) -> Vec<u8> {
    assert_eq!(frame[..4], [0x04, 0x22, 0x4D, 0x18]);
    let mut p = 7;
    let mut out = Vec::new();
    loop {
        let field = u32::from_le_bytes(frame[p..p + 4].try_into().expect("4 bytes"));
        p += 4;
        if field == 0 {
            break;
        }
        let size = block_max.min(total - out.len());
        let n = (field & !(1 << 31)) as usize;
        let body = &frame[p..p + n];
        p += n;
        if field >> 31 == 1 {
            assert_eq!(n, size);
            out.extend_from_slice(body);
        } else {
            let lib = lz4::block::decompress(body, Some(size as i32)).expect("liblz4 block");
            assert_eq!(lib, strict_block(body, size));
            out.extend_from_slice(&lib);
        }
    }
    assert_eq!(p, frame.len());
    out
}

fn round_trip(records: &[u8], block_max: usize) -> usize {
    let mut enc = RecordLz4::default();
    let mut buf = vec![0xAB; 3]; // a reused buffer: overwritten, grown as needed
    let n = enc.frame_with(records, &mut buf, block_max);
    let frame = &buf[..n];
    let mut back = Vec::new();
    lz4::Decoder::new(frame)
        .expect("frame header")
        .read_to_end(&mut back)
        .expect("liblz4 frame");
    assert_eq!(back, records);
    assert_eq!(blocks(frame, block_max, records.len()), records);
    frame.len()
}

/// One record of a generated stream.
#[derive(Clone, Debug)]
enum Gen {
    /// A message on `channel`: the previous message of the channel (or zeros) with
    /// `flips` (offset, xor) applied and resized to `len`.
    Repeat {
        channel: u16,
        len: usize,
        flips: Vec<(usize, u8)>,
    },
    /// A message of random bytes.
    Random { channel: u16, data: Vec<u8> },
    /// A schema record.
    Schema { data: Vec<u8> },
}

fn gen_record() -> impl Strategy<Value = Gen> {
    let len = prop_oneof![
        8 => 0usize..600,
        1 => 0usize..2,
        1 => 60_000usize..70_000,
    ];
    prop_oneof![
        6 => (1u16..5, len, prop::collection::vec((0usize..70_000, 1u8..=255), 0..12))
            .prop_map(|(channel, len, flips)| Gen::Repeat { channel, len, flips }),
        2 => (1u16..5, prop::collection::vec(any::<u8>(), 0..400))
            .prop_map(|(channel, data)| Gen::Random { channel, data }),
        1 => prop::collection::vec(any::<u8>(), 0..100).prop_map(|data| Gen::Schema { data }),
    ]
}

fn build(gens: &[Gen]) -> Vec<u8> {
    let mut b = Vec::new();
    let mut last: Vec<Vec<u8>> = vec![Vec::new(); 5];
    for g in gens {
        match g {
            Gen::Repeat {
                channel,
                len,
                flips,
            } => {
                let mut data = last[usize::from(*channel)].clone();
                data.resize(*len, 0);
                for &(at, x) in flips {
                    if let Some(v) = data.get_mut(at % len.max(&1)) {
                        *v ^= x;
                    }
                }
                rec::message_head(&mut b, *channel, 1, 2, 3, data.len());
                b.extend_from_slice(&data);
                last[usize::from(*channel)] = data;
            }
            Gen::Random { channel, data } => {
                rec::message_head(&mut b, *channel, 1, 2, 3, data.len());
                b.extend_from_slice(data);
            }
            Gen::Schema { data } => {
                let at = rec::begin(&mut b, op::SCHEMA);
                b.extend_from_slice(data);
                rec::end(&mut b, at);
            }
        }
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn record_streams_round_trip(gens in prop::collection::vec(gen_record(), 0..40),
                                 block_kib in prop_oneof![Just(4096usize), 1usize..64],
                                 cut in any::<prop::sample::Index>()) {
        let records = build(&gens);
        round_trip(&records, block_kib << 10);
        // A chunk cut anywhere (a record's length then points past the end).
        let cut = cut.index(records.len() + 1);
        round_trip(&records[..cut], block_kib << 10);
    }

    #[test]
    fn any_bytes_round_trip(bytes in prop::collection::vec(any::<u8>(), 0..3000),
                            block in 1usize..4000) {
        round_trip(&bytes, block);
    }
}

#[test]
fn edge_chunks() {
    for records in [Vec::new(), vec![op::MESSAGE], vec![0u8; 12], vec![0u8; 13]] {
        round_trip(&records, 4 << 20);
    }
    // One-byte messages, many of them, and long runs of identical records.
    let one: Vec<Gen> = (0..2000)
        .map(|i| Gen::Repeat {
            channel: 1 + (i % 3) as u16,
            len: 1,
            flips: vec![],
        })
        .collect();
    round_trip(&build(&one), 4 << 20);
    // A record of 5 MiB: crosses the 4 MiB block, with a repeat of it behind.
    let big = vec![
        Gen::Repeat {
            channel: 1,
            len: 5 << 20,
            flips: vec![(77, 1)],
        },
        Gen::Repeat {
            channel: 1,
            len: 5 << 20,
            flips: vec![(1 << 22, 9)],
        },
    ];
    round_trip(&build(&big), 4 << 20);
}

#[test]
fn repeated_messages_compress() {
    // Near-identical 400-byte messages: each should cost a few sequences, not its bytes.
    let gens: Vec<Gen> = (0..2000)
        .map(|i| Gen::Repeat {
            channel: 1 + (i % 2) as u16,
            len: 400,
            flips: vec![(i * 13 % 400, 1 + (i % 200) as u8), (i * 7 % 400, 3)],
        })
        .collect();
    let records = build(&gens);
    let n = round_trip(&records, 4 << 20);
    assert!(n * 10 < records.len(), "{n} of {}", records.len());
}

/// A stream of long records on one channel whose length changes by bytes inserted or
/// removed inside them (a CDR scene whose outline gains or loses points), between short
/// messages of another channel: the records of a new length take the shifted path
/// (word by word against the channel's latest record, then hashed).
fn shifting_stream(base: &[u8], edits: &[(usize, i16, u8)]) -> Vec<u8> {
    let mut b = Vec::new();
    let mut rec_data = base.to_vec();
    for (i, &(at, delta, flip)) in edits.iter().enumerate() {
        let at = at % (rec_data.len() + 1);
        if delta >= 0 {
            let fill = std::iter::repeat_n(flip, delta as usize);
            rec_data.splice(at..at, fill);
        } else {
            let end = (at + delta.unsigned_abs() as usize).min(rec_data.len());
            rec_data.drain(at..end);
        }
        if let Some(v) = rec_data.get_mut(at / 2) {
            *v ^= flip;
        }
        rec::message_head(&mut b, 1, i as u32, 2, 3, rec_data.len());
        b.extend_from_slice(&rec_data);
        let short = [i as u8; 40];
        rec::message_head(&mut b, 2, i as u32, 2, 3, short.len());
        b.extend_from_slice(&short);
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn records_of_shifting_layout_round_trip(
        base in prop::collection::vec(any::<u8>(), 513..3000),
        edits in prop::collection::vec((any::<usize>(), -40i16..40, any::<u8>()), 1..30),
        block_kib in prop_oneof![Just(4096usize), 1usize..16],
    ) {
        let records = shifting_stream(&base, &edits);
        round_trip(&records, block_kib << 10);
    }
}

#[test]
fn a_record_of_a_new_length_still_matches_its_unmoved_fields() {
    // 2 KB records with 24 bytes inserted near the end now and then: the fields before
    // the insertion match the previous record word by word, so a record costs far less
    // than its bytes even when its length is new.
    let base: Vec<u8> = (0..2000u32).map(|i| (i * 7 % 251) as u8).collect();
    let edits: Vec<(usize, i16, u8)> = (0..200)
        .map(|i| {
            (
                1900 + i % 50,
                if i % 3 == 0 { 24 } else { 0 },
                1 + (i % 9) as u8,
            )
        })
        .collect();
    let records = shifting_stream(&base, &edits);
    let n = round_trip(&records, 4 << 20);
    assert!(n * 8 < records.len(), "{n} of {}", records.len());
}

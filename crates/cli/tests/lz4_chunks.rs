//! poise's record-aware LZ4 encoder (`ChunkCompressor::record_lz4`) on the chunks of real
//! `poise assess` outputs (CDR and JSON input; taken from `--compression none`): every
//! frame decodes with liblz4, as a frame (`lz4::Decoder`) and block by block
//! (`lz4::block::decompress`), to exactly the chunk's records, and the bytes stay within
//! 1.3× liblz4's (level 1: its fast mode at acceleration 1). The default output's
//! chunks are exactly these frames (level 0 is this encoder), and liblz4's decode to the
//! same records.

use std::io::Read;
use std::path::Path;

use poise_cli::assess::{Engine, EngineSettings, OutputSettings, Outputs, assess_stream};
use poise_cli::mcap_io::{ChunkCompressor, Compression};
use poise_cli::synth::{Encoding, Scenario, write_log};

fn assess(log: &Path, out: &Path, compression: Compression, level: u32) -> Vec<u8> {
    let output = OutputSettings {
        compression,
        compression_level: level,
        ..OutputSettings::default()
    };
    let engine = Engine::new(EngineSettings::default()).expect("engine");
    let outputs = Outputs::create(Some(out), None, &output).expect("outputs");
    let input = std::fs::File::open(log).expect("log");
    let (_, outputs) = assess_stream(input, engine, outputs, None, true).expect("assess");
    outputs.finish().expect("finish");
    std::fs::read(out).expect("output")
}

/// (compression, uncompressed size, stored bytes) of every chunk.
fn chunks(file: &[u8]) -> Vec<(String, u64, Vec<u8>)> {
    mcap::read::LinearReader::new(file)
        .expect("mcap")
        .filter_map(|r| match r.expect("record") {
            mcap::records::Record::Chunk { header, data } => Some((
                header.compression,
                header.uncompressed_size,
                data.into_owned(),
            )),
            _ => None,
        })
        .collect()
}

/// Decodes an LZ4 frame without checksums block by block with `lz4::block`.
fn by_blocks(frame: &[u8], size: usize) -> Vec<u8> {
    assert_eq!(frame[..4], [0x04, 0x22, 0x4D, 0x18], "LZ4 frame magic");
    let block_max = 4 << 20; // BD code 7
    assert_eq!(frame[5] >> 4 & 7, 7, "block maximum size code");
    let mut p = 7;
    let mut out = Vec::new();
    loop {
        let field = u32::from_le_bytes(frame[p..p + 4].try_into().expect("4 bytes"));
        p += 4;
        if field == 0 {
            break;
        }
        let n = (field & !(1 << 31)) as usize;
        let want = block_max.min(size - out.len());
        if field >> 31 == 1 {
            out.extend_from_slice(&frame[p..p + n]);
        } else {
            out.extend(lz4::block::decompress(&frame[p..p + n], Some(want as i32)).expect("block"));
        }
        p += n;
    }
    assert_eq!(p, frame.len());
    out
}

#[test]
fn default_lz4_chunks_decode_to_the_uncompressed_records() {
    let dir = std::env::temp_dir().join(format!("poise-lz4-chunks-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    for (name, enc) in [("cdr", Encoding::Cdr), ("json", Encoding::Json)] {
        let log = dir.join(format!("in-{name}.mcap"));
        write_log(
            &log,
            20_000,
            1000.0,
            Scenario::Treadmill,
            enc,
            Compression::Zstd,
        )
        .expect("log");
        let plain = assess(&log, &dir.join("none.mcap"), Compression::None, 0);
        let lib = assess(&log, &dir.join("lz4.mcap"), Compression::Lz4, 1);
        let default = assess(&log, &dir.join("default.mcap"), Compression::Lz4, 0);
        let (plain, lib, default) = (chunks(&plain), chunks(&lib), chunks(&default));
        assert_eq!(plain.len(), lib.len());
        assert_eq!(plain.len(), default.len());
        assert!(plain.len() > 3, "{} chunks", plain.len());
        let mut enc = ChunkCompressor::record_lz4();
        let (mut ours, mut theirs) = (0, 0);
        for (((c0, size, records), (c1, _, lib_frame)), (c2, _, default_frame)) in
            plain.iter().zip(&lib).zip(&default)
        {
            assert_eq!((c0.as_str(), c1.as_str(), c2.as_str()), ("", "lz4", "lz4"));
            assert_eq!(*size as usize, records.len());
            let frame = enc.compress(records).expect("record lz4");
            assert!(
                frame == default_frame.as_slice(),
                "{name}: the default's frame"
            );
            let mut back = Vec::new();
            lz4::Decoder::new(frame)
                .expect("frame header")
                .read_to_end(&mut back)
                .expect("liblz4 frame");
            assert!(back == *records, "{name}: frame decodes to other bytes");
            assert!(
                by_blocks(frame, records.len()) == *records,
                "{name}: blocks"
            );
            ours += frame.len();
            theirs += lib_frame.len();
            let mut back = Vec::new();
            lz4::Decoder::new(lib_frame.as_slice())
                .expect("frame header")
                .read_to_end(&mut back)
                .expect("liblz4's frame");
            assert!(back == *records, "{name}: liblz4's frame");
        }
        assert!(
            ours * 10 <= theirs * 13,
            "{name}: {ours} B against liblz4's {theirs} B"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

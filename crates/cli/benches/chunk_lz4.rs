//! poise's record-aware LZ4 chunk encoder (`ChunkCompressor::record_lz4`, the default
//! LZ4 level) against liblz4's fast mode at acceleration 4 (64 KiB blocks, the default
//! before it) on the same chunks: those `poise assess` writes for a generated CDR log
//! (CDR verdicts and the 30 Hz JSON scene, 1 MiB chunks), taken from a
//! `--compression none` output.
//! Prints each encoder's bytes, then times them (throughput in uncompressed bytes).
//!
//! `cargo bench -p poise-cli --bench chunk_lz4 -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use poise_cli::assess::{Engine, EngineSettings, OutputSettings, Outputs, assess_stream};
use poise_cli::mcap_io::{ChunkCompressor, Compression};
use poise_cli::synth::{Encoding, Scenario, write_log};

const SAMPLES: u64 = 20_000;

/// The uncompressed records of every chunk of `poise assess` on a generated CDR log.
fn chunks() -> Vec<Vec<u8>> {
    let dir = std::env::temp_dir().join(format!("poise-bench-lz4-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let log = dir.join("in.mcap");
    write_log(
        &log,
        SAMPLES,
        1000.0,
        Scenario::Treadmill,
        Encoding::Cdr,
        Compression::Zstd,
    )
    .expect("log");
    let out = dir.join("out.mcap");
    let output = OutputSettings {
        compression: Compression::None,
        ..OutputSettings::default()
    };
    let engine = Engine::new(EngineSettings::default()).expect("engine");
    let outputs = Outputs::create(Some(&out), None, &output).expect("outputs");
    let input = std::fs::File::open(&log).expect("log");
    let (_, outputs) = assess_stream(input, engine, outputs, None, true).expect("assess");
    outputs.finish().expect("finish");
    let bytes = std::fs::read(&out).expect("output");
    let _ = std::fs::remove_dir_all(&dir);
    mcap::read::LinearReader::new(&bytes)
        .expect("mcap")
        .filter_map(|r| match r.expect("record") {
            mcap::records::Record::Chunk { data, .. } => Some(data.into_owned()),
            _ => None,
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let chunks = chunks();
    let total: usize = chunks.iter().map(Vec::len).sum();
    let mut records = ChunkCompressor::record_lz4();
    let mut acc4 = ChunkCompressor::liblz4_fast(4);
    let mut fast1 = ChunkCompressor::new(Compression::Lz4, 1).expect("lz4");
    let mut sizes = [0usize; 3];
    for chunk in &chunks {
        sizes[0] += records.compress(chunk).expect("records").len();
        sizes[1] += acc4.compress(chunk).expect("acc 4").len();
        sizes[2] += fast1.compress(chunk).expect("fast").len();
    }
    println!(
        "{} chunks, {total} B of records: records {} B ({:.3}), liblz4 acc 4 {} B ({:.3}), \
         liblz4 acc 1 {} B ({:.3}); records / acc 4 = {:.3}",
        chunks.len(),
        sizes[0],
        sizes[0] as f64 / total as f64,
        sizes[1],
        sizes[1] as f64 / total as f64,
        sizes[2],
        sizes[2] as f64 / total as f64,
        sizes[0] as f64 / sizes[1] as f64,
    );
    let mut g = c.benchmark_group("chunk_lz4");
    g.throughput(Throughput::Bytes(total as u64));
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    g.bench_function("records", |b| {
        b.iter(|| {
            chunks
                .iter()
                .map(|ch| records.compress(ch).expect("records").len())
                .sum::<usize>()
        });
    });
    g.bench_function("liblz4_acc4", |b| {
        b.iter(|| {
            chunks
                .iter()
                .map(|ch| acc4.compress(ch).expect("acc 4").len())
                .sum::<usize>()
        });
    });
    g.finish();
    black_box(sizes);
}

criterion_group!(benches, bench);
criterion_main!(benches);

//! `poise assess` end to end — read, decode, assess, encode, write — on generated logs
//! (treadmill walk at 1 kHz, the class mix of the shipped recording), CDR and JSON input.
//! The 10⁶-sample runs and the Python `mcap` comparison are in `benches/peers/cli/run.sh`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use poise_cli::assess::{Engine, EngineSettings, OutputSettings, Outputs, assess_stream};
use poise_cli::mcap_io::Compression;
use poise_cli::synth::{Encoding, Scenario, write_log};

const SAMPLES: u64 = 20_000;

fn bench(c: &mut Criterion) {
    let dir = std::env::temp_dir().join(format!("poise-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let mut g = c.benchmark_group("assess_end_to_end");
    g.throughput(Throughput::Elements(SAMPLES));
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for (name, enc) in [("cdr", Encoding::Cdr), ("json", Encoding::Json)] {
        let log = dir.join(format!("in-{name}.mcap"));
        write_log(
            &log,
            SAMPLES,
            1000.0,
            Scenario::Treadmill,
            enc,
            Compression::Zstd,
        )
        .expect("log");
        let bytes = std::fs::read(&log).expect("read log");
        let out = dir.join(format!("out-{name}.mcap"));
        g.bench_function(name, |b| {
            b.iter(|| {
                let engine = Engine::new(EngineSettings::default()).expect("engine");
                let outputs =
                    Outputs::create(Some(&out), None, &OutputSettings::default()).expect("outputs");
                let (report, outputs) =
                    assess_stream(std::io::Cursor::new(&bytes), engine, outputs, None, true)
                        .expect("assess");
                outputs.finish().expect("finish");
                black_box(report.summary.verdicts)
            });
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);

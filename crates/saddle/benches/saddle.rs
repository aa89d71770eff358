//! Saddle frame + both BoS margins (CoM and XCoM) per sample, on seeded random
//! postures (DESIGN §9; target: median ≤ 100 ns). Also prints the ratio to Tiseo et
//! al.'s 0.82 ms per MoS in MATLAB (Tiseo 2018 §4.3).
//!
//! `cargo bench -p poise-saddle --bench saddle -- --warm-up-time 1 --measurement-time 3`
//! (`benches/pieces.rs` times the parts).

use core::hint::black_box;
use core::time::Duration;
use std::time::Instant;

use criterion::{Criterion, criterion_group, criterion_main};
use poise_saddle::{SaddleFrame, SaddleInput, SaddleSpace};

mod common;
use common::{POSTURES, postures};

/// Tiseo et al. 2018 §4.3: 0.82 ms per MoS (MATLAB, i7-4710HQ).
const TISEO_MOS_S: f64 = 0.82e-3;
/// The benchmark: the saddle frame and both BoS margins (CoM and XCoM).
const MARGINS: &str = "margins (frame + CoM/XCoM margins)";
const EVALUATE: &str = "evaluate (frame + potential + CoM/XCoM margins)";

/// Fastest and median batch time per sample (s) of `f` over all postures.
fn batches(inputs: &[SaddleInput], mut f: impl FnMut(&SaddleInput)) -> (f64, f64) {
    let mut per_sample = Vec::with_capacity(2000);
    for _ in 0..2000 {
        let t0 = Instant::now();
        for p in inputs {
            f(black_box(p));
        }
        per_sample.push(t0.elapsed().as_secs_f64() / inputs.len() as f64);
    }
    per_sample.sort_by(f64::total_cmp);
    (per_sample[0], per_sample[per_sample.len() / 2])
}

fn bench(c: &mut Criterion) {
    let inputs = postures();
    let space = SaddleSpace::default();
    let mut group = c.benchmark_group("saddle");
    group
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));

    let mut k = 0usize;
    group.bench_function(MARGINS, |b| {
        b.iter(|| {
            k = (k + 1) % POSTURES;
            black_box(space.margins(black_box(&inputs[k])))
        })
    });
    let mut i = 0usize;
    group.bench_function(EVALUATE, |b| {
        b.iter(|| {
            i = (i + 1) % POSTURES;
            black_box(space.evaluate(black_box(&inputs[i])))
        })
    });
    let mut j = 0usize;
    group.bench_function("frame only", |b| {
        b.iter(|| {
            j = (j + 1) % POSTURES;
            let p = black_box(&inputs[j]);
            black_box(SaddleFrame::new(p.left, p.right, p.h_left, p.h_right, 1e-3))
        })
    });
    group.finish();

    // The figure is criterion's median above; the ratio to Tiseo et al. is
    // printed from it (read back from criterion's estimates) and from batch timings over
    // the same postures. On a shared, loaded machine criterion's per-iteration estimate
    // includes preemption; a batch of 1024 samples (~0.1 ms) mostly runs inside one time
    // slice, so its median and fastest batch are closer to the unloaded cost.
    // One sample here is the frame and two MoS (CoM and XCoM); Tiseo's 0.82 ms is for
    // one MoS, so the ratio understates ours by up to 2×.
    let report = |what: &str, id: &str, (fastest, median): (f64, f64)| {
        let criterion = criterion_median_s(id).map_or_else(
            || "criterion median not found".to_owned(),
            |m| {
                format!(
                    "criterion median {:.1} ns, {:.0}x faster",
                    m * 1e9,
                    TISEO_MOS_S / m
                )
            },
        );
        eprintln!(
            "saddle: {what} per sample: {criterion}; batch median {:.1} ns ({:.0}x), \
             fastest {:.1} ns — vs Tiseo 2018 (MATLAB, 0.82 ms per MoS)",
            median * 1e9,
            TISEO_MOS_S / median,
            fastest * 1e9,
        );
    };
    report(
        "margins (frame + CoM and XCoM margins)",
        MARGINS,
        batches(&inputs, |p| {
            let _ = black_box(space.margins(p));
        }),
    );
    report(
        "evaluate (frame, potential, CoM/XCoM in SS, both margins)",
        EVALUATE,
        batches(&inputs, |p| {
            let _ = black_box(space.evaluate(p));
        }),
    );
}

/// Criterion's median (s) of benchmark `id` in group "saddle", from its estimates file
/// (`$CRITERION_HOME`, else `$CARGO_TARGET_DIR/criterion`, else the workspace's
/// `target/criterion`; criterion writes `/` in names as `_`).
fn criterion_median_s(id: &str) -> Option<f64> {
    let home = std::env::var_os("CRITERION_HOME")
        .map(std::path::PathBuf::from)
        .or_else(|| {
            std::env::var_os("CARGO_TARGET_DIR")
                .map(|t| std::path::PathBuf::from(t).join("criterion"))
        })
        .unwrap_or_else(|| {
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/criterion")
        });
    let file = home
        .join("saddle")
        .join(id.replace('/', "_"))
        .join("new/estimates.json");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(file).ok()?).ok()?;
    json["median"]["point_estimate"]
        .as_f64()
        .map(|ns| ns * 1e-9)
}

criterion_group!(benches, bench);
criterion_main!(benches);
